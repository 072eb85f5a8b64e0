"""Study 10 analysis: the notched prism under indirect control (CMOD) and
under displacement control: the same force-displacement curve where both
exist (distance of every displacement-control point to the indirect
polyline), the same dissipated energy at the common final displacement,
energy balance, Newton iterations per step before and after the peak."""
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
for name in ("indirect", "displacement"):
    path = os.path.join(out, "runs", name, "run.csv")
    rows = list(csv.DictReader(open(path))) if os.path.exists(path) else []
    runs[name] = rows
check("both runs exit 0 (indirect %s, displacement %s)" % (rc.get("indirect", ("?",))[0],
      rc.get("displacement", ("?",))[0]),
      max(abs(rc.get(n, (1, 0))[0]) for n in runs), all(rc.get(n, (1, 0))[0] == 0 for n in runs), "= 0")
ind, dc = runs["indirect"], runs["displacement"]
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
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
a1.plot([1e3 * u for u in ui], fi, "C0o-", ms=3, lw=1, label="indirect control (CMOD)")
a1.plot([1e3 * u for u in ud], fd, "C3x", ms=4, label="displacement control")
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
