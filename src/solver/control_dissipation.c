/**
 * @file control_dissipation.c
 * @brief Dissipation-based arc-length control (Gutierrez 2004; Verhoosel,
 *        Remmers and Gutierrez 2009): the load factor lambda is an unknown
 *        of the bordered Newton (control_indirect.c) and each step
 *        prescribes the energy released in it, in the secant form
 *        generalised to a pattern of prescribed displacements and forces:
 *
 *          G(v, lambda) = 1/2 (R0 lambda - R lambda0)
 *                       + 1/2 (lambda0 Fref . v - lambda Fref . v0) - tau
 *
 *        with R = P . g(v) the reaction on the displacement pattern P and
 *        Fref the force pattern; index 0 is the committed state.
 *        docs/formulation.md, "Dissipation-based arc-length control". SI
 *        units.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver_impl.h"

static double dot(const double *a, const double *b, size_t n) {
  double x = 0.0;
  for (size_t i = 0; i < n; i++) {
    x += a[i] * b[i];
  }
  return x;
}

static int dis_begin(void *content, const ldpmp_solver *s, const double *P,
                     const double *Fref, double lambda0) {
  ldpmp_solver_dissipation_ *x = content;
  x->lambda0 = lambda0;
  x->R0 = dot(P, s->g, s->ext_count);
  x->Fv0 = dot(Fref, s->v, s->ext_count);
  /* the size of the two terms whose difference G is: its rounding floor */
  double scale = 0.5 * (fabs(lambda0 * x->R0) + fabs(lambda0 * x->Fv0));
  x->con->tol = 1e-6 * x->tau + 1e-14 * scale + 1e-300;
  return LDPMP_SUCCESS;
}

static double dis_value(void *content, const ldpmp_solver *s, const double *P,
                        const double *Fref, double lambda) {
  const ldpmp_solver_dissipation_ *x = content;
  double R = dot(P, s->g_trial, s->ext_count);
  double Fv = dot(Fref, s->v_trial, s->ext_count);
  return 0.5 * (x->R0 * lambda - R * x->lambda0) +
         0.5 * (x->lambda0 * Fv - lambda * x->Fv0) - x->tau;
}

/* dR/dv = a = T^T K^T T P (K of the last evaluation, not symmetric in
   general); w = 1/2 lambda0 (Fref - a) on the unknowns, and
   dG/dlambda = 1/2 (R0 - lambda0 a . P - Fref . v0) */
static void dis_gradient(void *content, const ldpmp_solver *s,
                         const double *P, const double *Fref, double lambda,
                         double *w, double *wl) {
  const ldpmp_solver_dissipation_ *x = content;
  (void)lambda;
  size_t n;
  const int *cp, *ri;
  ldpmp_lattice_pattern(s->lat, &n, &cp, &ri);
  ldpmp_solver_expand_(s, P, x->u);
  for (size_t j = 0; j < n; j++) {
    double yj = 0.0;
    for (int p = cp[j]; p < cp[j + 1]; p++) {
      yj += s->k_full[p] * x->u[ri[p]];
    }
    x->y[j] = yj;
  }
  ldpmp_solver_contract_(s, x->y, w); /* a */
  double aP = dot(w, P, s->ext_count);
  for (size_t e = 0; e < s->ext_count; e++) {
    w[e] = s->bc->kind[e] == LDPMP_BC_DOF_PRESCRIBED
               ? 0.0
               : 0.5 * x->lambda0 * (Fref[e] - w[e]);
  }
  *wl = 0.5 * (x->R0 - x->lambda0 * aP - x->Fv0);
}

int ldpmp_solver_dissipation_init_(const ldpmp_solver *s, double tau,
                                   ldpmp_solver_dissipation_ *x,
                                   ldpmp_bordered_constraint *con) {
  memset(x, 0, sizeof *x);
  memset(con, 0, sizeof *con);
  x->tau = tau;
  x->con = con;
  x->u = malloc((2 * s->dof_count + 1) * sizeof(double));
  if (!x->u) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "dissipation control: out of memory");
  }
  x->y = x->u + s->dof_count;
  con->content = x;
  con->begin = dis_begin;
  con->value = dis_value;
  con->gradient = dis_gradient;
  /* an elastic path releases nothing: dG/dlambda vanishes (secant and
     tangent stiffness equal) to rounding of its terms */
  con->singular = 1e-9;
  con->name = "dissipation control";
  con->unit = "J";
  con->singular_hint = "no energy is released along the path: the step "
                       "would unload elastically everywhere";
  return LDPMP_SUCCESS;
}

void ldpmp_solver_dissipation_free_(ldpmp_solver_dissipation_ *x) {
  free(x->u);
  x->u = x->y = NULL;
}

int ldpmp_solver_solve_dissipation(ldpmp_solver *s, double t0, double t1,
                                   double tau, double *lambda,
                                   ldpmp_solver_stats *st) {
  if (!(tau > 0.0) || !isfinite(tau)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "dissipation control: tau = %g J "
                                     "(expected > 0)", tau);
  }
  ldpmp_solver_dissipation_ x;
  ldpmp_bordered_constraint con;
  int rc = ldpmp_solver_dissipation_init_(s, tau, &x, &con);
  if (!rc) {
    rc = ldpmp_solver_bordered_(s, t0, t1, &con, lambda, st);
  }
  ldpmp_solver_dissipation_free_(&x);
  return rc;
}
