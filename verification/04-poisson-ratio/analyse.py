"""Study 04 analysis: E and nu of each elastic lattice run, from the platen
force (run.csv) and an affine least-squares fit of all node displacements
(nodes_000001.vtu, read with VTK). Prints the CHECK/NOTE lines and writes
the figure."""
import csv
import os
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = sys.argv[1], sys.argv[2], sys.argv[3]
LX, LY, LZ, E_IN = 0.016, 0.016, 0.032, 3.0e9


def check(what, measured, ok, tol):
    print("CHECK|%s|%.4g|%s|%s" % (what, measured, tol, "PASS" if ok else "FAIL"))


res = {}
wall = {}
for line in open(os.path.join(out, "runs.txt")):
    name, split, nu, alpha, vol, status, secs = line.split()
    wall[name] = int(secs)
    if status != "ok":
        continue
    d = os.path.join(out, "runs", name)
    rows = list(csv.DictReader(open(os.path.join(d, "run.csv"))))
    force = float(rows[-1]["top_uz_force_N"])
    disp = float(rows[-1]["top_uz_disp_m"])
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(d, "nodes_000001.vtu"))
    r.Update()
    g = r.GetOutput()
    X = vtk_to_numpy(g.GetPoints().GetData())
    U = vtk_to_numpy(g.GetPointData().GetArray("displacement_m"))
    A = np.c_[np.ones(len(X)), X]
    grad = [np.linalg.lstsq(A, U[:, k], rcond=None)[0][1:] for k in range(3)]
    ezz = disp / LZ
    nu_m = -0.5 * (grad[0][0] + grad[1][1]) / ezz
    E_m = force / (LX * LY) / ezz
    res[name] = dict(split=split, nu=float(nu), alpha=float(alpha), vol=vol, E=E_m, nu_m=nu_m,
                     nodes=len(X))

with open(os.path.join(out, "measured.csv"), "w") as f:
    f.write("name,split,volstrain,nu_in,alpha,nu_affine,E_affine,E_measured,nu_measured\n")
    for n, v in res.items():
        if v["split"] == "vd":
            nu_a, E_a = v["nu"], E_IN
        else:
            a = v["alpha"]
            nu_a, E_a = (1 - a) / (4 + a), E_IN * (2 + 3 * a) / (4 + a)
        v["nu_a"], v["E_a"] = nu_a, E_a
        f.write("%s,%s,%s,%g,%g,%.6g,%.6g,%.6g,%.6g\n" % (n, v["split"], v["vol"], v["nu"], v["alpha"],
                                                          nu_a, E_a, v["E"], v["nu_m"]))
        print("NOTE|%s: nu_in/affine %.3f -> measured nu %.4f; E measured / affine %.4f (%d nodes)"
              % (n, nu_a, v["nu_m"], v["E"] / E_a, v["nodes"]))

quick = os.environ.get("STUDY_QUICK", "0") == "1"
expected = ["vd_tet_%s" % s for s in ("0.0", "0.1", "0.2", "0.3", "0.4", "0.45")] + \
           ["classical_%s" % s for s in ("1.0", "0.6", "0.3", "0.15", "0.05")]
if not quick:
    expected.append("vd_cell_0.45")
for n in sorted(wall):
    print("NOTE|wall time of run %s: %d s" % (n, wall[n]))
missing = [n for n in expected if n not in res]
check("lattice runs that failed or are missing (of %d)" % len(expected), len(missing),
      not missing, "<= 0")

vt = [res[n] for n in expected[:6] if n in res]
low = [v for v in vt if v["nu"] <= 0.3]
if low:
    dn = max(abs(v["nu_m"] - v["nu"]) for v in low)
    check("V-D split (Eq. 4 per tet), nu_in = 0 ... 0.3: max abs(nu_measured - nu_in)", dn,
          dn <= 0.05, "<= 0.05")
lowE = [v for v in vt if v["nu"] <= 0.4]
if lowE:
    worst = min(lowE, key=lambda v: -abs(v["E"] / E_IN - 0.95))
    ok = all(0.85 <= v["E"] / E_IN <= 1.05 for v in lowE)
    check("V-D split, nu_in <= 0.4: E_measured / E_in (worst)", worst["E"] / E_IN, ok,
          "in [0.85, 1.05]")
if "vd_tet_0.4" in res:
    v = res["vd_tet_0.4"]["nu_m"]
    check("V-D split passes the classical limit: nu_measured at nu_in = 0.4", v, v > 0.25,
          "> 0.25")
cl = [res[n] for n in expected[6:11] if n in res]
if cl:
    mx = max(v["nu_m"] for v in cl)
    check("classical split, alpha = 1 ... 0.05: max nu_measured (the cap)", mx, mx <= 0.25,
          "<= 0.25")
    dn = max(abs(v["nu_m"] - v["nu_a"]) for v in cl)
    check("classical split: max abs(nu_measured - (1-alpha)/(4+alpha))", dn, dn <= 0.05,
          "<= 0.05")
if not quick and "vd_cell_0.45" not in res:
    check("nu_in = 0.45: per-cell eps_V run completed", 0, False, "completed")
if "vd_tet_0.45" in res and "vd_cell_0.45" in res:
    et = abs(res["vd_tet_0.45"]["nu_m"] - 0.45)
    ec = abs(res["vd_cell_0.45"]["nu_m"] - 0.45)
    check("nu_in = 0.45: per-cell eps_V error abs(nu - 0.45) below the per-tet one (%.3f)" % et,
          ec, ec < et, "< %.3f" % et)

fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
for sel, mk, lab in ((lambda v: v["split"] == "vd" and v["vol"] == "tet", "o-", "V-D split, eps_V per tet (Eq. 4)"),
                     (lambda v: v["split"] == "vd" and v["vol"] == "cell", "s-", "V-D split, eps_V per particle cell"),
                     (lambda v: v["split"] == "classical", "^-", "classical split (alpha = 1 ... 0.05)")):
    vs = sorted([v for v in res.values() if sel(v)], key=lambda v: v["nu_a"])
    a1.plot([v["nu_a"] for v in vs], [v["nu_m"] for v in vs], mk, label=lab)
    a2.plot([v["nu_a"] for v in vs], [v["E"] / v["E_a"] for v in vs], mk, label=lab)
a1.plot([0, 0.5], [0, 0.5], "k--", lw=0.8, label="measured = input (affine)")
a1.axhline(0.25, color="r", lw=0.8, ls=":", label="classical LDPM limit 0.25")
a1.set_xlabel("input (V-D) or affine (classical) Poisson's ratio (1)")
a1.set_ylabel("measured Poisson's ratio (1)")
a1.set_title("Poisson's ratio of random lattices")
a1.legend(fontsize=8)
a1.grid(True, alpha=0.3)
a2.axhline(1.0, color="k", lw=0.8, ls="--", label="affine")
a2.set_xlabel("input (V-D) or affine (classical) Poisson's ratio (1)")
a2.set_ylabel("E measured / E affine (1)")
a2.set_title("Young's modulus")
a2.legend(fontsize=8)
a2.grid(True, alpha=0.3)
vplot.save(fig, figdir, prefix, "poisson")
