#!/usr/bin/env python3
"""Fleet-common error terms of the IRI interval (libs/pipeline iri_interval.h, D18) from a
campaign matrix run (OUT/sections.csv of tools/studies/campaign_matrix).

  interval_tuning.py tune/sections.csv --search            # choose m_low, m_high on the tuning set
  interval_tuning.py heldout/sections.csv --m 0.08 0.12     # judge given values on other seeds

The interval is recomputed from each section's bootstrap percentiles exactly as
combine_iri_interval does; sections solved on less than --min-length m are left out as in
the matrix summary. --search picks the smallest (m_low + m_high) whose coverage is at least
--target, on the file given (use it on the tuning set only).
"""
import argparse
import csv
import math


def load(path, min_length):
    rows = []
    for r in csv.DictReader(open(path)):
        try:
            est, true = float(r["iri_estimate_m_per_km"]), float(r["iri_true_m_per_km"])
            blo, bhi = float(r["iri_bootstrap_low_m_per_km"]), float(r["iri_bootstrap_high_m_per_km"])
            length = float(r["reported_length_m"])
        except (ValueError, KeyError):
            continue
        if not (math.isfinite(est) and math.isfinite(true)) or length < min_length:
            continue
        rows.append((est, true, blo, bhi, r))
    return rows


def interval(est, blo, bhi, m_lo, m_hi):
    d_lo = max(0.0, est - blo) if math.isfinite(blo) else 0.0
    d_hi = max(0.0, bhi - est) if math.isfinite(bhi) else 0.0
    return max(0.0, est - math.hypot(d_lo, m_lo * est)), est + math.hypot(d_hi, m_hi * est)


def coverage(rows, m_lo, m_hi):
    inside, widths = 0, []
    below = above = 0
    for est, true, blo, bhi, _ in rows:
        lo, hi = interval(est, blo, bhi, m_lo, m_hi)
        inside += lo <= true <= hi
        below += true < lo
        above += true > hi
        widths.append((hi - lo) / est)
    widths.sort()
    return inside / len(rows), widths[len(widths) // 2], below, above


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sections_csv")
    ap.add_argument("--m", nargs=2, type=float, metavar=("M_LOW", "M_HIGH"))
    ap.add_argument("--search", action="store_true")
    ap.add_argument("--target", type=float, default=0.90)
    ap.add_argument("--min-length", type=float, default=50.0)
    a = ap.parse_args()
    rows = load(a.sections_csv, a.min_length)
    print(f"{len(rows)} solved sections")
    c, w, b, h = coverage(rows, 0.0, 0.0)
    print(f"bootstrap alone: coverage {100 * c:.1f} %, median width {100 * w:.1f} % (truth below {b}, above {h})")
    if a.m:
        c, w, b, h = coverage(rows, *a.m)
        print(f"m_low {a.m[0]:.3f} m_high {a.m[1]:.3f}: coverage {100 * c:.1f} %, median width {100 * w:.1f} % "
              f"(truth below {b}, above {h})")
    if a.search:
        grid = [k / 100 for k in range(0, 41)]
        best = None
        for m_lo in grid:
            for m_hi in grid:
                c, w, b, h = coverage(rows, m_lo, m_hi)
                if c >= a.target and (best is None or (m_lo + m_hi, w) < (best[0] + best[1], best[3])):
                    best = (m_lo, m_hi, c, w, b, h)
        if best:
            print(f"smallest m_low + m_high with coverage >= {100 * a.target:.0f} %: m_low {best[0]:.2f} "
                  f"m_high {best[1]:.2f} -> coverage {100 * best[2]:.1f} %, median width {100 * best[3]:.1f} % "
                  f"(truth below {best[4]}, above {best[5]})")
        else:
            print("no m_low, m_high <= 0.40 reaches the target")


if __name__ == "__main__":
    main()
