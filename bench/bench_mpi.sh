#!/bin/sh
# make bench: strong scaling of `ldpmp run` from one process to 2 MPI ranks
# on the PETSc backend (GAMG-CG), same input, same run: wall time of the
# facet pass, the assembly and the linear solve (preconditioner set-up +
# Krylov solves) on rank 0, their parallel efficiency T1 / (2 T2), and the
# communication per step against the partition's edge cut. The default
# problem is an elastic 40 mm cube (about 29k unknowns, 360k facets: the
# solve is not start-up dominated); LDPMP_BENCH_MPI_SIZE (m) changes its
# side. The machine's load is printed: on a shared machine the ratios are
# only as good as the load was steady.
: "${LDPMP:=./ldpmp}"
MPIEXEC=${MPIEXEC:-mpiexec}
if [ "${LDPMP_HAVE_PETSC:-yes}" = no ]; then
  echo "bench_mpi: ldpmp built without PETSc/MPI, skipped"; exit 0
fi
command -v "$MPIEXEC" >/dev/null 2>&1 || { echo "bench_mpi: no $MPIEXEC, skipped"; exit 0; }
. "$(dirname "$0")/../tests/mpi_env.sh"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-bench-mpi.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT
size=${LDPMP_BENCH_MPI_SIZE:-0.040}
cat > "$w/b.cfg" <<CFG
specimen = { shape = "box"; size = [$size, $size, $size]; };
particles = { d_min = 1.6e-3; d_max = 2.4e-3; volume_fraction = 0.3; seed = 3;
              allow_shortfall = true; surface_nodes = "local"; };
material = { E = 3.0e9; nu = 0.3; };
boundary = { platens = ( { name = "bottom"; face = "z-"; }, { name = "top"; face = "z+"; } ); };
loading = { segments = ( { duration = 1.0; steps = 3; } );
  channels = ( { platen = "top"; component = "uz"; control = "displacement"; values = [ 1.0e-4 ]; } ); };
solver = { rtol = 1e-9; backend = "petsc"; petsc = { rtol = 1e-10; }; };
output = { name = "b"; vtk_every = 0; checkpoint_every = 0; plot = false; };
CFG
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) on $(getconf _NPROCESSORS_ONLN) cores"
"$LDPMP" run -o "$w/p1" "$w/b.cfg" 2>"$w/log1" >/dev/null || { cat "$w/log1"; exit 1; }
timeout 1800 "$MPIEXEC" --oversubscribe -n 2 "$LDPMP" run -o "$w/p2" "$w/b.cfg" \
  2>"$w/log2" >/dev/null || { cat "$w/log2"; exit 1; }
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
grep -m1 'solver:' "$w/log1" | sed 's/^ldpmp: /problem: /'
grep -m1 'edge cut' "$w/log2" | sed 's/^ldpmp: linear solver (petsc): /partition: /'
# sums over the steps of run.csv (rank 0's times)
sums() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
  { f += $h["facet_seconds"]; a += $h["assembly_seconds"]; it += $h["newton_iterations"]; n++ }
  END { printf "%.6g %.6g %d %d\n", f, a, it, n }' "$1"; }
lin() { sed -n 's/.*factorisations (\([0-9.e+-]*\) s), [0-9]* solves (\([0-9.e+-]*\) s.*/\1 \2/p' "$1" | tail -1; }
kits() { sed -n 's/.*solves ([0-9.e+-]* s, \([0-9]*\) Krylov iterations.*/\1/p' "$1" | tail -1; }
set -- $(sums "$w/p1/b/run.csv") $(lin "$w/log1") $(sums "$w/p2/b/run.csv") $(lin "$w/log2")
bytes=$(sed -n 's/.*ranks: \([0-9.e+]*\) bytes.*/\1/p' "$w/log2" | tail -1)
gath=$(sed -n 's/.*and \([0-9.e+]*\) bytes of facet states gathered.*/\1/p' "$w/log2" | tail -1)
cut=$(sed -n 's/.*edge cut \([0-9]*\) of \([0-9]*\).*/\1/p' "$w/log2" | head -1)
dofs=$(sed -n 's/.*solver: \([0-9]*\) nodes, \([0-9]*\) facets, \([0-9]*\) unknowns.*/\1 \2 \3/p' "$w/log1" | head -1)
awk -v f1="$1" -v a1="$2" -v fa1="$5" -v so1="$6" \
    -v f2="$7" -v a2="$8" -v fa2="${11}" -v so2="${12}" -v it="$9" -v steps="${10}" \
    -v bytes="${bytes:-0}" -v gath="${gath:-0}" -v cut="${cut:-0}" -v dofs="$dofs" \
    -v k1="$(kits "$w/log1")" -v k2="$(kits "$w/log2")" 'BEGIN {
  split(dofs, d, " "); nodes = d[1]; facets = d[2]; unknowns = d[3]
  L1 = fa1 + so1; L2 = fa2 + so2
  printf "phase          1 rank (s)  2 ranks (s)  speed-up  efficiency T1/(2 T2)\n"
  printf "facet pass     %10.4g  %11.4g  %8.3f  %6.3f\n", f1, f2, f1 / f2, f1 / (2 * f2)
  printf "assembly       %10.4g  %11.4g  %8.3f  %6.3f\n", a1, a2, a1 / a2, a1 / (2 * a2)
  printf "linear solve   %10.4g  %11.4g  %8.3f  %6.3f  (PC set-up + KSP solves)\n", L1, L2, L1 / L2, L1 / (2 * L2)
  printf "  PC set-up    %10.4g  %11.4g  %8.3f  %6.3f\n", fa1, fa2, fa1 / fa2, fa1 / (2 * fa2)
  printf "  KSP solves   %10.4g  %11.4g  %8.3f  %6.3f\n", so1, so2, so1 / so2, so1 / (2 * so2)
  if (k1 > 0 && k2 > 0) printf "  Krylov iterations %d (1 rank), %d (2 ranks); seconds per iteration %.4g, %.4g: efficiency per iteration %.3f\n", k1, k2, so1 / k1, so2 / k2, (so1 / k1) / (2 * so2 / k2)
  # per residual evaluation (iterations + 1 per step)
  ev = (it + steps) / steps
  # ghost model: each cut edge needs at most one node (6 doubles) across,
  # both ways, per evaluation
  ghost = ev * cut * 2 * 6 * 8
  # the replicated Newton vectors: the force vector (6 doubles a node)
  # to rank 0 and back per evaluation
  repl = ev * 2 * 6 * nodes * 8
  step = (bytes - gath) / steps
  printf "communication per step: %.4g bytes measured (ldpmp exchanges, %d Newton iterations in %d steps; without the %.4g bytes of facet states gathered on rank 0 for the last frame)\n", step, it, steps, gath
  printf "ghost-exchange model per step: %.4g bytes (%d cut edges x 2 x 48 bytes x %.2f evaluations)\n", ghost, cut, ev
  printf "replicated force vector per step: %.4g bytes (%d nodes x 48 bytes x 2 x %.2f evaluations); the solution to every rank (PETSc, not counted above): %.4g bytes per solve\n", repl, nodes, ev, unknowns * 8
  if (ghost > 0) printf "ratio measured / ghost model: %.3g\n", step / ghost
}'
