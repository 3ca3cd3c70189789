# SPDX-License-Identifier: GPL-3.0-or-later
"""tools.analysis.units and runfile: quantity strings, --set overrides recovered from a stored
command line, P/V/E of a scene, the analysis window, and clear errors for bad run files.
"""
import os
import pathlib
import sys
import tempfile
import unittest

import h5py
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
from tools.analysis import runfile  # noqa: E402
from tools.analysis.runfile import InputError  # noqa: E402
from tools.analysis.units import quantity  # noqa: E402
from tools.tests.synthetic import write_run  # noqa: E402


class Quantities(unittest.TestCase):
    def test_values(self):
        self.assertAlmostEqual(quantity("28 kPa"), 28e3)
        self.assertAlmostEqual(quantity("5e-4 mm/ms"), 5e-4)
        self.assertAlmostEqual(quantity("2.5 MPa"), 2.5e6)
        self.assertAlmostEqual(quantity("1150 kg/m^3"), 1150.0)
        self.assertAlmostEqual(quantity("9.81 m/s^2"), 9.81)
        self.assertAlmostEqual(quantity("1e-4 ms"), 1e-7)
        self.assertEqual(quantity(12), 12.0)
        for bad in ("3 furlong", "kPa", True, ""):
            with self.assertRaises(ValueError):
                quantity(bad)


class Overrides(unittest.TestCase):
    def test_quoting_lost_or_kept(self):
        # tools/sweep passes fault.normal_load="12 kPa" (quotes kept in the argument); a shell
        # user's quotes are gone by the time the engine joins argv with spaces.
        line = ('gouge run s.toml -o x.h5 --set fault.normal_load="12 kPa" '
                '--set fault.shear_velocity=1e-3 mm/ms --set material.plate.young=50 MPa '
                '--threads 2 --set run.end_time=0.5 scene_after.toml')
        self.assertEqual(runfile.set_overrides(line),
                         [("fault.normal_load", "12 kPa"), ("fault.shear_velocity", "1e-3 mm/ms"),
                          ("material.plate.young", "50 MPa"), ("run.end_time", "0.5")])

    def test_apply_and_params(self):
        scene = {"material": [{"name": "particle", "young": "0.4 GPa"},
                              {"name": "slab", "young": "2.5 MPa"}],
                 "fault": {"plate_material": "slab", "normal_load": "28 kPa"}}
        runfile.apply_overrides(scene, [("material.1.young", "10 MPa"), ("fault.normal_load", "44 kPa")])
        params, src = runfile.scene_params(scene, ["material.1.young", "fault.normal_load"])
        self.assertEqual(params, {"P": 44e3, "V": 5e-4, "E": 10e6})   # V: the generator default
        self.assertEqual(src["P"], "--set fault.normal_load")
        self.assertEqual(src["V"], "fault.shear_velocity default")
        self.assertEqual(src["E"], "--set material.slab.young")
        params, _ = runfile.scene_params({})
        self.assertEqual(params, {"P": None, "V": None, "E": None})


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_synthetic_run(self):
        tr, s = write_run(self.path("run.h5"))
        run = runfile.load_run(self.path("run.h5"))
        self.assertEqual(run.vx["upper"].shape, (tr.samples, tr.sensors))
        self.assertEqual(run.params, {"P": tr.P, "V": tr.V, "E": tr.E})   # P from the --set
        self.assertEqual(runfile.window_start(run), (tr.t_shear + 5e-3, "stage_begin_shearing + 5 ms"))
        self.assertEqual(runfile.window_start(run, t_from=0.1)[0], 0.1)

    def test_window_without_stages(self):
        # A run stopped early has no stage_begin_* yet: the fault's shear_start (default 40 ms)
        # is the latest the shearing can have begun.
        write_run(self.path("run.h5"), stages=False)
        run = runfile.load_run(self.path("run.h5"))
        t, source = runfile.window_start(run, margin=2e-3)
        self.assertAlmostEqual(t, 0.042)
        self.assertIn("shear_start", source)

    def test_errors(self):
        with self.assertRaisesRegex(InputError, "no such file"):
            runfile.load_run(self.path("missing.h5"))
        with open(self.path("text.h5"), "w") as f:
            f.write("not hdf5")
        with self.assertRaisesRegex(InputError, "not a readable HDF5"):
            runfile.load_run(self.path("text.h5"))
        write_run(self.path("thin.h5"), omit=("fault/thickness", "sensors/lower/ux"))
        with self.assertRaisesRegex(InputError, "/sensors/lower/ux, /fault/thickness"):
            runfile.load_run(self.path("thin.h5"))
        with h5py.File(self.path("units.h5"), "w") as f:
            f["time"] = np.arange(3.0)
            f["time"].attrs["units"] = "ms"
            f["interface/upper/mu"] = np.zeros(3)
        with self.assertRaisesRegex(InputError, "/?time has units 'ms', expected 's'"):
            runfile.load_run(self.path("units.h5"), required={"time": "s"})

    def test_killed_run_cut_to_shortest(self):
        with h5py.File(self.path("cut.h5"), "w") as f:
            f["time"] = np.arange(5) * 1e-3
            f["sensors/upper/vx"] = np.zeros((5, 2))
            f["sensors/lower/vx"] = np.zeros((4, 2))
            f["interface/upper/mu"] = np.zeros(5)
        run = runfile.load_run(self.path("cut.h5"), required={"sensors/upper/vx": "m/s",
                                                                "sensors/lower/vx": "m/s"})
        self.assertEqual(run.t.size, 4)
        self.assertIn("series cut to 4 samples", run.notes)


if __name__ == "__main__":
    unittest.main()
