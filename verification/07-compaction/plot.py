"""Figure of study 07 (compaction): sigma_N against eps_N^eq for the
hydrostatic and uniaxial-strain paths against Eq. 34, with the unloading and
reloading branch."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
_, rows = vplot.read_csv(os.path.join(out, "paths.csv"))
names = {"0": "hydrostatic", "1": "uniaxial strain, phi = 0", "2": "uniaxial strain, phi = 30 deg",
         "3": "uniaxial strain, phi = 60 deg", "4": "uniaxial strain, phi = 90 deg"}
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
ref = [{"eps_Neq": "0", "sigma_N_expected": "0"}] + vplot.select(rows, path="0")
for ax in (a1, a2):
    ax.plot([float(r["eps_Neq"]) for r in ref], [float(r["sigma_N_expected"]) / 1e6 for r in ref],
            "k-", lw=4, alpha=0.25, label="paper: elastic E_V, then Eq. 34; unloading max(E_V, slope)")
    for p, mk in (("0", "C0-"), ("1", "C1--"), ("2", "C2-."), ("3", "C3:"), ("4", "C4--")):
        r = vplot.select(rows, path=p)
        ax.plot([float(x["eps_Neq"]) for x in r], [float(x["sigma_N"]) / 1e6 for x in r], mk,
                lw=1, label="facet, " + names[p])
    ax.set_xlabel("equivalent normal strain $\\varepsilon_N^{eq}$ (1)")
    ax.set_ylabel("normal stress $\\sigma_N$ (MPa)")
    ax.grid(True, alpha=0.3)
a1.set_title("compaction: load to -0.10, unload 0.01, reload to -0.18")
a1.legend(fontsize=7)
a2.set_xlim(-0.104, -0.086)
a2.set_ylim(-200, -70)
a2.set_title("zoom: unloading and reloading at eps_N^eq = -0.10")
vplot.save(fig, figdir, prefix, "compaction")
