#!/usr/bin/env bash
# DARP's variants on the terrains where this project's DARP once stopped short of the reference
# (issue 19) and a 98x98 series; one Markdown row per terrain, team and variant:
# | terrain | robots | variant | ratio | rounding limit | plan s |
# usage: bench/darp-terrains.sh [VARIANTS] [DODGE_BINARY]   (VARIANTS default dodge,reference,geodesic)
set -euo pipefail
variants=${1:-dodge,reference,geodesic}
dodge=${2:-build/release/cli/dodge}
cases="49x49:29/20 49x49:14/20 49x49:8/20 49x49:1/20 49x49:40/20 49x49:40/14 49x49:55/20
98x98:1/20 98x98:2/20 98x98:3/20 98x98:4/20 98x98:5/20"
echo "| terrain | robots | variant | ratio | rounding limit | plan s |"
echo "|---|---:|---|---:|---:|---:|"
for c in $cases; do
  terrain=${c%/*} robots=${c#*/} seed=${terrain#*:}
  for v in ${variants//,/ }; do
    "$dodge" plan --terrain "$terrain" --robots "$robots" --planner darp --darp-variant "$v" --seed "$seed" |
      awk -F'|' -v t="$terrain" -v m="$robots" -v v="$v" '$2 == " darp " {
        gsub(/ /, ""); ideal = $4; max = $5
        # Path lengths are 4 mini-cells per cell: the limit is ceil(F / m) cells against F / m.
        limit = (int(ideal / 4) == ideal / 4 ? ideal : (int(ideal / 4) + 1) * 4) / ideal
        printf "| %s | %s | %s | %.4f | %.4f | %s |\n", t, m, v, $7, limit, $10 }'
  done
done
