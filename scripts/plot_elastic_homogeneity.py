#!/usr/bin/env python3
"""Figure of the elastic homogeneity study (tests/test_lattice_elastic with
LDPMP_ELASTIC_TABLE=FILE): measured nu and E/E_in against the input nu per
volumetric-strain option. usage: plot_elastic_homogeneity.py TABLE.csv OUT.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=120)
marks = {"tet": "o", "volume": "s", "cell": "^"}
for opt, m in marks.items():
    for size, fill in (("0.01", "none"), ("0.014", None)):
        r = [x for x in rows if x["option"] == opt and abs(float(x["size_m"]) - float(size)) < 1e-9]
        if not r:
            continue
        nu_in = [float(x["nu_in"]) for x in r]
        kw = dict(marker=m, ls="none", ms=6, label="%s, %g mm" % (opt, 1e3 * float(size)))
        if fill:
            kw["mfc"] = "none"
        a1.plot(nu_in, [float(x["nu"]) for x in r], **kw)
        a2.plot(nu_in, [float(x["E_ratio"]) for x in r], **kw)
cl = [x for x in rows if x["option"].startswith("classical")]
a1.plot([float(x["nu_in"]) for x in cl], [float(x["nu"]) for x in cl], "kx", ms=8,
        label="classical split, (1-a)/(4+a)")
a1.plot([0, 0.5], [0, 0.5], "k-", lw=0.8, label="input")
a1.axhline(0.25, color="0.5", ls=":", lw=0.8)
a1.set_xlabel("input Poisson ratio nu (1)")
a1.set_ylabel("measured Poisson ratio (1)")
a1.legend(fontsize=7)
a1.grid(alpha=0.3)
a2.axhline(1.0, color="k", lw=0.8)
a2.set_xlabel("input Poisson ratio nu (1)")
a2.set_ylabel("measured E / input E (1)")
a2.grid(alpha=0.3)
a2.legend(fontsize=7)
fig.suptitle("Uniaxial stress on random lattices (d 2-3.5 mm): V-D split per eps_V option")
fig.tight_layout()
fig.savefig(sys.argv[2])
