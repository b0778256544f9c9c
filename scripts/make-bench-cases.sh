#!/usr/bin/env bash
# Builds the synthetic benchmark cases (oris synth) into a folder:
#   ict-facecap       ICT-FaceKit driven by the facecap performance (335 frames)
#   ict-facecap-long  the same performance forward, backward, forward (1005 frames)
#   procedural-demo   the scripted performance on the procedural rig (blinks, smiles, speech, wide open,
#                     pressed lips, lip rolls; `oris synth script`, 240 frames)
# Each case folder holds capture.json, truth.pc2, truth_weights.csv, cameras.json, the rig it was
# made from and solve.glb: `oris solve` of the capture with raw correctives (bench/codec_bench.cpp reads
# them; ORIS_BENCH_CASES=OUT_DIR). The ICT cases need the ICT rig, built by the data fixtures
# (ctest -R 'data\.' in BUILD).
#
# usage: scripts/make-bench-cases.sh OUT_DIR [BUILD_DIR]   (BUILD_DIR default: build/release)
#        ORIS_DATA_DIR overrides ../shared/data.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: scripts/make-bench-cases.sh OUT_DIR [BUILD_DIR]}"
build="${2:-$here/build/release}"
oris="$build/importer/oris"
data="${ORIS_DATA_DIR:-$here/../shared/data}"
[ -x "$oris" ] || { echo "error: $oris not found (build first)" >&2; exit 1; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# solve_case RIG CASE_DIR: the case's solve with raw (uncompressed) correctives, 2 threads.
raw_codec=()
if "$oris" solve --help 2>&1 | grep -q -- --corrective-codec; then raw_codec=(--corrective-codec raw); fi
solve_case() {
  "$oris" solve --rig "$1" --capture "$2/capture.json" --out "$2/solve.glb" "${raw_codec[@]}" --threads 2
}

# procedural-demo
mkdir -p "$out/procedural-demo"
"$oris" rig procedural --out "$out/procedural-demo/procedural.glb"
"$oris" rig annotate "$out/procedural-demo/procedural.glb" --preset procedural --out "$out/procedural-demo/procedural.rig.json"
"$oris" synth script --out "$out/procedural-demo/weights.csv"
"$oris" synth --rig "$out/procedural-demo/procedural.rig.json" --weights "$out/procedural-demo/weights.csv" \
  --out "$out/procedural-demo"
solve_case "$out/procedural-demo/procedural.rig.json" "$out/procedural-demo"

ict_rig="$build/data/ict/ict.rig.json"
facecap="$data/facecap/derived/facecap_weights_frames.csv"
if [ ! -f "$ict_rig" ] || [ ! -f "$facecap" ]; then
  echo "skipping the ICT cases: need $ict_rig (ctest -R 'data\\.' in $build) and $facecap" >&2
  exit 0
fi

# ict-facecap
mkdir -p "$out/ict-facecap"
cp "$facecap" "$out/ict-facecap/weights.csv"
"$oris" synth --rig "$ict_rig" --weights "$out/ict-facecap/weights.csv" --out "$out/ict-facecap"
solve_case "$ict_rig" "$out/ict-facecap"

# ict-facecap-long: forward, backward, forward, renumbered from the first frame.
mkdir -p "$out/ict-facecap-long"
awk -F, -v OFS=, '
  NR == 1 { print; next }
  { first = (n == 0) ? $1 : first; row[n++] = $0 }
  END {
    f = first
    for (pass = 0; pass < 3; ++pass)
      for (i = 0; i < n; ++i) {
        r = (pass == 1) ? row[n - 1 - i] : row[i]
        sub(/^[^,]*/, f, r); print r; ++f
      }
  }' "$facecap" > "$out/ict-facecap-long/weights.csv"
"$oris" synth --rig "$ict_rig" --weights "$out/ict-facecap-long/weights.csv" --out "$out/ict-facecap-long"
solve_case "$ict_rig" "$out/ict-facecap-long"
echo "benchmark cases in $out"
