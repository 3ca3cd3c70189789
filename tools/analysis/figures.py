# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's figures (2, 3a, 4-8) drawn from tools.analysis.analyse results with matplotlib
(Agg), in the paper's units: ms, mm, mm/ms, kPa, MPa. Upper plate blue, lower red, as in the
paper. Each function writes one PNG and returns its path.
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

from tools.analysis import stickslip as ss  # noqa: E402
from tools.analysis.ensemble import parameter_groups, power_fit  # noqa: E402
from tools.analysis import units as u  # noqa: E402

UPPER, LOWER, GUIDE = "tab:blue", "tab:red", "tab:green"
PARAM = {"P": ("P", "kPa", u.KPA), "V": ("V", "mm/ms", u.MM_PER_MS), "E": ("E", "MPa", u.MPA)}


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _empty(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, wrap=True)
    ax.set_xticks([])
    ax.set_yticks([])


def _no_data(path, title, text):
    fig, ax = plt.subplots(figsize=(6, 3))
    ax.set_title(title)
    _empty(ax, text)
    return _save(fig, path)


def param_label(a, key):
    name, unit, scale = PARAM[key]
    value = a.values.get(key)
    return f"{name} = {value * scale:.3g} {unit}" if value is not None else f"{name} unknown"


def groups(analyses):
    """The paper's parameter groups found among the runs: for each of P, V and E, runs that
    share the other two and differ in it (a run can be in several), ordered by it; with none,
    one group "all"."""
    def point(a):
        vals = [a.values.get(k) for k in ("P", "V", "E")]
        return None if any(x is None for x in vals) else tuple(float(f"{x:.9g}") for x in vals)

    out = [(key, sorted(members, key=lambda a: a.values[key]))
           for key, _, members in parameter_groups(analyses, point)]
    return out or [("all", list(analyses))]


def _label(a, key):
    return a.run.name if key == "all" else param_label(a, key)


def _by_point(members, key):
    """The members pooled by their value of `key` (seeds of one point together), in order:
    [(label, [analyses])]; the label counts the runs when there are several."""
    pools = {}
    for a in members:
        v = a.values.get(key) if key != "all" else a.run.name
        k = float(f"{v:.9g}") if isinstance(v, float) else v
        pools.setdefault(k, []).append(a)
    out = []
    for runs in pools.values():
        label = _label(runs[0], key)
        out.append((label + (f" ({len(runs)} runs)" if len(runs) > 1 else ""), runs))
    return out


def _pooled_vc(runs, scale=lambda a: 1.0):
    parts = [a.vc_slip * u.MM_PER_MS * scale(a) for a in runs if a.vc_slip is not None and a.vc_slip.size]
    return np.concatenate(parts) if parts else np.zeros(0)


def _stick_window(a):
    """The longest stick (bounded ones first) as a sample range, or None."""
    if not a.sticks:
        return None
    pool = [s for s in a.sticks if s.bounded] or a.sticks
    return max(pool, key=lambda s: s.end - s.start)


def fig2(a, path):
    """Figure 2: mean x velocity per plate over time with mu below; inset: the longest stick,
    where the upper plate's mean runs slightly above the lower's, near V/2."""
    title = f"{a.run.name}: mean sensor x velocity and mu (Figure 2)"
    if a.empty:
        return _no_data(path, title, "no samples in the analysis window")
    t = a.t * u.MS
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(10, 6.5))
    ax1.plot(t, a.mean_vx["upper"] * u.MM_PER_MS, color=UPPER, lw=0.7, label="upper plate sensors")
    ax1.plot(t, a.mean_vx["lower"] * u.MM_PER_MS, color=LOWER, lw=0.7, label="lower plate sensors")
    ax1.set_ylabel("mean x velocity (mm/ms)")
    ax1.legend(loc="lower left", fontsize=8)
    ax1.set_title(title)
    st = _stick_window(a)
    if st is not None and st.end > st.start:
        ins = ax1.inset_axes([0.62, 0.58, 0.36, 0.38])
        sl = slice(st.start, st.end + 1)
        vu, vl = a.mean_vx["upper"][sl] * u.MM_PER_MS, a.mean_vx["lower"][sl] * u.MM_PER_MS
        ins.plot(t[sl], vu, color=UPPER, lw=0.8)
        ins.plot(t[sl], vl, color=LOWER, lw=0.8)
        V = a.values.get("V")
        if V:
            ins.axhline(0.5 * V * u.MM_PER_MS, color="k", ls="--", lw=0.7, label="V/2")
            ins.legend(fontsize=7, loc="upper left")
        both = np.concatenate([vu, vl])
        lo, hi = np.percentile(both, [5, 95])
        pad = 0.5 * (hi - lo) or abs(hi) * 0.1 or 1e-6
        ins.set_ylim(lo - pad, hi + pad)
        dv = float(np.mean(vu - vl))
        ins.set_title(f"longest stick: mean Vu - Vl = {dv:.3g} mm/ms", fontsize=7)
        ins.tick_params(labelsize=6)
    ax2.plot(t, a.mu, color="k", lw=0.7)
    for stick, slope, icpt in a.stick_fits:
        tt = a.t[[stick.start, stick.end]]
        ax2.plot(tt * u.MS, slope * tt + icpt, color=GUIDE, lw=1.4)
    for s in a.slips:
        ax2.axvspan(t[s.start], t[s.end], color="0.85", lw=0)
    ax2.set_ylabel(f"mu ({a.run.interface} interface)")
    ax2.set_xlabel("time (ms)")
    ax2.yaxis.set_label_position("right")
    ax2.yaxis.tick_right()
    return _save(fig, path)


def fig3a(a, path):
    """Figure 3a: mean x displacement per plate from the window start, with 0 and V/2 guides."""
    title = f"{a.run.name}: mean sensor x displacement (Figure 3a)"
    if a.empty or not a.mean_ux:
        return _no_data(path, title, "no displacement samples in the analysis window")
    t = a.t * u.MS
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, a.mean_ux["upper"] * u.MM, color=UPPER, lw=0.8, label="upper plate sensors")
    ax.plot(t, a.mean_ux["lower"] * u.MM, color=LOWER, lw=0.8, label="lower plate sensors")
    ax.axhline(0.0, color=GUIDE, ls=":", lw=1.2, label="velocity 0")
    V = a.values.get("V")
    if V:
        ax.plot(t, 0.5 * V * (a.t - a.t[0]) * u.MM, color=GUIDE, ls=":", lw=1.8, label="velocity V/2")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("mean x displacement since window start (mm)")
    ax.set_title(title)
    ax.legend(fontsize=8)
    return _save(fig, path)


def fig6a(a, path):
    """Figure 6a: PDFs of all sensor x velocities per plate (log density), maximum and minimum
    marked; inset: the peak with the modes Vu', Vl' and V/2."""
    title = f"{a.run.name}: PDFs of all sensor x velocities (Figure 6a)"
    if a.empty:
        return _no_data(path, title, "no samples in the analysis window")
    fig, ax = plt.subplots(figsize=(8, 5))
    lo = min(a.vx["upper"].min(), a.vx["lower"].min()) * u.MM_PER_MS
    hi = max(a.vx["upper"].max(), a.vx["lower"].max()) * u.MM_PER_MS
    if hi <= lo:
        hi = lo + 1e-9
    for plate, c in (("upper", UPPER), ("lower", LOWER)):
        v = a.vx[plate] * u.MM_PER_MS
        x, d = ss.pdf(v, lo, hi, bins=300)
        ax.semilogy(x, np.where(d > 0, d, np.nan), color=c, lw=0.8, label=f"{plate} plate")
        for ext in (v.min(), v.max()):
            ax.plot([ext], [d[d > 0].min() if (d > 0).any() else 1], "o", color=c, ms=4)
    ax.set_xlabel("x velocity (mm/ms)")
    ax.set_ylabel("probability density (ms/mm)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    mu_, ml_ = a.modes["upper"] * u.MM_PER_MS, a.modes["lower"] * u.MM_PER_MS
    if math.isfinite(mu_) and math.isfinite(ml_):
        w = min(ss.shortest_half(a.vx[p]) for p in ("upper", "lower")) * u.MM_PER_MS
        zlo, zhi = min(mu_, ml_), max(mu_, ml_)
        pad = 3 * w or 0.5 * (zhi - zlo) or 1e-9
        ins = ax.inset_axes([0.6, 0.55, 0.38, 0.4])
        for plate, c, m in (("upper", UPPER, mu_), ("lower", LOWER, ml_)):
            x, d = ss.pdf(a.vx[plate] * u.MM_PER_MS, zlo - pad, zhi + pad, bins=120)
            ins.plot(x, d, color=c, lw=0.8)
            ins.axvline(m, color=c, ls="--", lw=0.8)
        V = a.values.get("V")
        if V:
            ins.axvline(0.5 * V * u.MM_PER_MS, color="k", ls=":", lw=0.8)
        ins.set_title(f"modes Vu' = {mu_:.4g}, Vl' = {ml_:.4g}"
                      + (f", V/2 = {0.5 * V * u.MM_PER_MS:.3g}" if V else "") + " mm/ms", fontsize=7)
        ins.tick_params(labelsize=6)
    return _save(fig, path)


def _panels(n, width=5.0, height=4.0):
    fig, axes = plt.subplots(1, n, figsize=(width * n, height), squeeze=False)
    return fig, list(axes[0])


def fig4(analyses, path, vc_min):
    """Figure 4: CCDFs of the couple strengths >= vc_min, one panel per parameter group."""
    gs = groups(analyses)
    fig, axes = _panels(len(gs))
    for ax, (key, members) in zip(axes, gs):
        any_curve = False
        for label, runs in _by_point(members, key):
            vc = _pooled_vc(runs)
            if vc.size:
                x, p = ss.ccdf(vc)
                ax.loglog(x, p, lw=1, label=label)
                any_curve = True
        if not any_curve:
            _empty(ax, f"no couple strength >= {vc_min * u.MM_PER_MS:g} mm/ms")
        else:
            ax.legend(fontsize=7)
        ax.set_xlabel("couple strength Vc (mm/ms)")
        ax.set_ylabel("CCDF  P(Vc' >= Vc)")
        ax.set_title(f"Figure 4: {key} group" if key != "all" else "Figure 4")
    return _save(fig, path)


def fig5(analyses, path):
    """Figure 5: friction drop against mean couple strength per slip, with linear fits."""
    gs = groups(analyses)
    fig, axes = _panels(len(gs))
    for ax, (key, members) in zip(axes, gs):
        any_point = False
        for label, runs in _by_point(members, key):
            runs = [a for a in runs if a.slips]
            if not runs:
                continue
            x = np.concatenate([a.slip_vc * u.MM_PER_MS for a in runs])
            y = np.array([s.drop for a in runs for s in a.slips])
            pts = ax.plot(x, y, "o", ms=3, label=label)
            fit = ss.linear_fit(x, y)
            if fit:
                xs = np.array([x.min(), x.max()])
                ax.plot(xs, fit[0] * xs + fit[1], color=pts[0].get_color(), lw=1)
            any_point = True
        if not any_point:
            _empty(ax, "no slips found")
        else:
            ax.legend(fontsize=7)
        ax.set_xlabel("mean couple strength per slip (mm/ms)")
        ax.set_ylabel("friction drop")
        ax.set_title(f"Figure 5: {key} group" if key != "all" else "Figure 5")
    return _save(fig, path)


def _versus(analyses, path, value, ylabel, fig_name, loglog=False):
    """One value per run against the group's parameter (categorical by run when no group).
    Where a point has several runs (seeds), each run is a grey dot and the point's mean a black
    one with the runs' standard deviation as its bar. With `loglog`, the power law fitted over
    all runs (tools.analysis.ensemble.power_fit) is drawn and its exponent given."""
    gs = groups(analyses)
    fig, axes = _panels(len(gs), 4.5, 3.8)
    for ax, (key, members) in zip(axes, gs):
        pools = _by_point(members, key)
        if key == "all":
            xs = list(range(len(pools)))
            ax.set_xticks(xs, [label for label, _ in pools], rotation=30, fontsize=7)
        else:
            name, unit, scale = PARAM[key]
            xs = [runs[0].values[key] * scale for _, runs in pools]
            ax.set_xlabel(f"{name} ({unit})")
            if key in ("V", "E"):
                ax.set_xscale("log")
        means, every = [], []
        for x, (_, runs) in zip(xs, pools):
            ys = [y for y in (value(a) for a in runs) if y is not None and math.isfinite(y)]
            every += [(x, y) for y in ys]
            if ys:
                means.append((x, float(np.mean(ys)), float(np.std(ys, ddof=1)) if len(ys) > 1 else 0.0))
        if means:
            if len(every) > len(means):
                ax.plot(*zip(*every), "o", color="0.6", ms=3, label="runs")
            mx, my, ms = zip(*means)
            ax.errorbar(mx, my, yerr=ms, fmt="o-" if not loglog else "o", color="k", ms=5, capsize=3,
                        label="mean +- std" if len(every) > len(means) else None)
            if loglog and any(y > 0 for y in my) and all(x > 0 for x in mx):
                ax.set_xscale("log")
                ax.set_yscale("log")
                for axis in (ax.xaxis, ax.yaxis):   # ticks at 1, 2, 5 x 10^n, plain numbers
                    axis.set_major_locator(matplotlib.ticker.LogLocator(10, subs=(1.0, 2.0, 5.0)))
                    axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
                    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
                b, se, _, _, a0 = power_fit(*zip(*every))
                if b is not None:
                    xx = np.array([min(mx), max(mx)])
                    ax.plot(xx, np.exp(a0) * xx ** b, "--", color="tab:green", lw=1,
                            label=f"~ {key}^({b:.2f}" + (f" +- {se:.2f})" if se else ")"))
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=7)
        else:
            _empty(ax, "not measurable")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{fig_name}: {key} group" if key != "all" else fig_name)
    return _save(fig, path)


def fig6b(analyses, path):
    """Figure 6b-d: dVs = Vu' - Vl' per run against the group's parameter."""
    return _versus(analyses, path, lambda a: a.values.get("dvs", math.nan) * u.MM_PER_MS,
                   "dVs (mm/ms)", "Figure 6b-d")


def fig7(analyses, path):
    """Figure 7: effective shear modulus G per run against the group's parameter."""
    return _versus(analyses, path, lambda a: a.values.get("G", math.nan) * u.MPA, "G (MPa)", "Figure 7")


def fig_vc_trend(analyses, path):
    """Median slip couple strength per run against the group's parameter, log-log, with the
    power law fitted over all runs (the paper's Vc trends with P, V and E)."""
    return _versus(analyses, path, lambda a: a.values.get("vc_median", math.nan) * u.MM_PER_MS,
                   "median slip Vc (mm/ms)", "Vc trend", loglog=True)


def fig_g_trend(analyses, path):
    """G per run against the group's parameter, log-log, with the fitted power law."""
    return _versus(analyses, path, lambda a: a.values.get("G", math.nan) * u.MPA, "G (MPa)",
                   "G trend", loglog=True)


def fig8(analyses, path):
    """Figure 8: (a) CCDF of Vc / P across P, (b) CCDF of Vc sqrt(E) across E, (c) G / P
    across P. Each panel uses its parameter's group, or all runs when there is none."""
    gs = dict((k, m) for k, m in groups(analyses) if k != "all")
    fig, (ax_a, ax_b, ax_c) = _panels(3, 4.8, 4.0)
    for ax, key, scale, xlabel in ((ax_a, "P", lambda a: 1 / (a.values["P"] * u.KPA), "Vc / P (mm/ms/kPa)"),
                                   (ax_b, "E", lambda a: math.sqrt(a.values["E"] * u.MPA),
                                    "Vc sqrt(E) (mm/ms MPa^0.5)")):
        members = [a for a in gs.get(key, analyses) if a.values.get(key) is not None]
        drawn = False
        for label, runs in _by_point(members, key):
            vc = _pooled_vc(runs, scale)
            if not vc.size:
                continue
            x, p = ss.ccdf(vc)
            ax.loglog(x, p, lw=1, label=label)
            drawn = True
        if drawn:
            ax.legend(fontsize=7)
        else:
            _empty(ax, f"no runs with {key} and slip couple strengths")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("CCDF")
        ax.set_title(f"Figure 8{'a' if key == 'P' else 'b'}: across {key}")
    members = [a for a in gs.get("P", analyses) if a.values.get("P")]
    pts = [(a.values["P"] * u.KPA, a.values.get("G", math.nan) / a.values["P"]) for a in members]
    pts = [(x, y) for x, y in pts if math.isfinite(y)]
    if pts:
        xs = sorted({x for x, _ in pts})
        means = [float(np.mean([y for x2, y in pts if x2 == x])) for x in xs]
        if len(pts) > len(xs):
            ax_c.plot(*zip(*pts), "o", color="0.6", ms=3)
        ax_c.plot(xs, means, "o-", color="k", ms=5)
    else:
        _empty(ax_c, "G not measurable")
    ax_c.set_xlabel("P (kPa)")
    ax_c.set_ylabel("G / P")
    ax_c.set_title("Figure 8c: G / P across P")
    return _save(fig, path)
