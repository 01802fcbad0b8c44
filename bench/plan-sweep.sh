#!/usr/bin/env bash
# Runs `dodge plan` on seeded outdoor terrains and prints one Markdown row of averages:
# | planner | size | robots | runs | ideal max | max | min | ratio mean | ratio median | ratio worst |
# | overlap rate | runs with ratio <= 1.01 | plan s median | plan s worst |
# usage: bench/plan-sweep.sh PLANNER ROBOTS SIZE FIRST_SEED LAST_SEED [DODGE_BINARY]
# e.g.   bench/plan-sweep.sh darp 20 49x49 1 35
# Extra `dodge plan` options come from DODGE_PLAN_ARGS, e.g. DODGE_PLAN_ARGS="--keep-overlap
# --no-balance" to compare policies as trained (without the overlap trim and the balance pass).
set -euo pipefail
planner=$1 robots=$2 size=$3 first=$4 last=$5
dodge=${6:-build/release/cli/dodge}
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for seed in $(seq "$first" "$last"); do
  # shellcheck disable=SC2086  # DODGE_PLAN_ARGS is a list of options
  "$dodge" plan --terrain "$size:$seed" --robots "$robots" --planner "$planner" --seed "$seed" ${DODGE_PLAN_ARGS:-} |
    awk -F'|' -v p="$planner" '$2 == " "p" " {gsub(/[ %]/, ""); print $4, $5, $6, $7, $8, $9, $10}'
done >"$rows"
median() { sort -g | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
worst() { sort -g | tail -n 1; }
ratio_median=$(awk '{print $4}' "$rows" | median)
ratio_worst=$(awk '{print $4}' "$rows" | worst)
time_median=$(awk '{print $7}' "$rows" | median)
time_worst=$(awk '{print $7}' "$rows" | worst)
awk -v planner="$planner" -v robots="$robots" -v size="$size" -v rm="$ratio_median" -v rw="$ratio_worst" \
    -v tm="$time_median" -v tw="$time_worst" '
  { n++; ideal += $1; max += $2; min += $3; r += $4; ov += $5; if ($4 <= 1.01) ok++; if ($6 != "yes") bad++ }
  END {
    printf "| %s | %s | %d | %d | %.1f | %.1f | %.1f | %.4f | %.4f | %.4f | %.3f%% | %d/%d | %.3f | %.3f |\n",
      planner, size, robots, n, ideal / n, max / n, min / n, r / n, rm, rw, ov / n, ok, n, tm, tw
    if (bad > 0) printf "incomplete coverage in %d runs\n", bad
  }' "$rows"
