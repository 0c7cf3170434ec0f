"""Shared helpers of the project's plotting scripts: CSV reading with the standard library and
a matplotlib import that degrades to a clear message (exit 0, data-only) when it is missing."""
import csv
import sys


def import_pyplot():
    """Return matplotlib.pyplot (Agg backend), or exit 0 with a message when it is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        print("matplotlib not found: the CSV data is written, no PNG made. "
              "Install python3-matplotlib (scripts/bootstrap.sh) and rerun this script.")
        sys.exit(0)


def read_csv(path):
    """Rows of a CSV file with a header line as dicts; '#' lines are skipped."""
    with open(path, newline="") as f:
        lines = [ln for ln in f if not ln.startswith("#")]
    return list(csv.DictReader(lines, skipinitialspace=True))


def column(rows, name, cast=float):
    """One column of read_csv rows, converted by cast."""
    return [cast(r[name]) for r in rows]
