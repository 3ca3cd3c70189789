# SPDX-License-Identifier: GPL-3.0-or-later
"""One run's numbers for the report (docs/physics.md section 6) over its analysis window: slips and
sticks, the stick slope of mu, the PDF modes and dVs, H, the stress and strain rates, G, couple
strengths. SI inside; `numbers` holds the table in the paper's units (mm, ms, mm/ms, kPa, MPa).
"""
import math
from dataclasses import dataclass, field

import numpy as np

from tools.analysis import stickslip as ss
from tools.analysis import units as u
from tools.analysis.runfile import window_start


@dataclass
class Settings:
    t_from: float = None        # s, window start; None: start of shearing + margin
    t_to: float = None          # s, window end; None: the last sample
    margin: float = 5e-3        # s, settling margin after the start of shearing
    min_drop: float = 0.005     # smallest drop of mu that counts as a slip
    merge_gap: int = 0          # non-falling steps allowed inside one slip
    vc_min: float = 1e-3        # m/s (= mm/ms): couple strengths counted as slip motion (paper)
    stick_trim: float = 0.0     # fraction of each stick dropped at both ends for the slope
    min_stick_samples: int = 3  # shorter stretches between slips are not sticks


@dataclass
class Analysis:
    run: object
    settings: Settings
    window_from: float = math.nan   # s
    window_to: float = math.nan     # s
    window_source: str = ""
    t: np.ndarray = None            # s, the window's samples
    mu: np.ndarray = None
    mean_vx: dict = field(default_factory=dict)   # plate -> per-step mean over sensors, m/s
    mean_ux: dict = field(default_factory=dict)   # plate -> per-step mean, m, from the window start
    vx: dict = field(default_factory=dict)        # plate -> (steps x sensors) m/s
    vc_slip: np.ndarray = None      # couple strengths >= vc_min, m/s
    slips: list = field(default_factory=list)
    sticks: list = field(default_factory=list)
    stick_fits: list = field(default_factory=list)   # (stick, slope 1/s, intercept)
    slip_vc: np.ndarray = None      # mean couple strength per slip, m/s
    slip_fit: tuple = None          # drop = slope * Vc + intercept (Vc in m/s), r
    modes: dict = field(default_factory=dict)     # plate -> m/s
    values: dict = field(default_factory=dict)    # SI scalars
    notes: list = field(default_factory=list)

    @property
    def empty(self):
        return self.t is None or self.t.size < 2


def _num(x, scale=1.0):
    """A table value: float in presentation units, None for unknown or not finite."""
    if x is None:
        return None
    x = float(x) * scale
    return x if math.isfinite(x) else None


def analyse(run, settings=None):
    """The analysis of one run (a tools.analysis.runfile.Run with params filled in)."""
    s = settings or Settings()
    a = Analysis(run=run, settings=s)
    a.notes.extend(run.notes)
    a.window_from, a.window_source = window_start(run, s.t_from, s.margin)
    a.window_to = s.t_to if s.t_to is not None else (float(run.t[-1]) if run.t.size else math.nan)
    keep = (run.t >= a.window_from) & (run.t <= a.window_to)
    P, V = run.params.get("P"), run.params.get("V")
    v = a.values
    v.update(P=P, V=V, E=run.params.get("E"), samples=int(keep.sum()),
             sensors=int(run.vx["upper"].shape[1]))
    if keep.sum() < 2:
        last = run.t[-1] * u.MS if run.t.size else math.nan
        a.notes.append(f"window empty: the run's samples end at {last:.6g} ms, the window starts at "
                       f"{a.window_from * u.MS:.6g} ms ({a.window_source}); give --from to analyse "
                       "an earlier part")
        return a
    a.t, a.mu = run.t[keep], run.mu[keep]
    for plate in ("upper", "lower"):
        a.vx[plate] = run.vx[plate][keep]
        a.mean_vx[plate] = a.vx[plate].mean(axis=1)
        if plate in run.ux:
            m = run.ux[plate][keep].mean(axis=1)
            a.mean_ux[plate] = m - m[0]

    # Slips and sticks from mu (paper, section 3.1 and Figure 2).
    a.slips = ss.detect_slips(a.mu, s.min_drop, s.merge_gap)
    a.sticks = ss.stick_phases(a.t.size, a.slips, s.min_stick_samples)
    slope, a.stick_fits = ss.stick_slope(a.t, a.mu, a.sticks, s.stick_trim)
    drops = np.array([sl.drop for sl in a.slips])
    bounded = sum(st.bounded for st in a.sticks)
    if not a.slips:
        a.notes.append(f"no slips found (no drop of mu >= {s.min_drop:g}; mu in the window from "
                       f"{a.mu.min():.4g} to {a.mu.max():.4g}); the stick slope is that of the whole window")
    elif bounded == 0:
        a.notes.append("no stick lies between two slips; the stick slope uses the stretches before "
                       "and after the slip")

    # Modes of the PDFs of all sensor x velocities (Figure 6a), dVs, H, rates, G (Eqs. 3-6).
    a.modes = {p: ss.mode(a.vx[p]) for p in ("upper", "lower")}
    dvs = a.modes["upper"] - a.modes["lower"]
    H = float(np.mean(run.thickness[keep])) if run.thickness is not None else math.nan
    strain = ss.strain_rate(dvs, H) if H > 0 else math.nan
    stress = ss.stress_rate(P, slope) if P is not None else math.nan
    G = stress / strain if strain and math.isfinite(strain) and math.isfinite(stress) else math.nan
    if dvs <= 0:
        a.notes.append("dVs <= 0: the upper plate's stick velocity is not above the lower's, G is "
                       "not meaningful")
    if P is None:
        a.notes.append("P unknown (give --P): no stress rate, G")

    # Couple strengths (Eq. 2), their slip part (Figure 4), per-slip means (Figure 5).
    vc = ss.couple_strength(a.vx["upper"], a.vx["lower"])
    a.vc_slip = np.sort(vc[vc >= s.vc_min])
    v["vc_median"] = float(np.median(a.vc_slip)) if a.vc_slip.size else math.nan
    a.slip_vc = ss.slip_couple(vc.mean(axis=1), a.slips)
    a.slip_fit = ss.linear_fit(a.slip_vc, drops)

    # Mean displacement rates (Figure 3a): upper about V, lower about 0.
    rate = {}
    for p in ("upper", "lower"):
        fit = ss.linear_fit(a.t, a.mean_ux[p]) if p in a.mean_ux else None
        rate[p] = fit[0] if fit else math.nan
    stick_mask = np.zeros(a.t.size, bool)
    for st in a.sticks:
        stick_mask[st.start:st.end + 1] = True
    v.update(slope=slope, dvs=dvs, H=H, strain_rate=strain, stress_rate=stress, G=G,
             drops=drops, bounded=bounded, vc_count=int(a.vc_slip.size), vc_total=int(vc.size),
             vc_max=float(vc.max()), rate=rate,
             stick_mean={p: float(a.mean_vx[p][stick_mask].mean()) if stick_mask.any() else math.nan
                         for p in ("upper", "lower")},
             vx_max={p: float(a.vx[p].max()) for p in ("upper", "lower")},
             vx_min={p: float(a.vx[p].min()) for p in ("upper", "lower")})
    return a


def numbers(a):
    """The run's row of the numbers table, in the paper's units (None: not measurable)."""
    v, s, run = a.values, a.settings, a.run
    P, V, E = v.get("P"), v.get("V"), v.get("E")
    half_v = 0.5 * V if V else None
    row = {
        "run": run.name, "file": run.path, "seed": run.seed,
        "P_kPa": _num(P, u.KPA), "V_mm_per_ms": _num(V, u.MM_PER_MS), "E_MPa": _num(E, u.MPA),
        "P_source": run.param_sources.get("P"), "V_source": run.param_sources.get("V"),
        "E_source": run.param_sources.get("E"),
        "window_from_ms": _num(a.window_from, u.MS), "window_to_ms": _num(a.window_to, u.MS),
        "window_source": a.window_source, "samples": v["samples"], "sensors_per_plate": v["sensors"],
        "mu_interface": run.interface, "min_drop": s.min_drop,
    }
    if a.empty:
        row["notes"] = "; ".join(a.notes)
        return row
    drops = v["drops"]
    fit = a.slip_fit
    row.update({
        "window_ms": _num(a.t[-1] - a.t[0], u.MS),
        "slips": len(a.slips),
        "slips_per_10ms": _num(10 * len(a.slips) / ((a.t[-1] - a.t[0]) * u.MS)) if a.t[-1] > a.t[0] else None,
        "drop_mean": _num(drops.mean()) if drops.size else None,
        "drop_max": _num(drops.max()) if drops.size else None,
        "sticks": len(a.sticks), "sticks_between_slips": v["bounded"],
        "stick_dmu_dt_per_ms": _num(v["slope"], u.PER_MS),
        "stress_rate_kPa_per_ms": _num(v["stress_rate"], u.KPA_PER_MS),
        "Vu_mode_mm_per_ms": _num(a.modes["upper"], u.MM_PER_MS),
        "Vl_mode_mm_per_ms": _num(a.modes["lower"], u.MM_PER_MS),
        "Vu_mode_over_half_V": _num(a.modes["upper"] / half_v) if half_v else None,
        "Vl_mode_over_half_V": _num(a.modes["lower"] / half_v) if half_v else None,
        "Vu_stick_mean_mm_per_ms": _num(v["stick_mean"]["upper"], u.MM_PER_MS),
        "Vl_stick_mean_mm_per_ms": _num(v["stick_mean"]["lower"], u.MM_PER_MS),
        "dVs_mm_per_ms": _num(v["dvs"], u.MM_PER_MS),
        "H_mm": _num(v["H"], u.MM),
        "strain_rate_per_ms": _num(v["strain_rate"], u.PER_MS),
        "G_MPa": _num(v["G"], u.MPA),
        "G_over_P": _num(v["G"] / P) if P else None,
        "vc_min_mm_per_ms": _num(s.vc_min, u.MM_PER_MS),
        "vc_slip_count": v["vc_count"],
        "vc_slip_fraction": _num(v["vc_count"] / v["vc_total"]) if v["vc_total"] else None,
        "vc_median_mm_per_ms": _num(v["vc_median"], u.MM_PER_MS),
        "vc_p90_mm_per_ms": _num(np.quantile(a.vc_slip, 0.9), u.MM_PER_MS) if a.vc_slip.size else None,
        "vc_max_mm_per_ms": _num(v["vc_max"], u.MM_PER_MS),
        "vc_max_over_V": _num(v["vc_max"] / V) if V else None,
        "vx_upper_max_mm_per_ms": _num(v["vx_max"]["upper"], u.MM_PER_MS),
        "vx_lower_min_mm_per_ms": _num(v["vx_min"]["lower"], u.MM_PER_MS),
        "drop_vs_vc_slope_ms_per_mm": _num(fit[0], 1 / u.MM_PER_MS) if fit else None,
        "drop_vs_vc_intercept": _num(fit[1]) if fit else None,
        "drop_vs_vc_r": _num(fit[2]) if fit else None,
        "upper_disp_rate_over_V": _num(v["rate"]["upper"] / V) if V else None,
        "lower_disp_rate_over_V": _num(v["rate"]["lower"] / V) if V else None,
        "notes": "; ".join(a.notes),
    })
    return row


SLIP_COLUMNS = ("run", "slip", "t_start_ms", "t_end_ms", "mu_start", "mu_end", "drop", "mean_vc_mm_per_ms")


def slip_rows(a):
    """One row per slip: its times, mu before and after, drop and mean couple strength."""
    out = []
    for k, sl in enumerate(a.slips):
        out.append({"run": a.run.name, "slip": k, "t_start_ms": _num(a.t[sl.start], u.MS),
                    "t_end_ms": _num(a.t[sl.end], u.MS), "mu_start": _num(a.mu[sl.start]),
                    "mu_end": _num(a.mu[sl.end]), "drop": _num(sl.drop),
                    "mean_vc_mm_per_ms": _num(a.slip_vc[k], u.MM_PER_MS)})
    return out
