#!/bin/bash
# Best-known objective values of the 32 paper presets, for `dobtc bench` section 4: the best
# feasible cost of `dobtc tune PRESET --budget $BUDGET --seed S` over the seeds $SEEDS
# (default: 10x the default budget, 3 seeds). Writes results/best-known.csv (atomically).
# Runs are kept in $WORK (default runs/best-known) and not repeated, so the script can be
# stopped and resumed, or run seed by seed (SEEDS="1" first, then SEEDS="1 2 3").
#
#   BUDGET=30000 SEEDS="1 2 3" DOBTC=./build/dobtc bench/best-known.sh
# RUN=0 only collects the runs already in $WORK (presets without one are left out).
set -euo pipefail
cd "$(dirname "$0")/.."
DOBTC=${DOBTC:-./build/dobtc}
BUDGET=${BUDGET:-30000}
SEEDS=${SEEDS:-"1 2 3"}
WORK=${WORK:-runs/best-known}
PRESETS=${PRESETS:-$(ls problems/paper/*.toml | xargs -n1 basename | sed 's/\.toml$//')}
for p in $PRESETS; do
  [ "${RUN:-1}" = 0 ] && break
  for s in $SEEDS; do
    out="$WORK/$p-b$BUDGET-s$s"
    [ -f "$out/summary.json" ] && continue
    "$DOBTC" tune "problems/paper/$p.toml" --budget "$BUDGET" --seed "$s" --quiet --out "$out" \
      > /dev/null || true   # exit 1 (nothing feasible) still writes summary.json
  done
done
tmp=$(mktemp results/best-known.csv.XXXXXX)
{
  echo "# made by: BUDGET=$BUDGET SEEDS=\"$SEEDS\" bench/best-known.sh (dobtc tune problems/paper/<preset>.toml --budget $BUDGET --seed S for each seed; best feasible cost over the seeds), commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "preset,best_cost,budget,seeds_run,best_seed"
  for p in $PRESETS; do
    best=""; bseed=""; ran=""
    for s in $SEEDS; do
      f="$WORK/$p-b$BUDGET-s$s/summary.json"
      [ -f "$f" ] || continue
      ran="$ran $s"
      c=$(python3 -c "import json,sys; j=json.load(open('$f')); print(j['tuned']['cost'] if j['found_feasible'] else 'inf')")
      if [ "$c" != inf ] && { [ -z "$best" ] || python3 -c "import sys; sys.exit(0 if $c < $best else 1)"; }; then
        best=$c; bseed=$s
      fi
    done
    [ -n "$ran" ] && echo "$p,${best:-inf},$BUDGET,${ran# },$bseed"
  done
} > "$tmp"
mv "$tmp" results/best-known.csv
echo "wrote results/best-known.csv"
