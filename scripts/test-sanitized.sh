#!/usr/bin/env bash
# The whole suite again under AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer: the
# `debug` preset (-O1 -g, -fsanitize=address,undefined, build/debug), warnings as errors. Any report
# fails the test that made it (ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS: the `debug` test preset).
# scripts/test.sh runs it after the release suite when ORIS_SANITIZED_PASS=1.
# Expects the packages of scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset debug -DORIS_WERROR=ON
cmake --build --preset debug -j"$(nproc)"
bash scripts/seed-test-costs.sh debug
ctest --preset debug -j"$(nproc)"
