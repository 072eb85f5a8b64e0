"""Study 10 analysis: the notched prism under indirect control (CMOD) and
under displacement control: the same force-displacement curve where both
exist (distance of every displacement-control point to the indirect
polyline), the same dissipated energy at the common final displacement,
energy balance, Newton iterations per step before and after the peak; and
the run under the dissipation-based arc-length control against both."""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common"))
import vplot  # noqa: E402
from vplot import plt  # noqa: E402

out, figdir, prefix = sys.argv[1], sys.argv[2], sys.argv[3]


def check(what, measured, ok, tol):
    print("CHECK|%s|%.4g|%s|%s" % (what, measured, tol, "PASS" if ok else "FAIL"))


rc = {}
for line in open(os.path.join(out, "runs.txt")):
    name, code, secs = line.split()
    rc[name] = (int(code), int(secs))
runs = {}
for name in ("indirect", "displacement", "arc"):
    path = os.path.join(out, "runs", name, "run.csv")
    rows = list(csv.DictReader(open(path))) if os.path.exists(path) else []
    runs[name] = rows
check("both runs exit 0 (indirect %s, displacement %s)" % (rc.get("indirect", ("?",))[0],
      rc.get("displacement", ("?",))[0]),
      max(abs(rc.get(n, (1, 0))[0]) for n in ("indirect", "displacement")),
      all(rc.get(n, (1, 0))[0] == 0 for n in ("indirect", "displacement")), "= 0")
ind, dc, arc = runs["indirect"], runs["displacement"], runs.pop("arc")
if not ind or not dc:
    print("NOTE|a run produced no rows; nothing to compare")
    sys.exit(0)
U = lambda rows: [float(r["right_ux_disp_m"]) for r in rows]  # noqa: E731
F = lambda rows: [float(r["right_ux_force_N"]) for r in rows]  # noqa: E731
ui, fi, ud, fd = [0.0] + U(ind), [0.0] + F(ind), [0.0] + U(dc), [0.0] + F(dc)
Fp = max(max(fi), max(fd))
Ue = max(max(ui), max(ud))


def dist(p, a, b):
    """distance of p to segment a-b, coordinates (U/Ue, F/Fp)"""
    ax, ay, bx, by = a[0], a[1], b[0], b[1]
    dx, dy = bx - ax, by - ay
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / L2))
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy)


poly = [(u / Ue, f / Fp) for u, f in zip(ui, fi)]
dmax, at = 0.0, 0.0
for u, f in zip(ud, fd):
    p = (u / Ue, f / Fp)
    d = min(dist(p, poly[k], poly[k + 1]) for k in range(len(poly) - 1))
    if d > dmax:
        dmax, at = d, u
check("max distance of a displacement-control point to the indirect curve, "
      "in (U/U_end, F/F_peak)", dmax, dmax <= 0.02, "<= 0.02")
print("NOTE|largest distance at U = %.4g mm; peak force %.1f N (indirect) / %.1f N "
      "(displacement)" % (1e3 * at, max(fi), max(fd)))
Di, Dd = float(ind[-1]["dissipated_J"]), float(dc[-1]["dissipated_J"])
check("dissipated energy at the common final displacement %.4g mm: |D_ind - D_disp| / D_disp"
      % (1e3 * ui[-1]), abs(Di - Dd) / Dd, abs(Di - Dd) <= 0.02 * Dd, "<= 0.02")
print("NOTE|dissipated: indirect %.5g J, displacement control %.5g J; final forces %.4g N, %.4g N"
      % (Di, Dd, fi[-1], fd[-1]))
for name, rows in runs.items():
    eb = max(abs(float(r["energy_error"])) for r in rows)
    check("%s: energy balance max |energy_error|" % name, eb, eb <= 1e-6, "<= 1e-6")
# Newton iterations per step before and after the peak (indirect run)
kp = max(range(len(ind)), key=lambda k: float(ind[k]["right_ux_force_N"]))
for name, rows in runs.items():
    k0 = max(range(len(rows)), key=lambda k: float(rows[k]["right_ux_force_N"]))
    pre = [int(r["newton_iterations"]) for r in rows[:k0 + 1]]
    post = [int(r["newton_iterations"]) for r in rows[k0 + 1:]]
    print("NOTE|%s: %d steps in %d s; Newton iterations per step %.2f before the peak, %.2f after"
          % (name, len(rows), rc[name][1], sum(pre) / max(1, len(pre)), sum(post) / max(1, len(post))))
snap = any(ui[k + 1] < ui[k] for k in range(len(ui) - 1))
print("NOTE|indirect run: the platen displacement %s along the path"
      % ("decreases somewhere (snap-back)" if snap else "grows monotonically (no snap-back with these values)"))
# the arc run: exit 0, the arc in control on part of the path, every state
# on the indirect polyline, the dissipated energy against displacement
# control at the arc run's final platen displacement (linear between its
# steps), energy balance
n_arc = sum(1 for r in arc if r.get("control") == "2")
check("arc run exits 0 with the arc in control (%d of %d steps)" % (n_arc, len(arc)),
      rc.get("arc", (1, 0))[0], rc.get("arc", (1, 0))[0] == 0 and n_arc > 0, "= 0, arc steps > 0")
ua, fa = [0.0] + U(arc), [0.0] + F(arc)
if arc:
    da = 0.0
    for u, f in zip(ua, fa):
        p = (u / Ue, f / Fp)
        da = max(da, min(dist(p, poly[k], poly[k + 1]) for k in range(len(poly) - 1)))
    check("arc run: max distance of its states to the indirect curve, in (U/U_end, F/F_peak)",
          da, da <= 0.02, "<= 0.02")
    Da, Ua = float(arc[-1]["dissipated_J"]), ua[-1]
    Dd_at = None
    dd = [0.0] + [float(r["dissipated_J"]) for r in dc]
    for k in range(len(ud) - 1):
        if ud[k] <= Ua <= ud[k + 1] and ud[k + 1] > ud[k]:
            t = (Ua - ud[k]) / (ud[k + 1] - ud[k])
            Dd_at = dd[k] + t * (dd[k + 1] - dd[k])
    if Dd_at is None:
        Dd_at = dd[-1]
    check("arc run: dissipated energy at its final displacement %.4g mm against displacement "
          "control there: |D_arc - D_disp| / D_disp" % (1e3 * Ua),
          abs(Da - Dd_at) / Dd_at, abs(Da - Dd_at) <= 0.02 * Dd_at, "<= 0.02")
    eb = max(abs(float(r["energy_error"])) for r in arc)
    check("arc run: energy balance max |energy_error|", eb, eb <= 1e-6, "<= 1e-6")
    sd = [abs(float(r["step_dissipation"]) - float(r["arc_tau"])) / float(r["arc_tau"])
          for r in arc if r.get("control") == "2"]
    print("NOTE|arc run: %d steps in %d s (%d under the arc, %d Newton iterations in all); "
          "dissipated %.5g J; facet-law dissipation of an arc step against its prescribed "
          "release: largest relative difference %.2g"
          % (len(arc), rc.get("arc", (0, 0))[1], n_arc, sum(int(r["newton_iterations"]) for r in arc),
             Da, max(sd) if sd else float("nan")))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
a1.plot([1e3 * u for u in ui], fi, "C0o-", ms=3, lw=1, label="indirect control (CMOD)")
a1.plot([1e3 * u for u in ud], fd, "C3x", ms=4, label="displacement control")
if arc:
    a1.plot([1e3 * u for u in ua], fa, "C2+", ms=5, label="dissipation control (arc)")
a1.set_xlabel("right platen displacement (mm)")
a1.set_ylabel("force (N)")
a1.grid(True, alpha=0.3)
a1.legend(fontsize=8)
a1.set_title("notched prism 12 x 8 x 6 mm, notch 2.5 mm")
cm = [0.0] + [float(r["measure"]) for r in ind]
a2.plot([1e3 * c for c in cm], fi, "C0o-", ms=3, lw=1)
a2.set_xlabel("crack-mouth opening (controlled measure, mm)")
a2.set_ylabel("force (N)")
a2.grid(True, alpha=0.3)
a2.set_title("indirect control")
vplot.save(fig, figdir, prefix, "curves")
