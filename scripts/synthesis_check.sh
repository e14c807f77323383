#!/usr/bin/env bash
# Regenerates results/synthesis/: `spamplan object grasp` on each shipped
# object (seed 1, its log in synthesis_log.txt), then the independent check
# of issue 15's acceptance in check_views0.txt: each synthesized grasp file
# beside a copy of its MJCF, and for seeds 1..10
# `spamplan grasp --object COPY/NAME.xml --views 0 --strategy elementary`,
# counting the thesis's success (converged to the target grasp and lifted).
#
#   scripts/synthesis_check.sh                     # the shipped four, ~25 min on 2 cores
#   OBJECTS=coke_bottle OUT=/tmp/syn scripts/synthesis_check.sh   # one object, elsewhere
#
# Environment: SPAMPLAN (binary, default target/release/spamplan, built if
# missing), OUT (default results/synthesis), OBJECTS, SEEDS (default 10).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${SPAMPLAN:-target/release/spamplan}
OUT=${OUT:-results/synthesis}
OBJECTS=${OBJECTS:-jug coke_bottle spray_bottle stapler}
SEEDS=${SEEDS:-10}
if [ ! -x "$BIN" ]; then
  cargo build --release --bin spamplan
fi
mkdir -p "$OUT"
LOG="$OUT/synthesis_log.txt"
CHECK="$OUT/check_views0.txt"
COPY=$(mktemp -d /tmp/spamplan-synthesis.XXXXXX)
trap 'rm -rf "$COPY"' EXIT

echo "# scripts/synthesis_check.sh, OBJECTS=\"$OBJECTS\": spamplan object grasp NAME --seed 1 --out $OUT/NAME.grasp.toml --force" >"$LOG"
echo "# Each synthesized file copied beside a copy of its MJCF (mjcf/objects/NAME.xml), then for seed in 1..$SEEDS: spamplan grasp --object COPY/NAME.xml --views 0 --strategy elementary --seed SEED; counted: 'ELEMENTARY SUCCESS' (converged and lifted)." >"$CHECK"

for o in $OBJECTS; do
  echo "== $o (started $(date -u +%H:%M:%S), commit $(git rev-parse --short HEAD))" | tee -a "$LOG"
  "$BIN" object grasp "$o" --seed 1 --out "$OUT/$o.grasp.toml" --force | tee -a "$LOG"
done

for o in $OBJECTS; do
  cp "mjcf/objects/$o.xml" "$COPY/$o.xml"
  cp "$OUT/$o.grasp.toml" "$COPY/$o.grasp.toml"
  ok=0
  failed=()
  for s in $(seq 1 "$SEEDS"); do
    if "$BIN" grasp --object "$COPY/$o.xml" --views 0 --strategy elementary --seed "$s" |
      grep -q '^ELEMENTARY SUCCESS'; then
      ok=$((ok + 1))
    else
      failed+=("$s")
    fi
  done
  echo "$o: ELEMENTARY success $ok/$SEEDS (spamplan grasp --object <copy>/$o.xml --views 0 --strategy elementary --seed 1..$SEEDS; failed seeds: ${failed[*]:-none})" |
    tee -a "$CHECK"
done
