/* Compiled kernels for the structure integrator's serial N_Vector (part of
 * the CVODE adapter, ts_structure_cvode.c; declared in ts_structure_impl.h).
 *
 * Why: CVODE's own work per step is vector algebra on the whole viscous
 * state (facets x (3 units' components + 1)): the predictor, the corrector,
 * the error test's weighted RMS norms and, with a Krylov solver,
 * Gram-Schmidt. The serial N_Vector library of the distribution (Debian's
 * libsundials-nvecserial 6.4.1) is built without optimisation: its loops
 * keep index and accumulator on the stack, about 18 instructions per
 * element for a dot product. These kernels replace the operations CVODE and
 * its linear solvers call on the vector's operation table (the table is
 * copied to every clone), with the same semantics (SUNDIALS' N_Vector
 * documentation); the rest keep the library's implementation. Reductions
 * use four partial sums: results differ from the library's in the last
 * bits only. */
#include "config.h"

#include <math.h>
#include <stddef.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_types.h>

#include "solver/ts_structure_backend.h"
#include "solver/ts_structure_impl.h"

#if SUNDIALS_VERSION_MAJOR >= 7
typedef SUNErrCode fused_rc;
#else
typedef int fused_rc;
#endif

#define LEN(v) ((size_t)NV_LENGTH_S(v))
#define DAT(v) NV_DATA_S(v)

static void k_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y,
                        N_Vector z) {
  const sunrealtype *xd = DAT(x), *yd = DAT(y);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = a * xd[i] + b * yd[i];
  }
}

static void k_const(sunrealtype c, N_Vector z) {
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = c;
  }
}

static void k_prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = DAT(x), *yd = DAT(y);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = xd[i] * yd[i];
  }
}

static void k_div(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype *xd = DAT(x), *yd = DAT(y);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = xd[i] / yd[i];
  }
}

static void k_scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype *xd = DAT(x);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = c * xd[i];
  }
}

static void k_abs(N_Vector x, N_Vector z) {
  const sunrealtype *xd = DAT(x);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = fabs(xd[i]);
  }
}

static void k_inv(N_Vector x, N_Vector z) {
  const sunrealtype *xd = DAT(x);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = 1.0 / xd[i];
  }
}

static void k_addconst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype *xd = DAT(x);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = xd[i] + b;
  }
}

static sunrealtype k_dotprod(N_Vector x, N_Vector y) {
  const sunrealtype *xd = DAT(x), *yd = DAT(y);
  const size_t n = LEN(x);
  sunrealtype s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += xd[i] * yd[i];
    s1 += xd[i + 1] * yd[i + 1];
    s2 += xd[i + 2] * yd[i + 2];
    s3 += xd[i + 3] * yd[i + 3];
  }
  for (; i < n; i++) {
    s0 += xd[i] * yd[i];
  }
  return (s0 + s1) + (s2 + s3);
}

static sunrealtype k_maxnorm(N_Vector x) {
  const sunrealtype *xd = DAT(x);
  const size_t n = LEN(x);
  sunrealtype m = 0.0;
  for (size_t i = 0; i < n; i++) {
    m = fmax(m, fabs(xd[i]));
  }
  return m;
}

static sunrealtype k_wsqrsum(N_Vector x, N_Vector w) {
  const sunrealtype *xd = DAT(x), *wd = DAT(w);
  const size_t n = LEN(x);
  sunrealtype s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    sunrealtype p0 = xd[i] * wd[i], p1 = xd[i + 1] * wd[i + 1];
    sunrealtype p2 = xd[i + 2] * wd[i + 2], p3 = xd[i + 3] * wd[i + 3];
    s0 += p0 * p0;
    s1 += p1 * p1;
    s2 += p2 * p2;
    s3 += p3 * p3;
  }
  for (; i < n; i++) {
    sunrealtype p = xd[i] * wd[i];
    s0 += p * p;
  }
  return (s0 + s1) + (s2 + s3);
}

static sunrealtype k_wrmsnorm(N_Vector x, N_Vector w) {
  const size_t n = LEN(x);
  return n ? sqrt(k_wsqrsum(x, w) / (sunrealtype)n) : 0.0;
}

static sunrealtype k_min(N_Vector x) {
  const sunrealtype *xd = DAT(x);
  const size_t n = LEN(x);
  sunrealtype m = n ? xd[0] : 0.0;
  for (size_t i = 1; i < n; i++) {
    m = fmin(m, xd[i]);
  }
  return m;
}

static void k_compare(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype *xd = DAT(x);
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  for (size_t i = 0; i < n; i++) {
    zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
  }
}

/* z = sum_j c_j X_j (z may be X_0) */
static fused_rc k_linearcombination(int nv, sunrealtype *c,
                                             N_Vector *X, N_Vector z) {
  sunrealtype *zd = DAT(z);
  const size_t n = LEN(z);
  if (nv == 1) {
    k_scale(c[0], X[0], z);
    return 0;
  }
  if (nv == 2) {
    k_linearsum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  /* element-outer: z may alias X_0, each z[i] written once at the end */
  for (size_t i = 0; i < n; i++) {
    sunrealtype s = 0.0;
    for (int j = 0; j < nv; j++) {
      s += c[j] * DAT(X[j])[i];
    }
    zd[i] = s;
  }
  return 0;
}

/* Z_j = a_j x + Y_j */
static fused_rc k_scaleaddmulti(int nv, sunrealtype *a, N_Vector x,
                                         N_Vector *Y, N_Vector *Z) {
  const sunrealtype *xd = DAT(x);
  const size_t n = LEN(x);
  for (int j = 0; j < nv; j++) {
    const sunrealtype *yd = DAT(Y[j]);
    sunrealtype *zd = DAT(Z[j]);
    const sunrealtype aj = a[j];
    for (size_t i = 0; i < n; i++) {
      zd[i] = aj * xd[i] + yd[i];
    }
  }
  return 0;
}

/* d_j = x . Y_j */
static fused_rc k_dotprodmulti(int nv, N_Vector x, N_Vector *Y,
                                        sunrealtype *d) {
  for (int j = 0; j < nv; j++) {
    d[j] = k_dotprod(x, Y[j]);
  }
  return 0;
}

void ts_structure_nvector_kernels(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = k_linearsum;
  o->nvconst = k_const;
  o->nvprod = k_prod;
  o->nvdiv = k_div;
  o->nvscale = k_scale;
  o->nvabs = k_abs;
  o->nvinv = k_inv;
  o->nvaddconst = k_addconst;
  o->nvdotprod = k_dotprod;
  o->nvmaxnorm = k_maxnorm;
  o->nvwrmsnorm = k_wrmsnorm;
  o->nvmin = k_min;
  o->nvcompare = k_compare;
  o->nvdotprodlocal = k_dotprod;
  o->nvmaxnormlocal = k_maxnorm;
  o->nvminlocal = k_min;
  o->nvwsqrsumlocal = k_wsqrsum;
  o->nvlinearcombination = k_linearcombination;
  o->nvscaleaddmulti = k_scaleaddmulti;
  o->nvdotprodmulti = k_dotprodmulti;
}

/* ------------------------------------------------------ serial backend */

static N_Vector serial_create(void *content, size_t n, SUNContext ctx) {
  (void)content;
  N_Vector v = N_VNew_Serial((sunindextype)n, ctx);
  if (v == NULL) {
    return NULL;
  }
  N_VConst(0.0, v);
  /* fused vector operations: fewer passes over the state in the predictor,
     the corrector and Gram-Schmidt */
  N_VEnableFusedOps_Serial(v, SUNTRUE);
  ts_structure_nvector_kernels(v);
  return v;
}

static sunrealtype *serial_data(void *content, N_Vector v) {
  (void)content;
  return N_VGetArrayPointer(v);
}

static void serial_release(void *content, N_Vector v, sunrealtype *data) {
  (void)content;
  (void)v;
  (void)data;
}

static int serial_linsolve(void *content, const ldpmp_ts_structure *ts,
                           ldpmp_linsolve_kind kind, int spd,
                           ldpmp_linsolve **out) {
  (void)content;
  (void)spd;
  const ldpmp_solver *s = ts->s;
  return ldpmp_linsolve_create(kind, ts->nred, s->reduced_colptr,
                               s->reduced_rowind, out);
}

static const ts_structure_backend_ops serial_ops = {
    .name = "serial",
    .vector_create = serial_create,
    .vector_data = serial_data,
    .vector_release = serial_release,
    .linsolve_create = serial_linsolve,
};

const ts_structure_backend_ops *ts_structure_backend_serial(void) {
  return &serial_ops;
}

#ifndef LDPMP_HAVE_PETSC
const ts_structure_backend_ops *ts_structure_backend_petsc(void) {
  return NULL;
}
#endif
