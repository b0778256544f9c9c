#!/usr/bin/env bash
# Fingerprints of everything oris writes for the demo and for ict-facecap (synth, solve with PC2,
# weights CSV and report, merge of two chunks, creature, retarget, bake, render), one "sha256  file"
# line each, for checking that a refactor changes no output: run it before and after, then diff.
# Reports and metrics are hashed without their timing fields (keys ending in _ms or _s, "ms",
# "ms_per_frame", "seconds", "threads"); everything else is hashed as written.
#
# usage: scripts/output-fingerprints.sh OUT_DIR [BUILD_DIR] > fingerprints.txt
#        (BUILD_DIR default build/release; the ICT part needs BUILD_DIR/data/ict from the data fixtures,
#        `ctest -R 'data\.'`, and ORIS_DATA_DIR, default ../shared/data). Use the same OUT_DIR for both
#        runs: clips, metrics and pictures name the files they came from.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: scripts/output-fingerprints.sh OUT_DIR [BUILD_DIR]}"
build="${2:-$here/build/release}"
oris="$build/importer/oris"
data="${ORIS_DATA_DIR:-$here/../shared/data}"
[ -x "$oris" ] || { echo "error: $oris not found (build first)" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# fingerprint FILE...: sha256 of each file, JSON without its timing fields.
fingerprint() {
  for f in "$@"; do
    case "$f" in
      *.json)
        python3 - "$f" <<'EOF'
import hashlib, json, sys
def strip(v):
    if isinstance(v, dict):
        return {k: strip(x) for k, x in v.items()
                if not (k.endswith('_ms') or k.endswith('_s') or k in ('ms', 'ms_per_frame', 'seconds', 'threads'))}
    if isinstance(v, list):
        return [strip(x) for x in v]
    return v
path = sys.argv[1]
text = json.dumps(strip(json.load(open(path))), sort_keys=True)
print(hashlib.sha256(text.encode()).hexdigest() + '  ' + path)
EOF
        ;;
      *) sha256sum "$f" ;;
    esac
  done
}

# The demo: every file it writes.
"$oris" demo --out "$out/demo" > /dev/null
(cd "$out" && fingerprint $(find demo -type f | sort))

facecap="$data/facecap/derived/facecap_weights_frames.csv"
if [ ! -f "$build/data/ict/ict.rig.json" ] || [ ! -f "$facecap" ]; then
  echo "note: no ICT part (need $build/data/ict/ict.rig.json and $facecap)" >&2
  exit 0
fi
# The rig copied into OUT_DIR, so the paths the clips record do not depend on BUILD_DIR.
mkdir -p "$out/ict-rig"
cp "$build/data/ict/ict.glb" "$build/data/ict/ict.rig.json" "$out/ict-rig/"
ict_rig="$out/ict-rig/ict.rig.json"
ict="$out/ict-facecap"
mkdir -p "$ict"
"$oris" synth --rig "$ict_rig" --weights "$facecap" --out "$ict/shot" --quiet
"$oris" solve --rig "$ict_rig" --capture "$ict/shot/capture.json" --out "$ict/clip.glb" --pc2 "$ict/solved.pc2" \
  --weights-csv "$ict/weights.csv" --report "$ict/report.json" --threads 2 --quiet
"$oris" solve --rig "$ict_rig" --capture "$ict/shot/capture.json" --frames 0-99 --out "$ict/part1.glb" \
  --corrective-codec raw --quiet
"$oris" solve --rig "$ict_rig" --capture "$ict/shot/capture.json" --frames 100-334 --out "$ict/part2.glb" \
  --corrective-codec raw --quiet
"$oris" merge "$ict/part1.glb" "$ict/part2.glb" --out "$ict/merged.glb" > /dev/null
"$oris" eval --rig "$ict_rig" --truth "$ict/shot/truth.pc2" --solved "$ict/solved.pc2" --out "$ict/metrics.json" > /dev/null
"$oris" rig creature "$out/ict-rig/ict.glb" --preset wide-mouth --out "$ict/creature.glb" --quiet > /dev/null
"$oris" retarget --clip "$ict/clip.glb" --creature "$ict/creature.glb" --rig "$ict_rig" --out "$ict/both.glb" \
  --quiet
"$oris" bake "$ict/both.glb" --node creature --pc2 "$ict/creature.pc2" --quiet
"$oris" render "$ict/both.glb" --node creature --frame 120 --camera mouth --out "$ict/creature-120.png" --quiet
(cd "$out" && fingerprint $(find ict-facecap -type f | sort))
