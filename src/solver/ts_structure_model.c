/* Structure-level integrator of a viscoelastic lattice: the model part,
 * free of SUNDIALS (equilibrium with the glassy stiffness, facet stresses
 * and rates, the facet-local preconditioner's algebra, facet states, range
 * check). See src/solver/ts_structure_impl.h and docs/formulation.md,
 * "Structure-level time integration". */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "solver/ts_structure_impl.h"

double ts_structure_cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ldpmp_ts_structure_options_defaults(ldpmp_ts_structure_options *o) {
  memset(o, 0, sizeof *o);
  o->rtol = 1e-6;
  o->atol = 0.0;
  o->max_steps = 1000000;
  o->precondition = 1;
  o->max_krylov = 5;
}

/* Facet stresses (sigma_V, sigma_ND, sigma_M, sigma_L) from strains eps and
 * viscous strains y (glassy elastic response minus the viscous part):
 * sigma_V = E_V eps_V, sigma_D = E_D eps_D - sum_mu E_mu e_mu (Eqs. 9-10
 * with sigma_mu = E_mu (eps_D - e_mu)). */
static void facet_stresses(const ldpmp_ts_structure *ts, const double *y,
                           const double *eps, double *sig) {
  const size_t nk = ts->nk;
  for (size_t k = 0; k < ts->nf; k++) {
    const ts_structure_material *mt = ts_structure_facet_material(ts, k);
    const double *e = eps + 4 * k, *yk = y + nk * k;
    double S[3] = {0.0, 0.0, 0.0};
    for (size_t mu = 0; mu < mt->M; mu++) {
      for (int c = 0; c < 3; c++) {
        S[c] += mt->E_mu[mu] * yk[3 * mu + (size_t)c];
      }
    }
    double *sk = sig + 4 * k;
    sk[0] = mt->E_V * e[0];
    sk[1] = mt->E_D * (e[1] - e[0]) - S[0];
    sk[2] = mt->E_D * e[2] - S[1];
    sk[3] = mt->E_D * e[3] - S[2];
  }
}

int ts_structure_forces(ldpmp_ts_structure *ts) {
  ldpmp_lattice_assemble_forces(ts->lat, ts->sig, ts->f);
  /* distributed: each rank assembled its elements */
  return ts->s->comm ? ldpmp_comm_sum(ts->s->comm, ts->f, ts->ndof)
                     : LDPMP_SUCCESS;
}

/* Equilibrium at time t for viscous state y: ts->v (extended values),
 * ts->u, ts->eps (facet strains), ts->sig (facet stresses). */
int ts_structure_equilibrium(ldpmp_ts_structure *ts, double t,
                             const double *y) {
  ldpmp_solver *s = ts->s;
  double c0 = ts_structure_cpu_seconds();
  memset(ts->v, 0, ts->next * sizeof(double));
  ldpmp_solver_set_prescribed_(s, t, ts->v);
  int moved = 0;
  for (size_t e = 0; e < ts->next && !moved; e++) {
    moved = ts->v[e] != 0.0;
  }
  if (moved) {
    ldpmp_solver_expand_(s, ts->v, ts->u);
    ldpmp_lattice_strains(ts->lat, ts->u, ts->eps);
  } else {
    /* nothing prescribed moves (force control, fixed supports): zero
       strains, no pass over the facets */
    memset(ts->eps, 0, 4 * ts->nf * sizeof(double));
  }
  double c1 = ts_structure_cpu_seconds();
  facet_stresses(ts, y, ts->eps, ts->sig);
  int rcf = ts_structure_forces(ts);
  if (rcf) {
    return rcf;
  }
  ldpmp_solver_contract_(s, ts->f, ts->g);
  for (size_t r = 0; r < ts->nred; r++) {
    size_t e = (size_t)s->reduced_ext[r];
    ts->b[r] = ldpmp_solver_external_force_(s, e, t) - ts->g[e];
  }
  double c2 = ts_structure_cpu_seconds();
  int rc = ldpmp_linsolve_solve(ts->ls, ts->b, ts->b);
  double c3 = ts_structure_cpu_seconds();
  ts->acc.solves++;
  if (rc) {
    return rc;
  }
  for (size_t r = 0; r < ts->nred; r++) {
    ts->v[s->reduced_ext[r]] = ts->b[r];
  }
  ldpmp_solver_expand_(s, ts->v, ts->u);
  ldpmp_lattice_strains(ts->lat, ts->u, ts->eps);
  facet_stresses(ts, y, ts->eps, ts->sig);
  double c4 = ts_structure_cpu_seconds();
  ts->acc.seconds_strain += (c1 - c0) + (c4 - c3);
  ts->acc.seconds_assembly += c2 - c1;
  ts->acc.seconds_solve += c3 - c2;
  return LDPMP_SUCCESS;
}

/* Rates of facet k at strains e (4) and state yk; fills yd. Optionally
 * the preconditioner data. Returns 0 or 1 (shift factor overflow). */
static int facet_rates(ldpmp_ts_structure *ts, size_t k, const double *e,
                       const double *sk, const double *yk, double *yd,
                       int want_prec) {
  const size_t M = ts->M;
  const ts_structure_material *mt = ts_structure_facet_material(ts, k);
  double eD[3] = {e[1] - e[0], e[2], e[3]};
  const double *sD = sk + 1;
  double snorm = sqrt(sD[0] * sD[0] + sD[1] * sD[1] + sD[2] * sD[2]);
  double dgs = 0.0;
  double g = ldpmp_facet_inv_shift(snorm, mt->sigma_D0, want_prec ? &dgs
                                                                   : NULL);
  if (!isfinite(g)) {
    return 1;
  }
  double diss = 0.0;
  if (want_prec) {
    ts->psd[3 * k] = sD[0];
    ts->psd[3 * k + 1] = sD[1];
    ts->psd[3 * k + 2] = sD[2];
  }
  for (size_t mu = 0; mu < mt->M; mu++) {
    for (int c = 0; c < 3; c++) {
      size_t i = 3 * mu + (size_t)c;
      double smu = mt->E_mu[mu] * (eD[c] - yk[i]);
      double r = g * smu * mt->inv_Eth[mu];
      yd[i] = r;
      diss += smu * r;
      if (want_prec) {
        /* J = D + a b^T: D = -g/theta_mu, a = sigma_mu g'(s)/(E_mu
           theta_mu), b = -E_nu sigma_D / s (dgs = g'(s)/s) */
        ts->pa[k * 3 * M + i] = smu * dgs * mt->inv_Eth[mu];
        ts->pb[k * 3 * M + i] = -mt->E_mu[mu] * sD[c];
      }
    }
    if (want_prec) {
      ts->pg[k * M + mu] = g * mt->inv_th[mu];
    }
  }
  /* the units this facet's material does not have: no motion (identity
     rows of the preconditioner) */
  for (size_t i = 3 * mt->M; i < 3 * M; i++) {
    yd[i] = 0.0;
    if (want_prec) {
      ts->pa[k * 3 * M + i] = 0.0;
      ts->pb[k * 3 * M + i] = 0.0;
      ts->pg[k * M + i / 3] = 0.0;
    }
  }
  if (want_prec) {
    ts->prank[k] = dgs != 0.0;
  }
  yd[3 * M] = diss;
  return 0;
}

int ts_structure_rates(ldpmp_ts_structure *ts, double t, const double *y,
                       double *yd, int want_prec) {
  int rc = ts_structure_equilibrium(ts, t, y);
  if (rc) {
    snprintf(ts->fail_msg, sizeof ts->fail_msg, "%s", ldpmp_error_message());
    return 1;
  }
  double c0 = ts_structure_cpu_seconds();
  int bad = 0;
  for (size_t k = 0; k < ts->nf && !bad; k++) {
    bad = facet_rates(ts, k, ts->eps + 4 * k, ts->sig + 4 * k,
                      y + ts->nk * k, yd + ts->nk * k, want_prec);
    if (bad) {
      snprintf(ts->fail_msg, sizeof ts->fail_msg,
               "facet %zu: Eyring shift factor overflows at t = %g s", k, t);
    }
  }
  ts->acc.facet_evals += (long)ts->nf;
  ts->acc.seconds_facet += ts_structure_cpu_seconds() - c0;
  return bad;
}

int ts_structure_strain_scale(ldpmp_ts_structure *ts, double *scale) {
  *scale = 0.0;
  double *y0 = calloc(ts->nf * ts->nk + 1, sizeof(double));
  if (y0 == NULL) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %zu facets",
                       ts->nf);
  }
  int rc = LDPMP_SUCCESS;
  for (size_t q = 0; q < ts->nseg && rc == LDPMP_SUCCESS; q++) {
    rc = ts_structure_equilibrium(ts, ts->seg_end[q], y0);
    if (rc) {
      rc = LDPMP_ERROR(rc, "structure integrator: glassy response at %g s: "
                       "%s", ts->seg_end[q], ldpmp_error_message());
      break;
    }
    double sum = 0.0;
    for (size_t k = 0; k < ts->nf; k++) {
      const double *e = ts->eps + 4 * k;
      double d0 = e[1] - e[0];
      sum += d0 * d0 + e[2] * e[2] + e[3] * e[3];
    }
    double rms = ts->nf ? sqrt(sum / (double)ts->nf) : 0.0;
    *scale = fmax(*scale, rms);
  }
  free(y0);
  return rc;
}

/* zk = (I - gamma J_k)^-1 rk on facet k's 3M viscous strains: J_k = D + a
 * b^T (Sherman-Morrison) */
static void facet_local_solve(const ldpmp_ts_structure *ts, size_t k,
                              double gamma, const double *rk, double *zk) {
  const size_t M = ts->M, n3 = 3 * M;
  {
    const double *a = ts->pa + n3 * k, *b = ts->pb + n3 * k;
    double bw = 0.0, bq = 0.0;
    for (size_t mu = 0; mu < M; mu++) {
      double dinv = 1.0 / (1.0 + gamma * ts->pg[k * M + mu]);
      for (int c = 0; c < 3; c++) {
        size_t i = 3 * mu + (size_t)c;
        zk[i] = rk[i] * dinv;
        if (ts->prank[k]) {
          bw += b[i] * zk[i];
          bq += b[i] * a[i] * dinv;
        }
      }
    }
    if (ts->prank[k]) {
      double den = 1.0 - gamma * bq;
      if (den != 0.0) {
        double f = gamma * bw / den;
        for (size_t mu = 0; mu < M; mu++) {
          double dinv = 1.0 / (1.0 + gamma * ts->pg[k * M + mu]);
          for (int c = 0; c < 3; c++) {
            size_t i = 3 * mu + (size_t)c;
            zk[i] += f * a[i] * dinv;
          }
        }
      }
    }
  }
}

void ts_structure_precond_solve(const ldpmp_ts_structure *ts, double gamma,
                                const double *r, double *z) {
  const size_t nk = ts->nk, n3 = 3 * ts->M;
  for (size_t k = 0; k < ts->nf; k++) {
    facet_local_solve(ts, k, gamma, r + nk * k, z + nk * k);
    z[nk * k + n3] = r[nk * k + n3];
  }
}

/* (C_k d)_i = d (rates of facet k's viscous strains) / d eps_D . dD: the
 * facet-local data of the last rates with want_prec */
static void facet_rate_strain(const ldpmp_ts_structure *ts, size_t k,
                              const double dD[3], double *col) {
  const size_t M = ts->M, n3 = 3 * M;
  const ts_structure_material *mt = ts_structure_facet_material(ts, k);
  const double *sD = ts->psd + 3 * k, *a = ts->pa + n3 * k;
  double sd = mt->E_D * (sD[0] * dD[0] + sD[1] * dD[1] + sD[2] * dD[2]);
  for (size_t mu = 0; mu < M; mu++) {
    double gth = ts->pg[k * M + mu];
    for (int c = 0; c < 3; c++) {
      size_t i = 3 * mu + (size_t)c;
      col[i] = gth * dD[c] + (ts->prank[k] ? a[i] * sd : 0.0);
    }
  }
}

int ts_structure_newton_setup(ldpmp_ts_structure *ts, double gamma) {
  const size_t M = ts->M, n3 = 3 * M;
  ldpmp_solver *s = ts->s;
  double c0 = ts_structure_cpu_seconds();
  double col[3 * LDPMP_MATERIAL_CHAIN_MAX], q[3 * LDPMP_MATERIAL_CHAIN_MAX];
  for (size_t k = 0; k < ts->nf; k++) {
    const ts_structure_material *mt = ts_structure_facet_material(ts, k);
    /* T_D = E_D I - gamma P A^-1 C (deviatoric 3 x 3), P z = sum_mu E_mu
       z_mu: the stiffness of facet k once its viscous strains follow */
    double TD[3][3];
    for (int cc = 0; cc < 3; cc++) {
      double dD[3] = {0.0, 0.0, 0.0};
      dD[cc] = 1.0;
      facet_rate_strain(ts, k, dD, col);
      facet_local_solve(ts, k, gamma, col, q);
      for (int c = 0; c < 3; c++) {
        double pq = 0.0;
        for (size_t mu = 0; mu < M; mu++) {
          pq += mt->E_mu[mu] * q[3 * mu + (size_t)c];
        }
        TD[c][cc] = (c == cc ? mt->E_D : 0.0) - gamma * pq;
      }
    }
    (void)n3;
    /* in the lattice's components: eps_D = (eps_N - eps_V, eps_M, eps_L) */
    double *T = ts->ntan + 16 * k;
    T[0] = mt->E_V;
    T[1] = T[2] = T[3] = 0.0;
    for (int r = 0; r < 3; r++) {
      double *row = T + 4 * (r + 1);
      row[0] = -TD[r][0];
      row[1] = TD[r][0];
      row[2] = TD[r][1];
      row[3] = TD[r][2];
    }
  }
  ldpmp_lattice_assemble_tangent(ts->lat, ts->ntan, ts->nkfull);
  memset(ts->nkred, 0, (s->reduced_nnz + 1) * sizeof(double));
  for (size_t q2 = 0; q2 < s->scatter_count; q2++) {
    ts->nkred[s->scatter_reduced[q2]] +=
        s->scatter_coef[q2] * ts->nkfull[s->scatter_full[q2]];
  }
  int rc = ldpmp_linsolve_factor(ts->nls, ts->nkred);
  ts->acc.newton_factorizations++;
  ts->ngamma = gamma;
  ts->acc.seconds_solve += ts_structure_cpu_seconds() - c0;
  if (rc) {
    snprintf(ts->fail_msg, sizeof ts->fail_msg,
             "Newton matrix at gamma = %g s: %s", gamma,
             ldpmp_error_message());
    return 1;
  }
  return 0;
}

int ts_structure_newton_solve(ldpmp_ts_structure *ts, double gamma,
                              const double *r, double *x) {
  const size_t M = ts->M, nk = ts->nk, n3 = 3 * M;
  ldpmp_solver *s = ts->s;
  const double gs = ts->ngamma;
  double c0 = ts_structure_cpu_seconds();
  /* Woodbury: N = A - gamma C B K_g^-1 G, A = I - gamma J_local:
     N^-1 r = z + gamma A^-1 C B S^-1 G z, z = A^-1 r, S = K_g - gamma G
     A^-1 C B (the factorised Newton matrix on the displacements) */
  for (size_t k = 0; k < ts->nf; k++) {
    const ts_structure_material *mt = ts_structure_facet_material(ts, k);
    const double *zk = x + nk * k;
    facet_local_solve(ts, k, gs, r + nk * k, x + nk * k);
    x[nk * k + n3] = r[nk * k + n3];
    double P[3] = {0.0, 0.0, 0.0};
    for (size_t mu = 0; mu < M; mu++) {
      for (int c = 0; c < 3; c++) {
        P[c] += mt->E_mu[mu] * zk[3 * mu + (size_t)c];
      }
    }
    double *sk = ts->sig + 4 * k;
    sk[0] = 0.0;
    sk[1] = P[0];
    sk[2] = P[1];
    sk[3] = P[2];
  }
  if (ts_structure_forces(ts)) {
    snprintf(ts->fail_msg, sizeof ts->fail_msg, "Newton solve: %s",
             ldpmp_error_message());
    return 1;
  }
  ldpmp_solver_contract_(s, ts->f, ts->g);
  for (size_t r2 = 0; r2 < ts->nred; r2++) {
    ts->b[r2] = ts->g[s->reduced_ext[r2]];
  }
  double c1 = ts_structure_cpu_seconds();
  int rc = ldpmp_linsolve_solve(ts->nls, ts->b, ts->b);
  double c2 = ts_structure_cpu_seconds();
  ts->acc.newton_solves++;
  if (rc) {
    snprintf(ts->fail_msg, sizeof ts->fail_msg, "Newton solve: %s",
             ldpmp_error_message());
    return 1;
  }
  memset(ts->v, 0, ts->next * sizeof(double));
  for (size_t r2 = 0; r2 < ts->nred; r2++) {
    ts->v[s->reduced_ext[r2]] = ts->b[r2];
  }
  ldpmp_solver_expand_(s, ts->v, ts->u);
  ldpmp_lattice_strains(ts->lat, ts->u, ts->eps);
  double col[3 * LDPMP_MATERIAL_CHAIN_MAX], w[3 * LDPMP_MATERIAL_CHAIN_MAX];
  /* the BDF correction for gamma moved since the factorisation (as
     SUNDIALS' matrix-based solvers do) */
  double scale = gamma != gs ? 2.0 / (1.0 + gamma / gs) : 1.0;
  for (size_t k = 0; k < ts->nf; k++) {
    const double *e = ts->eps + 4 * k;
    double dD[3] = {e[1] - e[0], e[2], e[3]};
    facet_rate_strain(ts, k, dD, col);
    facet_local_solve(ts, k, gs, col, w);
    double *xk = x + nk * k;
    for (size_t i = 0; i < n3; i++) {
      xk[i] = scale * (xk[i] + gs * w[i]);
    }
    xk[n3] *= scale;
  }
  double c3 = ts_structure_cpu_seconds();
  ts->acc.seconds_solve += c2 - c1;
  ts->acc.seconds_strain += (c1 - c0) + (c3 - c2);
  return 0;
}

size_t ts_structure_segment_of(const ldpmp_ts_structure *ts, double t) {
  for (size_t q = 0; q < ts->nseg; q++) {
    if (t < ts->seg_end[q] * (1.0 - 1e-14)) {
      return q;
    }
  }
  return ts->nseg;
}

int ts_structure_rate_jump(const ldpmp_ts_structure *ts, size_t q) {
  const ldpmp_loading *ld = ts->s->ld;
  if (q + 1 >= ts->nseg) {
    return 0;
  }
  for (size_t c = 0; c < ld->channel_count; c++) {
    double v0 = q > 0 ? ld->channel_value[c][q - 1] : 0.0;
    double r0 = (ld->channel_value[c][q] - v0) / ld->segment[q].duration;
    double r1 = (ld->channel_value[c][q + 1] - ld->channel_value[c][q]) /
                ld->segment[q + 1].duration;
    if (r0 != r1) {
      return 1;
    }
  }
  return 0;
}

void ts_structure_build_states(ldpmp_ts_structure *ts, const double *y) {
  const size_t M = ts->M;
  for (size_t k = 0; k < ts->nf; k++) {
    const ts_structure_material *mt = ts_structure_facet_material(ts, k);
    ldpmp_facet_state *st = &ts->states[k];
    const double *e = ts->eps + 4 * k, *sk = ts->sig + 4 * k;
    const double *yk = y + ts->nk * k;
    ldpmp_facet_state_init(mt->m, st);
    double eD[3] = {e[1] - e[0], e[2], e[3]};
    st->sig_V_eff = sk[0];
    double stored = 0.5 * sk[0] * sk[0] / mt->E_V;
    for (int c = 0; c < 3; c++) {
      st->sig_D_eff[c] = sk[1 + c];
      st->eps_creep[c] = eD[c] - sk[1 + c] / mt->E_D;
      stored += 0.5 * mt->m->E_long_eff * eD[c] * eD[c];
    }
    for (size_t mu = 0; mu < mt->M; mu++) {
      for (int c = 0; c < 3; c++) {
        double smu = mt->E_mu[mu] * (eD[c] - yk[3 * mu + (size_t)c]);
        st->sig_mu[mu][c] = smu;
        stored += 0.5 * smu * smu / mt->E_mu[mu];
      }
    }
    memcpy(st->eps_old, e, sizeof st->eps_old);
    memcpy(st->sigma, sk, sizeof st->sigma);
    st->dissipated = yk[3 * M];
    st->work = stored + st->dissipated;
    /* history maxima (Eq. 26, compaction), over the output/check times */
    double epsN_eq = e[0] + mt->m->alpha * eD[0];
    double epsT = sqrt(e[2] * e[2] + e[3] * e[3]);
    double *h = ts->states_dmax + 3 * k;
    h[0] = fmax(h[0], epsN_eq);
    h[1] = fmax(h[1], epsT);
    h[2] = fmin(h[2], epsN_eq);
    st->epsN_eq_max = h[0];
    st->epsT_max = h[1];
    st->epsN_eq_min = h[2];
  }
}

int ts_structure_check_range(ldpmp_ts_structure *ts, double t,
                             const double *y) {
  int rc = ts_structure_equilibrium(ts, t, y);
  if (rc) {
    return rc;
  }
  ts_structure_build_states(ts, y);
  for (size_t k = 0; k < ts->nf; k++) {
    ldpmp_facet_state ns;
    double sg[4];
    const double *e = ts->eps + 4 * k;
    rc = ldpmp_facet_advance(ts->fw[ts->fmat ? ts->fmat[k] : 0],
                             ts->mesh->facet_length[k], e, e, 0.0,
                             &ts->states[k], &ns, sg, NULL, NULL);
    if (rc == LDPMP_SUCCESS && (ns.damage > 0.0 || ns.compacted)) {
      return LDPMP_ERROR(
          LDPMP_EFAILED,
          "structure integrator: facet %zu (nodes %zu-%zu) reaches the %s "
          "boundary at t = %.6g s (sigma_V = %.4g, sigma_ND = %.4g, sigma_M "
          "= %.4g, sigma_L = %.4g Pa); the scheme covers viscoelasticity "
          "without damage or compaction: use solver.time_integration = "
          "\"grid\" for this history",
          k, ts->mesh->facet_nodes[2 * k], ts->mesh->facet_nodes[2 * k + 1],
          ns.damage > 0.0 ? "fracture/friction" : "compaction", t,
          ts->sig[4 * k], ts->sig[4 * k + 1], ts->sig[4 * k + 2],
          ts->sig[4 * k + 3]);
    }
    if (rc) {
      return rc;
    }
  }
  return LDPMP_SUCCESS;
}
