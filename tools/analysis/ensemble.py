# SPDX-License-Identifier: GPL-3.0-or-later
"""Several runs of one point (the same P, V and E, different packing seeds) taken together.

A single short run of a granular fault is one sample of a chaotic system (docs/accuracy-cost.md:
two runs 1 % apart in dt differ as much as any two settings). So the report also gives, per
point, the mean and spread of each run's numbers, and per parameter group the trend of a number
with the parameter as a power law: the least-squares slope b of log(value) against
log(parameter) over every run of the group (each run one sample), with its standard error.

    value ~ parameter^b,   b +- se(b) from the residuals of the fit (n - 2 degrees of freedom)

A trend is called "rises" or "falls" only when |b| > 2 se(b); otherwise "flat within 2 se".

The paper's findings as exponents (its abstract and section 4.3): the slip couple strengths are
proportional to P (b = 1, Figure 8a), not distinctly changed by V (b = 0), inversely
proportional to sqrt(E) (b = -0.5, Figure 8b); G is proportional to P (b = 1, Figure 8c) and
changes little with V and E (b = 0: under 10 % over x10 in V, about +10 % over x80 in E). A
trend is compared with the paper's exponent b_p (`compare`):
- "agrees": |b - b_p| <= 2 se and 2 se <= 0.5, the spacing of the paper's claims (0, +-0.5, 1);
- "differs": |b - b_p| > 2 se;
- "not yet measurable": |b - b_p| <= 2 se but 2 se > 0.5, too wide to tell the claims apart.
"""
import math

import numpy as np

# The per-run numbers (tools.analysis.analyse.numbers keys) summarised per point.
POINT_VALUES = ("slips_per_10ms", "drop_mean", "stick_dmu_dt_per_ms", "Vu_mode_over_half_V",
                "Vl_mode_over_half_V", "dVs_mm_per_ms", "H_mm", "G_MPa", "G_over_P",
                "vc_median_mm_per_ms", "vc_p90_mm_per_ms", "vc_max_mm_per_ms", "vc_max_over_V")

# The numbers whose trend with P, V and E the paper states (docs/physics.md section 6).
TREND_VALUES = ("vc_median_mm_per_ms", "vc_p90_mm_per_ms", "vc_max_mm_per_ms", "G_MPa",
                "dVs_mm_per_ms", "slips_per_10ms")

PARAMS = (("P", "P_kPa"), ("V", "V_mm_per_ms"), ("E", "E_MPa"))

# (group, value) -> (the paper's exponent, what the paper says).
_VC = ("vc_median_mm_per_ms", "vc_p90_mm_per_ms", "vc_max_mm_per_ms")
PAPER = {**{("P", v): (1.0, "slip velocities proportional to P (Figure 8a)") for v in _VC},
         **{("V", v): (0.0, "no distinct influence of V on slip velocities (Figure 4b)") for v in _VC},
         **{("E", v): (-0.5, "slip velocities ~ 1/sqrt(E) (Figure 8b)") for v in _VC},
         ("P", "G_MPa"): (1.0, "G proportional to P (Figure 8c)"),
         ("V", "G_MPa"): (0.0, "G changes under 10 % over x10 in V"),
         ("E", "G_MPa"): (0.0, "G rises about 10 % over x80 in E")}
RESOLUTION = 0.5   # the spacing of the paper's exponents: 2 se must be below it to tell them apart


def _key(row):
    vals = [row.get(k) for _, k in PARAMS]
    if any(v is None for v in vals):
        return None
    return tuple(float(f"{v:.9g}") for v in vals)


def points(rows):
    """Point (P kPa, V mm/ms, E MPa) -> the rows of its runs, in the order given. Rows without
    all three parameters or with an empty window are left out."""
    out = {}
    for r in rows:
        k = _key(r)
        if k is not None and r.get("samples", 0) >= 2:
            out.setdefault(k, []).append(r)
    return out


def _finite(xs):
    return [float(x) for x in xs if x is not None and math.isfinite(float(x))]


def summary(xs):
    """(mean, sample standard deviation, count) of the finite values; std None below 2."""
    xs = _finite(xs)
    if not xs:
        return None, None, 0
    mean = float(np.mean(xs))
    std = float(np.std(xs, ddof=1)) if len(xs) > 1 else None
    return mean, std, len(xs)


def point_rows(rows):
    """One row per point: its runs and seeds, total window, and for each of POINT_VALUES the
    mean, standard deviation and count over its runs (`KEY_mean`, `KEY_std`, `KEY_n`)."""
    out = []
    for (P, V, E), members in points(rows).items():
        row = {"P_kPa": P, "V_mm_per_ms": V, "E_MPa": E, "runs": len(members),
               "names": " ".join(str(r["run"]) for r in members),
               "seeds": " ".join(str(r.get("seed", "?")) for r in members),
               "window_ms_total": sum(_finite(r.get("window_ms") for r in members)),
               "slips_total": sum(int(r.get("slips") or 0) for r in members)}
        for k in POINT_VALUES:
            row[f"{k}_mean"], row[f"{k}_std"], row[f"{k}_n"] = summary(r.get(k) for r in members)
        out.append(row)
    return out


def power_fit(x, y):
    """Least-squares fit of log y = a + b log x over the pairs with x, y > 0.
    Returns (b, se(b), n pairs, distinct x, a); b and a None with fewer than 2 distinct x, se
    None below 3 pairs."""
    pairs = [(float(a), float(b)) for a, b in zip(x, y)
             if a is not None and b is not None and float(a) > 0 and float(b) > 0
             and math.isfinite(float(a)) and math.isfinite(float(b))]
    n, distinct = len(pairs), len({p[0] for p in pairs})
    if distinct < 2:
        return None, None, n, distinct, None
    lx = np.log([p[0] for p in pairs])
    ly = np.log([p[1] for p in pairs])
    dx = lx - lx.mean()
    sxx = float(dx @ dx)
    b = float(dx @ (ly - ly.mean())) / sxx
    a = float(ly.mean() - b * lx.mean())
    if n < 3:
        return b, None, n, distinct, a
    resid = ly - ly.mean() - b * dx
    se = math.sqrt(float(resid @ resid) / (n - 2) / sxx)
    return b, se, n, distinct, a


def verdict(b, se):
    if b is None:
        return "not measurable"
    if se is None:
        return "no error estimate"
    if b - 2 * se > 0:
        return "rises"
    if b + 2 * se < 0:
        return "falls"
    return "flat within 2 se"


def compare(b, se, b_paper):
    """Our exponent b +- se against the paper's b_paper (module docstring)."""
    if b is None or se is None:
        return "not measurable"
    if abs(b - b_paper) > 2 * se:
        return "differs"
    return "agrees" if 2 * se <= RESOLUTION else "not yet measurable"


def parameter_groups(items, point):
    """The paper's parameter groups among runs (rows here, analyses in the figures): for each of
    P, V and E, the runs that share the other two and have at least two values of this one.
    `point(item)` gives a run's (P, V, E), rounded so that equal values compare equal, or None
    to leave it out. Returns [(parameter, the other two values, runs in the order given)]; a
    run can be in several groups."""
    keyed = [(k, it) for k, it in ((point(it), it) for it in items) if k is not None]
    out = []
    for i, (name, _) in enumerate(PARAMS):
        clusters = {}
        for k, it in keyed:
            clusters.setdefault(k[:i] + k[i + 1:], []).append((k[i], it))
        for fixed, members in clusters.items():
            if len({x for x, _ in members}) > 1:
                out.append((name, fixed, [it for _, it in members]))
    return out


def groups(rows):
    """parameter_groups of table rows (empty windows left out): (parameter, its rows key, the
    other two values, rows)."""
    cols = dict(PARAMS)
    usable = [r for r in rows if r.get("samples", 0) >= 2]
    return [(name, cols[name], fixed, members)
            for name, fixed, members in parameter_groups(usable, _key)]


def trend_rows(rows, values=TREND_VALUES):
    """One row per (group, value): the power-law exponent b of the value with the group's
    parameter over all its runs, se(b), the runs and points used, and the verdict."""
    out = []
    for name, col, sub, members in groups(rows):
        for v in values:
            b, se, n, distinct, _ = power_fit([m[col] for m in members], [m.get(v) for m in members])
            fixed = ", ".join(f"{n} = {x:g}" for (n, c), x in zip([q for q in PARAMS if q[1] != col], sub))
            paper = PAPER.get((name, v))
            out.append({"group": name, "fixed": fixed, "value": v,
                        "exponent": b, "exponent_se": se, "runs": n, "points": distinct,
                        "verdict": verdict(b, se),
                        "paper_exponent": paper[0] if paper else None,
                        "paper": paper[1] if paper else None,
                        "against_paper": compare(b, se, paper[0]) if paper else None})
    return out
