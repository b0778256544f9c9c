#!/usr/bin/env bash
# farm.slurm_ict_facecap: tools/oris-slurm-submit on a real Slurm cluster (docs/farm.md).
#
# Starts a single-node cluster on loopback in a temporary folder (munged with its own key and socket,
# slurmctld and slurmd as the current user, no cgroups, no accounting), submits the ict-facecap shot in
# chunks of 50 frames with a pre-roll of 10 through an `oris` wrapper that fails task 3 once (a node
# dying), and checks that
#   - the other tasks write their chunks, task 3 writes none, and the merge never runs;
#   - `--rerun 3` solves task 3 alone (the other chunks are not touched) and the merge then runs;
#   - the merged clip, PC2 and weights CSV equal a whole-shot `oris solve` of the same capture: weights
#     within 1e-6, meshes within 1e-6 m (tests/farm/farm_compare_main.cpp).
# The cluster is stopped and the folder removed on exit (ORIS_FARM_KEEP=1 keeps the folder).
# Without the data it says SKIPPED and passes, unless ORIS_REQUIRE_DATA=1, where it fails.
#
# usage: tests/farm/slurm_ict_facecap.sh ORIS ORIS_FARM_COMPARE RIG.rig.json CAPTURE.json
set -euo pipefail
usage="usage: slurm_ict_facecap.sh ORIS ORIS_FARM_COMPARE RIG.rig.json CAPTURE.json"
oris="${1:?$usage}" compare="${2:?$usage}" rig="${3:?$usage}" capture="${4:?$usage}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
case "$oris" in /*) ;; *) oris="$PWD/$oris" ;; esac  # the jobs run it from their own working folder
submit="$here/tools/oris-slurm-submit"
chunk_size=50
failing_task=3
start_s=$SECONDS

say() { echo "[farm $((SECONDS - start_s))s] $*"; }
fail() { echo "FAILED: $*" >&2; exit 1; }

for f in "$rig" "$capture"; do
  if [ ! -f "$f" ]; then
    [ "${ORIS_REQUIRE_DATA:-}" != "1" ] || fail "ORIS_REQUIRE_DATA=1 but $f is missing (fixtures data.ict_* and farm.ict_facecap_capture)"
    echo "SKIPPED: $f not found (needs the ICT-FaceKit and facecap data)"
    exit 0
  fi
done
for cmd in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo jq; do
  command -v "$cmd" >/dev/null 2>&1 ||
    fail "$cmd not found: the farm test needs Debian's slurm-wlm, munge and jq (scripts/install-deps.sh)"
done

# --- the cluster -----------------------------------------------------------------------------------
# A short path: munged's socket path must fit a sockaddr_un (108 bytes).
tmp="$(mktemp -d /tmp/oris-farm.XXXXXX)"
chmod 755 "$tmp"  # munged requires its socket's folder to be searchable by all
cluster="$tmp/cluster"
mkdir -p "$cluster/munge" "$cluster/state" "$cluster/spool" "$cluster/log" "$cluster/run"
chmod 755 "$cluster" "$cluster/munge"
export SLURM_CONF="$cluster/slurm.conf"
user="$(id -un)"

cluster_processes() {  # every process but this shell whose environment names this cluster's slurm.conf
  local p
  for p in /proc/[0-9]*; do
    p="${p#/proc/}"
    [ "$p" != "$$" ] && grep -qzxF "SLURM_CONF=$SLURM_CONF" "/proc/$p/environ" 2>/dev/null && echo "$p"
  done
  return 0
}

# Cancels the jobs, shuts the daemons down, then ends whatever of the cluster is left (slurmd, job steps,
# munged, the background whole-shot solve: all started with this cluster's SLURM_CONF), by pid.
stop_cluster() {
  local rc=$? pids
  if [ -f "$cluster/run/slurmctld.pid" ]; then
    scancel --user="$user" >/dev/null 2>&1 || true
    for _ in $(seq 30); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.5; done
    scontrol shutdown >/dev/null 2>&1 || true
    for _ in $(seq 20); do  # until both daemons have exited
      local alive=0 p
      for p in $(cat "$cluster"/run/*.pid 2>/dev/null || true); do kill -0 "$p" 2>/dev/null && alive=1; done
      [ "$alive" -eq 1 ] || break
      sleep 0.5
    done
  fi
  pids="$(cluster_processes)"
  # shellcheck disable=SC2086
  [ -z "$pids" ] || { kill $pids 2>/dev/null || true; sleep 1; }
  pids="$(cluster_processes)"
  # shellcheck disable=SC2086
  [ -z "$pids" ] || kill -9 $pids 2>/dev/null || true
  if [ "$rc" -ne 0 ]; then
    for log in "$cluster"/log/*.log; do [ -f "$log" ] && { echo "--- $log (last lines)"; tail -n 20 "$log"; }; done >&2
    for log in "$tmp"/work/logs/*.out; do [ -f "$log" ] && { echo "--- $log"; cat "$log"; }; done >&2
  fi
  if [ "${ORIS_FARM_KEEP:-}" = "1" ]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap stop_cluster EXIT
trap 'exit 143' TERM INT HUP  # a ctest timeout or Ctrl-C still stops the cluster

free_port() {  # a TCP port on loopback that nothing listens on
  local port
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 40000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then echo "$port"; return; fi
  done
  fail "no free TCP port found on 127.0.0.1"
}

node="$(hostname -s 2>/dev/null || uname -n)"
node="${node%%.*}"
ctld_port="$(free_port)"
slurmd_port="$(free_port)"
[ "$slurmd_port" != "$ctld_port" ] || slurmd_port=$((ctld_port + 1))

dd if=/dev/urandom of="$cluster/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$cluster/munge/munge.key"
munged --socket="$cluster/munge/munge.socket" --key-file="$cluster/munge/munge.key" \
  --pid-file="$cluster/munge/munged.pid" --log-file="$cluster/munge/munged.log" \
  --seed-file="$cluster/munge/munged.seed" || fail "munged did not start (see $cluster/munge/munged.log)"

cat >"$SLURM_CONF" <<EOF
# A one-node test cluster on loopback, run by $user (tests/farm/slurm_ict_facecap.sh).
ClusterName=orisfarm
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$cluster/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool/%n
SlurmctldPidFile=$cluster/run/slurmctld.pid
SlurmdPidFile=$cluster/run/slurmd.pid
SlurmctldLogFile=$cluster/log/slurmctld.log
SlurmdLogFile=$cluster/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SlurmdParameters=config_overrides
MailProg=/bin/true
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=farm Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -c -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -c -f "$SLURM_CONF" -N "$node" || fail "slurmd did not start"
for _ in $(seq 120); do
  state="$(sinfo -h -n "$node" -o %T 2>/dev/null || true)"
  [ "$state" = "idle" ] && break
  sleep 0.5
done
[ "$state" = "idle" ] || fail "node $node is '$state', not idle, 60 s after starting the cluster"
say "cluster up: node $node ($(nproc) CPUs), slurmctld port $ctld_port, slurmd port $slurmd_port, user $user"

# --- helpers ---------------------------------------------------------------------------------------
job_field() {  # JOB FIELD: one field of `scontrol show job` (the first task's for an array)
  scontrol -o show job "$1" 2>/dev/null | head -n 1 | tr ' ' '\n' | sed -n "s/^$2=//p"
}
wait_gone() {  # JOB...: waits until none of the jobs is pending or running (at most 10 minutes)
  for _ in $(seq 1200); do
    local busy=0 j
    for j in "$@"; do
      [ -n "$(squeue -h -j "$j" -t PENDING,RUNNING,CONFIGURING,COMPLETING 2>/dev/null)" ] && busy=1
    done
    [ $busy -eq 0 ] && return 0
    sleep 0.5
  done
  fail "jobs $* still queued after 10 minutes"
}
job_id() { sed -n "s/^$1 job \([0-9][0-9]*\) .*/\1/p"; }  # from oris-slurm-submit's output

# --- the whole-shot run, the reference (in the background while the farm runs) ---------------------
work="$tmp/work"
"$oris" solve --rig "$rig" --capture "$capture" --out "$tmp/whole.glb" --pc2 "$tmp/whole.pc2" \
  --weights-csv "$tmp/whole.csv" --corrective-codec raw --no-portable --threads 2 --quiet &
whole_pid=$!

# --- the farm: every task but one succeeds ----------------------------------------------------------
cat >"$tmp/oris-dies-once" <<EOF
#!/usr/bin/env bash
# oris, except that array task $failing_task fails the first time it runs (a node dying mid-shot).
if [ "\${SLURM_ARRAY_TASK_ID:-}" = "$failing_task" ] && mkdir "$tmp/task-$failing_task-died" 2>/dev/null; then
  echo "simulated failure of task $failing_task" >&2
  exit 1
fi
exec "$oris" "\$@"
EOF
chmod +x "$tmp/oris-dies-once"

farm_start=$SECONDS
"$submit" --rig "$rig" --capture "$capture" --out "$tmp/shot.glb" --pc2 "$tmp/shot.pc2" \
  --weights-csv "$tmp/shot.csv" --chunk-size "$chunk_size" --pre-roll 10 --partition farm \
  --oris "$tmp/oris-dies-once" --work-dir "$work" --threads 1 --merge-codec raw --merge-arg --no-portable \
  >"$tmp/submit.txt"
cat "$tmp/submit.txt"
solve_job="$(job_id solve <"$tmp/submit.txt")"
merge_job="$(job_id merge <"$tmp/submit.txt")"
[ -n "$solve_job" ] && [ -n "$merge_job" ] || fail "oris-slurm-submit printed no solve and merge job ids"

# The chunks, computed here from the capture: ceil(frame_count / 50) tasks of 50 consecutive frames.
read -r first count < <(jq -r '"\(.first_frame) \(.frame_count)"' "$capture")
tasks=$(((count + chunk_size - 1) / chunk_size))
[ "$(grep -c '^  task ' "$tmp/submit.txt")" -eq "$tasks" ] || fail "expected $tasks tasks for $count frames"
for ((t = 0; t < tasks; ++t)); do
  a=$((first + t * chunk_size)) b=$((first + t * chunk_size + chunk_size - 1))
  [ "$b" -lt $((first + count)) ] || b=$((first + count - 1))
  grep -q "^  task $t: frames $a-$b\$" "$tmp/submit.txt" || fail "task $t should solve frames $a-$b"
done

wait_gone "$solve_job"
say "first submission done: $tasks tasks in $((SECONDS - farm_start)) s"
for ((t = 0; t < tasks; ++t)); do
  chunk="$work/chunks/$(printf 'chunk_%04d' "$t").glb"
  state="$(job_field "${solve_job}_$t" JobState)"
  if [ "$t" -eq "$failing_task" ]; then
    [ "$state" = "FAILED" ] || fail "task $t: JobState $state, expected FAILED"
    [ ! -e "$chunk" ] || fail "the failed task $t left $chunk"
  else
    [ "$state" = "COMPLETED" ] || fail "task $t: JobState $state, expected COMPLETED"
    [ -f "$chunk" ] || fail "task $t wrote no $chunk"
  fi
done
for _ in $(seq 20); do  # the scheduler marks the merge's dependency as failed within a few seconds
  [ "$(job_field "$merge_job" Reason)" = "DependencyNeverSatisfied" ] && break
  sleep 0.5
done
[ "$(job_field "$merge_job" JobState)" = "PENDING" ] && [ "$(job_field "$merge_job" Reason)" = "DependencyNeverSatisfied" ] ||
  fail "merge job $merge_job: $(job_field "$merge_job" JobState) ($(job_field "$merge_job" Reason)), expected PENDING (DependencyNeverSatisfied)"
[ ! -e "$tmp/shot.glb" ] && [ ! -e "$tmp/shot.pc2" ] && [ ! -e "$tmp/shot.csv" ] || fail "a shot output exists without task $failing_task"

# --- the re-run of the failed task alone ---------------------------------------------------------------
stat -c '%n %Y %s' "$work"/chunks/* | grep -v "chunk_000$failing_task" >"$tmp/before.txt"
rerun_start=$SECONDS
"$submit" --rerun "$failing_task" --work-dir "$work" --partition farm >"$tmp/rerun.txt"
cat "$tmp/rerun.txt"
rerun_job="$(job_id solve <"$tmp/rerun.txt")"
rerun_merge="$(job_id merge <"$tmp/rerun.txt")"
[ -n "$rerun_job" ] && [ -n "$rerun_merge" ] || fail "oris-slurm-submit --rerun printed no solve and merge job ids"
grep -q "^cancelled the earlier merge job $merge_job\$" "$tmp/rerun.txt" || fail "the stale merge job $merge_job was not cancelled"
wait_gone "$rerun_job" "$rerun_merge"
say "re-run of task $failing_task and the merge done in $((SECONDS - rerun_start)) s"
[ "$(job_field "$rerun_job" ArrayTaskId)" = "$failing_task" ] || fail "the re-run array is not task $failing_task alone"
[ "$(job_field "$rerun_job" JobState)" = "COMPLETED" ] || fail "re-run task: $(job_field "$rerun_job" JobState)"
[ "$(job_field "$rerun_merge" JobState)" = "COMPLETED" ] ||
  fail "merge job $rerun_merge: $(job_field "$rerun_merge" JobState) ($(cat "$work"/logs/merge_"$rerun_merge".out 2>/dev/null))"
[ "$(find "$work/logs" -name "solve_${rerun_job}_*.out" | wc -l)" -eq 1 ] || fail "the re-run ran more than one task"
stat -c '%n %Y %s' "$work"/chunks/* | grep -v "chunk_000$failing_task" | cmp -s - "$tmp/before.txt" ||
  fail "the re-run touched chunks other than task $failing_task's"
farm_s=$((SECONDS - farm_start))

# --- the merged shot against the whole run --------------------------------------------------------------
wait "$whole_pid" || fail "the whole-shot oris solve failed"
say "farm done in $farm_s s (both submissions); comparing with the whole-shot run"
"$compare" --clips "$tmp/whole.glb" "$tmp/shot.glb" --pc2 "$tmp/whole.pc2" "$tmp/shot.pc2" \
  --weights-csv "$tmp/whole.csv" "$tmp/shot.csv" --weights-tolerance 1e-6 --mesh-tolerance-m 1e-6 ||
  fail "the merged shot differs from the whole-shot run"
say "passed: $count frames in $tasks chunks of $chunk_size, task $failing_task failed and re-ran alone"
