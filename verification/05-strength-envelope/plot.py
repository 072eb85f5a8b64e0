"""Figure of study 05: the facet strength envelope, closed forms (Eqs. 30,
33, 36, 37) against the onset points measured on radial strain paths, and
some post-peak (softening) paths."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
_, cur = vplot.read_csv(os.path.join(out, "curves.csv"))
_, ons = vplot.read_csv(os.path.join(out, "onset.csv"))
_, pth = vplot.read_csv(os.path.join(out, "paths.csv"))
names = {"A": "A: mu0 = 0.2, Eq. 30 + Eq. 36 (exponential friction)",
         "B": "B: mu0 = 0.2, Eq. 30 + Eq. 37 (linear friction)",
         "C": "C: mu0 = f_s/(2 f_t), Eq. 33 + Eq. 36"}
fig, axs = plt.subplots(1, 3, figsize=(15, 4.8))
for ax, mat in zip(axs, "ABC"):
    c = vplot.select(cur, material=mat)
    ten = c[:401]   # the first 401 rows of each material: Eq. 30/33, omega = 0..pi/2
    com = c[401:]   # then the friction law for sigma_N <= 0
    if mat == "B":  # B has only its friction curve; its tension part is A's
        ten = vplot.select(cur, material="A")[:401]
        com = c
    ax.plot([float(r["sigma_N"]) / 1e6 for r in ten], [float(r["sigma_T"]) / 1e6 for r in ten],
            "k-", lw=4, alpha=0.3, label="paper, tension (Eq. 33)" if mat == "C" else "paper, tension (Eq. 30)")
    ax.plot([float(r["sigma_N"]) / 1e6 for r in com], [float(r["sigma_T"]) / 1e6 for r in com],
            "b-", lw=4, alpha=0.3, label="paper, friction (Eq. 37)" if mat == "B" else "paper, friction (Eq. 36)")
    o = vplot.select(ons, material=mat)
    ax.plot([float(r["sigma_N"]) / 1e6 for r in o], [float(r["sigma_T"]) / 1e6 for r in o],
            "r.", ms=3.5, label="facet: onset on 121 radial paths")
    p = vplot.select(pth, material=mat)
    first = True
    for om in sorted(set(r["omega"] for r in p)):
        q = [r for r in p if r["omega"] == om]
        ax.plot([float(r["sigma_N"]) / 1e6 for r in q], [float(r["sigma_T"]) / 1e6 for r in q],
                "g-", lw=0.7, label="facet: post-peak paths (softening)" if first else None)
        first = False
    ax.set_xlim(-450, 80)
    ax.set_ylim(0, 230)
    ax.set_xlabel("normal stress $\\sigma_N$ (MPa)")
    ax.set_ylabel("shear stress $\\sigma_T$ (MPa)")
    ax.set_title(names[mat], fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
vplot.save(fig, figdir, prefix, "envelope")
