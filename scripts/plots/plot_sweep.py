#!/usr/bin/env python3
"""Figures 8-13 of a velocity sweep from the CSV files `sweep` wrote.
Usage: plot_sweep.py OUT_DIR"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from afloc_plotlib import import_pyplot, read_csv, column  # noqa: E402


def main():
    out = sys.argv[1]
    ts = read_csv(os.path.join(out, "sweep_timeseries.csv"))
    sm = read_csv(os.path.join(out, "sweep_summary.csv"))
    curves = read_csv(os.path.join(out, "sweep_steady_psd_fit_curves.csv"))
    plt = import_pyplot()
    velocities = sorted({float(r["bulk_velocity_m_per_s"]) for r in ts})

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))  # Figure 8
    for u in velocities:
        sel = [r for r in ts if float(r["bulk_velocity_m_per_s"]) == u]
        t = [1e3 * v for v in column(sel, "time_s")]
        for ax, name in zip(axes, ("dem_mean_radius_over_Rp", "dem_mean_primaries_per_floc")):
            line, = ax.plot(t, column(sel, name), ".-", label=f"U = {u:g} m/s")
            if name + "_lo95" not in sel[0]:
                continue
            lo, hi = column(sel, name + "_lo95"), column(sel, name + "_hi95")
            if any(math.isfinite(v) for v in lo):  # an ensemble group: the 95 % band over seeds
                ax.fill_between(t, lo, hi, color=line.get_color(), alpha=0.2)
    axes[0].set_ylabel("mean floc radius R_F / R_p")
    axes[1].set_ylabel("mean primaries per floc")
    for ax in axes:
        ax.set_xlabel("time (ms)")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig08_mean_radius_by_velocity.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4.5))  # Figure 9
    for u in velocities:
        sel = [r for r in curves if float(r["bulk_velocity_m_per_s"]) == u and r["distribution"] == "lognormal"]
        if sel:
            ax.plot(column(sel, "radius_over_Rp"), column(sel, "pdf"), label=f"U = {u:g} m/s")
    ax.set_xlabel("floc radius R_F / R_p")
    ax.set_ylabel("steady-state log-normal pdf")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig09_steady_lognormal_by_velocity.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.5))  # Figure 10
    u = column(sm, "bulk_velocity_m_per_s")
    df = column(sm, "fractal_dimension")
    yerr = column(sm, "fractal_dimension_se")
    if "fractal_dimension_seed_lo95" in sm[0]:  # ensemble points: the 95 % band of d_f over seeds
        lo, hi = column(sm, "fractal_dimension_seed_lo95"), column(sm, "fractal_dimension_seed_hi95")
        yerr = [[d - l if math.isfinite(l) else e for d, l, e in zip(df, lo, yerr)],
                [h - d if math.isfinite(h) else e for d, h, e in zip(df, hi, yerr)]]
    ax.errorbar(u, df, yerr=yerr, fmt="ko-", capsize=3)
    ax.set_xlabel("bulk fluid velocity (m/s)")
    ax.set_ylabel("average fractal dimension d_f (Eq 23)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig10_fractal_dimension_by_velocity.png"), dpi=120)
    plt.close(fig)

    for i, vel in enumerate(velocities):  # Figures 11-13: one per velocity
        sel = [r for r in ts if float(r["bulk_velocity_m_per_s"]) == vel]
        t = [1e3 * v for v in column(sel, "time_s")]
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(t, column(sel, "dem_mean_radius_over_Rp"), "ko", ms=3, label="DEM")
        fit = column(sel, "chimmili_fit")
        if any(math.isfinite(v) for v in fit):
            ax.plot(t, fit, "r-", label="Chimmili, fitted")
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("mean floc radius R_F / R_p")
        ax.set_title(f"U_f = {vel:g} m/s")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig{11 + i}_chimmili_U{vel:g}.png"), dpi=120)
        plt.close(fig)
    print(f"plot_sweep: figures written to {out}")


if __name__ == "__main__":
    main()
