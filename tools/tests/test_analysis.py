# SPDX-License-Identifier: GPL-3.0-or-later
"""Tests of tools.analysis.fig2 and series_csv on a small synthetic run file with known values."""
import contextlib
import io
import os
import pathlib
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from tools.analysis import fig2  # noqa: E402
from tools.analysis.analyse import analyse  # noqa: E402
from tools.analysis.runfile import load_run  # noqa: E402


def synthetic(path, n=200, sensors=5):
    t = np.arange(n) * 1e-3  # s
    with h5py.File(path, "w") as f:
        f["time"] = t
        f["sensors/upper/vx"] = np.full((n, sensors), 0.3e-3)  # m/s, which is mm/ms
        f["sensors/lower/vx"] = np.tile(np.linspace(0.1e-3, 0.3e-3, sensors), (n, 1))
        f["interface/upper/mu"] = 0.1 + 0.01 * (np.arange(n) % 50)


class Fig2(unittest.TestCase):
    def test_means_and_png(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "run.h5")
            synthetic(run)
            a = analyse(load_run(run, required=fig2.FIG2_DATASETS))
            self.assertEqual(a.window_source, "first sample (no stages, no [fault])")
            self.assertAlmostEqual(a.t[10], 10e-3)                    # s
            self.assertAlmostEqual(a.mean_vx["upper"][0], 0.3e-3)     # m/s, which is mm/ms
            self.assertAlmostEqual(a.mean_vx["lower"][0], 0.2e-3)     # mean of the linspace
            self.assertAlmostEqual(a.mu.max(), 0.59)
            self.assertEqual(len(a.slips), 3)                          # sawtooth of period 50
            self.assertAlmostEqual(a.values["slope"], 10.0)            # 0.01 per ms
            out = os.path.join(d, "fig2.png")
            with contextlib.redirect_stdout(io.StringIO()):
                self.assertEqual(fig2.main([run, "-o", out]), 0)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_not_a_fault_run(self):
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "plain.h5")
            with h5py.File(run, "w") as f:
                f["time"] = np.zeros(3)
            with contextlib.redirect_stderr(io.StringIO()):
                self.assertEqual(fig2.main([run, "-o", os.path.join(d, "x.png")]), 2)
                self.assertEqual(fig2.main([os.path.join(d, "missing.h5")]), 2)


class SeriesCsv(unittest.TestCase):
    def test_extract(self):
        from tools.analysis import series_csv
        with tempfile.TemporaryDirectory() as d:
            run = os.path.join(d, "run.h5")
            synthetic(run)
            out = os.path.join(d, "s.csv")
            self.assertEqual(series_csv.main([run, "/interface/upper/mu", "-o", out, "--every", "50"]), 0)
            with open(out) as f:
                lines = f.read().splitlines()
            self.assertEqual(lines[0], "time_s,interface.upper.mu[]")
            self.assertEqual(len(lines), 1 + 4)
            self.assertEqual(lines[2], "0.05,0.1")
            self.assertEqual(series_csv.main([run, "/sensors/upper/vx", "-o", out]), 2)  # not scalar


if __name__ == "__main__":
    unittest.main()
