#!/bin/sh
# ldpmp run with solver.time_integration = "structure": input checks (exit 2,
# FILE:LINE: key), a creep run whose run.csv carries the CVODE columns and
# whose displacement agrees with a fine explicit grid, a restart from a
# checkpoint continuing to the tolerance, and the stop when a facet reaches
# the fracture boundary (exit 1, facet named).
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-runs.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 material extra, $3 solver keys, $4 hold steps
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.006, 0.006, 0.006]; };
particles = { d_min = 2.0e-3; d_max = 2.5e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; $2
  leonov = { chain = ( { E = 0.4e9; theta = 10.0; }, { E = 0.4e9; theta = 1.0e3; } ); };
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( { duration = 1.0; steps = 2; }, { duration = 1.0e4; steps = $4; growth = 1.3; } );
  channels = ( { platen = "top"; component = "uz"; control = "force"; values = [ -300.0, -300.0 ]; } );
};
solver = { rtol = 1e-10; $3 };
output = { name = "$1"; directory = "$w/out"; vtk_every = 0; checkpoint_every = 4; plot = false; };
CFG
}
echo "1..7"
cfg bad1 "nu = 0.35;" 'time_integration = "structure"; time_rtol = 2.0;' 20 > "$w/bad1.cfg"
"$LDPMP" run "$w/bad1.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad1.cfg:[0-9]*: solver.time_rtol" "$w/err" && [ ! -e "$w/out/bad1" ]
ok $? "time_rtol out of range: exit 2, FILE:LINE: solver.time_rtol ($(head -c 120 "$w/err"))"

cfg bad2 'split = "classical"; alpha = 0.5;' 'time_integration = "structure";' 20 > "$w/bad2.cfg"
"$LDPMP" run "$w/bad2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad2.cfg:[0-9]*: solver.time_integration" "$w/err" && [ ! -e "$w/out/bad2" ]
ok $? "classical split: exit 2 naming solver.time_integration ($(head -c 160 "$w/err"))"

cfg s "nu = 0.35;" 'time_integration = "structure"; time_rtol = 1e-7;' 20 > "$w/s.cfg"
"$LDPMP" run "$w/s.cfg" >/dev/null 2>"$w/err_s"; rc=$?
cfg g "nu = 0.35;" 'newton = "full";' 640 > "$w/g.cfg"
# the fine grid: 32 substeps per output step of the structure run, nested
sed -i 's/steps = 2; }, { duration = 1.0e4; steps = 640; growth = 1.3;/steps = 64; }, { duration = 1.0e4; steps = 640; growth = 1.008232586154;/' "$w/g.cfg"
"$LDPMP" run "$w/g.cfg" >/dev/null 2>"$w/err_g"; rcg=$?
res=$(python3 - "$w/out/s/run.csv" "$w/out/g/run.csv" <<'PY'
import csv, sys
s = list(csv.DictReader(open(sys.argv[1])))
g = list(csv.DictReader(open(sys.argv[2])))
need = ["cv_steps", "cv_order", "cv_err_fails", "cv_conv_fails", "cv_rhs"]
if any(k not in s[0] for k in need):
    print("missing columns"); sys.exit(1)
# grid rows nested: every 32nd
d = max(abs(float(a["top_uz_disp_m"]) - float(g[32 * (i + 1) - 1]["top_uz_disp_m"]))
        for i, a in enumerate(s))
sc = max(abs(float(a["top_uz_disp_m"])) for a in s)
grow = float(s[-1]["top_uz_disp_m"]) / float(s[1]["top_uz_disp_m"])
steps = sum(int(a["cv_steps"]) for a in s)
print("%.3e %.3f %d" % (d / sc, grow, steps))
sys.exit(0 if d / sc < 2e-5 and grow > 1.3 else 1)
PY
); rp=$?
[ $rc -eq 0 ] && [ $rcg -eq 0 ] && [ $rp -eq 0 ]
ok $? "structure creep run: CVODE columns in run.csv; vs explicit grid 32x finer: max difference, creep growth, CVODE steps = $res"

# restart from the checkpoint of step 12 continues to the tolerance
cp "$w/out/s/run.csv" "$w/run_full.csv"
"$LDPMP" run --overwrite --stop-after 12 "$w/s.cfg" >/dev/null 2>"$w/err_r1"; rc1=$?
"$LDPMP" run --restart "$w/s.cfg" >/dev/null 2>"$w/err_r2"; rc2=$?
res=$(python3 - "$w/run_full.csv" "$w/out/s/run.csv" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
if len(a) != len(b):
    print("rows %d vs %d" % (len(a), len(b))); sys.exit(1)
sc = max(abs(float(r["top_uz_disp_m"])) for r in a)
d = max(abs(float(x["top_uz_disp_m"]) - float(y["top_uz_disp_m"])) for x, y in zip(a, b))
print("%.3e" % (d / sc)); sys.exit(0 if d / sc < 1e-5 else 1)
PY
); rp=$?
[ $rc2 -eq 0 ] && [ $rp -eq 0 ]
ok $? "restart after step 12 (rc $rc1, $rc2): the restarted run matches the uninterrupted one to $res of the displacement"

cfg f 'nu = 0.35; fracture = { f_t = 1.0e6; f_s = 2.0e6; G_ft = 100.0; G_fs = 500.0; mu0 = 0.2; friction = "linear"; };' 'time_integration = "structure";' 20 > "$w/f.cfg"
"$LDPMP" run "$w/f.cfg" >/dev/null 2>"$w/err_f"; rc=$?
[ $rc -eq 1 ] && grep -q "facet [0-9]* (nodes .*) reaches the fracture/friction boundary" "$w/err_f"
ok $? "fracture boundary reached: exit 1 naming the facet ($(grep -o 'facet [0-9]* (nodes [^)]*) reaches [a-z/]*' "$w/err_f" | head -1))"

grep -q "time integration: structure" "$w/err_s"
ok $? "the log names the scheme"

# an environment (temperature shift) is not applied by the scheme: refused
cfg env "nu = 0.35;" 'time_integration = "structure";' 20 > "$w/env.cfg"
printf 'environment = { shift = "arrhenius"; activation_energy = 1.0e5; reference_temperature = 296.0;\n  temperature = { times = [0.0, 100.0]; values = [296.0, 320.0]; }; };\n' >> "$w/env.cfg"
"$LDPMP" run "$w/env.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "env.cfg:[0-9]*: solver.time_integration" "$w/err" && [ ! -e "$w/out/env" ]
ok $? "temperature shift with the structure scheme: exit 2 ($(head -c 200 "$w/err"))"
[ $failed -eq 0 ]
