#!/usr/bin/env bash
# Run a spamplan benchmark sweep as a SLURM job array: each array task runs a
# deterministic 1/n of the trials (`--shard i/n`), and a final step merges the
# shards into one results set identical (timing columns aside) to a
# single-machine run with the same seed.
#
#   sbatch --array=0-9 scripts/slurm_bench.sh            # 10 shards of the push suite
#   SUITE=grasp EXTRA=--full sbatch --array=0-29 scripts/slurm_bench.sh
#                                                         # the thesis's 480 grasp trials, 16 per task
#   # when all tasks are done:
#   spamplan merge shards/shard_* --out results
#
# Environment: SUITE (push, grasp, physics or all; default push), SEED
# (default 1), EXTRA (more bench flags, e.g. "--full", "--objects jug,stapler",
# "--views 1,7"), OUT (default shards), SPAMPLAN (a built spamplan binary to
# run instead of `cargo run --release --`). The array size is taken from SLURM.
# Every task must get the same SEED and EXTRA: the shards split one sweep.
# merge also rewrites summary.md and meta.json in the merged directory.
#SBATCH --job-name=spamplan
#SBATCH --cpus-per-task=2
#SBATCH --time=12:00:00
#SBATCH --output=shards/slurm_%A_%a.log
set -euo pipefail

SUITE=${SUITE:-push}
SEED=${SEED:-1}
OUT=${OUT:-shards}
: "${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array=0-(n-1)}"
N=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}
I=$SLURM_ARRAY_TASK_ID

mkdir -p "$OUT/shard_$I"
# --resume makes a re-queued task continue where it stopped.
if [ -n "${SPAMPLAN:-}" ]; then run=("$SPAMPLAN"); else run=(cargo run --release --); fi
"${run[@]}" bench --suite "$SUITE" --seed "$SEED" \
  --threads "${SLURM_CPUS_PER_TASK:-2}" --shard "$I/$N" --resume \
  --out "$OUT/shard_$I" ${EXTRA:-}
