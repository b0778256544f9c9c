#!/usr/bin/env bash
# Writes a long capture for the long-shot benchmark: ICT-FaceKit driven by the facecap
# performance (`oris synth`, 335 frames, as scripts/make-bench-cases.sh makes ict-facecap), looped
# forward, backward, forward, ... to FRAMES frames (default 36,000: 20 minutes at 30 fps), renumbered from
# the first frame. The long file is written frame by frame (python3 holds only the 335-frame source).
#
# usage: scripts/make-long-capture.sh OUT_DIR [FRAMES] [BUILD_DIR]   (BUILD_DIR default: build/release)
#   OUT_DIR/ict-facecap/                  the synthesized 335-frame case (kept; reused when present)
#   OUT_DIR/ict-facecap-FRAMES/capture.json
# The ICT rig comes from the data fixtures (ctest -R 'data\.' in BUILD_DIR); ORIS_DATA_DIR overrides
# ../shared/data.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: scripts/make-long-capture.sh OUT_DIR [FRAMES] [BUILD_DIR]}"
frames="${2:-36000}"
build="${3:-$here/build/release}"
oris="$build/importer/oris"
data="${ORIS_DATA_DIR:-$here/../shared/data}"
ict_rig="$build/data/ict/ict.rig.json"
facecap="$data/facecap/derived/facecap_weights_frames.csv"
[ -x "$oris" ] || { echo "error: $oris not found (build first)" >&2; exit 1; }
[ -f "$ict_rig" ] || { echo "error: $ict_rig not found (ctest -R 'data\\.' in $build)" >&2; exit 1; }
[ -f "$facecap" ] || { echo "error: $facecap not found" >&2; exit 1; }
[[ "$frames" =~ ^[1-9][0-9]*$ ]] || { echo "error: FRAMES must be a positive integer, got $frames" >&2; exit 1; }
mkdir -p "$out/ict-facecap" "$out/ict-facecap-$frames"
if [ ! -f "$out/ict-facecap/capture.json" ]; then
  cp "$facecap" "$out/ict-facecap/weights.csv"
  "$oris" synth --rig "$ict_rig" --weights "$out/ict-facecap/weights.csv" --out "$out/ict-facecap" --threads 2
fi

python3 - "$out/ict-facecap/capture.json" "$out/ict-facecap-$frames/capture.json" "$frames" <<'PY'
import json, os, sys
source, target, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
with open(source) as f:
    capture = json.load(f)
listed = {frame["frame"]: frame for frame in capture["frames"]}
first, n = capture["first_frame"], capture["frame_count"]
header = {k: v for k, v in capture.items() if k != "frames"}
header["frame_count"] = count
temp = target + ".tmp-%d" % os.getpid()
with open(temp, "w") as out:
    out.write(json.dumps(header, indent=1)[:-2] + ',\n "frames": [\n')
    written = 0
    for i in range(count):
        lap, at = divmod(i, n)
        source_frame = first + (at if lap % 2 == 0 else n - 1 - at)  # forward, backward, forward, ...
        frame = listed.get(source_frame)
        if frame is None:
            continue  # untracked in the source: untracked here too
        frame = dict(frame, frame=first + i)
        out.write(("  " if written == 0 else ",\n  ") + json.dumps(frame, separators=(",", ":")))
        written += 1
    out.write("\n ]\n}\n")
os.replace(temp, target)
print("%s: %d frames (%d listed), %.0f MB" % (target, count, written, os.path.getsize(target) / 1e6))
PY
