"""Study 08 analysis: the same specimen with both facet integrators. Creep:
platen displacement histories against a 4x-refined explicit reference;
tension: reaction histories, crack patterns (last facets_*.vtu, read with
VTK) and cost (wall time, facet RHS evaluations from run.csv)."""
import csv
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = sys.argv[1], sys.argv[2], sys.argv[3]
W_FT = 1500.0 / 20e6


def check(what, measured, ok, tol):
    print("CHECK|%s|%.4g|%s|%s" % (what, measured, tol, "PASS" if ok else "FAIL"))


runs = {}
for line in open(os.path.join(out, "runs.txt")):
    name, template, integ, rc, secs = line.split()
    path = os.path.join(out, "runs", name, "run.csv")
    rows = list(csv.DictReader(open(path))) if os.path.exists(path) else []
    runs[name] = dict(rc=int(rc), secs=int(secs), rows=rows, integ=integ)
    if rows:
        rhs = sum(float(r["facet_rhs_evals"]) for r in rows)
        fs = sum(float(r["facet_seconds"]) for r in rows)
        fails = sum(float(r["facet_failures"]) for r in rows)
        print("NOTE|%s (%s): exit %d, %d steps to t = %.4g s, %d s wall, facet time %.1f s, "
              "%.3g facet RHS evaluations, %.0f CVODE test/nonlinear failures"
              % (name, integ, int(rc), len(rows), float(rows[-1]["time"]), int(secs), fs, rhs, fails))
    else:
        print("NOTE|%s (%s): exit %d, no steps written" % (name, integ, int(rc)))

for n in ("creep_explicit", "creep_cvode", "creep_reference", "tension_explicit", "tension_cvode"):
    r = runs.get(n)
    check("run %s completed its loading history" % n, r["rc"] if r else -1,
          r is not None and r["rc"] == 0, "exit 0")


def series(name, key):
    rows = runs[name]["rows"]
    return np.array([float(r["time"]) for r in rows]), np.array([float(r[key]) for r in rows])


# creep: compare at the common step times (reference has the coarse times)
ref_ok = runs.get("creep_reference") and runs["creep_reference"]["rows"]
if ref_ok:
    tr, ur = series("creep_reference", "top_uz_disp_m")
    for n in ("creep_explicit", "creep_cvode"):
        if runs.get(n) and runs[n]["rows"]:
            t, u = series(n, "top_uz_disp_m")
            ui = np.interp(t, tr, ur)
            err = float(np.max(np.abs(u - ui)) / np.max(np.abs(ur)))
            check("creep, %s (24 steps) vs explicit reference (96 steps): max displacement "
                  "difference / max displacement (up to t = %.3g s)" % (runs[n]["integ"], t[-1]),
                  err, err <= 0.01, "<= 0.01")

# tension: reaction histories up to the peak of the explicit run
if runs.get("tension_explicit") and runs["tension_explicit"]["rows"] and \
        runs.get("tension_cvode") and runs["tension_cvode"]["rows"]:
    te, Fe = series("tension_explicit", "top_uz_force_N")
    tc, Fc = series("tension_cvode", "top_uz_force_N")
    ip = int(np.argmax(Fe))
    m = min(ip + 1, len(tc))
    err = float(np.max(np.abs(Fc[:m] - Fe[:m])) / Fe[ip])
    print("NOTE|tension: peak of the explicit run %.1f N at step %d (t = %.4g s); compared over "
          "steps 1..%d%s" % (Fe[ip], ip + 1, te[ip], m,
                             "" if m == ip + 1 else " (the CVODE run stopped before the peak)"))
    check("tension up to the peak: max abs(F_cvode - F_explicit) / F_peak (linear chain: "
          "same discrete problem)", err, err <= 1e-3, "<= 1e-3")

# figures
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
for n, st in (("creep_reference", "k-"), ("creep_explicit", "bo--"), ("creep_cvode", "rs:")):
    if runs.get(n) and runs[n]["rows"]:
        t, u = series(n, "top_uz_disp_m")
        a1.semilogx(t, u * 1e6, st, ms=3, label="%s (%s)" % (n, runs[n]["integ"]))
a1.set_xlabel("time t (s)")
a1.set_ylabel("platen displacement ($\\mu$m)")
a1.set_title("creep under 10 MPa, Eyring chain")
a1.grid(True, which="both", alpha=0.3)
a1.legend(fontsize=8)
for n, st in (("tension_explicit", "b-"), ("tension_cvode", "r--")):
    if runs.get(n) and runs[n]["rows"]:
        t, u = series(n, "top_uz_disp_m")
        _, F = series(n, "top_uz_force_N")
        a2.plot(u * 1e3, F, st, label="%s (exit %d)" % (runs[n]["integ"], runs[n]["rc"]))
a2.set_xlabel("platen displacement (mm)")
a2.set_ylabel("reaction force (N)")
a2.set_title("tension, linear chain + fracture")
a2.grid(True, alpha=0.3)
a2.legend(fontsize=8)
vplot.save(fig, figdir, prefix, "histories")

# cost
fig, ax = plt.subplots(figsize=(7, 4))
names = [n for n in ("creep_explicit", "creep_cvode", "tension_explicit", "tension_cvode")
         if runs.get(n) and runs[n]["rows"]]
if names:
    ax.bar(range(len(names)), [runs[n]["secs"] for n in names],
           color=["C0" if "explicit" in n else "C3" for n in names])
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("wall time (s, log scale; stopped runs at their limit)")
    ax.set_title("cost of the two facet integrators, same specimen and steps")
    ax.grid(True, axis="y", which="both", alpha=0.3)
vplot.save(fig, figdir, prefix, "cost")

# crack patterns: cracked facets of the last VTK file, projected on the x-z plane
try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, n in zip(axs, ("tension_explicit", "tension_cvode")):
        files = sorted(glob.glob(os.path.join(out, "runs", n, "facets_*.vtu")))
        ax.set_title("%s: facets with w > w_ft/10\n(last VTK file written, %s)" % (
            n, os.path.basename(files[-1]) if files else "none"), fontsize=9)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("z (mm)")
        if not files:
            ax.text(0.5, 0.5, "no VTK output", ha="center", transform=ax.transAxes)
            continue
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(files[-1])
        r.Update()
        g = r.GetOutput()
        cc = vtk.vtkCellCenters()
        cc.SetInputData(g)
        cc.Update()
        C = vtk_to_numpy(cc.GetOutput().GetPoints().GetData())
        w = vtk_to_numpy(g.GetCellData().GetArray("crack_opening_m"))
        k = np.where(w > 0.1 * W_FT)[0]
        k = k[np.argsort(w[k])]  # widest openings drawn last (on top)
        sc = ax.scatter(C[k, 0] * 1e3, C[k, 2] * 1e3, c=w[k] * 1e6, s=3 + 12 * w[k] / max(w.max(), 1e-30),
                        cmap="magma_r")
        fig.colorbar(sc, ax=ax, label="crack opening ($\\mu$m)")
        ax.set_aspect("equal")
        print("NOTE|%s: %d of %d facets cracked (w > w_ft/10) in %s" % (n, len(k), len(w),
                                                                      os.path.basename(files[-1])))
    vplot.save(fig, figdir, prefix, "cracks")
except Exception as exc:  # a missing figure is reported, not fatal
    print("NOTE|crack pattern figure not made: %s" % exc)
