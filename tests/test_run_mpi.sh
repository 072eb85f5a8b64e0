#!/bin/sh
# mpiexec -n 2 ldpmp run against one process on the PETSc backend: elastic
# tension, creep under a constant force (grid scheme) and fracture give the
# one-process results to the solver tolerance; a Krylov solve that does not
# converge on 2 ranks cuts the step and then stops both ranks (exit 1,
# named, no hang); what is not distributed yet is refused with exit 2;
# rank 0 alone writes the run's folder (the frames hold every rank's
# facets) and the other rank leaves nothing behind; restart on 2 ranks is
# bit-exact, and checkpoints move between 1 and 2 ranks within the
# tolerance. SKIP (not PASS) without PETSc/MPI in the build or without mpiexec.
: "${LDPMP:=./ldpmp}"
if [ "${LDPMP_HAVE_PETSC:-yes}" = no ]; then
  echo "1..0 # SKIP ldpmp built without PETSc/MPI"; exit 0
fi
MPIEXEC=${MPIEXEC:-mpiexec}
if ! command -v "$MPIEXEC" >/dev/null 2>&1; then
  echo "1..0 # SKIP no $MPIEXEC on PATH"; exit 0
fi
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
. "${top_srcdir:-$(dirname "$0")/..}/tests/mpi_env.sh"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-mpi.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT
mkdir -p "$w/tmp"
# every rank's scratch goes here, so that the test sees what is left
mpirun2() { TMPDIR="$w/tmp" timeout 900 "$MPIEXEC" --oversubscribe -n 2 "$LDPMP" "$@"; }

# $1 name, $2 material extra, $3 loading channel, $4 solver keys, $5
# vtk_every, $6 checkpoint_every
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.010, 0.010, 0.012]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.3; $2
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = { segments = ( { duration = 1.0; steps = 4; }, { duration = 20.0; steps = 4; growth = 1.5; } );
  channels = ( $3 ); };
solver = { rtol = 1e-9; backend = "petsc"; $4 };
output = { name = "$1"; directory = "$w/out"; vtk_every = ${5:-0}; checkpoint_every = ${6:-0}; plot = false; };
CFG
}
TENSION='{ platen = "top"; component = "uz"; control = "displacement"; values = [ 6.0e-5, 1.2e-4 ]; }'
CREEP='{ platen = "top"; component = "uz"; control = "force"; values = [ 2.0e3, 2.0e3 ]; }'
VISCO='leonov = { chain = ( { E = 0.5e9; theta = 2.0; } ); };'
FRAC='fracture = { f_t = 5.0e6; f_s = 40.0e6; G_ft = 1500.0; G_fs = 7500.0; mu0 = 0.2; friction = "linear"; };'
KSP='petsc = { rtol = 1e-11; };'

# the largest difference of the loaded platen's displacement and force
# (relative to their largest values in the run) and of external work and
# dissipated energy (relative to the final external work); 1 if the
# cracked facet counts or the row counts differ
diffs() {
  awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "cracked_facets") c = i; next }
    NR == FNR { if (FNR > 1) { u[FNR] = $3; f[FNR] = $4; we[FNR] = $5; di[FNR] = $8; cr[FNR] = $c;
      if ($3 * $3 > um) um = $3 * $3; if ($4 * $4 > fm) fm = $4 * $4; if ($5 * $5 > wm) wm = $5 * $5 }; rows0++; next }
    FNR > 1 { rows++; d = ($4 - f[FNR]) ^ 2 / fm; e = ($3 - u[FNR]) ^ 2 / um; if (e > d) d = e; if (d > wf) wf = d;
      d = ($5 - we[FNR]) ^ 2 / wm; if (d > we2) we2 = d;
      d = ($8 - di[FNR]) ^ 2 / wm; if (d > we2) we2 = d;
      if ($c != cr[FNR]) bad = 1 }
    END { printf "%.2e %.2e %d\n", sqrt(wf), sqrt(we2), bad || rows == 0 || rows != rows0 }' "$1" "$2"
}

# One process against two ranks. Elastic and viscoelastic equilibria are
# unique: both runs converge to |R| <= 1e-9 of the force scale with Krylov
# solves to 1e-11 on the true residual, and differ only in the order of
# the sums and in the Krylov iterates (GAMG aggregates follow the
# partition), so they agree to about cond(K) x 1e-9; 1e-6 of the largest
# force and energy is required, as for PETSc against SuiteSparse
# (test_run_petsc.sh). With fracture the converged state at damage onset is
# not unique within the residual tolerance, so the tolerance is 1e-6 + 1.5
# x the spread of two one-process runs that differ only in the line
# search, measured in the same run (printed).
for case in elastic creep fracture; do
  case $case in
    elastic) mat=""; ch=$TENSION ;;
    creep) mat=$VISCO; ch=$CREEP ;;
    fracture) mat="$VISCO $FRAC"; ch=$TENSION ;;
  esac
  # the softening tangent: MUMPS (distributed LU), as recommended for
  # softening; GAMG-GMRES needs hundreds of iterations there, each of them
  # a few collective calls between the ranks
  ksp=$KSP; [ $case = fracture ] && ksp='petsc = { rtol = 1e-11; pc = "mumps"; };'
  cfg p1_$case "$mat" "$ch" "$ksp" > "$w/p1_$case.cfg"
  "$LDPMP" -q run "$w/p1_$case.cfg" 2>"$w/err"; rc=$?
  ok $rc "$case: one process ($(head -c 160 "$w/err"))"
  ftol=1e-6; etol=1e-6
  if [ $case = fracture ]; then
    cfg nols_$case "$mat" "$ch" "$ksp line_search = false;" > "$w/nols_$case.cfg"
    "$LDPMP" -q run "$w/nols_$case.cfg" 2>"$w/err"
    set -- $(diffs "$w/out/p1_$case/run.csv" "$w/out/nols_$case/run.csv")
    ftol=$(awk -v s="$1" 'BEGIN { printf "%.2e", 1e-6 + 1.5 * s }')
    etol=$(awk -v s="$2" 'BEGIN { printf "%.2e", 1e-6 + 1.5 * s }')
    echo "# fracture: one process with and without line search differ by $1 (displacement, force), $2 (energies)"
  fi
  cfg p2_$case "$mat" "$ch" "$ksp" 4 > "$w/p2_$case.cfg"
  mpirun2 -q run "$w/p2_$case.cfg" >"$w/out_p2" 2>"$w/err"; rc=$?
  set -- $(diffs "$w/out/p1_$case/run.csv" "$w/out/p2_$case/run.csv" 2>/dev/null) x x 1
  awk -v f="$1" -v e="$2" -v t="$etol" -v tf="$ftol" -v c="$3" -v r=$rc 'BEGIN { exit !(r == 0 && c == 0 && f + 0 <= tf + 0 && e + 0 <= t + 0) }'
  ok $? "$case: 2 ranks = one process: displacement and force to $1 (<= $ftol), energies to $2 (<= $etol), cracked facets and rows equal (exit $rc) $(head -c 200 "$w/err")"
done
cracked() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "cracked_facets") c = i } END { print $c + 0 }' "$1"; }
[ "$(cracked "$w/out/p1_fracture/run.csv")" -gt 0 ]
ok $? "the fracture case cracks facets ($(cracked "$w/out/p1_fracture/run.csv") at the end)"
awk -F, 'NR == 2 { u0 = $3 } END { exit !($3 > 1.05 * u0 && $3 > 0) }' "$w/out/p2_creep/run.csv"
ok $? "creep: the displacement grows under the constant force on 2 ranks ($(awk -F, 'NR == 2 { a = $3 } END { print a " -> " $3 " m" }' "$w/out/p2_creep/run.csv"))"

# a checkpoint written on 2 ranks restarts on one process: the creep run
# stopped after step 4 of 8 on 2 ranks and continued on one gives the
# uninterrupted one-process run to the solver tolerance (as above)
cfg rs_creep "$VISCO" "$CREEP" "$KSP" 0 1 > "$w/rs_creep.cfg"
mpirun2 -q run --stop-after 4 "$w/rs_creep.cfg" >/dev/null 2>"$w/err"; rc1=$?
"$LDPMP" -q run --restart "$w/rs_creep.cfg" 2>>"$w/err"; rc=$?
set -- $(diffs "$w/out/p1_creep/run.csv" "$w/out/rs_creep/run.csv" 2>/dev/null) x x 1
awk -v f="$1" -v e="$2" -v c="$3" -v r=$rc -v r1=$rc1 'BEGIN { exit !(r1 == 0 && r == 0 && c == 0 && f + 0 <= 1e-6 && e + 0 <= 1e-6) }'
ok $? "creep stopped at step 4 on 2 ranks, restarted on one = one process: displacement and force to $1, energies to $2 (<= 1e-6; exit $rc1, $rc) $(head -c 200 "$w/err")"

# restart on the same P is bit-exact: the fracture run (MUMPS; crack
# exclusion, damage) and the creep run stopped after step 4 on 2 ranks
# (checkpoint gathered by rank 0) and continued on 2 ranks give the
# uninterrupted 2-rank run's run.csv, every column but the timings
untimed() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /_seconds$/ }
           { s = ""; for (i = 1; i <= NF; i++) if (keep[i]) s = s $i ","; print s }' "$1"
}
for case in fracture creep; do
  case $case in
    creep) mat=$VISCO; ch=$CREEP; ksp=$KSP ;;
    fracture) mat="$VISCO $FRAC"; ch=$TENSION; ksp='petsc = { rtol = 1e-11; pc = "mumps"; };' ;;
  esac
  cfg rs2_$case "$mat" "$ch" "$ksp" 0 1 > "$w/rs2_$case.cfg"
  mpirun2 -q run --stop-after 4 "$w/rs2_$case.cfg" >/dev/null 2>"$w/err"; rc1=$?
  mpirun2 -q run --restart "$w/rs2_$case.cfg" >/dev/null 2>>"$w/err"; rc=$?
  untimed "$w/out/p2_$case/run.csv" > "$w/a.csv"
  untimed "$w/out/rs2_$case/run.csv" > "$w/b.csv"
  [ $rc1 -eq 0 ] && [ $rc -eq 0 ] && [ "$(wc -l < "$w/b.csv")" -eq 9 ] && cmp -s "$w/a.csv" "$w/b.csv"
  ok $? "$case stopped at step 4 on 2 ranks, restarted on 2 = the uninterrupted 2-rank run, bit for bit (exit $rc1, $rc; $(diff "$w/a.csv" "$w/b.csv" | head -3 | cut -c1-160)) $(head -c 200 "$w/err")"
done
[ "$(cracked "$w/out/rs2_fracture/run.csv")" -gt 0 ]
ok $? "the restarted fracture run cracks facets"

# a one-process checkpoint continues on 2 ranks: creep stopped at step 4
# on one process, restarted on 2 = the one-process run to the tolerance
cfg rs1_creep "$VISCO" "$CREEP" "$KSP" 0 1 > "$w/rs1_creep.cfg"
"$LDPMP" -q run --stop-after 4 "$w/rs1_creep.cfg" 2>"$w/err"; rc1=$?
mpirun2 -q run --restart "$w/rs1_creep.cfg" >/dev/null 2>>"$w/err"; rc=$?
set -- $(diffs "$w/out/p1_creep/run.csv" "$w/out/rs1_creep/run.csv" 2>/dev/null) x x 1
awk -v f="$1" -v e="$2" -v c="$3" -v r=$rc -v r1=$rc1 'BEGIN { exit !(r1 == 0 && r == 0 && c == 0 && f + 0 <= 1e-6 && e + 0 <= 1e-6) }'
ok $? "creep stopped at step 4 on one process, restarted on 2 ranks = one process: displacement and force to $1, energies to $2 (<= 1e-6; exit $rc1, $rc) $(head -c 200 "$w/err")"

# the frames rank 0 writes hold every rank's facets (gathered at output
# times): the last facet frame of the 2-rank fracture run = the
# one-process one (damage, crack opening, normal stress) to the
# tolerance, relative to each field's largest value
PY=${PYTHON:-python3}
if command -v "$PY" >/dev/null 2>&1; then
  r=$("$PY" - "$w/out/p1_fracture/facets_000008.vtu" "$w/out/p2_fracture/facets_000008.vtu" <<'PYEOF'
import re, struct, sys
def arrays(path):
    b = open(path, 'rb').read()
    head, data = b.split(b'<AppendedData encoding="raw">', 1)
    data = data[data.index(b'_') + 1:]
    out = {}
    for m in re.finditer(rb'<DataArray type="Float64" Name="([^"]+)"[^>]*offset="(\d+)"', head):
        off = int(m.group(2))
        n = struct.unpack_from('<Q', data, off)[0] // 8
        out[m.group(1).decode()] = struct.unpack_from('<%dd' % n, data, off + 8)
    return out
a, b = arrays(sys.argv[1]), arrays(sys.argv[2])
worst = 0.0
for name in ('damage', 'crack_opening_m', 'sigma_N_Pa'):
    x, y = a[name], b[name]
    if len(x) != len(y):
        print('1e300'); sys.exit()
    scale = max(abs(v) for v in x) or 1.0
    worst = max(worst, max(abs(p - q) for p, q in zip(x, y)) / scale)
print('%.2e %d' % (worst, sum(1 for v in a['damage'] if v > 0)))
PYEOF
  )
  set -- $r x x
  awk -v d="$1" -v t="$ftol" 'BEGIN { exit !(d + 0 <= t + 0) }'
  ok $? "2 ranks: the last facet frame = one process's: damage, crack opening, sigma_N to $1 (<= $ftol) over $2 damaged facets"
else
  n=$((n+1)); echo "ok $n # SKIP no $PY to read the frames"
fi

# rank 0 alone writes: its folder has the run's files, the other rank's
# scratch folder is gone, nothing else was written
[ -s "$w/out/p2_elastic/run.csv" ] && [ -s "$w/out/p2_elastic/run.json" ] &&
  ls "$w/out/p2_elastic/" | grep -q 'facets.*vt' && [ -z "$(ls -A "$w/tmp")" ]
ok $? "2 ranks: run.csv, run.json and VTK frames in the run's folder, no scratch left ($(ls -A "$w/tmp" | head -3))"
[ ! -s "$w/out_p2" ] || ! grep -v '^$' "$w/out_p2" | sort | uniq -d | grep -q .
ok $? "2 ranks: standard output printed once (by rank 0)"

# a Krylov method that cannot converge on 2 ranks: cuts, then both stop
cfg kspfail "" "$TENSION" 'max_cuts = 2; petsc = { ksp = "cg"; pc = "none"; max_iterations = 2; };' > "$w/kspfail.cfg"
mpirun2 -q run "$w/kspfail.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 1 ] && grep -q "step 1 .*no convergence after 2 step cuts" "$w/err" && grep -q "KSP (cg, none) did not converge" "$w/err"
ok $? "2 ranks, KSP not converging: step cuts, then exit 1 naming the step and the KSP, no hang (exit $rc; $(grep -m1 'error' "$w/err" | head -c 300))"

# not distributed yet: refused with exit 2 and the key, nothing written
rm -rf "$w/out"
cfg ss "" "$TENSION" "" | sed 's/backend = "petsc";/backend = "suitesparse";/' > "$w/ss.cfg"
mpirun2 -q run "$w/ss.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "ss.cfg:[0-9]*: solver.backend: expected \"petsc\" on 2 MPI ranks" "$w/err" && [ ! -e "$w/out" ]
ok $? "2 ranks with the SuiteSparse backend: exit 2 naming solver.backend (exit $rc)"
cfg st "$VISCO" "$CREEP" 'time_integration = "adaptive";' > "$w/st.cfg"
mpirun2 -q run "$w/st.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "st.cfg:[0-9]*: solver.time_integration: expected \"grid\" or \"structure\" on 2 MPI ranks" "$w/err" && [ ! -e "$w/out" ]
ok $? "2 ranks with the adaptive step: exit 2 (exit $rc)"
cfg ee "$VISCO" "$CREEP" "" > "$w/ee.cfg"
mpirun2 -q run --error-estimate "$w/ee.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q -- "--error-estimate: not available on 2 MPI ranks" "$w/err" && [ ! -e "$w/out" ]
ok $? "2 ranks with --error-estimate: exit 2 (exit $rc)"

echo "1..$n"
[ $failed -eq 0 ]
