#!/usr/bin/env python3
"""The fluid step's convergence table at one time (docs/multirate.md, "The fluid step's error at
1 ms"): for ensembles of paper_u075 that share the ensemble seed (member k has the same placement
in each), the floc count and the mean primaries per floc (Eq 22) of every member at the time,
and, for each ensemble, the mean paired difference from the last one given (the finest) over the
members both have, with its standard error over those pairs.

    python3 bench/multirate/fluid_step_table.py TIME_S LABEL=ENSEMBLE... (the finest last)
"""
import csv
import glob
import math
import os
import sys


def values(folder, t):
    out = {}
    for ts in sorted(glob.glob(os.path.join(folder, "members", "*", "timeseries.csv"))):
        rows = [r for r in csv.DictReader(open(ts)) if float(r["time_s"]) <= t * (1 + 1e-9)]
        if rows and float(rows[-1]["time_s"]) >= t * (1 - 1e-9):
            name = os.path.basename(os.path.dirname(ts)).split("-")[0]
            out[name] = (float(rows[-1]["floc_count"]), float(rows[-1]["mean_primaries_per_floc"]))
    return out


def mean_se(d):
    n = len(d)
    m = sum(d) / n
    se = math.sqrt(sum((x - m) ** 2 for x in d) / (n - 1) / n) if n > 1 else float("nan")
    return m, se


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    t = float(sys.argv[1])
    runs = [a.split("=", 1) for a in sys.argv[2:]]
    data = [(label, values(folder, t)) for label, folder in runs]
    names = sorted(set().union(*[v.keys() for _, v in data]))
    print(f"at t = {t:g} s; floc count / mean primaries per floc of each member")
    print("| setting | " + " | ".join(names) + f" | minus {data[-1][0]}: flocs | primaries per floc |")
    print("|---|" + "---|" * len(names) + "---|---|")
    for k, (label, v) in enumerate(data):
        cells = [f"{v[n][0]:.0f} / {v[n][1]:.4f}" if n in v else "" for n in names]
        change = ["", ""]
        if k + 1 < len(data):
            finer = data[-1][1]
            both = [n for n in names if n in v and n in finer]
            if len(both) >= 2:
                for q in range(2):
                    m, se = mean_se([v[n][q] - finer[n][q] for n in both])
                    change[q] = f"{m:+.4g} +- {se:.2g} ({len(both)} pairs)"
        print(f"| {label} | " + " | ".join(cells) + f" | {change[0]} | {change[1]} |")


if __name__ == "__main__":
    main()
