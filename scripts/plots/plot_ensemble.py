#!/usr/bin/env python3
"""Figures of an ensemble's aggregate (docs/ensembles.md): for every group, each floc measure of
the time series (Eq 21 R_F/R_p, Eq 22 n_pF, floc count, beta) as the mean over seeds with its
95 % band, all groups on one figure per measure; and the steady pooled PSD per group.
Usage: plot_ensemble.py ENSEMBLE/aggregate"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from afloc_plotlib import import_pyplot, read_csv, column  # noqa: E402

MEASURES = [("mean_floc_radius_over_Rp", "mean floc radius R_F / R_p (Eq 21)"),
            ("mean_primaries_per_floc", "mean primaries per floc n_pF (Eq 22)"),
            ("floc_count", "floc count N_F"),
            ("collision_efficiency", "collision efficiency beta")]


def finite(values):
    return [v if math.isfinite(v) else float("nan") for v in values]


def label(group_row, keys):
    parts = [f"{k.split('.')[-1]} = {group_row[k]}" for k in keys]
    return ", ".join(parts) if parts else "base case"


def main():
    agg = sys.argv[1]
    groups = read_csv(os.path.join(agg, "groups.csv"))
    keys = [k for k in (groups[0].keys() if groups else []) if k not in ("group", "members", "members_completed")]
    plt = import_pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    for g in groups:
        folder = os.path.join(agg, f"g{int(float(g['group'])):02d}")
        path = os.path.join(folder, "timeseries.csv")
        if not os.path.exists(path):
            continue
        ts = read_csv(path)
        t_ms = [1e3 * v for v in column(ts, "time_s")]
        n = int(float(g["members_completed"]))
        for ax, (name, ylabel) in zip(axes.flat, MEASURES):
            if name + "_mean" not in ts[0]:
                continue
            line, = ax.plot(t_ms, finite(column(ts, name + "_mean")), "-", label=f"{label(g, keys)} ({n} seeds)")
            ax.fill_between(t_ms, finite(column(ts, name + "_lo95")), finite(column(ts, name + "_hi95")),
                            color=line.get_color(), alpha=0.25)
            ax.set_ylabel(ylabel)
    for ax in axes.flat:
        ax.set_xlabel("time (ms)")
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("mean over seeds with the 95 % band of the mean (Student t)")
    fig.tight_layout()
    fig.savefig(os.path.join(agg, "ensemble_floc_measures.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    drew = False
    for g in groups:
        path = os.path.join(agg, f"g{int(float(g['group'])):02d}", "psd.csv")
        if not os.path.exists(path):
            continue
        steady = [r for r in read_csv(path) if float(r["snapshot"]) < 0]
        if not steady:
            continue
        mid = [0.5 * (a + b) for a, b in zip(column(steady, "bin_lo_over_Rp"), column(steady, "bin_hi_over_Rp"))]
        mean = finite(column(steady, "frequency_percent_mean"))
        line, = ax.plot(mid, mean, ".-", label=label(g, keys))
        ax.fill_between(mid, finite(column(steady, "frequency_percent_lo95")),
                        finite(column(steady, "frequency_percent_hi95")), color=line.get_color(), alpha=0.25)
        drew = True
    if drew:
        ax.set_xlabel("floc radius R_F / R_p")
        ax.set_ylabel("frequency (%), last fifth of the run")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(agg, "ensemble_steady_psd.png"), dpi=120)
    plt.close(fig)
    print(f"plot_ensemble: figures written to {agg}")


if __name__ == "__main__":
    main()
