# SPDX-License-Identifier: GPL-3.0-or-later
"""End to end: synthetic run files in the engine's layout through `tools/report` (the bash
wrapper, as a user runs it); the files appear and numbers.json holds the constructed values.
Tolerances are stated with each check (a few times the worst error over 30 seeds).
"""
import contextlib
import csv
import io
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from tools.analysis import report  # noqa: E402
from tools.tests.synthetic import Truth, write_run  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
PNG = b"\x89PNG\r\n\x1a\n"


class Report(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        # The common run (P from a --set in the stored command line) and one at P = 12 kPa:
        # the two form a P group.
        cls.truth = Truth()
        cls.truth12 = Truth(P=12e3, seed=8)
        write_run(os.path.join(d, "common.h5"), cls.truth)
        write_run(os.path.join(d, "P12.h5"), cls.truth12)
        cls.out = os.path.join(d, "report")
        cls.proc = subprocess.run(["bash", str(ROOT / "tools/report"), os.path.join(d, "common.h5"),
                                   os.path.join(d, "P12.h5"), "-o", cls.out],
                                  capture_output=True, text=True, cwd=d)
        with open(os.path.join(cls.out, "numbers.json")) as f:
            cls.numbers = json.load(f)
        cls.rows = {r["run"]: r for r in cls.numbers["runs"]}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_files(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        names = ["fig2_common.png", "fig3a_common.png", "fig6a_common.png", "fig2_P12.png",
                 "fig4.png", "fig5.png", "fig6b.png", "fig7.png", "fig8.png"]
        with open(os.path.join(self.out, "report.md")) as f:
            md = f.read()
        for n in names:
            with open(os.path.join(self.out, n), "rb") as f:
                self.assertEqual(f.read(8), PNG, n)
            self.assertIn(f"]({n})", md)
        with open(os.path.join(self.out, "numbers.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([r["run"] for r in rows], ["common", "P12"])
        self.assertAlmostEqual(float(rows[0]["G_MPa"]), self.rows["common"]["G_MPa"], delta=1e-6)
        with open(os.path.join(self.out, "slips.csv")) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 2 * len(self.truth.drops))

    def test_parameters_and_window(self):
        r, tr = self.rows["common"], self.truth
        self.assertEqual((r["P_kPa"], r["V_mm_per_ms"], r["E_MPa"]), (20.0, 5e-4, 2.5))
        self.assertEqual(r["P_source"], "--set fault.normal_load")
        self.assertAlmostEqual(r["window_from_ms"], (tr.t_shear + 5e-3) * 1e3, delta=1e-9)
        self.assertEqual(r["samples"], tr.samples - 26)   # samples at t >= 25.5 ms
        self.assertAlmostEqual(r["H_mm"], 11.7, delta=1e-9)   # the window's thickness only

    def test_slips_and_stick_slope(self):
        for name, tr in (("common", self.truth), ("P12", self.truth12)):
            r = self.rows[name]
            self.assertEqual(r["slips"], len(tr.drops))   # the pre-window fake slip left out
            got = [s["drop"] for s in self.numbers["slips"] if s["run"] == name]
            for g, d in zip(got, tr.drops):
                self.assertAlmostEqual(g, d, delta=1e-3)   # mu noise 1e-4
            self.assertEqual(r["sticks_between_slips"], len(tr.drops) - 1)
            self.assertAlmostEqual(r["stick_dmu_dt_per_ms"] / (tr.slope * 1e-3), 1.0, delta=1e-3)

    def test_modes_dvs_g(self):
        # Modes within 0.2 sigma = 1e-6 mm/ms (worst seen 0.08 sigma), dVs within 5 % (worst
        # 2.3 %), G and G/P within 5 % as they follow dVs.
        for name, tr in (("common", self.truth), ("P12", self.truth12)):
            r = self.rows[name]
            self.assertAlmostEqual(r["Vu_mode_mm_per_ms"], tr.vu, delta=0.2 * tr.sigma_v)
            self.assertAlmostEqual(r["Vl_mode_mm_per_ms"], tr.vl, delta=0.2 * tr.sigma_v)
            self.assertAlmostEqual(r["Vu_mode_over_half_V"], tr.vu / (tr.V / 2), delta=0.01)
            self.assertAlmostEqual(r["dVs_mm_per_ms"] / tr.dvs, 1.0, delta=0.05)
            self.assertAlmostEqual(r["strain_rate_per_ms"] / (tr.dvs / tr.H * 1e-3), 1.0, delta=0.05)
            self.assertAlmostEqual(r["stress_rate_kPa_per_ms"] / (tr.P * tr.slope * 1e-6), 1.0, delta=1e-3)
            self.assertAlmostEqual(r["G_MPa"] / (tr.G * 1e-6), 1.0, delta=0.05)
            self.assertAlmostEqual(r["G_over_P"] / (tr.G / tr.P), 1.0, delta=0.05)

    def test_couple_strengths(self):
        # Every slip sample's couple strengths were set >= 1e-3 mm/ms and every stick one is far
        # below: the count and the largest value are exact; the per-slip means were set on the
        # line drop = 4 ms/mm Vc + 0.02, so the fit returns it (within the drops' noise).
        from tools.tests.synthetic import series
        s = series(self.truth)
        r = self.rows["common"]
        self.assertEqual(r["vc_slip_count"], s["vc_big"].size)
        self.assertAlmostEqual(r["vc_max_mm_per_ms"], s["vc_big"].max(), delta=1e-12)
        self.assertAlmostEqual(r["vc_max_over_V"], s["vc_big"].max() / self.truth.V, delta=1e-8)
        self.assertAlmostEqual(r["drop_vs_vc_slope_ms_per_mm"] / self.truth.fit_slope, 1.0, delta=0.02)
        self.assertAlmostEqual(r["drop_vs_vc_intercept"], self.truth.fit_intercept, delta=1e-3)
        self.assertGreater(r["drop_vs_vc_r"], 0.999)
        mean_vc = [x["mean_vc_mm_per_ms"] for x in self.numbers["slips"] if x["run"] == "common"]
        for g, want in zip(mean_vc, self.truth.mean_vc):
            self.assertAlmostEqual(g, want, delta=1e-12)

    def test_displacement_rates(self):
        r = self.rows["common"]
        self.assertAlmostEqual(r["upper_disp_rate_over_V"], 1.0, delta=1e-3)
        self.assertAlmostEqual(r["lower_disp_rate_over_V"], 0.0, delta=1e-3)


def quiet_main(argv):
    with contextlib.redirect_stdout(io.StringIO()):
        return report.main(argv)


class ShortAndBad(unittest.TestCase):
    """Short runs are reported, not fatal; bad input exits with 2 and writes nothing."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_window_after_the_end(self):
        # Stopped before its stages ended: the window (shear_start 40 ms + 5 ms) lies beyond
        # the last sample; the report says so and still writes every file.
        write_run(self.path("short.h5"), Truth(samples=40, drops=[], t_shear=0.005), stages=False)
        out = self.path("out")
        self.assertEqual(quiet_main([self.path("short.h5"), "-o", out]), 0)
        with open(os.path.join(out, "numbers.json")) as f:
            row = json.load(f)["runs"][0]
        self.assertIn("window empty", row["notes"])
        self.assertNotIn("G_MPa", row)
        for n in ("fig2_short.png", "fig4.png", "fig8.png", "report.md", "numbers.csv"):
            self.assertTrue(os.path.exists(os.path.join(out, n)), n)

    def test_no_slips(self):
        tr = Truth(samples=200, drops=[])
        write_run(self.path("calm.h5"), tr)
        out = self.path("out")
        self.assertEqual(quiet_main([self.path("calm.h5"), "-o", out]), 0)
        with open(os.path.join(out, "numbers.json")) as f:
            row = json.load(f)["runs"][0]
        self.assertEqual(row["slips"], 0)
        self.assertIn("no slips found", row["notes"])
        self.assertIsNone(row["drop_vs_vc_slope_ms_per_mm"])
        self.assertAlmostEqual(row["stick_dmu_dt_per_ms"] / (tr.slope * 1e-3), 1.0, delta=0.01)
        self.assertTrue(math.isfinite(row["G_MPa"]))

    def test_bad_input(self):
        write_run(self.path("thin.h5"), omit=("fault/thickness",))
        out = self.path("out")
        for argv, text in (([self.path("missing.h5")], "no such file"),
                           ([self.path("thin.h5")], "/fault/thickness")):
            with self.subTest(text=text):
                err = self.capture(argv + ["-o", out])
                self.assertIn(text, err)
        write_run(self.path("ok.h5"))
        self.assertIn("--P: 2 values for 1 runs", self.capture([self.path("ok.h5"), "-o", out, "--P", "12,20"]))
        self.assertFalse(os.path.exists(out))

    def capture(self, argv):
        buf = io.StringIO()
        with contextlib.redirect_stderr(buf):
            self.assertEqual(report.main(argv), 2)
        return buf.getvalue()

    def test_parameter_override(self):
        write_run(self.path("ok.h5"))
        out = self.path("out")
        self.assertEqual(quiet_main([self.path("ok.h5"), "-o", out, "--P", "44", "--E", "0.2 GPa"]), 0)
        with open(os.path.join(out, "numbers.json")) as f:
            row = json.load(f)["runs"][0]
        self.assertEqual((row["P_kPa"], row["E_MPa"], row["P_source"]), (44.0, 200.0, "--P"))


if __name__ == "__main__":
    unittest.main()
