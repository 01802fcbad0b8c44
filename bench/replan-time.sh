#!/usr/bin/env bash
# Re-planning after a death while driving, over real DDS: MISSION (default
# configs/missions/terrain49-20.yaml, 49x49 cells, 20 robots) launched RUNS times with
# deploy/launch-local.sh at SPEED mini-cells per second; once robot KILL_ID has driven FRACTION
# of its route it is killed (SIGKILL), and the monitor's report gives the re-plan time (commit to
# the last participant's new route) and whether every free cell was still covered. Prints one
# Markdown row: | runs | participants | re-plan s median | worst | coverage complete |
#   bench/replan-time.sh [RUNS] [MISSION] [KILL_ID] [SPEED] [FRACTION]   (build/release must be built)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
runs="${1:-3}"
mission="$(realpath "${2:-$root/configs/missions/terrain49-20.yaml}")"
kill_id="${3:-7}" speed="${4:-40}" fraction="${5:-0.3}"
robots="$(grep -cE '^ *- *\{? *id:' "$mission")"
work="$(mktemp -d)"
launcher=""
# The fleet's launcher reaps its processes when it ends; it is stopped if this script ends first.
cleanup() {
  if [[ -n "$launcher" ]]; then kill "$launcher" 2>/dev/null || true; wait "$launcher" 2>/dev/null || true; fi
  if [[ -n "${DODGE_KEEP:-}" ]]; then echo "replan-time: logs in $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT  # set DODGE_KEEP=1 to keep the logs

results=()
for run in $(seq "$runs"); do
  dir="$work/run-$run"
  bash "$root/deploy/launch-local.sh" "$robots" --mission "$mission" --speed "$speed" --domain $((170 + run)) \
    --out "$dir" >"$work/launch-$run.log" 2>&1 &
  launcher=$!
  log="$dir/agent-$kill_id.log"
  # Its route length once it has planned, then the time to drive the fraction of it.
  for _ in $(seq 600); do grep -q "route of" "$log" 2>/dev/null && break; sleep 0.1; done
  length="$(sed -nE 's/.*route of ([0-9]+) mini-cells.*/\1/p' "$log" | head -n 1)"
  [[ -n "$length" ]] || { echo "replan-time: robot $kill_id never planned (logs: $dir)" >&2; exit 1; }
  sleep "$(python3 -c "print($fraction * $length / $speed)")"
  pkill -KILL -f "dodge-agent --mission $dir/mission.yaml --id $kill_id " || true
  wait "$launcher" || true
  launcher=""
  results+=("$(python3 - "$dir/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
if not r["replans"]:
    sys.exit(f"replan-time: no re-plan in {sys.argv[1]}")
p = r["replans"][0]
print(p["replan_s"], len(p["participants"]), int(r["complete"]))
PY
)")
done
python3 - "$runs" "${results[@]}" <<'PY'
import statistics, sys
rows = [r.split() for r in sys.argv[2:]]
times = [float(r[0]) for r in rows]
print(f"| {sys.argv[1]} | {'/'.join(r[1] for r in rows)} | {statistics.median(times):.2f} | {max(times):.2f} | {sum(int(r[2]) for r in rows)}/{len(rows)} |")
PY
