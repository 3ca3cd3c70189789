# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's analysis of one or more fault runs in one command: figures (PNG), the numbers
table (JSON and CSV, one row per run, and one per slip) and report.md showing them together.
Runs of the same P, V and E (packing seeds) are also pooled: points.csv has each point's mean
and spread, trends.csv the power-law exponent of each number with P, V and E across a group
(tools/analysis/ensemble.py).

    tools/report RUN.h5 [RUN2.h5 ...] -o DIR [--from MS] [--margin MS] [--min-drop X] ...

Exit codes: 0 written; 2 bad input (missing file or dataset, wrong units, bad option).
"""
import argparse
import csv
import json
import math
import os
import sys

from tools.analysis import ensemble, figures
from tools.analysis import units as u
from tools.analysis.analyse import SLIP_COLUMNS, Settings, analyse, numbers, slip_rows
from tools.analysis.runfile import InputError, load_run

# Columns of report.md's summary table: (header, numbers key).
SUMMARY = [
    ("run", "run"), ("P kPa", "P_kPa"), ("V mm/ms", "V_mm_per_ms"), ("E MPa", "E_MPa"),
    ("window ms", "window_from_ms"), ("slips", "slips"), ("dmu/dt 1/ms", "stick_dmu_dt_per_ms"),
    ("Vu' mm/ms", "Vu_mode_mm_per_ms"), ("Vl' mm/ms", "Vl_mode_mm_per_ms"),
    ("Vu'/(V/2)", "Vu_mode_over_half_V"), ("Vl'/(V/2)", "Vl_mode_over_half_V"),
    ("dVs mm/ms", "dVs_mm_per_ms"), ("H mm", "H_mm"), ("G MPa", "G_MPa"),
    ("max Vc mm/ms", "vc_max_mm_per_ms"), ("max Vc / V", "vc_max_over_V"),
]


def _param_list(text, count, unit, name):
    """--P/--V/--E: one value for every run or one per run, comma-separated; a plain number is in
    `unit` (the paper's), a quantity with units is converted."""
    if text is None:
        return [None] * count
    items = [x.strip() for x in text.split(",")]
    if len(items) == 1:
        items = items * count
    if len(items) != count:
        raise InputError(f"--{name}: {len(items)} values for {count} runs")
    out = []
    for x in items:
        try:
            out.append(float(x) * u.quantity("1 " + unit))
        except ValueError:
            try:
                out.append(u.quantity(x))
            except ValueError as e:
                raise InputError(f"--{name}: {e}") from None
    return out


def _unique_names(paths, names):
    out, seen = [], {}
    for k, p in enumerate(paths):
        n = names[k] if names and k < len(names) else os.path.splitext(os.path.basename(p))[0]
        if n in seen:
            seen[n] += 1
            n = f"{n}_{seen[n]}"
        else:
            seen[n] = 0
        out.append(n)
    return out


def _fmt(x):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def _clean(x):
    """JSON has no NaN: not-finite floats become null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_clean(v) for v in x]
    return x


def write_csv(path, rows, cols=None):
    cols = list(cols or [])
    for r in rows:
        cols += [k for k in r if k not in cols]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else (f"{r[k]:.9g}" if isinstance(r[k], float) else r[k]))
                        for k in cols})


POINT_SUMMARY = [("slips / 10 ms", "slips_per_10ms"), ("Vu'/(V/2)", "Vu_mode_over_half_V"),
                 ("Vl'/(V/2)", "Vl_mode_over_half_V"), ("dVs mm/ms", "dVs_mm_per_ms"),
                 ("G MPa", "G_MPa"), ("median Vc mm/ms", "vc_median_mm_per_ms"),
                 ("max Vc / V", "vc_max_over_V")]


def _pm(row, key):
    m, sd, n = row.get(f"{key}_mean"), row.get(f"{key}_std"), row.get(f"{key}_n", 0)
    if m is None:
        return "n/a"
    return f"{m:.3g} +- {sd:.2g} ({n})" if sd is not None else f"{m:.3g} ({n})"


def ensemble_markdown(points, trends):
    """report.md's sections on runs pooled by point and on trends; empty when every point has
    one run and there is no parameter group."""
    lines = []
    if any(p["runs"] > 1 for p in points):
        lines += ["## Points (runs of the same P, V, E pooled)", "",
                  "Mean +- sample standard deviation over the point's runs (in brackets: runs with "
                  "a value). All columns: `points.csv`.", "",
                  "| P kPa | V mm/ms | E MPa | runs | seeds | window ms | slips | "
                  + " | ".join(h for h, _ in POINT_SUMMARY) + " |",
                  "|" + "---|" * (7 + len(POINT_SUMMARY))]
        for p in points:
            lines.append(f"| {p['P_kPa']:g} | {p['V_mm_per_ms']:g} | {p['E_MPa']:g} | {p['runs']} | "
                         f"{p['seeds']} | {p['window_ms_total']:.4g} | {p['slips_total']} | "
                         + " | ".join(_pm(p, k) for _, k in POINT_SUMMARY) + " |")
        lines.append("")
    if trends:
        lines += ["## Trends across the parameter groups", "",
                  "value ~ parameter^b, b fitted over every run of the group (log-log least "
                  "squares), +- its standard error; *rises* / *falls* only when |b| > 2 se. "
                  "All rows: `trends.csv`.", "",
                  "The paper's exponent and the comparison rule: tools/analysis/ensemble.py (agrees: "
                  "within 2 se, with 2 se <= 0.5; differs: more than 2 se away; not yet measurable: "
                  "2 se > 0.5).", "",
                  "| group | the others (kPa, mm/ms, MPa) | value | b | se | runs | points | verdict | paper's b | against the paper |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        for t in trends:
            lines.append(f"| {t['group']} | {t['fixed']} | {t['value']} | {_fmt(t['exponent'])} | "
                         f"{_fmt(t['exponent_se'])} | {t['runs']} | {t['points']} | {t['verdict']} | "
                         f"{_fmt(t['paper_exponent'])} | {_fmt(t['against_paper'])} |")
        lines.append("")
    return lines


def markdown(rows, slips, per_run, shared, settings_text, extra=()):
    lines = ["# gouge analysis report", "",
             f"The analysis of Gao et al., *Plate motion in sheared granular fault system* "
             f"(docs/physics.md section 6) for {len(rows)} run{'s' if len(rows) != 1 else ''}. "
             f"Settings: {settings_text}.", "",
             "Units: time ms, displacement mm, velocity mm/ms (= m/s), P kPa, E and G MPa. "
             "Vu', Vl': modes of the PDFs of all sensor x velocities per plate; dVs = Vu' - Vl'; "
             "G = P dmu/dt / (dVs / H) with H the mean measured gouge thickness.", "",
             "## Numbers", "",
             "| " + " | ".join(h for h, _ in SUMMARY) + " |",
             "|" + "---|" * len(SUMMARY)]
    for r in rows:
        cells = [_fmt(r.get(k)) for _, k in SUMMARY]
        if r.get("samples", 0) < 2:
            cells[4] = f"empty (from {_fmt(r.get('window_from_ms'))})"
        else:
            cells[4] = f"{_fmt(r['window_from_ms'])} to {_fmt(r.get('window_to_ms'))}"
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "All values: `numbers.json`, `numbers.csv`; one row per slip: `slips.csv` "
              f"({len(slips)} slips).", ""]
    notes = [(r["run"], r.get("notes")) for r in rows if r.get("notes")]
    if notes:
        lines += ["### Notes", ""] + [f"- **{n}**: {t}" for n, t in notes] + [""]
    lines += list(extra)
    lines += ["## Figures across runs", ""]
    for title, png in shared:
        lines += [f"### {title}", "", f"![{title}]({png})", ""]
    for name, figs in per_run:
        lines += [f"## Run {name}", ""]
        for title, png in figs:
            lines += [f"### {title}", "", f"![{title}]({png})", ""]
    return "\n".join(lines)


def build_parser():
    ap = argparse.ArgumentParser(prog="tools/report", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", metavar="RUN.h5")
    ap.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the report")
    ap.add_argument("--from", dest="t_from", type=float, metavar="MS",
                    help="window start, ms (default: start of the shearing stage + margin)")
    ap.add_argument("--to", dest="t_to", type=float, metavar="MS", help="window end, ms (default: last sample)")
    ap.add_argument("--margin", type=float, default=5.0, metavar="MS",
                    help="settling margin after the start of shearing, ms (default 5)")
    ap.add_argument("--min-drop", type=float, default=0.005,
                    help="smallest drop of mu that counts as a slip (default 0.005)")
    ap.add_argument("--merge-gap", type=int, default=0,
                    help="non-falling output steps tolerated inside one slip (default 0)")
    ap.add_argument("--vc-min", type=float, default=1e-3, metavar="MM_PER_MS",
                    help="couple strengths counted as slip motion, mm/ms (paper: 1e-3)")
    ap.add_argument("--stick-trim", type=float, default=0.0,
                    help="fraction of each stick left out at both ends of the slope fit (default 0)")
    ap.add_argument("--interface", choices=("upper", "lower"), default="upper",
                    help="interface whose mu is analysed (default upper)")
    ap.add_argument("--P", dest="P", help="normal load per run: kPa, or with units; comma list "
                    "for several runs (default: from the run's scene and --set overrides)")
    ap.add_argument("--V", dest="V", help="shear velocity, mm/ms or with units (as --P)")
    ap.add_argument("--E", dest="E", help="plate Young's modulus, MPa or with units (as --P)")
    ap.add_argument("--name", help="comma-separated run names (default: the file names)")
    return ap


def main(argv=None):
    a = build_parser().parse_args(argv)
    try:
        return run_report(a)
    except InputError as e:
        print(f"report: {e}", file=sys.stderr)
        return 2


def run_report(a):
    n = len(a.runs)
    if not 0 <= a.stick_trim < 0.5:
        raise InputError("--stick-trim must be in [0, 0.5)")
    if a.min_drop <= 0:
        raise InputError("--min-drop must be > 0")
    overrides = {k: _param_list(getattr(a, k), n, unit, k)
                 for k, unit in (("P", "kPa"), ("V", "mm/ms"), ("E", "MPa"))}
    names = _unique_names(a.runs, [x.strip() for x in a.name.split(",")] if a.name else None)
    settings = Settings(t_from=None if a.t_from is None else a.t_from / u.MS,
                        t_to=None if a.t_to is None else a.t_to / u.MS,
                        margin=a.margin / u.MS, min_drop=a.min_drop, merge_gap=a.merge_gap,
                        vc_min=a.vc_min / u.MM_PER_MS, stick_trim=a.stick_trim)
    runs = []
    for k, path in enumerate(a.runs):   # read all first: a bad input writes nothing
        run = load_run(path, interface=a.interface, name=names[k])
        for key in ("P", "V", "E"):
            if overrides[key][k] is not None:
                run.params[key], run.param_sources[key] = overrides[key][k], f"--{key}"
        runs.append(run)
    analyses = [analyse(r, settings) for r in runs]
    out = a.output
    os.makedirs(out, exist_ok=True)
    per_run = []
    for an in analyses:
        nm = an.run.name
        figs = [("Figure 2: mean x velocity and mu", figures.fig2(an, os.path.join(out, f"fig2_{nm}.png"))),
                ("Figure 3a: mean x displacement", figures.fig3a(an, os.path.join(out, f"fig3a_{nm}.png"))),
                ("Figure 6a: PDFs of sensor x velocities", figures.fig6a(an, os.path.join(out, f"fig6a_{nm}.png")))]
        per_run.append((nm, [(t, os.path.basename(p)) for t, p in figs]))
    shared = [("Figure 4: CCDF of couple strength", figures.fig4(analyses, os.path.join(out, "fig4.png"), settings.vc_min)),
              ("Figure 5: friction drop vs couple strength", figures.fig5(analyses, os.path.join(out, "fig5.png"))),
              ("Figure 6b-d: dVs", figures.fig6b(analyses, os.path.join(out, "fig6b.png"))),
              ("Figure 7: effective shear modulus G", figures.fig7(analyses, os.path.join(out, "fig7.png"))),
              ("Figure 8: scaling", figures.fig8(analyses, os.path.join(out, "fig8.png"))),
              ("Trend of the median slip couple strength", figures.fig_vc_trend(analyses, os.path.join(out, "trend_vc.png"))),
              ("Trend of G", figures.fig_g_trend(analyses, os.path.join(out, "trend_G.png")))]
    shared = [(t, os.path.basename(p)) for t, p in shared]
    rows = [numbers(an) for an in analyses]
    slips = [r for an in analyses for r in slip_rows(an)]
    points, trends = ensemble.point_rows(rows), ensemble.trend_rows(rows)
    settings_json = {"window_from_ms": a.t_from, "window_to_ms": a.t_to, "margin_ms": a.margin,
                     "min_drop": a.min_drop, "merge_gap": a.merge_gap, "vc_min_mm_per_ms": a.vc_min,
                     "stick_trim": a.stick_trim, "interface": a.interface}
    with open(os.path.join(out, "numbers.json"), "w") as f:
        json.dump(_clean({"settings": settings_json, "runs": rows, "slips": slips,
                          "points": points, "trends": trends}), f, indent=1)
        f.write("\n")
    write_csv(os.path.join(out, "numbers.csv"), rows)
    write_csv(os.path.join(out, "slips.csv"), slips, SLIP_COLUMNS)
    write_csv(os.path.join(out, "points.csv"), points)
    write_csv(os.path.join(out, "trends.csv"), trends,
              ["group", "fixed", "value", "exponent", "exponent_se", "runs", "points", "verdict",
               "paper_exponent", "against_paper", "paper"])
    text = (f"window from {'%g ms' % a.t_from if a.t_from is not None else f'the start of shearing + {a.margin:g} ms'}, "
            f"slips: drops of {a.interface} mu >= {a.min_drop:g}, couple strengths >= {a.vc_min:g} mm/ms")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(markdown(rows, slips, per_run, shared, text, ensemble_markdown(points, trends)) + "\n")
    print(os.path.join(out, "report.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
