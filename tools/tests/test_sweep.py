# SPDX-License-Identifier: GPL-3.0-or-later
"""tools/sweep with packing seeds: the commands it builds (a dry run), the file names, and the
skipping of finished runs and the resuming of stopped ones, with a stand-in for the engine; and
every run started from one state (--from-state)."""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

ROOT = pathlib.Path(__file__).resolve().parents[2]
RUNS = "name,groups,normal_load,shear_velocity,plate_young\nA,P,12 kPa,5e-2 mm/ms,5 MPa\nB,P,28 kPa,5e-2 mm/ms,5 MPa\n"
FAKE = """#!/usr/bin/python3
# A stand-in for gouge: records its arguments; `run` writes the -o results file, with /meta
# wall_seconds (a finished run) unless FAKE_STOP is set, when it leaves a checkpoint instead as
# a signalled run does; `resume` finishes the results file beside the checkpoint.
import os, sys, h5py
here = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(here, "calls.txt"), "a") as f:
    f.write(" ".join(sys.argv[1:]) + "\\n")
if sys.argv[1] == "run":
    out = sys.argv[sys.argv.index("-o") + 1]
    with h5py.File(out, "w") as f:
        m = f.create_group("meta")
        if os.environ.get("FAKE_STOP"):
            open(out[:-3] + ".checkpoint.h5", "w").close()
        else:
            m.attrs["wall_seconds"] = 1.0
else:
    with h5py.File(sys.argv[2].replace(".checkpoint.h5", ".h5"), "a") as f:
        f["meta"].attrs["wall_seconds"] = 2.0
"""


class SweepFixture:
    """A scratch folder with a runs table and a stand-in engine."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)
        d = pathlib.Path(self.dir.name)
        (d / "runs.csv").write_text(RUNS)
        (d / "gouge").write_text(FAKE)
        os.chmod(d / "gouge", 0o755)
        self.d = d

    def sweep(self, *args, env=None):
        return subprocess.run([sys.executable, str(ROOT / "tools/sweep"), "--scene", "s.toml",
                               "--runs", str(self.d / "runs.csv"), "--out", str(self.d / "out"),
                               "--gouge", str(self.d / "gouge"), *args],
                              capture_output=True, text=True, env={**os.environ, **(env or {})})

    def calls(self):
        p = self.d / "calls.txt"
        return p.read_text().splitlines() if p.exists() else []


class Sweep(SweepFixture, unittest.TestCase):
    def test_seeds_name_the_files_and_set_the_seed(self):
        p = self.sweep("--only", "B", "--seeds", "1,2,3", "--", "--set", "run.threads=1")
        self.assertEqual(p.returncode, 0, p.stderr)
        calls = self.calls()
        self.assertEqual(len(calls), 3)
        for call, name, seed in zip(calls, ("B", "B_s2", "B_s3"), (1, 2, 3)):
            self.assertIn(f"-o {self.d / 'out' / name}.h5", call)
            self.assertIn(f"--set fault.seed={seed} --set run.threads=1", call)
            self.assertIn('--set fault.normal_load="28 kPa"', call)

    def test_finished_runs_are_skipped_stopped_ones_resumed(self):
        # A finished run is skipped, a stopped one with its checkpoint resumed; --force runs afresh.
        self.assertEqual(self.sweep("--seeds", "2", "--only", "A").returncode, 0)
        self.assertEqual(self.sweep("--seeds", "2", "--only", "B", env={"FAKE_STOP": "1"}).returncode, 0)
        self.assertEqual(len(self.calls()), 2)
        p = self.sweep("--seeds", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"skipped (finished): {self.d / 'out' / 'A_s2.h5'}", p.stdout)
        self.assertEqual(self.calls()[2], f"resume {self.d / 'out' / 'B_s2.checkpoint.h5'}")
        self.assertEqual(len(self.calls()), 3)
        p = self.sweep("--seeds", "2")
        self.assertEqual(p.stdout.count("skipped (finished)"), 2)
        self.assertEqual(len(self.calls()), 3)
        self.sweep("--seeds", "2", "--force", "--only", "A")
        self.assertEqual(len(self.calls()), 4)
        self.assertTrue(self.calls()[3].startswith("run s.toml -o"))

    def test_without_seeds_no_seed_is_set(self):
        p = self.sweep("--dry-run")
        self.assertEqual(p.returncode, 0)
        self.assertNotIn("fault.seed", p.stdout)
        self.assertEqual(p.stdout.count(" run s.toml "), 2)
        self.assertEqual(self.calls(), [])

    def test_bad_seeds(self):
        p = self.sweep("--seeds", "1,x")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--seeds", p.stderr)
        self.assertFalse((self.d / "out").exists())

    def test_from_state_starts_every_run_from_the_state_and_not_with_seeds(self):
        p = self.sweep("--from-state", "c.checkpoint.h5", "--", "--set", "run.threads=1")
        self.assertEqual(p.returncode, 0, p.stderr)
        calls = self.calls()
        self.assertEqual(len(calls), 2)
        for call in calls:
            self.assertIn("--from-state c.checkpoint.h5 --set run.threads=1", call)
        p = self.sweep("--from-state", "c.checkpoint.h5", "--seeds", "1,2")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--seeds", p.stderr)
        self.assertEqual(len(self.calls()), 2)




class SlurmScript(SweepFixture, unittest.TestCase):
    """tools/sweep --slurm writes one array task per run; --task K runs only the K-th."""

    def test_script_has_one_task_per_run_and_seed(self):
        job = self.d / "job.sh"
        p = self.sweep("--seeds", "1,2", "--slurm", str(job), "--slurm-cpus", "3",
                       "--slurm-option=--partition=long", "--", "--set", "run.threads=1")
        self.assertEqual(p.returncode, 0, p.stderr)
        text = job.read_text()
        self.assertIn("#SBATCH --array=0-3\n", text)  # A, A_s2, B, B_s2
        self.assertIn("#SBATCH --cpus-per-task=3\n", text)
        self.assertIn("#SBATCH --partition=long\n", text)
        self.assertIn("# tasks: 0=A 1=A_s2 2=B 3=B_s2", text)
        self.assertIn('--task "$SLURM_ARRAY_TASK_ID" -- --set run.threads=1 --threads 3', text)
        self.assertEqual(self.calls(), [])  # nothing ran
        self.assertTrue((self.d / "out").is_dir())  # the logs' folder exists before any task

    def test_task_runs_only_its_run(self):
        p = self.sweep("--seeds", "1,2", "--task", "2")
        self.assertEqual(p.returncode, 0, p.stderr)
        calls = self.calls()
        self.assertEqual(len(calls), 1)
        self.assertIn(f"-o {self.d / 'out' / 'B'}.h5", calls[0])
        p = self.sweep("--task", "2")  # two runs only: 0 and 1
        self.assertEqual(p.returncode, 2)
        self.assertIn("--task 2: the sweep has 2 runs", p.stderr)

    def test_force_is_not_passed_to_the_tasks_and_dry_run_writes_nothing(self):
        job = self.d / "job.sh"
        p = self.sweep("--force", "--slurm", str(job))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("--force", job.read_text())  # a resubmitted task must not redo finished runs
        self.assertIn("--force is not passed", p.stdout)
        other = self.d / "dry.sh"
        p = self.sweep("--dry-run", "--slurm", str(other))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertFalse(other.exists())
        self.assertIn("#SBATCH --array=0-1", p.stdout)


if __name__ == "__main__":
    unittest.main()
