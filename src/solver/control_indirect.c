/**
 * @file control_indirect.c
 * @brief Indirect displacement control: the load factor lambda scales the
 *        loading's reference pattern (prescribed displacements and applied
 *        forces) and is found together with the free DOFs by a bordered
 *        Newton iteration under one linear constraint c . v = m (a
 *        relative displacement of two node sets: an extensometer, a crack
 *        mouth opening). docs/formulation.md, "Indirect displacement
 *        control". SI units.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver_impl.h"

int ldpmp_solver_measure_weights(const ldpmp_solver *s, const size_t *nodes_a,
                                 size_t count_a, const size_t *nodes_b,
                                 size_t count_b, int comp, double *c) {
  if (comp < 0 || comp > 2) {
    return LDPMP_ERROR(LDPMP_EINVAL, "measure: component %d (expected 0..2)",
                       comp);
  }
  if (count_b == 0) {
    return LDPMP_ERROR(LDPMP_EINVAL, "measure: the node set b is empty");
  }
  size_t nn = s->dof_count / 6;
  double *w = calloc(s->dof_count + 1, sizeof(double));
  if (!w) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "measure: out of memory");
  }
  for (int side = 0; side < 2; side++) {
    const size_t *nodes = side ? nodes_b : nodes_a;
    size_t n = side ? count_b : count_a;
    for (size_t q = 0; q < n; q++) {
      if (nodes[q] >= nn) {
        free(w);
        return LDPMP_ERROR(LDPMP_EINVAL, "measure: node %zu out of range",
                           nodes[q]);
      }
      w[6 * nodes[q] + (size_t)comp] += (side ? 1.0 : -1.0) / (double)n;
    }
  }
  ldpmp_solver_contract_(s, w, c); /* m = w . T v = (T^T w) . v */
  free(w);
  return LDPMP_SUCCESS;
}

/* reference value of extended DOF e at lambda = 1: the channel's value at
   the end of the first segment times the DOF's scale */
static double reference(const ldpmp_solver *s, size_t e) {
  int ch = s->bc->channel[e];
  if (ch < 0 || s->ld->segment_count == 0) {
    return 0.0;
  }
  return s->bc->scale[e] * s->ld->channel_value[ch][0];
}

void ldpmp_solver_pattern_(const ldpmp_solver *s, double *P, double *Fref) {
  for (size_t e = 0; e < s->ext_count; e++) {
    int k = s->bc->kind[e];
    P[e] = k == LDPMP_BC_DOF_PRESCRIBED ? reference(s, e) : 0.0;
    Fref[e] = k == LDPMP_BC_DOF_FORCE ? reference(s, e) : 0.0;
  }
}

/* evaluate at v_trial with the tangent: f, kfull, g_trial */
static int evaluate(ldpmp_solver *s, double dt, ldpmp_lattice_tangent_kind tangent,
                    ldpmp_lattice_stats *acc) {
  ldpmp_lattice_stats ls;
  ldpmp_solver_expand_(s, s->v_trial, s->u);
  int rc = ldpmp_lattice_evaluate(s->lat, s->u, dt, tangent, s->f, s->k_full,
                                  &ls);
  acc->facet.advances += ls.facet.advances;
  acc->facet.steps += ls.facet.steps;
  acc->facet.rhs_evals += ls.facet.rhs_evals;
  acc->facet.jac_evals += ls.facet.jac_evals;
  acc->facet.failures += ls.facet.failures;
  acc->facet.damage_solves += ls.facet.damage_solves;
  acc->facet_seconds += ls.facet_seconds;
  acc->assembly_seconds += ls.assembly_seconds;
  if (rc) {
    return rc;
  }
  ldpmp_solver_contract_(s, s->f, s->g_trial);
  return LDPMP_SUCCESS;
}

int ldpmp_solver_bordered_evaluate_(ldpmp_solver *s, double dt,
                                    ldpmp_lattice_stats *acc) {
  return evaluate(s, dt, s->opt.tangent, acc);
}

/* the Newton loop proper; work arrays: gP (next), q, duq (nred), y (ndof),
   w (next) */
static int bordered(ldpmp_solver *s, double t0, double t1,
                    const ldpmp_bordered_constraint *con, double *lambda,
                    ldpmp_solver_stats *st, const double *P,
                    const double *Fref, double *gP, double *q, double *duq,
                    double *y, double *w) {
  double dt = t1 - t0, lam = *lambda;
  memcpy(s->v_trial, s->v, s->ext_count * sizeof(double));
  for (size_t e = 0; e < s->ext_count; e++) {
    if (s->bc->kind[e] == LDPMP_BC_DOF_PRESCRIBED) {
      s->v_trial[e] = lam * P[e];
    }
  }
  size_t n;
  const int *cp, *ri;
  ldpmp_lattice_pattern(s->lat, &n, &cp, &ri);
  ldpmp_lattice_tangent_kind tangent = s->opt.tangent;
  int rc = evaluate(s, dt, tangent, &st->lattice);
  if (rc) {
    return rc;
  }
  double rn = 0.0, fs = 0.0, G = 0.0;
  for (int it = 0;; it++) {
    double r2 = 0.0, f2 = 0.0;
    for (size_t r = 0; r < s->reduced_count; r++) {
      size_t e = (size_t)s->reduced_ext[r];
      double fe = lam * Fref[e];
      s->R[r] = fe - s->g_trial[e];
      r2 += s->R[r] * s->R[r];
      f2 += fe * fe;
    }
    for (size_t e = 0; e < s->ext_count; e++) {
      if (s->bc->kind[e] == LDPMP_BC_DOF_PRESCRIBED) {
        f2 += s->g_trial[e] * s->g_trial[e];
      }
    }
    rn = sqrt(r2);
    fs = sqrt(f2);
    G = con->value(con->content, s, P, Fref, lam);
    if (!isfinite(rn) || !isfinite(lam) || !isfinite(G)) {
      return LDPMP_ERROR(LDPMP_ENUMERIC, "%s: non-finite residual, "
                                         "constraint or load factor",
                         con->name);
    }
    if (it > 0 && s->monitor) {
      s->monitor(s->monitor_user, it, rn);
    }
    double tol = s->opt.rtol_force * fmax(fs, s->force_scale_max) +
                 s->force_floor;
    if (it > 0 && rn <= tol && fabs(G) <= con->tol) {
      ldpmp_log_debug("t = %g s: %s converged in %d iterations, "
                      "|R| = %.3e N, lambda = %.9g",
                      t1, con->name, it, rn, lam);
      st->iterations += it;
      st->residual = rn;
      s->force_scale_trial = fs;
      *lambda = lam;
      return LDPMP_SUCCESS;
    }
    if (it == s->opt.max_iterations) {
      break;
    }
    if (tangent != LDPMP_LATTICE_TANGENT_LAW && it == s->opt.max_iterations / 2) {
      /* as in ldpmp_solver_solve: finish with the secant tangent */
      tangent = LDPMP_LATTICE_TANGENT_LAW;
      if ((rc = evaluate(s, dt, tangent, &st->lattice)) != 0) {
        return rc;
      }
      it--;
      continue;
    }
    /* q = dR/dlambda = Fref - K_{free,prescribed} P, and the constraint's
       gradient, from the tangent of this evaluation (before factorize()
       reads it) */
    ldpmp_solver_expand_(s, P, s->u);
    memset(y, 0, s->dof_count * sizeof(double));
    for (size_t j = 0; j < n; j++) {
      double uj = s->u[j];
      if (uj == 0.0) {
        continue;
      }
      for (int p = cp[j]; p < cp[j + 1]; p++) {
        y[ri[p]] += s->k_full[p] * uj;
      }
    }
    ldpmp_solver_contract_(s, y, gP);
    for (size_t r = 0; r < s->reduced_count; r++) {
      size_t e = (size_t)s->reduced_ext[r];
      q[r] = Fref[e] - gP[e];
    }
    double wl = 0.0;
    con->gradient(con->content, s, P, Fref, lam, w, &wl);
    rc = ldpmp_solver_factorize_(s);
    st->factorizations++;
    if (!rc) {
      rc = ldpmp_linsolve_solve(s->ls, s->R, s->du);
    }
    if (!rc) {
      rc = ldpmp_linsolve_solve(s->ls, q, duq);
    }
    if (rc) {
      return rc;
    }
    /* G + w . (du + dl duq) + wl dl = 0 */
    double wR = 0.0, wq = wl, wscale = fabs(wl);
    for (size_t r = 0; r < s->reduced_count; r++) {
      size_t e = (size_t)s->reduced_ext[r];
      wR += w[e] * s->du[r];
      wq += w[e] * duq[r];
      wscale += fabs(w[e] * duq[r]);
    }
    if (!(fabs(wq) > con->singular * wscale) || !isfinite(wq)) {
      return LDPMP_ERROR(LDPMP_ESINGULAR,
                         "%s: the constraint does not respond to the load "
                         "factor at t = %g s (%s)", con->name, t1,
                         con->singular_hint);
    }
    double dl = -(G + wR) / wq;
    lam += dl;
    for (size_t r = 0; r < s->reduced_count; r++) {
      size_t e = (size_t)s->reduced_ext[r];
      s->v_trial[e] += s->du[r] + dl * duq[r];
    }
    for (size_t e = 0; e < s->ext_count; e++) {
      if (s->bc->kind[e] == LDPMP_BC_DOF_PRESCRIBED) {
        s->v_trial[e] = lam * P[e];
      }
    }
    if ((rc = evaluate(s, dt, tangent, &st->lattice)) != 0) {
      return rc;
    }
  }
  st->iterations += s->opt.max_iterations;
  return LDPMP_ERROR(LDPMP_ECONVERGE,
                     "%s: Newton did not converge in %d iterations on "
                     "t = %g .. %g s (|R| = %.3e N, constraint off by "
                     "%.3e %s)",
                     con->name, s->opt.max_iterations, t0, t1, rn, G,
                     con->unit);
}

int ldpmp_solver_bordered_(ldpmp_solver *s, double t0, double t1,
                           ldpmp_bordered_constraint *con, double *lambda,
                           ldpmp_solver_stats *st) {
  int rce = ldpmp_solver_apply_environment(s, t0, t1);
  if (rce) {
    return rce;
  }
  size_t ne = s->ext_count, nr = s->reduced_count;
  double *P = malloc((5 * ne + 2 * nr + s->dof_count + 1) * sizeof(double));
  if (!P) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "%s: out of memory", con->name);
  }
  double *Fref = P + ne, *gP = Fref + ne, *w = gP + ne, *q = w + ne,
         *duq = q + nr, *y = duq + nr;
  ldpmp_solver_pattern_(s, P, Fref);
  int rc = con->begin ? con->begin(con->content, s, P, Fref, *lambda) : 0;
  if (!rc) {
    rc = bordered(s, t0, t1, con, lambda, st, P, Fref, gP, q, duq, y, w);
  }
  free(P);
  return rc;
}

/* ------------------------------------------- the linear measure c . v */
typedef struct {
  const double *c; /* NULL: the load factor itself */
  double target;
} linear_measure;

static double lin_value(void *content, const ldpmp_solver *s, const double *P,
                        const double *Fref, double lam) {
  const linear_measure *x = content;
  (void)P;
  (void)Fref;
  if (!x->c) {
    return lam - x->target;
  }
  double m = 0.0;
  for (size_t e = 0; e < s->ext_count; e++) {
    m += x->c[e] * s->v_trial[e];
  }
  return m - x->target;
}
static void lin_gradient(void *content, const ldpmp_solver *s,
                         const double *P, const double *Fref, double lam,
                         double *w, double *wl) {
  const linear_measure *x = content;
  (void)Fref;
  (void)lam;
  double cP = 0.0;
  for (size_t e = 0; e < s->ext_count; e++) {
    w[e] = x->c ? x->c[e] : 0.0;
    cP += w[e] * P[e];
  }
  *wl = x->c ? cP : 1.0;
}

int ldpmp_solver_solve_indirect(ldpmp_solver *s, double t0, double t1,
                                const double *c, double m_target,
                                double *lambda, ldpmp_solver_stats *st) {
  linear_measure lm = {.c = c, .target = m_target};
  ldpmp_bordered_constraint con = {
      .content = &lm,
      .value = lin_value,
      .gradient = lin_gradient,
      .singular = 0.0,
      .name = "indirect control",
      .unit = "m",
      .singular_hint = "the controlled measure is not moved by the load"};
  /* the tolerance on the measure: relative to the target and to the
     step's increment */
  double m0 = *lambda;
  if (c) {
    m0 = 0.0;
    for (size_t e = 0; e < s->ext_count; e++) {
      m0 += c[e] * s->v[e];
    }
  }
  con.tol = 1e-9 * (fabs(m_target) + fabs(m_target - m0)) + 1e-300;
  return ldpmp_solver_bordered_(s, t0, t1, &con, lambda, st);
}

