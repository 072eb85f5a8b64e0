"""Figure of study 09 (snap-back): force against end displacement and
against the weak segment's opening for the closed form, the indirect
displacement control and displacement control of the bar's end."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
_, cf = vplot.read_csv(os.path.join(out, "closed_form.csv"))
_, ind = vplot.read_csv(os.path.join(out, "indirect.csv"))
_, dc = vplot.read_csv(os.path.join(out, "displacement_control.csv"))


def col(rows, k, s=1.0):
    return [float(r[k]) * s for r in rows]


fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
a1.plot(col(cf, "U", 1e6), col(cf, "F"), "k-", lw=4, alpha=0.25, label="closed form")
a1.plot(col(ind, "U", 1e6), col(ind, "F"), "C0o-", ms=3, lw=1,
        label="indirect control (weak-segment opening)")
a1.plot(col(dc, "U", 1e6), col(dc, "F"), "C3x", ms=4,
        label="displacement control of the end (stops at the peak)")
a1.set_xlabel("end displacement U (um)")
a1.set_ylabel("force F (N)")
a1.set_title("bar of 9 facets in series, one 20 % thinner")
a1.grid(True, alpha=0.3)
a1.legend(fontsize=7)
a2.plot(col(cf, "m", 1e6), col(cf, "F"), "k-", lw=4, alpha=0.25, label="closed form")
a2.plot(col(ind, "m", 1e6), col(ind, "F"), "C0o-", ms=3, lw=1, label="indirect control")
a2.set_xlabel("controlled measure: weak-segment opening m (um)")
a2.set_ylabel("force F (N)")
a2.set_title("the measure grows monotonically through the snap-back")
a2.grid(True, alpha=0.3)
a2.legend(fontsize=7)
vplot.save(fig, figdir, prefix, "snapback")
