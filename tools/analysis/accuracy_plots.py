# SPDX-License-Identifier: GPL-3.0-or-later
"""Plots of the accuracy-cost study (tools/accuracy_cost): error against wall time, one curve
per knob, one panel per error measure, log-log; one PNG per study CSV.
"""
import csv
import math
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _float(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v if math.isfinite(v) else math.nan


def plot_study(path, out):
    rows = read_rows(path)
    kinds = [k for k in dict.fromkeys(r["error_kind"] for r in rows) if k not in ("none", "failed")]
    if not kinds:
        return None
    fig, axes = plt.subplots(1, len(kinds), figsize=(5.5 * len(kinds), 4.2), squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        sel = [r for r in rows if r["error_kind"] == kind]
        for knob in dict.fromkeys(r["knob"] for r in sel):
            if knob == "chaos_floor":   # runs of the same physics: a level, not a curve
                floor = max((_float(r["error"]) for r in sel if r["knob"] == knob), default=0)
                if floor > 0:
                    ax.axhline(floor, color="0.5", ls="--", label="chaos floor (same physics)")
                continue
            pts = [(_float(r["wall_s"]), _float(r["error"]), r["value"]) for r in sel if r["knob"] == knob]
            pts = [p for p in pts if p[0] > 0 and p[1] > 0]
            if not pts:
                continue
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=knob)
            for x, y, v in pts:
                ax.annotate(v, (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points",
                            color=line.get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time of the run, s (1 thread)")
        ax.set_ylabel(f"error: {kind}")
        ax.set_title(f"{rows[0]['study']}: {sel[0]['case']}", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_all(directory):
    d = pathlib.Path(directory)
    return [plot_study(p, p.with_suffix(".png")) for p in sorted(d.glob("*.csv"))]


def _g(x, digits=3):
    v = _float(x)
    return "" if math.isnan(v) else f"{v:.{digits}g}"


def markdown_table(directory, studies=None):
    """The study CSVs as one markdown table: study, knob, value, wall s, steps, element-steps/s,
    error (one column per error measure of the study)."""
    d = pathlib.Path(directory)
    out = []
    for p in sorted(d.glob("*.csv")):
        if studies and p.stem not in studies:
            continue
        rows = read_rows(p)
        kinds = [k for k in dict.fromkeys(r["error_kind"] for r in rows) if k not in ("none", "failed")]
        out.append(f"\n**{p.stem}** ({rows[0]['case']}; error: {', '.join(kinds)})\n")
        out.append("| knob | value | wall s | steps | triangles | element-steps/s | "
                   + " | ".join(kinds) + " |")
        out.append("|---" * (6 + len(kinds)) + "|")
        seen = {}
        for r in rows:
            seen.setdefault((r["knob"], r["value"]), {"row": r})[r["error_kind"]] = r["error"]
        for (knob, value), e in seen.items():
            r = e["row"]
            out.append(f"| {knob} | {value} | {_g(r['wall_s'])} | {r['steps']} | {r['triangles']} | "
                       f"{_g(r['element_steps_per_s'], 2)} | " + " | ".join(_g(e.get(k), 3) for k in kinds) + " |")
    return "\n".join(out) + "\n"
