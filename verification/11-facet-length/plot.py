"""Figure of study 11: energy dissipated per facet area against l / l_c,
with the snap-back rule and without it, for mode I, shear and
compression-shear, normalised by the closed form B w_f."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
_, rows = vplot.read_csv(os.path.join(out, "energy.csv"))
fig, axs = plt.subplots(1, 2, figsize=(12, 4.6))
styles = {"mode-I": "C0", "shear": "C1", "compression-shear": "C2"}
for mode, col in styles.items():
    r = vplot.select(rows, mode=mode)
    x = [float(q["ratio"]) for q in r]
    cf = [float(q["closed_form"]) for q in r]
    axs[0].plot(x, [float(q["regularised"]) / c for q, c in zip(r, cf)], "o-", color=col,
                ms=3, label=mode + ", rule on (default)")
    axs[0].plot(x, [float(q["off"]) / c for q, c in zip(r, cf)], "s--", color=col, ms=3,
                label=mode + ", rule off")
    axs[1].plot(x, [float(q["peak_reg"]) / float(q["B"]) for q in r], "o-", color=col, ms=3,
                label=mode + ", rule on")
xs = [0.1 * 10 ** (3 * k / 100) for k in range(101)]
axs[0].plot(xs, [max(1.0, 0.5 * v) if v > 1 else 1.0 for v in xs], "k:", lw=1,
            label="stored energy at the peak, l/(2 l_c) (snap-back limit)")
axs[0].set_xscale("log")
axs[0].set_yscale("log")
axs[0].set_xlabel("facet length / characteristic length  l / l_c")
axs[0].set_ylabel("dissipated energy per area / (B w_f)")
axs[0].grid(True, which="both", alpha=0.3)
axs[0].legend(fontsize=7)
axs[1].plot(xs, [min(1.0, (0.9 / v) ** 0.5) for v in xs], "k:", lw=1,
            label="rule: sqrt(0.9 l_c / l)")
axs[1].set_xscale("log")
axs[1].set_xlabel("l / l_c")
axs[1].set_ylabel("peak stress / B (strength factor rho)")
axs[1].grid(True, which="both", alpha=0.3)
axs[1].legend(fontsize=7)
vplot.save(fig, figdir, prefix, "energy")
