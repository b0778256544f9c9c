#!/usr/bin/env bash
# Installs what is missing, builds (warnings are errors) and runs every test; then builds the suite
# again with AddressSanitizer and UndefinedBehaviorSanitizer (build/debug) and runs it all under them
# (scripts/test-sanitized.sh) when ORIS_SANITIZED_PASS=1 (off by default until the whole suite is
# confirmed clean under the sanitizers; then the default becomes 1 and ORIS_SANITIZED_PASS=0 skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset ci
cmake --build --preset ci -j"$(nproc)"
ctest --preset ci -j"$(nproc)"
if [ "${ORIS_SANITIZED_PASS:-0}" != "0" ]; then
  bash scripts/test-sanitized.sh
fi
