#!/usr/bin/env bash
# Capacity benchmark (issue 10): at least 1000 simulated vehicles, compressed in time,
# through the real fleet-solver and profile-store on this machine. The load test's driver
# (tests/services/load/run_load.sh: load_agents processes running the vehicle-agent's
# AgentCore and spool, one pass per vehicle per round, each round an hour later) with a
# bigger fleet: prints the agents' RESULT lines (released, acked exactly once, resends),
# the accepted rate against the offered one from the steady start (every vehicle has
# driven once) to the end of the release, and the VmRSS of each service over time (CSV).
# Exit status as run_load.sh (rate >= 90 % of the offered one, zero loss, RSS flat).
# README "Capacity" has the figures and the model built on them.
# Usage: tools/bench/capacity.sh [BUILD_DIR] [--vehicles 1000] [--processes 4] [--rate 8] [--duration-s 240]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${ROADFLEET_BUILD_DIR:-$root/build}
if [[ $# -gt 0 && $1 != --* ]]; then build=$1; shift; fi
# tools/bench/load.sh with the capacity defaults (later options win)
exec "$root/tools/bench/load.sh" "$build" --vehicles 1000 --processes 4 --rate 8 --duration-s 240 "$@"
