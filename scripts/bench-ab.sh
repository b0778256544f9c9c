#!/usr/bin/env bash
# Before/after timing on a shared machine: runs each oris_bench binary in turn, ROUNDS times, 5
# repetitions a run, and prints the min and median of every repetition's real time per binary (the
# host's load only ever adds time, so the minimum is the steadier number; alternating spreads the load
# over both). ORIS_ICT_RIG as for oris_bench.
#   scripts/bench-ab.sh 'BM_Runtime_EvaluateFrame/ict$' 3 old/bench/oris_bench build/lead/bench/oris_bench
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 FILTER ROUNDS ORIS_BENCH..." >&2
  exit 2
fi
filter=$1
rounds=$2
shift 2
declare -A times
for _ in $(seq "$rounds"); do
  for bench in "$@"; do
    run=$("$bench" --benchmark_filter="$filter" --benchmark_repetitions=5 2>/dev/null |
          awk '/^BM/ && $1 !~ /_(mean|median|stddev|cv)$/ {print $2}')
    times[$bench]="${times[$bench]:-} $run"
  done
done
for bench in "$@"; do
  echo "$bench: $(echo ${times[$bench]} | tr ' ' '\n' | sort -n |
                  awk '{t[NR] = $1} END {printf "min %s median %s of %d runs", t[1], t[int((NR + 1) / 2)], NR}')"
done
