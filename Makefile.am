## ldpmp: one non-recursive Makefile. Each module appends to the variables
## below from its own fragment src/<module>/local.mk:
##   libldpmp_la_SOURCES, pkginclude_HEADERS, ldpmp_SOURCES (src/cli/cmd_*.c),
##   check_PROGRAMS, TESTS (TAP: C programs, *.sh, *.py), EXTRA_DIST,
##   dist_pkgdata_SCRIPTS (plot scripts), bench_programs (built by make bench),
##   BENCH_PROGRAMS_RUN (programs run by make bench), BENCH_SCRIPTS_RUN (shell
##   scripts run by make bench; NOT "BENCH_SCRIPTS": automake reads *_SCRIPTS
##   as an install primary).
ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(top_srcdir)/include -I$(top_srcdir)/src -I$(top_builddir) \
	$(LDPMP_DEPS_CFLAGS) \
	-DLDPMP_SRCDIR='"$(abs_top_srcdir)"' -DLDPMP_PKGDATADIR='"$(pkgdatadir)"'
AM_CFLAGS = $(LDPMP_WARN_CFLAGS) $(OPENMP_CFLAGS)
AM_LDFLAGS = $(OPENMP_CFLAGS)

lib_LTLIBRARIES = libldpmp.la
noinst_LTLIBRARIES =
libldpmp_la_SOURCES =
## the library and the program use the current public names only: built
## with the deprecated aliases of the public headers hidden
LDPMP_SRC_CPPFLAGS = $(AM_CPPFLAGS) -DLDPMP_NO_DEPRECATED
libldpmp_la_CPPFLAGS = $(LDPMP_SRC_CPPFLAGS)
libldpmp_la_CFLAGS = $(AM_CFLAGS) $(LDPMP_VISIBILITY_CFLAGS)
libldpmp_la_LIBADD = $(LDPMP_DEPS_LIBS)
libldpmp_la_LDFLAGS = -version-info $(LDPMP_LT_VERSION)

pkginclude_HEADERS =

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = ldpmp.pc

bin_PROGRAMS = ldpmp
ldpmp_SOURCES =
ldpmp_CPPFLAGS = $(LDPMP_SRC_CPPFLAGS)
ldpmp_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)

dist_pkgdata_SCRIPTS =
dist_pkgdata_DATA =
check_PROGRAMS =
TESTS =
EXTRA_DIST = README.md .clang-format scripts/install-deps scripts/quickstart-run \
	scripts/quickstart-test .ci/run tests/tap.h tests/run-python.sh \
	tests/fuzz/corpus tests/fuzz/lsan.supp docs vtk_out/.gitignore
CLEANFILES =
DISTCLEANFILES =
bench_programs =
BENCH_PROGRAMS_RUN =
BENCH_SCRIPTS_RUN =

## ---------------------------------------------------------------- tests (TAP)
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
TEST_EXTENSIONS = .sh .py
SH_LOG_DRIVER = $(LOG_DRIVER)
SH_LOG_COMPILER = $(SHELL)
PY_LOG_DRIVER = $(LOG_DRIVER)
PY_LOG_COMPILER = $(SHELL) $(top_srcdir)/tests/run-python.sh
AM_TESTS_ENVIRONMENT = \
	LDPMP='$(abs_top_builddir)/ldpmp'; export LDPMP; \
	PYTHON_VTK='$(PYTHON_VTK)'; export PYTHON_VTK; \
	top_srcdir='$(abs_top_srcdir)'; export top_srcdir; \
	top_builddir='$(abs_top_builddir)'; export top_builddir; \
	LDPMP_SCRIPTDIR='$(abs_top_srcdir)/scripts'; export LDPMP_SCRIPTDIR; \
	LDPMP_HAVE_PETSC='$(LDPMP_HAVE_PETSC)'; export LDPMP_HAVE_PETSC;

## the shared library exports exactly the public API (nm -D); the test and
## the benchmark that reach internals include tests/internal.h and link the
## static library
TESTS += tests/test_exports.sh
EXTRA_DIST += tests/test_exports.sh tests/internal.h
## no include circle among the source files
TESTS += tests/test_includes.sh
EXTRA_DIST += tests/test_includes.sh scripts/check-includes
tests_test_material_integrators_LDFLAGS = $(AM_LDFLAGS) -static
bench_bench_mesh_LDFLAGS = $(AM_LDFLAGS) -static

include $(srcdir)/src/core/local.mk
include $(srcdir)/src/parallel/local.mk
include $(srcdir)/src/io/local.mk
include $(srcdir)/src/geometry/local.mk
include $(srcdir)/src/material/local.mk
include $(srcdir)/src/lattice/local.mk
include $(srcdir)/src/solver/local.mk
include $(srcdir)/src/driver/local.mk
include $(srcdir)/src/cli/local.mk
include $(srcdir)/verification/local.mk

## Directories tests leave behind (files go in CLEANFILES).
clean-local: clean-test-dirs
clean-test-dirs:
	-rm -rf test_geometry_vtk.out
.PHONY: clean-test-dirs

## ---------------------------------------------------------------- benchmarks
EXTRA_PROGRAMS = $(bench_programs)
CLEANFILES += $(bench_programs)

bench: ldpmp $(bench_programs)
	@set -e; for p in $(BENCH_PROGRAMS_RUN); do \
	  echo "== $$p"; LDPMP='$(abs_top_builddir)/ldpmp' ./$$p; done; \
	for s in $(BENCH_SCRIPTS_RUN); do echo "== $$s"; \
	  LDPMP='$(abs_top_builddir)/ldpmp' PYTHON_VTK='$(PYTHON_VTK)' \
	  LDPMP_HAVE_PETSC='$(LDPMP_HAVE_PETSC)' $(SHELL) $(srcdir)/$$s; done

.PHONY: bench
