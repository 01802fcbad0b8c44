#!/usr/bin/env bash
# Starts a fleet on this machine: dodge-monitor in the foreground (the live view) and N
# dodge-agent daemons in the background, all on one DDS domain with the loopback-only profile.
# Stops and reaps every process it started and removes the Fast DDS shared-memory files nobody
# uses any more when it ends, however it ends (mission over, Ctrl-C, error).
#
#   deploy/launch-local.sh N [--mission FILE] [--domain D] [--out DIR] [--speed X] [--http PORT] [--secure]
#
# Without --mission: configs/missions/yard-4.yaml for N = 4 (the yard map embedded in dodge),
# otherwise that mission with N robots at seeded starts (dodge mission --robots N); with
# --mission, N must be its number of robots. --speed overrides its driving speed. Logs and
# routes go to DIR (default out/fleet): agent-K.log, route-K.csv, monitor.log, report.json,
# report.svg. Binaries come from build/release (DODGE_BUILD_DIR to change); build them first,
# as deploy/run.sh does. --http PORT also serves the monitor's live view on
# http://127.0.0.1:PORT/ (a browser on this machine). --secure turns DDS Security on with the
# files in DIR/security (made by `dodge security init` when absent). Exits with the monitor's
# status: 0 when every free cell was covered.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${DODGE_BUILD_DIR:-$root/build/release}"

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[[ $# -ge 1 ]] || usage
robots="$1"; shift
[[ "$robots" =~ ^[0-9]+$ && "$robots" -ge 1 && "$robots" -le 20 ]] || { echo "launch-local: N: expected 1..20 robots, found '$robots'" >&2; exit 2; }
mission="" domain=0 out="$root/out/fleet" speed="" http=() secure=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --mission) mission="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --http) http=(--http "127.0.0.1:$2"); shift 2 ;;
    --secure) secure=1; shift ;;
    -h|--help) usage ;;
    *) echo "launch-local: unknown option '$1'" >&2; usage ;;
  esac
done
dodge="$build/cli/dodge" agent="$build/agent/dodge-agent" monitor="$build/monitor/dodge-monitor"
for bin in "$dodge" "$agent" "$monitor"; do
  [[ -x "$bin" ]] || { echo "launch-local: $bin: not built (run deploy/run.sh, or cmake --build --preset release)" >&2; exit 1; }
done
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$root/configs/dds/loopback.xml}"

mkdir -p "$out"
rm -f "$out"/agent-*.log "$out"/route-*.csv "$out"/report.json "$out"/report.svg
# The mission, normalized by `dodge mission` (every option spelled out, absolute paths, one
# robot per line), so the robot ids can be read off it.
args=(--base "${mission:-$root/configs/missions/yard-4.yaml}" --out "$out/mission.yaml")
if [[ -z "$mission" && "$robots" -ne 4 ]]; then args+=(--robots "$robots"); fi
if [[ -n "$speed" ]]; then args+=(--speed "$speed"); fi
"$dodge" mission "${args[@]}"
mission="$out/mission.yaml"
if [[ $secure -eq 1 ]]; then
  [[ -e "$out/security/ca.pem" ]] || "$dodge" security init --mission "$mission" --out "$out/security" >/dev/null
  "$dodge" mission --base "$mission" --security "$out/security" --out "$out/mission.yaml"
fi
ids="$(sed -nE 's/^  - \{id: ([0-9]+),.*/\1/p' "$mission")"
count="$(wc -w <<<"$ids")"
if [[ "$count" -ne "$robots" ]]; then
  echo "launch-local: N: expected the mission's number of robots ($count), found $robots" >&2
  exit 2
fi

pids=()
# Fast DDS's shared-memory files (/dev/shm/fastrtps_*, fast_datasharing_*, sem.fastrtps_*) stay behind when a
# participant is killed; remove those that no running process has mapped or open.
clean_shm() {
  local in_use f
  in_use="$( { cat /proc/[0-9]*/maps 2>/dev/null | grep -o '/dev/shm/[^ ]*' || true
               find /proc/[0-9]*/fd -lname '/dev/shm/*' -printf '%l\n' 2>/dev/null || true; } | sort -u)"
  for f in /dev/shm/fast* /dev/shm/sem.fast*; do
    [[ -e "$f" ]] || continue
    grep -qxF "$f" <<<"$in_use" || rm -f "$f"
  done
}
stop_all() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 20); do
    local alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  clean_shm
}
trap stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

echo "launch-local: $robots robots, mission $mission, domain $domain, logs in $out"
for id in $ids; do
  "$agent" --mission "$mission" --id "$id" --domain "$domain" --out "$out" >"$out/agent-$id.log" 2>&1 &
  pids+=($!)
done
# The monitor in the foreground (its own process group member, so Ctrl-C reaches it too).
set +e
"$monitor" --mission "$mission" --domain "$domain" --out "$out" "${http[@]}" 2> >(tee "$out/monitor.log" >&2) &
monitor_pid=$!
pids+=("$monitor_pid")
wait "$monitor_pid"
status=$?
set -e
# Give the agents a moment to see the fleet done and leave by themselves.
for _ in $(seq 30); do
  running=0
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && running=1; done
  [[ $running -eq 0 ]] && break
  sleep 0.1
done
echo "launch-local: monitor exited $status; report in $out/report.json, $out/report.svg"
exit "$status"
