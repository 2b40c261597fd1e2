#!/usr/bin/env bash
# Deploy across machines (issue 10), on this machine: a depot and four vehicles as network
# namespaces on one bridged segment (veth pairs to a "switch" namespace), each running the
# real services with a deployment profile from deploy/config/<profile>/dds.yaml.
#   depot 10.77.0.1: profile-store, fleet-solver (+ discovery-server for cellular), fleetctl
#   veh-01..04 10.77.0.11..14: one vehicle-agent each (faults_scenario.yaml, 2 passes each)
# Shows: (1) veh-01 and veh-02 join after the solver runs and deliver their passes;
# (2) veh-03 and veh-04 record in real time: once their first pass is acked their links go
# down (switch port down) for OUTAGE_S seconds (default 20, longer than the LAN lease and the
# TCP keep-alive timeout) while the second pass is recorded into the spool, then come back;
# every spool then delivers everything. Zero loss is counted by check_state.py from the
# agents' spools (acks), the solver's and the store's databases.
#   multihost_test.sh --profile lan|cellular --discovery-server EXE  + the lib.sh arguments
# Needs root and `ip netns` (exit 77, skipped, otherwise).
set -euo pipefail
profile="" ds_exe="" rest=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --profile) profile=$2; shift 2 ;;
    --discovery-server) ds_exe=$2; shift 2 ;;
    *) rest+=("$1"); shift ;;
  esac
done
[[ $profile == lan || $profile == cellular ]] || { echo "$0: --profile lan|cellular"; exit 2; }
if [[ $(id -u) != 0 ]] || ! command -v ip > /dev/null; then
  echo "SKIP: network namespaces need root and iproute2 (ip netns)"; exit 77
fi
tag=$$
if ! ip netns add "rfprobe$tag" 2> /dev/null; then echo "SKIP: cannot create a network namespace (ip netns add)"; exit 77; fi
ip netns del "rfprobe$tag"
domain_salt=$([[ $profile == lan ]] && echo 171 || echo 191)
set -- "${rest[@]}"
source "$(dirname "$0")/../services/faults/lib.sh"
[[ $profile == lan || -x $ds_exe ]] || { echo "$0: --discovery-server: executable missing"; exit 2; }
outage_s=${OUTAGE_S:-20}
# A fresh fleetctl participant needs its discovery: ~2-3 s through the discovery server (TCP
# connect, logical ports, then the server's relay), well under 1 s with multicast.
status_timeout=$([[ $profile == lan ]] && echo 2 || echo 5)
status_json() { "$fleetctl" status --json --timeout "$status_timeout" 2> /dev/null; }
# (wait_until counts 0.5 s polls, so with a 5 s status each SECONDS bound is ~11x longer.)
dds_yaml=$src/deploy/config/$profile/dds.yaml
sw=rfsw$tag depot=rfdepot$tag
vehicles=(veh-01 veh-02 veh-03 veh-04)
declare -A ns_of=() ip_of=()
namespaces=("$sw" "$depot")
cleanup_ns() { for n in "${namespaces[@]}"; do ip netns del "$n" 2> /dev/null || true; done; }
trap 'cleanup; cleanup_ns' EXIT

# The segment: a bridge in the switch namespace, one veth pair per host.
ip netns add "$sw"
ip -n "$sw" link add br0 type bridge mcast_snooping 0
ip -n "$sw" link set br0 up
ip -n "$sw" link set lo up
add_host() {  # add_host NS ADDRESS PORT-NAME
  local ns=$1 addr=$2 port=$3
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip link add "h$tag$port" type veth peer name "s$tag$port"
  ip link set "h$tag$port" netns "$ns"
  ip link set "s$tag$port" netns "$sw"
  ip -n "$ns" link set "h$tag$port" name eth0
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" route add 224.0.0.0/4 dev eth0   # SPDP multicast (LAN profile) leaves by eth0
  ip -n "$sw" link set "s$tag$port" master br0
  ip -n "$sw" link set "s$tag$port" up
}
add_host "$depot" 10.77.0.1 d
i=11
for v in "${vehicles[@]}"; do
  ns_of[$v]=rf${v//-/}$tag
  ip_of[$v]=10.77.0.$i
  namespaces+=("${ns_of[$v]}")
  add_host "${ns_of[$v]}" "${ip_of[$v]}" "${v//[!0-9]/}"
  i=$((i + 1))
done
link() {  # link VEHICLE up|down: the vehicle's switch port (its own interface stays up, no carrier)
  ip -n "$sw" link set "s$tag${1//[!0-9]/}" "$2"
}

write_configs
simulate "$here/faults_scenario.yaml"

# Programs run in their host's namespace (wrappers exec into it: the pid stays the program's).
mkdir -p "$work/bin"
env_common="ROADFLEET_DDS_DISCOVERY_SERVER=10.77.0.1:11811"
wrap() {  # wrap NAME NAMESPACE EXE
  printf '#!/bin/sh\nexec ip netns exec %s env %s %s "$@"\n' "$2" "$env_common" "$3" > "$work/bin/$1"
  chmod +x "$work/bin/$1"
}
wrap solver "$depot" "$solver"
wrap store "$depot" "$store"
wrap fleetctl "$depot" "$fleetctl"
sed -i "s|\"\$@\"|\"\$@\" --dds $dds_yaml|" "$work/bin/fleetctl"   # fleetctl status/sections ... --dds
[[ $profile == cellular ]] && wrap discovery "$depot" "$ds_exe"
cat > "$work/bin/agent" <<SH
#!/usr/bin/env bash
# the vehicle's namespace from --vehicle-id
prev=""; for a in "\$@"; do [[ \$prev == --vehicle-id ]] && v=\$a; prev=\$a; done
ns=rf\${v//-/}$tag
exec ip netns exec "\$ns" env $env_common "$agent" "\$@"
SH
chmod +x "$work/bin/agent"
solver=$work/bin/solver store=$work/bin/store fleetctl=$work/bin/fleetctl agent=$work/bin/agent

sed -i "s|^dds_config: .*|dds_config: $dds_yaml|" "$work"/{store,solver,agent}.yaml
log "profile $profile ($dds_yaml), domain $ROADFLEET_DDS_DOMAIN, work dir $work"
t0=$(date +%s)
if [[ $profile == cellular ]]; then
  cat > "$work/discovery.yaml" <<Y
dds_config: $dds_yaml
log_level: info
health_period_s: 1
discovery_server:
  service_id: discovery-server-1
Y
  start discovery "$work/discovery.log" -- "$work/bin/discovery" --config "$work/discovery.yaml"
fi
start_store
start_solver
up='s.get("fleet-solver-1", {}).get("state") == "running" and s.get("profile-store-1", {}).get("state") == "running"'
[[ $profile == cellular ]] && up="$up"' and s.get("discovery-server-1", {}).get("state") == "running"'
wait_until 60 "depot services running" health_is "$up"
log "depot up after $(( $(date +%s) - t0 )) s"

# (1) Late joiners on their own hosts.
for v in veh-01 veh-02; do start_agent "$v" "$work/sc/passes" --exit-when-done; done
# (2) Real-time recording on two more hosts; links drop once the first pass is acked.
for v in veh-03 veh-04; do start_agent "$v" "$work/sc/passes" --exit-when-done --realtime; done
for v in veh-01 veh-02; do
  wait_exit "$v"
  [[ $rc == 0 ]] || fail "agent $v exited with $rc"
done
log "veh-01, veh-02 (joined after the solver) delivered both passes: $(( $(date +%s) - t0 )) s"
first_acked='all(c(f"vehicle-agent-{v}", "acked") >= 1 for v in ["veh-03","veh-04"])'
wait_until 90 "veh-03 and veh-04 having their first pass acked" health_is "$first_acked"
# The second pass must cross the outage: not yet recorded, or recorded and still pending in
# the spool (on a loaded machine the first ack can come after the second recording).
health_is 'all(c(f"vehicle-agent-{v}", "acked") == 1 for v in ["veh-03","veh-04"])' ||
  fail "veh-03/veh-04 had their second pass acked before the links could drop (machine too slow for the real-time timing)"
log "links of veh-03 and veh-04 down for $outage_s s"
for v in veh-03 veh-04; do link "$v" down; done
t_down=$(date +%s)
spool_pending() { sqlite3 "file:$work/agent-$1.sqlite?mode=ro" "SELECT count(*) FROM spool WHERE state='pending'"; }
both_pending() { [[ $(spool_pending veh-03) -ge 1 && $(spool_pending veh-04) -ge 1 ]]; }
wait_until 90 "the second pass of veh-03 and veh-04 spooled during the outage" both_pending
pending_in_outage="veh-03 $(spool_pending veh-03), veh-04 $(spool_pending veh-04)"
sleep $(( outage_s - ($(date +%s) - t_down) > 0 ? outage_s - ($(date +%s) - t_down) : 0 ))
for v in veh-03 veh-04; do link "$v" up; done
log "links up after $(( $(date +%s) - t_down )) s; pending in the spools during the outage: $pending_in_outage"
t_up=$(date +%s)
for v in veh-03 veh-04; do
  wait_exit "$v"
  [[ $rc == 0 ]] || fail "agent $v exited with $rc"
done
log "veh-03, veh-04 delivered their spools $(( $(date +%s) - t_up )) s after the links returned"
settled() { python3 "$here/check_state.py" "$work" --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 > "$work/check.txt" 2>&1; }
wait_until 240 "the store holding every pass" settled
stop solver
stop store
[[ $profile == cellular ]] && stop discovery
cat "$work/check.txt"
log "PASS ($profile): 8 of 8 passes accepted once across 5 hosts, $(( $(date +%s) - t0 )) s"
keep=0
