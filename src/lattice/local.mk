## src/lattice: build fragment (owned by the module): lattice, solver,
## checkpoints, `ldpmp run`, its tests, examples, scripts and benchmark.
pkginclude_HEADERS += include/ldpmp/lattice.h include/ldpmp/solver.h
libldpmp_la_SOURCES += src/lattice/lattice.c \
	src/solver/solver.c src/solver/solver_impl.h \
	src/solver/linsolve_suitesparse.c
ldpmp_SOURCES += src/cli/cmd_run.c src/cli/input_run.c src/cli/input_run.h
dist_pkgdata_SCRIPTS += scripts/plot_curve.py scripts/render_cracks.py
EXTRA_DIST += examples/tension/tension.cfg
check_PROGRAMS += tests/test_lattice
tests_test_lattice_SOURCES = tests/test_lattice.c tests/mesh_util.h
tests_test_lattice_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_lattice
TESTS += tests/test_run.sh
EXTRA_DIST += tests/test_run.sh
check_PROGRAMS += tests/test_lattice_elastic
tests_test_lattice_elastic_SOURCES = tests/test_lattice_elastic.c tests/mesh_util.h
tests_test_lattice_elastic_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_lattice_elastic

check_PROGRAMS += tests/test_lattice_visco
tests_test_lattice_visco_SOURCES = tests/test_lattice_visco.c tests/mesh_util.h
tests_test_lattice_visco_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_lattice_visco
EXTRA_DIST += scripts/plot_elastic_homogeneity.py
check_PROGRAMS += tests/test_solver
tests_test_solver_SOURCES = tests/test_solver.c tests/mesh_util.h
tests_test_solver_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_solver
EXTRA_DIST += examples/compression/compression.cfg examples/biaxial/biaxial.cfg \
	examples/bending/bending.cfg examples/creep/creep.cfg \
	examples/relaxation/relaxation.cfg
bench_programs += bench/bench_lattice
BENCH_PROGRAMS_RUN += bench/bench_lattice
bench_bench_lattice_SOURCES = bench/bench_lattice.c
bench_bench_lattice_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
