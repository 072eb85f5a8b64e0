#!/usr/bin/env python3
"""Load-displacement curve of an `ldpmp run` CSV as PNG.

usage: plot_curve.py RUN.csv OUT.png [XCOLUMN [YCOLUMN]]
Defaults: the first *_disp_* column against the first *_force_* column.
Displacements are shown in mm, forces in kN.
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.reader(f))
    head, data = rows[0], rows[1:]
    if not data:
        print("plot_curve.py: no data rows in " + argv[1], file=sys.stderr)
        return 1
    def pick(name, key):
        if name and name in head:
            return head.index(name)
        for i, h in enumerate(head):
            if key in h:
                return i
        raise SystemExit("plot_curve.py: no column like %r" % key)
    xi = pick(argv[3] if len(argv) > 3 else None, "_disp_")
    yi = pick(argv[4] if len(argv) > 4 else None, "_force_")
    xs = [0.0] + [float(r[xi]) for r in data]
    ys = [0.0] + [float(r[yi]) for r in data]
    rot = head[xi].endswith("_rad")
    fig, ax = plt.subplots(figsize=(6, 4.2), dpi=120)
    ax.plot([x if rot else 1e3 * x for x in xs],
            [y if head[yi].endswith("_N_m") else 1e-3 * y for y in ys],
            "o-", ms=3, lw=1.2, label=head[yi].split("_force")[0])
    ax.set_xlabel(head[xi].replace("_", " ") if rot else
                  head[xi].split("_disp")[0].replace("_", " ") + " displacement (mm)")
    ax.set_ylabel(head[yi].split("_force")[0].replace("_", " ") +
                  (" moment (N m)" if head[yi].endswith("_N_m") else " force (kN)"))
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title(argv[1])
    fig.tight_layout()
    fig.savefig(argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
