#!/usr/bin/env bash
# farm.submit_usage: tools/oris-slurm-submit's interface without a cluster or data: --help, usage errors
# (exit 2), input errors (exit 1, naming the file and field), the chunks --dry-run cuts from a capture's
# first_frame and frame_count, and a clear error where sbatch is missing.
#
# usage: tests/farm/submit_usage_test.sh ORIS
set -euo pipefail
oris="${1:?usage: submit_usage_test.sh ORIS}"
submit="$(cd "$(dirname "$0")/../.." && pwd)/tools/oris-slurm-submit"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# expect STATUS TEXT ARGS...: runs the script, checks its exit status and that TEXT is in its output.
expect() {
  local want="$1" text="$2" rc=0
  shift 2
  "$submit" "$@" >"$tmp/out" 2>&1 || rc=$?
  [ "$rc" -eq "$want" ] || fail "exit $rc (expected $want) for: $* -> $(cat "$tmp/out")"
  grep -qF -- "$text" "$tmp/out" || fail "no '$text' in the output of: $* -> $(cat "$tmp/out")"
}

echo '{"format": "oris.capture", "version": 1, "fps": 30.0, "first_frame": 1001, "frame_count": 120, "cameras": [], "frames": []}' \
  >"$tmp/shot.capture.json"
echo '{"format": "oris.rig_description"}' >"$tmp/rig.rig.json"
shot=(--rig "$tmp/rig.rig.json" --capture "$tmp/shot.capture.json" --out "$tmp/shot.glb" --oris "$oris")

expect 0 "--rerun TASKS" --help
expect 0 "--chunk-size N" --help
expect 2 "--rig is required" --capture "$tmp/shot.capture.json" --out "$tmp/shot.glb"
expect 2 "unknown option '--chunks'" "${shot[@]}" --chunks 5
expect 2 "--chunk-size must be a whole number >= 1, got '0'" "${shot[@]}" --chunk-size 0
expect 2 "--pre-roll must be a whole number >= 0, got '-1'" "${shot[@]}" --pre-roll -1
expect 2 "--threads must be a whole number >= 1" "${shot[@]}" --threads two
expect 2 "--merge-codec must be pca_residual or raw" "${shot[@]}" --merge-codec zstd
expect 2 "solve flag '--frames' after -- is set by the farm itself" "${shot[@]}" -- --frames 1001-1010
expect 2 "--chunk-size needs a value" "${shot[@]}" --chunk-size
expect 2 "--rerun needs --work-dir" --rerun 3
expect 2 "--rerun takes the shot from --work-dir; it does not take --rig" --rerun 3 --work-dir "$tmp" --rig x
expect 1 "$tmp/nothing.json: capture not found (--capture)" --rig "$tmp/rig.rig.json" --capture "$tmp/nothing.json" --out "$tmp/o.glb"
expect 1 "$tmp/nothing: not an executable (--oris)" "${shot[@]/$oris/$tmp/nothing}"
expect 1 "$tmp/plan.sh: not found" --rerun 3 --work-dir "$tmp"
echo '{"first_frame": 1001}' >"$tmp/partial.json"
expect 1 "partial.json: first_frame, frame_count: expected whole numbers" --rig "$tmp/rig.rig.json" \
  --capture "$tmp/partial.json" --out "$tmp/o.glb" --oris "$oris" --dry-run
echo 'frame,jawOpen' >"$tmp/weights.csv"
expect 1 "weights.csv: not a JSON capture" --rig "$tmp/rig.rig.json" --capture "$tmp/weights.csv" --out "$tmp/o.glb" \
  --oris "$oris" --dry-run
expect 1 "--frames: a range A <= B within the capture's frames 1001..1120, got 990-1010" "${shot[@]}" --frames 990-1010 --dry-run

# The chunks: 120 frames from 1001 in chunks of 50 -> 1001-1050, 1051-1100, 1101-1120.
expect 0 "3 chunks of up to 50 (pre-roll 10)" "${shot[@]}" --dry-run
for line in "task 0: frames 1001-1050" "task 1: frames 1051-1100" "task 2: frames 1101-1120" "--array=0-2" \
            "--cpus-per-task=1"; do
  grep -qF -- "$line" "$tmp/out" || fail "--dry-run: no '$line' in $(cat "$tmp/out")"
done
expect 0 "task 1: frames 1041-1080" "${shot[@]}" --dry-run --chunk-size 40 --frames 1001-1100 --threads 4 --partition night
for line in "task 2: frames 1081-1100" "--array=0-2" "--cpus-per-task=4" "--partition=night"; do
  grep -qF -- "$line" "$tmp/out" || fail "--dry-run: no '$line' in $(cat "$tmp/out")"
done
[ ! -e "$tmp/shot.farm" ] || fail "--dry-run wrote $tmp/shot.farm"

# No sbatch on PATH: a clear error before anything is written.
mkdir "$tmp/bin"
for cmd in jq basename dirname mkdir date mv cat sort paste; do ln -s "$(command -v "$cmd")" "$tmp/bin/$cmd"; done
rc=0
PATH="$tmp/bin" "$BASH" "$submit" "${shot[@]}" >"$tmp/out" 2>&1 || rc=$?
[ "$rc" -eq 1 ] && grep -qF "sbatch not found" "$tmp/out" || fail "without sbatch: exit $rc, $(cat "$tmp/out")"
[ ! -e "$tmp/shot.farm" ] || fail "without sbatch it wrote $tmp/shot.farm"

# A submission and its re-runs against stub sbatch / squeue / scancel that record their calls
# ($STUBS/calls), number jobs from 101 and report as queued the ids listed in $STUBS/queued.
export STUBS="$tmp/stubs"
mkdir "$STUBS"
cat >"$STUBS/sbatch" <<'EOF'
#!/usr/bin/env bash
n=$(($(cat "$STUBS/next" 2>/dev/null || echo 100) + 1))
echo "$n" >"$STUBS/next"
echo "sbatch $*" >>"$STUBS/calls"
echo "$n"
EOF
cat >"$STUBS/squeue" <<'EOF'
#!/usr/bin/env bash
while [ $# -gt 0 ]; do
  [ "$1" = -j ] && grep -qx "$2" "$STUBS/queued" 2>/dev/null && echo "$2"
  shift
done
exit 0
EOF
cat >"$STUBS/scancel" <<'EOF'
#!/usr/bin/env bash
echo "scancel $*" >>"$STUBS/calls"
EOF
cat >"$STUBS/fake-oris" <<'EOF'
#!/usr/bin/env bash
echo "$*" >"$STUBS/oris-args"
EOF
chmod +x "$STUBS"/*
export PATH="$STUBS:$PATH"
work="$tmp/shot.farm"
called() { grep -q -- "$1" "$STUBS/calls" || fail "no call matching '$1' in: $(cat "$STUBS/calls")"; }

expect 0 "merge job 102 (--dependency=afterok:101)" "${shot[@]/$oris/$STUBS/fake-oris}" --pc2 "$tmp/shot.pc2" \
  -- --no-contours --smooth 0.5
called "^sbatch .*--array=0-2 .*$work/solve_chunk.sh\$"
called "^sbatch .*--dependency=afterok:101 .*$work/merge.sh\$"
# The array task script: task 1 solves frames 1051-1100 with the pre-roll, raw correctives, its PC2 and the
# flags after --.
SLURM_ARRAY_TASK_ID=1 bash "$work/solve_chunk.sh" >/dev/null
for want in "solve --rig $tmp/rig.rig.json --capture $tmp/shot.capture.json --out $work/chunks/chunk_0001.glb" \
            "--frames 1051-1100 --pre-roll 10 --corrective-codec raw --no-portable" "--threads 1 --quiet" \
            "--pc2 $work/chunks/chunk_0001.pc2 --no-contours --smooth 0.5"; do
  grep -qF -- "$want" "$STUBS/oris-args" || fail "task 1 ran oris without '$want': $(cat "$STUBS/oris-args")"
done
touch "$work/chunks/chunk_0000.glb" "$work/chunks/chunk_0000.pc2" "$work/chunks/chunk_0002.glb"
expect 1 "holds chunks of an earlier submission" "${shot[@]/$oris/$STUBS/fake-oris}" --work-dir "$work"

# Task 0 is complete, task 1 has nothing, task 2 lacks its PC2: `missing` re-runs 1 and 2.
expect 0 "solve job 103 (array 1,2)" --rerun missing --work-dir "$work"
called "^sbatch .*--array=1,2 .*$work/solve_chunk.sh\$"
called "^sbatch .*--dependency=afterok:103 .*$work/merge.sh\$"
# With array 103 and merge 104 still queued: the new merge also waits for 103, and 104 is cancelled.
printf '103\n104\n' >"$STUBS/queued"
expect 0 "merge job 106 (--dependency=afterok:105,afterany:103)" --rerun 1 --work-dir "$work" --partition night
called "^scancel 104\$"
called "^sbatch .*--array=1 --cpus-per-task=1 .*--partition=night .*$work/solve_chunk.sh\$"
expect 1 "--rerun missing: solve job 103 of this shot is still queued" --rerun missing --work-dir "$work"
expect 2 "--rerun: task 3 does not exist (the shot has tasks 0-2)" --rerun 0,3 --work-dir "$work"
expect 2 "--rerun expects task ids like 3 or 1,4-6, or missing" --rerun all --work-dir "$work"
: >"$STUBS/queued"
touch "$work/chunks/chunk_0001.glb" "$work/chunks/chunk_0001.pc2" "$work/chunks/chunk_0002.pc2"
expect 0 "nothing to re-run" --rerun missing --work-dir "$work"
echo "oris-slurm-submit: usage, errors, chunking, job scripts and re-runs as documented"
