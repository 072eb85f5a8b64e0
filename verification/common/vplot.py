"""Shared helpers of the verification plot scripts (matplotlib, Agg).

Usage of a study's plot.py: plot.py OUTDIR FIGDIR PREFIX
reads the driver's CSV files from OUTDIR and writes FIGDIR/PREFIX-*.png.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def args():
    if len(sys.argv) != 4:
        sys.stderr.write("usage: plot.py OUTDIR FIGDIR PREFIX\n")
        sys.exit(2)
    return sys.argv[1], sys.argv[2], sys.argv[3]


def read_csv(path):
    """Rows of a CSV with a header as a dict of column -> list (floats where
    possible)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for r in rows:
        for k, v in r.items():
            try:
                v = float(v)
            except (TypeError, ValueError):
                pass
            cols.setdefault(k, []).append(v)
    return cols, rows


def select(rows, **kw):
    out = [r for r in rows if all(r[k] == v for k, v in kw.items())]
    return out


def col(rows, name):
    return [float(r[name]) for r in rows]


def save(fig, figdir, prefix, name):
    os.makedirs(figdir, exist_ok=True)
    path = os.path.join(figdir, "%s-%s.png" % (prefix, name))
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("figure: %s" % path)
    return path
