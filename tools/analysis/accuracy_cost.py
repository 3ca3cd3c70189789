# SPDX-License-Identifier: GPL-3.0-or-later
# Just over 600 lines: the study's case table, runner, error measures and CSV/table output share
# one run record and are read together; the plots are already apart (accuracy_plots.py).
"""What accuracy costs in time (issue 8, docs/physics.md section 9): drives `gouge run` with --set
overrides, one knob at a time, and records for each value the wall time, steps, element-steps
per second and the error against a reference: the analytic answers of docs/physics.md section 7 for
the verification cases, and a fine-setting run for the fault (the demo scene, shortened).

    tools/accuracy_cost [--study NAME ...] [--smoke] [--out out/accuracy] [--csv-dir DIR]
                        [--reuse] [--presets] [--plots] [--list]
    tools/accuracy_cost --table | --replot [--csv-dir DIR]   (from the CSVs, no runs)

Every simulation runs on one thread, one at a time (a lock file serialises them across
processes). One CSV per study goes to --csv-dir (default: --out), plots with --plots.
"""
import argparse
import csv
import fcntl
import json
import math
import os
import re
import pathlib
import shlex
import subprocess
import sys
import time
from dataclasses import dataclass, field

import h5py
import numpy as np

from tools.analysis.runfile import finished_run

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
VERIFICATION = ROOT / "scenarios/verification"

COLUMNS = ("study", "case", "knob", "value", "wall_s", "steps", "triangles",
           "element_steps_per_s", "error", "error_kind", "detail", "command")


class RunFailed(RuntimeError):
    """A gouge run that exited non-zero (3: numerical failure), with its command line."""

    def __init__(self, message, cmd):
        super().__init__(message)
        self.cmd = cmd


@dataclass
class Runner:
    """Runs `gouge run` one at a time (lock), single-threaded, and reads /meta of the result."""
    gouge: str
    out: pathlib.Path
    # Shared by every study run from this checkout (out/ is ignored by git).
    lock: str = str(ROOT / "out" / "accuracy_cost.lock")
    reuse: bool = False
    timeout: float = 3600
    log: list = field(default_factory=list)

    def run(self, scene, sets, name):
        h5 = self.out / (name + ".h5")
        cmd = [self.gouge, "run", str(scene), "-o", str(h5), "-q", "--threads", "1",
               "--set", "run.threads=1"]
        for s in sets:
            cmd += ["--set", s]
        if self.reuse and h5.exists() and _complete(h5, cmd):
            return h5, cmd
        h5.parent.mkdir(parents=True, exist_ok=True)
        pathlib.Path(self.lock).parent.mkdir(parents=True, exist_ok=True)
        with open(self.lock, "w") as lk:
            fcntl.flock(lk, fcntl.LOCK_EX)
            print(shlex.join(cmd), flush=True)
            t0 = time.monotonic()
            r = subprocess.run(cmd, timeout=self.timeout, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
            print(f"  exit {r.returncode} after {time.monotonic() - t0:.1f} s", flush=True)
        if r.returncode != 0:
            last = [l for l in r.stdout.splitlines() if "error" in l]
            raise RunFailed(f"exit {r.returncode}: {last[-1] if last else r.stdout[-300:]}", cmd)
        return h5, cmd


def _complete(h5, cmd):
    """A results file of a finished run made by this command line."""
    return finished_run(h5, " ".join(cmd))


def cost(h5):
    """Wall seconds of the stepping (from /meta, the build excluded), steps, triangles."""
    with h5py.File(h5, "r") as f:
        m = f["meta"].attrs
        steps = int(f["step"][-1]) if f["step"].size else 0
        return float(m["wall_seconds"]), steps, int(f["mesh/triangles"].shape[0])


# ---------------------------------------------------------------- reading results


def node_bodies(f):
    """Body index of every node, from the triangles' bodies."""
    tri = f["mesh/triangles"][()]
    nb = np.full(f["mesh/reference"].shape[0], -1)
    nb[tri.ravel()] = np.repeat(f["mesh/element_body"][()], 3)
    return nb


def snapshots(f):
    """The snapshot groups in step order."""
    g = f["snapshots"]
    return [g[k] for k in sorted(g.keys())]


def internal_forces(ref, pos, tri, stress):
    """Nodal internal forces (N/m) of constant-strain triangles from their Cauchy stress
    (sxx, syy, sxy) in the current configuration: f_a = -1/2 sum over the two edges at node a of
    sigma n L (n L the outward edge normal times its length), docs/physics.md section 1."""
    f = np.zeros_like(pos)
    x = pos[tri]                                    # (e, 3, 2)
    sxx, syy, sxy = stress[:, 0], stress[:, 1], stress[:, 2]
    for k in range(3):
        a, b = x[:, k], x[:, (k + 1) % 3]
        d = b - a
        n = np.stack([d[:, 1], -d[:, 0]], axis=1)   # outward for counter-clockwise triangles
        t = np.stack([sxx * n[:, 0] + sxy * n[:, 1], sxy * n[:, 0] + syy * n[:, 1]], axis=1)
        for node in (tri[:, k], tri[:, (k + 1) % 3]):
            np.add.at(f, node, -0.5 * t)
    return f


# ---------------------------------------------------------------- analytic cases (docs/physics.md 7)


def planned_steps(runner, scene, sets):
    """Steps the run will take, from `gouge check --json` (builds the scene, no stepping)."""
    cmd = [runner.gouge, "check", str(scene), "--json"] + [a for s in sets for a in ("--set", s)]
    return int(json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)["steps"])


def with_snapshots(runner, scene, sets, count):
    """`sets` plus a snapshot cadence giving about `count` snapshots."""
    steps = planned_steps(runner, scene, sets)
    return sets + [f"output.snapshot_every={max(1, steps // count)}"]


# P-wave in the confined strip (p_wave_strip.toml): the front reaches the probe at x = 100 mm
# after d / c_p; c_p = sqrt((lambda + 2 mu) / rho) in plane strain, sqrt(E / (rho (1 - nu^2)))
# in plane stress (lambda* = 2 mu lambda / (lambda + 2 mu)), docs/physics.md section 1.
PWAVE = VERIFICATION / "p_wave_strip.toml"


def p_wave_speed(E, nu, rho, plane):
    if plane == "stress":
        return math.sqrt(E / (rho * (1 - nu * nu)))
    return math.sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * rho))


def pwave_error(h5, plane="strain"):
    """|t_arrival / (d / c_p) - 1|: the probe's x velocity (a half-step value) first crossing v0/2."""
    v0, d = 0.01, 0.1
    with h5py.File(h5, "r") as f:
        dt = float(f["meta"].attrs["dt"])
        t = f["time"][()] - 0.5 * dt
        v = f["probes/mid/vx"][()]
    k = int(np.argmax(v >= 0.5 * v0))
    if v[k] < 0.5 * v0 or k == 0:
        return math.nan, "no arrival"
    arrival = t[k - 1] + (0.5 * v0 - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1])
    expected = d / p_wave_speed(10e6, 0.3, 1000, plane)
    return abs(arrival / expected - 1), f"arrival {arrival * 1e3:.5f} ms, d/c_p {expected * 1e3:.5f} ms"


def pwave_study(runner, values=None):
    v = values or {"element_size": ["2.5 mm", "1.25 mm", "0.625 mm", "0.3125 mm"],
                   "dt_safety": ["1.0", "0.5", "0.25", "0.1"],
                   "plane": ["strain", "stress"], "damping": ["0", "0.01", "0.05", "0.2"]}
    rows, base = [], ["output.series_every=1"]
    knobs = {"element_size": lambda x: [f'body.strip.element_size="{x}"'],
             "dt_safety": lambda x: [f"run.dt_safety={x}"],
             "plane": lambda x: [f'model.plane="{x}"'],
             "damping": lambda x: [f"material.m.damping={x}"]}
    for knob, values_ in v.items():
        for x in values_:
            h5, cmd = runner.run(PWAVE, base + knobs[knob](x), f"pwave/{knob}_{x}".replace(" ", ""))
            err, detail = pwave_error(h5, x if knob == "plane" else "strain")
            rows.extend(_row("pwave", "p_wave_strip", knob, x, h5, cmd, {"arrival_rel": err}, detail))
    return rows


# Hertz line contact (hertz.toml): b = sqrt(4 P R / (pi E*)), 1/E* = 2 (1 - nu^2) / E, plane
# strain. b from the second moment of the disc's nodal contact forces (b^2 / 4 for Hertz's
# elliptic pressure, as tests/contact/test_hertz.cpp), the contact force of a node being
# -(internal force + weight) at rest (nodes within 3 mm of the contact), averaged over the
# snapshots of the last 5 ms.
HERTZ = VERIFICATION / "hertz.toml"
HERTZ_END = 0.025


def hertz_exact():
    R, E, nu, rho, g = 0.01, 10e6, 0.3, 1000, 1372
    P = rho * math.pi * R * R * g
    return math.sqrt(4 * P * R / (math.pi * E / (2 * (1 - nu * nu)))), P


def hertz_width(h5):
    rho, g = 1000.0, 1372.0
    with h5py.File(h5, "r") as f:
        tri, ref = f["mesh/triangles"][()], f["mesh/reference"][()]
        nb = node_bodies(f)
        disc = 0                                  # the first body
        a0 = 0.5 * np.abs(np.cross(ref[tri[:, 1]] - ref[tri[:, 0]], ref[tri[:, 2]] - ref[tri[:, 0]]))
        mass = np.zeros(len(ref))
        for k in range(3):
            np.add.at(mass, tri[:, k], rho * a0 / 3)
        widths = []
        for snap in snapshots(f):
            pos, stress = snap["position"][()], snap["stress"][()]
            fc = -internal_forces(ref, pos, tri, stress)
            fc[:, 1] += mass * g
            # The disc's nodes within 3 mm (3 b) of its lowest point: elsewhere the contact
            # force is zero and -(internal + weight) is only the rocking disc's m a.
            low = pos[nb == disc][np.argmin(pos[nb == disc, 1])]
            sel = (nb == disc) & (np.hypot(*(pos - low).T) < 3e-3)
            fy, x = fc[sel, 1], pos[sel, 0]
            s0 = fy.sum()
            xc = (fy * x).sum() / s0
            widths.append((float(snap.attrs["time"]), 2 * math.sqrt(max((fy * (x - xc) ** 2).sum() / s0, 0)), s0))
    return widths


def hertz_error(h5):
    b_exact, P = hertz_exact()
    w = hertz_width(h5)
    last = [x for x in w if x[0] >= 0.8 * HERTZ_END]   # the last 5 ms (the ramp ends at 15 ms)
    b = float(np.mean([x[1] for x in last]))
    load = float(np.mean([x[2] for x in last]))
    return abs(b / b_exact - 1), f"b {b * 1e3:.4f} mm (Hertz {b_exact * 1e3:.4f}); load {load:.1f} of {P:.1f} N/m"


def hertz_mesh(runner, hc):
    """Disc and flat meshes at contact size hc (mm): the committed ones, or made with gmsh."""
    mdir = VERIFICATION / "meshes"
    if (mdir / f"hertz_disc_{hc}.msh").exists():
        return [f'body.{p}.file="meshes/hertz_{p}_{hc}.msh"' for p in ("disc", "flat")]
    out = (runner.out / "meshes").resolve()
    out.mkdir(parents=True, exist_ok=True)
    sets = []
    for p in ("disc", "flat"):
        m = out / f"hertz_{p}_{hc}.msh"
        if not m.exists():
            subprocess.run(["gmsh", f"hertz_{p}.geo", "-2", "-setnumber", "hc", hc, "-format",
                            "msh41", "-o", str(m)], cwd=mdir, check=True, capture_output=True)
        sets.append(f'body.{p}.file="{m}"')
    return sets


def hertz_study(runner, values=None):
    v = values or {"mesh_contact_size": ["1.0", "0.5", "0.35", "0.2"],
                   "penalty_over_E": ["10", "30", "100", "300"]}
    rows = []
    for knob, values_ in v.items():
        for x in values_:
            if knob == "mesh_contact_size":
                sets = hertz_mesh(runner, x)            # the scene's penalty, 1 GPa = 100 E
            else:
                sets = hertz_mesh(runner, "0.5") + [f"contact.penalty={float(x) * 10e6:g}"]
            sets = with_snapshots(runner, HERTZ, sets + [f'run.end_time="{HERTZ_END * 1e3:g} ms"'], 40)
            h5, cmd = runner.run(HERTZ, sets, f"hertz/{knob}_{x}")
            err, detail = hertz_error(h5)
            rows.extend(_row("hertz", "hertz", knob, x, h5, cmd, {"half_width_rel": err}, detail))
    return rows


# Block on an incline at theta = 1.3 atan(mu) (block_on_floor.toml, mu = 0.3, gravity tilted):
# it slides at a = g (sin theta - mu cos theta); a from the block's mean x velocity at 2/5 of
# the run and at its end (as tests/contact/test_friction.cpp).
INCLINE = VERIFICATION / "block_on_floor.toml"


def incline_sets():
    g, th = 9.81, 1.3 * math.atan(0.3)
    return [f"model.gravity=[{g * math.sin(th)!r}, {-g * math.cos(th)!r}]", 'model.gravity_ramp="5 ms"']


def incline_error(h5):
    """|a / (g (sin - mu cos)) - 1|, a the least-squares slope of the block's mean x velocity
    over the snapshots from 2/5 of the run to its end (after the 5 ms ramp; a fit, not two
    instants, so the block's rocking averages out)."""
    g, mu, th = 9.81, 0.3, 1.3 * math.atan(0.3)
    with h5py.File(h5, "r") as f:
        block = node_bodies(f) == 1
        snaps = snapshots(f)
        t = np.array([float(sn.attrs["time"]) for sn in snaps])
        vx = np.array([float(sn["velocity"][()][block, 0].mean()) for sn in snaps])
    keep = t >= 0.4 * t[-1]
    a = float(np.polyfit(t[keep], vx[keep], 1)[0])
    expected = g * (math.sin(th) - mu * math.cos(th))
    return abs(a / expected - 1), f"a {a:.5f} m/s^2 (g (sin - mu cos) {expected:.5f}); {keep.sum()} snapshots"


def incline_study(runner, values=None):
    v = values or {"dt_safety": ["1.0", "0.5", "0.25", "0.1"],
                   "penalty_over_E": ["1", "3", "10", "100"],
                   "damping": ["0", "0.03", "0.1", "0.3"]}
    knobs = {"dt_safety": lambda x: [f"run.dt_safety={x}"],
             "penalty_over_E": lambda x: [f"contact.penalty={float(x) * 10e6:g}"],
             "damping": lambda x: [f"material.rubber.damping={x}"]}
    rows = []
    for knob, values_ in v.items():
        for x in values_:
            sets = with_snapshots(runner, INCLINE, incline_sets() + knobs[knob](x), 100)
            h5, cmd = runner.run(INCLINE, sets, f"incline/{knob}_{x}")
            err, detail = incline_error(h5)
            rows.extend(_row("incline", "block_on_floor", knob, x, h5, cmd, {"acceleration_rel": err}, detail))
    return rows


# Restitution of two rigid discs head on (discs_head_on.toml with kind = "rigid"): the contact
# potential is conservative, so they separate at the speed they met (e = 1); e from the bodies'
# x velocities in the last snapshot. Deformable discs would keep some energy in vibration.
HEAD_ON = VERIFICATION / "discs_head_on.toml"


def restitution_error(h5):
    with h5py.File(h5, "r") as f:
        nb = node_bodies(f)
        v = snapshots(f)[-1]["velocity"][()]
        det = int(f["meta"].attrs["contact_detections"])
    e = (v[nb == 1, 0].mean() - v[nb == 0, 0].mean()) / 1.0
    return abs(1 - e), f"e {e:.6f}; {det} detections"


def restitution_study(runner, values=None):
    v = values or {"dt_safety": ["1.0", "0.5", "0.25", "0.1"],
                   "penalty_over_E": ["1", "10", "100", "1000"],
                   "buffer": ["0.01 mm", "0.05 mm", "0.2 mm", "1 mm"],
                   "element_size": ["2 mm", "1 mm", "0.5 mm", "0.25 mm"]}
    knobs = {"dt_safety": lambda x: [f"run.dt_safety={x}"],
             "element_size": lambda x: [f'body.{b}.element_size="{x}"' for b in ("left", "right")],
             "penalty_over_E": lambda x: [f"contact.penalty={float(x) * 10e6:g}"],
             "buffer": lambda x: [f'contact.buffer="{x}"']}
    rows, base = [], ['body.left.kind="rigid"', 'body.right.kind="rigid"']
    for knob, values_ in v.items():
        for x in values_:
            h5, cmd = runner.run(HEAD_ON, base + knobs[knob](x), f"restitution/{knob}_{x}".replace(" ", ""))
            err, detail = restitution_error(h5)
            rows.extend(_row("restitution", "discs_head_on_rigid", knob, x, h5, cmd,
                             {"restitution_abs": err}, detail))
    return rows


# ---------------------------------------------------------------- the fault (reduced model)

# The fault reference and its variants: the demo scene (90 disks, 30 mm gouge) cut to
# FAULT_END; errors over FAULT_WINDOW, from 3 ms to 16 ms after the shearing stage begins.
FAULT_SCENE = ROOT / "scenarios/demo.toml"
FAULT_END = "26 ms"
FAULT_WINDOW = (3e-3, 16e-3)   # s after the start of the shearing stage
PARTICLE_E = 0.1e9             # Pa, demo.toml's particle Young's modulus
FAULT_BASE = {"run.dt_safety": "0.8", "fault.particle_element": '"0.4 mm"',
              "fault.plate_element_teeth": '"0.4 mm"'}
FAULT_REFERENCE = {"run.dt_safety": "0.5", "fault.particle_element": '"0.3 mm"',
                   "fault.plate_element_teeth": '"0.3 mm"'}


def fault_numbers(h5):
    """Mean mu, dVs (m/s) and the couple strengths >= 1e-3 mm/ms over the fault window."""
    from tools.analysis.analyse import Settings, analyse
    from tools.analysis.runfile import load_run, stage_begins
    run = load_run(str(h5))
    begin = stage_begins(run).get("shearing")
    if begin is None:
        raise RuntimeError(f"{h5}: no shearing stage began")
    a = analyse(run, Settings(t_from=begin + FAULT_WINDOW[0], t_to=begin + FAULT_WINDOW[1]))
    if a.empty:
        raise RuntimeError(f"{h5}: empty analysis window")
    return {"mu": float(np.mean(a.mu)), "dvs": float(a.values["dvs"]), "vc": a.vc_slip,
            "V": float(a.values["V"]), "window": (a.window_from, min(a.window_to, float(a.t[-1])))}


def ks_distance(a, b):
    """Kolmogorov-Smirnov distance between two samples: the largest gap of their CDFs (and so of
    their CCDFs)."""
    a, b = np.sort(a), np.sort(b)
    if a.size == 0 or b.size == 0:
        return math.nan
    grid = np.concatenate([a, b])
    return float(np.max(np.abs(np.searchsorted(a, grid, side="right") / a.size
                               - np.searchsorted(b, grid, side="right") / b.size)))


def fault_errors(h5, ref):
    n = fault_numbers(h5)
    e_mu = abs(n["mu"] - ref["mu"])
    e_dvs = abs(n["dvs"] - ref["dvs"]) / ref["V"]
    ks = ks_distance(n["vc"], ref["vc"])
    detail = (f"mean mu {n['mu']:.4f} (ref {ref['mu']:.4f}); dVs {n['dvs'] * 1e3:.4g} mm/s "
              f"(ref {ref['dvs'] * 1e3:.4g}); KS(Vc) {ks:.3f}; {n['vc'].size} couples >= 1e-3 mm/ms; "
              f"window {n['window'][0] * 1e3:.2f} to {n['window'][1] * 1e3:.2f} ms")
    return {"err_mu": e_mu, "err_dvs_over_V": e_dvs, "ks_vc": ks}, detail


def fault_variants():
    """(knob, value label, overrides on top of FAULT_BASE). The base is the demo's own setting."""
    pe = lambda v: ("particle_element", v, {"fault.particle_element": f'"{v}"'})
    te = lambda v: ("plate_element_teeth", v, {"fault.plate_element_teeth": f'"{v}"'})
    dt = lambda v: ("dt_safety", v, {"run.dt_safety": v})
    pen = lambda k: ("penalty_over_E", f"{k:g}", {"contact.penalty": f"{k * PARTICLE_E:g}"})
    return [
        ("base", "demo", {}),
        dt("0.79"),   # a change too small to matter: the chaotic floor of the fault errors
        # (so is the buffer, which changes when pairs are found, not the forces)
        dt("0.5"),
        pe("0.5 mm"),
        te("0.6 mm"),
        pen(2), pen(8),
        ("buffer", "0.1 mm", {"contact.buffer": '"0.1 mm"'}),
    ]


def fault_study(runner, presets=None):
    """Runs the fault reference, the one-knob variants and the presets; one row per run."""
    rows = []
    common = {"run.end_time": f'"{FAULT_END}"'}
    sets = lambda d: [f"{k}={v}" for k, v in {**common, **FAULT_BASE, **d}.items()]
    h5, cmd = runner.run(FAULT_SCENE, sets(FAULT_REFERENCE), "fault/reference")
    ref = fault_numbers(h5)
    rows.extend(_row("fault", "demo_26ms", "reference", "fine", h5, cmd, {"err_mu": 0.0, "err_dvs_over_V": 0.0, "ks_vc": 0.0},
                     f"the reference run: mean mu {ref['mu']:.4f}, dVs {ref['dvs'] * 1e3:.4g} mm/s, "
                     f"{ref['vc'].size} couples >= 1e-3 mm/ms; window {ref['window'][0] * 1e3:.2f} to "
                     f"{ref['window'][1] * 1e3:.2f} ms"))
    for knob, value, d in fault_variants():
        name = f"fault/{knob}_{value}".replace(" ", "")
        try:
            h5, cmd = runner.run(FAULT_SCENE, sets(d), name)
        except RunFailed as e:   # a step past the stability limit may stop with exit 3
            rows.append({"study": "fault", "case": "demo_26ms", "knob": knob, "value": value,
                         "error": math.nan, "error_kind": "failed", "detail": str(e),
                         "command": command_text(e.cmd)})
            continue
        errs, detail = fault_errors(h5, ref)
        rows.extend(_row("fault", "demo_26ms", knob, value, h5, cmd, errs, detail))
    # The floor: the same errors between runs that differ only by a change too small to matter
    # (dt 0.8 -> 0.79 of the limit, a wider buffer): what chaos alone does over this window.
    same_physics = {"base": runner.out / "fault/base_demo.h5",
                    "dt 0.79": runner.out / "fault/dt_safety_0.79.h5",
                    "buffer 0.1 mm": runner.out / "fault/buffer_0.1mm.h5"}
    names = [n for n, p in same_physics.items() if p.exists()]
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            errs, detail = fault_errors(same_physics[b], fault_numbers(same_physics[a]))
            h5 = same_physics[b]
            rows.extend(_row("fault", "demo_26ms", "chaos_floor", f"{b} vs {a}", h5,
                             [runner.gouge, "(no run: two runs above compared)"], errs, detail))
    # The presets: "standard" and "reference" have the settings of the base and reference runs
    # (gouge check shows the same model and step), so their rows are those runs'; "draft" runs.
    same = {"standard": ("base", FAULT_BASE), "reference": ("reference", FAULT_REFERENCE)}
    scene = preset_scene(runner.out) if presets else None
    for preset in presets or ():
        psets = [f"{k}={v}" for k, v in common.items()] + [f'numerics.preset="{preset}"']
        if preset in same:
            run_name, explicit = same[preset]
            if check_model(runner, scene, psets) != check_model(runner, FAULT_SCENE, sets(explicit)):
                raise RuntimeError(f"preset {preset} does not build the model of the {run_name} run")
            src = [r for r in rows if r["knob"] == run_name or (run_name == "base" and r["value"] == "demo")]
            for r in src:
                rows.append({**r, "knob": "preset", "value": preset,
                             "detail": f"the {run_name} run: the preset builds the same model and step "
                                       f"(gouge check); " + r["detail"]})
            continue
        h5, cmd = runner.run(scene, psets, f"fault/preset_{preset}")
        errs, detail = fault_errors(h5, ref)
        rows.extend(_row("fault", "demo_26ms", "preset", preset, h5, cmd, errs, detail))
    return rows


def check_model(runner, scene, sets):
    """Counts, dt and steps of `gouge check --json`: what a preset must reproduce."""
    cmd = [runner.gouge, "check", str(scene), "--json"] + [a for s in sets for a in ("--set", s)]
    d = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    return d["counts"], d["dt"]["dt"], d["steps"]


def preset_scene(out):
    """demo.toml without its own dt_safety and fault mesh sizes: a scene's values win over a
    preset, so the preset runs use this copy (written beside the results)."""
    drop = re.compile(r"^\s*(dt_safety|particle_element|plate_element_teeth)\s*=")
    text = "".join(l for l in open(FAULT_SCENE) if not drop.match(l))
    path = out / "fault" / "demo_for_presets.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _row(study, case, knob, value, h5, cmd, errors, detail):
    wall, steps, tris = cost(h5)
    out = []
    if not errors:
        errors = {"none": 0.0}
    for kind, e in errors.items():
        out.append({"study": study, "case": case, "knob": knob, "value": value,
                    "wall_s": round(wall, 3), "steps": steps, "triangles": tris,
                    "element_steps_per_s": round(tris * steps / wall) if wall > 0 else None,
                    "error": e, "error_kind": kind, "detail": detail,
                    "command": command_text(cmd)})
    return out


def command_text(cmd):
    """The command line as the CSVs keep it: `gouge ...`, paths relative to the repository."""
    return shlex.join(["gouge"] + [c.replace(str(ROOT) + "/", "") for c in cmd[1:]])


# ---------------------------------------------------------------- driver

PRESETS = ("draft", "standard", "reference", "paper")


def write_csv(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k) for k in COLUMNS})


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", action="append", help="studies to run (default: all); --list names them")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--smoke", action="store_true", help="the small variant of the test suite")
    ap.add_argument("--out", default="out/accuracy", help="results files")
    ap.add_argument("--csv-dir", default=None, help="where the CSVs go (default: --out)")
    ap.add_argument("--plots", action="store_true", help="also plot error against wall time")
    ap.add_argument("--table", action="store_true", help="print the CSVs of --csv-dir as markdown and stop")
    ap.add_argument("--replot", action="store_true", help="plot the CSVs of --csv-dir and stop")
    ap.add_argument("--presets", action="store_true", help="fault study: also run the presets")
    ap.add_argument("--reuse", action="store_true", help="keep finished runs of the same command")
    ap.add_argument("--lock", default=Runner.lock, help="lock file that serialises the runs")
    ap.add_argument("--gouge", default=str(ROOT / "build/release/gouge"))
    a = ap.parse_args(argv)
    studies = STUDIES if not a.smoke else SMOKE
    if a.list:
        print("\n".join(studies))
        return 0
    names = a.study or list(studies)
    unknown = [n for n in names if n not in studies]
    if unknown:
        print(f"unknown study {', '.join(unknown)}; studies: {', '.join(studies)}", file=sys.stderr)
        return 2
    out = pathlib.Path(a.out)
    csv_dir = pathlib.Path(a.csv_dir) if a.csv_dir else out
    if a.table:
        from tools.analysis.accuracy_plots import markdown_table
        print(markdown_table(csv_dir, a.study))
        return 0
    if a.replot:
        from tools.analysis.accuracy_plots import plot_all
        print("\n".join(str(p) for p in plot_all(csv_dir) if p))
        return 0
    runner = Runner(a.gouge, out, lock=a.lock, reuse=a.reuse)
    status = 0
    for n in names:
        rows = studies[n](runner, PRESETS) if (n == "fault" and a.presets) else studies[n](runner)
        write_csv(csv_dir / f"{n}.csv", rows)
        print(f"{n}: {len(rows)} rows -> {csv_dir / (n + '.csv')}", flush=True)
        if a.smoke:
            status |= check_smoke(n, rows)
    if a.plots:
        from tools.analysis.accuracy_plots import plot_all
        plot_all(csv_dir)
    return status


STUDIES = {"pwave": pwave_study, "hertz": hertz_study, "incline": incline_study,
           "restitution": restitution_study, "fault": fault_study}
# The small variant run by the test suite (CTest accuracy_cost_smoke): per study, one knob at
# a loose and a tight value (in that order), and the error the tight value must stay below.
SMOKE = {
    "pwave": lambda r: pwave_study(r, {"element_size": ["2.5 mm", "0.625 mm"]}),
    "hertz": lambda r: hertz_study(r, {"mesh_contact_size": ["1.0", "0.5"]}),
    "restitution": lambda r: restitution_study(r, {"element_size": ["2 mm", "0.5 mm"]}),
}
SMOKE_TOLERANCE = {"pwave": 0.01, "hertz": 0.05, "restitution": 1e-5}


def check_smoke(name, rows):
    """0 if, for every knob of the study, the error at the tight value is below the loose
    value's and below the study's tolerance; else 1, with a message."""
    status = 0
    for knob in dict.fromkeys(r["knob"] for r in rows):
        errs = [(r["value"], float(r["error"])) for r in rows if r["knob"] == knob]
        (loose, e0), (tight, e1) = errs[0], errs[-1]
        ok = e1 < e0 and e1 < SMOKE_TOLERANCE[name]
        print(f"{'ok' if ok else 'FAIL'}: {name} {knob}: error {e0:.3g} at {loose}, {e1:.3g} at {tight} "
              f"(must fall, and stay below {SMOKE_TOLERANCE[name]:g})", flush=True)
        status |= 0 if ok else 1
    return status


if __name__ == "__main__":
    sys.exit(main())
