#!/usr/bin/env bash
# Crashes (issue 9): profile-store, fleet-solver and 4 vehicle-agents (faults_scenario.yaml:
# 8 passes, sent in 8000-sample chunks, each agent's second pass released in real time
# after its first one's duration) while SIGKILL hits the solver, the store and the agents
# at seeded random moments, CYCLES times (default 12: 4 of each kind), each restarted after
# a random gap. Afterwards (check_state.py): every pass accepted exactly once (spools,
# solver DB), every section's stored profile is the solver's last solve and the fully
# covered ones hold all 8 passes, no revision reused, PRAGMA integrity_check ok on all 6
# databases. Prints the figures. Env: FAULTS_SEED (default 9), FAULTS_CYCLES.
domain_salt=71
source "$(dirname "$0")/lib.sh"
seed=${FAULTS_SEED:-9}
cycles=${FAULTS_CYCLES:-12}
RANDOM=$seed
log "domain $ROADFLEET_DDS_DOMAIN, seed $seed, $cycles cycles, work dir $work"
write_configs
simulate "$here/faults_scenario.yaml"
vehicles=(veh-01 veh-02 veh-03 veh-04)
t0=$(date +%s)
start_store
start_solver
for v in "${vehicles[@]}"; do start_agent "$v" "$work/sc/passes" --realtime; done

# Victims: 4 x solver, 4 x store, 4 x an agent (random vehicle), in seeded random order.
victims=()
for ((i = 0; i < cycles; ++i)); do
  case $(( i % 3 )) in 0) victims+=(solver) ;; 1) victims+=(store) ;; 2) victims+=("${vehicles[RANDOM % 4]}") ;; esac
done
for ((i = ${#victims[@]} - 1; i > 0; --i)); do j=$(( RANDOM % (i + 1) )); t=${victims[i]}; victims[i]=${victims[j]}; victims[j]=$t; done
declare -A kills=()
for ((i = 0; i < ${#victims[@]}; ++i)); do
  v=${victims[i]}
  sleep "$(( 1 + RANDOM % 5 )).$(( RANDOM % 10 ))"   # 1.0-5.9 s into the cycle
  log "cycle $((i + 1)): SIGKILL $v"
  kill9 "$v"
  kills[$v]=$(( ${kills[$v]:-0} + 1 ))
  sleep "0.$(( RANDOM % 10 ))"                         # down 0-0.9 s
  case $v in
    solver) start_solver ;; store) start_store ;; *) start_agent "$v" "$work/sc/passes" --realtime ;;
  esac
done
t_kills=$(date +%s)
log "kills done after $(( t_kills - t0 )) s: $(for k in "${!kills[@]}"; do printf '%s x%s ' "$k" "${kills[$k]}"; done)"

# Settle: every pass acked in the spools and the store holding the solver's last solves.
settled() {
  python3 "$here/check_state.py" "$work" --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 > "$work/check.txt" 2>&1
}
wait_until 240 "a settled state (every pass acked, the store up to date with the solver)" settled
log "settled $(( $(date +%s) - t_kills )) s after the last kill"
for v in "${vehicles[@]}"; do stop "$v"; done
stop solver
stop store
python3 "$here/check_state.py" "$work" --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 || fail "checks after shutdown"
n_start=$(grep -c -- "---- start" "$work"/*.log | awk -F: '{s += $2} END {print s}')
log "PASS: ${#victims[@]} SIGKILLs, $n_start process starts, $(( $(date +%s) - t0 )) s"
keep=0
