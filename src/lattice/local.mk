## src/lattice: build fragment (owned by the module): lattice, solver,
## checkpoints, `ldpmp run`, its tests, examples, scripts and benchmark.
pkginclude_HEADERS += include/ldpmp/lattice.h include/ldpmp/solver.h
libldpmp_la_SOURCES += src/lattice/lattice.c \
	src/solver/solver.c src/solver/solver_impl.h \
	src/solver/linsolve_suitesparse.c
