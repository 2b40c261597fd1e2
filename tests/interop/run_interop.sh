#!/usr/bin/env bash
# Fast DDS -> Cyclone DDS late-joiner interop: publish N SectionProfiles with Fast DDS,
# then start the Cyclone subscriber and require all N with correct values.
# Usage: run_interop.sh PUBLISHER SUBSCRIBER CYCLONE_XML [N]
set -euo pipefail
pub=$1 sub=$2 xml=$3 n=${4:-60}
domain=$(( ($$ + 7) % 230 ))
log=$(mktemp)
"$pub" "$domain" "$n" 60 >"$log" 2>&1 &
pub_pid=$!
trap 'kill "$pub_pid" 2>/dev/null || true; wait "$pub_pid" 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 1 200); do
  grep -q READY "$log" && break
  kill -0 "$pub_pid" 2>/dev/null || { cat "$log"; echo "publisher died"; exit 1; }
  sleep 0.05
done
grep -q READY "$log" || { cat "$log"; echo "publisher not ready"; exit 1; }
echo "Fast DDS publisher ready on domain $domain ($n sections); starting Cyclone subscriber"
CYCLONEDDS_URI="file://$xml" "$sub" "$domain" "$n" 30
