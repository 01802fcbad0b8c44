#!/usr/bin/env bash
# A fleet on a simulated robot network: every dodge-agent daemon, and dodge-monitor, in a network
# namespace of its own (one onboard computer each), joined by veth pairs to a bridge that lives in
# a namespace of its own, on the private subnet 10.213.0.0/24 that exists only inside those
# namespaces. Nothing is added to this machine's own interfaces and nothing is sent from them.
# The daemons use configs/dds/lan.xml (UDP, multicast discovery, no shared memory), as on robots.
# Needs root (ip netns, nft). Everything it creates is named PREFIX-* (PREFIX = dnf<pid>) and is
# removed when it ends, however it ends (mission over, error, Ctrl-C, --timeout); namespaces
# left by a harness that was itself SIGKILLed are removed by the next run.
#
#   deploy/netfleet.sh N [--mission FILE] [--out DIR] [--speed X] [--timeout S]
#                        [--loss PCT] [--cut ID:AT:FOR] [--split AT:FOR] [--kill ID:AT]
#                        [--profile FILE] [--domain D] [--secure] [--peers]
#
# Faults (nftables inside the namespaces; times in seconds after the daemons start):
#   --loss PCT      every packet that reaches a robot's namespace is dropped with probability
#                   PCT % (0..90), for the whole mission: each robot's link loses PCT % of what
#                   it receives, so a robot-to-robot packet is lost with probability PCT %
#   --cut ID:AT:FOR robot ID's link carries nothing from AT for FOR seconds (the bridge drops
#                   its traffic both ways: out of radio range), then works again
#   --split AT:FOR  the robots are split into two halves (the first half of the mission's ids
#                   and the rest) that cannot hear each other from AT for FOR seconds, then
#                   heal; the monitor (a ground station) hears both halves throughout
#   --kill ID:AT    SIGKILL robot ID at AT (repeatable)
# --secure turns DDS Security on with the files in DIR/security (made by `dodge security init`
# when absent), and implies --peers. --peers adds every node's address to the profile as an
# initial peer (unicast discovery beside multicast; DIR/profile-peers.xml). --cut and --split
# may be repeated. Logs, routes and the monitor's report.json / report.svg go
# to DIR (default out/netfleet); DIR/netfleet.log has what the harness did and when. Exits with
# the monitor's status (0: every reachable free cell covered).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${DODGE_BUILD_DIR:-$root/build/release}"

usage() { sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[[ $# -ge 1 ]] || usage
robots="$1"; shift
[[ "$robots" =~ ^[0-9]+$ && "$robots" -ge 1 && "$robots" -le 20 ]] || { echo "netfleet: N: expected 1..20 robots, found '$robots'" >&2; exit 2; }
mission="" out="$root/out/netfleet" speed="" timeout_s=180 loss="" profile="$root/configs/dds/lan.xml" domain=0 secure=0 peers=0
cuts=() splits=() kills=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --mission) mission="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --speed) speed="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --loss) loss="$2"; shift 2 ;;
    --cut) cuts+=("$2"); shift 2 ;;
    --split) splits+=("$2"); shift 2 ;;
    --kill) kills+=("$2"); shift 2 ;;
    --profile) profile="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --secure) secure=1; peers=1; shift ;;
    --peers) peers=1; shift ;;
    -h|--help) usage ;;
    *) echo "netfleet: unknown option '$1'" >&2; usage ;;
  esac
done
number='^[0-9]+([.][0-9]+)?$'
[[ "$timeout_s" =~ ^[0-9]+$ && "$timeout_s" -ge 10 ]] || { echo "netfleet: --timeout: expected whole seconds >= 10, found '$timeout_s'" >&2; exit 2; }
if [[ -n "$loss" ]]; then
  [[ "$loss" =~ $number ]] && awk -v p="$loss" 'BEGIN { exit !(p >= 0 && p <= 90) }' ||
    { echo "netfleet: --loss: expected a percentage 0..90, found '$loss'" >&2; exit 2; }
fi
for c in ${cuts[@]+"${cuts[@]}"}; do
  [[ "$c" =~ ^[0-9]+:[0-9.]+:[0-9.]+$ ]] || { echo "netfleet: --cut: expected ID:AT:FOR, found '$c'" >&2; exit 2; }
done
for c in ${splits[@]+"${splits[@]}"}; do
  [[ "$c" =~ ^[0-9.]+:[0-9.]+$ ]] || { echo "netfleet: --split: expected AT:FOR, found '$c'" >&2; exit 2; }
done
for c in ${kills[@]+"${kills[@]}"}; do
  [[ "$c" =~ ^[0-9]+:[0-9.]+$ ]] || { echo "netfleet: --kill: expected ID:AT, found '$c'" >&2; exit 2; }
done
[[ $(id -u) -eq 0 ]] || { echo "netfleet: needs root (network namespaces); run it with sudo" >&2; exit 1; }
for tool in ip nft; do
  command -v "$tool" >/dev/null || { echo "netfleet: $tool: not installed (bash deploy/setup.sh installs it)" >&2; exit 1; }
done
[[ -r "$profile" ]] || { echo "netfleet: --profile: $profile: cannot read it" >&2; exit 1; }
dodge="$build/cli/dodge" agent="$build/agent/dodge-agent" monitor="$build/monitor/dodge-monitor"
for bin in "$dodge" "$agent" "$monitor"; do
  [[ -x "$bin" ]] || { echo "netfleet: $bin: not built (cmake --build --preset release)" >&2; exit 1; }
done

prefix="dnf$$"
subnet="10.213.0"
mkdir -p "$out"
rm -f "$out"/agent-*.log "$out"/route-*.csv "$out"/report.json "$out"/report.svg "$out"/netfleet.log "$out"/monitor.log
started_at=$(date +%s.%N)
say() { printf '[%8.3f] netfleet: %s\n' "$(awk -v a="$(date +%s.%N)" -v b="$started_at" 'BEGIN { print a - b }')" "$*" | tee -a "$out/netfleet.log" >&2; }

# Namespaces of earlier runs whose harness is gone (SIGKILLed before its trap ran).
for ns in $(ip netns list | awk '{print $1}' | grep -E '^dnf[0-9]+-' || true); do
  owner="${ns%%-*}"; owner="${owner#dnf}"
  if ! kill -0 "$owner" 2>/dev/null; then
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null && echo "netfleet: removed $ns, left by an earlier run" >&2 || true
  fi
done

pids=() namespaces=()
cleanup() {
  local status=$? pid ns
  trap - EXIT INT TERM
  for pid in ${pids[@]+"${pids[@]}"}; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 20); do
    local alive=0
    for pid in ${pids[@]+"${pids[@]}"}; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for ns in ${namespaces[@]+"${namespaces[@]}"}; do
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
  done
  for pid in ${pids[@]+"${pids[@]}"}; do kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; done
  for ns in ${namespaces[@]+"${namespaces[@]}"}; do ip netns del "$ns" 2>/dev/null || true; done
  left="$(ip netns list | awk '{print $1}' | grep -E "^$prefix-" || true)"
  [[ -z "$left" ]] || echo "netfleet: could not remove: $left" >&2
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# The mission, normalized by `dodge mission` (absolute paths, one robot per line).
args=(--base "${mission:-$root/configs/missions/terrain-8.yaml}" --out "$out/mission.yaml")
if [[ -z "$mission" && "$robots" -ne 8 ]]; then args+=(--robots "$robots"); fi
if [[ -n "$speed" ]]; then args+=(--speed "$speed"); fi
"$dodge" mission "${args[@]}"
mission="$out/mission.yaml"
if [[ $secure -eq 1 ]]; then
  [[ -e "$out/security/ca.pem" ]] || "$dodge" security init --mission "$mission" --out "$out/security" >/dev/null
  "$dodge" mission --base "$mission" --security "$out/security" --out "$mission"
fi
ids=($(sed -nE 's/^  - \{id: ([0-9]+),.*/\1/p' "$mission"))
if [[ "${#ids[@]}" -ne "$robots" ]]; then
  echo "netfleet: N: expected the mission's number of robots (${#ids[@]}), found $robots" >&2
  exit 2
fi

# The network: a bridge namespace and one namespace per robot and for the monitor. Every veth is
# created inside the bridge namespace with its peer moved straight into the robot's, so no link
# ever exists in this machine's own namespace.
bridge="$prefix-br"
ip netns add "$bridge"; namespaces+=("$bridge")
ip -n "$bridge" link set lo up
ip -n "$bridge" link add br0 type bridge
ip -n "$bridge" link set br0 up
node_ns() { echo "$prefix-$1"; }
add_node() {  # name, port, address
  local ns; ns="$(node_ns "$1")"
  ip netns add "$ns"; namespaces+=("$ns")
  ip -n "$ns" link set lo up
  ip -n "$bridge" link add "$2" type veth peer name eth0 netns "$ns"
  ip -n "$bridge" link set "$2" master br0 up
  ip -n "$ns" addr add "$3/24" dev eth0
  ip -n "$ns" link set eth0 up
  # Discovery multicast (239.255.0.1) goes out of eth0, the only way out of the namespace.
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
}
port_of() { echo "p$1"; }          # robot id -> its port on the bridge
address_of() { echo "$subnet.$(( $1 + 10 ))"; }
for id in "${ids[@]}"; do add_node "r$id" "$(port_of "$id")" "$(address_of "$id")"; done
add_node mon pmon "$subnet.2"
# The bridge's filter table, in the bridge's namespace: cuts and splits add rules to its
# forward chain. Every nft call runs inside a namespace of this run, never in this machine's own.
brnft() { ip netns exec "$bridge" nft "$@"; }
brnft -f - <<EOF
table bridge dodge_netfleet {
  chain forward { type filter hook forward priority 0; policy accept; }
}
EOF
if [[ -n "$loss" ]]; then
  permille=$(awk -v p="$loss" 'BEGIN { printf "%d", p * 10 + 0.5 }')
  for id in "${ids[@]}"; do
    ip netns exec "$(node_ns "r$id")" nft -f - <<EOF
table inet dodge_netfleet {
  chain input {
    type filter hook input priority 0; policy accept;
    iifname "eth0" numgen random mod 1000 < $permille drop
  }
}
EOF
  done
fi
say "network: bridge $bridge, ${#ids[@]} robots on $subnet.0/24 ($(address_of "${ids[0]}")...), monitor $subnet.2; loss ${loss:-0} %"

# Secured discovery over multicast alone left a pair of robots unauthenticated in 2 of 3 runs
# (Fast DDS 2.9; README "DDS Security"); listing the peers did not in 6 of 6.
if [[ $peers -eq 1 ]]; then
  grep -q '<initialPeersList>' "$profile" && { echo "netfleet: --peers: $profile lists initial peers already" >&2; exit 2; }
  grep -q '</discovery_config>' "$profile" || { echo "netfleet: --peers: expected a <discovery_config> in $profile, found none" >&2; exit 2; }
  list=""
  for address in "$subnet.2" $(for id in "${ids[@]}"; do address_of "$id"; done); do
    list+="<locator><udpv4><address>$address</address></udpv4></locator>"
  done
  sed "s|</discovery_config>|</discovery_config><initialPeersList>$list</initialPeersList>|" "$profile" >"$out/profile-peers.xml"
  profile="$out/profile-peers.xml"
fi
export FASTRTPS_DEFAULT_PROFILES_FILE="$profile"
for id in "${ids[@]}"; do
  ip netns exec "$(node_ns "r$id")" "$agent" --mission "$mission" --id "$id" --domain "$domain" --out "$out" \
    --dds-profile "$profile" >"$out/agent-$id.log" 2>&1 &
  pids+=($!)
done
ip netns exec "$(node_ns mon)" "$monitor" --mission "$mission" --domain "$domain" --out "$out" --dds-profile "$profile" \
  --timeout "$timeout_s" --view plain >"$out/monitor.log" 2>&1 &
monitor_pid=$!
pids+=("$monitor_pid")
say "started ${#ids[@]} daemons and the monitor (profile $(basename "$profile"), domain $domain)"

# The faults, each in a subshell of its own that sleeps until its time.
robot_pid() {  # the daemon of robot id $1
  local k
  for k in "${!ids[@]}"; do [[ "${ids[$k]}" == "$1" ]] && { echo "${pids[$k]}"; return; }; done
}
faults=()
for c in ${cuts[@]+"${cuts[@]}"}; do
  IFS=: read -r id at for <<<"$c"
  port="$(port_of "$id")"
  ( sleep "$at"
    brnft add rule bridge dodge_netfleet forward iifname "$port" drop comment "\"cut $id\""
    brnft add rule bridge dodge_netfleet forward oifname "$port" drop comment "\"cut $id\""
    say "cut robot $id's link for $for s"
    sleep "$for"
    for h in $(brnft -a list chain bridge dodge_netfleet forward | sed -nE "s/.*comment \"cut $id\" # handle ([0-9]+)/\1/p"); do
      brnft delete rule bridge dodge_netfleet forward handle "$h"
    done
    say "restored robot $id's link" ) &
  faults+=($!)
done
for c in ${splits[@]+"${splits[@]}"}; do
  IFS=: read -r at for <<<"$c"
  half=$(( ${#ids[@]} / 2 ))
  a="" b=""
  for k in "${!ids[@]}"; do
    if [[ $k -lt $half ]]; then a+="${a:+, }$(port_of "${ids[$k]}")"; else b+="${b:+, }$(port_of "${ids[$k]}")"; fi
  done
  ( sleep "$at"
    brnft add rule bridge dodge_netfleet forward iifname "{ $a }" oifname "{ $b }" drop comment "\"split\""
    brnft add rule bridge dodge_netfleet forward iifname "{ $b }" oifname "{ $a }" drop comment "\"split\""
    say "split the fleet: robots ${ids[*]:0:$half} | ${ids[*]:$half} for $for s"
    sleep "$for"
    for h in $(brnft -a list chain bridge dodge_netfleet forward | sed -nE 's/.*comment "split" # handle ([0-9]+)/\1/p'); do
      brnft delete rule bridge dodge_netfleet forward handle "$h"
    done
    say "healed the split" ) &
  faults+=($!)
done
for c in ${kills[@]+"${kills[@]}"}; do
  IFS=: read -r id at <<<"$c"
  pid="$(robot_pid "$id")"
  [[ -n "$pid" ]] || { echo "netfleet: --kill: robot $id is not in the mission" >&2; exit 2; }
  ( sleep "$at"; kill -KILL "$pid" 2>/dev/null && say "killed robot $id (SIGKILL)" || say "robot $id had already ended" ) &
  faults+=($!)
done
pids+=(${faults[@]+"${faults[@]}"})

set +e
wait "$monitor_pid"
status=$?
set -e
say "monitor exited $status"
# The daemons leave by themselves once the fleet is done.
for _ in $(seq 50); do
  running=0
  for k in "${!ids[@]}"; do kill -0 "${pids[$k]}" 2>/dev/null && running=1; done
  [[ $running -eq 0 ]] && break
  sleep 0.1
done
for k in "${!ids[@]}"; do
  if kill -0 "${pids[$k]}" 2>/dev/null; then
    say "robot ${ids[$k]} still running"
  else
    wait "${pids[$k]}" 2>/dev/null && code=0 || code=$?
    say "robot ${ids[$k]} exited $code"
  fi
done
exit "$status"
