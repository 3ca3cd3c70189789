# SPDX-License-Identifier: GPL-3.0-or-later
"""Figure 2 of the paper from a gouge run: mean x velocity of the upper and lower sensor rows
over time with the macroscopic friction coefficient mu below it (stick-phase fits in green), and
the stick-phase velocity difference as an inset. tools/report draws it too, with the rest.

    /usr/bin/python3 -m tools.analysis.fig2 RUN.h5 [-o fig2.png] [--from T0_ms] [--min-drop X]

The default window is the report's (start of shearing + 5 ms); `--from 0` draws the whole run.
"""
import argparse
import sys

from tools.analysis import figures
from tools.analysis.analyse import Settings, analyse
from tools.analysis.runfile import InputError, load_run

# Figure 2 needs only the velocities and mu.
FIG2_DATASETS = {"time": "s", "sensors/upper/vx": "m/s", "sensors/lower/vx": "m/s"}


def plot(path, out, t0_ms=None, min_drop=0.005):
    run = load_run(path, required=FIG2_DATASETS)
    settings = Settings(t_from=None if t0_ms is None else t0_ms * 1e-3, min_drop=min_drop)
    return figures.fig2(analyse(run, settings), out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--output", default="fig2.png")
    ap.add_argument("--from", dest="t0", type=float, default=None, help="start of the window, ms")
    ap.add_argument("--min-drop", type=float, default=0.005, help="smallest drop of mu that is a slip")
    a = ap.parse_args(argv)
    try:
        print(plot(a.run, a.output, a.t0, a.min_drop))
    except InputError as e:
        print(f"fig2: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
