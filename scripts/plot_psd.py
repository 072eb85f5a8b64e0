#!/usr/bin/env python3
"""Plot the generated filler size distribution against the target curve.

Usage: plot_psd.py PSD.csv OUT.png

PSD.csv is written by `ldpmp mesh` (columns d [m], passing_achieved,
passing_target, number_achieved, number_target: cumulative fractions by
volume and by number of the placed particles, truncated to [d_min, d_max]).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import ScalarFormatter  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    cols = {}
    with open(argv[1], newline="") as f:
        r = csv.DictReader(f)
        for row in r:
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    if not cols:
        sys.stderr.write("plot_psd.py: no particles in %s\n" % argv[1])
        return 1
    d_mm = [1e3 * x for x in cols["d"]]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2))
    ax[0].plot(d_mm, cols["passing_target"], "k-", lw=2, label="target (by volume)")
    ax[0].step(d_mm, cols["passing_achieved"], "C0-", where="post",
               label="generated (%d particles)" % len(d_mm))
    ax[0].set_xscale("log")
    ax[0].set_xlabel("particle diameter d (mm)")
    ax[0].set_ylabel("cumulative passing fraction by volume (1)")
    ax[0].set_title("size distribution by volume")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[0].legend(loc="upper left")
    ax[1].plot(d_mm, cols["number_target"], "k-", lw=2, label="target (by number)")
    ax[1].step(d_mm, cols["number_achieved"], "C1-", where="post",
               label="generated")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("particle diameter d (mm)")
    ax[1].set_ylabel("cumulative fraction by number (1)")
    ax[1].set_title("size distribution by number")
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend(loc="lower right")
    for a in ax:
        for axis in (a.xaxis,):
            axis.set_major_formatter(ScalarFormatter())
            axis.set_minor_formatter(ScalarFormatter())
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
