#!/usr/bin/env python3
"""Work-precision figure of the DEM integrators (docs/multirate.md).

    build/bin/bench_multirate_work_precision 20 > bench/multirate/work_precision.tsv
    python3 bench/multirate/plot_work_precision.py bench/multirate/work_precision.tsv docs/figures/multirate_work_precision.png
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
markers = "os^vD<>phX*"
fig, axes = plt.subplots(1, 2, figsize=(11, 4.6))
for ax, column, label in ((axes[0], "max_velocity_error", "largest"), (axes[1], "rms_velocity_error", "rms")):
    for k, r in enumerate(rows):
        name = r["integrator"]
        color = "k" if name.startswith("uniform") else ("tab:red" if "scaled" in name else "tab:blue")
        ax.loglog(float(r["cpu_s"]), float(r[column]), markers[k % len(markers)], color=color,
                  label=name, markersize=7, markerfacecolor="none" if "5e-11" in name else color)
    ax.set_xlabel("CPU time of 2000 encounters, s")
    ax.set_ylabel(f"{label} velocity error (relative)")
    ax.grid(True, which="both", alpha=0.3)
axes[1].legend(fontsize=6.5, loc="center left", bbox_to_anchor=(1.02, 0.5))
fig.suptitle("DEM integrators on 2000 encounters: error against uniform dt_p = 2.5e-11 s vs CPU time "
             "(black uniform, blue multi-rate, red scaled sub-step margin; open: dt_p = 5e-11 s)", fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=130)
