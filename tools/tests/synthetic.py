# SPDX-License-Identifier: GPL-3.0-or-later
"""Synthetic fault runs in the engine's HDF5 layout (README "Output") with known answers: a
sawtooth mu with a set stick slope and set drops, stick velocities drawn around set modes, slip
couple strengths with a set mean per slip, a set gouge thickness. Junk before the window (a
large fake slip, fast sensors, another thickness) catches a wrong window.
"""
from dataclasses import dataclass, field

import h5py
import numpy as np

SCENE = """[[material]]
name = "plate"
density = "1150 kg/m^3"
young = "{young}"
poisson = 0.49

[fault]
normal_load = "{scene_load}"
shear_velocity = "{velocity}"
"""


@dataclass
class Truth:
    """The constructed values (SI) the analysis must find."""
    P: float = 20e3                 # Pa: set by a --set in the stored command line
    scene_P: float = 28e3           # Pa: what the scene text says (must be overridden)
    V: float = 5e-4                 # m/s
    E: float = 2.5e6                # Pa
    dt: float = 1e-3                # s between output samples
    t_shear: float = 0.0205         # s, stage_begin_shearing (the window starts between samples)
    margin: float = 5e-3            # s, the report's default
    samples: int = 2400
    sensors: int = 20
    slope: float = 0.4              # 1/s: dmu/dt during sticks (4e-4 per ms)
    mu0: float = 0.30
    slip_every: int = 300           # samples between slip starts
    fall: int = 2                   # samples a fall lasts
    drops: list = field(default_factory=lambda: [0.06, 0.10, 0.08, 0.12, 0.07, 0.09, 0.11])
    fit_slope: float = 4.0          # drop = fit_slope * mean Vc + fit_intercept (Vc in m/s)
    fit_intercept: float = 0.02
    vu: float = 2.6e-4              # m/s, stick mode of the upper plate
    vl: float = 2.4e-4              # m/s, of the lower plate
    sigma_v: float = 5e-6           # m/s, spread of the stick velocities
    H: float = 11.7e-3              # m, gouge thickness in the window
    mu_noise: float = 1e-4
    seed: int = 7

    @property
    def window_from(self):
        return self.t_shear + self.margin

    @property
    def mean_vc(self):
        """Mean couple strength per slip (m/s), from the set linear relation."""
        return [(d - self.fit_intercept) / self.fit_slope for d in self.drops]

    @property
    def dvs(self):
        return self.vu - self.vl

    @property
    def G(self):
        return self.P * self.slope / (self.dvs / self.H)


def series(truth):
    """The arrays of a synthetic run: t, mu, vx/ux per plate, thickness, the slip sample ranges
    (start, end) within the window, and the couple strengths >= 1e-3 m/s that were set."""
    tr = truth
    rng = np.random.default_rng(tr.seed)
    n, ns = tr.samples, tr.sensors
    t = np.arange(n) * tr.dt
    w0 = int(np.searchsorted(t, tr.window_from))
    mu = np.zeros(n)
    vu = rng.normal(tr.vu, tr.sigma_v, (n, ns))
    vl = rng.normal(tr.vl, tr.sigma_v, (n, ns))
    slips, big = [], []
    starts = [w0 + 150 + k * tr.slip_every for k in range(len(tr.drops))]
    assert not starts or starts[-1] + tr.fall < n - 50
    mu[w0] = tr.mu0
    k = 0
    i = w0 + 1
    while i < n:
        if k < len(starts) and i == starts[k] + 1:
            s = starts[k]
            for j in range(1, tr.fall + 1):
                mu[s + j] = mu[s] - tr.drops[k] * j / tr.fall
            # Slip samples s..s+fall: the plates lurch apart, Vc per sensor exponential above
            # 1e-3 m/s, scaled so that its mean over the sensors is the set mean_vc exactly.
            for j in range(s, s + tr.fall + 1):
                e = rng.exponential(1.0, ns)
                c = 1e-3 + e * (tr.mean_vc[k] - 1e-3) / e.mean()
                vu[j] = 0.5 * tr.V + c
                vl[j] = 0.5 * tr.V - c
                big.append(c)
            slips.append((s - w0, s + tr.fall - w0))
            i = s + tr.fall + 1
            k += 1
            continue
        mu[i] = mu[i - 1] + tr.slope * tr.dt
        i += 1
    mu[w0:] += rng.normal(0, tr.mu_noise, n - w0)
    # Before the window: consolidation junk that a wrong window would pick up.
    mu[:w0] = np.where(np.arange(w0) < w0 // 2, 0.5, 0.1)
    vu[:w0] = rng.normal(3e-3, 1e-3, (w0, ns))
    vl[:w0] = rng.normal(-3e-3, 1e-3, (w0, ns))
    thickness = np.where(t < tr.window_from, 20e-3, tr.H)
    ux = {"upper": np.outer(tr.V * t, np.ones(ns)) + rng.normal(0, 1e-9, (n, ns)),
          "lower": rng.normal(0, 1e-9, (n, ns))}
    return dict(t=t, mu=mu, vx={"upper": vu, "lower": vl}, ux=ux, thickness=thickness,
                slips=slips, vc_big=np.concatenate(big) if big else np.zeros(0), w0=w0)


def write_run(path, truth=None, stages=True, omit=(), command_line=None):
    """Writes a synthetic run file; returns (truth, series). `omit`: dataset paths left out.
    `stages`: store stage_begin_* in /meta (a run that finished); without, the window falls
    back to the fault's shear_start."""
    tr = truth or Truth()
    s = series(tr)

    def put(f, name, data, units):
        if name.strip("/") in omit:
            return
        f[name] = data
        f[name].attrs["units"] = units

    with h5py.File(path, "w") as f:
        put(f, "time", s["t"], "s")
        put(f, "step", np.arange(s["t"].size), "1")
        for plate in ("upper", "lower"):
            put(f, f"sensors/{plate}/vx", s["vx"][plate], "m/s")
            put(f, f"sensors/{plate}/vy", np.zeros_like(s["vx"][plate]), "m/s")
            put(f, f"sensors/{plate}/ux", s["ux"][plate], "m")
            put(f, f"sensors/{plate}/uy", np.zeros_like(s["ux"][plate]), "m")
            put(f, f"interface/{plate}/mu", s["mu"], "1")
            put(f, f"interface/{plate}/fy", np.full(s["t"].size, 1.0), "N/m")
            put(f, f"interface/{plate}/fx", -s["mu"], "N/m")
        put(f, "fault/thickness", s["thickness"], "m")
        meta = f.create_group("meta")
        meta.create_dataset("scene", data=SCENE.format(young=f"{tr.E / 1e6:g} MPa",
                                                       scene_load=f"{tr.scene_P / 1e3:g} kPa",
                                                       velocity=f"{tr.V:g} m/s"),
                            dtype=h5py.string_dtype())
        meta.attrs["command_line"] = command_line or (
            "build/release/gouge run scenarios/fault/reduced.toml -o x.h5 --threads 2 "
            f"--set fault.normal_load={tr.P / 1e3:g} kPa --set run.end_time=2.4")
        meta.attrs["dt"] = 1e-8
        if stages:
            meta.attrs["stage_begin_consolidation"] = 0.0
            meta.attrs["stage_begin_shearing"] = tr.t_shear
    return tr, s
