#!/bin/sh
# ldpmp run with the adaptive global step (solver.time_integration =
# "adaptive") and --error-estimate: the estimated global error of a grid run
# against its true error (a nested grid 20x finer), the adaptive run within
# its tolerance of that fine grid with every accepted step's local error at
# most 1, the error columns of the structure scheme (and CVODE's local error
# estimate per row, at most 1), a restart of an
# adaptive run with the error estimate bit for bit, the creep plot's error
# band and panel, and the input checks.
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-runs.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 solver keys, $3 ramp steps, $4 hold steps, $5 hold growth
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.006, 0.006, 0.006]; };
particles = { d_min = 2.0e-3; d_max = 2.5e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.35;
  leonov = { sigma_D0 = 4.0e6; chain = ( { E = 0.4e9; theta = 10.0; }, { E = 0.4e9; theta = 1.0e3; } ); };
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( { duration = 1.0; steps = $3; }, { duration = 1.0e4; steps = $4; growth = $5; } );
  channels = ( { platen = "top"; component = "uz"; control = "force"; values = [ -300.0, -300.0 ]; } );
};
solver = { rtol = 1e-10; $2 };
output = { name = "$1"; directory = "$w/out"; vtk_every = 0; checkpoint_every = 4; plot = false; };
CFG
}
echo "1..8"
# grid of 6 hold steps (growth 2) and the nested grid 20x finer
cfg g '' 1 6 2.0 > "$w/g.cfg"
cfg f '' 20 120 1.035264923841377 > "$w/f.cfg"
"$LDPMP" run --error-estimate "$w/g.cfg" >/dev/null 2>"$w/err_g"; rcg=$?
"$LDPMP" run "$w/f.cfg" >/dev/null 2>"$w/err_f"; rcf=$?
res=$(python3 - "$w/out/g/run.csv" "$w/out/f/run.csv" <<'PY'
import csv, sys
g = list(csv.DictReader(open(sys.argv[1])))
f = list(csv.DictReader(open(sys.argv[2])))
# fine rows nested: every 20th is a grid row
true = [float(a["top_uz_disp_m"]) - float(f[20 * (i + 1) - 1]["top_uz_disp_m"])
        for i, a in enumerate(g)]
dt = max(abs(float(a["time"]) / float(f[20 * (i + 1) - 1]["time"]) - 1)
         for i, a in enumerate(g))
est = [float(a["global_error_top_uz_m"]) for a in g]
big = max(abs(x) for x in true)
dev = max(abs(e - x) for e, x in zip(est, true))
print("true error up to %.3e m, estimate off by at most %.3e m (%.2f)"
      % (big, dev, dev / big))
sys.exit(0 if dt < 1e-9 and big > 0 and dev <= 0.25 * big else 1)
PY
); rp=$?
[ $rcg -eq 0 ] && [ $rcf -eq 0 ] && [ $rp -eq 0 ]
ok $? "grid run: --error-estimate against the true error (a 20x finer grid): $res"

# time_rtol 1e-3: at 1e-2 the steps are as long as the two segments allow
# (5 steps), the error no longer scales with the tolerance and the
# reference at 1e-3 is not 10x more accurate (estimate off by 36 %)
cfg a 'time_integration = "adaptive"; time_rtol = 1e-3;' 1 6 2.0 > "$w/a.cfg"
"$LDPMP" run --error-estimate "$w/a.cfg" >/dev/null 2>"$w/err_a"; rca=$?
res=$(python3 - "$w/out/a/run.csv" "$w/out/f/run.csv" <<'PY'
import csv, sys, bisect
a = list(csv.DictReader(open(sys.argv[1])))
f = list(csv.DictReader(open(sys.argv[2])))
ft = [float(r["time"]) for r in f]
fu = [float(r["top_uz_disp_m"]) for r in f]
def ref(t):  # the fine grid, linear between its rows
    k = min(max(bisect.bisect_left(ft, t), 1), len(ft) - 1)
    s = (t - ft[k - 1]) / (ft[k] - ft[k - 1])
    return fu[k - 1] + s * (fu[k] - fu[k - 1])
sc = max(abs(u) for u in fu)
# from 100 s on, where the fine grid's steps are below 4 % of the time (its
# first step is 5.6 s: between its rows before that, the interpolation's
# error would exceed the adaptive run's)
rows = [r for r in a if float(r["time"]) >= 100.0]
true = [(float(r["top_uz_disp_m"]) - ref(float(r["time"]))) / sc for r in rows]
est = [float(r["global_error_top_uz_m"]) / sc for r in rows]
big = max(abs(x) for x in true)
dev = max(abs(e - x) for e, x in zip(est, true))
le = max(float(r["local_error"]) for r in a)
print("%d steps, error against the fine grid up to %.2e of the displacement, "
      "estimate off by %.2e, largest local error %.2f of the tolerance"
      % (len(a), big, dev, le))
sys.exit(0 if le <= 1.0 and big <= 1e-3 and dev <= 0.3 * big and
         abs(float(a[-1]["time"]) - 10001.0) < 1e-9 else 1)
PY
); rp=$?
[ $rca -eq 0 ] && [ $rp -eq 0 ]
ok $? "adaptive run at time_rtol 1e-3: $res"

# the creep plot of that run: the estimated global error as a band on the
# curve and, since at this tolerance that band is thinner than the line, in
# a panel of its own whose title gives the largest error over the value
# (recomputed here from run.csv)
PY=${PYTHON_VTK:-}
if [ -n "$PY" ] && "$PY" -c "import matplotlib, numpy" 2>/dev/null; then
  "$PY" "$top_srcdir/scripts/plot_run.py" "$w/out/a" --out "$w/plot_a" >"$w/plot.log" 2>&1; rcp=$?
  res=$("$PY" - "$top_srcdir/scripts" "$w/plot_a/curve.png" "$w/out/a/run.csv" <<'PY'
import csv, sys
sys.path.insert(0, sys.argv[1])
import ldpmp_plotlib as L
m = L.png_axes(sys.argv[2])
ax = [a for a in m["axes"] if "xlabel" in a]
rows = [r for r in csv.DictReader(open(sys.argv[3])) if float(r["time"]) > 0]
rel = max(abs(float(r["global_error_top_uz_m"]) / float(r["top_uz_disp_m"]))
          for r in rows if float(r["top_uz_disp_m"]) != 0)
want = "up to %.1e of the value" % rel
ok = (m["kind"] == "creep" and len(ax) == 2 and rel > 0 and
      ax[0]["ylabel"] == "creep nominal strain (-)" and
      ax[1]["xscale"] == "log" and "estimated" in ax[1]["ylabel"] and
      want in ax[1]["title"])
print("error panel '%s', largest error %.2e of the value" %
      (ax[1]["title"] if len(ax) > 1 else "missing", rel))
sys.exit(0 if ok else 1)
PY
); rp=$?
  [ $rcp -eq 0 ] && [ $rp -eq 0 ]
  ok $? "creep plot of the adaptive run with --error-estimate: $res"
else
  n=$((n+1)); echo "ok $n # SKIP no Python with matplotlib (PYTHON_VTK)"
fi

# restart with the error estimate continues bit for bit
cp "$w/out/a/run.csv" "$w/a_full.csv"
"$LDPMP" run --overwrite --error-estimate --stop-after 8 "$w/a.cfg" >/dev/null 2>&1; rc1=$?
"$LDPMP" run --restart --error-estimate "$w/a.cfg" >/dev/null 2>"$w/err_r"; rc2=$?
# wall-clock columns (facet_seconds, assembly_seconds, step_seconds) differ: compare the rest
python3 - "$w/a_full.csv" "$w/out/a/run.csv" <<'PY'
import csv, sys
a = list(csv.reader(open(sys.argv[1])))
b = list(csv.reader(open(sys.argv[2])))
h = a[0]
skip = {h.index("facet_seconds"), h.index("assembly_seconds"), h.index("step_seconds")}
same = len(a) == len(b) and all(
    [x for i, x in enumerate(r) if i not in skip] ==
    [x for i, x in enumerate(s) if i not in skip] for r, s in zip(a, b))
sys.exit(0 if same else 1)
PY
rp=$?
[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && [ $rp -eq 0 ]
ok $? "adaptive run with --error-estimate stopped after step 8 and restarted: run.csv identical (rc $rc1, $rc2)"

"$LDPMP" run --restart "$w/a.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "error-estimate" "$w/err"
ok $? "restart without --error-estimate of a run with it: exit 2 ($(head -c 160 "$w/err"))"

cfg s 'time_integration = "structure"; time_rtol = 1e-5;' 1 6 2.0 > "$w/s.cfg"
sed -i 's/sigma_D0 = 4.0e6;//' "$w/s.cfg"
"$LDPMP" run --error-estimate "$w/s.cfg" >/dev/null 2>"$w/err_s"; rc=$?
res=$(python3 - "$w/out/s/run.csv" <<'PY'
import csv, sys
s = list(csv.DictReader(open(sys.argv[1])))
sc = max(abs(float(r["top_uz_disp_m"])) for r in s)
e = max(abs(float(r["global_error_top_uz_m"])) for r in s) / sc
le = [float(r["cv_local_error"]) for r in s]
print("estimated error %.2e of the displacement at rtol 1e-5, CVODE's local "
      "error estimate %.2f .. %.2f of the tolerance" % (e, min(le), max(le)))
sys.exit(0 if 0 < e < 1e-3 and 0 < min(le) and max(le) <= 1.0 else 1)
PY
); rp=$?
[ $rc -eq 0 ] && [ $rp -eq 0 ]
ok $? "structure run with --error-estimate: $res"

cfg b 'time_integration = "adaptive"; time_rtol = 0.5;' 1 6 2.0 > "$w/b.cfg"
"$LDPMP" run "$w/b.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "b.cfg:[0-9]*: solver.time_rtol" "$w/err" && [ ! -e "$w/out/b" ]
ok $? "adaptive with time_rtol 0.5: exit 2 ($(head -c 120 "$w/err"))"

grep -q "time integration: adaptive" "$w/err_a" && grep -q "error estimate: a reference run" "$w/err_a"
ok $? "the log names the scheme and the error estimate"
[ $failed -eq 0 ]
