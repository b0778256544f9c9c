#!/usr/bin/env bash
# Installs what is missing, builds (warnings are errors) and runs every test; then builds the suite
# again with AddressSanitizer and UndefinedBehaviorSanitizer (the debug preset, build/debug) and runs it
# under them, all but four long end-to-end tests (scripts/test-sanitized.sh). ORIS_SANITIZED_PASS=0
# skips that second pass (about two thirds of the time on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset ci
cmake --build --preset ci -j"$(nproc)"
bash scripts/seed-test-costs.sh ci
ctest --preset ci -j"$(nproc)"
if [ "${ORIS_SANITIZED_PASS:-1}" != "0" ]; then
  bash scripts/test-sanitized.sh
fi
