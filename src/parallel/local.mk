## src/parallel: build fragment (owned by the module): the communicator of
## a distributed run (serial one always; the MPI adapter with PETSc's MPI).
pkginclude_HEADERS += include/ldpmp/parallel.h
libldpmp_la_SOURCES += src/parallel/comm.c src/parallel/comm_impl.h
if LDPMP_PETSC
# the MPI adapter, alone compiled with MPI's flags (from PETSc's pkg-config)
noinst_LTLIBRARIES += libldpmp_mpi.la
libldpmp_mpi_la_SOURCES = src/parallel/comm_mpi.c
libldpmp_mpi_la_CPPFLAGS = $(LDPMP_SRC_CPPFLAGS) $(PETSC_CFLAGS)
libldpmp_mpi_la_CFLAGS = $(AM_CFLAGS) $(LDPMP_VISIBILITY_CFLAGS)
libldpmp_la_LIBADD += libldpmp_mpi.la
endif
EXTRA_DIST += src/parallel/comm_mpi.c
