#!/usr/bin/env python3
"""Figures of an `ldpmp facet` CSV: stresses against time and against strain.

usage: plot_facet.py FACET.csv [OUT_PREFIX]

Writes OUT_PREFIX_stress_time.png (sig_N, sig_M, sig_L, sig_V in MPa and
the strains against time; log time when the history holds over decades, as creep and
relaxation do) and OUT_PREFIX_stress_strain.png (each stress against its
strain). OUT_PREFIX defaults to FACET.csv without ".csv". Each figure
records its axes in the PNG's "ldpmp:axes" text chunk. Needs matplotlib
and numpy only.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ldpmp_plotlib as L  # noqa: E402

ME = "plot_facet.py"
PAIRS = (("sig_N", "eps_N", "normal"), ("sig_M", "eps_M", "shear M"),
         ("sig_L", "eps_L", "shear L"), ("sig_V", "eps_V", "volumetric"))


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        sys.stdout.write(__doc__)
        return 2 if len(argv) < 2 else 0
    mpl, np = L.require(ME, "matplotlib", "numpy")
    mpl.use("Agg")
    import matplotlib.pyplot as plt
    csv = argv[1]
    prefix = argv[2] if len(argv) > 2 else (csv[:-4] if csv.endswith(".csv")
                                            else csv)
    head, c = L.read_csv(csv)
    for k in ["t"] + [p for pair in PAIRS for p in pair[:2]]:
        if k not in c:
            L.fail(ME, "%s has no column %s (is it an `ldpmp facet` CSV?)"
                   % (csv, k))
    t = c["t"]
    if len(t) < 2:
        L.fail(ME, "%s has fewer than two rows" % csv)
    pos = t[t > 0]
    logt = len(pos) > 2 and pos.max() / pos.min() > 1e3
    div, unit = L.time_unit(t.max())
    used = [p for p in PAIRS if np.abs(c[p[0]]).max() > 0 or
            np.abs(c[p[1]]).max() > 0]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 6.4), dpi=120,
                                 sharex=True)
    keep = t > 0 if logt else slice(None)
    for k, (s, e, name) in enumerate(used):
        for a, col, f in ((ax, s, 1e-6), (bx, e, 1.0)):
            (a.semilogx if logt else a.plot)(t[keep] / div, f * c[col][keep],
                                             "-", lw=1.4, color="C%d" % k,
                                             label="%s (%s)" % (col, name))
    for a in (ax, bx):
        a.ticklabel_format(axis="y", useOffset=False)
        lo, hi = a.get_ylim()
        if hi - lo < 1e-3 * max(abs(lo), abs(hi)):  # held: show from zero
            a.set_ylim(min(0.0, 1.1 * lo), max(0.0, 1.1 * hi))
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    bx.set_xlabel("time (%s%s)" % (unit, ", log scale" if logt else ""))
    ax.set_ylabel("facet stress (MPa)")
    bx.set_ylabel("facet strain (-)")
    ax.set_title("Facet stresses and strains against time")
    fig.tight_layout()
    out1 = L.save(fig, prefix + "_stress_time.png", "facet")
    fig, ax = plt.subplots(figsize=(6.4, 4.4), dpi=120)
    for k, (s, e, name) in enumerate(used):
        ax.plot(c[e], 1e-6 * c[s], "-", lw=1.4, color="C%d" % k,
                label="%s against %s (%s)" % (s, e, name))
    ax.set_xlabel("facet strain (-)")
    ax.set_ylabel("facet stress (MPa)")
    ax.set_title("Facet stress against strain")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out2 = L.save(fig, prefix + "_stress_strain.png", "facet")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except (OSError, ValueError, KeyError) as e:
        L.fail(ME, "cannot make the figures: %s" % e)
