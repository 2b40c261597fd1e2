#!/usr/bin/env python3
"""Checks a scale-out run (run_scaleout.sh) and prints its figures.

check_scaleout.py WORK --tol REL --kill-time UNIX_S
  WORK holds sc/passes/*.csv, agent-<vehicle>.sqlite, solver-<i>.log, store-<i>.sqlite,
  sections.json (fleetctl sections of the surviving store) and ref/sections.csv (the
  offline fleetctl solve of the same passes).
"""
import argparse, collections, csv, datetime, glob, json, os, re, struct, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "faults"))
from run_checks import check, check_spools, problems, ro, source_passes, verdict  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("work")
ap.add_argument("--tol", type=float, default=0.05)
ap.add_argument("--exact", action="store_true")
ap.add_argument("--kill-time", type=float, default=0.0)
a = ap.parse_args()
W = a.work
source = source_passes(W)

# 1. Every pass accepted in its agent's spool.
check_spools(W, source)

# 2. Acks: exactly one written per pass over all solvers (the killed one's log included).
logs = {os.path.basename(f)[:-4]: open(f).read() for f in sorted(glob.glob(os.path.join(W, "solver-*.log")))}
acks = collections.Counter()
acks_by = collections.Counter()
for name, text in logs.items():
    for m in re.finditer(r"pass (\S+): ack written \((\w+)\)", text):
        acks[m.group(1)] += 1
        acks_by[name] += 1
print(f"acks written: {sum(acks.values())} for {len(acks)} passes ({dict(sorted(acks_by.items()))})")
check(set(acks) == set(source), f"acked passes {sorted(set(acks) ^ set(source))} differ from the source")
twice = {p: n for p, n in acks.items() if n != 1}
check(not twice, f"passes acked more than once: {twice}")

# 2b. Every solver that lived to the end stored every pass (what a take-over needs).
for db in sorted(glob.glob(os.path.join(W, "solver-*.sqlite"))):
    name = os.path.basename(db)[:-7]
    ids = {r[0] for r in ro(db).execute("SELECT pass_id FROM passes WHERE accepted")}
    print(f"{name}: {len(ids)} passes stored")
    if name != "solver-2":  # the killed one stopped mid-campaign
        check(ids == set(source), f"{name}: passes {sorted(set(source) - ids)} not stored")

# 3. Solves: never the same section from the same pass set twice, never one revision twice.
solve_re = re.compile(r"section (\S+): (\S+) \((\d+) passes, (\d+) vehicles\), IRI (\S+) m/km.*revision (\d+), \S+ s, passes (\w+)")
solves = []  # (solver, section, status, n_passes, revision, digest)
for name, text in logs.items():
    for m in solve_re.finditer(text):
        solves.append((name, m.group(1), m.group(2), int(m.group(3)), int(m.group(6)), m.group(7)))
by_digest = collections.Counter((s[1], s[5]) for s in solves)
by_rev = collections.Counter((s[1], s[4]) for s in solves)
per_solver = collections.Counter(s[0] for s in solves)
print(f"solves published: {len(solves)} ({dict(sorted(per_solver.items()))}), "
      f"{len(set(s[1] for s in solves))} sections")
check(all(n == 1 for n in by_digest.values()),
      f"sections published twice from the same passes: {sorted(k for k, n in by_digest.items() if n > 1)}")
check(all(n == 1 for n in by_rev.values()),
      f"section revisions published twice: {sorted(k for k, n in by_rev.items() if n > 1)}")
skipped = sum(len(re.findall(r"another fleet-solver published it from the same", t)) for t in logs.values())
taken = [s for s in solves if s[0] != "solver-2" and s[1] in {x[1] for x in solves if x[0] == "solver-2"}]
print(f"sections solver-2 had published that another solver published later: "
      f"{len(set(s[1] for s in taken))}; take-overs not re-solved (same passes published already): {skipped}")
for name, text in logs.items():
    for t, members in re.findall(r"\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\].*fleet-solver members now: (.*)", text):
        unix = datetime.datetime.strptime(t, "%Y-%m-%d %H:%M:%S.%f").replace(tzinfo=datetime.timezone.utc).timestamp()
        after = f" ({unix - a.kill_time:+.2f} s after the kill)" if a.kill_time and unix > a.kill_time else ""
        print(f"  {name} at {t[11:]}: members {members}{after}")

# 4. Result equals the single-instance (offline) solve. The service's numbers from the
#    surviving store's file (full precision), the offline ones from its CSV files.
ref = {r["section_id"]: r for r in csv.DictReader(open(os.path.join(W, "ref/sections.csv")))
       if r.get("status") in ("solved", "calibrated_fast_path")}
listed = {s["section_id"] for s in json.load(open(os.path.join(W, "sections.json")))}
surviving = os.path.join(W, "store-2.sqlite") if os.path.exists(os.path.join(W, "store-2.sqlite")) else os.path.join(W, "store-1.sqlite")
got = {}
for sid, iri, blob, n_p, rev in ro(surviving).execute(
        "SELECT r.section_id, r.iri_m_per_km, r.elevations_blob, r.n_passes, r.revision FROM sections s "
        "JOIN section_revisions r ON r.section_id = s.section_id AND r.revision = s.latest_revision"):
    got[sid] = (iri, struct.unpack(f"<{len(blob) // 8}d", blob), n_p, rev)
print(f"sections: service {len(got)} ({len(listed)} listed by fleetctl sections), offline solve {len(ref)} with a profile")
check(set(got) == set(ref) == listed, f"sections differ: service only {sorted(set(got) - set(ref))}, "
      f"offline only {sorted(set(ref) - set(got))}, listed {sorted(listed)}")
worst = worst_z = 0.0
for sid in sorted(set(got) & set(ref)):
    (gi, z, n_p, rev), r = got[sid], ref[sid]
    ri = float(r["iri_m_per_km"])
    rel = abs(gi - ri) / ri
    worst = max(worst, rel)
    rz = [float(row["elevation_m"]) for row in csv.DictReader(open(os.path.join(W, "ref/profiles", sid.replace("/", "_") + ".csv")))]
    dz = max(abs(x - y) for x, y in zip(z, rz)) if len(z) == len(rz) else float("inf")
    worst_z = max(worst_z, dz)
    print(f"  {sid}: service IRI {gi:.6f} m/km ({n_p} passes, revision {rev}), offline {r['iri_m_per_km']} "
          f"({r['n_passes']} passes), {100 * (gi - ri) / ri:+.3g} %; {len(z)} elevations, max |difference| {dz:.2g} m")
    check(n_p == int(r["n_passes"]), f"{sid}: {n_p} passes, offline {r['n_passes']}")
    if a.exact:  # the offline CSV prints 6 significant digits of the IRI and 10 of the elevations
        check(f"{gi:.6g}" == r["iri_m_per_km"], f"{sid}: IRI {gi:.6g} vs offline {r['iri_m_per_km']}")
        # Not bit for bit: the service takes its passes in arrival order, the offline solve in
        # file order, which moves the last bits (measured: up to 5e-12 m on profiles of ~1e-2 m).
        check(dz <= 1e-11, f"{sid}: elevations differ from the offline solve by up to {dz:.3g} m (or in count)")
    else:
        check(rel <= a.tol, f"{sid}: IRI {gi} vs offline {ri} ({100 * rel:.2f} % > {100 * a.tol:.1f} %)")
print(f"worst difference to the offline solve: IRI {100 * worst:.3g} %, elevations {worst_z:.2g} m "
      + ("(required: the 6 digits of the IRI the offline CSV prints, elevations within 1e-11 m)" if a.exact else f"(tolerance {100 * a.tol:.3g} % of IRI)"))

# 5. Replicas: the restarted store holds the latest revision of every section the other holds.
def latest(db):
    return dict(ro(db).execute("SELECT section_id, latest_revision FROM sections").fetchall())
if os.path.exists(os.path.join(W, "store-2.sqlite")):
    s1, s2 = latest(os.path.join(W, "store-1.sqlite")), latest(os.path.join(W, "store-2.sqlite"))
    print(f"stores: profile-store-1 {len(s1)} sections, profile-store-2 {len(s2)}; same latest revisions: {s1 == s2}")
    check(s1 == s2, f"stores differ: {sorted(set(s1.items()) ^ set(s2.items()))}")

verdict()
