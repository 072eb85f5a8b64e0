## src/geometry: build fragment (owned by the module)
libldpmp_la_SOURCES += src/geometry/mesh.c src/geometry/psd.c \
	src/geometry/specimen.c src/geometry/placement.c \
	src/geometry/delaunay_qhull.c src/geometry/tessellation.c \
	src/geometry/generate.c src/geometry/geometry_impl.h src/io/vtk.c
pkginclude_HEADERS += include/ldpmp/geometry.h include/ldpmp/vtk.h
ldpmp_SOURCES += src/cli/cmd_mesh.c src/cli/input_geometry.c \
	src/cli/input_geometry.h
dist_pkgdata_SCRIPTS += scripts/plot_psd.py
check_PROGRAMS += tests/test_geometry
tests_test_geometry_SOURCES = tests/test_geometry.c
tests_test_geometry_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_geometry
TESTS += tests/test_vtk_mesh.py
EXTRA_DIST += tests/test_vtk_mesh.py examples/mesh/box.cfg \
	examples/mesh/cylinder.cfg examples/mesh/notched_beam.cfg
bench_programs += bench/bench_mesh
BENCH_PROGRAMS_RUN += bench/bench_mesh
bench_bench_mesh_SOURCES = bench/bench_mesh.c
bench_bench_mesh_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
check_PROGRAMS += tests/test_geometry_vtk
tests_test_geometry_vtk_SOURCES = tests/test_geometry_vtk.c
tests_test_geometry_vtk_LDADD = libldpmp.la $(LDPMP_DEPS_LIBS)
TESTS += tests/test_geometry_vtk
