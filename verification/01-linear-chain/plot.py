"""Figures of study 01 (linear chain): histories against the closed forms
and the convergence of both integrators."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = vplot.args()

fig, axs = plt.subplots(2, 2, figsize=(11, 8))
cases = [("relaxation", "sigma_M", 1e-6, "relaxation after a strain step: $\\sigma_M$ (MPa)"),
         ("ramp", "sigma_M", 1e-6, "constant-rate ramp: $\\sigma_M$ (MPa)"),
         ("zener_creep", "eps_M", 1.0, "Zener creep: $\\varepsilon_M$ (1)"),
         ("multi_creep", "eps_M", 1.0, "3-unit creep: $\\varepsilon_M$ (1)")]
for ax, (case, q, f, title) in zip(axs.flat, cases):
    e, _ = vplot.read_csv(os.path.join(out, "trace_%s_explicit.csv" % case))
    c, _ = vplot.read_csv(os.path.join(out, "trace_%s_cvode.csv" % case))
    ax.plot(e["t"], [v * f for v in e[q + "_exact"]], "k-", lw=2.5, alpha=0.35,
            label="closed form")
    ax.plot(e["t"], [v * f for v in e[q]], "b--", lw=1.2, label="explicit, dt = 2 s")
    ax.plot(c["t"], [v * f for v in c[q]], "ro", ms=3.5, label="CVODE, rtol 1e-6")
    ax.set_xscale("log")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
vplot.save(fig, figdir, prefix, "histories")

_, rows = vplot.read_csv(os.path.join(out, "convergence.csv"))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
styles = {"relaxation": "o-", "ramp": "s-", "zener_creep": "^-", "multi_creep": "v-"}
floor = 1e-17
for case, st in styles.items():
    r = vplot.select(rows, case=case, integrator="explicit")
    a1.loglog(vplot.col(r, "param"), [max(v, floor) for v in vplot.col(r, "error")], st,
              label="explicit, " + case)
    r = vplot.select(rows, case=case, integrator="cvode_dt")
    if r:
        a1.loglog(vplot.col(r, "param"), vplot.col(r, "error"), st.replace("-", ":"),
                  mfc="none", label="CVODE rtol 1e-10, " + case)
    r = vplot.select(rows, case=case, integrator="cvode")
    a2.loglog(vplot.col(r, "param"), vplot.col(r, "error"), st, label="CVODE, " + case)
dts = [2.0 / 2 ** i for i in range(7)]
a1.loglog(dts, [1e-4 * (d / 2.0) ** 2 for d in dts], "k--", lw=0.8, label="slope 2")
a1.set_xlabel("time step dt (s)")
a1.set_ylabel("max normalised error (1)")
a1.set_title("error against step size")
a1.legend(fontsize=7)
a1.grid(True, which="both", alpha=0.3)
rt = [1e-4 / 10 ** i for i in range(7)]
a2.loglog(rt, rt, "k--", lw=0.8, label="error = rtol")
a2.loglog(rt, [100 * r for r in rt], "k:", lw=0.8, label="tolerance: 100 rtol")
a2.set_xlabel("CVODE rtol (1)")
a2.set_ylabel("max normalised error (1)")
a2.set_title("CVODE: error against tolerance")
a2.legend(fontsize=7)
a2.grid(True, which="both", alpha=0.3)
vplot.save(fig, figdir, prefix, "convergence")
