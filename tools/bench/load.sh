#!/usr/bin/env bash
# Heavier load run than the CTest one (tests/services/load/run_load.sh, label "load"):
# default 400 simulated vehicles in 8 agent processes at 8 passes/s for 10 minutes against
# the real fleet-solver and profile-store on loopback. Prints the agents' RESULT lines
# (released, acked exactly once, resends), the accepted rate, and VmRSS over time (CSV).
# Usage: tools/bench/load.sh [BUILD_DIR] [--vehicles N] [--processes P] [--rate R] [--duration-s T]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${ROADFLEET_BUILD_DIR:-$root/build}
if [[ $# -gt 0 && $1 != --* ]]; then build=$1; shift; fi
exec "$root/tests/services/load/run_load.sh" --fleetctl "$build/tools/fleetctl/fleetctl" \
  --solver "$build/services/fleet-solver/fleet-solver" --store "$build/services/profile-store/profile-store" \
  --agents "$build/tests/services/load/load_agents" --source-dir "$root" \
  --vehicles 400 --processes 8 --rate 8 --duration-s 600 "$@"
