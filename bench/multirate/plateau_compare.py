#!/usr/bin/env python3
"""Compares the dynamic-equilibrium plateau of two ensembles of the same case (uniform step A
against multi-rate integrator B; issue 9, docs/multirate.md "Plateau on the default scene").

Input: the tables of bench_multirate_plateau (one row per member, members in the same order
in both, so row k of A and of B started from the same placement). For each quantity: the mean
over the members that reached equilibrium and its standard error (seed-to-seed scatter), the
difference B - A with the standard error of the difference, and the issue's tolerance: the
plateau R_eq/R_p within 2 % (relative), d_f within 0.02 (absolute). The plateau values and
onsets count the members at equilibrium; d_f, the breakages and the last-window mean R_F/R_p
count every member.

    python3 bench/multirate/plateau_compare.py A_plateau.tsv B_plateau.tsv
"""
import csv
import math
import sys

QUANTITIES = [
    # column, label, tolerance, relative?
    ("plateau_radius_over_Rp", "plateau R_eq/R_p (Eq 21)", 0.02, True),
    ("plateau_primaries_per_floc", "plateau primaries per floc (Eq 22)", None, True),
    ("time_reached_s", "onset of the plateau (s)", None, True),
    ("fractal_dimension_valid", "d_f per floc, flocs of >= 10 primaries, last-window snapshots (Eq 23)", 0.02, False),
    ("fractal_dimension_per_floc", "exponent per floc, flocs of >= 2 primaries, last window", 0.02, False),
    ("fractal_dimension_time", "d_f over time, whole run (Eq 23)", 0.02, False),
    ("breakages", "breakages to the end", None, True),
]


def read(path):
    return list(csv.DictReader(open(path), delimiter="\t"))


def stats(values):
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, math.sqrt(var / n)


def finite(x):
    return not (math.isnan(x) or math.isinf(x))


def main():
    a, b = read(sys.argv[1]), read(sys.argv[2])
    ra = [r for r in a if r["reached"] == "1"]
    rb = [r for r in b if r["reached"] == "1"]
    print(f"members: A {len(a)} ({len(ra)} at equilibrium), B {len(b)} ({len(rb)} at equilibrium)")
    print("| quantity | A mean +- se | B mean +- se | B - A +- se | tolerance | within |")
    print("|---|---|---|---|---|---|")
    for key, label, tol, relative in QUANTITIES:
        if key not in a[0] or key not in b[0]:  # a table written before the column existed
            print(f"| {label} | not in {'A' if key not in a[0] else 'B'} | | | | |")
            continue
        # d_f and breakages do not need the verdict: every member counts.
        every = key.startswith("fractal") or key == "breakages"
        va = [float(r[key]) for r in (a if every else ra) if finite(float(r[key]))]
        vb = [float(r[key]) for r in (b if every else rb) if finite(float(r[key]))]
        ma, sa = stats(va)
        mb, sb = stats(vb)
        d = mb - ma
        sd = math.sqrt(sa * sa + sb * sb) if finite(sa) and finite(sb) else float("nan")
        if relative and finite(ma) and ma != 0:
            diff = f"{d:.4g} +- {sd:.2g} ({100 * d / ma:+.2f} % +- {100 * sd / abs(ma):.2f} %)"
        else:
            diff = f"{d:.4g} +- {sd:.2g}"
        if tol is None:
            within, tol_text = "", ""
        elif not finite(d):
            within, tol_text = "n/a", ""
        else:
            size = abs(d / ma) if relative else abs(d)
            tol_text = f"{100 * tol:.0f} %" if relative else f"{tol}"
            within = "yes" if size <= tol else "NO"
            if finite(sd):
                bound = (abs(d) + 2 * sd) / (abs(ma) if relative else 1)
                within += f" (|diff| + 2 se = {100 * bound:.2f} %)" if relative else f" (|diff| + 2 se = {bound:.3f})"
        print(f"| {label} | {ma:.5g} +- {sa:.2g} | {mb:.5g} +- {sb:.2g} | {diff} | {tol_text} | {within} |")
    # Every member, whatever its verdict: the mean R_F/R_p of the last window (the same span
    # of time in every member).
    la = [float(r["last_window_radius_over_Rp"]) for r in a]
    lb = [float(r["last_window_radius_over_Rp"]) for r in b]
    ma, sa = stats(la)
    mb, sb = stats(lb)
    d = mb - ma
    sd = math.sqrt(sa * sa + sb * sb)
    print(f"| last-window mean R_F/R_p, every member | {ma:.5g} +- {sa:.2g} | {mb:.5g} +- {sb:.2g} | "
          f"{d:.4g} +- {sd:.2g} ({100 * d / ma:+.2f} % +- {100 * sd / ma:.2f} %) | 2 % | "
          f"{'yes' if abs(d / ma) <= 0.02 else 'NO'} (|diff| + 2 se = {100 * (abs(d) + 2 * sd) / ma:.2f} %) |")
    # Paired: member k of A and of B share the placement.
    pairs = [(float(x["last_window_radius_over_Rp"]), float(y["last_window_radius_over_Rp"]))
             for x, y in zip(a, b)]
    if len(pairs) >= 2:
        rel = [(y - x) / x for x, y in pairs]
        m, s = stats(rel)
        print(f"paired relative difference of the last-window mean R_F/R_p over {len(pairs)} seeds: "
              f"{100 * m:+.2f} % +- {100 * s:.2f} %")


if __name__ == "__main__":
    main()
