#!/usr/bin/env python3
"""docs/results.md's tables and figures from the study folder of run_study.sh.

  /usr/bin/python3 scripts/results/make_results.py --study DIR [--figures DIR] [--tables DIR]

Reads DIR/ensembles/<row>/ (one ensemble per row of sensitivity_rows.tsv: members at the three
bulk velocities, several seeds; each member's run folder with compare/ beside it) and writes:
- FIGURES/results_fig03 ... results_fig13 and results_collisions, results_breakage,
  results_sensitivity (.png), drawn from the base row with seed-to-seed 95 % bands;
- TABLES/results_claims.md (the claims table of the base row), results_sensitivity.md (the
  verdict of every claim for every row), results_numbers.csv (every number behind them) and
  results_study.md (what was run).
docs/results.md includes these tables (copied in by hand or by --update-doc, which replaces
the text between the <!-- BEGIN name --> and <!-- END name --> markers of the doc).

Every claim's verdict is computed by a function of this file from the per-seed numbers, with
the rules of verdicts.py (2 standard errors over seeds); the rule of each claim is written in
its function's docstring and in the table's "rule" column.
"""
from __future__ import annotations

import argparse
import csv
import glob
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import verdicts as V  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
K_BOLTZMANN = 1.380649e-23

# ----------------------------------------------------------------------------- reading


def read_columns(path: str) -> dict[str, np.ndarray]:
    with open(path) as f:
        lines = [ln for ln in f if ln.strip() and not ln.startswith("#")]
    rows = list(csv.reader(lines))
    if not rows:
        return {}
    head, body = rows[0], rows[1:]
    out = {}
    for j, name in enumerate(head):
        vals = []
        for r in body:
            try:
                vals.append(float(r[j]))
            except (ValueError, IndexError):
                vals.append(math.nan)
        out[name.strip()] = np.array(vals)
    return out


def read_key_values(path: str, sep: str) -> dict[str, str]:
    out = {}
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for ln in f:
            if sep in ln and not ln.startswith("#"):
                k, v = ln.split(sep, 1)
                out[k.strip()] = v.strip()
    return out


def num(d: dict, key: str) -> float:
    try:
        return float(d.get(key, "nan"))
    except ValueError:
        return math.nan


def read_psd(path: str) -> tuple[float, np.ndarray, np.ndarray]:
    with open(path) as f:
        first = f.readline()
    t = float(first.split("=")[1])
    c = read_columns(path)
    return t, c.get("primaries", np.array([])), c.get("radius_over_Rp", np.array([]))


class Member:
    """One seed at one velocity: its run folder and its own compare report."""

    def __init__(self, folder: str):
        self.folder = folder
        self.scene = {k: num({k: v}, k) for k, v in read_key_values(os.path.join(folder, "scene.txt"), "=").items()}
        self.velocity = self.scene.get("bulk_velocity_m_per_s", math.nan)
        self.ts = read_columns(os.path.join(folder, "timeseries.csv"))
        self.psd = sorted((read_psd(p) for p in glob.glob(os.path.join(folder, "psd", "psd_*.csv"))), key=lambda s: s[0])
        self.summary = {k: num({k: v}, k) for k, v in read_key_values(os.path.join(folder, "compare", "summary.csv"), ",").items()}
        cts = os.path.join(folder, "compare", "compare_timeseries.csv")
        self.cts = read_columns(cts) if os.path.exists(cts) else {}
        self._events = None

    @property
    def events(self) -> dict[str, np.ndarray]:
        if self._events is None:
            p = os.path.join(self.folder, "floc_events.csv")
            self._events = read_columns(p) if os.path.exists(p) else {}
        return self._events

    def t(self) -> np.ndarray:
        return self.ts["time_s"]

    def col(self, name: str) -> np.ndarray:
        return self.ts[name]


def load_ensemble(folder: str) -> dict[float, list[Member]]:
    """Members by bulk velocity (completed members only)."""
    rows = []
    with open(os.path.join(folder, "members.tsv")) as f:
        head = f.readline().rstrip("\n").split("\t")
        for ln in f:
            cells = ln.rstrip("\n").split("\t")
            rows.append(dict(zip(head, cells)))
    by_u: dict[float, list[Member]] = {}
    for r in rows:
        if r.get("status") != "completed":
            continue
        run = r["run_folder"]
        if not os.path.isabs(run):
            run = os.path.join(folder, run)
        if not os.path.isdir(run):
            continue
        m = Member(run)
        by_u.setdefault(round(m.velocity, 6), []).append(m)
    return dict(sorted(by_u.items()))


def read_rows_table() -> list[dict]:
    rows = []
    with open(os.path.join(HERE, "sensitivity_rows.tsv")) as f:
        for ln in f:
            if not ln.strip() or ln.startswith("#"):
                continue
            cells = ln.rstrip("\n").split("\t")
            cells += [""] * (4 - len(cells))
            rows.append({"id": cells[0], "status": cells[1], "sets": "" if cells[2] == "-" else cells[2], "what": cells[3]})
    return rows


# ----------------------------------------------------------------------------- per-member measures


def window_mask(t: np.ndarray, a: float, b: float) -> np.ndarray:
    return (t >= a - 1e-15) & (t <= b + 1e-15)


def onset_or_end(m: Member) -> float:
    """The plateau onset of compare's equilibrium test, else the end of the run."""
    t_on = m.summary.get("equilibrium_time_reached_s", math.nan)
    return t_on if math.isfinite(t_on) and t_on > 0 else float(m.t()[-1])


def log_slope(t: np.ndarray, r: np.ndarray, a: float, b: float) -> tuple[float, float]:
    """Least-squares slope of ln(R/Rp) over [a, b] (1/s) and the R^2 of that straight line."""
    w = window_mask(t, a, b) & np.isfinite(r) & (r > 0)
    if w.sum() < 4:
        return math.nan, math.nan
    x, y = t[w], np.log(r[w])
    p = np.polyfit(x, y, 1)
    res = y - np.polyval(p, x)
    ss = ((y - y.mean()) ** 2).sum()
    return float(p[0]), float(1 - (res ** 2).sum() / ss) if ss > 0 else math.nan


def rise_time(m: Member, fraction: float) -> float:
    """First time the mean R_F/R_p has made `fraction` of its rise to R_eq (the last-quarter mean),
    at least the third time-series row (so that a window [0, t] holds 3 rows)."""
    t, r = m.t(), m.col("mean_floc_radius_over_Rp")
    target = 1 + fraction * (last_quarter_mean(m) - 1)
    i = int(np.argmax(r >= target)) if np.any(r >= target) else len(t) - 1
    return float(t[max(i, min(2, len(t) - 1))])


def windows(m: Member) -> tuple[float, float, float]:
    """Early window [0, t_50]: until the mean R_F/R_p has made half its rise to R_eq; middle
    [t_50, t_90]: the next 40 % of the rise; late: the last quarter of the run."""
    return rise_time(m, 0.5), max(rise_time(m, 0.9), rise_time(m, 0.5)), 0.75 * float(m.t()[-1])


def cumulative_at(m: Member, name: str, t: float) -> float:
    tt, c = m.t(), m.col(name)
    i = int(np.searchsorted(tt, t - 1e-15))
    i = min(max(i, 0), len(tt) - 1)
    return float(c[i])


def breaks_per_merge(m: Member, a: float, b: float) -> float:
    merges = cumulative_at(m, "collision_successes", b) - cumulative_at(m, "collision_successes", a)
    breaks = cumulative_at(m, "breakages", b) - cumulative_at(m, "breakages", a)
    return breaks / merges if merges > 0 else math.nan


def breakage_modes(m: Member, a: float, b: float) -> tuple[int, int]:
    """Breaks by mode in [a, b] from floc_events.csv: (straining, shearing)."""
    e = m.events
    if not e:
        return 0, 0
    w = (e["event"] == 2) & window_mask(e["time_s"], a, b)
    return int(((e["outcome"] == 1) & w).sum()), int(((e["outcome"] == 2) & w).sum())


def last_quarter_mean(m: Member, name: str = "mean_floc_radius_over_Rp") -> float:
    t = m.t()
    w = t >= 0.75 * t[-1]
    return float(np.nanmean(m.col(name)[w]))


def steady_flocs(m: Member, min_primaries: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Flocs of the PSD snapshots of the last fifth of the run, pooled: (primaries, R_F/R_p)."""
    if not m.psd:
        return np.array([]), np.array([])
    t_end = m.psd[-1][0]
    ps = [s for s in m.psd if s[0] >= 0.8 * t_end]
    n = np.concatenate([s[1] for s in ps])
    r = np.concatenate([s[2] for s in ps])
    k = n >= min_primaries
    return n[k], r[k]


def lognormal_fit(r: np.ndarray) -> tuple[float, float]:
    """Maximum likelihood log-normal (closed form on ln x): (mu, sigma); NaN below 5 flocs."""
    r = r[np.isfinite(r) & (r > 0)]
    if len(r) < 5 or np.ptp(r) <= 0:
        return math.nan, math.nan
    y = np.log(r)
    return float(y.mean()), float(y.std())


def lognormal_pdf(x: np.ndarray, mu: float, sigma: float) -> np.ndarray:
    return np.exp(-(np.log(x) - mu) ** 2 / (2 * sigma ** 2)) / (x * sigma * math.sqrt(2 * math.pi))


def last_snapshot_fits(m: Member) -> tuple[str, float]:
    """compare's fits of the last PSD snapshot (psd_fits.csv: the flocs of >= 3 primaries; log-
    normal, normal, gamma, Weibull by maximum likelihood): the lowest-AIC family ('' if none was
    fitted) and the log-normal's parametric-bootstrap KS p-value."""
    p = os.path.join(m.folder, "compare", "psd_fits.csv")
    if not os.path.exists(p):
        return "", math.nan
    with open(p) as f:
        rows = [r for r in csv.DictReader(f) if r.get("ok") == "1"]
    if not rows:
        return "", math.nan
    t_last = max(float(r["time_s"]) for r in rows)
    last = [r for r in rows if float(r["time_s"]) == t_last]
    best = min(last, key=lambda r: float(r["aic"]))["distribution"]
    ks = next((float(r["ks_p_value"]) for r in last if r["distribution"] == "lognormal"), math.nan)
    return best, ks


def chimmili_residual_thirds(m: Member) -> tuple[float, float, float, float]:
    """Mean of DEM - fitted Eq 20 over the early, middle and late third of the snapshot times
    (t > 0), and the R^2 of the fit on the DEM curve."""
    c = m.cts
    if not c or "residual_fit" not in c:
        return (math.nan,) * 4
    t, res, d = c["time_s"], c["residual_fit"], c["dem_mean_radius_over_Rp"]
    ok = (t > 0) & np.isfinite(res)
    if ok.sum() < 6:
        return (math.nan,) * 4
    t, res, d = t[ok], res[ok], d[ok]
    T = t[-1]
    thirds = [float(res[(t > k * T / 3) & (t <= (k + 1) * T / 3 + 1e-15)].mean()) for k in range(3)]
    ss = ((d - d.mean()) ** 2).sum()
    r2 = float(1 - (res ** 2).sum() / ss) if ss > 0 else math.nan
    return thirds[0], thirds[1], thirds[2], r2


def levich_ratio(m: Member) -> float:
    """Judged collisions per unit volume and time over the early window (until the mean radius
    has made half its rise: mostly singlets) against Eq 16, N_C = 32/3 n^2 R_p^3 gamma, with n
    the primaries per unit volume and gamma the mean shear rate of the scene."""
    t1 = windows(m)[0]
    attempts = cumulative_at(m, "collision_attempts", t1)
    vol = m.scene["domain_volume_m3"]
    n = m.scene["primary_count"] / vol
    rp = m.scene["primary_radius_m"]
    gamma = m.scene["mean_shear_rate_1_per_s"]
    nc = 32.0 / 3.0 * n * n * rp ** 3 * gamma
    return attempts / (t1 * vol) / nc if t1 > 0 else math.nan


# ----------------------------------------------------------------------------- claims


def est(values, label) -> V.Estimate:
    return V.estimate(values, label)


def per_u(data, fn) -> list[V.Estimate]:
    return [est([fn(m) for m in ms], f"U = {u:g} m/s") for u, ms in data.items()]


def fmt_list(ests: list[V.Estimate], digits=3) -> str:
    return "; ".join(f"{e.label.replace('U = ', '')}: {e.text(digits)}" for e in ests)


class Claims:
    """The claims of the paper's Results and Conclusions, each judged by one method."""

    def __init__(self, data: dict[float, list[Member]]):
        self.data = data
        self.u = list(data.keys())
        self.numbers: list[tuple[str, str, float, float, int]] = []  # (claim, quantity, mean, se, n)
        self._steady_why: str | None = None  # _no_steady_state's answer, once worked out

    def keep(self, claim: str, what: str, ests: list[V.Estimate]):
        for e in ests:
            self.numbers.append((claim, f"{what} [{e.label}]", e.mean, e.se, e.n))

    def mid(self) -> list[Member]:
        """The members at the paper's base velocity (0.75 m/s, else the middle one)."""
        if 0.75 in self.data:
            return self.data[0.75]
        return self.data[self.u[len(self.u) // 2]]

    # Each returns (paper says, rule, we measure, verdict, why).
    def early_exponential(self):
        """Holds if at every velocity, over the early window [0, t_50] (until the mean R_F/R_p has
        made half its rise to R_eq), (a) breakages are at most 20 % of the merges and (b)
        ln(R_F/R_p) grows (slope > 0) and a straight line in t explains >= 95 % of its variance
        (R^2 of the mean over seeds). While R_F/R_p - 1 << 1, exponential and linear growth look
        alike: (b) tests the form Eq 18 predicts, not a proof of it."""
        ratio = per_u(self.data, lambda m: breaks_per_merge(m, 0, windows(m)[0]))
        slope = per_u(self.data, lambda m: log_slope(m.t(), m.col("mean_floc_radius_over_Rp"), 0, windows(m)[0])[0])
        r2 = per_u(self.data, lambda m: log_slope(m.t(), m.col("mean_floc_radius_over_Rp"), 0, windows(m)[0])[1])
        self.keep("early_exponential", "breaks per merge, early window", ratio)
        self.keep("early_exponential", "d ln(R_F/R_p)/dt early (1/s)", slope)
        self.keep("early_exponential", "R^2 of ln(R_F/R_p) linear in t, early", r2)
        parts = [V.at_most(e, 0.2, f"breaks/merges {e.label}") for e in ratio]
        parts += [V.sign(e, +1, f"early slope {e.label}") for e in slope]
        parts += [V.at_least(e, 0.95, f"R^2 {e.label}") for e in r2]
        v, why = V.combine(parts)
        meas = (f"breaks per merge early {fmt_list(ratio, 2)}; d ln R/dt early {fmt_list(slope, 3)} 1/s; "
                f"R^2 of the straight line in ln R {fmt_list(r2, 3)}")
        return ("mean floc size first grows exponentially: agglomeration dominates (Sec 3.1, Fig 4; Conclusions)",
                "breaks <= 0.2 merges and ln R rising, linear in t (R^2 >= 0.95), over [0, t_50], every U",
                meas, v, why)

    def growth_slows(self):
        """Holds if at every velocity the growth rate d ln(R_F/R_p)/dt over the middle window
        [t_50, t_90] (the next 40 % of the rise) is below the early one beyond 2 se (paired per seed) and the breaks per
        merge rise from the early to the middle window beyond 2 se."""
        def drop(m):
            a, b, _ = windows(m)
            r = m.col("mean_floc_radius_over_Rp")
            return log_slope(m.t(), r, 0, a)[0] - log_slope(m.t(), r, a, b)[0]

        def rise(m):
            a, b, _ = windows(m)
            return breaks_per_merge(m, a, b) - breaks_per_merge(m, 0, a)
        d = per_u(self.data, drop)
        r = per_u(self.data, rise)
        self.keep("growth_slows", "early - middle growth rate of ln R (1/s)", d)
        self.keep("growth_slows", "rise of breaks per merge, early -> middle", r)
        v, why = V.combine([V.sign(e, +1, f"slowdown {e.label}") for e in d] +
                           [V.sign(e, +1, f"fragmentation share rise {e.label}") for e in r])
        return ("then the growth slows as fragmentation becomes important (Sec 3.1)",
                "growth rate over [t_50, t_90] < over [0, t_50] and breaks/merge rising, beyond 2 se, every U",
                f"drop of d ln R/dt {fmt_list(d)} 1/s; rise of breaks per merge {fmt_list(r, 2)}", v, why)

    def dynamic_equilibrium(self):
        """Holds if at every velocity at least 3/4 of the seeds pass compare's equilibrium test
        (docs/analysis.md: no significant trend, <= 5 % change over the last quarter) and the
        breaks per merge over the last quarter are within [0.9, 1.1] (breaks that split a floc
        balance merges). The breaks by mode (straining, shearing) are counted from
        floc_events.csv."""
        parts, meas = [], []
        for u, ms in self.data.items():
            k = sum(1 for m in ms if m.summary.get("equilibrium_reached", 0) == 1)
            parts.append(V.fraction(k, len(ms), 0.75, f"seeds at equilibrium at U = {u:g}"))
            meas.append(f"{u:g}: {k}/{len(ms)} at equilibrium")
        ratio = per_u(self.data, lambda m: breaks_per_merge(m, windows(m)[2], m.t()[-1]))
        shear = per_u(self.data, lambda m: (lambda s: s[1] / max(1, s[0] + s[1]))(breakage_modes(m, 0, m.t()[-1])))
        self.keep("dynamic_equilibrium", "breaks per merge, last quarter", ratio)
        self.keep("dynamic_equilibrium", "shearing share of breaks, whole run", shear)
        parts += [V.within(e, 0.9, 1.1, f"breaks/merges last quarter {e.label}") for e in ratio]
        v, why = V.combine(parts)
        return ("finally growth stops: dynamic equilibrium of agglomeration and fragmentation (Sec 3.1; Conclusions)",
                ">= 3/4 of seeds pass the equilibrium test and breaks/merges in [0.9, 1.1] over the last quarter, every U",
                "; ".join(meas) + f"; breaks per merge, last quarter {fmt_list(ratio)}; "
                f"shearing share of the breaks {fmt_list(shear, 2)} (the rest straining)", v, why)

    def psd_fine_to_coarse(self):
        """Holds if at every velocity, from the first PSD snapshot after t = 0 to the last one, the
        singlet fraction falls and the 90th percentile of R_F/R_p rises, each beyond 2 se (paired
        per seed)."""
        def singlet_drop(m):
            s = [x for x in m.psd if x[0] > 0]
            return float((s[0][1] == 1).mean() - (s[-1][1] == 1).mean()) if len(s) >= 2 else math.nan

        def p90_rise(m):
            s = [x for x in m.psd if x[0] > 0]
            return float(np.percentile(s[-1][2], 90) - np.percentile(s[0][2], 90)) if len(s) >= 2 else math.nan
        a = per_u(self.data, singlet_drop)
        b = per_u(self.data, p90_rise)
        self.keep("psd_fine_to_coarse", "fall of the singlet fraction, first -> last snapshot", a)
        self.keep("psd_fine_to_coarse", "rise of the 90th percentile of R_F/R_p", b)
        v, why = V.combine([V.sign(e, +1, f"singlet fall {e.label}") for e in a] +
                           [V.sign(e, +1, f"p90 rise {e.label}") for e in b])
        return ("PSDs move from fine to coarse sizes (Fig 5; Conclusions)",
                "singlet fraction falls and 90th percentile of R_F/R_p rises, first -> last snapshot, beyond 2 se, every U",
                f"singlet fraction falls by {fmt_list(a, 2)}; 90th percentile rises by {fmt_list(b, 3)}", v, why)

    def small_flocs_late(self):
        """Holds if at every velocity the flocs of one or two primaries are at least 25 % of the
        flocs of the steady PSD (last fifth) and the flocs larger than half the largest size of
        the member's steady PSD (R_F/R_p above (1 + max)/2) are at most 10 %."""
        small = per_u(self.data, lambda m: (lambda n: float((n <= 2).mean()) if len(n) else math.nan)(steady_flocs(m)[0]))

        def large(m):
            n, r = steady_flocs(m)
            return float((r > 0.5 * (1 + r.max())).mean()) if len(r) else math.nan
        big = per_u(self.data, large)
        self.keep("small_flocs_late", "share of flocs of 1-2 primaries, steady PSD", small)
        self.keep("small_flocs_late", "share of flocs above half the largest size, steady PSD", big)
        v, why = V.combine([V.at_least(e, 0.25, f"small share {e.label}") for e in small] +
                           [V.at_most(e, 0.10, f"large share {e.label}") for e in big])
        return ("small flocs stay numerous late; large flocs have low frequencies (Fig 5; Conclusions)",
                "flocs of 1-2 primaries >= 25 % and flocs above half the largest size <= 10 % of the steady PSD, every U",
                f"1-2 primaries: {fmt_list(small, 3)}; above half the largest size: {fmt_list(big, 2)}", v, why)

    def lognormal_best(self):
        """Holds if at every velocity the log-normal has the lowest AIC among compare's four
        families (log-normal, normal, gamma, Weibull; maximum likelihood on the flocs of >= 3
        primaries of the last PSD snapshot) in at least 3/4 of the seeds; does not hold if it is
        best in fewer than 3/8. The share of seeds whose log-normal passes the KS test
        (parametric-bootstrap p >= 0.05) is shown beside it: best is not the same as good."""
        parts, meas = [], []
        for u, ms in self.data.items():
            fits = [last_snapshot_fits(m) for m in ms]
            k = sum(1 for b, _ in fits if b == "lognormal")
            ok = sum(1 for _, p in fits if math.isfinite(p) and p >= 0.05)
            parts.append(V.fraction(k, len(ms), 0.75, f"seeds with log-normal best at U = {u:g}"))
            fams = ", ".join(f"{f} {sum(1 for b, _ in fits if b == f)}" for f in sorted({b or 'none' for b, _ in fits}))
            meas.append(f"{u:g}: log-normal best in {k}/{len(ms)} ({fams}); its KS p >= 0.05 in {ok}/{len(ms)}")
        v, why = V.combine(parts)
        return ("log-normal fits the PSD best among the distributions tried (Fig 6; Conclusions)",
                "log-normal lowest AIC of 4 families (flocs >= 3 primaries, last snapshot) in >= 3/4 of seeds, every U",
                "; ".join(meas), v, why)

    def _df(self, m: Member) -> float:
        return m.summary.get("fractal_dimension_reported", math.nan)

    def _df_reason(self) -> str:
        n_max = max((int(s[1].max()) for ms in self.data.values() for m in ms for s in m.psd[-1:] if len(s[1])), default=0)
        return (f"compare's d_f (docs/analysis.md, Fractal dimension) needs flocs of >= 10 primaries or a mean of >= 5 "
                f"primaries per floc; the largest floc of the last snapshots here has {n_max} primaries")

    def df_value(self):
        """Holds if compare's d_f at 0.75 m/s (per floc if valid, else over time; NaN when outside
        its validity rules) agrees with 1.696 within 2 se, with 2 se <= 0.05."""
        e = est([self._df(m) for m in self.mid()], f"U = {self.mid()[0].velocity:g} m/s")
        self.keep("df_value", "d_f (compare)", [e])
        v, why = V.equals(e, 1.696, 0.05, "d_f")
        if e.n < 2:
            why = "d_f not determined in any seed: " + self._df_reason()
        return ("average fractal dimension d_f = 1.696 at 0.75 m/s (Eq 23, Fig 7)",
                "|d_f - 1.696| <= 2 se and 2 se <= 0.05", f"d_f {e.text()} ({e.n} seeds with a valid d_f)", v, why)

    def df_range(self):
        """Holds if at every velocity d_f +- 2 se lies inside [1.65, 1.74]."""
        d = per_u(self.data, self._df)
        self.keep("df_range", "d_f (compare)", d)
        v, why = V.combine([V.within(e, 1.65, 1.74, f"d_f {e.label}") for e in d])
        if all(e.n < 2 for e in d):
            why = "d_f not determined: " + self._df_reason()
        return ("d_f lies in 1.65-1.74 over the three velocities (Conclusions)", "d_f +- 2 se inside [1.65, 1.74], every U",
                f"d_f {fmt_list(d)}", v, why)

    def df_rises(self):
        """Holds if d_f increases with velocity at every step beyond 2 se."""
        d = per_u(self.data, self._df)
        v, why = V.ordered(d, +1, "d_f")
        if all(e.n < 2 for e in d):
            why = "d_f not determined: " + self._df_reason()
        return ("d_f rises with velocity: more compact flocs (Fig 10; Conclusions)", "d_f increasing in U beyond 2 se at each step",
                f"d_f {fmt_list(d)}", v, why)

    def _no_steady_state(self) -> str:
        """Why the claims on the steady state (R_eq and the steady PSD, claims 11-14) cannot be
        judged, or '' if they can. A velocity has a steady state when at least 3/4 of its seeds
        pass compare's equilibrium test, or when merges and breaks balance over the last
        quarter of the run (breaks per merge within [0.9, 1.1], mean over seeds): the paper's
        equilibrium of agglomeration and fragmentation. Without one the last quarter of the run
        is a moment of growth: which velocity has the larger flocs then is measured (and
        shown), but it is not the paper's claim about the equilibrium."""
        if self._steady_why is not None:  # the same for the four claims: worked out once
            return self._steady_why
        missing = []
        for u, ms in self.data.items():
            k = sum(1 for m in ms if m.summary.get("equilibrium_reached", 0) == 1)
            ratio = est([breaks_per_merge(m, windows(m)[2], m.t()[-1]) for m in ms], "")
            balanced = ratio.n > 0 and math.isfinite(ratio.mean) and 0.9 <= ratio.mean <= 1.1
            if k >= 0.75 * len(ms) or balanced:
                continue
            missing.append(f"U = {u:g} m/s ({k} of {len(ms)} seeds at equilibrium, "
                           f"breaks per merge over the last quarter {ratio.text(2)})")
        self._steady_why = ("no steady state to compare at " + "; ".join(missing) +
                            ": the numbers are those of the last quarter of a growing run") if missing else ""
        return self._steady_why

    def _steady(self, verdict: tuple[str, str]) -> tuple[str, str]:
        """A steady-state claim's verdict, or not determined with why (and what the numbers of
        the last quarter show) when a velocity has no steady state."""
        why_not = self._no_steady_state()
        if not why_not:
            return verdict
        return V.NOT_DETERMINED, f"{why_not}; by the rule they would give '{verdict[0]}' ({verdict[1]})"

    def equilibrium_sooner(self):
        """Holds if the plateau onset (compare's equilibrium test; seeds not at equilibrium left
        out) decreases with velocity at every step beyond 2 se."""
        t = per_u(self.data, lambda m: m.summary.get("equilibrium_time_reached_s", math.nan) * 1e3)
        self.keep("equilibrium_sooner", "plateau onset (ms)", t)
        v, why = V.ordered(t, -1, "onset")
        return ("higher velocity: dynamic equilibrium reached sooner (Fig 8; Conclusions)",
                "plateau onset decreasing in U beyond 2 se at each step", f"onset (ms) {fmt_list(t)}", v, why)

    def req_smaller(self):
        """Holds if R_eq/R_p, the mean R_F/R_p over the last quarter of the run (every seed),
        decreases with velocity at every step beyond 2 se."""
        r = per_u(self.data, last_quarter_mean)
        self.keep("req_smaller", "R_eq/R_p (last-quarter mean)", r)
        v, why = self._steady(V.ordered(r, -1, "R_eq/R_p"))
        return ("higher velocity: smaller equilibrium mean floc radius R_eq (Fig 8; Conclusions)",
                "R_eq/R_p (last-quarter mean) decreasing in U beyond 2 se at each step; a steady state at every U", f"R_eq/R_p {fmt_list(r, 4)}", v, why)

    def _steady_lognormal(self, m, which):
        mu, sigma = lognormal_fit(steady_flocs(m, 3)[1])
        return math.exp(mu) if which == "median" else sigma

    def psd_smaller(self):
        """Holds if the steady PSD of all flocs (singlets included) shifts to smaller sizes with
        velocity: the share of its flocs larger than a dimer (>= 3 primaries) and the mean
        primaries per floc of the last quarter (Eq 22) both decrease at every step beyond 2 se.
        (Its mean R_F/R_p is R_eq, claim req_smaller.)"""
        big = per_u(self.data, lambda m: (lambda n: float((n >= 3).mean()) if len(n) else math.nan)(steady_flocs(m)[0]))
        npf = per_u(self.data, lambda m: last_quarter_mean(m, "mean_primaries_per_floc"))
        self.keep("psd_smaller", "share of flocs of >= 3 primaries, steady PSD", big)
        self.keep("psd_smaller", "mean primaries per floc, last quarter", npf)
        v, why = self._steady(V.combine([V.ordered(big, -1, "share of >= 3 primaries"), V.ordered(npf, -1, "primaries per floc")]))
        return ("higher velocity: PSD shifted to smaller sizes (Fig 9; Conclusions): the PSD of all flocs",
                "share of flocs of >= 3 primaries (steady PSD) and mean primaries per floc decreasing in U beyond 2 se; a steady state at every U",
                f"share of >= 3 primaries {fmt_list(big, 3)}; primaries per floc {fmt_list(npf, 4)}", v, why)

    def lognormal_smaller(self):
        """Holds if the median exp(mu) of the log-normal fitted (maximum likelihood, per seed) to
        the flocs of >= 3 primaries of the steady PSD (the flocs the log-normal describes,
        docs/analysis.md) decreases with velocity at every step beyond 2 se."""
        med = per_u(self.data, lambda m: self._steady_lognormal(m, "median"))
        self.keep("lognormal_smaller", "steady log-normal median R_F/R_p (flocs >= 3 primaries)", med)
        v, why = self._steady(V.ordered(med, -1, "log-normal median"))
        return ("higher velocity: the fitted log-normals shift to smaller sizes (Fig 9)",
                "median of the steady log-normal (flocs >= 3 primaries) decreasing in U beyond 2 se; a steady state at every U",
                f"median R_F/R_p {fmt_list(med, 4)}", v, why)

    def psd_narrower(self):
        """Holds if the sigma of the steady log-normal (flocs of >= 3 primaries, per seed)
        decreases with velocity at every step beyond 2 se."""
        s = per_u(self.data, lambda m: self._steady_lognormal(m, "sigma"))
        self.keep("psd_narrower", "steady log-normal sigma", s)
        v, why = self._steady(V.ordered(s, -1, "sigma"))
        return ("higher velocity: PSD within a narrower range (Fig 9)", "steady log-normal sigma decreasing in U beyond 2 se; a steady state at every U",
                f"sigma {fmt_list(s)}", v, why)

    def _residuals(self):
        early = per_u(self.data, lambda m: chimmili_residual_thirds(m)[0])
        middle = per_u(self.data, lambda m: chimmili_residual_thirds(m)[1])
        late = per_u(self.data, lambda m: chimmili_residual_thirds(m)[2])
        return early, middle, late

    def chimmili_early(self):
        """Holds if at every velocity the mean residual DEM - fitted Eq 20 over the early third of
        the snapshot times is positive beyond 2 se over seeds (the model under-predicts); each
        seed's Eq 20 is fitted by compare (R_eq and beta free, weighted least squares)."""
        early, middle, late = self._residuals()
        self.keep("chimmili_early", "mean residual DEM - Eq 20, early third", early)
        self.keep("chimmili_early", "mean residual DEM - Eq 20, middle third", middle)
        self.keep("chimmili_early", "mean residual DEM - Eq 20, late third", late)
        v, why = V.combine([V.sign(e, +1, f"early residual {e.label}") for e in early])
        return ("fitted Chimmili model (Eq 20) under-predicts at early times (Figs 11-13)",
                "DEM - Eq 20 > 0 over the early third of the snapshots, beyond 2 se, every U",
                f"DEM - Eq 20 (R_F/R_p), early third {fmt_list(early, 2)}", v, why)

    def chimmili_later(self):
        """Holds if at every velocity the mean residual DEM - fitted Eq 20 over the middle third of
        the snapshot times (later, before the steady state) is negative beyond 2 se over seeds."""
        early, middle, late = self._residuals()
        v, why = V.combine([V.sign(e, -1, f"middle residual {e.label}") for e in middle])
        return ("... and over-predicts later, before the steady state (Figs 11-13)",
                "DEM - Eq 20 < 0 over the middle third of the snapshots, beyond 2 se, every U",
                f"middle third {fmt_list(middle, 2)}; late third {fmt_list(late, 2)}", v, why)

    def chimmili_match(self):
        """Holds if at every velocity the R^2 of the fitted Eq 20 on the DEM curve is >= 0.9
        (mean - 2 se), i.e. the model explains 90 % of the variance of the mean radius."""
        r2 = per_u(self.data, lambda m: chimmili_residual_thirds(m)[3])
        self.keep("chimmili_match", "R^2 of Eq 20 on the DEM curve", r2)
        v, why = V.combine([V.at_least(e, 0.9, f"R^2 {e.label}") for e in r2])
        return ("the Chimmili model matches the simulation satisfactorily (Sec 3.3; Conclusions)",
                "R^2 of the fitted Eq 20 >= 0.9 (beyond 2 se), every U", f"R^2 {fmt_list(r2)}", v, why)

    def levich(self):
        """Holds if at every velocity the judged collisions per unit volume and time over the early
        window [0, t_50], divided by Eq 16 (n = primaries per volume, gamma = the scene's mean
        shear rate), lies within [0.5, 2] (+- 2 se); does not hold if entirely outside. The paper
        uses Eq 16 only as the basis of Eq 17-20; it does not report its DEM collision rate."""
        r = per_u(self.data, levich_ratio)
        self.keep("levich", "collision rate / Eq 16, early window", r)
        v, why = V.combine([V.within(e, 0.5, 2.0, f"rate/Levich {e.label}") for e in r])
        return ("collision rate of a laminar shear flow: Levich, Eq 16 (Sec 2.2, basis of Eq 17-20)",
                "measured / Eq 16 within a factor 2 (+- 2 se), every U", f"measured / Eq 16 {fmt_list(r)}", v, why)

    def efficiency(self):
        """Holds if the measured collision efficiency (successes / judged collisions at the end,
        every U) agrees with Eq 12, beta = exp(-U_bar / k_B T) (Table 3), within a factor 1.5
        (+- 2 se). The Chimmili fit's beta is shown beside it."""
        b = per_u(self.data, lambda m: float(m.col("collision_efficiency")[-1]))
        bf = per_u(self.data, lambda m: m.summary.get("fit_collision_efficiency", math.nan))
        model = next(m.scene.get("collision_efficiency_model", math.nan) for ms in self.data.values() for m in ms)
        self.keep("efficiency", "measured beta", b)
        self.keep("efficiency", "beta of the Chimmili fit", bf)
        self.numbers.append(("efficiency", "Eq 12 beta", model, 0.0, 1))
        v, why = V.combine([V.within(e, model / 1.5, model * 1.5, f"beta {e.label}") for e in b])
        return ("collision efficiency beta = exp(-U_bar/k_B T), Eq 12 with Table 3",
                "measured beta within a factor 1.5 of Eq 12 (+- 2 se), every U",
                f"Eq 12: {model:.3g}; measured {fmt_list(b)}; fitted by Eq 20 {fmt_list(bf)}", v, why)

    ORDER = ["early_exponential", "growth_slows", "dynamic_equilibrium", "psd_fine_to_coarse", "small_flocs_late",
             "lognormal_best", "df_value", "df_range", "df_rises", "equilibrium_sooner", "req_smaller", "psd_smaller",
             "lognormal_smaller", "psd_narrower", "chimmili_early", "chimmili_later", "chimmili_match", "levich",
             "efficiency"]

    def all(self) -> list[tuple[str, tuple]]:
        out = []
        for name in self.ORDER:
            try:
                out.append((name, getattr(self, name)()))
            except Exception as exc:  # a claim the data cannot feed is not determined, with why
                doc = getattr(self, name).__doc__ or ""
                out.append((name, (name, doc.split(".")[0], "n/a", V.NOT_DETERMINED, f"cannot compute: {exc!r}")))
        return out


# ----------------------------------------------------------------------------- figures


def import_pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def band_over_members(ms: list[Member], name: str, tgrid=None):
    """Mean and 95 % band over seeds of a time-series column (members share their rows)."""
    n = min(len(m.t()) for m in ms)
    t = ms[0].t()[:n]
    y = np.array([m.col(name)[:n] for m in ms])
    mean = np.nanmean(y, axis=0)
    if len(ms) < 2:
        return t, mean, mean, mean
    h = V.t975(len(ms) - 1) * np.nanstd(y, axis=0, ddof=1) / math.sqrt(len(ms))
    return t, mean, mean - h, mean + h


def curve_band(curves: np.ndarray):
    """Mean and 95 % band over rows of an array of curves (NaN rows ignored)."""
    c = curves[np.all(np.isfinite(curves), axis=1)]
    if len(c) == 0:
        return None
    mean = c.mean(axis=0)
    if len(c) < 2:
        return mean, mean, mean
    h = V.t975(len(c) - 1) * c.std(axis=0, ddof=1) / math.sqrt(len(c))
    return mean, mean - h, mean + h


COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
# R_F/R_p above which the size axes are logarithmic: the reduced scene's flocs reach about 3, the
# paper scene's tens (on a linear axis the first bin would hold almost every floc).
LOG_SIZE_AXIS_ABOVE = 5


def figures(data: dict[float, list[Member]], outdir: str, claims: Claims, prefix: str = "results_",
            scene: str = "reduced scene") -> list[str]:
    plt = import_pyplot()
    os.makedirs(outdir, exist_ok=True)
    made = []
    mid = claims.mid()
    u_mid = mid[0].velocity

    def save(fig, name):
        p = os.path.join(outdir, prefix + name)
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        made.append(p)

    # Figure 3: the fluid field of one member at 0.75 m/s, at the middle of its run.
    vtrs = sorted(glob.glob(os.path.join(mid[0].folder, "fluid", "fluid_*.vtr")))
    p3 = os.path.join(outdir, prefix + "fig03_flow.png")
    if vtrs:
        subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "plots", "plot_fluid.py"), vtrs[len(vtrs) // 2], p3],
                       check=True)
        made.append(p3)
    else:
        fig, ax = plt.subplots(figsize=(5, 2))
        ax.text(0.5, 0.5, "no fluid snapshot in the members", ha="center")
        ax.axis("off")
        save(fig, "fig03_flow.png")

    # Figure 4: Eq 21-22 against time at 0.75 m/s with the band over seeds.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, name, lab in zip(axes, ("mean_floc_radius_over_Rp", "mean_primaries_per_floc"),
                             ("mean R_F/R_p (Eq 21)", "mean primaries per floc (Eq 22)")):
        t, m, lo, hi = band_over_members(mid, name)
        ax.fill_between(t * 1e3, lo, hi, alpha=0.3, label="95 % band over seeds")
        ax.plot(t * 1e3, m, label=f"mean of {len(mid)} seeds")
        ax.set_xlabel("t (ms)")
        ax.set_ylabel(lab)
        ax.legend()
    fig.suptitle(f"Figure 4 ({scene}, U = {u_mid:g} m/s)")
    save(fig, "fig04_mean_size.png")

    # Figures 5 and 6: PSD at several times, histograms and fitted log-normals, with bands.
    times = [s[0] for s in mid[0].psd if s[0] > 0]
    pick = [times[int(round(k * (len(times) - 1) / 4))] for k in range(5)] if len(times) >= 5 else times
    rmax = max(float(s[2].max()) for m in mid for s in m.psd if len(s[2]))
    log_bins = rmax > LOG_SIZE_AXIS_ABOVE
    edges = np.geomspace(1.0 - 1e-9, 1.05 * rmax, 16) if log_bins else np.linspace(1.0 - 1e-9, 1.05 * rmax, 16)
    fig, ax = plt.subplots(figsize=(7, 4))
    fig6, ax6 = plt.subplots(figsize=(7, 4))
    x = np.geomspace(1.0, 1.05 * rmax, 300) if log_bins else np.linspace(1.0, 1.05 * rmax, 300)
    for k, tp in enumerate(pick):
        hs, pdfs = [], []
        for m in mid:
            s = min(m.psd, key=lambda q: abs(q[0] - tp))
            h, _ = np.histogram(s[2], bins=edges)
            hs.append(100 * h / max(1, len(s[2])))
            mu, sg = lognormal_fit(s[2][s[1] >= 3])
            pdfs.append(lognormal_pdf(x, mu, sg) if math.isfinite(mu) and sg > 0 else np.full_like(x, np.nan))
        b = curve_band(np.array(hs))
        c = np.sqrt(edges[1:] * edges[:-1]) * (1 + 0.02 * (k - 2)) if log_bins else \
            0.5 * (edges[1:] + edges[:-1]) + (k - 2) * 0.004 * rmax
        ax.errorbar(c, b[0], yerr=[b[0] - b[1], b[2] - b[0]], fmt="o", ms=3, capsize=2,
                    color=COLORS[k % 5], label=f"t = {tp * 1e3:.3g} ms")
        bp = curve_band(np.array(pdfs))
        if bp is not None:
            ax6.fill_between(x, bp[1], bp[2], alpha=0.25, color=COLORS[k % 5])
            ax6.plot(x, bp[0], color=COLORS[k % 5], label=f"t = {tp * 1e3:.3g} ms")
    ax.set_yscale("log")
    if log_bins:
        ax.set_xscale("log")
        ax6.set_xscale("log")
    ax.set_xlabel("R_F/R_p")
    ax.set_ylabel("frequency (% of flocs)")
    ax.set_title(f"Figure 5: PSD at U = {u_mid:g} m/s (mean and 95 % band over seeds)")
    ax.legend()
    save(fig, "fig05_psd.png")
    ax6.set_xlabel("R_F/R_p")
    ax6.set_ylabel("log-normal pdf (flocs of >= 3 primaries)")
    ax6.set_title(f"Figure 6: fitted log-normals at U = {u_mid:g} m/s")
    ax6.legend()
    save(fig6, "fig06_lognormal.png")

    # Figure 7: Eq 23 on log-log axes, every floc of the last snapshot (all seeds) and the means over time.
    fig, ax = plt.subplots(figsize=(6, 4.5))
    n_all = np.concatenate([m.psd[-1][1] for m in mid])
    r_all = np.concatenate([m.psd[-1][2] for m in mid])
    ax.scatter(r_all, n_all, s=6, alpha=0.3, label="flocs of the last snapshot, all seeds")
    for m in mid:
        ax.plot(m.col("mean_floc_radius_over_Rp"), m.col("mean_primaries_per_floc"), color="0.6", lw=0.6)
    t, r_m, _, _ = band_over_members(mid, "mean_floc_radius_over_Rp")
    _, n_m, _, _ = band_over_members(mid, "mean_primaries_per_floc")
    ax.plot(r_m, n_m, "k-", label="Eq 22 against Eq 21 over time: mean of seeds (grey: each seed)")
    k2 = n_all >= 2
    if k2.sum() >= 5:
        p = np.polyfit(np.log(r_all[k2]), np.log(n_all[k2]), 1)
        xx = np.linspace(1, r_all.max(), 50)
        ax.plot(xx, np.exp(np.polyval(p, np.log(xx))), "r--",
                label=f"slope over flocs >= 2 primaries: {p[0]:.2f} (not compare's d_f)")
    ax.plot([1, 1.696 ** 0 * r_all.max()], [1, r_all.max() ** 1.696], "g:", label="paper: d_f = 1.696")
    ax.set_xscale("log")
    ax.set_yscale("log")
    from matplotlib.ticker import FuncFormatter, NullFormatter
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(NullFormatter())
    # Ticks that read on a log axis from 1 to the largest floc (the reduced scene's flocs reach
    # R_F/R_p of about 3, the paper scene's tens).
    nice = np.array([1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 7, 10, 15, 20, 30, 50, 70, 100, 150, 200, 300, 500, 700, 1000, 2000, 5000])
    rx, ny = max(float(r_all.max()), float(np.nanmax(r_m))), max(float(n_all.max()), float(np.nanmax(n_m)))
    xt = nice[nice <= 1.05 * rx]
    yt = nice[(nice <= 1.05 * ny) & (nice >= 1)]
    ax.set_xticks(xt[:: max(1, len(xt) // 7)])
    ax.set_yticks(yt[:: max(1, len(yt) // 7)])
    ax.set_xlabel("R_F/R_p")
    ax.set_ylabel("primaries per floc")
    ax.set_title(f"Figure 7 (U = {u_mid:g} m/s)")
    ax.legend(fontsize=7)
    save(fig, "fig07_fractal.png")

    # Figure 8: Eq 21-22 against time, every velocity.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for k, (u, ms) in enumerate(data.items()):
        for ax, name in zip(axes, ("mean_floc_radius_over_Rp", "mean_primaries_per_floc")):
            t, m, lo, hi = band_over_members(ms, name)
            ax.fill_between(t * 1e3, lo, hi, alpha=0.25, color=COLORS[k])
            ax.plot(t * 1e3, m, color=COLORS[k], label=f"U = {u:g} m/s ({len(ms)} seeds)")
    axes[0].set_ylabel("mean R_F/R_p (Eq 21)")
    axes[1].set_ylabel("mean primaries per floc (Eq 22)")
    for ax in axes:
        ax.set_xlabel("t (ms)")
        ax.legend()
    fig.suptitle("Figure 8: by bulk velocity (mean and 95 % band over seeds)")
    save(fig, "fig08_velocity.png")

    # Figure 9: steady log-normals by velocity.
    fig, ax = plt.subplots(figsize=(7, 4))
    rmax_all = max(float(steady_flocs(m)[1].max()) for ms in data.values() for m in ms if len(steady_flocs(m)[1]))
    x = np.geomspace(1.0, 1.05 * rmax_all, 300) if rmax_all > LOG_SIZE_AXIS_ABOVE else np.linspace(1.0, 1.05 * rmax_all, 300)
    for k, (u, ms) in enumerate(data.items()):
        pdfs = []
        for m in ms:
            mu, sg = lognormal_fit(steady_flocs(m, 3)[1])
            pdfs.append(lognormal_pdf(x, mu, sg) if math.isfinite(mu) and sg > 0 else np.full_like(x, np.nan))
        b = curve_band(np.array(pdfs))
        if b is not None:
            ax.fill_between(x, b[1], b[2], alpha=0.25, color=COLORS[k])
            ax.plot(x, b[0], color=COLORS[k], label=f"U = {u:g} m/s")
    ax.set_xlabel("R_F/R_p")
    if rmax_all > LOG_SIZE_AXIS_ABOVE:
        ax.set_xscale("log")
    ax.set_ylabel("log-normal pdf, steady PSD (flocs >= 3 primaries)")
    ax.set_title("Figure 9: steady log-normals by velocity (95 % band over seeds)")
    ax.legend()
    save(fig, "fig09_steady_lognormal.png")

    # Figure 10: d_f against velocity (compare's, where valid) and the small-floc exponent.
    fig, ax = plt.subplots(figsize=(6, 4))
    us = list(data.keys())
    d = [est([claims._df(m) for m in ms], "") for ms in data.values()]
    ok = [e.ok for e in d]
    if any(ok):
        ax.errorbar([u for u, o in zip(us, ok) if o], [e.mean for e, o in zip(d, ok) if o],
                    yerr=[2 * e.se for e, o in zip(d, ok) if o], fmt="o", capsize=3, label="d_f (compare), +- 2 se")

    def small_exponent(m):
        n, r = steady_flocs(m, 2)
        return float(np.polyfit(np.log(r), np.log(n), 1)[0]) if len(n) >= 5 and np.ptp(r) > 0 else math.nan
    se_ = [est([small_exponent(m) for m in ms], "") for ms in data.values()]
    ax.errorbar(us, [e.mean for e in se_], yerr=[2 * e.se if e.ok else 0 for e in se_], fmt="s", color="grey", capsize=3,
                label="slope over flocs >= 2 primaries, steady (not compare's d_f)")
    ax.axhspan(1.65, 1.74, color="g", alpha=0.15, label="paper: 1.65-1.74")
    ax.set_xlabel("bulk velocity (m/s)")
    ax.set_ylabel("d_f")
    ax.set_title("Figure 10: fractal dimension against velocity")
    ax.legend(fontsize=7)
    save(fig, "fig10_fractal_velocity.png")

    # Figures 11-13: the DEM curve against each seed's fitted Eq 20, per velocity.
    for k, (u, ms) in enumerate(data.items()):
        fig, ax = plt.subplots(figsize=(6, 4))
        cs = [m.cts for m in ms if m.cts]
        if cs:
            n = min(len(c["time_s"]) for c in cs)
            t = cs[0]["time_s"][:n]
            bd = curve_band(np.array([c["dem_mean_radius_over_Rp"][:n] for c in cs]))
            bf = curve_band(np.array([c["chimmili_fit"][:n] for c in cs]))
            ax.fill_between(t * 1e3, bd[1], bd[2], alpha=0.3, color="tab:blue")
            ax.plot(t * 1e3, bd[0], "o-", ms=3, color="tab:blue", label="DEM (snapshots), mean and band")
            if bf is not None:
                ax.fill_between(t * 1e3, bf[1], bf[2], alpha=0.3, color="tab:red")
                ax.plot(t * 1e3, bf[0], color="tab:red", label="Eq 20 fitted per seed, mean and band")
        ax.set_xlabel("t (ms)")
        ax.set_ylabel("mean R_F/R_p")
        ax.set_title(f"Figure {11 + k}: Chimmili's model at U = {u:g} m/s")
        ax.legend()
        save(fig, f"fig{11 + k}_chimmili_u{int(round(u * 100)):03d}.png")

    # Merges and breaks by mode, cumulative against time, every velocity (equal slopes: balance).
    fig, axes = plt.subplots(1, len(data), figsize=(4.3 * len(data), 3.8), sharey=True)
    for ax, (u, ms) in zip(np.atleast_1d(axes), data.items()):
        grid = np.linspace(0, ms[0].t()[-1], 81)
        for mode, lab, col in ((0, "merges", "tab:blue"), (1, "straining breaks", "tab:orange"),
                               (2, "shearing breaks", "tab:green")):
            counts = []
            for m in ms:
                e = m.events
                if not e:
                    continue
                sel = (e["event"] == 2) & (e["outcome"] == mode) if mode else (e["event"] == 1) & (e["outcome"] == 1)
                counts.append(np.searchsorted(np.sort(e["time_s"][sel]), grid, side="right").astype(float))
            if counts:
                b = curve_band(np.array(counts))
                ax.fill_between(grid * 1e3, b[1], b[2], alpha=0.25, color=col)
                ax.plot(grid * 1e3, b[0], color=col, label=lab)
        ax.set_title(f"U = {u:g} m/s")
        ax.set_xlabel("t (ms)")
        ax.legend(fontsize=7)
    np.atleast_1d(axes)[0].set_ylabel("events since t = 0 (whole domain)")
    fig.suptitle("Merges and breaks by mode (floc_events.csv; mean and 95 % band over seeds)")
    save(fig, "breakage.png")

    # Collision rate against Levich (Eq 16) and beta against Eq 12.
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    lr = [est([levich_ratio(m) for m in ms], "") for ms in data.values()]
    axes[0].errorbar(us, [e.mean for e in lr], yerr=[2 * e.se if e.ok else 0 for e in lr], fmt="o", capsize=3)
    axes[0].axhline(1, color="k", ls=":")
    axes[0].axhspan(0.5, 2, color="g", alpha=0.1)
    axes[0].set_xlabel("bulk velocity (m/s)")
    axes[0].set_ylabel("judged collisions / Eq 16 (early window)")
    for k, (u, ms) in enumerate(data.items()):
        t, m, lo, hi = band_over_members(ms, "collision_efficiency")
        axes[1].fill_between(t * 1e3, lo, hi, alpha=0.25, color=COLORS[k])
        axes[1].plot(t * 1e3, m, color=COLORS[k], label=f"measured, U = {u:g} m/s")
    model = mid[0].scene.get("collision_efficiency_model", math.nan)
    axes[1].axhline(model, color="k", ls="--", label=f"Eq 12: {model:.3g}")
    axes[1].set_xlabel("t (ms)")
    axes[1].set_ylabel("collision efficiency beta (cumulative)")
    axes[1].legend(fontsize=7)
    save(fig, "collisions.png")
    return made


def sensitivity_figure(rows_data: dict[str, dict], outdir: str, prefix: str = "results_"):
    plt = import_pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (rid, data) in enumerate(rows_data.items()):
        us = list(data.keys())
        r = [est([last_quarter_mean(m) for m in ms], "") for ms in data.values()]
        ax.errorbar(np.array(us) + 0.01 * (k - len(rows_data) / 2), [e.mean for e in r],
                    yerr=[2 * e.se if e.ok else 0 for e in r], fmt="o-", capsize=3, label=rid)
    ax.set_xlabel("bulk velocity (m/s)")
    ax.set_ylabel("R_eq/R_p (last-quarter mean), +- 2 se")
    ax.set_title("Sensitivity: the equilibrium size by row")
    ax.legend(fontsize=7)
    fig.tight_layout()
    p = os.path.join(outdir, prefix + "sensitivity.png")
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


# ----------------------------------------------------------------------------- tables


def md_escape(s: str) -> str:
    return s.replace("|", "\\|").replace("\n", " ")


def claims_table(results) -> str:
    out = ["| # | claim (paper) | rule (verdict logic, 2 se over seeds) | we measure (mean +- se over seeds) | verdict | why |",
           "|---|---|---|---|---|---|"]
    for k, (name, (paper, rule, meas, verdict, why)) in enumerate(results, 1):
        out.append(f"| {k} | {md_escape(paper)} | {md_escape(rule)} | {md_escape(meas)} | **{verdict}** | {md_escape(why)} |")
    return "\n".join(out) + "\n"


def sensitivity_table(rows, verdict_by_row, order) -> str:
    ids = [r["id"] for r in rows]
    head = "| claim | " + " | ".join(ids) + " |"
    sep = "|---|" + "---|" * len(ids)
    out = ["| row | status | what it changes | --set |", "|---|---|---|---|"]
    for r in rows:
        state = "run" if r["id"] in verdict_by_row else ("not run yet" if r["status"] == "pending" else "not run")
        out.append(f"| {r['id']} | {state} | {md_escape(r['what'])} | `{md_escape(r['sets']) or '(base)'}` |")
    out += ["", head, sep]
    for name in order:
        cells = []
        for rid in ids:
            if rid in verdict_by_row:
                cells.append(verdict_by_row[rid].get(name, "n/a"))
            else:
                status = next(r["status"] for r in rows if r["id"] == rid)
                cells.append("not run yet" if status == "pending" else "not run")
        out.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def study_table(study: str, rows_data) -> str:
    info = read_key_values(os.path.join(study, "study.txt"), "=")
    cases = ", ".join(os.path.relpath(c, ROOT) for c in info["case"].split(",")) if info.get("case") else "?"
    out = [f"- integrator: {info.get('integrator', '?')}; end time {info.get('end_time_s', '?')} s; case {cases}"]
    if info.get("note"):
        out.append(f"- {info['note']}")
    cpu = {}
    files = [p for p in glob.glob(os.path.join(study, "cpu_times_*.tsv")) if not p.endswith("last_invocation.tsv")]
    for p in files or glob.glob(os.path.join(study, "cpu_times_last_invocation.tsv")):
        with open(p) as f:
            next(f, None)
            for ln in f:
                c = ln.split()
                if len(c) == 2:
                    cpu[c[0]] = cpu.get(c[0], 0) + float(c[1])
    for rid, data in rows_data.items():
        seeds = {u: len(ms) for u, ms in data.items()}
        wall = [json_wall(m.folder) for ms in data.values() for m in ms]
        wall = [w for w in wall if math.isfinite(w)]
        line = f"- {rid}: seeds per velocity {seeds}"
        if wall:
            line += f"; member wall time {min(wall):.0f}-{max(wall):.0f} s (shared machine)"
        if rid in cpu:
            line += f"; CPU {cpu[rid] / 60:.1f} min (members, compare, sweep)"
        out.append(line)
    if cpu:
        out.append(f"- total CPU of the study: {sum(cpu.values()) / 60:.1f} min")
    return "\n".join(out) + "\n"


def json_wall(folder: str) -> float:
    try:
        import json
        with open(os.path.join(folder, "manifest.json")) as f:
            j = json.load(f)
        for k in ("wall_time_s", "wall_s"):
            if k in j:
                return float(j[k])
    except Exception:
        pass
    return math.nan


def update_doc(doc: str, blocks: dict[str, str]):
    with open(doc) as f:
        text = f.read()
    for name, body in blocks.items():
        pat = re.compile(rf"(<!-- BEGIN {name} -->\n).*?(<!-- END {name} -->)", re.S)
        if not pat.search(text):
            raise SystemExit(f"make_results: {doc} has no <!-- BEGIN {name} --> ... <!-- END {name} --> block")
        text = pat.sub(lambda mt: mt.group(1) + body + mt.group(2), text)
    with open(doc, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", required=True, help="the output folder of run_study.sh")
    ap.add_argument("--figures", default=None, help="figure folder (default STUDY/figures)")
    ap.add_argument("--tables", default=None, help="table folder (default STUDY/tables)")
    ap.add_argument("--update-doc", default=None, help="docs/results.md: replace its marked blocks with the tables")
    ap.add_argument("--prefix", default="results_", help="file-name prefix of the figures and tables (default results_)")
    ap.add_argument("--scene", default="reduced scene", help="the scene's name in the figure titles")
    ap.add_argument("--block-prefix", default="",
                    help="prefix of the marked blocks of --update-doc (paper_: paper_claims, paper_study)")
    a = ap.parse_args()
    figdir = a.figures or os.path.join(a.study, "figures")
    tabdir = a.tables or os.path.join(a.study, "tables")
    os.makedirs(figdir, exist_ok=True)
    os.makedirs(tabdir, exist_ok=True)

    rows = read_rows_table()
    rows_data = {}
    assembled = False  # a study of runs of another scene (assemble_study.py): only its rows are shown
    for r in rows:
        d = os.path.join(a.study, "ensembles", r["id"])
        # a row assembled from runs of another scene says what it set (assemble_study.py)
        if os.path.exists(os.path.join(d, "row.txt")):
            kv = read_key_values(os.path.join(d, "row.txt"), "=")
            r["sets"] = "" if kv.get("sets", "-") == "-" else kv.get("sets", r["sets"])
            r["what"] = kv.get("what") or (re.sub(r"\s*\([^)]*\)$", "", r["what"]) +
                                           " (this scene's value in the --set column)")
            assembled = True
        if os.path.exists(os.path.join(d, "members.tsv")):
            data = load_ensemble(d)
            if data:
                rows_data[r["id"]] = data
    if "base" not in rows_data:
        raise SystemExit(f"make_results: no completed base ensemble in {a.study}/ensembles/base")

    # The base restricted to what the sensitivity rows ran (their velocities, their seed count,
    # the first members): the same statistical power, so a verdict that changes between this
    # column and a row is the row's choice, not fewer seeds.
    others = [d for rid, d in rows_data.items() if rid != "base"]
    if others:
        us = sorted({u for d in others for u in d})
        n = min(len(ms) for d in others for ms in d.values())
        base = rows_data["base"]
        matched = {u: base[u][:n] for u in us if u in base}
        if matched and (len(matched) < len(base) or n < min(len(ms) for ms in base.values())):
            rows_data = {"base": base, "base_matched": matched, **{k: v for k, v in rows_data.items() if k != "base"}}
            rows.insert(1, {"id": "base_matched", "status": "derived", "sets": "",
                            "what": f"the base's first {n} seeds at {', '.join(f'{u:g}' for u in us)} m/s "
                                    "(the sensitivity rows' seeds and velocities)"})
    verdict_by_row, numbers, base_results = {}, [], None
    for rid, data in rows_data.items():
        c = Claims(data)
        res = c.all()
        verdict_by_row[rid] = {name: r[3] for name, r in res}
        numbers += [(rid,) + n for n in c.numbers]
        if rid == "base":
            base_results, base_claims = res, c

    made = figures(rows_data["base"], figdir, base_claims, a.prefix, a.scene)
    blocks = {"claims": claims_table(base_results)}
    if len(rows_data) > 1:  # a study of the base alone has no sensitivity to show
        made.append(sensitivity_figure(rows_data, figdir, a.prefix))
        shown = [r for r in rows if r["id"] in verdict_by_row] if assembled else rows
        blocks["sensitivity"] = sensitivity_table(shown, verdict_by_row, Claims.ORDER)
    blocks["study"] = study_table(a.study, rows_data)
    for name, body in blocks.items():
        with open(os.path.join(tabdir, f"{a.prefix}{name}.md"), "w") as f:
            f.write(body)
    with open(os.path.join(tabdir, f"{a.prefix}numbers.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["row", "claim", "quantity", "mean", "se", "seeds"])
        for n in numbers:
            w.writerow([n[0], n[1], n[2], f"{n[3]:.6g}", f"{n[4]:.3g}", n[5]])
    if a.update_doc:
        update_doc(a.update_doc, {a.block_prefix + k: v for k, v in blocks.items()})
    for name, (_, _, _, verdict, _) in base_results:
        print(f"{name}: {verdict}")
    print(f"make_results: {len(made)} figures in {figdir}, tables in {tabdir}")


if __name__ == "__main__":
    main()
