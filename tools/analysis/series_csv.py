# SPDX-License-Identifier: GPL-3.0-or-later
"""Scalar time series of a gouge run as CSV (a small extract to commit or plot elsewhere).

    /usr/bin/python3 -m tools.analysis.series_csv RUN.h5 /fault/thickness /interface/upper/fy \\
        [-o out.csv] [--every N]
"""
import argparse
import csv
import sys

import h5py


def extract(path, names, every=1):
    with h5py.File(path, "r") as f:
        cols = [("time_s", f["time"][::every])]
        for n in names:
            d = f[n]
            if d.ndim != 1:
                raise ValueError(f"{n} is not a scalar series (shape {d.shape})")
            units = d.attrs.get("units", "")
            cols.append((f"{n.strip('/').replace('/', '.')}[{units}]", d[::every]))
    return cols


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("datasets", nargs="+")
    ap.add_argument("-o", "--output", default="-")
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args(argv)
    try:
        cols = extract(a.run, a.datasets, max(1, a.every))
    except (OSError, KeyError, ValueError) as e:
        print(f"series_csv: {e}", file=sys.stderr)
        return 2
    out = sys.stdout if a.output == "-" else open(a.output, "w", newline="")
    w = csv.writer(out)
    w.writerow([c[0] for c in cols])
    for row in zip(*[c[1] for c in cols]):
        w.writerow([f"{v:.9g}" for v in row])
    if out is not sys.stdout:
        out.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
