"""Checks the output of the results pipeline (scripts/results/run_study.sh --reduced, then
make_results.py): the claims table has one row per claim of make_results.Claims.ORDER, each with
one of the three verdicts, the sensitivity table has a cell for every claim and row, and every
figure file exists and is a non-empty PNG.
Usage: check_outputs.py TABLES_DIR FIGURES_DIR"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts", "results"))
import verdicts as V  # noqa: E402
import make_results as M  # noqa: E402

FIGURES = ["results_fig03_flow.png", "results_fig04_mean_size.png", "results_fig05_psd.png",
           "results_fig06_lognormal.png", "results_fig07_fractal.png", "results_fig08_velocity.png",
           "results_fig09_steady_lognormal.png", "results_fig10_fractal_velocity.png",
           "results_fig11_chimmili_u050.png", "results_fig12_chimmili_u075.png",
           "results_fig13_chimmili_u100.png", "results_breakage.png", "results_collisions.png",
           "results_sensitivity.png"]


def main():
    tables, figures = sys.argv[1], sys.argv[2]
    errors = []
    with open(os.path.join(tables, "results_claims.md")) as f:
        rows = [ln for ln in f if ln.startswith("| ") and not ln.startswith("| #")]
    if len(rows) != len(M.Claims.ORDER):
        errors.append(f"claims table: {len(rows)} rows, expected {len(M.Claims.ORDER)}")
    for ln in rows:
        cells = [c.strip() for c in ln.strip().strip("|").split(" | ")]
        verdict = cells[4].strip("*") if len(cells) > 5 else ""
        if verdict not in V.VERDICTS:
            errors.append(f"claims table row {cells[0]}: verdict '{verdict}' is not one of {V.VERDICTS}")
        if len(cells) > 5 and not cells[5]:
            errors.append(f"claims table row {cells[0]}: no reason given")
    with open(os.path.join(tables, "results_sensitivity.md")) as f:
        text = f.read()
    for name in M.Claims.ORDER:
        line = next((ln for ln in text.splitlines() if ln.startswith(f"| {name} |")), None)
        if line is None:
            errors.append(f"sensitivity table: no row for {name}")
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")][1:]
        bad = [c for c in cells if c not in V.VERDICTS + ("not run yet", "not run")]
        if bad:
            errors.append(f"sensitivity table row {name}: cells {bad}")
    for fig in FIGURES:
        p = os.path.join(figures, fig)
        if not os.path.exists(p) or os.path.getsize(p) < 1000:
            errors.append(f"figure missing or empty: {p}")
        else:
            with open(p, "rb") as f:
                if f.read(8) != b"\x89PNG\r\n\x1a\n":
                    errors.append(f"not a PNG: {p}")
    if not os.path.exists(os.path.join(tables, "results_numbers.csv")):
        errors.append("results_numbers.csv missing")
    for e in errors:
        print("check_outputs:", e)
    print(f"check_outputs: {len(rows)} claims, {len(FIGURES)} figures checked, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
