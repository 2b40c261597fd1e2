#!/usr/bin/env bash
# deploy/systemd units: `systemd-analyze verify` on each (with /opt/roadfleet/bin/<program>
# pointed at the build's programs, since verify checks that ExecStart is executable), and
# `systemd-analyze security --offline` must rate each unit's exposure below 3.0 ("OK").
#   systemd_verify.sh --source-dir REPO --bin-dir DIR  (DIR/<program> for each unit)
# Skipped (77) where systemd-analyze is not installed.
set -euo pipefail
while [[ $# -gt 0 ]]; do
  case $1 in --source-dir) src=$2 ;; --bin-dir) bin=$2 ;; *) echo "unknown argument $1"; exit 2 ;; esac
  shift 2
done
command -v systemd-analyze > /dev/null || { echo "SKIP: systemd-analyze not available"; exit 77; }
work=$(mktemp -d /tmp/rf_systemd.XXXXXX)
trap 'rm -rf "$work"' EXIT
units=()
for f in "$src"/deploy/systemd/*.service; do
  name=$(basename "$f")
  [[ $name == *@.service ]] && name=${name/@.service/@veh-01.service}   # an instance of the template
  sed -E "s|/opt/roadfleet/bin/([a-z-]+)|$bin/\1|" "$f" > "$work/$name"
  units+=("$work/$name")
done
for u in "${units[@]}"; do
  prog=$(sed -nE 's|^ExecStart=([^ ]+).*|\1|p' "$u")
  [[ -x $prog ]] || { echo "FAIL: $(basename "$u"): ExecStart $prog not built"; exit 1; }
done
out=$(cd "$work" && systemd-analyze verify "${units[@]}" 2>&1) || { echo "FAIL: systemd-analyze verify:"; echo "$out"; exit 1; }
[[ -z $out ]] || { echo "FAIL: systemd-analyze verify warned:"; echo "$out"; exit 1; }
echo "systemd-analyze verify: ${#units[@]} units ok"
for u in "${units[@]}"; do
  level=$(cd "$work" && systemd-analyze security --offline=yes "$u" 2>&1 | sed -nE 's/.*Overall exposure level for [^:]*: ([0-9.]+).*/\1/p')
  [[ -n $level ]] || { echo "FAIL: no exposure level for $(basename "$u")"; exit 1; }
  echo "  $(basename "$u"): exposure $level"
  python3 -c "import sys; sys.exit(0 if float('$level') < 3.0 else 1)" || { echo "FAIL: exposure $level >= 3.0"; exit 1; }
done
echo "PASS"
