#!/usr/bin/env python3
"""Checks the databases of a fault test run against the passes the agents had.

check_state.py WORK --inner R1/fwd/1,R1/fwd/2,R1/fwd/3 [--lost-db]
  WORK holds sc/passes/*.csv (the agents' source), agent-<vehicle>.sqlite (spools),
  solver.sqlite, store.sqlite and the services' logs.
Exit 0 when every check holds; prints the figures either way. --lost-db: the solver's
state DB was deleted mid-run, so the solver knows only the passes since.
"""
import argparse, collections, glob, os, re, sys

from run_checks import check, check_spools, problems, ro, source_passes, verdict

ap = argparse.ArgumentParser()
ap.add_argument("work")
ap.add_argument("--inner", default="")
ap.add_argument("--lost-db", action="store_true")
a = ap.parse_args()
W = a.work
source = source_passes(W)

# 1. integrity of every database.
dbs = sorted(glob.glob(os.path.join(W, "*.sqlite")))
for db in dbs:
    r = ro(db).execute("PRAGMA integrity_check").fetchall()
    check(r == [("ok",)], f"{os.path.basename(db)}: integrity_check {r[:3]}")
print(f"integrity_check: {len(dbs)} databases, " + ("all ok" if not any("integrity" in p for p in problems) else "NOT ok"))

# 2. spools: every pass acked as accepted, none pending, none rejected.
check_spools(W, source)

# 3. the solver: each pass once, accepted; sections all solved (not dirty).
sv = ro(os.path.join(W, "solver.sqlite"))
passes = sv.execute("SELECT pass_id, accepted, reason FROM passes").fetchall()
ids = collections.Counter(p[0] for p in passes)
check(all(n == 1 for n in ids.values()), "solver: a pass stored twice")
if not a.lost_db:
    check(set(ids) == set(source), f"solver: passes {sorted(set(source) ^ set(ids))} differ from the source")
rejected = [p for p in passes if not p[1]]
check(not rejected, f"solver: rejected passes {rejected}")
print(f"solver: {len(passes)} passes stored, {sum(p[1] for p in passes)} accepted, {len(rejected)} rejected")
sections = {r[0]: r[1:] for r in sv.execute(
    "SELECT section_id, revision, dirty, n_passes, n_vehicles, updated_unix_ns, status FROM sections")}
dirty = [s for s, r in sections.items() if r[1]]
inner = [s for s in a.inner.split(",") if s]
check(not set(dirty) & set(inner), f"solver: fully covered sections still dirty {sorted(set(dirty) & set(inner))}")
if dirty:
    print(f"solver: sections waiting for more vehicles {dirty}")

# 4. the store: latest revision of each section is the solver's last solve, exactly.
st = ro(os.path.join(W, "store.sqlite"))
latest = {r[0]: r[1:] for r in st.execute(
    "SELECT s.section_id, r.revision, r.n_passes, r.n_vehicles, r.updated_unix_ns FROM sections s "
    "JOIN section_revisions r ON r.section_id = s.section_id AND r.revision = s.latest_revision")}
history = collections.defaultdict(list)
for sid, rev in st.execute("SELECT section_id, revision FROM section_revisions ORDER BY section_id, revision"):
    history[sid].append(rev)
for sid, (rev, dirty_, n_p, n_v, t, status) in sorted(sections.items()):
    if rev == 0 or status not in ("solved", "calibrated_fast_path"):  # last solve published nothing
        continue
    if check(sid in latest, f"store: section {sid} (solver revision {rev}) missing"):
        srev, sn_p, sn_v, st_ = latest[sid]
        check((srev, sn_p, sn_v, st_) == (rev, n_p, n_v, t),
              f"store: {sid} latest revision {srev} ({sn_p} passes, {sn_v} vehicles, t {st_}) is not the solver's "
              f"last solve, revision {rev} ({n_p} passes, {n_v} vehicles, t {t})")
n_accepted = sum(p[1] for p in passes)
for sid in inner:
    if check(sid in latest, f"store: inner section {sid} missing"):
        check(latest[sid][1] == n_accepted,
              f"store: inner section {sid} has {latest[sid][1]} passes, {n_accepted} were accepted")
gaps = {s: sorted(set(range(h[0], h[-1] + 1)) - set(h)) for s, h in history.items()}
print("store: " + ", ".join(f"{s} revisions {h[0]}..{h[-1]} ({len(h)} stored"
                            + (f", {len(gaps[s])} superseded while it was down" if gaps[s] else "") + ")"
                            for s, h in sorted(history.items())))

# 5. revisions published by the solver (its logs): each (section, revision) once, except a
#    solve logged but killed before it left the process (solved again under the same number).
pub = collections.Counter()
for f in glob.glob(os.path.join(W, "solver*.log")):
    for m in re.finditer(r"section (\S+): \S+ \(\d+ passes, \d+ vehicles\).*revision (\d+)", open(f).read()):
        pub[(m.group(1), int(m.group(2)))] += 1
twice = {k: n for k, n in pub.items() if n > 1}
print(f"solver logs: {len(pub)} (section, revision) published, {len(twice)} logged twice {sorted(twice)}")
for (sid, rev), n in twice.items():  # a reused number must never have reached the store twice
    check(sid not in latest or latest[sid][0] >= rev, f"revision {rev} of {sid} reused")

verdict()
