#!/usr/bin/env bash
# Measures the solver's fidelity on a synthetic case (scripts/make-bench-cases.sh) and prints the
# tables of docs/benchmarks.md (markdown): in the rig's own subspace; out of it (the 8 mouth shapes
# of $excluded left out of the solve) as the paper's figure 4; sliding against fixed contours on the
# lip-roll frames; held-out markers. Every number comes from `oris eval` (mm) and `oris solve --report` (px).
#
# usage: scripts/measure-solve.sh CASE_DIR RIG.rig.json [BUILD_DIR] [WORK_DIR]
#   CASE_DIR holds capture.json, truth.pc2, truth_weights.csv (oris synth); needs python3.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
case_dir="${1:?usage: scripts/measure-solve.sh CASE_DIR RIG.rig.json [BUILD_DIR] [WORK_DIR]}"
rig="${2:?usage: scripts/measure-solve.sh CASE_DIR RIG.rig.json [BUILD_DIR] [WORK_DIR]}"
build="${3:-$here/build/release}"
work="${4:-$case_dir/solves}"
oris="$build/importer/oris"
[ -x "$oris" ] || { echo "error: $oris not found (build first)" >&2; exit 1; }
mkdir -p "$work"
excluded="mouthRollUpper,mouthRollLower,mouthFunnel,mouthPucker,mouthPress_L,mouthPress_R,mouthShrugUpper,mouthShrugLower"

# solve NAME FLAGS...: solve, then eval into $work/NAME.{glb,pc2,report.json,metrics.json}
solve() {
  local name="$1"; shift
  "$oris" solve --rig "$rig" --capture "$case_dir/capture.json" --out "$work/$name.glb" --pc2 "$work/$name.pc2" \
    --report "$work/$name.report.json" --quiet "$@"
  "$oris" eval --rig "$rig" --truth "$case_dir/truth.pc2" --solved "$work/$name.pc2" --out "$work/$name.metrics.json" \
    > /dev/null
}

solve in-markers --no-contours --no-correctives
solve in-fit --no-correctives
solve in-full
solve out-markers --no-contours --no-correctives --exclude-shapes "$excluded"
solve out-fit --no-correctives --exclude-shapes "$excluded"
solve out-full --exclude-shapes "$excluded"
solve out-fixed --fixed-contours --exclude-shapes "$excluded"
solve in-fixed --fixed-contours --no-correctives
solve hold-fit --no-correctives --holdout-markers 10
solve hold-full --holdout-markers 10

python3 - "$work" "$case_dir/truth_weights.csv" <<'EOF'
import csv, json, sys
work, truth_csv = sys.argv[1], sys.argv[2]
def metrics(name): return json.load(open(f"{work}/{name}.metrics.json"))
def report(name): return json.load(open(f"{work}/{name}.report.json"))
def row(label, name, regions=("face", "mouth", "eyes")):
    m = metrics(name)["regions"]
    cells = []
    for r in regions:
        cells += [f"{m[r]['mean_mm']:.3f}", f"{m[r]['p99_mm']:.3f}", f"{m[r]['max_mm']:.3f}"]
    rep = report(name)
    lips = rep["residuals"]["final"]["lip_curves_px"]["rms"]
    markers = rep["residuals"]["final"]["markers_px"]["rms"]
    ms = rep["ms_per_frame"]["total"]
    print(f"| {label} | " + " | ".join(cells) + f" | {markers:.3f} | {lips:.3f} | {ms:.1f} |")
head = "| solve | face mean | face p99 | face max | mouth mean | mouth p99 | mouth max | eyes mean | eyes p99 | eyes max | markers RMS px | inner-lip RMS px | ms/frame |"
sep = "|---" * 13 + "|"
print("### In the rig's own subspace (solve rig = truth rig), mm\n")
print(head); print(sep)
row("markers only (`--no-contours --no-correctives`)", "in-markers")
row("blendshapes + contours (`--no-correctives`)", "in-fit")
row("+ correctives (default)", "in-full")
print("\n### Out of subspace: 8 mouth shapes excluded from the solve, truth made with all (figure 4), mm\n")
print(head); print(sep)
row("blendshapes only (`--no-contours --no-correctives`)", "out-markers")
row("blendshapes + contours (`--no-correctives`)", "out-fit")
row("+ correctives (default)", "out-full")
fit, full = metrics("out-fit")["regions"]["mouth"]["mean_mm"], metrics("out-full")["regions"]["mouth"]["mean_mm"]
print(f"\nCorrectives cut the mouth mean error {fit / full:.2f}x against blendshapes + contours.")

# Lip-roll frames: the truth's mouthRollUpper or mouthRollLower above 0.3.
rows = list(csv.DictReader(open(truth_csv)))
roll = [int(r["frame"]) for r in rows if max(float(r.get("mouthRollUpper", 0)), float(r.get("mouthRollLower", 0))) > 0.3]
print(f"\n### Sliding against fixed contours on the {len(roll)} lip-roll frames (mouthRoll > 0.3), mouth, mm\n")
print("| solve | sliding mean | sliding worst frame mean | fixed mean | fixed worst frame mean |")
print("|---|---|---|---|---|")
def roll_stats(name):
    frames = {f["frame"]: f for f in metrics(name)["frames"]}
    means = [frames[f]["mouth"]["mean_mm"] for f in roll if f in frames]
    return (sum(means) / len(means), max(means)) if means else (float("nan"), float("nan"))
for label, sliding, fixed in (("in subspace, step 1", "in-fit", "in-fixed"), ("out of subspace, both steps", "out-full", "out-fixed")):
    s, f = roll_stats(sliding), roll_stats(fixed)
    print(f"| {label} | {s[0]:.3f} | {s[1]:.3f} | {f[0]:.3f} | {f[1]:.3f} |")

print("\n### Held-out markers (`--holdout-markers 10`: withheld from the solve), reprojection px\n")
print("| solve | held-out RMS px | held-out max px | used markers RMS px |")
print("|---|---|---|---|")
for label, name in (("blendshapes + contours", "hold-fit"), ("+ correctives", "hold-full")):
    r = report(name)["residuals"]["final"]
    print(f"| {label} | {r['holdout_px']['rms']:.3f} | {r['holdout_px']['max']:.3f} | {r['markers_px']['rms']:.3f} |")
EOF
