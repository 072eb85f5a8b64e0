#!/bin/sh
# solver.backend = "petsc" end to end on a small prism in tension: the
# elastic, viscoelastic and fracturing runs give the SuiteSparse results to
# the solver tolerance with GAMG-CG, BoomerAMG and MUMPS; a Krylov solve that
# does not converge cuts the step and then stops the run (exit 1, named);
# input errors exit 2 with nothing written. Without PETSc in the build:
# selecting the backend is an input error (exit 2).
n=0; failed=0
ok() { n=$((n+1)); if [ "$1" -eq 0 ]; then echo "ok $n - $2"; else echo "not ok $n - $2"; failed=$((failed+1)); fi; }
: "${LDPMP:=./ldpmp}"
# under AddressSanitizer: full stacks, so that tests/fuzz/lsan.supp can
# recognise OpenMPI's own allocations (its libraries have no frame
# pointers), and OpenMPI's components kept loaded so that they have names
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0"
OMPI_MCA_mca_base_component_disable_dlclose=1
export ASAN_OPTIONS OMPI_MCA_mca_base_component_disable_dlclose
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-petsc.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT

# $1 name, $2 material extra (chain, fracture), $3 unused, $4 solver keys
cfg() {
cat <<CFG
specimen = { shape = "box"; size = [0.010, 0.010, 0.012]; };
particles = { d_min = 2.0e-3; d_max = 3.0e-3; volume_fraction = 0.25; seed = 5; allow_shortfall = true; };
material = {
  E = 3.0e9; nu = 0.3; $2
};
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = { segments = ( { duration = 1.0; steps = 4; }, { duration = 1.0; steps = 4; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 6.0e-5, 1.2e-4 ]; } ); };
solver = { rtol = 1e-9; $4 };
output = { name = "$1"; directory = "$w/out"; vtk_every = 0; checkpoint_every = 0; plot = false; };
CFG
}
VISCO='leonov = { chain = ( { E = 0.5e9; theta = 2.0; } ); };'
FRAC='fracture = { f_t = 5.0e6; f_s = 40.0e6; G_ft = 1500.0; G_fs = 7500.0; mu0 = 0.2; friction = "linear"; };'

if [ "${LDPMP_HAVE_PETSC:-yes}" = no ]; then
  cfg nopetsc "" - 'backend = "petsc";' > "$w/np.cfg"
  "$LDPMP" -q run "$w/np.cfg" >/dev/null 2>"$w/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "np.cfg:[0-9]*: solver.backend: .*built without PETSc" "$w/err" && [ ! -e "$w/out" ]
  ok $? "built without PETSc: solver.backend = petsc is an input error ($(head -c 200 "$w/err"))"
  echo "1..$n"; [ $failed -eq 0 ]; exit
fi

# $1 reference run.csv, $2 run.csv: prints the largest difference of the
# force (relative to the largest force of the run) and of the energies
# (external work, dissipated; relative to the final external work), and whether the cracked facet counts
# differ
diffs() {
  awk -F, 'FNR == 1 { for (i = 1; i <= NF; i++) if ($i == "cracked_facets") c = i }
    NR == FNR { if (FNR > 1) { f[FNR] = $4; we[FNR] = $5; di[FNR] = $8; cr[FNR] = $c;
      if ($4 * $4 > fm) fm = $4 * $4; if ($5 * $5 > wm) wm = $5 * $5; if ($8 * $8 > dm) dm = $8 * $8 }; next }
    FNR > 1 { rows++; d = ($4 - f[FNR]) ^ 2 / fm; if (d > wf) wf = d;
      d = ($5 - we[FNR]) ^ 2 / wm; if (d > we2) we2 = d;
      d = ($8 - di[FNR]) ^ 2 / wm; if (d > we2) we2 = d;
      if ($c != cr[FNR]) bad = 1 }
    END { printf "%.2e %.2e %d\n", sqrt(wf), sqrt(we2), bad || rows == 0 || !c }' "$1" "$2"
}

# the three cases on SuiteSparse (reference) and PETSc, solver.rtol 1e-9,
# Krylov rtol 1e-11 (true residual). Elastic and viscoelastic equilibria are
# unique: two Newton solutions converged to |R| <= 1e-9 F agree to about
# cond(K) 1e-9; 1e-6 of the largest force and energy is required. With
# fracture the converged state at damage onset is not unique within the
# residual tolerance (a facet may end its step loading or unloading): two
# SuiteSparse runs that differ only in the line search already differ (by
# ~3e-6 in force and ~2e-4 in the energies, all of it from the first step);
# force and energies are required to 1e-6 + 1.5 x that SuiteSparse spread,
# measured in the same run (printed)
for case in elastic visco fracture; do
  case $case in
    elastic) mat="" ;;
    visco) mat=$VISCO ;;
    fracture) mat="$VISCO $FRAC" ;;
  esac
  cfg ref_$case "$mat" - "" > "$w/ref_$case.cfg"
  "$LDPMP" -q run "$w/ref_$case.cfg" 2>"$w/err"; rc=$?
  ok $rc "$case: SuiteSparse reference run ($(head -c 160 "$w/err"))"
  etol=1e-6; ftol=1e-6
  if [ $case = fracture ]; then
    cfg nols_$case "$mat" - "line_search = false;" > "$w/nols_$case.cfg"
    "$LDPMP" -q run "$w/nols_$case.cfg" 2>"$w/err"
    set -- $(diffs "$w/out/ref_$case/run.csv" "$w/out/nols_$case/run.csv")
    ftol=$(awk -v s="$1" 'BEGIN { printf "%.2e", 1e-6 + 1.5 * s }')
    etol=$(awk -v s="$2" 'BEGIN { printf "%.2e", 1e-6 + 1.5 * s }')
    echo "# fracture: SuiteSparse with and without line search differ by $1 (force), $2 (energies)"
  fi
  for pc in gamg hypre mumps; do
    [ $case = elastic ] || [ $pc = gamg ] || [ $case = fracture ] || continue
    cfg ${pc}_$case "$mat" - "backend = \"petsc\"; petsc = { pc = \"$pc\"; rtol = 1e-11; };" > "$w/${pc}_$case.cfg"
    "$LDPMP" -q run "$w/${pc}_$case.cfg" 2>"$w/err"; rc=$?
    set -- $(diffs "$w/out/ref_$case/run.csv" "$w/out/${pc}_$case/run.csv" 2>/dev/null) x x 1
    awk -v f="$1" -v e="$2" -v t="$etol" -v tf="$ftol" -v c="$3" -v r=$rc 'BEGIN { exit !(r == 0 && c == 0 && f + 0 <= tf + 0 && e + 0 <= t + 0) }'
    ok $? "$case: petsc $pc = SuiteSparse: force to $1 (<= $ftol), energies to $2 (<= $etol), cracked facets equal $(head -c 160 "$w/err")"
  done
done
cracked() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "cracked_facets") c = i } END { print c ? $c : -1 }' "$1"; }
[ "$(cracked "$w/out/ref_fracture/run.csv")" -gt 0 ]
ok $? "the fracture case cracks facets ($(cracked "$w/out/ref_fracture/run.csv"))"

# a Krylov method that cannot converge: every step is cut, then the run stops
cfg kspfail "" - 'backend = "petsc"; max_cuts = 2; petsc = { ksp = "cg"; pc = "none"; max_iterations = 2; };' > "$w/kspfail.cfg"
"$LDPMP" -q run "$w/kspfail.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 1 ] && grep -q "step 1 .*no convergence after 2 step cuts" "$w/err" && grep -q "KSP (cg, none) did not converge" "$w/err"
ok $? "KSP not converging: step cuts, then exit 1 naming the step and the KSP ($(head -c 300 "$w/err" | tr '\n' ' '))"

# input errors: exit 2, FILE:LINE: key, nothing written
rm -rf "$w/out"
cfg bad1 "" - 'linear = "klu"; backend = "petsc";' > "$w/bad1.cfg"
"$LDPMP" -q run "$w/bad1.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad1.cfg:[0-9]*: solver.linear: " "$w/err" && [ ! -e "$w/out" ]
ok $? "solver.linear with the petsc backend: exit 2 ($(head -c 200 "$w/err"))"
cfg bad2 "" - 'petsc = { pc = "hypre"; };' > "$w/bad2.cfg"
"$LDPMP" -q run "$w/bad2.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad2.cfg:[0-9]*: solver.petsc: expected only with solver.backend" "$w/err" && [ ! -e "$w/out" ]
ok $? "solver.petsc without the petsc backend: exit 2"
cfg bad3 "" - 'backend = "petsc"; petsc = { options = "ksp_type gmres"; };' > "$w/bad3.cfg"
"$LDPMP" -q run "$w/bad3.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad3.cfg:[0-9]*: solver.petsc.options: expected PETSc options" "$w/err" && [ ! -e "$w/out" ]
ok $? "a malformed PETSc options string: exit 2"
cfg bad4 "" - 'backend = "petsc"; petsc = { pc = "ilu"; };' > "$w/bad4.cfg"
"$LDPMP" -q run "$w/bad4.cfg" >/dev/null 2>"$w/err"; rc=$?
[ $rc -eq 2 ] && grep -q "bad4.cfg:[0-9]*: solver.petsc.pc" "$w/err" && [ ! -e "$w/out" ]
ok $? "an unknown preconditioner: exit 2"

# the pass-through string reaches PETSc (-ksp_type overrides the key)
cfg pass "" - 'backend = "petsc"; petsc = { ksp = "cg"; pc = "none"; max_iterations = 2; options = "-ksp_type preonly -pc_type lu"; };' > "$w/pass.cfg"
"$LDPMP" -q run "$w/pass.cfg" >/dev/null 2>"$w/err"; rc=$?
ok $rc "options \"-ksp_type preonly -pc_type lu\" override ksp/pc (the run that fails with cg/none converges)"

echo "1..$n"
[ $failed -eq 0 ]
