#!/usr/bin/env bash
# How late the monitor's browser view shows the fleet: a fleet of configs/missions/MISSION
# (default terrain49-20.yaml: 20 robots at 49x49 cells) started by deploy/launch-local.sh with
# --http, the page open in headless Chromium, tests/system/browser_watch.py reading it until
# the verdict says complete. Prints the page's median delay (the time from the monitor building
# a state to the page having shown it, as the page measures it), the updates it got, and the
# monitor's CPU time over the run (user + system, of one core). With VIEW=off the same fleet runs
# without --http or a browser, for the monitor's CPU time without the view.
#
#   [VIEW=off] bench/browser-latency.sh [MISSION] [SPEED]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
mission="$root/configs/missions/${1:-terrain49-20.yaml}"
speed="${2:-20}"
out="$(mktemp -d)"
port=18990 cdp=18991
view="${VIEW:-on}"
cleanup() {
  if [[ -n "${browser:-}" ]]; then
    kill "$browser" 2>/dev/null || true
    wait "$browser" 2>/dev/null || true
    # Its renderers and helpers carry the profile folder on their command lines.
    pkill -KILL -f -- "--user-data-dir=$out/chromium" 2>/dev/null || true
    for _ in $(seq 50); do pgrep -f -- "--user-data-dir=$out/chromium" >/dev/null || break; sleep 0.1; done
  fi
  [[ -n "${fleet:-}" ]] && kill -TERM "$fleet" 2>/dev/null && wait "$fleet" 2>/dev/null || true
  rm -rf "$out"
}
trap cleanup EXIT
bash "$root/deploy/launch-local.sh" "$(grep -c '^  - {id:' <("$root/build/release/cli/dodge" mission --base "$mission"))" \
  --mission "$mission" --speed "$speed" --domain 231 --out "$out/fleet" $([[ $view == on ]] && echo --http "$port") \
  >"$out/launch.log" 2>&1 &
fleet=$!
monitorCpu() {
  local pid utime stime start ticks up
  pid="$(pgrep -f "dodge-monitor --mission $out/fleet/mission.yaml" | head -n 1 || true)"
  [[ -n "$pid" ]] || { echo "not measured (the monitor had ended)"; return; }
  read -r utime stime < <(awk '{print $14, $15}' "/proc/$pid/stat")
  start="$(awk '{print $22}' "/proc/$pid/stat")"
  ticks="$(getconf CLK_TCK)"; up="$(awk '{print $1}' /proc/uptime)"
  awk -v u="$utime" -v s="$stime" -v st="$start" -v t="$ticks" -v up="$up" \
    'BEGIN { alive = up - st / t; printf "%.1f%% of one core over %.1f s\n", 100 * (u + s) / t / alive, alive }'
}
if [[ $view != on ]]; then
  # The monitor lingers only with a view; sample it as the mission completes.
  for _ in $(seq 3000); do grep -q "mission complete" "$out/fleet/monitor.log" 2>/dev/null && break; cpu="$(monitorCpu)"; sleep 0.1; done
  wait "$fleet" || true
  fleet=""
  echo "monitor CPU (no view): $cpu"
  exit 0
fi
for _ in $(seq 100); do grep -q "live view at" "$out/fleet/monitor.log" 2>/dev/null && break; sleep 0.1; done
bash "$root/tests/system/headless-chromium.sh" "$cdp" "$out/chromium" "http://127.0.0.1:$port/" \
  >"$out/chromium.log" 2>&1 &
browser=$!
shown="$(python3 "$root/tests/system/browser_watch.py" "$cdp" "$out/shots" 300 | tail -n 1)"
cpu="$(monitorCpu)"
wait "$fleet" || true
fleet=""
echo "page: $shown"
echo "monitor CPU: $cpu"
