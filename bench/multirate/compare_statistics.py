#!/usr/bin/env python3
"""Compares the floc statistics of two ensembles of the same case (uniform vs multi-rate
integrator) at the latest time every member of both has reached (issue 9; docs/multirate.md).

For each quantity: the mean over seeds and the standard error of each ensemble, the
difference, and whether it lies within two standard errors of the difference
(sqrt(se_a^2 + se_b^2)). Works on ensembles still running (each member's time series so far).
With --at SECONDS it compares at that time instead, over the members that have reached it.
Ensembles made with the same ensemble seed give member k the same initial placement in both;
then a second table gives the paired differences B_k - A_k (mean, its standard error over the
pairs, and each pair), which are not blurred by the seed-to-seed scatter.

    python3 bench/multirate/compare_statistics.py ENSEMBLE_A ENSEMBLE_B [--at SECONDS]
"""
import csv
import glob
import math
import os
import sys

QUANTITIES = [
    ("mean_primaries_per_floc", "mean primaries per floc (Eq 22)"),
    ("mean_floc_radius_over_Rp", "mean R_F/R_p (Eq 21)"),
    ("collision_attempts", "collisions judged (Eq 10-13)"),
    ("collision_efficiency", "measured beta (successes / attempts)"),
    ("floc_count", "floc count"),
    ("breakages", "breakages"),
]


def members(folder):
    """(member name, its time series rows), in member order (m0000, m0001, ...)."""
    out = []
    for ts in sorted(glob.glob(os.path.join(folder, "members", "*", "timeseries.csv"))):
        rows = list(csv.DictReader(open(ts)))
        if rows:
            out.append((os.path.basename(os.path.dirname(ts)).split("-")[0], rows))
    return out


def at_time(rows, t):
    best = None
    for r in rows:
        if float(r["time_s"]) <= t * (1 + 1e-9):
            best = r
    return best


def stats(values):
    n = len(values)
    mean = sum(values) / n
    var = sum((v - mean) ** 2 for v in values) / (n - 1) if n > 1 else float("nan")
    return mean, math.sqrt(var / n) if n > 1 else float("nan")


def main():
    if len(sys.argv) not in (3, 5) or (len(sys.argv) == 5 and sys.argv[3] != "--at"):
        sys.exit(__doc__)
    a, b = members(sys.argv[1]), members(sys.argv[2])
    if len(sys.argv) == 5:
        t = float(sys.argv[4])
        a = [m for m in a if float(m[1][-1]["time_s"]) >= t * (1 - 1e-9)]
        b = [m for m in b if float(m[1][-1]["time_s"]) >= t * (1 - 1e-9)]
    if not a or not b:
        sys.exit("no member time series found (or none has reached the time asked)")
    if len(sys.argv) == 3:
        t = min(float(rows[-1]["time_s"]) for _, rows in a + b)
    print(f"time compared: {t:.4g} s; members: {len(a)} ({sys.argv[1]}) and {len(b)} ({sys.argv[2]})")
    print("| quantity | A mean +- se | B mean +- se | B - A | within 2 se |")
    print("|---|---|---|---|---|")
    for key, label in QUANTITIES:
        va = [float(at_time(rows, t)[key]) for _, rows in a]
        vb = [float(at_time(rows, t)[key]) for _, rows in b]
        ma, sa = stats(va)
        mb, sb = stats(vb)
        se = math.sqrt(sa * sa + sb * sb) if not (math.isnan(sa) or math.isnan(sb)) else float("nan")
        within = "n/a" if math.isnan(se) else ("yes" if abs(mb - ma) <= 2 * se else "NO")
        print(f"| {label} | {ma:.5g} +- {sa:.2g} | {mb:.5g} +- {sb:.2g} | {mb - ma:.3g} | {within} |")
    pairs = sorted(set(name for name, _ in a) & set(name for name, _ in b))
    if len(pairs) < 2:
        return
    rows_a, rows_b = dict(a), dict(b)
    print()
    print(f"paired differences B - A over members {', '.join(pairs)}:")
    print("| quantity | mean +- se | each pair |")
    print("|---|---|---|")
    for key, label in QUANTITIES:
        d = [float(at_time(rows_b[n], t)[key]) - float(at_time(rows_a[n], t)[key]) for n in pairs]
        md, sd = stats(d)
        print(f"| {label} | {md:.3g} +- {sd:.2g} | {', '.join(f'{x:.3g}' for x in d)} |")


if __name__ == "__main__":
    main()
