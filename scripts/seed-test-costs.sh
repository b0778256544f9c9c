#!/usr/bin/env bash
# Gives a fresh build tree the tests' measured times, so that `ctest -j` starts the longest first instead
# of leaving one of them to run alone at the end (on 2 cores the sanitized suite lost about 390 s of its
# 1,568 s that way). ctest orders tests by the costs in Testing/Temporary/CTestCostData.txt and keeps that
# file up to date itself after each run; this only writes it where there is none yet, from
# tests/ctest-costs/PRESET.txt (a copy of that file from a full run of the preset: refresh it when the
# heavy tests change). Tests it does not name run after the ones it does.
# usage: scripts/seed-test-costs.sh PRESET   (ci or debug: build/PRESET)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:?usage: scripts/seed-test-costs.sh PRESET}"
costs="tests/ctest-costs/$preset.txt"
target="build/$preset/Testing/Temporary/CTestCostData.txt"
[ -f "$costs" ] || exit 0
[ -f "$target" ] && exit 0
mkdir -p "$(dirname "$target")"
cp "$costs" "$target"
