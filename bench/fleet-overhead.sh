#!/usr/bin/env bash
# The planning protocol's cost over real DDS: MISSION (default configs/missions/terrain-8.yaml,
# 20x20 cells, 8 robots, the shipped policy) planned RUNS times by one dodge-agent process per
# robot on localhost (deploy/launch-local.sh, loopback profile, driving made instant), against
# the same plan by the same protocol in one process on the in-memory bus (dodge_bench_fleet).
# Prints a Markdown row:
#   | turns | one process: s, turns/s | DDS, N processes: median s, turns/s | ratio | per turn |
# where a turn is one robot's decision in one round (Algorithm 1) and the DDS time is the
# shortest "planned in" of the robots (all robots heard to full coverage on its replica): that of
# the robot that began last, so discovery is left out; the others began earlier and waited for
# it. "per turn" is what DDS adds to each turn: (DDS - one process) / turns, one reliable hop
# and the wake-up of the next robot.
# With --secure the fleet runs with DDS Security on (launch-local.sh --secure: fresh
# `dodge security init` files per run); the in-process plan is the same either way.
#   bench/fleet-overhead.sh [--secure] [RUNS] [MISSION]   (default 5; build/release must be built)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${DODGE_BUILD_DIR:-$root/build/release}"
secure=()
if [[ "${1:-}" == "--secure" ]]; then secure=(--secure); shift; fi
runs="${1:-5}"
mission="$(realpath "${2:-$root/configs/missions/terrain-8.yaml}")"
robots="$(grep -cE '^ *- *\{? *id:' "$mission")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

DODGE_FLEET_MISSION="$mission" "$build/bench/dodge_bench_fleet" --benchmark_format=json >"$work/inproc.json" 2>/dev/null
read -r inproc_ms turns < <(python3 - "$work/inproc.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))["benchmarks"][0]
print(b["real_time"], int(b["turns"]))
PY
)

times=()
for run in $(seq "$runs"); do
  bash "$root/deploy/launch-local.sh" "$robots" --mission "$mission" --speed 1000000 \
    --domain $((150 + run)) --out "$work/run-$run" ${secure[@]+"${secure[@]}"} >/dev/null 2>&1 || { echo "fleet-overhead: run $run failed (logs: $work/run-$run)" >&2; exit 1; }
  line="$(grep -h "planned in" "$work/run-$run/agent-0.log")"
  dds_turns="$(sed -E 's/.* s: ([0-9]+) turns.*/\1/' <<<"$line")"
  [[ "$dds_turns" == "$turns" ]] || { echo "fleet-overhead: DDS plan took $dds_turns turns, one process $turns: not the same plan" >&2; exit 1; }
  times+=("$(grep -h "planned in" "$work"/run-"$run"/agent-*.log | sed -E 's/.*planned in ([0-9.e+-]+) s.*/\1/' | sort -g | head -n 1)")
done
python3 - "$inproc_ms" "$turns" "${times[@]}" <<'PY'
import statistics, sys
inproc = float(sys.argv[1]) / 1000
turns = int(sys.argv[2])
dds = statistics.median(float(t) for t in sys.argv[3:])
print(f"| {turns} | {inproc:.2f} s, {turns / inproc:.0f} turns/s | {dds:.2f} s, {turns / dds:.0f} turns/s | {dds / inproc:.2f} | {(dds - inproc) / turns * 1000:.2f} ms |")
PY
