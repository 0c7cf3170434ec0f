#!/usr/bin/env python3
"""Assemble a results study from run folders cut at one common end time.

make_results.py judges the claims on ensembles whose members share their time span: its windows
(the early rise, the last quarter, the steady PSD of the last fifth) are fractions of each
member's run. Runs of the paper's scene come from several ensembles, branches and restarts and
end at different times. This script makes them comparable: every run is cut at END_S into a
member folder of OUT (the time series, the floc events and the PSD and fluid snapshots up to
END_S; the snapshots as symbolic links), `asphaltene-floc compare` runs on each cut member, and
OUT gets the layout of run_study.sh (ensembles/base/members.tsv, study.txt) that

    /usr/bin/python3 scripts/results/make_results.py --study OUT --prefix paper_scene_ ...

reads. A run that ends before END_S (more than one time-series row short) is an error, and so
are two runs with the same seed at the same velocity: they would be counted as two seeds.

With --row ID (an id of scripts/results/sensitivity_rows.tsv, e.g. bond_0.3x) the runs are added
to the study OUT made before as that row of the sensitivity table, cut at the study's end time.

usage: assemble_study.py --out OUT --end-time END_S [--binary PATH] [--note TEXT] [--processes P] RUN...
       assemble_study.py --out OUT --row ID [--binary PATH] [--processes P] RUN...
"""

import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def fail(msg: str):
    raise SystemExit(f"assemble_study: {msg}")


def scene_of(run: str) -> dict:
    path = os.path.join(run, "scene.txt")
    if not os.path.exists(path):
        fail(f"{path} not found: is '{run}' a run folder?")
    out = {}
    with open(path) as f:
        for ln in f:
            if "=" in ln and not ln.lstrip().startswith("#"):
                k, v = ln.split("=", 1)
                out[k.strip()] = v.strip()
    return out


def case_values(run: str) -> dict:
    """group.key -> value text of a run's resolved case (comments dropped)."""
    out, group = {}, ""
    with open(os.path.join(run, "case_resolved.nml")) as f:
        for ln in f:
            ln = ln.split("!", 1)[0].strip()
            if ln.startswith("&"):
                group = ln[1:].split()[0]
            elif "=" in ln and group:
                k, v = ln.split("=", 1)
                out[f"{group}.{k.strip()}"] = v.strip()
    return out


def row_settings(row_run: str, base_run: str) -> str:
    """The keys a row's run sets differently from a base run at its velocity ('group.key=value'
    joined by ';'), leaving out the seed, the run's name and its end time."""
    a, b = case_values(row_run), case_values(base_run)
    skip = {"particles.seed", "run.name", "run.end_time_s", "run.stop_at_equilibrium"}
    diff = [f"{k}={a[k]}" for k in sorted(a) if k not in skip and a.get(k) != b.get(k)]
    return ";".join(diff) if diff else "-"


def seed_of(run: str) -> str:
    """&particles seed from the run's resolved case (its placement: two runs with one seed at one
    velocity start from the same state)."""
    if not os.path.exists(os.path.join(run, "case_resolved.nml")):
        fail(f"{os.path.join(run, 'case_resolved.nml')} not found: the seed of '{run}' is unknown")
    seed = case_values(run).get("particles.seed")
    if seed is None:
        fail(f"{os.path.join(run, 'case_resolved.nml')}: no &particles seed")
    return seed


def at_or_before(t: float, end_s: float) -> bool:
    """t <= end_s up to round-off of the printed times."""
    return t <= end_s * (1 + 1e-9)


def cut_timeseries(src: str, dst: str, end_s: float) -> tuple[float, float]:
    """Rows with time_s <= end_s; returns (time of the last row kept, its wall_time_s)."""
    with open(src) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    it, iw = head.index("time_s"), head.index("wall_time_s") if "wall_time_s" in head else -1
    kept = [r for r in body if at_or_before(float(r[it]), end_s)]
    if len(kept) < 2:
        fail(f"{src}: no rows up to {end_s} s")
    spacing = float(kept[-1][it]) - float(kept[-2][it])
    if float(kept[-1][it]) < end_s - 1.5 * spacing:
        fail(f"{src}: the run ends at {kept[-1][it]} s, before the common end time {end_s} s")
    with open(dst, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows(kept)
    return float(kept[-1][it]), float(kept[-1][iw]) if iw >= 0 else float("nan")


def cut_events(src: str, dst: str, end_s: float):
    if not os.path.exists(src):
        return
    with open(src) as f, open(dst, "w") as g:
        g.write(f.readline())
        for ln in f:
            if at_or_before(float(ln.split(",", 1)[0]), end_s):
                g.write(ln)


def link_psd(src_dir: str, dst_dir: str, end_s: float) -> int:
    os.makedirs(dst_dir, exist_ok=True)
    n = 0
    for name in sorted(os.listdir(src_dir)) if os.path.isdir(src_dir) else []:
        if not name.endswith(".csv"):
            continue
        p = os.path.join(src_dir, name)
        with open(p) as f:
            m = re.match(r"#\s*time_s\s*=\s*(\S+)", f.readline())
        if m and at_or_before(float(m.group(1)), end_s):
            os.symlink(os.path.abspath(p), os.path.join(dst_dir, name))
            n += 1
    return n


def link_fluid(run: str, dst: str, end_s: float):
    pvd = os.path.join(run, "fluid.pvd")
    if not os.path.exists(pvd):
        return
    os.makedirs(os.path.join(dst, "fluid"), exist_ok=True)
    with open(pvd) as f:
        for m in re.finditer(r'timestep="([^"]+)"[^>]*file="([^"]+)"', f.read()):
            if at_or_before(float(m.group(1)), end_s) and os.path.exists(os.path.join(run, m.group(2))):
                os.symlink(os.path.abspath(os.path.join(run, m.group(2))), os.path.join(dst, m.group(2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--end-time", type=float, default=None, help="the common end time (s); a row takes the study's")
    ap.add_argument("--row", default="base", help="the sensitivity row the runs are (default base: a new study)")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "bin", "asphaltene-floc"))
    ap.add_argument("--note", default="", help="a line for study.txt (how the runs were made)")
    ap.add_argument("--processes", type=int, default=1, help="compare runs at a time (default 1)")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    if not os.access(a.binary, os.X_OK):
        fail(f"no executable {a.binary} (build first, or --binary PATH)")
    if a.row == "base":
        if os.path.exists(a.out):
            fail(f"{a.out} exists: give a new folder")
        if a.end_time is None:
            fail("--end-time is needed for a new study")
    else:
        with open(os.path.join(HERE, "sensitivity_rows.tsv")) as f:
            ids = [ln.split("\t", 1)[0] for ln in f if ln.strip() and not ln.startswith("#")]
        if a.row not in ids:
            fail(f"--row {a.row}: not a row of scripts/results/sensitivity_rows.tsv (one of {', '.join(ids)})")
        info = os.path.join(a.out, "study.txt")
        if not os.path.exists(info):
            fail(f"--row {a.row}: {info} not found (assemble the base study first)")
        with open(info) as f:
            study_end = float(next(ln.split("=", 1)[1] for ln in f if ln.startswith("end_time_s=")))
        if a.end_time is not None and a.end_time != study_end:
            fail(f"--end-time {a.end_time} differs from the study's {study_end}")
        a.end_time = study_end
        if os.path.exists(os.path.join(a.out, "ensembles", a.row)):
            fail(f"the study already has a row {a.row}")

    seen = {}
    members = []
    for run in a.runs:
        run = os.path.abspath(run.rstrip("/"))
        sc = scene_of(run)
        u = float(sc["bulk_velocity_m_per_s"])
        seed = seed_of(run)
        if (u, seed) in seen:
            fail(f"'{run}' and '{seen[(u, seed)]}' have the same seed {seed} at {u} m/s: one trajectory, not two seeds")
        seen[(u, seed)] = run
        members.append((u, seed, run))
    members.sort(key=lambda x: (x[0], x[2]))

    os.makedirs(os.path.join(a.out, "ensembles", a.row))
    out = os.path.abspath(a.out)
    prefix = "" if a.row == "base" else f"{a.row}_"
    velocities = sorted({u for u, _, _ in members})
    cut = []
    for u, seed, run in members:
        name = f"{prefix}u{int(round(u * 100)):03d}_{os.path.basename(run)}"
        dst = os.path.join(out, "members", name)
        os.makedirs(dst)
        for f in ("scene.txt", "case_resolved.nml"):
            shutil.copy(os.path.join(run, f), dst)
        t_last, wall = cut_timeseries(os.path.join(run, "timeseries.csv"), os.path.join(dst, "timeseries.csv"), a.end_time)
        cut_events(os.path.join(run, "floc_events.csv"), os.path.join(dst, "floc_events.csv"), a.end_time)
        n_psd = link_psd(os.path.join(run, "psd"), os.path.join(dst, "psd"), a.end_time)
        link_fluid(run, dst, a.end_time)
        with open(os.path.join(dst, "manifest.json"), "w") as f:
            json.dump({"cut_from": run, "cut_at_s": t_last, "wall_time_s": wall}, f, indent=1)
        cut.append((u, seed, name, dst, t_last, n_psd))
    # compare on every cut member, --processes at a time
    codes, running, queue = {}, [], list(cut)
    while queue or running:
        while queue and len(running) < max(1, a.processes):
            dst = queue.pop(0)[3]
            log = open(os.path.join(dst, "compare.log"), "w")
            running.append((dst, log, subprocess.Popen([a.binary, "compare", dst], stdout=log, stderr=subprocess.STDOUT)))
        dst, log, proc = running.pop(0)
        codes[dst] = proc.wait()
        log.close()
    rows = []
    for k, (u, seed, name, dst, t_last, n_psd) in enumerate(cut):
        status = "completed" if codes[dst] == 0 else "failed"
        print(f"{name}: {u:g} m/s, seed {seed}, cut at {t_last:g} s, {n_psd} PSD snapshots, compare {status}")
        group = velocities.index(u)
        rows.append([k, group, sum(1 for x in rows if x[1] == group), seed, status, dst,
                     "" if status == "completed" else f"compare exited with {codes[dst]} (see compare.log)"])
    with open(os.path.join(out, "ensembles", a.row, "members.tsv"), "w") as f:
        f.write("member\tgroup\treplicate\tseed\tstatus\trun_folder\treason\n")
        for r in rows:
            f.write("\t".join(str(c) for c in r) + "\n")
    if a.row != "base":
        # what the row sets, from its runs' cases against the base's (the --set column of the
        # sensitivity table: the scene's values, not those of scripts/results/sensitivity_rows.tsv)
        base_rows = list(csv.DictReader(open(os.path.join(out, "ensembles", "base", "members.tsv")), delimiter="\t"))
        u0, run0 = members[0][0], members[0][2]
        base_run = next((r["run_folder"] for r in base_rows
                         if abs(float(scene_of(r["run_folder"])["bulk_velocity_m_per_s"]) - u0) < 1e-12), None)
        with open(os.path.join(out, "ensembles", a.row, "row.txt"), "w") as f:
            f.write(f"sets={row_settings(run0, base_run) if base_run else '?'}\n")
    else:
        write_study(a, out, members, velocities)
    if any(r[4] != "completed" for r in rows):
        sys.exit(1)


def write_study(a, out: str, members: list, velocities: list):
    """The base row's row.txt and study.txt (what make_results.py prints of the study)."""
    with open(os.path.join(out, "ensembles", "base", "row.txt"), "w") as f:
        f.write("sets=-\nwhat=base: the runs of the study as they ran (study.txt)\n")
    integrators = sorted({case_values(run).get("particles.integrator", "?").strip("'") for _, _, run in members})
    with open(os.path.join(out, "study.txt"), "w") as f:
        f.write(f"end_time_s={a.end_time}\n")
        f.write(f"velocities={','.join(f'{u:g}' for u in velocities)}\n")
        f.write(f"integrator={' and '.join(integrators)}\n")
        cases = sorted({os.path.join(ROOT, "cases", f"paper_u{int(round(u * 100)):03d}.nml") for u in velocities})
        f.write(f"case={','.join(cases)}\n")
        f.write(f"runs={' '.join(r for _, _, r in members)}\n")
        if a.note:
            f.write(f"note={a.note}\n")


if __name__ == "__main__":
    main()
