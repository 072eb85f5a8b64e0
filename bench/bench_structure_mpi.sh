#!/bin/sh
# make bench: the structure-level integrator (solver.time_integration =
# "structure") on the creep example's specimen (examples/creep: 15 mm cube,
# four Maxwell units, constant force) on three backends in the same run:
# serial (serial N_Vectors, SuiteSparse), PETSc on one process (nvecpetsc,
# KSP/PC) and PETSc on 2 MPI ranks. Prints the CPU time of each (user +
# system of every process of the run), the wall time and the ratios against
# the serial run, and the largest difference of the platen displacement
# against it. The machine's load is printed: on a shared machine the ratios
# are only as good as the load was steady.
: "${LDPMP:=./ldpmp}"
: "${top_srcdir:=$(cd "$(dirname "$0")/.." && pwd)}"
MPIEXEC=${MPIEXEC:-mpiexec}
if [ "${LDPMP_HAVE_PETSC:-yes}" = no ]; then
  echo "bench_structure_mpi: ldpmp built without PETSc/MPI, skipped"; exit 0
fi
command -v "$MPIEXEC" >/dev/null 2>&1 || { echo "bench_structure_mpi: no $MPIEXEC, skipped"; exit 0; }
. "$(dirname "$0")/../tests/mpi_env.sh"
w=$(mktemp -d "${TMPDIR:-/tmp}/ldpmp-bench-stmpi.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT
hold=${LDPMP_BENCH_STRUCTURE_HOLD:-1.0e6}
steps=${LDPMP_BENCH_STRUCTURE_STEPS:-10}
# the creep example, its hold shortened, with the structure integrator
sed -e "s/{ duration = 3.156e8; steps = 40; growth = 1.5; }/{ duration = $hold; steps = $steps; growth = 1.5; }/" \
    -e 's/^output = .*/output = { name = "b"; vtk_every = 0; checkpoint_every = 0; plot = false; };/' \
    "$top_srcdir/examples/creep/creep.cfg" > "$w/ser.cfg"
echo 'solver = { time_integration = "structure"; time_rtol = 1e-6; };' >> "$w/ser.cfg"
sed 's/^solver = { /solver = { backend = "petsc"; /' "$w/ser.cfg" > "$w/petsc.cfg"
# CPU time (user + system of the run and all its processes) and wall time;
# $1 the log file
run() {
  python3 - "$@" <<'PY'
import resource, subprocess, sys, time
t = time.time()
rc = subprocess.run(sys.argv[2:], stdout=subprocess.DEVNULL,
                    stderr=open(sys.argv[1], "w")).returncode
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print("%d %.3f %.3f" % (rc, r.ru_utime + r.ru_stime, time.time() - t))
PY
}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) on $(getconf _NPROCESSORS_ONLN) cores"
set -- $(run "$w/ser.log" "$LDPMP" run -o "$w/ser" "$w/ser.cfg"); rs=$1 cs=$2 ws=$3
set -- $(run "$w/p1.log" "$LDPMP" run -o "$w/p1" "$w/petsc.cfg"); r1=$1 c1=$2 w1=$3
set -- $(run "$w/p2.log" timeout 3600 "$MPIEXEC" --oversubscribe -n 2 "$LDPMP" run -o "$w/p2" "$w/petsc.cfg"); r2=$1 c2=$2 w2=$3
echo "load after:  $(cut -d' ' -f1-3 /proc/loadavg)"
if [ "$rs" != 0 ] || [ "$r1" != 0 ] || [ "$r2" != 0 ]; then
  echo "bench_structure_mpi: a run failed (exit $rs, $r1, $r2)"
  tail -3 "$w/ser.log" "$w/p1.log" "$w/p2.log"; exit 1
fi
grep -m1 'solver:' "$w/ser.log" | sed 's/^ldpmp: /problem: /'
grep -m1 'time integration' "$w/ser.log" | sed 's/^ldpmp: //'
grep -m1 'nvecpetsc' "$w/p2.log" | sed 's/^ldpmp: //'
python3 - "$w" "$cs" "$ws" "$c1" "$w1" "$c2" "$w2" <<'PY'
import csv, sys
w = sys.argv[1]
cs, ws, c1, w1, c2, w2 = map(float, sys.argv[2:])
def col(name):
    return [float(r["top_uz_disp_m"]) for r in csv.DictReader(open("%s/%s/b/run.csv" % (w, name)))]
s = col("ser")
sc = max(abs(x) for x in s)
steps = sum(int(r["cv_steps"]) for r in csv.DictReader(open(w + "/ser/b/run.csv")))
print("CVODE steps (serial): %d" % steps)
print("%-22s %10s %8s %10s %8s %14s" % ("backend", "CPU s", "CPU/ser", "wall s", "wall/ser", "max |du|/|u|"))
for name, c, t, d in (("serial (SuiteSparse)", cs, ws, s), ("petsc, 1 process", c1, w1, col("p1")),
                      ("petsc, 2 ranks", c2, w2, col("p2"))):
    diff = max(abs(a - b) for a, b in zip(s, d)) / sc
    print("%-22s %10.2f %8.2f %10.2f %8.2f %14.2e" % (name, c, c / cs, t, t / ws, diff))
PY
