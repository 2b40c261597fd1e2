# The shared preamble of the service test scripts (sourced by tests/services/e2e, hostile,
# load, faults/lib.sh and tests/security): command-line options into variables, required
# executables checked, a private DDS domain, a work directory, background processes
# stopped on exit, fail/stop helpers.
#
#   source "$src_of_script/../../harness.sh"
#   harness_init NAME SALT "EXE_OPTIONS" "OTHER_OPTIONS" "$@"
#
#  - EXE_OPTIONS: `--<name> EXE` options that must name an executable (variable <name>);
#    `--source-dir DIR` (variable src, made absolute) is always required.
#  - OTHER_OPTIONS: further `--<option> VALUE` the script takes, `option` or `option=variable`
#    (default variable: the option with - as _); the script sets their defaults first.
#  - `--keep` keeps the work directory whatever the outcome (keep_always=1).
#  - ROADFLEET_DDS_DOMAIN = (pid + SALT) % 230: parallel tests and sessions do not cross-talk.
#  - work: a new /tmp/rf_NAME.XXXXXX, removed on exit once the script set keep=0 (its pass),
#    else kept and named.
#  - pids: background processes the script started; each gets SIGTERM on exit.
# A bad command line exits 2 with the option named.
set -euo pipefail

pids=()
keep=1
keep_always=0
harness_log_lines=15  # lines of each log shown by fail

harness_init() {
  local name=$1 salt=$2 exes=$3 others=$4 opt var spec found
  shift 4
  harness_name=$name
  while [[ $# -gt 0 ]]; do
    if [[ $1 == --keep ]]; then keep_always=1; shift; continue; fi
    opt=${1#--} found=
    [[ $1 == --* ]] || { echo "$name: unknown argument $1" >&2; exit 2; }
    for spec in $exes source-dir=src $others; do
      if [[ ${spec%%=*} == "$opt" ]]; then
        found=1
        var=${spec#*=}
        [[ $spec == *=* ]] || var=${opt//-/_}
      fi
    done
    [[ -n $found ]] || { echo "$name: unknown argument $1" >&2; exit 2; }
    [[ $# -ge 2 ]] || { echo "$name: $1 needs a value" >&2; exit 2; }
    printf -v "$var" '%s' "$2"
    shift 2
  done
  for var in $exes; do
    [[ -x ${!var:-} ]] || { echo "$name: --$var: executable missing or not found" >&2; exit 2; }
  done
  [[ -d ${src:-} ]] || { echo "$name: --source-dir: directory missing or not found" >&2; exit 2; }
  src=$(cd "$src" && pwd)
  reserve_dds_domain "$salt"
  work=$(mktemp -d "/tmp/rf_$name.XXXXXX")
  trap harness_cleanup EXIT
}

# reserve_dds_domain SALT: exports ROADFLEET_DDS_DOMAIN, a domain no other test on this machine
# holds, from (pid + SALT) % 230 on. Tests run in parallel (ctest -j), and two on one domain
# see each other's services (CI: the scale-out test's agents matched the load test's solver
# as a fourth reader of fleet/passes and waited for a third in vain). The hold is a directory
# /tmp/roadfleet-dds-domain-N.lock with the holder's pid; a holder that is gone frees it.
harness_domain_lock=
reserve_dds_domain() {
  local d0=$(( ($$ + $1) % 230 )) i d lock owner
  for ((i = 0; i < 230; ++i)); do
    d=$(( (d0 + i) % 230 )) lock=/tmp/roadfleet-dds-domain-$d.lock
    owner=$(cat "$lock/pid" 2>/dev/null || true)
    if [[ -n $owner ]] && ! kill -0 "$owner" 2>/dev/null; then rm -rf "$lock"; fi
    if mkdir "$lock" 2>/dev/null; then
      echo $$ > "$lock/pid"
      harness_domain_lock=$lock
      export ROADFLEET_DDS_DOMAIN=$d
      return 0
    fi
  done
  echo "no free DDS domain (230 held: /tmp/roadfleet-dds-domain-*.lock)" >&2
  exit 2
}

release_dds_domain() { if [[ -n $harness_domain_lock ]]; then rm -rf "$harness_domain_lock"; fi; }

harness_cleanup() {
  release_dds_domain
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [[ $keep == 0 && $keep_always == 0 ]]; then rm -rf "$work"; else echo "logs kept in $work"; fi
}

# fail MESSAGE: prints it and the end of every log in the work dir (to stderr: also from
# inside a command substitution), exits 1.
fail() {
  {
    echo "FAIL: $*"
    for f in "$work"/*.log; do
      [[ -f $f ]] || continue
      echo "== $f"
      grep -v "partly covered" "$f" | tail -n "$harness_log_lines" || true
    done
  } >&2
  exit 1
}

# stop PID NAME: SIGTERM, wait, require exit 0.
stop() {
  kill -TERM "$1"
  local rc=0
  wait "$1" || rc=$?
  [[ $rc == 0 ]] || fail "$2 exited with $rc after SIGTERM"
}
