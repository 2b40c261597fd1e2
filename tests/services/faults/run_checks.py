"""What the services' run checkers share (faults/check_state.py, scaleout/check_scaleout.py).

The problem list, read-only SQLite, the passes the agents had, the spool check, the verdict.
"""
import collections, glob, os, sqlite3, sys

problems = []


def check(cond, what):
    if not cond:
        problems.append(what)
    return cond


def ro(path):
    return sqlite3.connect(f"file:{path}?mode=ro", uri=True)


def source_passes(work):
    """pass_id -> vehicle_id of the agents' source, WORK/sc/passes/*.csv (fleet-pass/1 headers)."""
    source = {}
    for f in sorted(glob.glob(os.path.join(work, "sc/passes/*.csv"))):
        hdr = {}
        with open(f) as fh:
            for line in fh:
                if not line.startswith("#"):
                    break
                if "=" in line:
                    k, v = line[1:].strip().split("=", 1)
                    hdr[k] = v
        source[f"{hdr['vehicle_id']}@{hdr['start_utc']}"] = hdr["vehicle_id"]
    print(f"source: {len(source)} passes of {len(set(source.values()))} vehicles")
    return source


def check_spools(work, source):
    """Every pass of the source accepted in its agent's spool (WORK/agent-<vehicle>.sqlite)."""
    states = collections.Counter()
    for v in sorted(set(source.values())):
        rows = dict(ro(os.path.join(work, f"agent-{v}.sqlite")).execute("SELECT pass_id, state FROM spool").fetchall())
        for pid, vv in source.items():
            if vv == v:
                states[rows.get(pid, "missing")] += 1
    print(f"spools: {dict(states)}")
    check(states.get("accepted", 0) == len(source), f"spools: {dict(states)}, expected {len(source)} accepted")


def verdict():
    """Exit 1 listing the problems, else say all checks hold."""
    if problems:
        print("PROBLEMS:\n  " + "\n  ".join(problems))
        sys.exit(1)
    print("all checks hold")
