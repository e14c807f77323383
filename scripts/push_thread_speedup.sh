#!/usr/bin/env bash
# The push planner's 2-thread speed-up on the thesis example (N = 8,
# --perturb 0, seeds 1-5), next to what MuJoCo itself reaches on the same
# machine at the same moment: each seed plans at 1 and then 2 threads, and
# each run ends with `mujoco-testspeed` on the same scene at its thread
# count. Writes the table and its summary to stdout
# (results/push_thread_speedup.txt). The VM's speed drifts by tens of per
# cent between runs, so ROUNDS rounds (default 2) run one after the other.
#
#   scripts/push_thread_speedup.sh [ROUNDS] [BINARY]   (default 2, target/release/spamplan)
#   scripts/push_thread_speedup.sh --summary FILE      (the summary lines of a written table)
#
# Columns: planning time at 1 and 2 threads and their ratio (the speed-up);
# testspeed steps/s at 1 and 2 threads and their ratio (the engine's own
# scaling here); the speed-up over the engine's scaling (the planner's
# parallel efficiency); and the 2-worker bound the candidate batches allow
# (steps over the batches' length on two workers; machine-independent).
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-2}
bin=${2:-target/release/spamplan}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

field() { # field FILE PATTERN AWK-COLUMN
  grep -E "$2" "$1" | head -1 | awk "{print \$$3}" | tr -d '×'
}

# median of the numbers on stdin
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
range() { sort -g | awk 'NR == 1 {lo = $1} {hi = $1} END {printf "%s-%s", lo, hi}'; }

# The summary over every pair of the table.
summary() {
  local n sp ts ef t2 sum bound
  n=$(wc -l <"$table")
  sp=$(awk '{print $4}' "$table" | median)
  ts=$(awk '{print $7}' "$table" | median)
  ef=$(awk '{print $8}' "$table" | median)
  t2=$(awk '{print $3}' "$table" | median)
  sum=$(awk '{a += $2; b += $3} END {printf "%.3f", a / b}' "$table")
  bound=$(awk '{print $9}' "$table" | range)
  echo "# $n pairs: speed-up median ${sp}x ($(awk '{print $4}' "$table" | range)), summed ${sum}x;" \
    "mujoco-testspeed's own 1->2 thread scaling in the same runs median ${ts}x ($(awk '{print $7}' "$table" | range));" \
    "efficiency median $ef; 2-worker bound of the batches ${bound}x"
  echo "# 2-thread planning time median $t2 s ($(awk '{print $3}' "$table" | range) s); mujoco-testspeed at 2 threads median $(awk '{print $6}' "$table" | median) steps/s ($(awk '{print $6}' "$table" | range)); nodes identical at both thread counts (checked per seed)"
}

if [ "$rounds" = "--summary" ]; then
  grep -E '^[0-9]' "$bin" >"$scratch/table"
  table="$scratch/table"
  summary
  exit 0
fi

printf '# %s push --thesis-example --seed S --threads T --perturb 0 (T = 1 then 2, S = 1..5; %s, %s cores)\n' \
  "$bin" "$(git rev-parse --short=12 HEAD)" "$(nproc)"
printf '%-5s %9s %9s %8s %11s %11s %8s %10s %8s\n' \
  seed t1_s t2_s speedup ts1_steps_s ts2_steps_s ts_scale efficiency bound
table="$scratch/table"
for round in $(seq "$rounds"); do
for s in 1 2 3 4 5; do
  for t in 1 2; do
    "$bin" push --thesis-example --seed "$s" --threads "$t" --perturb 0 \
      --out "$scratch/s${s}_t$t" >"$scratch/s${s}_t$t.log" 2>/dev/null
  done
  t1=$(field "$scratch/s${s}_t1.log" '^planning time' 3)
  t2=$(field "$scratch/s${s}_t2.log" '^planning time' 3)
  ts1=$(field "$scratch/s${s}_t1.log" '^testspeed' 2)
  ts2=$(field "$scratch/s${s}_t2.log" '^testspeed' 2)
  bound=$(field "$scratch/s${s}_t2.log" '^2-worker bound' 3)
  n1=$(field "$scratch/s${s}_t1.log" '^nodes' 2)
  n2=$(field "$scratch/s${s}_t2.log" '^nodes' 2)
  [ "$n1" = "$n2" ] || { echo "seed $s: nodes differ between thread counts ($n1 vs $n2)" >&2; exit 1; }
  awk -v s="$s" -v t1="$t1" -v t2="$t2" -v a="$ts1" -v b="$ts2" -v bound="$bound" 'BEGIN {
    printf "%-5s %9.2f %9.2f %8.3f %11.0f %11.0f %8.3f %10.3f %8s\n",
      s, t1, t2, t1 / t2, a, b, b / a, (t1 / t2) / (b / a), bound }' | tee -a "$table"
done
done
summary
