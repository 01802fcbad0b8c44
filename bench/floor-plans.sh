#!/usr/bin/env bash
# Plans the synthetic floors of configs/maps (README, "Maps") with random starts and prints one
# Markdown row per map, seed and planner:
# | map | robots | seed | planner | ratio | rounding limit | bound | plan s |
# (bound: plan.json's bound.ratio, what no plan can beat). A 0.5 m tool, a 0.25 m radius, 2 threads.
# usage: bench/floor-plans.sh PLANNERS SEEDS [DODGE_BINARY]   e.g. bench/floor-plans.sh darp,dodge 1-8
# The warehouse is generated first when missing (configs/maps/make-floor.py). Extra `dodge plan`
# options come from DODGE_PLAN_ARGS (e.g. "--darp-own").
set -euo pipefail
planners=$1 seeds=$2
dodge=${3:-build/release/cli/dodge}
[ -f configs/maps/warehouse.yaml ] || python3 configs/maps/make-floor.py warehouse
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "| map | robots | seed | planner | ratio | rounding limit | bound | plan s |"
echo "|---|---:|---:|---|---:|---:|---:|---:|"
for map in depot:8 warehouse:12; do
  name=${map%:*} robots=${map#*:}
  for seed in $(seq "${seeds%-*}" "${seeds#*-}"); do
    for p in ${planners//,/ }; do
      # shellcheck disable=SC2086  # DODGE_PLAN_ARGS is a list of options
      row=$("$dodge" plan --map "configs/maps/$name.yaml" --robots "$robots" --seed "$seed" --planner "$p" \
        --threads 2 --tool-width 0.5 --robot-radius 0.25 --out "$out" ${DODGE_PLAN_ARGS:-} 2>/dev/null |
        awk -F'|' -v p="$p" '$2 == " "p" " { gsub(/ /, ""); print $7, $10 }')
      read -r ratio seconds <<<"$row"
      # The rounding limit ceil(F / m) / (F / m) over the reachable cells, and the bound.
      read -r limit bound < <(python3 -c "
import json, math, sys
p = json.load(open(sys.argv[1])); f = p['metrics']['coverable_cells']; m = p['metrics']['robots']
print('%.4f %.4f' % (math.ceil(f / m) / (f / m), p['bound']['ratio']))" "$out")
      echo "| $name | $robots | $seed | $p | $ratio | $limit | $bound | $seconds |"
    done
  done
done
