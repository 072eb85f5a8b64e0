#!/bin/sh
# The structure-level integrator (solver.time_integration = "structure") on
# the PETSc backend: the state on PETSc vectors (SUNDIALS' nvecpetsc), the
# glassy stiffness and the Newton matrix solved by KSP/PC. Creep under a
# constant force: PETSc on one process against the serial backend
# (SuiteSparse), and 2 MPI ranks against one process; a Krylov method that
# cannot converge stops the run (exit 1) naming the KSP. SKIP (not PASS)
# without PETSc/MPI in the build; the 2-rank checks SKIP without mpiexec.
: "${LDPMP:=./ldpmp}"
if [ "${LDPMP_HAVE_PETSC:-yes}" = no ]; then
  echo "1..0 # SKIP ldpmp built without PETSc/MPI"; exit 0
fi
MPIEXEC=${MPIEXEC:-mpiexec}
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
skip() { n=$((n+1)); echo "ok $n # SKIP $1"; }
. "${top_srcdir:-$(dirname "$0")/..}/tests/mpi_env.sh"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-stmpi.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT
mkdir -p "$w/tmp"
mpirun2() { TMPDIR="$w/tmp" timeout 600 "$MPIEXEC" --oversubscribe -n 2 "$LDPMP" "$@"; }

RTOL=1e-5
# $1 name, $2 solver keys
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.006, 0.006, 0.006]; };
particles = { d_min = 2.0e-3; d_max = 2.5e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.35;
  leonov = { chain = ( { E = 0.4e9; theta = 10.0; }, { E = 0.4e9; theta = 1.0e3; } ); };
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = {
  segments = ( { duration = 1.0; steps = 1; }, { duration = 1.0e3; steps = 3; growth = 2.0; } );
  channels = ( { platen = "top"; component = "uz"; control = "force"; values = [ -300.0, -300.0 ]; } );
};
solver = { rtol = 1e-10; time_integration = "structure"; time_rtol = $RTOL; $2 };
output = { name = "$1"; directory = "$w/out"; vtk_every = 0; checkpoint_every = 0; plot = false; };
CFG
}

# Largest difference of the platen displacement and force over the rows,
# relative to their largest values, and of the external work and the
# dissipated energy relative to the final external work; 1 if the row
# counts differ. Each run
# keeps its global error within 10 time_rtol of the displacement (measured
# in tests/test_ts_structure and test_run_structure.sh), so two runs of the
# same problem at the same tolerance must agree within 20 time_rtol: that
# is the bound here. The backends differ in the order of sums and in
# iterative solves to 1e-2 time_rtol, so they are expected to agree far
# closer (printed).
diffs() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
a = list(csv.DictReader(open(sys.argv[1])))
b = list(csv.DictReader(open(sys.argv[2])))
if len(a) != len(b) or len(a) < 2:
    print("1 1 1 1"); sys.exit()
out = []
for k in ("top_uz_disp_m", "top_uz_force_N"):
    sc = max(abs(float(r[k])) for r in a)
    out.append(max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b)) / sc)
we = abs(float(a[-1]["external_work_J"]))
out.append(max(abs(float(x[k]) - float(y[k])) for x, y in zip(a, b)
               for k in ("external_work_J", "dissipated_J")) / we)
print("%.2e %.2e %.2e 0" % tuple(out))
PY
}
within() { awk -v d="$1" -v f="$2" -v e="$3" -v c="$4" -v t="$5" 'BEGIN { exit !(c == 0 && d + 0 <= t && f + 0 <= t && e + 0 <= t) }'; }
TOL=$(awk -v r=$RTOL 'BEGIN { printf "%.1e", 20 * r }')

echo "1..6"
cfg ser "" > "$w/ser.cfg"
"$LDPMP" run "$w/ser.cfg" >/dev/null 2>"$w/err_ser"; rc1=$?
cfg p1 'backend = "petsc";' > "$w/p1.cfg"
"$LDPMP" run "$w/p1.cfg" >/dev/null 2>"$w/err_p1"; rc2=$?
[ $rc1 -eq 0 ] && [ $rc2 -eq 0 ] && grep -q "state on PETSc vectors (nvecpetsc) over 1 rank" "$w/err_p1" &&
  ! grep -q "nvecpetsc" "$w/err_ser"
ok $? "serial and PETSc structure runs (exit $rc1, $rc2), the PETSc one on nvecpetsc vectors ($(grep -m1 nvecpetsc "$w/err_p1" | head -c 240))"
set -- $(diffs "$w/out/ser/run.csv" "$w/out/p1/run.csv" 2>/dev/null) 1 1 1 1
within "$1" "$2" "$3" "$4" "$TOL"
ok $? "PETSc on one process = serial backend: displacement to $1, force to $2 of their largest values, energies to $3 of the external work (<= 20 time_rtol = $TOL)"
awk -F, 'NR == 2 { u0 = $3 } END { exit !($3 < 1.05 * u0 && $3 < 0) }' "$w/out/p1/run.csv"
ok $? "creep under the constant force on PETSc: the displacement grows ($(awk -F, 'NR == 2 { a = $3 } END { print a " -> " $3 " m" }' "$w/out/p1/run.csv"))"

# a Krylov method that cannot converge: a clear stop naming the KSP
cfg kf 'backend = "petsc"; petsc = { ksp = "cg"; pc = "none"; max_iterations = 2; };' > "$w/kf.cfg"
"$LDPMP" run "$w/kf.cfg" >/dev/null 2>"$w/err_kf"; rc=$?
[ $rc -eq 1 ] && grep -q "structure integrator: .*PETSc KSP (cg, none) did not converge: DIVERGED_ITS after 2 iterations" "$w/err_kf"
ok $? "KSP not converging: exit 1 naming the integrator and the KSP (exit $rc; $(grep -m1 error "$w/err_kf" | head -c 300))"

if ! command -v "$MPIEXEC" >/dev/null 2>&1; then
  skip "no $MPIEXEC on PATH"; skip "no $MPIEXEC on PATH"
else
  cfg p2 'backend = "petsc";' > "$w/p2.cfg"
  mpirun2 run "$w/p2.cfg" >/dev/null 2>"$w/err_p2"; rc=$?
  [ $rc -eq 0 ] && grep -q "over 2 ranks" "$w/err_p2"
  ok $? "structure integrator on 2 MPI ranks: exit $rc, state over 2 ranks ($(grep -m1 -i "error" "$w/err_p2" | head -c 200))"
  set -- $(diffs "$w/out/p1/run.csv" "$w/out/p2/run.csv" 2>/dev/null) 1 1 1 1
  within "$1" "$2" "$3" "$4" "$TOL"
  ok $? "2 ranks = one process: displacement to $1, force to $2 of their largest values, energies to $3 of the external work (<= $TOL)"
fi
[ $failed -eq 0 ]
