#!/usr/bin/env bash
# Rewrites the golden renders in tests/golden/ (tests/unit/golden_render_test.cpp) from the current
# GPU path: builds the unit tests into BUILD_DIR (default build/ci, the `ci` preset's folder) and runs
# the golden test with ORIS_REGENERATE_GOLDENS=1. Review the new pictures (git diff --stat, an image
# viewer) before committing them.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${BUILD_DIR:-build/ci}"
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build_dir" -j"$(nproc)" --target oris_unit_tests
ORIS_REGENERATE_GOLDENS=1 "$build_dir/tests/oris_unit_tests" --gtest_filter='GoldenRender.ActorAndCreatureMatchTheGoldens'
ls -l tests/golden/*.png
# The viewer's headless screenshots (tests/viewer/viewer_test.cpp -> tests/golden/viewer/), when it is built.
if cmake --build "$build_dir" -j"$(nproc)" --target oris_viewer_tests 2>/dev/null; then
  ORIS_REGENERATE_GOLDENS=1 ORIS_EXE="$build_dir/importer/oris" ORIS_VIEWER_EXE="$build_dir/samples/viewer/oris-viewer" \
    "$build_dir/tests/oris_viewer_tests" --gtest_filter='Viewer.ScreenshotsMatchTheGoldens'
  ls -l tests/golden/viewer/*.png
else
  echo "regenerate-goldens: oris-viewer is not built here (ORIS_BUILD_VIEWER off?): tests/golden/viewer left as is"
fi
