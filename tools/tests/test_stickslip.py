# SPDX-License-Identifier: GPL-3.0-or-later
"""tools.analysis.stickslip on synthetic signals with known answers: a sawtooth mu (slips,
drops, stick slope), velocities from known distributions (modes, dVs), couple strengths with a
known CCDF (exponential, power law), G from a set slope, dVs and H. Tolerances are stated with
each check; they are a few times the worst error seen over 30 random seeds.
"""
import math
import pathlib
import sys
import unittest

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from tools.analysis import stickslip as ss  # noqa: E402


def sawtooth(drops, slope=0.4, dt=1e-3, period=300, fall=2, mu0=0.3, noise=0.0, seed=1):
    """mu rising at `slope` (1/s), falling by drops[k] over `fall` samples every `period`."""
    rng = np.random.default_rng(seed)
    n = 100 + period * len(drops) + 100
    mu = np.empty(n)
    mu[0] = mu0
    starts, k, i = [100 + period * j for j in range(len(drops))], 0, 1
    while i < n:
        if k < len(starts) and i == starts[k] + 1:
            s = starts[k]
            for j in range(1, fall + 1):
                mu[s + j] = mu[s] - drops[k] * j / fall
            i, k = s + fall + 1, k + 1
            continue
        mu[i] = mu[i - 1] + slope * dt
        i += 1
    return np.arange(n) * dt, mu + rng.normal(0, noise, n), [(s, s + fall) for s in starts]


class Slips(unittest.TestCase):
    DROPS = [0.05, 0.12, 0.08, 0.02, 0.10]

    def test_clean_sawtooth(self):
        t, mu, where = sawtooth(self.DROPS)
        slips = ss.detect_slips(mu, min_drop=0.01)
        self.assertEqual([(s.start, s.end) for s in slips], where)
        for s, d in zip(slips, self.DROPS):
            self.assertAlmostEqual(s.drop, d, delta=1e-12)
        sticks = ss.stick_phases(t.size, slips)
        self.assertEqual(len(sticks), len(self.DROPS) + 1)
        self.assertEqual([st.bounded for st in sticks], [False] + [True] * 4 + [False])
        self.assertEqual((sticks[1].start, sticks[1].end), (where[0][1] + 1, where[1][0] - 1))
        slope, fits = ss.stick_slope(t, mu, sticks)
        self.assertAlmostEqual(slope, 0.4, delta=1e-9)   # 1/s, exact line
        self.assertEqual(len(fits), 4)                   # the bounded sticks only

    def test_threshold(self):
        t, mu, where = sawtooth(self.DROPS)
        # 0.03 drops the 0.02 slip; its stretch joins the sticks around it.
        slips = ss.detect_slips(mu, min_drop=0.03)
        np.testing.assert_allclose([s.drop for s in slips], [0.05, 0.12, 0.08, 0.10], atol=1e-12)
        self.assertNotIn(where[3], [(s.start, s.end) for s in slips])
        sticks = ss.stick_phases(t.size, slips)
        self.assertEqual((sticks[3].start, sticks[3].end), (where[2][1] + 1, where[4][0] - 1))

    def test_noisy_sawtooth(self):
        # mu noise 1e-4 (rise per sample 4e-4): noise downticks must not count as slips at a
        # 0.005 threshold; drops within 1e-3 (7 sigma of a two-sample difference), the stick
        # slope within 0.5 %.
        t, mu, where = sawtooth(self.DROPS, noise=1e-4, seed=3)
        slips = ss.detect_slips(mu, min_drop=0.005)
        self.assertEqual([(s.start, s.end) for s in slips], where)
        for s, d in zip(slips, self.DROPS):
            self.assertAlmostEqual(s.drop, d, delta=1e-3)
        slope, _ = ss.stick_slope(t, mu, ss.stick_phases(t.size, slips))
        self.assertAlmostEqual(slope / 0.4, 1.0, delta=5e-3)

    def test_merge_gap(self):
        # A fall of 0.04 interrupted by a one-sample rebound of 0.001: two slips of about 0.02
        # without merging (threshold 0.015), one of 0.039 with merge_gap = 1.
        mu = np.array([0.30, 0.31, 0.29, 0.27, 0.271, 0.25, 0.23, 0.24, 0.25])
        self.assertEqual(len(ss.detect_slips(mu, 0.015)), 2)
        merged = ss.detect_slips(mu, 0.015, merge_gap=1)
        self.assertEqual(len(merged), 1)
        self.assertEqual((merged[0].start, merged[0].end), (1, 6))
        self.assertAlmostEqual(merged[0].drop, 0.08, delta=1e-12)

    def test_no_slip(self):
        t = np.arange(50) * 1e-3
        mu = 0.2 + 0.3 * t
        self.assertEqual(ss.detect_slips(mu, 0.005), [])
        sticks = ss.stick_phases(t.size, [])
        self.assertEqual([(s.start, s.end, s.bounded) for s in sticks], [(0, 49, False)])
        self.assertAlmostEqual(ss.stick_slope(t, mu, sticks)[0], 0.3, delta=1e-9)
        self.assertTrue(math.isnan(ss.stick_slope(t[:1], mu[:1], ss.stick_phases(1, [], 1))[0]))


class Modes(unittest.TestCase):
    def test_gaussian_peak_with_heavy_tails(self):
        # 85 % of the values N(2.6e-4, 2e-5), 15 % Laplace tails of scale 3e-3 (slip motion):
        # the mode within 0.1 sigma (worst seen 0.04 sigma); the mean is 20 sigma off here.
        rng = np.random.default_rng(5)
        n = 143 * 1000
        v = np.concatenate([rng.normal(2.6e-4, 2e-5, int(0.85 * n)),
                            2.6e-4 + np.abs(rng.laplace(0, 3e-3, n - int(0.85 * n)))])
        self.assertAlmostEqual(ss.mode(v), 2.6e-4, delta=0.1 * 2e-5)
        self.assertGreater(abs(v.mean() - 2.6e-4), 10 * 2e-5)

    def test_skewed(self):
        # Gamma(k = 3, theta): mode 2 theta, median 2.67 theta, mean 3 theta. Within 0.15 theta
        # (worst seen over 30 seeds 0.08 theta with this bandwidth).
        theta = 1e-5
        v = np.random.default_rng(11).gamma(3.0, theta, 200_000)
        self.assertAlmostEqual(ss.mode(v), 2 * theta, delta=0.15 * theta)
        self.assertGreater(abs(np.median(v) - 2 * theta), 0.5 * theta)

    def test_dvs_of_two_plates(self):
        # Upper N(2.6e-4, 5e-6), lower N(2.4e-4, 5e-6), 20 x 2000 values each with slip tails:
        # dVs = 2e-5 within 5 %.
        rng = np.random.default_rng(2)
        up = rng.normal(2.6e-4, 5e-6, (2000, 20))
        lo = rng.normal(2.4e-4, 5e-6, (2000, 20))
        up[::100] += rng.exponential(5e-3, (20, 20))
        lo[::100] -= rng.exponential(5e-3, (20, 20))
        dvs = ss.mode(up) - ss.mode(lo)
        self.assertAlmostEqual(dvs / 2e-5, 1.0, delta=0.05)

    def test_degenerate(self):
        self.assertTrue(math.isnan(ss.mode([1.0, 2.0])))
        self.assertEqual(ss.mode(np.full(100, 3.0)), 3.0)


class CoupleStrength(unittest.TestCase):
    @staticmethod
    def ks(x, p, ccdf_true):
        """Largest gap between the empirical CCDF (at and just after each point) and the truth."""
        q = ccdf_true(x)
        n = x.size
        return max(np.max(np.abs(p - q)), np.max(np.abs(p - 1 / n - q)))

    def test_small_exact(self):
        x, p = ss.ccdf([3.0, 1.0, 4.0, 2.0, 0.5], vmin=1.0)
        np.testing.assert_array_equal(x, [1, 2, 3, 4])
        np.testing.assert_array_equal(p, [1, 0.75, 0.5, 0.25])
        np.testing.assert_array_equal(ss.couple_strength([[3.0, 1.0]], [[1.0, -1.0]]), [[1.0, 1.0]])

    def test_exponential(self):
        # Vc = 1e-3 + Exp(4e-3) on 40 % of the samples, stick noise (|Vc| < 1e-4) on the rest,
        # built as Vu = V/2 + c, Vl = V/2 - c. The CCDF of Vc >= 1e-3 is exp(-(x - 1e-3)/4e-3):
        # Kolmogorov-Smirnov distance below 1.63 / sqrt(n) (the 1 % critical value).
        rng = np.random.default_rng(8)
        shape = (3000, 30)
        c = rng.normal(1e-5, 2e-5, shape)
        slip = rng.random(shape) < 0.4
        c[slip] = 1e-3 + rng.exponential(4e-3, slip.sum())
        vu, vl = 2.5e-4 + c, 2.5e-4 - c
        x, p = ss.ccdf(ss.couple_strength(vu, vl), vmin=1e-3)
        self.assertEqual(x.size, slip.sum())
        self.assertLess(self.ks(x, p, lambda x: np.exp(-(x - 1e-3) / 4e-3)), 1.63 / math.sqrt(x.size))
        self.assertAlmostEqual(x.max(), c.max(), delta=1e-15)

    def test_power_law(self):
        # Pareto above 1e-3 with exponent 1.5: CCDF (x / 1e-3)^-1.5; same KS bound. A CCDF
        # normalised by all samples (not only those >= 1e-3) would fail it; P(X > x) in place
        # of P(X >= x) fails test_small_exact.
        rng = np.random.default_rng(9)
        vc = 1e-3 * (1 + rng.pareto(1.5, 50_000))
        x, p = ss.ccdf(np.concatenate([vc, rng.uniform(0, 9e-4, 20_000)]), vmin=1e-3)
        self.assertEqual(x.size, vc.size)
        self.assertLess(self.ks(x, p, lambda x: (x / 1e-3) ** -1.5), 1.63 / math.sqrt(x.size))

    def test_slip_couple_and_fit(self):
        # Per-step means 0, 2, 4, 0: a slip over samples 0..2 averages (0+2)/2 and (2+4)/2 = 2.
        slips = [ss.Slip(0, 2, 0.1), ss.Slip(1, 3, 0.2)]
        np.testing.assert_allclose(ss.slip_couple([0.0, 2.0, 4.0, 0.0], slips), [2.0, 2.5])
        slope, icpt, r = ss.linear_fit([1.0, 2.0, 3.0], [2.5, 4.5, 6.5])
        self.assertAlmostEqual(slope, 2.0, delta=1e-12)
        self.assertAlmostEqual(icpt, 0.5, delta=1e-12)
        self.assertAlmostEqual(r, 1.0, delta=1e-12)
        self.assertIsNone(ss.linear_fit([1.0], [1.0]))


class ShearModulus(unittest.TestCase):
    def test_g(self):
        # P = 28 kPa, dmu/dt = 0.05 /s, dVs = 1e-5 m/s, H = 11.7 mm: stress rate 1400 Pa/s,
        # strain rate 8.547e-4 /s, G = 1.638 MPa (Eqs. 4-6), to rounding.
        self.assertAlmostEqual(ss.stress_rate(28e3, 0.05), 1400.0, delta=1e-9)
        self.assertAlmostEqual(ss.strain_rate(1e-5, 11.7e-3), 1e-5 / 11.7e-3, delta=1e-18)
        self.assertAlmostEqual(ss.shear_modulus(28e3, 0.05, 1e-5, 11.7e-3), 1.638e6, delta=1e-3)
        self.assertTrue(math.isnan(ss.shear_modulus(28e3, 0.05, 0.0, 11.7e-3)))

    def test_g_from_constructed_signals(self):
        # The whole chain: sawtooth slope 0.05 /s, stick modes 2.55e-4 and 2.45e-4 m/s
        # (dVs = 1e-5, spread 2e-6), H = 11.7 mm, P = 28 kPa: G = 1.638 MPa within 5 %.
        t, mu, _ = sawtooth([0.02, 0.03, 0.025], slope=0.05, noise=2e-5, seed=4)
        slips = ss.detect_slips(mu, 0.005)
        slope, _ = ss.stick_slope(t, mu, ss.stick_phases(t.size, slips))
        rng = np.random.default_rng(6)
        up = rng.normal(2.55e-4, 2e-6, (t.size, 20))
        lo = rng.normal(2.45e-4, 2e-6, (t.size, 20))
        G = ss.shear_modulus(28e3, slope, ss.mode(up) - ss.mode(lo), 11.7e-3)
        self.assertAlmostEqual(G / 1.638e6, 1.0, delta=0.05)


if __name__ == "__main__":
    unittest.main()
