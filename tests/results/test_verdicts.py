"""Unit tests of the verdict logic of docs/results.md (scripts/results/verdicts.py and the
claim rules of make_results.py) on synthetic inputs whose verdict is known."""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts", "results"))
import numpy as np  # noqa: E402
import verdicts as V  # noqa: E402
import make_results as M  # noqa: E402


def est(mean, se, n=4, label=""):
    return V.Estimate(mean, se, n, label)


class EstimateTest(unittest.TestCase):
    def test_mean_and_standard_error_by_hand(self):
        e = V.estimate([1.0, 2.0, 3.0, 4.0])
        self.assertEqual(e.n, 4)
        self.assertAlmostEqual(e.mean, 2.5)
        # s^2 = (2.25 + 0.25 + 0.25 + 2.25) / 3 = 5/3; se = sqrt(5/12)
        self.assertAlmostEqual(e.se, math.sqrt(5.0 / 12.0))

    def test_nan_values_are_left_out(self):
        e = V.estimate([1.0, math.nan, 3.0])
        self.assertEqual(e.n, 2)
        self.assertAlmostEqual(e.mean, 2.0)

    def test_one_seed_has_no_error(self):
        self.assertFalse(V.estimate([1.0]).ok)

    def test_band_uses_student_t(self):
        lo, hi = est(0.0, 1.0, n=4).band95()
        self.assertAlmostEqual(hi, 3.182)
        self.assertAlmostEqual(V.t975(1), 12.706)


class OrderedTest(unittest.TestCase):
    def test_decreasing_beyond_two_se_holds(self):
        e = [est(1.30, 0.01, label="a"), est(1.25, 0.01, label="b"), est(1.20, 0.01, label="c")]
        self.assertEqual(V.ordered(e, -1)[0], V.HOLDS)

    def test_overlapping_bands_are_not_determined(self):
        # 0.02 apart with se 0.01 each: 1.4 se of the difference, inside 2
        e = [est(1.30, 0.01, label="a"), est(1.28, 0.01, label="b"), est(1.20, 0.01, label="c")]
        v, why = V.ordered(e, -1)
        self.assertEqual(v, V.NOT_DETERMINED)
        self.assertIn("a -> b", why)

    def test_significant_reversal_does_not_hold(self):
        e = [est(1.20, 0.01, label="a"), est(1.25, 0.01, label="b"), est(1.30, 0.01, label="c")]
        self.assertEqual(V.ordered(e, -1)[0], V.DOES_NOT_HOLD)
        self.assertEqual(V.ordered(e, +1)[0], V.HOLDS)

    def test_reversal_wins_over_an_open_pair(self):
        e = [est(1.30, 0.01, label="a"), est(1.29, 0.01, label="b"), est(1.40, 0.01, label="c")]
        self.assertEqual(V.ordered(e, -1)[0], V.DOES_NOT_HOLD)

    def test_the_margin_is_two_standard_errors_of_the_difference(self):
        s = 0.01
        just_in = 2.0 * math.hypot(s, s) * 1.001
        just_out = 2.0 * math.hypot(s, s) * 0.999
        self.assertEqual(V.ordered([est(1 + just_in, s), est(1.0, s)], -1)[0], V.HOLDS)
        self.assertEqual(V.ordered([est(1 + just_out, s), est(1.0, s)], -1)[0], V.NOT_DETERMINED)

    def test_equal_quantised_means_are_not_a_trend(self):
        # the same value in every seed: se at rounding level, the difference too
        r2 = math.sqrt(2.0)
        e = [est(r2, 1e-12, label="a"), est(r2 * (1 - 1e-13), 1e-12, label="b")]
        self.assertEqual(V.ordered(e, -1)[0], V.NOT_DETERMINED)

    def test_missing_group_is_not_determined(self):
        e = [est(1.3, 0.01, label="a"), V.estimate([1.2], "b"), est(1.1, 0.01, label="c")]
        v, why = V.ordered(e, -1)
        self.assertEqual(v, V.NOT_DETERMINED)
        self.assertIn("b", why)


class ScalarRulesTest(unittest.TestCase):
    def test_sign(self):
        self.assertEqual(V.sign(est(0.05, 0.01), +1)[0], V.HOLDS)
        self.assertEqual(V.sign(est(-0.05, 0.01), +1)[0], V.DOES_NOT_HOLD)
        self.assertEqual(V.sign(est(0.01, 0.01), +1)[0], V.NOT_DETERMINED)

    def test_thresholds(self):
        self.assertEqual(V.at_least(est(0.97, 0.005), 0.95)[0], V.HOLDS)
        self.assertEqual(V.at_least(est(0.90, 0.01), 0.95)[0], V.DOES_NOT_HOLD)
        self.assertEqual(V.at_least(est(0.95, 0.01), 0.95)[0], V.NOT_DETERMINED)
        self.assertEqual(V.at_most(est(0.10, 0.01), 0.2)[0], V.HOLDS)
        self.assertEqual(V.at_most(est(0.30, 0.01), 0.2)[0], V.DOES_NOT_HOLD)

    def test_within(self):
        self.assertEqual(V.within(est(1.70, 0.01), 1.65, 1.74)[0], V.HOLDS)
        self.assertEqual(V.within(est(2.00, 0.01), 1.65, 1.74)[0], V.DOES_NOT_HOLD)
        self.assertEqual(V.within(est(1.73, 0.01), 1.65, 1.74)[0], V.NOT_DETERMINED)

    def test_equals_needs_resolution(self):
        self.assertEqual(V.equals(est(1.70, 0.01), 1.696, 0.05)[0], V.HOLDS)
        self.assertEqual(V.equals(est(1.50, 0.01), 1.696, 0.05)[0], V.DOES_NOT_HOLD)
        self.assertEqual(V.equals(est(1.70, 0.10), 1.696, 0.05)[0], V.NOT_DETERMINED)

    def test_fraction(self):
        self.assertEqual(V.fraction(3, 4, 0.75)[0], V.HOLDS)
        self.assertEqual(V.fraction(2, 4, 0.75)[0], V.NOT_DETERMINED)
        self.assertEqual(V.fraction(1, 4, 0.75)[0], V.DOES_NOT_HOLD)

    def test_combine(self):
        h, n, d = (V.HOLDS, "h"), (V.NOT_DETERMINED, "n"), (V.DOES_NOT_HOLD, "d")
        self.assertEqual(V.combine([h, h])[0], V.HOLDS)
        self.assertEqual(V.combine([h, n])[0], V.NOT_DETERMINED)
        self.assertEqual(V.combine([h, n, d]), (V.DOES_NOT_HOLD, "d"))


class FakeMember:
    """A member with a synthetic time series: R_F/R_p relaxes to r_eq with rate k."""

    def __init__(self, u, r_eq, k=3e4, noise=0.0, seed=0, onset=None, steady=True):
        rng = np.random.default_rng(seed)
        t = np.linspace(0, 4e-4, 161)
        r = r_eq - (r_eq - 1) * np.exp(-k * t) + noise * rng.standard_normal(len(t))
        # merges at a steady rate; breaks catch up with them as the size relaxes (balanced late)
        merges = 1e7 * t
        self.ts = {"time_s": t, "mean_floc_radius_over_Rp": r, "mean_primaries_per_floc": r ** 2,
                   "collision_successes": merges,
                   "breakages": 1e7 * (t - (1 - np.exp(-k * t)) / k) if steady else 0 * t}
        self.velocity = u
        self.summary = {"equilibrium_time_reached_s": onset if onset is not None else math.nan,
                        "equilibrium_reached": 1 if onset is not None else 0}
        self.scene = {}
        self.psd = []
        self.cts = {}

    def t(self):
        return self.ts["time_s"]

    def col(self, name):
        return self.ts[name]


def ensemble(r_eq_by_u, noise, seeds=4, **kw):
    return {u: [FakeMember(u, r, noise=noise, seed=100 * i + s, **kw) for s in range(seeds)]
            for i, (u, r) in enumerate(r_eq_by_u.items())}


class ClaimRulesTest(unittest.TestCase):
    def test_req_decreasing_beyond_two_se_holds(self):
        data = ensemble({0.5: 1.25, 0.75: 1.20, 1.0: 1.15}, noise=0.002)
        self.assertEqual(M.Claims(data).req_smaller()[3], V.HOLDS)

    def test_req_overlapping_is_not_determined(self):
        # seed-to-seed scatter of 0.05 against steps of 0.005: the bands overlap
        data = {u: [FakeMember(u, r + 0.05 * z) for z in (-1.0, 0.3, 1.0, -0.3)]
                for u, r in {0.5: 1.21, 0.75: 1.205, 1.0: 1.20}.items()}
        self.assertEqual(M.Claims(data).req_smaller()[3], V.NOT_DETERMINED)

    def test_req_increasing_does_not_hold(self):
        data = ensemble({0.5: 1.15, 0.75: 1.20, 1.0: 1.25}, noise=0.002)
        self.assertEqual(M.Claims(data).req_smaller()[3], V.DOES_NOT_HOLD)

    def test_req_without_a_steady_state_is_not_determined(self):
        # the same ordering as test_req_increasing_does_not_hold, but nothing breaks: the
        # last quarter is growth, not an equilibrium of merges and breaks
        data = ensemble({0.5: 1.15, 0.75: 1.20, 1.0: 1.25}, noise=0.002, steady=False)
        c = M.Claims(data)
        for claim in (c.req_smaller, c.psd_narrower):
            verdict, why = claim()[3], claim()[4]
            self.assertEqual(verdict, V.NOT_DETERMINED)
            self.assertIn("no steady state", why)
        # the rule's verdict is still given beside it
        self.assertIn("does not hold", c.req_smaller()[4])

    def test_seeds_at_equilibrium_make_a_steady_state(self):
        data = ensemble({0.5: 1.25, 0.75: 1.20, 1.0: 1.15}, noise=0.002, steady=False, onset=2e-4)
        self.assertEqual(M.Claims(data).req_smaller()[3], V.HOLDS)

    def test_onset_sooner_with_velocity(self):
        data = {u: [FakeMember(u, 1.2, onset=t0 * (1 + 0.02 * s)) for s in range(4)]
                for u, t0 in {0.5: 3e-4, 0.75: 2e-4, 1.0: 1e-4}.items()}
        self.assertEqual(M.Claims(data).equilibrium_sooner()[3], V.HOLDS)

    def test_growth_slows_on_a_relaxing_curve(self):
        data = ensemble({0.5: 1.2, 0.75: 1.2, 1.0: 1.2}, noise=0.0005, onset=2e-4)
        for ms in data.values():  # no breakage column in the fake: give merges and breaks
            for m in ms:
                t = m.t()
                m.ts["collision_successes"] = 1e7 * t
                m.ts["breakages"] = 1e7 * t * (t / t[-1])
        self.assertEqual(M.Claims(data).growth_slows()[3], V.HOLDS)

    def test_log_slope_of_an_exponential(self):
        t = np.linspace(0, 1e-4, 50)
        k, r2 = M.log_slope(t, np.exp(2e3 * t), 0, 1e-4)
        self.assertAlmostEqual(k, 2e3, delta=1e-6 * 2e3)
        self.assertAlmostEqual(r2, 1.0, places=12)


if __name__ == "__main__":
    unittest.main()
