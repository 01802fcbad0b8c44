#!/usr/bin/env bash
# A failure drill on this machine: starts a localhost fleet (deploy/launch-local.sh), kills one
# robot at random (SIGKILL) at a random moment while the fleet plans or drives, and prints the
# monitor's verdict: whether every free cell was covered, who was declared dead and how long
# after its last heartbeat, and how long each re-plan took.
#
#   deploy/drill.sh [N] [--mission FILE] [--seed S] [--speed X]
#
# N robots (default 8) on configs/missions/terrain-8.yaml (or `dodge mission` of it for other
# N); --seed makes the victim and the moment repeatable (default: random). Logs in out/drill/.
# Exits with the monitor's status (0: coverage complete despite the death).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
robots=8 mission="" seed="" speed=30
if [[ $# -gt 0 && "$1" =~ ^[0-9]+$ ]]; then robots="$1"; shift; fi
while [[ $# -gt 0 ]]; do
  case "$1" in
    --mission) mission="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    *) echo "drill: unknown option '$1'" >&2; sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2 ;;
  esac
done
seed="${seed:-$RANDOM}"
out="$root/out/drill"
base="${mission:-$root/configs/missions/terrain-8.yaml}"
mkdir -p "$out"
if [[ -z "$mission" && "$robots" -ne 8 ]]; then
  "$root/build/release/cli/dodge" mission --base "$base" --robots "$robots" --seed "$seed" --out "$out/base.yaml"
  base="$out/base.yaml"
fi
RANDOM="$seed"
victim=$((RANDOM % robots))
delay_ms=$((1500 + RANDOM % 4000))
echo "drill: seed $seed: $robots robots, robot index $victim is killed $((delay_ms / 1000)).$(printf %03d $((delay_ms % 1000))) s after start"

bash "$root/deploy/launch-local.sh" "$robots" --mission "$base" --speed "$speed" --out "$out" --domain $((200 + seed % 30)) >"$out/launch.log" 2>&1 &
launcher=$!
sleep "$((delay_ms / 1000)).$(printf %03d $((delay_ms % 1000)))"
ids=($(sed -nE 's/^  - \{id: ([0-9]+),.*/\1/p' "$out/mission.yaml"))
id="${ids[$victim]}"
pid="$(pgrep -f -- "dodge-agent --mission $out/mission.yaml --id $id " || true)"
if [[ -n "$pid" ]]; then
  kill -KILL "$pid"
  echo "drill: killed robot $id (pid $pid)"
else
  echo "drill: robot $id had already ended"
fi
set +e
wait "$launcher"
status=$?
set -e
python3 - "$out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print(f"coverage {100 * r['coverage_fraction']:.1f}% ({r['covered_mini_cells']}/{r['coverable_mini_cells']} mini-cells)"
      f" -> {'COMPLETE' if r['complete'] else 'INCOMPLETE'}")
for robot in r["robots"]:
    if robot["dead"]:
        print(f"robot {robot['id']}: declared dead {robot['detection_s']:.3f} s after its last heartbeat")
for p in r["replans"]:
    took = "still running" if p["replan_s"] is None else f"{p['replan_s']:.3f} s from commit to the last new route"
    print(f"epoch {p['epoch']}: {p['kind']} re-plan by robot {p['coordinator']}, dead {p['dead']},"
          f" participants {p['participants']}: {took}")
PY
echo "drill: monitor exited $status (logs in $out)"
exit "$status"
