#!/usr/bin/env python3
"""The long runs of the paper's scene (docs/results.md): mean R_F/R_p (Eq 21) and mean primaries
per floc (Eq 22) against time, from the committed summaries of bench/equilibrium/
summarise_member.py (one markdown table each).

    /usr/bin/python3 bench/equilibrium/plot_long_runs.py OUT.png LABEL=SUMMARY.txt...

The colour follows the velocity in the label (u050, u075, u100); a label with "seed 2" is
drawn dashed; a label with "bond" (a branch with another bond strength) is drawn dotted
(dash-dotted with "seed 2").
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_table(path):
    t, n, r = [], [], []
    for line in open(path):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 4:
            continue
        try:
            t.append(float(cells[0]))
            n.append(float(cells[2]))
            r.append(float(cells[3]))
        except ValueError:
            continue
    return t, n, r


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    fig, (ax_r, ax_n) = plt.subplots(1, 2, figsize=(11, 4.2))
    colours = {"u050": "tab:blue", "u075": "tab:orange", "u100": "tab:green"}
    for arg in sys.argv[2:]:
        label, path = arg.split("=", 1)
        t, n, r = read_table(path)
        colour = next((c for k, c in colours.items() if k in label), "black")
        seed2, bond = "seed 2" in label, "bond" in label
        style = ("-." if seed2 else ":") if bond else ("--" if seed2 else "-")
        ax_r.plot(t, r, style, color=colour, label=label)
        ax_n.plot(t, n, style, color=colour, label=label)
    ax_r.set_xlabel("t (ms)")
    ax_r.set_ylabel("mean R_F / R_p (Eq 21)")
    ax_n.set_xlabel("t (ms)")
    ax_n.set_ylabel("mean primaries per floc (Eq 22)")
    ax_n.set_yscale("log")
    for ax in (ax_r, ax_n):
        ax.grid(alpha=0.3)
    ax_r.legend(fontsize=7)
    fig.suptitle("paper scene (5000 primaries), one member per line: growth by velocity and bond strength",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
