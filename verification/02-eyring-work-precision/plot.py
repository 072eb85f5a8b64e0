"""Figures of study 02 (nonlinear Eyring chain): the history against the
reference, work-precision diagrams (error vs CPU time and vs RHS
evaluations) and the explicit scheme's convergence with its fitted order."""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()
ref, _ = vplot.read_csv(os.path.join(out, "reference.csv"))
ex, _ = vplot.read_csv(os.path.join(out, "trace_explicit.csv"))
fig, ax = plt.subplots(figsize=(7.5, 4.5))
for comp, c in (("sigma_ND", "C0"), ("sigma_M", "C1"), ("sigma_L", "C2")):
    ax.plot(ref["t"], [v / 1e6 for v in ref[comp]], "-", color=c, lw=2.5, alpha=0.4,
            label="reference (GSL msbdf, rtol 1e-12), " + comp)
    ax.plot(ex["t"], [v / 1e6 for v in ex[comp]], "--", color=c, lw=1,
            label="explicit, dt = 0.125 s, " + comp)
ax.set_xlabel("time t (s)")
ax.set_ylabel("deviatoric stress (MPa)")
ax.set_title("ramp 20 s - hold 100 s - unload 20 s - hold 100 s, 6-unit Eyring chain")
ax.grid(True, alpha=0.3)
ax.legend(fontsize=7)
vplot.save(fig, figdir, prefix, "history")

_, rows = vplot.read_csv(os.path.join(out, "work_precision.csv"))
e = vplot.select(rows, integrator="explicit")
c = vplot.select(rows, integrator="cvode")
cross, crows = vplot.read_csv(os.path.join(out, "crossing.csv"))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
for ax, key, lab, meas in ((a1, "cpu_s", "CPU time per facet history (s)", "cpu"),
                           (a2, "rhs_evals", "right-hand-side evaluations (1)", "rhs")):
    ax.loglog(vplot.col(e, key), vplot.col(e, "error"), "o-",
              label="explicit (Eqs. 13-17), dt = 1 s / 2^k")
    ax.loglog(vplot.col(c, key), vplot.col(c, "error"), "s-",
              label="CVODE BDF, rtol = 1e-3 ... 1e-12")
    for r in crows:
        if r["measure"] == meas and r["error"] not in ("nan", "-nan"):
            ax.plot([float(r["cost"])], [float(r["error"])], "k*", ms=12,
                    label="equal cost: error %.1e" % float(r["error"]))
    ax.set_xlabel(lab)
    ax.set_ylabel("max error / peak stress (1)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
a1.set_title("work-precision: CPU time")
a2.set_title("work-precision: RHS evaluations\n(explicit: 1 shift-factor evaluation per step)")
vplot.save(fig, figdir, prefix, "work-precision")

order, _ = vplot.read_csv(os.path.join(out, "order.csv"))
c0, c1 = order["c0"][0], order["c1"][0]
dts = vplot.col(e, "param")
fig, ax = plt.subplots(figsize=(6.5, 4.5))
ax.loglog(dts, vplot.col(e, "error"), "o", label="explicit scheme")
ax.loglog(dts, [math.exp(c0) * d ** c1 for d in dts], "k--",
          label="fit (gsl_fit_linear): err = %.3g dt^%.3f" % (math.exp(c0), c1))
ax.set_xlabel("time step dt (s)")
ax.set_ylabel("max error / peak stress (1)")
ax.set_title("explicit scheme: observed order of convergence")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
vplot.save(fig, figdir, prefix, "order")
