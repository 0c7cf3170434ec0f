#!/usr/bin/env python3
"""How many breakages of a run are undone at once: a break whose two fragments merge again, as
the same pair of sizes, within a short time (docs/results.md, "0.3x the bond strength from
t = 0"). Counted over the last quarter of the run's time (the window of the steady-state rule).

    python3 bench/equilibrium/rejoined_breaks.py RUN_FOLDER...

floc_events.csv: event 1 a collision judged by Eq 10-13 (outcome 1: merged), event 2 a
breakage (size_i the floc, fragment_i and fragment_j its parts). A merge of sizes (a, b) after a
break into (a, b) is counted as that break undone; the pairing is by sizes, not by primaries, so
it can also pair a break with an unrelated merge of equal sizes (rare within 1e-8 s).
"""
import bisect
import csv
import os
import sys
from collections import defaultdict

WINDOWS_S = (1e-9, 1e-8, 1e-7)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        rows = list(csv.DictReader(open(os.path.join(run, "floc_events.csv"))))
        if not rows:
            print(f"{run}: no floc events")
            continue
        end = max(float(r["time_s"]) for r in rows)
        late = [r for r in rows if float(r["time_s"]) >= 0.75 * end]
        merges = defaultdict(list)
        breaks = []
        for r in late:
            t = float(r["time_s"])
            if r["event"] == "1" and r["outcome"] == "1":
                merges[tuple(sorted((int(r["size_i"]), int(r["size_j"]))))].append(t)
            elif r["event"] == "2":
                breaks.append((t, tuple(sorted((int(r["fragment_i"]), int(r["fragment_j"]))))))
        for times in merges.values():
            times.sort()
        merge_count = sum(len(v) for v in merges.values())
        print(f"{run}: last quarter from {0.75 * end * 1e3:.3f} ms to {end * 1e3:.3f} ms, "
              f"{len(breaks)} breaks, {merge_count} merges")
        for w in WINDOWS_S:
            undone = 0
            for t, key in breaks:
                times = merges.get(key, [])
                i = bisect.bisect_left(times, t)
                if i < len(times) and times[i] - t <= w:
                    undone += 1
            share = 100.0 * undone / max(len(breaks), 1)
            print(f"  merged again as the same size pair within {w:g} s: {undone} ({share:.1f} %)")


if __name__ == "__main__":
    main()
