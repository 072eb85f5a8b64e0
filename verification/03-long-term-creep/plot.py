"""Figures of study 03 (long-term creep): creep curves against the closed
form over 1 s .. 1e9 s, and error against integrator steps."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
fig, ax = plt.subplots(figsize=(7.5, 4.5))
for lab, c in (("linear", "C0"), ("Eyring", "C3")):
    tr, _ = vplot.read_csv(os.path.join(out, "trace_%s.csv" % lab))
    ax.semilogx(tr["t"], [v * 1e3 for v in tr["eps_M_exact"]], "-", color=c, lw=2.5,
                alpha=0.4, label="closed form, %s" % lab)
    ax.semilogx(tr["t"], [v * 1e3 for v in tr["eps_M"]], "--", color=c, lw=1,
                label="explicit, 4 steps/decade, %s" % lab)
ax.set_xlim(1e-2, 1e9)
ax.axvline(3.156e7, color="k", lw=0.6, ls=":")
ax.text(3.3e7, ax.get_ylim()[0], " 1 year", fontsize=8, va="bottom")
ax.set_xlabel("time t (s)")
ax.set_ylabel("creep strain $\\varepsilon_M$ (1e-3)")
ax.set_title("creep under $\\sigma_M$ = 3 MPa, 5-unit chain, theta = 1 ... 1e8 s")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
vplot.save(fig, figdir, prefix, "creep")

_, rows = vplot.read_csv(os.path.join(out, "convergence.csv"))
fig, ax = plt.subplots(figsize=(7.5, 4.8))
for lab, c in (("linear", "C0"), ("Eyring", "C3")):
    for integ, mk, name in (("explicit", "o-", "explicit, N steps/decade"),
                            ("cvode", "s--", "CVODE rtol 1e-10, same macro steps"),
                            ("cvode_1_per_decade", "^:", "CVODE, 1 advance/decade, rtol 1e-4..1e-12")):
        r = vplot.select(rows, material=lab, integrator=integ)
        pts = [(float(x["steps"]), float(x["error"])) for x in r
               if math.isfinite(float(x["error"]))]
        failed = [float(x["steps"]) for x in r if not math.isfinite(float(x["error"]))]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, color=c,
                      mfc="none" if integ != "explicit" else c,
                      label="%s, %s" % (name, lab))
        if failed:
            ax.loglog(failed, [1.0] * len(failed), "x", color=c, ms=8,
                      label="%s, %s: run FAILED (integrator error)" % (name, lab))
ax.set_xlabel("integrator steps over 0 .. 1e9 s (1)")
ax.set_ylabel("max relative error at t = 1, 10, ..., 1e9 s (1)")
ax.set_title("long-term creep: accuracy against steps (failed runs at error 1)")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=6.5)
vplot.save(fig, figdir, prefix, "steps")
