## src/geometry: build fragment (owned by the module)
libldpmp_la_SOURCES += src/geometry/mesh.c src/geometry/psd.c \
	src/geometry/specimen.c src/geometry/placement.c \
	src/geometry/delaunay_qhull.c src/geometry/tessellation.c \
	src/geometry/generate.c src/geometry/geometry_impl.h src/io/vtk.c
pkginclude_HEADERS += include/ldpmp/geometry.h include/ldpmp/vtk.h
ldpmp_SOURCES += src/cli/cmd_mesh.c src/cli/input_geometry.c \
	src/cli/input_geometry.h
