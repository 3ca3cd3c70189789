# SPDX-License-Identifier: GPL-3.0-or-later
"""Runs pooled by point and trends across groups (tools/analysis/ensemble.py): the power-law fit
against constructed power laws, the point summaries against hand-computed means, and the whole
path through `tools/report` on synthetic seeds of a P group whose G is proportional to P.
"""
import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from tools.analysis import ensemble  # noqa: E402
from tools.tests.synthetic import Truth, write_run  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


class PowerFit(unittest.TestCase):
    def test_exact_power_law(self):
        x = [12, 20, 28, 36, 44]
        b, se, n, distinct, a = ensemble.power_fit(x, [3.0 * v ** 0.5 for v in x])
        self.assertAlmostEqual(b, 0.5, delta=1e-12)
        self.assertAlmostEqual(a, math.log(3.0), delta=1e-12)
        self.assertLess(se, 1e-12)
        self.assertEqual((n, distinct), (5, 5))

    def test_noisy_power_law_and_its_standard_error(self):
        # y = x^-0.5 exp(N(0, 0.2)), 3 seeds at each of 4 points: the slope's standard error is
        # sigma / sqrt(sum (log x - mean)^2) = 0.2 / 3.85 = 0.052. With 10 degrees of freedom, b
        # lies within 2 se of -0.5 with the t distribution's P(|t| < 2) = 0.927; over 1000
        # ensembles the fraction is within 3 binomial sd (0.025) of that, and the mean se
        # within 5 % of the true one (E[s] = 0.975 sigma at 10 degrees of freedom).
        rng = np.random.default_rng(3)
        x = np.repeat([5.0, 10.0, 20.0, 100.0], 3)
        lx = np.log(x)
        se_true = 0.2 / math.sqrt(float(((lx - lx.mean()) ** 2).sum()))
        inside, ses = 0, []
        for _ in range(1000):
            y = x ** -0.5 * np.exp(rng.normal(0, 0.2, x.size))
            b, se, n, _, _ = ensemble.power_fit(x, y)
            inside += abs(b + 0.5) < 2 * se
            ses.append(se)
        self.assertAlmostEqual(inside / 1000, 0.927, delta=0.025)
        self.assertAlmostEqual(np.mean(ses) / se_true, 0.975, delta=0.05)

    def test_unusable_values_are_left_out(self):
        b, se, n, distinct, _ = ensemble.power_fit([1, 2, 4, 8, 3], [1, 2, None, float("nan"), -1])
        self.assertEqual((n, distinct), (2, 2))
        self.assertAlmostEqual(b, 1.0, delta=1e-12)
        self.assertIsNone(se)   # two pairs: no residual left for an error
        self.assertEqual(ensemble.power_fit([5, 5, 5], [1, 2, 3])[:2], (None, None))

    def test_verdicts(self):
        self.assertEqual(ensemble.verdict(1.0, 0.4), "rises")
        self.assertEqual(ensemble.verdict(-1.0, 0.4), "falls")
        self.assertEqual(ensemble.verdict(1.0, 0.6), "flat within 2 se")
        self.assertEqual(ensemble.verdict(None, None), "not measurable")
        self.assertEqual(ensemble.verdict(1.0, None), "no error estimate")

    def test_against_the_paper(self):
        self.assertEqual(ensemble.compare(0.9, 0.2, 1.0), "agrees")
        self.assertEqual(ensemble.compare(0.4, 0.2, 1.0), "differs")
        self.assertEqual(ensemble.compare(0.4, 0.4, 1.0), "not yet measurable")
        self.assertEqual(ensemble.compare(-0.6, 0.04, -0.5), "differs")
        self.assertEqual(ensemble.compare(None, None, 0.0), "not measurable")
        self.assertEqual(ensemble.PAPER[("E", "vc_p90_mm_per_ms")][0], -0.5)


def row(name, P, seed, G, V=0.05, E=5.0):
    return {"run": name, "seed": seed, "P_kPa": P, "V_mm_per_ms": V, "E_MPa": E, "samples": 100,
            "window_ms": 50.0, "slips": 5, "G_MPa": G}


class Points(unittest.TestCase):
    def test_means_and_spreads(self):
        rows = [row("a", 28, 1, 0.2), row("b", 28, 2, 0.4), row("c", 28, 3, None), row("d", 12, 1, 0.1),
                row("e", 28, 1, 0.3, E=10.0)]
        pts = {(p["P_kPa"], p["E_MPa"]): p for p in ensemble.point_rows(rows)}
        self.assertEqual(len(pts), 3)
        p = pts[(28, 5.0)]
        self.assertEqual((p["runs"], p["seeds"], p["names"], p["slips_total"]), (3, "1 2 3", "a b c", 15))
        self.assertEqual(p["window_ms_total"], 150.0)
        self.assertAlmostEqual(p["G_MPa_mean"], 0.3, delta=1e-12)
        self.assertAlmostEqual(p["G_MPa_std"], math.sqrt(0.02), delta=1e-12)
        self.assertEqual(p["G_MPa_n"], 2)
        self.assertIsNone(pts[(12, 5.0)]["G_MPa_std"])

    def test_groups_hold_every_seed(self):
        rows = [row("a", 28, 1, 0.2), row("b", 28, 2, 0.4), row("d", 12, 1, 0.1), row("e", 28, 1, 0.3, E=10.0)]
        gs = {(g[0], g[2]): [m["run"] for m in g[3]] for g in ensemble.groups(rows)}
        self.assertEqual(gs[("P", (0.05, 5.0))], ["a", "b", "d"])
        self.assertEqual(gs[("E", (28.0, 0.05))], ["a", "b", "e"])
        self.assertNotIn("V", {k[0] for k in gs})


class ReportWithSeeds(unittest.TestCase):
    """Three seeds at 20 kPa, two at 12 kPa and one at 28 kPa, built with the same stick slope,
    dVs and H, so G = P slope H / dVs is proportional to P: the report must pool the seeds and
    find G ~ P^1. Each run's G is within 5 % (test_report), so over 12-28 kPa the exponent is
    within 2 x 0.05 / ln(28/12) = 0.12; the worst seen was 0.02."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        runs = [(20e3, 1), (20e3, 2), (20e3, 3), (12e3, 1), (12e3, 5), (28e3, 1)]
        paths = []
        for k, (P, seed) in enumerate(runs):
            tr = Truth(P=P, seed=11 + k)
            path = os.path.join(d, f"P{P / 1e3:g}_s{seed}.h5")
            write_run(path, tr, command_line=(f"gouge run scenarios/demo.toml -o x.h5 --set "
                                              f"fault.normal_load={P / 1e3:g} kPa --set fault.seed={seed}"))
            paths.append(path)
        cls.truth = {P: Truth(P=P) for P in (12e3, 20e3, 28e3)}
        cls.out = os.path.join(d, "report")
        cls.proc = subprocess.run(["bash", str(ROOT / "tools/report"), *paths, "-o", cls.out],
                                  capture_output=True, text=True, cwd=d)
        with open(os.path.join(cls.out, "numbers.json")) as f:
            cls.numbers = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_seeds_read_from_the_command_line(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertEqual([r["seed"] for r in self.numbers["runs"]], [1, 2, 3, 1, 5, 1])

    def test_points(self):
        with open(os.path.join(self.out, "points.csv")) as f:
            pts = {float(r["P_kPa"]): r for r in csv.DictReader(f)}
        self.assertEqual(sorted(pts), [12.0, 20.0, 28.0])
        p = pts[20.0]
        self.assertEqual((p["runs"], p["seeds"]), ("3", "1 2 3"))
        G = self.truth[20e3].G * 1e-6
        self.assertAlmostEqual(float(p["G_MPa_mean"]) / G, 1.0, delta=0.05)
        self.assertLess(float(p["G_MPa_std"]) / G, 0.05)
        self.assertAlmostEqual(float(p["window_ms_total"]), 3 * self.numbers["runs"][0]["window_ms"], delta=1e-6)
        with open(os.path.join(self.out, "report.md")) as f:
            md = f.read()
        self.assertIn("## Points (runs of the same P, V, E pooled)", md)
        self.assertIn("## Trends across the parameter groups", md)
        for png in ("trend_vc.png", "trend_G.png"):
            self.assertIn(f"]({png})", md)
            with open(os.path.join(self.out, png), "rb") as f:
                self.assertEqual(f.read(4), b"\x89PNG")

    def test_G_proportional_to_P(self):
        t = [r for r in self.numbers["trends"] if r["group"] == "P" and r["value"] == "G_MPa"]
        self.assertEqual(len(t), 1)
        t = t[0]
        self.assertEqual((t["runs"], t["points"]), (6, 3))
        self.assertAlmostEqual(t["exponent"], 1.0, delta=0.12)
        self.assertEqual(t["verdict"], "rises")
        self.assertEqual((t["paper_exponent"], t["against_paper"]), (1.0, "agrees"))
        # dVs was built the same at every P: flat.
        d = [r for r in self.numbers["trends"] if r["group"] == "P" and r["value"] == "dVs_mm_per_ms"][0]
        self.assertLess(abs(d["exponent"]), 0.12)


if __name__ == "__main__":
    unittest.main()
