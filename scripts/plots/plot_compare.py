#!/usr/bin/env python3
"""Figures of `asphaltene-floc compare` from the CSV files it wrote (paper Figures 4-7, 12 and
the residuals). Usage: plot_compare.py OUT_DIR"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from afloc_plotlib import import_pyplot, read_csv, column  # noqa: E402


def finite(values):
    return [v if math.isfinite(v) else float("nan") for v in values]


def main():
    out = sys.argv[1]
    ts = read_csv(os.path.join(out, "compare_timeseries.csv"))
    plt = import_pyplot()
    t_ms = [1e3 * v for v in column(ts, "time_s")]
    dem_r = column(ts, "dem_mean_radius_over_Rp")

    # Figure 4: mean floc radius (Eq 21) and mean primaries per floc (Eq 22).
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(t_ms, dem_r, "k.-")
    axes[0].set_ylabel("mean floc radius R_F / R_p (Eq 21)")
    axes[1].plot(t_ms, column(ts, "dem_mean_primaries_per_floc"), "k.-")
    axes[1].set_ylabel("mean primaries per floc (Eq 22)")
    bands_file = os.path.join(out, "compare_bands.csv")
    if os.path.exists(bands_file):  # an ensemble group: the 95 % band over seeds
        bands = read_csv(bands_file)
        tb = [1e3 * v for v in column(bands, "time_s")]
        n = int(float(bands[0]["members"])) if bands else 0
        for ax, stem in zip(axes, ("radius_over_Rp", "primaries")):
            ax.fill_between(tb, finite(column(bands, stem + "_lo95")), finite(column(bands, stem + "_hi95")),
                            color="tab:blue", alpha=0.25, label=f"95 % band over {n} seeds")
            ax.legend(fontsize=8)
    for ax, tag in zip(axes, "ab"):
        ax.set_xlabel("time (ms)")
        ax.set_title(f"({tag})")
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig04_mean_radius_and_primaries.png"), dpi=120)
    plt.close(fig)

    # Figure 5: PSD histograms at chosen times; Figure 6: their fitted log-normals.
    hist = read_csv(os.path.join(out, "psd_histograms.csv"))
    curves = read_csv(os.path.join(out, "psd_fit_curves.csv"))
    times = sorted({float(r["time_s"]) for r in hist})
    if times:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        width = None
        for i, t in enumerate(times):
            sel = [r for r in hist if float(r["time_s"]) == t]
            lo, hi = column(sel, "bin_lo_over_Rp"), column(sel, "bin_hi_over_Rp")
            width = (hi[0] - lo[0]) / (len(times) + 1)
            ax.bar([a + i * width for a in lo], column(sel, "frequency_percent"), width=width,
                   align="edge", label=f"t = {1e3 * t:.3g} ms")
        ax.set_xlabel("floc radius R_F / R_p")
        ax.set_ylabel("frequency (%)")
        ax.legend(fontsize=8)
        ax.set_title("PSD at different times")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig05_psd.png"), dpi=120)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(6, 4.5))
        for t in times:
            sel = [r for r in curves if float(r["time_s"]) == t and r["distribution"] == "lognormal"]
            if sel:
                ax.plot(column(sel, "radius_over_Rp"), column(sel, "pdf"), label=f"t = {1e3 * t:.3g} ms")
        ax.set_xlabel("floc radius R_F / R_p")
        ax.set_ylabel("log-normal pdf (fitted, ML)")
        ax.legend(fontsize=8)
        ax.set_title("Fitted log-normal PSDs")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig06_lognormal_fits.png"), dpi=120)
        plt.close(fig)

    # Figure 7: Eq 23 on log-log axes with the fitted line.
    fr = read_csv(os.path.join(out, "fractal.csv"))
    summary = {r["key"]: float(r["value"]) for r in read_csv(os.path.join(out, "summary.csv"))}
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    inw = [r for r in fr if r["in_window"] == "1"]
    outw = [r for r in fr if r["in_window"] != "1"]
    ax.loglog(column(inw, "mean_radius_over_Rp"), column(inw, "mean_primaries_per_floc"), "ko", label="in window")
    if outw:
        ax.loglog(column(outw, "mean_radius_over_Rp"), column(outw, "mean_primaries_per_floc"), "o",
                  mfc="none", color="gray", label="outside window")
    df, k = summary.get("fractal_dimension", float("nan")), summary.get("fractal_prefactor", float("nan"))
    if inw and math.isfinite(df) and df != 0:
        xs = sorted(column(inw, "mean_radius_over_Rp"))
        ax.loglog(xs, [k * x ** df for x in xs], "r-",
                  label=f"d_f = {df:.3f} +- {summary.get('fractal_dimension_se', float('nan')):.2g}")
    ax.set_xlabel("mean floc radius R_F / R_p")
    ax.set_ylabel("mean primaries per floc")
    ax.legend(fontsize=8)
    ax.set_title("Average fractal dimension (Eq 23)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig07_fractal_dimension.png"), dpi=120)
    plt.close(fig)

    # Figure 12 form: DEM against Chimmili (fit and prediction) and the population balance.
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(t_ms, dem_r, "ko", ms=3, label="DEM")
    for name, style, label in [("chimmili_fit", "r-", "Chimmili, fitted (R_eq, beta)"),
                               ("chimmili_prediction", "b--", "Chimmili, predicted (measured beta)"),
                               ("population_balance", "g-.", "population balance (fitted A)")]:
        y = finite(column(ts, name))
        if any(math.isfinite(v) for v in y):
            ax.plot(t_ms, y, style, label=label)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("mean floc radius R_F / R_p")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig12_chimmili_comparison.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6, 4))
    for name, style, label in [("residual_fit", "r.-", "DEM - Chimmili fit"),
                               ("residual_prediction", "b.--", "DEM - Chimmili prediction"),
                               ("residual_population_balance", "g.-.", "DEM - population balance")]:
        y = finite(column(ts, name))
        if any(math.isfinite(v) for v in y):
            ax.plot(t_ms, y, style, label=label)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("residual in R_F / R_p (> 0: model under-predicts)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "residuals.png"), dpi=120)
    plt.close(fig)
    print(f"plot_compare: figures written to {out}")


if __name__ == "__main__":
    main()
