#!/usr/bin/env python3
"""A copy of a branch made by a build before 2026-12-22 (third session), completed with its
source's history: the source's PSD files before the branch time and its floc events up to it,
prepended to the branch's own, as the current build does when it branches (docs/checkpoint.md
"Branches"). Particle and fluid snapshots and the checkpoint are left out of the copy. Then
`asphaltene-floc compare OUT` reads the whole history.

    python3 bench/equilibrium/complete_branch_history.py SOURCE_RUN BRANCH_RUN OUT
"""
import glob
import os
import shutil
import sys


def psd_time(path):
    first = open(path).readline()
    if not first.startswith("# time_s") or "=" not in first:
        sys.exit(f"{path}: expected a first line '# time_s = T'")
    return float(first.split("=", 1)[1])


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    source, branch, out = sys.argv[1:4]
    branch_psd = sorted(glob.glob(os.path.join(branch, "psd", "*.csv")), key=psd_time)
    if not branch_psd:
        sys.exit(f"{branch}: no psd/ files")
    t_branch = psd_time(branch_psd[0])  # an older build wrote a PSD at the branch time
    source_psd = [f for f in sorted(glob.glob(os.path.join(source, "psd", "*.csv")), key=psd_time)
                  if psd_time(f) < t_branch * (1 - 1e-12)]
    shutil.rmtree(out, ignore_errors=True)
    shutil.copytree(branch, out, ignore=shutil.ignore_patterns("particles", "fluid", "checkpoint.bin",
                                                               "psd", "compare"))
    os.makedirs(os.path.join(out, "psd"))
    for k, f in enumerate(source_psd + branch_psd):
        shutil.copy(f, os.path.join(out, "psd", "psd_%06d.csv" % k))
    source_events = [line for line in open(os.path.join(source, "floc_events.csv")).read().splitlines()[1:]
                     if line and float(line.split(",")[0]) <= t_branch * (1 + 1e-12)]
    branch_events = open(os.path.join(branch, "floc_events.csv")).read().splitlines()
    with open(os.path.join(out, "floc_events.csv"), "w") as f:
        f.write("\n".join([branch_events[0]] + source_events + branch_events[1:]) + "\n")
    print(f"{out}: branch at t = {t_branch} s; {len(source_psd)} source PSD files + {len(branch_psd)} of the "
          f"branch; {len(source_events)} source events + {len(branch_events) - 1} of the branch")


if __name__ == "__main__":
    main()
