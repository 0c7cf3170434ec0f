#!/usr/bin/env python3
"""Work-precision diagram of the CVODE reference solvers (error against CPU time).
Usage: plot_work_precision.py work_precision.csv out.png"""
import sys
import os

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from afloc_plotlib import import_pyplot, read_csv, column  # noqa: E402


def main():
    csv_path, png = sys.argv[1], sys.argv[2]
    rows = read_csv(csv_path)
    plt = import_pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    groups = sorted({(r["problem"], r["linear_solver"]) for r in rows})
    for problem, solver in groups:
        sel = [r for r in rows if r["problem"] == problem and r["linear_solver"] == solver]
        ax.loglog(column(sel, "cpu_s"), column(sel, "max_error"), "o-",
                  label=f"{problem} ({solver})")
    ax.set_xlabel("CPU time per solve (s)")
    ax.set_ylabel("max error against the closed form")
    ax.set_title("CVODE BDF work-precision")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
