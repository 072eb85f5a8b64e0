/* ldpmp tests: the solver.linear = "auto" policy and the symmetric facet
 * tangents on the softening branch.
 * 1. The rule picks what docs/formulation.md ("Linear solver on the
 *    softening branch") and docs/input.md say: CHOLMOD for a symmetric
 *    positive definite matrix, otherwise KLU below 750 unknowns and
 *    UMFPACK from 750; the library actually used by an `auto` solver on
 *    such matrices is that one, and its solution solves the system.
 * 2. On a softening tension prism, Newton with the symmetrised consistent
 *    tangent and with the secant tangent converges to the state of Newton
 *    with the consistent tangent: the difference shrinks with the Newton
 *    tolerance (it is the tolerance, not another solution). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/driver.h"
#include "ldpmp/lattice.h"
#include "ldpmp/solver.h"
#include "mesh_util.h"
#include "tension_util.h"
#include "tap.h"

/* documented threshold (docs/formulation.md, docs/input.md) */
#define DOC_KLU_MAX 750

/* tridiagonal n x n: diagonal d(i), sub-diagonal lo, super-diagonal up */
typedef struct {
  size_t n;
  int *cp, *ri;
  double *v;
} csc;

static void tri(csc *A, size_t n, double lo, double up, int indefinite) {
  A->n = n;
  A->cp = malloc((n + 1) * sizeof(int));
  A->ri = malloc(3 * n * sizeof(int));
  A->v = malloc(3 * n * sizeof(double));
  int p = 0;
  for (size_t j = 0; j < n; j++) {
    A->cp[j] = p;
    if (j > 0) { /* (j-1, j): super-diagonal */
      A->ri[p] = (int)j - 1;
      A->v[p++] = up;
    }
    A->ri[p] = (int)j;
    A->v[p++] = indefinite && (j % 2) ? -4.0 : 4.0;
    if (j + 1 < n) { /* (j+1, j): sub-diagonal */
      A->ri[p] = (int)j + 1;
      A->v[p++] = lo;
    }
  }
  A->cp[n] = p;
}

static void tri_free(csc *A) {
  free(A->cp);
  free(A->ri);
  free(A->v);
}

/* factor and solve with `auto`; returns the active library, -1 on error,
   and the max residual |A x - b| */
static int auto_on(const csc *A, double *res) {
  ldpmp_linsolve *ls = NULL;
  size_t n = A->n;
  double *b = malloc(n * sizeof(double)), *x = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    b[i] = 1.0 + sin((double)i);
  }
  int kind = -1;
  if (!ldpmp_linsolve_create(LDPMP_LINSOLVE_AUTO, n, A->cp, A->ri, &ls) &&
      !ldpmp_linsolve_factor(ls, A->v) && !ldpmp_linsolve_solve(ls, b, x)) {
    ldpmp_linsolve_stats st;
    ldpmp_linsolve_get_stats(ls, &st);
    kind = (int)st.active;
    double r = 0.0;
    double *ax = calloc(n, sizeof(double));
    for (size_t j = 0; j < n; j++) {
      for (int p = A->cp[j]; p < A->cp[j + 1]; p++) {
        ax[A->ri[p]] += A->v[p] * x[j];
      }
    }
    for (size_t i = 0; i < n; i++) {
      r = fmax(r, fabs(ax[i] - b[i]));
    }
    free(ax);
    *res = r;
  } else {
    printf("# %s\n", ldpmp_error_message());
  }
  ldpmp_linsolve_destroy(&ls);
  free(b);
  free(x);
  return kind;
}

static void policy(void) {
  tap_ok(ldpmp_linsolve_auto_choice(DOC_KLU_MAX - 1, 0) == LDPMP_LINSOLVE_KLU,
     "auto rule: not SPD, %d unknowns -> klu", DOC_KLU_MAX - 1);
  tap_ok(ldpmp_linsolve_auto_choice(DOC_KLU_MAX, 0) == LDPMP_LINSOLVE_UMFPACK,
     "auto rule: not SPD, %d unknowns -> umfpack", DOC_KLU_MAX);
  tap_ok(ldpmp_linsolve_auto_choice(10, 1) == LDPMP_LINSOLVE_CHOLMOD &&
         ldpmp_linsolve_auto_choice(1000000, 1) == LDPMP_LINSOLVE_CHOLMOD,
     "auto rule: SPD -> cholmod at any size");
  struct {
    size_t n;
    double lo, up;
    int indef;
    ldpmp_linsolve_kind want;
    const char *what;
  } c[] = {
      {DOC_KLU_MAX - 1, 2.0, 1.0, 0, LDPMP_LINSOLVE_KLU, "non-symmetric"},
      {DOC_KLU_MAX, 2.0, 1.0, 0, LDPMP_LINSOLVE_UMFPACK, "non-symmetric"},
      {DOC_KLU_MAX, 1.0, 1.0, 0, LDPMP_LINSOLVE_CHOLMOD, "symmetric positive definite"},
      {200, 1.0, 1.0, 1, LDPMP_LINSOLVE_KLU, "symmetric indefinite"},
      {DOC_KLU_MAX + 10, 1.0, 1.0, 1, LDPMP_LINSOLVE_UMFPACK, "symmetric indefinite"},
  };
  for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
    csc A;
    tri(&A, c[k].n, c[k].lo, c[k].up, c[k].indef);
    double res = INFINITY;
    int got = auto_on(&A, &res);
    tap_ok(got == (int)c[k].want && res < 1e-12,
       "auto on a %s %zu x %zu matrix uses %s (got %s), |Ax - b| = %.1e",
       c[k].what, c[k].n, c[k].n, ldpmp_linsolve_name(c[k].want),
       got < 0 ? "error" : ldpmp_linsolve_name((ldpmp_linsolve_kind)got), res);
    tri_free(&A);
  }
}

/* ------------------------------------------------ softening prism */

typedef struct {
  double F[16];
  int steps, iterations, cuts, rc;
  double *v;
  size_t ne;
  ldpmp_linsolve_kind active;
} tension_result;

static void tension(const ldpmp_mesh *M, ldpmp_lattice_tangent_kind tan, double rtol,
                    tension_result *out) {
  memset(out, 0, sizeof *out);
  ldpmp_material mat, def;
  tension_ductile_material(&mat);
  /* the default friction law: with the linear one, consistent Newton cuts
     two steps of this prism, and the runs would not take the same steps */
  ldpmp_material_defaults(&def);
  mat.friction = def.friction;
  const char *bad;
  if (ldpmp_material_finalize(&mat, &bad)) {
    printf("# material: %s\n", ldpmp_error_message());
  }
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  so.tangent = tan;
  so.rtol_force = rtol;
  so.max_iterations = 200; /* no cut: the same steps in every run */
  tension_rig r;
  int rc = tension_rig_create(M, &mat, &so, 12,
                              3.0 * mat.f_t / mat.E * M->specimen.size[2], &r);
  ldpmp_solver *S = r.S;
  ldpmp_driver *D = r.D;
  for (int k = 0; k < 12 && !rc; k++) {
    ldpmp_scheme_step_info info;
    rc = ldpmp_driver_step(D, &info);
    if (!rc) {
      out->F[out->steps++] = tension_rig_force(&r);
      out->iterations += info.iterations;
      out->cuts += info.cuts;
    }
  }
  if (rc) {
    printf("# %s\n", ldpmp_error_message());
  } else {
    size_t nd;
    ldpmp_solver_sizes(S, &nd, &out->ne);
    out->v = malloc(out->ne * sizeof(double));
    memcpy(out->v, ldpmp_solver_ext_values(S), out->ne * sizeof(double));
    ldpmp_linsolve_stats st;
    ldpmp_solver_linear_stats(S, &st);
    out->active = st.active;
  }
  out->rc = rc;
  tension_rig_free(&r); /* safe after a failed create too */
}

/* largest |v_a - v_b| / max |v_a| */
static double vdiff(const tension_result *a, const tension_result *b) {
  if (!a->v || !b->v || a->ne != b->ne) {
    return INFINITY;
  }
  double d = 0.0, m = 0.0;
  for (size_t e = 0; e < a->ne; e++) {
    d = fmax(d, fabs(a->v[e] - b->v[e]));
    m = fmax(m, fabs(a->v[e]));
  }
  return d / m;
}

static void softening(void) {
  ldpmp_mesh *M = test_box_mesh(0.008, 0.008, 0.010, 3.0e-3, 5);
  if (!M) {
    tap_ok(0, "mesh");
    return;
  }
  tension_result c9, s9, l9, c6, l6;
  tension(M, LDPMP_LATTICE_TANGENT_DIFFERENCED, 1e-9, &c9);
  tension(M, LDPMP_TANGENT_SYMMETRISED, 1e-9, &s9);
  tension(M, LDPMP_LATTICE_TANGENT_LAW, 1e-9, &l9);
  tension(M, LDPMP_LATTICE_TANGENT_DIFFERENCED, 1e-6, &c6);
  tension(M, LDPMP_LATTICE_TANGENT_LAW, 1e-6, &l6);
  tap_ok(!c9.rc && !s9.rc && !l9.rc && !c6.rc && !l6.rc &&
             c9.cuts + s9.cuts + l9.cuts + c6.cuts + l6.cuts == 0,
         "the five runs converge every step without a cut");
  double peak = 0.0;
  int kpeak = 0;
  for (int k = 0; k < c9.steps; k++) {
    if (c9.F[k] > peak) {
      peak = c9.F[k];
      kpeak = k;
    }
  }
  tap_ok(c9.steps == 12 && kpeak <= 8 && c9.F[11] < 0.99 * peak,
         "the prism softens: peak %.4g N in step %d of 12, final force "
         "%.4g N = %.3f of it", peak, kpeak + 1, c9.F[11], c9.F[11] / peak);
  double ds9 = vdiff(&c9, &s9), dl9 = vdiff(&c9, &l9), dl6 = vdiff(&c6, &l6);
  double dF = 0.0;
  for (int k = 0; k < 12 && k < s9.steps; k++) {
    dF = fmax(dF, fmax(fabs(s9.F[k] - c9.F[k]), fabs(l9.F[k] - c9.F[k])));
  }
  printf("# iterations (cuts) over 12 steps: consistent %d (%d, %s), "
         "symmetrised %d (%d, %s), secant %d (%d, %s)\n",
         c9.iterations, c9.cuts, ldpmp_linsolve_name(c9.active), s9.iterations,
         s9.cuts, ldpmp_linsolve_name(s9.active), l9.iterations, l9.cuts,
         ldpmp_linsolve_name(l9.active));
  tap_ok(ds9 <= 1e-6 && dl9 <= 1e-6,
     "rtol 1e-9: final state of symmetrised and secant Newton within 1e-6 of "
     "the consistent one (%.2e, %.2e, relative to max |v|)",
     ds9, dl9);
  tap_ok(dF <= 1e-6 * peak,
     "rtol 1e-9: force history within 1e-6 of the peak (%.2e N)", dF);
  tap_ok(dl9 < 0.01 * dl6 && dl6 > 0.0,
     "the difference is the Newton tolerance: secant against consistent "
     "%.2e at rtol 1e-6, %.2e at 1e-9", dl6, dl9);
  free(c9.v);
  free(s9.v);
  free(l9.v);
  free(c6.v);
  free(l6.v);
  ldpmp_mesh_destroy(&M);
}

int main(void) {
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  tap_plan(13);
  policy();
  softening();
  return tap_done();
}
