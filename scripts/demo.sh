#!/usr/bin/env bash
# Installs what is missing, builds and runs `oris demo`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)"
./build/release/importer/oris demo --out "${1:-oris-demo}"
