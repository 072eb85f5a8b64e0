"""Study 06 analysis: dissipated energy per ligament area against G_ft for
the three sizes, completeness of the separation, the energy balance, the
step refinement of the 6 mm cube, and the overlaid load-displacement
curves."""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = sys.argv[1], sys.argv[2], sys.argv[3]
G_FT, F_T = 1500.0, 20.0e6
quick = os.environ.get("STUDY_QUICK", "0") == "1"


def check(what, measured, ok, tol):
    print("CHECK|%s|%.4g|%s|%s" % (what, measured, tol, "PASS" if ok else "FAIL"))


runs = []
for line in open(os.path.join(out, "runs.txt")):
    name, L, rc, secs, factor = line.split()
    path = os.path.join(out, "runs", name, "run.csv")
    if not os.path.exists(path):
        print("NOTE|run %s produced no run.csv (exit %s)" % (name, rc))
        continue
    rows = list(csv.DictReader(open(path)))
    if not rows:
        continue
    L = float(L)
    u = [float(r["top_uz_disp_m"]) for r in rows]
    F = [float(r["top_uz_force_N"]) for r in rows]
    D = [float(r["dissipated_J"]) for r in rows]
    eb = max(abs(float(r["energy_error"])) for r in rows)
    its = sum(int(r["newton_iterations"]) for r in rows)
    Fp = max(F)
    runs.append(dict(name=name, L=L, rc=int(rc), secs=int(secs), u=u, F=F, D=D, Fp=Fp,
                     GF=D[-1] / (L * L), frac=F[-1] / Fp, eb=eb, its=its, steps=len(rows),
                     factor=int(factor)))
    print("NOTE|%s: L = %.1f mm, peak %.1f N (nominal %.2f MPa), last force %.1f%% of the peak, "
          "dissipated %.4g J = %.0f J/m^2 per ligament area (%.2f G_ft), %d steps, %d Newton "
          "iterations, %d s, exit %s"
          % (name, L * 1e3, Fp, Fp / (L * L) / 1e6, 100 * F[-1] / Fp, D[-1], D[-1] / (L * L),
             D[-1] / (L * L) / G_FT, len(rows), its, int(secs), rc))

# the size series (factor 1); the refinement runs only enter the energy
# balance and the refinement check
allruns = runs
runs = [r for r in allruns if r["factor"] == 1]
expected = 2 if quick else 3
done = [r for r in runs if r["rc"] == 0]
check("runs that completed the loading history (of %d)" % expected, len(done),
      len(done) == expected, "= %d" % expected)
sep = [r for r in runs if r["frac"] <= 0.05]
check("runs that reached separation (last force <= 5% of the peak)", len(sep),
      len(sep) == expected, "= %d" % expected)
if sep:
    lo = min(r["GF"] / G_FT for r in sep)
    check("dissipated energy per ligament area at separation / G_ft (lowest over sizes; "
          "facets dissipate at least G_ft per area)", lo, lo >= 1.0, ">= 1")
else:
    check("dissipated energy per ligament area at separation / G_ft: no run separated, "
          "not measurable", float("nan"), False, ">= 1")
if allruns:
    eb = max(r["eb"] for r in allruns)
    check("energy balance: max relative error external work vs internal work",
          eb, eb <= 1e-3, "<= 1e-3")
if len(sep) >= 2:
    g = [r["GF"] for r in sep]
    ratio = max(g) / min(g)
    check("size independence: max/min dissipated energy per ligament area over the "
          "separated sizes", ratio, ratio <= 1.25, "<= 1.25")
else:
    check("size independence: max/min dissipated energy per ligament area over the "
          "separated sizes: fewer than 2 runs separated, not measurable",
          float("nan"), False, "<= 1.25")
if len(done) >= 2 and len(sep) < len(done):
    # not a check: the energy dissipated by the end of the loading history of
    # runs that did not separate is a lower bound of the value at separation
    g = [r["GF"] for r in done]
    print("NOTE|at the end of the loading history (u = %.3g mm, not all runs separated): "
          "dissipated energy per ligament area %s J/m^2, max/min %.4g, lowest %.3g G_ft"
          % (done[0]["u"][-1] * 1e3, ", ".join("%.0f" % x for x in g), max(g) / min(g),
             min(g) / G_FT))

# step refinement (full suite): the 6 mm cube with 1x, 2x, 4x the steps.
# The crack-exclusion weights lag one step: first order in the step, so the
# change from N to 2N steps is half the step error of the N-step run (see
# README.md for the tolerance).
ref = {r["factor"]: r for r in allruns if abs(r["L"] - 0.006) < 1e-9 and r["rc"] == 0}
if not quick:
    if 1 in ref and 2 in ref:
        g1, g2 = ref[1]["GF"], ref[2]["GF"]
        rel = abs(g1 - g2) / g2
        check("step refinement, L = 6 mm: abs(D(N) - D(2N)) / D(2N), dissipated energy per "
              "ligament area at the end of loading (u = 1.0 mm), N = %d and 2N = %d steps"
              % (ref[1]["steps"], ref[2]["steps"]), rel, rel <= 0.125, "<= 0.125")
        msg = ("NOTE|step refinement, L = 6 mm, at u = 1.0 mm: %d steps %.1f J/m^2 (last force "
               "%.2f%% of the peak), %d steps %.1f J/m^2 (%.2f%%)"
               % (ref[1]["steps"], g1, 100 * ref[1]["frac"], ref[2]["steps"], g2,
                  100 * ref[2]["frac"]))
        if 4 in ref:
            g4 = ref[4]["GF"]
            msg += ", %d steps %.1f J/m^2 (%.2f%%)" % (ref[4]["steps"], g4, 100 * ref[4]["frac"])
            if (g1 - g2) * (g2 - g4) > 0:
                p = math.log(abs(g1 - g2) / abs(g2 - g4)) / math.log(2.0)
                msg += ("; observed order log2((D(N)-D(2N))/(D(2N)-D(4N))) = %.2f, "
                        "first-order extrapolation 2 D(4N) - D(2N) = %.1f J/m^2" % (p, 2 * g4 - g2))
            else:
                msg += "; the differences change sign, no observed order"
        print(msg)
    else:
        check("step refinement, L = 6 mm: the N- and 2N-step runs completed", len(ref),
              False, "both")

fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
for r in allruns:
    a1.plot([x * 1e3 for x in r["u"]], [f / (r["L"] ** 2) / 1e6 for f in r["F"]],
            label="L = %.1f mm, %d steps%s" % (r["L"] * 1e3, r["steps"],
                                               "" if r["rc"] == 0 else " (run stopped)"),
            ls="-" if r["factor"] == 1 else ":")
    a2.plot([x * 1e3 for x in r["u"]], [d / (r["L"] ** 2) for d in r["D"]],
            ls="-" if r["factor"] == 1 else ":",
            label="L = %.1f mm, %d steps" % (r["L"] * 1e3, r["steps"]))
a1.set_xlabel("platen displacement (mm)")
a1.set_ylabel("nominal stress F / L^2 (MPa)")
a1.set_title("uniaxial tension, geometrically similar cubes")
a1.axhline(F_T / 1e6, color="k", ls=":", lw=0.8, label="facet f_t")
a1.grid(True, alpha=0.3)
a1.legend(fontsize=8)
a2.axhline(G_FT, color="k", ls="--", lw=0.8, label="G_ft")
a2.set_xlabel("platen displacement (mm)")
a2.set_ylabel("dissipated energy / ligament area (J/m^2)")
a2.set_title("energy dissipated per ligament area")
a2.grid(True, alpha=0.3)
a2.legend(fontsize=8)
vplot.save(fig, figdir, prefix, "tension")
