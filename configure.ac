# ldpmp: Lattice Discrete Particle Model for polymers (LDPM-P).
AC_PREREQ([2.69])
AC_INIT([ldpmp], [0.1.0], [https://github.com/ldpmp/ldpmp/issues], [ldpmp])
AC_CONFIG_SRCDIR([include/ldpmp/core.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Wno-portability 1.14 tar-ustar])
AM_SILENT_RULES([yes])
AC_PROG_CC
AM_PROG_AR
LT_INIT
AC_REQUIRE_AUX_FILE([tap-driver.sh])
PKG_PROG_PKG_CONFIG

# Library interface version (libtool current:revision:age).
AC_SUBST([LDPMP_LT_VERSION], [0:0:0])

# ---------------------------------------------------------------- options
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UndefinedBehaviorSanitizer])],
  [], [enable_sanitizers=no])
AC_ARG_ENABLE([openmp],
  [AS_HELP_STRING([--disable-openmp], [do not use OpenMP for the facet loop])],
  [], [enable_openmp=yes])
AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors])],
  [], [enable_werror=no])

LDPMP_WARN_CFLAGS="-std=c11 -Wall -Wextra -pedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual"
AS_IF([test "x$enable_werror" = xyes], [LDPMP_WARN_CFLAGS="$LDPMP_WARN_CFLAGS -Werror"])
AS_IF([test "x$enable_sanitizers" = xyes], [
  LDPMP_SAN_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  LDPMP_WARN_CFLAGS="$LDPMP_WARN_CFLAGS $LDPMP_SAN_FLAGS"
  LDFLAGS="$LDFLAGS $LDPMP_SAN_FLAGS"
])
AC_SUBST([LDPMP_WARN_CFLAGS])

AS_IF([test "x$enable_openmp" != xno], [AC_OPENMP])
AC_SUBST([OPENMP_CFLAGS])

AC_CHECK_LIB([m], [exp], [], [AC_MSG_ERROR([libm not found])])
# dlsym: the BLAS adapter finds the BLAS's thread control at run time (in libc
# from glibc 2.34, in libdl before)
AC_SEARCH_LIBS([dlsym], [dl], [], [AC_MSG_ERROR([dlsym not found])])

# Report a missing dependency with the Debian package that provides it.
m4_define([LDPMP_MISSING],
  [AC_MSG_ERROR([$1 not found. On Debian/Ubuntu install it with: apt-get install $2 (or run scripts/install-deps)])])

# ---------------------------------------------------------------- GSL, Qhull, libconfig
PKG_CHECK_MODULES([GSL], [gsl >= 2.5], [], [LDPMP_MISSING([GSL (pkg-config gsl)], [libgsl-dev])])
PKG_CHECK_MODULES([QHULL], [qhull_r >= 8.0], [], [LDPMP_MISSING([Qhull reentrant (pkg-config qhull_r)], [libqhull-dev])])
PKG_CHECK_MODULES([LIBCONFIG], [libconfig >= 1.5], [], [LDPMP_MISSING([libconfig (pkg-config libconfig)], [libconfig-dev])])

# ---------------------------------------------------------------- SuiteSparse
SUITESPARSE_CPPFLAGS="-I/usr/include/suitesparse"
AC_ARG_WITH([suitesparse-include],
  [AS_HELP_STRING([--with-suitesparse-include=DIR], [SuiteSparse headers (default /usr/include/suitesparse)])],
  [SUITESPARSE_CPPFLAGS="-I$withval"])
AC_SUBST([SUITESPARSE_CPPFLAGS])
save_CPPFLAGS="$CPPFLAGS"; CPPFLAGS="$CPPFLAGS $SUITESPARSE_CPPFLAGS"
AC_CHECK_HEADERS([klu.h cholmod.h umfpack.h], [], [LDPMP_MISSING([SuiteSparse header $ac_header], [libsuitesparse-dev])])
CPPFLAGS="$save_CPPFLAGS"
SUITESPARSE_LIBS=""
AC_CHECK_LIB([suitesparseconfig], [SuiteSparse_version], [], [LDPMP_MISSING([libsuitesparseconfig], [libsuitesparse-dev])], [])
AC_CHECK_LIB([klu], [klu_analyze], [], [LDPMP_MISSING([KLU], [libsuitesparse-dev])], [-lamd -lcolamd -lbtf -lsuitesparseconfig])
AC_CHECK_LIB([cholmod], [cholmod_analyze], [], [LDPMP_MISSING([CHOLMOD], [libsuitesparse-dev])], [-lsuitesparseconfig])
AC_CHECK_LIB([umfpack], [umfpack_di_symbolic], [], [LDPMP_MISSING([UMFPACK], [libsuitesparse-dev])], [-lcholmod -lsuitesparseconfig])
SUITESPARSE_LIBS="-lklu -lbtf -lcholmod -lumfpack -lamd -lcolamd -lsuitesparseconfig"
LIBS=""
AC_SUBST([SUITESPARSE_LIBS])

# ---------------------------------------------------------------- SUNDIALS (no .pc file on Debian)
save_CPPFLAGS="$CPPFLAGS"; CPPFLAGS="$CPPFLAGS $SUITESPARSE_CPPFLAGS"
AC_CHECK_HEADERS([cvode/cvode.h nvector/nvector_serial.h sunmatrix/sunmatrix_dense.h sunmatrix/sunmatrix_sparse.h sunlinsol/sunlinsol_dense.h sunlinsol/sunlinsol_klu.h sunlinsol/sunlinsol_spgmr.h],
  [], [LDPMP_MISSING([SUNDIALS header $ac_header], [libsundials-dev])])
AC_MSG_CHECKING([SUNDIALS version (6.x or 7.x supported)])
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([[#include <sundials/sundials_config.h>
#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR > 7
#error unsupported
#endif]], [[]])],
  [AC_MSG_RESULT([ok])],
  [AC_MSG_RESULT([no])
   AC_MSG_ERROR([SUNDIALS 6.x or 7.x is required (found another version in sundials/sundials_config.h). Install libsundials-dev from Debian 12 (6.4.1).])])
CPPFLAGS="$save_CPPFLAGS"
SUNDIALS_LIBS=""
for lib in sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunmatrixsparse sundials_sunlinsoldense sundials_sunlinsolklu sundials_sunlinsolspgmr; do
  AS_VAR_PUSHDEF([ldpmp_have], [ldpmp_cv_lib_$lib])
  AC_CACHE_CHECK([for -l$lib], [ldpmp_have], [
    save_LIBS="$LIBS"; LIBS="-l$lib $SUITESPARSE_LIBS -lm $LIBS"
    AC_LINK_IFELSE([AC_LANG_PROGRAM([[]], [[]])], [AS_VAR_SET([ldpmp_have], [yes])], [AS_VAR_SET([ldpmp_have], [no])])
    LIBS="$save_LIBS"])
  AS_VAR_IF([ldpmp_have], [yes], [SUNDIALS_LIBS="$SUNDIALS_LIBS -l$lib"], [LDPMP_MISSING([SUNDIALS library lib$lib], [libsundials-dev])])
  AS_VAR_POPDEF([ldpmp_have])
done
save_LIBS="$LIBS"; LIBS="$SUNDIALS_LIBS $SUITESPARSE_LIBS -lm"
AC_CHECK_FUNC([CVodeCreate], [], [LDPMP_MISSING([CVodeCreate in libsundials_cvode], [libsundials-dev])])
LIBS="$save_LIBS"
AC_SUBST([SUNDIALS_LIBS])

# ---------------------------------------------------------------- PETSc (optional)
# The PETSc linear-solver backend (solver.backend = "petsc",
# src/solver/linsolve_petsc.c) is built when pkg-config finds PETSc and MPI
# (Debian: petsc-dev); without them it is compiled out and selecting it is
# an input error. --without-petsc leaves it out, --with-petsc requires it.
AC_ARG_WITH([petsc],
  [AS_HELP_STRING([--with-petsc], [PETSc linear-solver backend (default: if found by pkg-config)])],
  [], [with_petsc=check])
have_petsc=no
AS_IF([test "x$with_petsc" != xno], [
  PKG_CHECK_MODULES([PETSC], [PETSc >= 3.15 mpi], [have_petsc=yes], [have_petsc=no])
  AS_IF([test "x$with_petsc" = xyes && test $have_petsc = no],
    [LDPMP_MISSING([PETSc with MPI (pkg-config PETSc mpi)], [petsc-dev])])
])
AS_IF([test $have_petsc = yes], [
  # PETSc's and MPI's headers as system headers: ldpmp's warning flags are
  # for ldpmp's code; the adapter alone is compiled with them
  PETSC_CFLAGS=`echo " $PETSC_CFLAGS" | sed 's/ -I/ -isystem /g'`
  AC_DEFINE([LDPMP_HAVE_PETSC], [1], [Define to 1 to build the PETSc linear-solver backend.])
  # the structure integrator on PETSc vectors: SUNDIALS' nvecpetsc (Debian:
  # libsundials-dev, built against the same PETSc)
  AC_CHECK_LIB([sundials_nvecpetsc], [N_VMake_Petsc],
    [PETSC_LIBS="-lsundials_nvecpetsc $PETSC_LIBS"],
    [LDPMP_MISSING([SUNDIALS library libsundials_nvecpetsc], [libsundials-dev])],
    [$PETSC_LIBS $SUNDIALS_LIBS -lm])
  AC_CHECK_PROGS([MPIEXEC], [mpiexec mpirun])
], [PETSC_CFLAGS=""; PETSC_LIBS=""])
AC_MSG_CHECKING([for the PETSc backend])
AC_MSG_RESULT([$have_petsc])
AM_CONDITIONAL([LDPMP_PETSC], [test $have_petsc = yes])
AC_SUBST([PETSC_CFLAGS])
AC_SUBST([PETSC_LIBS])
AC_SUBST([LDPMP_HAVE_PETSC], [$have_petsc])

LDPMP_DEPS_CFLAGS="$SUITESPARSE_CPPFLAGS $GSL_CFLAGS $QHULL_CFLAGS $LIBCONFIG_CFLAGS"
LDPMP_DEPS_LIBS="$PETSC_LIBS $SUNDIALS_LIBS $SUITESPARSE_LIBS $QHULL_LIBS $LIBCONFIG_LIBS $GSL_LIBS -lm"
AC_SUBST([LDPMP_DEPS_CFLAGS])
AC_SUBST([LDPMP_DEPS_LIBS])

# ---------------------------------------------------------------- exported symbols
# libldpmp is compiled with hidden visibility; the public headers mark their
# declarations default (LDPMP_BEGIN_DECLS in include/ldpmp/core.h).
LDPMP_VISIBILITY_CFLAGS=""
AC_MSG_CHECKING([whether $CC accepts -fvisibility=hidden])
save_CFLAGS="$CFLAGS"; CFLAGS="$CFLAGS -fvisibility=hidden -Werror"
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([[__attribute__((visibility("default"))) int f(void);]], [[]])],
  [LDPMP_VISIBILITY_CFLAGS="-fvisibility=hidden"; AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no (every symbol is exported)])])
CFLAGS="$save_CFLAGS"
AC_SUBST([LDPMP_VISIBILITY_CFLAGS])

# ---------------------------------------------------------------- Python with VTK (tests, plots)
# Debian's python3-vtk9 / python3-matplotlib belong to /usr/bin/python3; another
# python3 may come first on PATH, so pick the first interpreter that imports vtk.
AC_ARG_VAR([PYTHON_VTK], [Python interpreter that can import vtk and matplotlib])
AC_MSG_CHECKING([for a Python interpreter with vtk and matplotlib])
AS_IF([test -z "$PYTHON_VTK"], [
  for py in /usr/bin/python3 python3 python; do
    if $py -c 'import vtk, matplotlib' >/dev/null 2>&1; then
      PYTHON_VTK=`$py -c 'import sys; print(sys.executable)'`; break
    fi
  done])
AS_IF([test -n "$PYTHON_VTK"], [AC_MSG_RESULT([$PYTHON_VTK])],
      [AC_MSG_RESULT([none (plots and VTK reader tests are skipped; apt-get install python3-vtk9 python3-matplotlib)])])
AC_DEFINE_UNQUOTED([LDPMP_PYTHON], ["$PYTHON_VTK"], [Python interpreter for plot scripts])
AM_CONDITIONAL([HAVE_PYTHON_VTK], [test -n "$PYTHON_VTK"])

AC_CONFIG_FILES([Makefile ldpmp.pc])
AC_OUTPUT

AC_MSG_NOTICE([
  ldpmp $PACKAGE_VERSION configured
    compiler flags : $LDPMP_WARN_CFLAGS $OPENMP_CFLAGS
    sanitizers     : $enable_sanitizers
    SUNDIALS libs  : $SUNDIALS_LIBS
    Python (vtk)   : ${PYTHON_VTK:-none}
])
