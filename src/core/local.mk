## src/core: build fragment (owned by the module): status codes and errors,
## logging and progress, vec3 helpers, RNG, version; its tests.
pkginclude_HEADERS += include/ldpmp/ldpmp.h include/ldpmp/core.h
libldpmp_la_SOURCES += src/core/error.c src/core/log.c src/core/progress.c \
	src/core/vec3.c src/core/rng.c src/core/version.c
check_PROGRAMS += tests/test_core
tests_test_core_SOURCES = tests/test_core.c
tests_test_core_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_core
