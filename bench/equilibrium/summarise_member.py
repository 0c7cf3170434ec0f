#!/usr/bin/env python3
"""A summary of one member of bench/equilibrium/paper_to_equilibrium.sh, running or stopped
(docs/results.md, "The paper's scene itself"): the growth of the mean floc size, the breakages
by mode (floc_events.csv: outcome 1 straining, 2 shearing), the wall contacts and the wall time,
every STEP seconds of simulated time.

    python3 bench/equilibrium/summarise_member.py RUN_FOLDER [STEP_S]
"""
import csv
import os
import sys


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = sys.argv[1]
    step = float(sys.argv[2]) if len(sys.argv) == 3 else 1e-3
    rows = list(csv.DictReader(open(os.path.join(run, "timeseries.csv"))))
    breaks = []  # (time, mode)
    for e in csv.DictReader(open(os.path.join(run, "floc_events.csv"))):
        if e["event"] == "2":
            breaks.append((float(e["time_s"]), int(e["outcome"])))
    print(f"run {run}: {len(rows)} time-series rows to t = {float(rows[-1]['time_s']):.6g} s")
    print("| t (ms) | flocs | mean primaries per floc (Eq 22) | mean R_F/R_p (Eq 21) | breaks: straining / shearing | "
          "wall contacts per ms (last interval) | wall time (s) |")
    print("|---|---|---|---|---|---|---|")
    next_t, last = 0.0, None
    for r in rows:
        t = float(r["time_s"])
        if t + 1e-12 < next_t and r is not rows[-1]:
            continue
        strain = sum(1 for bt, m in breaks if bt <= t and m == 1)
        shear = sum(1 for bt, m in breaks if bt <= t and m == 2)
        rate = ""
        if last is not None and t > float(last["time_s"]):
            rate = f"{(int(r['wall_collisions']) - int(last['wall_collisions'])) / ((t - float(last['time_s'])) * 1e3):.0f}"
        print(f"| {t * 1e3:.3g} | {r['floc_count']} | {float(r['mean_primaries_per_floc']):.4g} | "
              f"{float(r['mean_floc_radius_over_Rp']):.4g} | {strain} / {shear} | {rate} | {float(r['wall_time_s']):.0f} |")
        last = r
        next_t = t + step


if __name__ == "__main__":
    main()
