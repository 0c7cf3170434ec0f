"""Verdict logic of docs/results.md's claims table (no plotting, numpy only).

A claim is judged on estimates over seeds: each estimate is the mean of one number over the
members (seeds) of one parameter group, with its standard error s / sqrt(n). Every verdict is one
of HOLDS, DOES_NOT_HOLD, NOT_DETERMINED, with a reason in words. The margin is K_SE = 2 standard
errors (of a difference: the two errors added in quadrature):

- ordered(estimates, direction): a monotone trend over the groups in their order (increasing
  velocity). Holds if every consecutive difference has the claimed sign beyond K_SE standard
  errors; does not hold if some consecutive difference has the opposite sign beyond K_SE; else
  not determined (some bands overlap, or two means are equal to EQUAL_RELATIVE).
- sign(est, +1 or -1): the mean has the claimed sign beyond K_SE.
- at_least / at_most(est, threshold): the mean is beyond the threshold by K_SE; does not hold when
  it is on the other side by K_SE.
- within(est, lo, hi): the interval mean +- K_SE se lies inside [lo, hi]; does not hold when it
  lies entirely outside; else not determined.
- equals(est, value, resolution): |mean - value| <= K_SE se with K_SE se <= resolution; does not
  hold when |mean - value| > K_SE se; not determined when the error is too large to tell.
- fraction(count, total, needed): a share of members (e.g. at equilibrium).
- combine(verdicts): holds if all hold; does not hold if any does not; else not determined.

A group with fewer than 2 seeds carrying a value has no standard error: not determined.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

HOLDS = "holds"
DOES_NOT_HOLD = "does not hold"
NOT_DETERMINED = "not determined"
VERDICTS = (HOLDS, DOES_NOT_HOLD, NOT_DETERMINED)
K_SE = 2.0
# Means closer than this (relative) are equal, whatever their standard errors: a quantised
# measure (e.g. a percentile sitting on the dimer's sqrt(2) in every seed) has se ~ 1e-12 and
# would otherwise "differ" by rounding.
EQUAL_RELATIVE = 1e-9

# Student's t quantile at 0.975 for 1..30 degrees of freedom (the 95 % bands of the figures).
_T975 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
         2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
         2.052, 2.048, 2.045, 2.042]


def t975(dof: int) -> float:
    if dof < 1:
        return math.nan
    if dof <= len(_T975):
        return _T975[dof - 1]
    return 1.959964 + 2.37 / dof  # within 0.002 of the exact quantile beyond 30


@dataclass
class Estimate:
    """Mean over seeds of one number, its standard error and the number of seeds with a value."""
    mean: float
    se: float
    n: int
    label: str = ""

    @property
    def ok(self) -> bool:
        return self.n >= 2 and math.isfinite(self.mean) and math.isfinite(self.se)

    def band95(self) -> tuple[float, float]:
        h = t975(self.n - 1) * self.se if self.n >= 2 else math.nan
        return self.mean - h, self.mean + h

    def text(self, digits: int = 3) -> str:
        if self.n == 0 or not math.isfinite(self.mean):
            return "n/a"
        if self.n < 2 or not math.isfinite(self.se):
            return f"{self.mean:.{digits}g} (1 seed)"
        return f"{self.mean:.{digits}g} +- {self.se:.2g}"


def estimate(values: Iterable[float], label: str = "") -> Estimate:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    n = len(v)
    if n == 0:
        return Estimate(math.nan, math.nan, 0, label)
    m = sum(v) / n
    if n < 2:
        return Estimate(m, math.nan, 1, label)
    s2 = sum((x - m) ** 2 for x in v) / (n - 1)
    return Estimate(m, math.sqrt(s2 / n), n, label)


def _missing(ests: Sequence[Estimate]) -> str | None:
    bad = [e.label or "?" for e in ests if not e.ok]
    if bad:
        return "fewer than 2 seeds with a value at " + ", ".join(bad)
    return None


def ordered(ests: Sequence[Estimate], direction: int, what: str = "value") -> tuple[str, str]:
    """direction = -1: claimed decreasing along ests; +1: increasing."""
    miss = _missing(ests)
    if miss:
        return NOT_DETERMINED, miss
    word = "decreases" if direction < 0 else "increases"
    open_pairs = []
    for a, b in zip(ests[:-1], ests[1:]):
        d = direction * (b.mean - a.mean)
        s = math.hypot(a.se, b.se)
        if abs(d) <= EQUAL_RELATIVE * max(abs(a.mean), abs(b.mean)):
            open_pairs.append(f"{a.label} -> {b.label} (equal: {a.mean:.6g})")
            continue
        if d < -K_SE * s:
            return DOES_NOT_HOLD, (f"{what} goes the other way from {a.label} to {b.label}: "
                                   f"{a.mean:.4g} -> {b.mean:.4g}, {abs(d) / s:.1f} se")
        if d <= K_SE * s:
            open_pairs.append(f"{a.label} -> {b.label} ({a.mean:.4g} -> {b.mean:.4g}, {d / s:+.1f} se)")
    if open_pairs:
        return NOT_DETERMINED, f"{what}: within {K_SE:g} se between " + "; ".join(open_pairs)
    return HOLDS, f"{what} {word} at every step beyond {K_SE:g} se"


def sign(est: Estimate, wanted: int, what: str = "value") -> tuple[str, str]:
    if not est.ok:
        return NOT_DETERMINED, _missing([est])
    z = wanted * est.mean / est.se if est.se > 0 else wanted * math.copysign(math.inf, est.mean)
    word = "positive" if wanted > 0 else "negative"
    if z > K_SE:
        return HOLDS, f"{what} {word} ({est.text()}, {abs(z):.1f} se)"
    if z < -K_SE:
        return DOES_NOT_HOLD, f"{what} not {word} ({est.text()})"
    return NOT_DETERMINED, f"{what} within {K_SE:g} se of 0 ({est.text()})"


def at_least(est: Estimate, threshold: float, what: str = "value") -> tuple[str, str]:
    if not est.ok:
        return NOT_DETERMINED, _missing([est])
    if est.mean - K_SE * est.se >= threshold:
        return HOLDS, f"{what} {est.text()} >= {threshold:g}"
    if est.mean + K_SE * est.se < threshold:
        return DOES_NOT_HOLD, f"{what} {est.text()} < {threshold:g}"
    return NOT_DETERMINED, f"{what} {est.text()} within {K_SE:g} se of {threshold:g}"


def at_most(est: Estimate, threshold: float, what: str = "value") -> tuple[str, str]:
    neg = Estimate(-est.mean, est.se, est.n, est.label)
    v, _ = at_least(neg, -threshold, what)
    if v == HOLDS:
        return HOLDS, f"{what} {est.text()} <= {threshold:g}"
    if v == DOES_NOT_HOLD:
        return DOES_NOT_HOLD, f"{what} {est.text()} > {threshold:g}"
    if not est.ok:
        return NOT_DETERMINED, _missing([est])
    return NOT_DETERMINED, f"{what} {est.text()} within {K_SE:g} se of {threshold:g}"


def within(est: Estimate, lo: float, hi: float, what: str = "value") -> tuple[str, str]:
    if not est.ok:
        return NOT_DETERMINED, _missing([est])
    a, b = est.mean - K_SE * est.se, est.mean + K_SE * est.se
    if lo <= a and b <= hi:
        return HOLDS, f"{what} {est.text()} inside [{lo:g}, {hi:g}]"
    if b < lo or a > hi:
        return DOES_NOT_HOLD, f"{what} {est.text()} outside [{lo:g}, {hi:g}]"
    return NOT_DETERMINED, f"{what} {est.text()}: its {K_SE:g}-se interval straddles [{lo:g}, {hi:g}]"


def equals(est: Estimate, value: float, resolution: float, what: str = "value") -> tuple[str, str]:
    if not est.ok:
        return NOT_DETERMINED, _missing([est])
    d = abs(est.mean - value)
    if d > K_SE * est.se:
        return DOES_NOT_HOLD, f"{what} {est.text()} differs from {value:g} by {d / est.se:.1f} se"
    if K_SE * est.se > resolution:
        return NOT_DETERMINED, f"{what} {est.text()}: {K_SE:g} se exceeds the resolution {resolution:g}"
    return HOLDS, f"{what} {est.text()} agrees with {value:g}"


def fraction(count: int, total: int, needed: float, what: str = "members") -> tuple[str, str]:
    if total == 0:
        return NOT_DETERMINED, f"no {what}"
    share = count / total
    if share >= needed:
        return HOLDS, f"{count} of {total} {what}"
    if share < 0.5 * needed:
        return DOES_NOT_HOLD, f"only {count} of {total} {what}"
    return NOT_DETERMINED, f"{count} of {total} {what} (need {needed:.0%})"


def combine(parts: Sequence[tuple[str, str]]) -> tuple[str, str]:
    verdicts = [p[0] for p in parts]
    why = "; ".join(p[1] for p in parts if p[1])
    if all(v == HOLDS for v in verdicts):
        return HOLDS, why
    if any(v == DOES_NOT_HOLD for v in verdicts):
        return DOES_NOT_HOLD, "; ".join(p[1] for p in parts if p[0] == DOES_NOT_HOLD)
    return NOT_DETERMINED, "; ".join(p[1] for p in parts if p[0] == NOT_DETERMINED)
