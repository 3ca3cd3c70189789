# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's analysis (Gao et al., sections 3.2-3.3) as pure functions of arrays: slips from
drops of mu, stick phases, couple strengths and their CCDF, PDF modes, the stress and strain
rates and the effective shear modulus G. No files, no plotting; units are the caller's, used
consistently (tools.analysis.analyse passes SI).
"""
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Slip:
    """A slip: mu falls at every sample from `start` to `end` (sample indices, start < end)."""
    start: int
    end: int
    drop: float  # mu[start] - mu[end] > 0


@dataclass(frozen=True)
class Stick:
    """A stick phase: samples start..end inclusive, no slip sample among them. `bounded`: it
    lies between two slips (the window's first and last stretches are not bounded: they may
    begin or end mid-stick)."""
    start: int
    end: int
    bounded: bool


def detect_slips(mu, min_drop, merge_gap=0):
    """Slips from drops of the macroscopic friction coefficient mu (one value per output step).

    A slip is a maximal run of consecutive falling steps (mu[k+1] < mu[k]) whose total fall
    mu[start] - mu[end] is at least `min_drop`. Runs separated by at most `merge_gap` non-falling
    steps are joined first (0: the literal definition; 1 or 2 tolerate a one-sample rebound in a
    noisy fall). Returns the slips in time order.
    """
    mu = np.asarray(mu, dtype=float)
    if mu.size < 2:
        return []
    falling = np.diff(mu) < 0
    edges = np.diff(np.concatenate(([0], falling.astype(np.int8), [0])))
    starts = list(np.flatnonzero(edges == 1))   # first falling step k: mu[k+1] < mu[k]
    ends = list(np.flatnonzero(edges == -1))    # one past the last falling step: sample index
    runs = []
    for s, e in zip(starts, ends):
        if runs and s - runs[-1][1] <= merge_gap:
            runs[-1][1] = e
        else:
            runs.append([s, e])
    out = []
    for s, e in runs:
        drop = mu[s] - mu[e]
        if drop >= min_drop:
            out.append(Slip(int(s), int(e), float(drop)))
    return out


def stick_phases(n, slips, min_samples=3):
    """The stick phases of a window of n samples around the given slips: the samples strictly
    between consecutive slips (bounded), and before the first and after the last (unbounded);
    with no slip, the whole window is one unbounded stretch. Stretches shorter than
    `min_samples` are dropped."""
    cuts = [(-1, -1)] + [(s.start, s.end) for s in slips] + [(n, n)]
    out = []
    for k in range(len(cuts) - 1):
        a, b = cuts[k][1] + 1, cuts[k + 1][0] - 1
        if b - a + 1 >= min_samples:
            out.append(Stick(a, b, 0 < k < len(cuts) - 2))
    return out


def stick_slope(t, mu, sticks, trim=0.0):
    """The slope of mu during sticks (the paper's green lines in Figure 2): one least-squares
    line per stick with its own intercept and a common slope, i.e. sum(Sxy) / sum(Sxx) over the
    sticks. Uses the bounded sticks if there are any, otherwise all. `trim` drops that fraction
    of each stick's samples at both ends (post-slip ringing, pre-slip creep).

    Returns (slope, per_stick) where per_stick is a list of (stick, slope, intercept) for the
    sticks used; slope is nan when no stick has two samples."""
    t = np.asarray(t, dtype=float)
    mu = np.asarray(mu, dtype=float)
    use = [s for s in sticks if s.bounded] or list(sticks)
    sxy = sxx = 0.0
    per_stick = []
    for s in use:
        n = s.end - s.start + 1
        cut = int(trim * n)
        a, b = s.start + cut, s.end - cut
        if b - a + 1 < 2:
            continue
        tt, mm = t[a:b + 1], mu[a:b + 1]
        dt, dm = tt - tt.mean(), mm - mm.mean()
        xx, xy = float(dt @ dt), float(dt @ dm)
        if xx <= 0:
            continue
        sxx += xx
        sxy += xy
        per_stick.append((s, xy / xx, float(mm.mean() - xy / xx * tt.mean())))
    return (sxy / sxx if sxx > 0 else float("nan")), per_stick


def couple_strength(vx_upper, vx_lower):
    """The x velocity couple strength per sensor pair, Vc_i = (Vu_i - Vl_i) / 2 (paper, Eq. 2)."""
    return 0.5 * (np.asarray(vx_upper, dtype=float) - np.asarray(vx_lower, dtype=float))


def ccdf(values, vmin=-np.inf):
    """Empirical complementary CDF of the values >= vmin: sorted values x and P(X >= x) among
    them (1 at the smallest, 1/n at the largest)."""
    v = np.asarray(values, dtype=float).ravel()
    x = np.sort(v[np.isfinite(v) & (v >= vmin)])
    n = x.size
    return x, (n - np.arange(n)) / n if n else np.zeros(0)


def slip_couple(mean_vc, slips):
    """Mean couple strength of each slip (paper, Figure 5): the per-step mean over the sensor
    pairs, averaged between adjacent output steps, averaged over the slip's steps."""
    m = np.asarray(mean_vc, dtype=float)
    return np.array([0.5 * (m[s.start:s.end] + m[s.start + 1:s.end + 1]).mean() for s in slips])


def linear_fit(x, y):
    """Least-squares line y = slope x + intercept and Pearson's r; None with fewer than two
    points or no spread in x."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.ptp(x) == 0:
        return None
    slope, intercept = np.polyfit(x, y, 1)
    r = float(np.corrcoef(x, y)[0, 1]) if np.ptp(y) > 0 else float("nan")
    return float(slope), float(intercept), r


def half_sample_mode(values):
    """Robust coarse mode: repeatedly keep the shortest interval holding half of the sorted
    values (Bickel and Fruehwirth's half-sample mode). Heavy tails do not move it."""
    x = np.sort(np.asarray(values, dtype=float).ravel())
    while x.size > 3:
        h = (x.size + 1) // 2
        w = x[h - 1:] - x[:x.size - h + 1]
        i = int(np.argmin(w))
        x = x[i:i + h]
    return float(x.mean())


def shortest_half(values):
    """Width of the shortest interval holding half of the values (about 1.35 sigma for a
    Gaussian; the width of the dominant peak when the tails are heavy)."""
    x = np.sort(np.asarray(values, dtype=float).ravel())
    if x.size < 2:
        return 0.0
    h = (x.size + 1) // 2
    return float(np.min(x[h - 1:] - x[:x.size - h + 1]))


def mode(values, bins=1024):
    """The mode of a sample's density (the paper's stick velocities Vu', Vl' are the modes of
    the PDFs of all sensor x velocities, Figure 6a).

    A half-sample mode locates the peak. A Gaussian kernel density estimate of the values
    within three shortest-half widths of it (about 4 sigma for a Gaussian peak) gives the
    maximum: a histogram of `bins` bins smoothed with a Gaussian of Silverman's width, scaled as
    n^-1/7 (the rate suited to a mode) instead of n^-1/5, refined by a parabola through the
    three highest bins. nan for fewer than 8 finite values."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if v.size < 8:
        return float("nan")
    coarse = half_sample_mode(v)
    width = shortest_half(v)
    if width == 0:
        return coarse
    lo, hi = coarse - 3 * width, coarse + 3 * width
    w = v[(v >= lo) & (v <= hi)]
    q25, q75 = np.percentile(w, [25, 75])
    spread = min(np.std(w), (q75 - q25) / 1.34) or np.std(w)
    bw = 0.9 * spread * w.size ** (-1 / 7)  # n^-1/7: the rate that suits a mode, not a density
    counts, edges = np.histogram(w, bins=bins, range=(lo, hi))
    dx = edges[1] - edges[0]
    sig = max(bw / dx, 1.0)
    half = int(np.ceil(4 * sig))
    kernel = np.exp(-0.5 * (np.arange(-half, half + 1) / sig) ** 2)
    dens = np.convolve(counts.astype(float), kernel, mode="same")
    k = int(np.argmax(dens[half:-half]) + half) if dens.size > 2 * half + 2 else int(np.argmax(dens))
    centre = 0.5 * (edges[k] + edges[k + 1])
    if 0 < k < dens.size - 1:
        y0, y1, y2 = dens[k - 1], dens[k], dens[k + 1]
        den = y0 - 2 * y1 + y2
        if den < 0:
            centre += 0.5 * (y0 - y2) / den * dx
    return float(centre)


def pdf(values, lo, hi, bins=200, log=False):
    """Histogram density on [lo, hi] normalised by the count of all values (so that it is the
    PDF itself, restricted to the range). log: bins evenly spaced in log (lo > 0)."""
    v = np.asarray(values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    edges = np.geomspace(lo, hi, bins + 1) if log else np.linspace(lo, hi, bins + 1)
    counts, _ = np.histogram(v, bins=edges)
    dens = counts / (max(v.size, 1) * np.diff(edges))
    return 0.5 * (edges[1:] + edges[:-1]), dens


def strain_rate(dvs, thickness):
    """Shear strain rate of the gouge during sticks, dVs / H (paper, Eq. 4)."""
    return dvs / thickness


def stress_rate(normal_load, dmu_dt):
    """Shear stress rate during sticks, P dmu/dt (paper, Eq. 5)."""
    return normal_load * dmu_dt


def shear_modulus(normal_load, dmu_dt, dvs, thickness):
    """Effective shear modulus of the gouge, G = (P dmu/dt) / (dVs / H) (paper, Eq. 6); nan when
    dVs is zero."""
    rate = strain_rate(dvs, thickness)
    return stress_rate(normal_load, dmu_dt) / rate if rate != 0 else float("nan")
