## src/driver: build fragment (owned by the module): the run driver, its
## time-stepping schemes and restart checkpoints.
pkginclude_HEADERS += include/ldpmp/driver.h include/ldpmp/scheme.h
libldpmp_la_SOURCES += src/driver/driver.c src/driver/driver_impl.h \
	src/driver/scheme_grid.c src/driver/checkpoint.c \
	src/driver/scheme_indirect.c src/driver/scheme_structure.c \
	src/driver/scheme_adaptive.c
check_PROGRAMS += tests/test_driver
tests_test_driver_SOURCES = tests/test_driver.c tests/mesh_util.h tests/platen_rig.h
tests_test_driver_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_driver
check_PROGRAMS += tests/test_indirect
tests_test_indirect_SOURCES = tests/test_indirect.c tests/bar_util.h
tests_test_indirect_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_indirect
check_PROGRAMS += tests/test_arc
tests_test_arc_SOURCES = tests/test_arc.c tests/bar_util.h
tests_test_arc_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
tests_test_arc_LDFLAGS = $(AM_LDFLAGS) -static
TESTS += tests/test_arc
TESTS += tests/test_checkpoint.sh
EXTRA_DIST += tests/test_checkpoint.sh
## make bench: Newton iterations and wall time per step past the peak
## against before it, on the snap-back examples
BENCH_SCRIPTS_RUN += bench/bench_snapback.sh
EXTRA_DIST += bench/bench_snapback.sh
