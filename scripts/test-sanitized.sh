#!/usr/bin/env bash
# The whole suite again under AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer: the
# `debug` preset (-O1 -g, -fsanitize=address,undefined, build/debug), warnings as errors. Any report
# fails the test that made it (ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS: the `debug` test preset).
# scripts/test.sh runs it after the release suite when ORIS_SANITIZED_PASS=1.
# Four tests run in the release suite only (docs/benchmarks.md, "CI and the test suite"), for CI's time:
# the ICT render-farm pair (the whole ict-facecap shot synthesized, then solved in chunks on Slurm: 320 s
# under the sanitizers), the demo (257 s) and the ChArUco calibration goals (181 s: 120 images rendered
# at 960x540). Their code runs sanitized in smaller tests: ShotSolver and CliSolve's chunk tests,
# SynthFootageCli, CliCalibrate's others, CharucoCorners, and the data.ict_* and LipSyncIct tests on the
# ICT rig. (Run them sanitized by hand: ctest --preset debug -R 'farm|Demo|MeetsTheCalibrationGoals'.)
# Expects the packages of scripts/install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset debug -DORIS_WERROR=ON
cmake --build --preset debug -j"$(nproc)"
bash scripts/seed-test-costs.sh debug
ctest --preset debug -j"$(nproc)" \
  -E '^(farm\.ict_facecap_capture|farm\.slurm_ict_facecap|CliSolve\.DemoWritesTheSolveAndItsMetrics|CliCalibrate\.MeetsTheCalibrationGoalsOnTheSyntheticSequence)$'
