#!/usr/bin/env bash
# Proves the sharded sweep on a real Slurm scheduler: starts a one-node
# cluster on this machine (munged, slurmctld, slurmd, a generated slurm.conf
# and munge key, all under a scratch directory), submits
# scripts/slurm_bench.sh as job arrays of 4 shards of a small grasp sweep and
# a small push sweep, waits, merges the shards with `spamplan merge`, checks
# that the merged CSVs equal a single-process run (timing columns aside, with
# examples/csv_equal.rs), and stops the daemons it started.
#
#   scripts/slurm_selftest.sh          # as root on Debian 12; installs slurm-wlm and munge if missing
#
# Environment: KEEP=1 keeps the scratch directory (logs, shards, results).
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)

missing=()
for p in slurm-wlm munge; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y "${missing[@]}"
fi

WORK=$(mktemp -d /tmp/spamplan-slurm.XXXXXX)
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  sleep 1
  for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  if [ "${KEEP:-0}" != 1 ]; then rm -rf "$WORK"; else echo "selftest: kept $WORK"; fi
}
trap cleanup EXIT

say() { echo "selftest: $*"; }

# --- build once; every shard runs this binary -------------------------------
cargo build --release --quiet
cargo build --release --quiet --example csv_equal
BIN=$REPO/target/release/spamplan

# --- munge: a fresh key and a private socket ---------------------------------
mkdir -p "$WORK/munge"
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$WORK/munge/munge.key"
SOCKET=$WORK/munge/munge.socket
munged --force --key-file="$WORK/munge/munge.key" --socket="$SOCKET" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
  --seed-file="$WORK/munge/munge.seed"
PIDS+=("$(cat "$WORK/munge/munged.pid")")

# --- slurm.conf for one node: this host, all its cores -----------------------
HOST=$(hostname -s)
CPUS=$(nproc)
MEM=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))
mkdir -p "$WORK/state" "$WORK/spool"
export SLURM_CONF=$WORK/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=spamplan-selftest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=selftest Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  [ -s "$WORK/slurmctld.pid" ] && [ -s "$WORK/slurmd.pid" ] && break
  sleep 0.5
done
PIDS+=("$(cat "$WORK/slurmctld.pid")" "$(cat "$WORK/slurmd.pid")")
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -Eq '^idle' && break
  sleep 1
done
sinfo -h -o %T | grep -Eq '^idle' || { cat "$WORK/slurmctld.log" "$WORK/slurmd.log" >&2; echo "selftest: the node never came up" >&2; exit 1; }
say "one-node cluster up: $HOST, $CPUS CPU(s)"

# --- the sweeps: 4 shards each on Slurm, and one single-process run ----------
GRASP_EXTRA="--objects stapler,jug --views 1 --pose-error 0 --trials 2"
PUSH_EXTRA="--robot finger --configs N=4,nRRT --trials 2 --quick"
cd "$WORK"
mkdir -p shards
submit() { # SUITE EXTRA OUT
  SUITE=$1 EXTRA=$2 OUT=$3 SPAMPLAN=$BIN sbatch --parsable --array=0-3 \
    --cpus-per-task=1 --chdir="$WORK" "$REPO/scripts/slurm_bench.sh"
}
G=$(submit grasp "$GRASP_EXTRA" grasp_shards)
P=$(submit push "$PUSH_EXTRA" push_shards)
say "submitted job arrays $G (grasp) and $P (push), 4 tasks each"
"$BIN" bench --suite grasp --threads 1 $GRASP_EXTRA --out single_grasp > single_grasp.log 2>&1
"$BIN" bench --suite push --threads 1 $PUSH_EXTRA --out single_push > single_push.log 2>&1
say "single-process runs done"
while squeue -h -j "$G,$P" 2>/dev/null | grep -q .; do sleep 2; done
for j in "$G" "$P"; do
  for i in 0 1 2 3; do
    f=shards/slurm_${j}_$i.log
    [ -f "$f" ] || { echo "selftest: task ${j}_$i wrote no log" >&2; exit 1; }
    if grep -q "^error:" "$f"; then cat "$f" >&2; echo "selftest: task log $f has an error" >&2; exit 1; fi
  done
done
say "all 8 tasks finished"

# --- merge and compare --------------------------------------------------------
"$BIN" merge grasp_shards/shard_* --out merged_grasp > merge_grasp.log 2>&1
"$BIN" merge push_shards/shard_* --out merged_push > merge_push.log 2>&1
"$REPO/target/release/examples/csv_equal" single_grasp merged_grasp
"$REPO/target/release/examples/csv_equal" single_push merged_push
say "passed: the merged Slurm shards equal the single-process runs (timing columns aside)"
