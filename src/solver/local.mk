## src/solver: build fragment (owned by the module): boundary conditions,
## loading history, the solver (reduction, Newton) and the SuiteSparse
## adapter, and their tests.
pkginclude_HEADERS += include/ldpmp/solver.h include/ldpmp/linsolve.h \
	include/ldpmp/bc.h include/ldpmp/loading.h include/ldpmp/ts_structure.h
libldpmp_la_SOURCES += src/solver/bc.c src/solver/loading.c \
	src/solver/solver.c src/solver/newton.c src/solver/solver_impl.h \
	src/solver/linsolve.c src/solver/linsolve_suitesparse.c \
	src/solver/linsolve_policy.c \
	src/solver/blas_threads.c src/solver/blas_threads.h \
	src/solver/partition.c src/solver/partition.h \
	src/solver/control_indirect.c \
	src/solver/control_dissipation.c \
	src/solver/ts_structure_cvode.c src/solver/ts_structure_nvector.c \
	src/solver/ts_structure_model.c src/solver/ts_structure_impl.h \
	src/solver/ts_structure_sunls.c src/solver/ts_structure_sunls.h \
	src/solver/ts_structure_backend.h
if LDPMP_PETSC
# the PETSc adapter, alone compiled with PETSc's and MPI's flags
noinst_LTLIBRARIES += libldpmp_petsc.la
libldpmp_petsc_la_SOURCES = src/solver/linsolve_petsc.c \
	src/solver/linsolve_petsc_dist.c src/solver/linsolve_petsc_split.c \
	src/solver/linsolve_petsc_impl.h src/solver/ts_structure_petsc.c
libldpmp_petsc_la_CPPFLAGS = $(LDPMP_SRC_CPPFLAGS) $(PETSC_CFLAGS)
libldpmp_petsc_la_CFLAGS = $(AM_CFLAGS) $(LDPMP_VISIBILITY_CFLAGS)
libldpmp_la_LIBADD += libldpmp_petsc.la
endif
EXTRA_DIST += src/solver/linsolve_petsc.c src/solver/linsolve_petsc_dist.c \
	src/solver/linsolve_petsc_split.c \
	src/solver/linsolve_petsc_impl.h src/solver/ts_structure_petsc.c
check_PROGRAMS += tests/test_solver
tests_test_solver_SOURCES = tests/test_solver.c tests/mesh_util.h
tests_test_solver_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_solver
check_PROGRAMS += tests/test_solver_shift
tests_test_solver_shift_SOURCES = tests/test_solver_shift.c tests/mesh_util.h \
	tests/platen_rig.h
tests_test_solver_shift_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_solver_shift
check_PROGRAMS += tests/test_linsolve_petsc
tests_test_linsolve_petsc_SOURCES = tests/test_linsolve_petsc.c tests/mesh_util.h
tests_test_linsolve_petsc_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_linsolve_petsc tests/test_run_petsc.sh tests/test_run_mpi.sh \
	tests/test_run_structure_mpi.sh
EXTRA_DIST += tests/mpi_env.sh tests/test_run_petsc.sh tests/test_run_mpi.sh \
	tests/test_run_structure_mpi.sh
check_PROGRAMS += tests/test_ts_structure
tests_test_ts_structure_SOURCES = tests/test_ts_structure.c tests/mesh_util.h \
	verification/common/vstructure.h \
	tests/platen_rig.h
tests_test_ts_structure_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_ts_structure
bench_programs += bench/bench_petsc
BENCH_PROGRAMS_RUN += bench/bench_petsc
bench_bench_petsc_SOURCES = bench/bench_petsc.c
bench_bench_petsc_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
bench_programs += bench/bench_structure
BENCH_PROGRAMS_RUN += bench/bench_structure
bench_bench_structure_SOURCES = bench/bench_structure.c \
	verification/common/vstructure.h tests/platen_rig.h
bench_bench_structure_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
bench_programs += bench/bench_linsolve
BENCH_PROGRAMS_RUN += bench/bench_linsolve
bench_bench_linsolve_SOURCES = bench/bench_linsolve.c tests/tension_util.h
bench_bench_linsolve_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
bench_bench_linsolve_LDFLAGS = $(AM_LDFLAGS) -static
check_PROGRAMS += tests/test_linsolve
tests_test_linsolve_SOURCES = tests/test_linsolve.c tests/mesh_util.h \
	tests/tension_util.h
tests_test_linsolve_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_linsolve
TESTS += tests/test_creep50y.sh
EXTRA_DIST += tests/test_creep50y.sh examples/creep-50y/creep-50y.cfg \
	examples/creep-50y/run.sh examples/creep-50y/findley.py \
	examples/creep-50y/README.md
## make bench: strong scaling 1 -> 2 MPI ranks (facet pass, assembly,
## linear solve) and communication per step against the edge cut
BENCH_SCRIPTS_RUN += bench/bench_mpi.sh
EXTRA_DIST += bench/bench_mpi.sh
## make bench: the structure integrator serial vs PETSc on 1 and 2 ranks
BENCH_SCRIPTS_RUN += bench/bench_structure_mpi.sh
EXTRA_DIST += bench/bench_structure_mpi.sh
