#!/usr/bin/env bash
# Trends through the services: tools/campaign_twice.sh runs small_scenario.yaml, then
# small_deteriorated.yaml (same road and fleet, section 2 elevation x 1.8, other drives, three
# months later) through profile-store, fleet-solver and the vehicle agents. Checks that
#  - the deteriorated section's history holds revisions of both campaigns, and its IRI grew
#    by at least 40 % (the road's elevation there x 1.8; IRI is linear in elevation);
#  - the unchanged fully covered sections 1 and 3 moved by less than 20 % (two campaigns'
#    estimation errors; each is within 15 % of the truth, run_e2e.sh);
#  - the later campaign's export has an ERD file per section and the IRI intervals.
set -euo pipefail
src=$(cd "$(dirname "$0")/../../.." && pwd)
[[ -n ${ROADFLEET_BUILD_DIR:-} ]] || { echo "run_twice.sh: ROADFLEET_BUILD_DIR not set"; exit 2; }
source "$src/tests/harness.sh"
reserve_dds_domain 97
work=$(mktemp -d /tmp/rf_twice.XXXXXX)
trap 'rm -rf "$work"; release_dds_domain' EXIT
if ! "$src/tools/campaign_twice.sh" --first "$src/tests/services/e2e/small_scenario.yaml" \
    --later "$src/tests/services/e2e/small_deteriorated.yaml" --out "$work/out" --timeout 200; then
  for f in "$work"/out/logs/*.log; do echo "== $f"; grep -v "partly covered" "$f" | tail -n 10; done
  echo "FAIL: campaign_twice.sh"; exit 1
fi
python3 - "$work/out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
trend = {r["section_id"]: r for r in csv.DictReader(open(os.path.join(out, "trend.csv")))}
print("trend:", {k: v["change"] for k, v in trend.items()})
assert "R1/fwd/2" in trend, "no trend for the deteriorated section"
hist = json.load(open(os.path.join(out, "history", "R1_fwd_2.json")))
r = trend["R1/fwd/2"]
assert len(hist) >= 2 and int(r["revision_later"]) > int(r["revision_first"]), ("history", len(hist), r)
assert float(r["change"]) >= 0.40, ("deteriorated section's IRI change", r)
for sid in ("R1/fwd/1", "R1/fwd/3"):
    assert sid in trend and abs(float(trend[sid]["change"])) < 0.20, ("unchanged section moved", sid, trend.get(sid))
erd = os.listdir(os.path.join(out, "export", "erd", "sections"))
assert len(erd) >= 3, erd
assert os.path.getsize(os.path.join(out, "export", "iri", "iri_100m.csv")) > 0
print(f"R1/fwd/2: {len(hist)} revisions, IRI {r['iri_first_m_per_km']} -> {r['iri_later_m_per_km']} m/km "
      f"({100 * float(r['change']):+.1f} %); sections 1, 3: {trend['R1/fwd/1']['change']}, {trend['R1/fwd/3']['change']}")
PY
echo PASS
