#!/usr/bin/env bash
# The farm test's shot: ict-facecap, the facecap performance (ORIS_DATA_DIR/facecap/derived/
# facecap_weights_frames.csv, 335 frames) synthesized on the ICT rig through the default helmet cameras,
# as scripts/make-bench-cases.sh makes it. Writes OUT_DIR/capture.json (and truth_weights.csv); kept as
# long as the oris executable, the rig description and the weights are unchanged.
# Without the data it says SKIPPED and succeeds, unless ORIS_REQUIRE_DATA=1, where it fails.
#
# usage: tests/farm/make_ict_facecap_capture.sh ORIS RIG.rig.json OUT_DIR
set -euo pipefail
oris="${1:?usage: make_ict_facecap_capture.sh ORIS RIG.rig.json OUT_DIR}"
rig="${2:?usage: make_ict_facecap_capture.sh ORIS RIG.rig.json OUT_DIR}"
out="${3:?usage: make_ict_facecap_capture.sh ORIS RIG.rig.json OUT_DIR}"
data="${ORIS_DATA_DIR:-${ORIS_DEFAULT_DATA_DIR:-}}"
weights="$data/facecap/derived/facecap_weights_frames.csv"

for f in "$rig" "$weights"; do
  if [ ! -f "$f" ]; then
    if [ "${ORIS_REQUIRE_DATA:-}" = "1" ]; then
      echo "ORIS_REQUIRE_DATA=1 but $f is missing (the ICT rig comes from ctest -R 'data\\.', the weights from ORIS_DATA_DIR)" >&2
      exit 1
    fi
    echo "SKIPPED: $f not found; the ict-facecap capture is not made"
    exit 0
  fi
done

# Kept while its inputs hash the same (data.ict_annotate rewrites the rig description on every run, so
# file times do not tell).
inputs="$(cat "$oris" "$rig" "$weights" | sha256sum | cut -d' ' -f1)"
if [ -f "$out/capture.json" ] && [ "$(cat "$out/inputs.sha256" 2>/dev/null || true)" = "$inputs" ]; then
  echo "$out/capture.json is up to date"
  exit 0
fi
rm -rf "$out.tmp"
"$oris" synth --rig "$rig" --weights "$weights" --out "$out.tmp" --quiet
rm -f "$out.tmp/truth.pc2"  # 107 MB the farm test does not read
echo "$inputs" >"$out.tmp/inputs.sha256"
rm -rf "$out"
mv "$out.tmp" "$out"
echo "wrote $out/capture.json"
