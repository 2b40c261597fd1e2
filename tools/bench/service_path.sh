#!/usr/bin/env bash
# Service-path benchmark on this machine (loopback, UDP loopback profile, own DDS domain),
# the real profile-store and fleet-solver, a simulated campaign (fleet-pass/1 directory)
# sent twice by fleet_solver_ingest_bench (passes converted to fleet/passes samples
# beforehand and written as fast as reliable DDS takes them, as a vehicle-agent sends them
# but without its CSV parsing and spool):
#   A. the fleet's first campaign: vehicles uncalibrated, sections solved by consensus;
#   B. the same fleet a day later (new pass ids): every vehicle calibrated by A, sections
#      solved on the fast path (no search, docs/decisions.md D25).
# Per campaign: ingest passes/s (first write -> last ack), the latency from the last pass
# written to the last profile revision stored by the profile store (its debug log: after
# that line every section is queryable with all its passes), and where the solver's time
# went (fleet/health timing counters: convert, match, encode, commit, load, solve). Then
# raw Fast DDS for the same payload (transport_bench). Each figure is printed against its
# goal (issue 10): ingest >= 50 % of raw Fast DDS, latency <= 2 s, fast path >= 50
# sections/s. Exit 0 whatever the figures (a benchmark, not a test).
# Usage: tools/bench/service_path.sh [BUILD_DIR] [SCENARIO_YAML]
#   default build dir build/ (or $ROADFLEET_BUILD_DIR), scenario config/scenario/demo.yaml;
#   ROADFLEET_BENCH_SOLVE_THREADS overrides fleet_solver.solve_threads (0: one per core).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-${ROADFLEET_BUILD_DIR:-$root/build}}
scenario=${2:-$root/config/scenario/demo.yaml}
fleetctl=$build/tools/fleetctl/fleetctl
ingest=$build/services/fleet-solver/fleet_solver_ingest_bench
work=$(mktemp -d /tmp/rf_bench.XXXXXX)
export ROADFLEET_DDS_DOMAIN=$(( ($$ + 57) % 230 ))
pids=()
trap 'for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; [[ -n ${ROADFLEET_BENCH_KEEP:-} ]] || rm -rf "$work"' EXIT
log_time() {  # spdlog "[YYYY-mm-dd HH:MM:SS.mmm]" of a line -> epoch seconds
  date -d "$(sed -E 's/^\[([^]]+)\].*/\1/' <<< "$1")" +%s.%N
}
# Service configs as in config/services, with absolute paths; the store logs every stored revision.
sed -e "s|^dds_config: *\([^ ]*\)|dds_config: $root/config/dds/dds.yaml|" -e 's|^log_level: .*|log_level: debug|' \
  "$root/config/services/profile-store.yaml" > "$work/profile-store.yaml"
sed -e "s|^dds_config: *\([^ ]*\)|dds_config: $root/config/dds/dds.yaml|" \
  -e "s|^  pipeline_config: .*|  pipeline_config: $root/config/pipeline.yaml|" \
  "$root/config/services/fleet-solver.yaml" > "$work/fleet-solver.yaml"
[[ -n ${ROADFLEET_BENCH_SOLVE_THREADS:-} ]] &&
  sed -i "s|^  solve_threads: .*|  solve_threads: $ROADFLEET_BENCH_SOLVE_THREADS|" "$work/fleet-solver.yaml"

"$fleetctl" simulate --out "$work/sc" --config "$scenario" > "$work/simulate.log" 2>&1
n_passes=$(ls "$work/sc/passes" | wc -l)
bytes=$(du -cb "$work/sc/passes"/*.csv | tail -n 1 | cut -f1)
samples=$(( $(cat "$work/sc/passes"/*.csv | grep -vc '^#\|^t_s') / n_passes ))
rate=$(grep -m1 sample_rate_hz "$scenario" | sed 's/.*: *//; s/ .*//')
echo "campaign: $n_passes passes, $samples samples each on average at $rate Hz, $((bytes / 1024)) KiB of CSV;" \
     "solver: $(grep -o 'solve_threads: *[0-9]*' "$work/fleet-solver.yaml"), $(nproc) hardware threads," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"

"$build/services/profile-store/profile-store" --config "$work/profile-store.yaml" --db "$work/store.sqlite" \
  > "$work/store.log" 2>&1 &
pids+=($!)
"$build/services/fleet-solver/fleet-solver" --config "$work/fleet-solver.yaml" \
  --roads "$work/sc/roads.geojson" --state "$work/solver.sqlite" > "$work/solver.log" 2>&1 &
pids+=($!)
sleep 4  # discovery and the solver's revision_sync_s (3 s): nothing is published before

solver_counters() {  # the fleet-solver's fleet/health counters as "name value" lines
  "$fleetctl" status --json --timeout 3 2>/dev/null | python3 -c '
import json, sys
for s in json.load(sys.stdin):
    if s.get("service_kind") == "fleet-solver":
        for k, v in s["counters"].items(): print(k, v)
        break'
}
# Quiet: no solver or store log line for 6 s and the solver queue empty.
wait_settled() {
  local start now age_s age_p
  start=$(date +%s)
  while :; do
    now=$(date +%s)
    age_s=$(( now - $(stat -c %Y "$work/solver.log") )); age_p=$(( now - $(stat -c %Y "$work/store.log") ))
    if (( age_s >= 6 && age_p >= 6 )); then
      solver_counters | awk '$1 == "queue_length" && $2 == 0 { found = 1 } END { exit !found }' && return 0
    fi
    if (( now - start > ${ROADFLEET_BENCH_TIMEOUT_S:-600} )); then
      echo "timeout waiting for the solver"; tail -n 5 "$work/solver.log"; exit 1
    fi
    sleep 1
  done
}

phase() {  # ID DESCRIPTION DAY_SHIFT
  local name=$1 desc=$2 shift_days=$3 line t0 t_last_write t_ack n stored_line t_stored
  solver_counters > "$work/counters_before_$name"
  local stored_before
  stored_before=$(grep -c ': stored ' "$work/store.log" || true)
  line=$("$ingest" --dds "$root/config/dds/dds.yaml" --passes "$work/sc/passes" --day-shift "$shift_days" \
         2> "$work/ingest_$name.err" | tee "$work/ingest_$name.log" | grep '^INGEST') || true
  [[ -n $line ]] || { echo "ingest bench failed:"; cat "$work/ingest_$name.err"; exit 1; }
  read -r n t0 t_last_write t_ack < <(awk '{ print $3, $9, $11, $13 }' <<< "$line")
  wait_settled
  solver_counters > "$work/counters_after_$name"
  stored_line=$(grep ': stored ' "$work/store.log" | tail -n 1)
  t_stored=$(log_time "$stored_line")
  local n_stored=$(( $(grep -c ': stored ' "$work/store.log") - stored_before ))
  python3 - "$work/counters_before_$name" "$work/counters_after_$name" "$name" "$n" "$t0" "$t_last_write" "$t_ack" \
      "$t_stored" "$n_stored" "$work/solver.log" "$desc" <<'PY'
import re, sys, datetime
def counters(path):
    d = {}
    for line in open(path):
        k, v = line.split()
        d[k] = float(v)
    return d
b, a = counters(sys.argv[1]), counters(sys.argv[2])
name, n = sys.argv[3], int(sys.argv[4])
t0, t_write, t_ack, t_stored, n_stored = map(float, sys.argv[5:10])
d = {k: a.get(k, 0) - b.get(k, 0) for k in a}
print(f"{name}. {sys.argv[11]}:")
print(f"  ingest:   {n} passes, first write -> last ack {t_ack - t0:.2f} s: {n / (t_ack - t0):.1f} passes/s "
      f"({d['passes_accepted']:.0f} accepted, {d['commits']:.0f} state DB transactions)")
print(f"  latency:  last pass written -> last of {n_stored:.0f} profile revisions stored: {t_stored - t_write:.2f} s")
print(f"  solves:   {d['sections_solved']:.0f} ({d['fast_path_solves']:.0f} on the fast path), {d['solve_seconds_total']:.2f} s "
      f"of solve time: {d['sections_solved'] / d['solve_seconds_total'] if d['solve_seconds_total'] else 0:.2f} sections/s per thread")
parts = [("convert", "convert_seconds_total"), ("match", "match_seconds_total"), ("encode", "encode_seconds_total"),
         ("commit", "commit_seconds_total"), ("load", "load_seconds_total"), ("solve", "solve_seconds_total")]
total = sum(d[k] for _, k in parts)
print("  time:     " + ", ".join(f"{p} {d[k]:.2f} s ({100 * d[k] / total:.0f} %)" for p, k in parts if total)
      + f"; per pass: match {1000 * d['match_seconds_total'] / max(n, 1):.0f} ms, "
      f"commit {1000 * d['commit_seconds_total'] / max(n, 1):.1f} ms")
# Fast path, wall clock over all solve threads: from the start of the first fast-path
# solve of this phase to the end of the last one (solver log: end time and duration).
if d["fast_path_solves"] > 0:
    ends, starts = [], []
    for line in open(sys.argv[10]):
        # "..., revision R, <seconds> s, passes <digest>" (the digest since D26)
        m = re.match(r"\[([^]]+)\].*: calibrated_fast_path .* ([0-9.]+) s(?:, passes \w*)?$", line)
        if not m: continue
        t = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").replace(tzinfo=datetime.timezone.utc).timestamp()
        if t < t0: continue
        ends.append(t); starts.append(t - float(m.group(2)))
    k = d["fast_path_solves"]
    per_thread = k / d["fast_path_seconds_total"]
    wall = len(ends) / (max(ends) - min(starts)) if ends else 0
    print(f"  fast path: {k:.0f} solves, {per_thread:.2f} sections/s per thread, {wall:.2f} sections/s wall "
          f"(all threads, first start -> last end)")
    open(sys.argv[1] + ".fast", "w").write(f"{wall} {per_thread}\n")
open(sys.argv[1] + ".fig", "w").write(f"{n / (t_ack - t0)} {t_stored - t_write}\n")
PY
}
phase A "first campaign (uncalibrated vehicles)" 0
phase B "the same fleet a day later (calibrated by A)" 1

duration=$(awk -v n="$samples" -v r="$rate" 'BEGIN { printf "%.3f", n / r }')
echo "raw Fast DDS (transport_bench, same payload: $duration s at $rate Hz, UDP loopback):"
"$build/libs/transport/transport_bench" --seconds "$duration" --rate "$rate" --count 100 --profile udp 2>&1 \
  | tee "$work/raw.log" | sed 's/^/  /'
raw=$(grep -o '[0-9.]* samples/s' "$work/raw.log" | tail -n 1 | cut -d' ' -f1)
read -r ingest_a lat_a < "$work/counters_before_A.fig"
read -r ingest_b lat_b < "$work/counters_before_B.fig"
fast_wall=0
[[ -f $work/counters_before_B.fast ]] && read -r fast_wall fast_thread < "$work/counters_before_B.fast"
awk -v r="$raw" -v ia="$ingest_a" -v ib="$ingest_b" -v la="$lat_a" -v lb="$lat_b" -v f="$fast_wall" 'BEGIN {
  printf "goals (issue 10; this machine, load average at the end %s):\n", "'"$(cut -d' ' -f1 /proc/loadavg)"'";
  printf "  ingest >= 50 %% of raw Fast DDS (%.1f samples/s): A %.1f passes/s = %.0f %%, B %.1f = %.0f %%  [%s]\n",
         r, ia, 100 * ia / r, ib, 100 * ib / r, ((ia >= 0.5 * r && ib >= 0.5 * r) ? "met" : "NOT met");
  printf "  last publish -> all profiles queryable <= 2 s: A %.2f s, B %.2f s  [A %s, B %s]\n",
         la, lb, ((la <= 2) ? "met" : "NOT met"), ((lb <= 2) ? "met" : "NOT met");
  printf "  fast path >= 50 sections/s: B %.2f sections/s  [%s]\n", f, ((f >= 50) ? "met" : "NOT met");
}'
