/* Structure-level CVODE integrator of a viscoelastic lattice (the CVODE
 * adapter of include/ldpmp/ts_structure.h; the only file of the solver
 * that includes SUNDIALS). See the header and docs/formulation.md,
 * "Structure-level time integration".
 *
 * State layout: facet k owns y[k*nk .. k*nk + nk - 1], nk = 3M + 1: the
 * viscous strains e_mu (unit mu, component c at 3 mu + c; components ND,
 * M, L) and, last, the viscous dissipation density (J/m^3).
 *
 * Callback status: 0 ok, 1 recoverable (shift factor overflow, a failed
 * solve), -1 unrecoverable. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "ldpmp/ts_structure.h"
#include "material/facet_impl.h"
#include "solver/solver_impl.h"

typedef struct {
  long steps, rhs, nni, etf, ncf, lin_rhs, lin, pe, ps;
} raw_counters;

struct ldpmp_ts_structure {
  ldpmp_solver *s;
  ldpmp_lattice *lat;
  const ldpmp_mesh *mesh;
  const ldpmp_material *m;
  ldpmp_ts_structure_options opt;
  size_t nf, M, nk, ndof, next, nred;
  int boundaries; /* fracture or compaction on: check the range per step */
  /* material constants */
  double E_V, E_D, sigma_D0;
  double E_mu[LDPMP_CHAIN_MAX], inv_Eth[LDPMP_CHAIN_MAX],
      inv_th[LDPMP_CHAIN_MAX];
  /* glassy stiffness, reduced */
  ldpmp_linsolve *ls;
  double *kfull, *kred;
  /* work vectors */
  double *v, *u, *eps, *sig, *f, *g, *b;
  /* preconditioner data per facet: g/theta_mu in pd[k*(M) + mu], the
   * rank-one vectors a (3M) and b (3M) */
  double *pg, *pa, *pb;
  int *prank; /* nonzero if facet k has a rank-one term */
  /* last output */
  double t, tcur, *v_out, *g_out;
  double *states_dmax; /* running history maxima (3 per facet) */
  ldpmp_facet_state *states;
  ldpmp_facet_integrator *fw; /* range check */
  /* segments */
  size_t nseg;
  double *seg_end;
  /* CVODE */
  SUNContext ctx;
  void *mem;
  N_Vector y;
  SUNLinearSolver LS;
  ldpmp_ts_structure_stats acc;  /* own counters (solves, times) */
  raw_counters base; /* CVODE's, before the last re-init */
  /* the linear solver's counters restart only at the first CVode call
     after a re-init: their values at the re-init, folded in then */
  raw_counters pend;
  int pending;
  long reinits;
  char fail_msg[512];
};

static double cpu_seconds(void) {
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
  const size_t M = ts->M, nk = ts->nk;
  for (size_t k = 0; k < ts->nf; k++) {
    const double *e = eps + 4 * k, *yk = y + nk * k;
    double S[3] = {0.0, 0.0, 0.0};
    for (size_t mu = 0; mu < M; mu++) {
      for (int c = 0; c < 3; c++) {
        S[c] += ts->E_mu[mu] * yk[3 * mu + (size_t)c];
      }
    }
    double *sk = sig + 4 * k;
    sk[0] = ts->E_V * e[0];
    sk[1] = ts->E_D * (e[1] - e[0]) - S[0];
    sk[2] = ts->E_D * e[2] - S[1];
    sk[3] = ts->E_D * e[3] - S[2];
  }
}

/* Equilibrium at time t for viscous state y: ts->v (extended values),
 * ts->u, ts->eps (facet strains), ts->sig (facet stresses). */
static int equilibrium(ldpmp_ts_structure *ts, double t, const double *y) {
  ldpmp_solver *s = ts->s;
  double c0 = cpu_seconds();
  memset(ts->v, 0, ts->next * sizeof(double));
  ldpmp_solver_set_prescribed_(s, t, ts->v);
  ldpmp_solver_expand_(s, ts->v, ts->u);
  ldpmp_lattice_strains(ts->lat, ts->u, ts->eps);
  double c1 = cpu_seconds();
  facet_stresses(ts, y, ts->eps, ts->sig);
  ldpmp_lattice_assemble_forces(ts->lat, ts->sig, ts->f);
  ldpmp_solver_contract_(s, ts->f, ts->g);
  for (size_t r = 0; r < ts->nred; r++) {
    size_t e = (size_t)s->reduced_ext[r];
    ts->b[r] = ldpmp_solver_external_force_(s, e, t) - ts->g[e];
  }
  double c2 = cpu_seconds();
  int rc = ldpmp_linsolve_solve(ts->ls, ts->b, ts->b);
  double c3 = cpu_seconds();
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
  double c4 = cpu_seconds();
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
  double eD[3] = {e[1] - e[0], e[2], e[3]};
  const double *sD = sk + 1;
  double snorm = sqrt(sD[0] * sD[0] + sD[1] * sD[1] + sD[2] * sD[2]);
  double dgs = 0.0;
  double g = ldpmp_facet_inv_shift(snorm, ts->sigma_D0, want_prec ? &dgs
                                                                   : NULL);
  if (!isfinite(g)) {
    return 1;
  }
  double diss = 0.0;
  for (size_t mu = 0; mu < M; mu++) {
    for (int c = 0; c < 3; c++) {
      size_t i = 3 * mu + (size_t)c;
      double smu = ts->E_mu[mu] * (eD[c] - yk[i]);
      double r = g * smu * ts->inv_Eth[mu];
      yd[i] = r;
      diss += smu * r;
      if (want_prec) {
        /* J = D + a b^T: D = -g/theta_mu, a = sigma_mu g'(s)/(E_mu
           theta_mu), b = -E_nu sigma_D / s (dgs = g'(s)/s) */
        ts->pa[k * 3 * M + i] = smu * dgs * ts->inv_Eth[mu];
        ts->pb[k * 3 * M + i] = -ts->E_mu[mu] * sD[c];
      }
    }
    if (want_prec) {
      ts->pg[k * M + mu] = g * ts->inv_th[mu];
    }
  }
  if (want_prec) {
    ts->prank[k] = dgs != 0.0;
  }
  yd[3 * M] = diss;
  return 0;
}

static int rates(ldpmp_ts_structure *ts, double t, const double *y,
                 double *yd, int want_prec) {
  int rc = equilibrium(ts, t, y);
  if (rc) {
    snprintf(ts->fail_msg, sizeof ts->fail_msg, "%s", ldpmp_error_message());
    return 1;
  }
  double c0 = cpu_seconds();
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
  ts->acc.seconds_facet += cpu_seconds() - c0;
  return bad;
}

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  ldpmp_ts_structure *ts = user;
  return rates(ts, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), 0);
}

static int psetup_fn(sunrealtype t, N_Vector y, N_Vector fy,
                     sunbooleantype jok, sunbooleantype *jcur,
                     sunrealtype gamma, void *user) {
  ldpmp_ts_structure *ts = user;
  (void)gamma;
  if (jok) {
    *jcur = SUNFALSE;
    return 0;
  }
  /* the facet-local Jacobian at the equilibrium of (t, y); the rates are
     written to a scratch (fy is CVODE's and must not change) */
  N_Vector tmp = N_VClone(fy);
  if (tmp == NULL) {
    return -1;
  }
  int rc = rates(ts, t, N_VGetArrayPointer(y), N_VGetArrayPointer(tmp), 1);
  N_VDestroy(tmp);
  *jcur = SUNTRUE;
  return rc;
}

/* z = (I - gamma J_local)^-1 r, facet by facet (Sherman-Morrison) */
static int psolve_fn(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r,
                     N_Vector z, sunrealtype gamma, sunrealtype delta, int lr,
                     void *user) {
  ldpmp_ts_structure *ts = user;
  (void)t;
  (void)y;
  (void)fy;
  (void)delta;
  (void)lr;
  const double *rv = N_VGetArrayPointer(r);
  double *zv = N_VGetArrayPointer(z);
  const size_t M = ts->M, nk = ts->nk, n3 = 3 * M;
  for (size_t k = 0; k < ts->nf; k++) {
    const double *rk = rv + nk * k;
    double *zk = zv + nk * k;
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
    zk[n3] = rk[n3];
  }
  return 0;
}

void ldpmp_ts_structure_destroy(ldpmp_ts_structure **pts) {
  if (pts == NULL || *pts == NULL) {
    return;
  }
  ldpmp_ts_structure *ts = *pts;
  if (ts->mem) {
    CVodeFree(&ts->mem);
  }
  if (ts->LS) {
    SUNLinSolFree(ts->LS);
  }
  if (ts->y) {
    N_VDestroy(ts->y);
  }
  if (ts->ctx) {
    SUNContext_Free(&ts->ctx);
  }
  ldpmp_linsolve_destroy(&ts->ls);
  ldpmp_facet_integrator_destroy(&ts->fw);
  free(ts->kfull);
  free(ts->kred);
  free(ts->v);
  free(ts->u);
  free(ts->eps);
  free(ts->sig);
  free(ts->f);
  free(ts->g);
  free(ts->b);
  free(ts->pg);
  free(ts->pa);
  free(ts->pb);
  free(ts->prank);
  free(ts->v_out);
  free(ts->g_out);
  free(ts->states);
  free(ts->states_dmax);
  free(ts->seg_end);
  free(ts);
  *pts = NULL;
}

#define CHECK_CV(call, what)                                                 \
  do {                                                                       \
    int flag_ = (call);                                                      \
    if (flag_ < 0) {                                                         \
      rc = LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: %s: %s", what, \
                       CVodeGetReturnFlagName(flag_));                       \
      goto fail;                                                             \
    }                                                                        \
  } while (0)

int ldpmp_ts_structure_create(ldpmp_solver *s,
                              const ldpmp_ts_structure_options *opt,
                              ldpmp_ts_structure **out) {
  int rc = LDPMP_SUCCESS;
  *out = NULL;
  const ldpmp_material *m = ldpmp_lattice_material(s->lat);
  if (m->split != LDPMP_SPLIT_VD) {
    return LDPMP_ERROR(LDPMP_EINPUT,
                       "structure integrator: needs the volumetric-deviatoric "
                       "split (material.split = \"vd\")");
  }
  if (s->time != 0.0) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "structure integrator: must start at t = 0");
  }
  ldpmp_ts_structure *ts = calloc(1, sizeof *ts);
  if (ts == NULL) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
  }
  ts->s = s;
  ts->lat = s->lat;
  ts->mesh = ldpmp_lattice_mesh(s->lat);
  ts->m = m;
  if (opt) {
    ts->opt = *opt;
  } else {
    ldpmp_ts_structure_options_defaults(&ts->opt);
  }
  if (ts->opt.atol <= 0.0) {
    ts->opt.atol = 1e-4 * ts->opt.rtol;
  }
  ts->nf = ts->mesh->facet_count;
  ts->M = m->chain_count;
  ts->nk = 3 * ts->M + 1;
  ts->ndof = s->dof_count;
  ts->next = s->ext_count;
  ts->nred = s->reduced_count;
  ts->boundaries = m->fracture || m->compaction;
  ts->E_V = m->E_V;
  ts->E_D = m->E_D;
  ts->sigma_D0 = m->sigma_D0;
  for (size_t mu = 0; mu < ts->M; mu++) {
    ts->E_mu[mu] = m->chain[mu].E_mu;
    ts->inv_th[mu] = 1.0 / m->chain[mu].theta_mu;
    ts->inv_Eth[mu] = 1.0 / (m->chain[mu].E_mu * m->chain[mu].theta_mu);
  }
  size_t n, nnz;
  const int *cp, *ri;
  ldpmp_lattice_pattern(ts->lat, &n, &cp, &ri);
  nnz = (size_t)cp[n];
  size_t nf = ts->nf, M = ts->M;
  ts->kfull = calloc(nnz, sizeof(double));
  ts->kred = calloc(s->reduced_nnz + 1, sizeof(double));
  ts->v = calloc(ts->next, sizeof(double));
  ts->u = calloc(ts->ndof, sizeof(double));
  ts->eps = calloc(4 * nf, sizeof(double));
  ts->sig = calloc(4 * nf, sizeof(double));
  ts->f = calloc(ts->ndof, sizeof(double));
  ts->g = calloc(ts->next, sizeof(double));
  ts->b = calloc(ts->nred + 1, sizeof(double));
  ts->pg = calloc(nf * M + 1, sizeof(double));
  ts->pa = calloc(3 * nf * M + 1, sizeof(double));
  ts->pb = calloc(3 * nf * M + 1, sizeof(double));
  ts->prank = calloc(nf + 1, sizeof(int));
  ts->v_out = calloc(ts->next, sizeof(double));
  ts->g_out = calloc(ts->next, sizeof(double));
  ts->states = calloc(nf + 1, sizeof(ldpmp_facet_state));
  ts->states_dmax = calloc(3 * nf + 1, sizeof(double));
  ts->nseg = s->ld->segment_count;
  ts->seg_end = calloc(ts->nseg + 1, sizeof(double));
  if (!ts->kfull || !ts->kred || !ts->v || !ts->u || !ts->eps || !ts->sig ||
      !ts->f || !ts->g || !ts->b || !ts->pg || !ts->pa || !ts->pb ||
      !ts->prank || !ts->v_out || !ts->g_out || !ts->states ||
      !ts->states_dmax || !ts->seg_end) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %zu facets", nf);
    goto fail;
  }
  double tt = 0.0;
  for (size_t q = 0; q < ts->nseg; q++) {
    tt += s->ld->segment[q].duration;
    ts->seg_end[q] = tt;
  }
  /* the glassy stiffness: the facet law's tangent at dt = 0 on the virgin
     state (E_V, E_D: every unit instantaneous) */
  rc = ldpmp_lattice_evaluate(ts->lat, ts->u, 0.0, LDPMP_TANGENT_LAW, ts->f,
                              ts->kfull, NULL);
  if (rc) {
    goto fail;
  }
  for (size_t q = 0; q < s->scatter_count; q++) {
    ts->kred[s->scatter_reduced[q]] += s->scatter_coef[q] * ts->kfull[s->scatter_full[q]];
  }
  ldpmp_linear_kind lk = s->opt.linear == LDPMP_LINEAR_AUTO
                             ? LDPMP_LINEAR_CHOLMOD
                             : s->opt.linear;
  rc = ldpmp_linsolve_create(lk, ts->nred, s->reduced_colptr, s->reduced_rowind, &ts->ls);
  if (rc) {
    goto fail;
  }
  double c0 = cpu_seconds();
  rc = ldpmp_linsolve_factor(ts->ls, ts->kred);
  ts->acc.seconds_solve += cpu_seconds() - c0;
  ts->acc.factorizations++;
  if (rc) {
    rc = LDPMP_ERROR(rc, "structure integrator: glassy stiffness: %s",
                     ldpmp_error_message());
    goto fail;
  }
  if (ts->boundaries) {
    ldpmp_integrator_options io;
    ldpmp_integrator_options_defaults(&io);
    rc = ldpmp_facet_integrator_create(m, LDPMP_INTEGRATOR_EXPLICIT, &io,
                                       &ts->fw);
    if (rc) {
      goto fail;
    }
  }
  /* CVODE */
  sunindextype ny = (sunindextype)(nf * ts->nk);
  if (SUNContext_Create(NULL, &ts->ctx) != 0) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: SUNContext");
    goto fail;
  }
  ts->y = N_VNew_Serial(ny, ts->ctx);
  if (!ts->y) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %ld unknowns",
                     (long)ny);
    goto fail;
  }
  N_VConst(0.0, ts->y);
  ts->mem = CVodeCreate(CV_BDF, ts->ctx);
  if (ts->mem == NULL) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: CVodeCreate");
    goto fail;
  }
  CHECK_CV(CVodeInit(ts->mem, rhs_fn, 0.0, ts->y), "CVodeInit");
  CHECK_CV(CVodeSetUserData(ts->mem, ts), "CVodeSetUserData");
  {
    /* absolute tolerances: atol on the viscous strains, atol 1e-3 E_D on
       the dissipation densities (J/m^3) */
    N_Vector av = N_VClone(ts->y);
    if (av == NULL) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
      goto fail;
    }
    double *a = N_VGetArrayPointer(av);
    for (size_t k = 0; k < nf; k++) {
      for (size_t i = 0; i < 3 * M; i++) {
        a[ts->nk * k + i] = ts->opt.atol;
      }
      a[ts->nk * k + 3 * M] = ts->opt.atol * 1e-3 * ts->E_D;
    }
    int flag = CVodeSVtolerances(ts->mem, ts->opt.rtol, av);
    N_VDestroy(av);
    CHECK_CV(flag, "CVodeSVtolerances");
  }
  CHECK_CV(CVodeSetMaxNumSteps(ts->mem, ts->opt.max_steps),
           "CVodeSetMaxNumSteps");
  ts->LS = SUNLinSol_SPGMR(ts->y, ts->opt.precondition ? SUN_PREC_LEFT
                                                        : SUN_PREC_NONE,
                           ts->opt.max_krylov, ts->ctx);
  if (ts->LS == NULL) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: SPGMR");
    goto fail;
  }
  CHECK_CV(CVodeSetLinearSolver(ts->mem, ts->LS, NULL),
           "CVodeSetLinearSolver");
  if (ts->opt.precondition) {
    CHECK_CV(CVodeSetPreconditioner(ts->mem, psetup_fn, psolve_fn),
             "CVodeSetPreconditioner");
  }
  memcpy(ts->v_out, s->v, ts->next * sizeof(double));
  memcpy(ts->g_out, s->g, ts->next * sizeof(double));
  ts->t = s->time;
  ts->tcur = s->time;
  *out = ts;
  return LDPMP_SUCCESS;
fail:
  ldpmp_ts_structure_destroy(&ts);
  return rc;
}

/* index of the segment containing time t (t < its end), or nseg */
static size_t segment_of(const ldpmp_ts_structure *ts, double t) {
  for (size_t q = 0; q < ts->nseg; q++) {
    if (t < ts->seg_end[q] * (1.0 - 1e-14)) {
      return q;
    }
  }
  return ts->nseg;
}

/* do the channel rates change at the end of segment q? */
static int rate_jump(const ldpmp_ts_structure *ts, size_t q) {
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

/* Facet states of viscous state y at the current equilibrium (ts->eps,
 * ts->sig). */
static void build_states(ldpmp_ts_structure *ts, const double *y) {
  const size_t M = ts->M;
  for (size_t k = 0; k < ts->nf; k++) {
    ldpmp_facet_state *st = &ts->states[k];
    const double *e = ts->eps + 4 * k, *sk = ts->sig + 4 * k;
    const double *yk = y + ts->nk * k;
    ldpmp_facet_state_init(ts->m, st);
    double eD[3] = {e[1] - e[0], e[2], e[3]};
    st->sig_V_eff = sk[0];
    double stored = 0.5 * sk[0] * sk[0] / ts->E_V;
    for (int c = 0; c < 3; c++) {
      st->sig_D_eff[c] = sk[1 + c];
      st->eps_creep[c] = eD[c] - sk[1 + c] / ts->E_D;
      stored += 0.5 * ts->m->E_long_eff * eD[c] * eD[c];
    }
    for (size_t mu = 0; mu < M; mu++) {
      for (int c = 0; c < 3; c++) {
        double smu = ts->E_mu[mu] * (eD[c] - yk[3 * mu + (size_t)c]);
        st->sig_mu[mu][c] = smu;
        stored += 0.5 * smu * smu / ts->E_mu[mu];
      }
    }
    memcpy(st->eps_old, e, sizeof st->eps_old);
    memcpy(st->sigma, sk, sizeof st->sigma);
    st->dissipated = yk[3 * M];
    st->work = stored + st->dissipated;
    /* history maxima (Eq. 26, compaction), over the output/check times */
    double epsN_eq = e[0] + ts->m->alpha * eD[0];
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

/* With fracture or compaction on: is every facet inside the boundaries?
 * (the facet law's return at dt = 0 from the state to its own strains) */
static int check_range(ldpmp_ts_structure *ts, double t, const double *y) {
  int rc = equilibrium(ts, t, y);
  if (rc) {
    return rc;
  }
  build_states(ts, y);
  for (size_t k = 0; k < ts->nf; k++) {
    ldpmp_facet_state ns;
    double sg[4];
    const double *e = ts->eps + 4 * k;
    rc = ldpmp_facet_advance(ts->fw, ts->mesh->facet_length[k], e, e, 0.0,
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

/* CVODE's counters since the last (re-)initialisation: the integrator's
 * (reset by CVodeReInit) and the linear solver's (reset at the first
 * CVode call after it) */
static void cvode_counters(const ldpmp_ts_structure *ts, raw_counters *c) {
  long v;
  memset(c, 0, sizeof *c);
  CVodeGetNumSteps(ts->mem, &v);
  c->steps = v;
  CVodeGetNumRhsEvals(ts->mem, &v);
  c->rhs = v;
  CVodeGetNumNonlinSolvIters(ts->mem, &v);
  c->nni = v;
  CVodeGetNumErrTestFails(ts->mem, &v);
  c->etf = v;
  CVodeGetNumNonlinSolvConvFails(ts->mem, &v);
  c->ncf = v;
  CVodeGetNumLinRhsEvals(ts->mem, &v);
  c->lin_rhs = v;
  CVodeGetNumLinIters(ts->mem, &v);
  c->lin = v;
  CVodeGetNumPrecEvals(ts->mem, &v);
  c->pe = v;
  CVodeGetNumPrecSolves(ts->mem, &v);
  c->ps = v;
}

void ldpmp_ts_structure_get_stats(const ldpmp_ts_structure *ts,
                                  ldpmp_ts_structure_stats *st) {
  raw_counters c;
  cvode_counters(ts, &c);
  *st = ts->acc;
  st->steps = ts->base.steps + c.steps;
  st->rhs_evals = ts->base.rhs + c.rhs + ts->base.lin_rhs + c.lin_rhs;
  st->nonlin_iters = ts->base.nni + c.nni;
  st->err_test_fails = ts->base.etf + c.etf;
  st->conv_fails = ts->base.ncf + c.ncf;
  st->lin_iters = ts->base.lin + c.lin;
  st->prec_setups = ts->base.pe + c.pe;
  st->prec_solves = ts->base.ps + c.ps;
  st->reinits = ts->reinits;
  int q;
  sunrealtype h;
  if (CVodeGetLastOrder(ts->mem, &q) == CV_SUCCESS) {
    st->order = q;
  }
  if (CVodeGetLastStep(ts->mem, &h) == CV_SUCCESS) {
    st->last_step = h;
  }
}

/* after a CVode call: the linear solver's counters have restarted if a
 * re-init was pending */
static void fold_pending(ldpmp_ts_structure *ts) {
  if (ts->pending) {
    ts->base.lin_rhs += ts->pend.lin_rhs;
    ts->base.lin += ts->pend.lin;
    ts->base.pe += ts->pend.pe;
    ts->base.ps += ts->pend.ps;
    ts->pending = 0;
  }
}

int ldpmp_ts_structure_advance(ldpmp_ts_structure *ts, double t_out,
                               ldpmp_ts_structure_stats *delta) {
  ldpmp_solver *s = ts->s;
  int rc = LDPMP_SUCCESS;
  double c_start = cpu_seconds();
  ldpmp_ts_structure_stats before;
  ldpmp_ts_structure_get_stats(ts, &before);
  if (!(t_out > ts->t)) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "structure integrator: output time %g s is not after "
                       "%g s", t_out, ts->t);
  }
  sunrealtype tret = ts->tcur; /* CVODE's time (one-step mode: >= ts->t) */
  while (1) {
    size_t q = segment_of(ts, tret);
    if (q >= ts->nseg) {
      q = ts->nseg - 1;
    }
    double tstop = ts->seg_end[q];
    double target = fmin(t_out, tstop);
    CVodeSetStopTime(ts->mem, tstop);
    int flag = CV_SUCCESS;
    while (tret < target * (1.0 - 1e-15)) {
      flag = CVode(ts->mem, target, ts->y, &tret, CV_ONE_STEP);
      fold_pending(ts);
      if (flag < 0) {
        break;
      }
      if (ts->boundaries && tret <= target) {
        rc = check_range(ts, tret, N_VGetArrayPointer(ts->y));
        if (rc) {
          return rc;
        }
      }
    }
    if (flag < 0) {
      char extra[600] = "";
      if (ts->fail_msg[0]) {
        snprintf(extra, sizeof extra, " (%s)", ts->fail_msg);
      }
      return LDPMP_ERROR(LDPMP_ENUMERIC,
                         "structure integrator: CVode failed at t = %.6g s "
                         "towards %.6g s: %s%s", (double)tret, target,
                         CVodeGetReturnFlagName(flag), extra);
    }
    if (tret > target) {
      /* one-step mode passed the output time: CVODE's interpolant */
      N_Vector yo = N_VClone(ts->y);
      if (yo == NULL) {
        return LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
      }
      int f2 = CVodeGetDky(ts->mem, target, 0, yo);
      if (f2 < 0) {
        N_VDestroy(yo);
        return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: "
                           "CVodeGetDky at %g s: %s", target,
                           CVodeGetReturnFlagName(f2));
      }
      rc = equilibrium(ts, target, N_VGetArrayPointer(yo));
      if (rc == LDPMP_SUCCESS) {
        build_states(ts, N_VGetArrayPointer(yo));
      }
      N_VDestroy(yo);
      ts->tcur = tret;
      if (rc) {
        return rc;
      }
      break; /* target == t_out here (tstop is never passed) */
    }
    tret = target;
    ts->tcur = tret;
    if (target >= tstop * (1.0 - 1e-15) && q + 1 < ts->nseg &&
        rate_jump(ts, q)) {
      /* the loading rate jumps: restart the BDF history there; CVODE's
         counters restart, keep them in base */
      raw_counters c;
      cvode_counters(ts, &c);
      ts->base.steps += c.steps;
      ts->base.rhs += c.rhs;
      ts->base.nni += c.nni;
      ts->base.etf += c.etf;
      ts->base.ncf += c.ncf;
      ts->pend = c;
      ts->pending = 1;
      ts->reinits++;
      int f3 = CVodeReInit(ts->mem, tstop, ts->y);
      if (f3 < 0) {
        return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: "
                           "CVodeReInit: %s", CVodeGetReturnFlagName(f3));
      }
    }
    if (tret >= t_out * (1.0 - 1e-15)) {
      rc = equilibrium(ts, t_out, N_VGetArrayPointer(ts->y));
      if (rc) {
        return rc;
      }
      build_states(ts, N_VGetArrayPointer(ts->y));
      break;
    }
  }
  /* hand the state at t_out to the solver and the lattice */
  ldpmp_lattice_assemble_forces(ts->lat, ts->sig, ts->f);
  ldpmp_solver_contract_(s, ts->f, ts->g);
  double dw = 0.0;
  for (size_t e = 0; e < ts->next; e++) {
    if (s->bc->kind[e] == LDPMP_DOF_SLAVE) {
      continue;
    }
    dw += 0.5 * (ts->g_out[e] + ts->g[e]) * (ts->v[e] - ts->v_out[e]);
  }
  s->external_work += dw;
  memcpy(ts->v_out, ts->v, ts->next * sizeof(double));
  memcpy(ts->g_out, ts->g, ts->next * sizeof(double));
  memcpy(s->v, ts->v, ts->next * sizeof(double));
  memcpy(s->g, ts->g, ts->next * sizeof(double));
  memcpy(s->u, ts->u, ts->ndof * sizeof(double));
  ldpmp_lattice_set_committed(ts->lat, ts->u, ts->states);
  ts->t = t_out;
  s->time = t_out;
  ts->acc.seconds_total += cpu_seconds() - c_start;
  if (delta) {
    ldpmp_ts_structure_stats after;
    ldpmp_ts_structure_get_stats(ts, &after);
    *delta = after;
    delta->steps -= before.steps;
    delta->rhs_evals -= before.rhs_evals;
    delta->nonlin_iters -= before.nonlin_iters;
    delta->lin_iters -= before.lin_iters;
    delta->prec_setups -= before.prec_setups;
    delta->prec_solves -= before.prec_solves;
    delta->err_test_fails -= before.err_test_fails;
    delta->conv_fails -= before.conv_fails;
    delta->reinits -= before.reinits;
    delta->solves -= before.solves;
    delta->factorizations -= before.factorizations;
    delta->facet_evals -= before.facet_evals;
    delta->seconds_solve -= before.seconds_solve;
    delta->seconds_strain -= before.seconds_strain;
    delta->seconds_assembly -= before.seconds_assembly;
    delta->seconds_facet -= before.seconds_facet;
    delta->seconds_total -= before.seconds_total;
  }
  return LDPMP_SUCCESS;
}

/* ---------------------------------------------------------- checkpoint */

/* state: t, the viscous state y, the last output's extended values and
 * forces, the history maxima */
size_t ldpmp_ts_structure_state_bytes(const ldpmp_ts_structure *ts) {
  return sizeof(double) *
         (1 + ts->nf * ts->nk + 2 * ts->next + 3 * ts->nf);
}

void ldpmp_ts_structure_state_save(const ldpmp_ts_structure *ts, void *buf) {
  /* the buffer sits at any byte offset of the checkpoint: bytes, memcpy */
  unsigned char *b = buf;
  memcpy(b, &ts->t, sizeof(double));
  b += sizeof(double);
  /* y at the last output time (CVODE may be past it: its interpolant) */
  if (ts->tcur > ts->t) {
    N_Vector yo = N_VClone(ts->y);
    if (yo && CVodeGetDky(ts->mem, ts->t, 0, yo) >= 0) {
      memcpy(b, N_VGetArrayPointer(yo), ts->nf * ts->nk * sizeof(double));
    } else {
      memcpy(b, N_VGetArrayPointer(ts->y), ts->nf * ts->nk * sizeof(double));
    }
    if (yo) {
      N_VDestroy(yo);
    }
  } else {
    memcpy(b, N_VGetArrayPointer(ts->y), ts->nf * ts->nk * sizeof(double));
  }
  b += ts->nf * ts->nk * sizeof(double);
  memcpy(b, ts->v_out, ts->next * sizeof(double));
  b += ts->next * sizeof(double);
  memcpy(b, ts->g_out, ts->next * sizeof(double));
  b += ts->next * sizeof(double);
  memcpy(b, ts->states_dmax, 3 * ts->nf * sizeof(double));
}

int ldpmp_ts_structure_state_load(ldpmp_ts_structure *ts, const void *buf) {
  const unsigned char *b = buf;
  memcpy(&ts->t, b, sizeof(double));
  ts->tcur = ts->t;
  b += sizeof(double);
  memcpy(N_VGetArrayPointer(ts->y), b, ts->nf * ts->nk * sizeof(double));
  b += ts->nf * ts->nk * sizeof(double);
  memcpy(ts->v_out, b, ts->next * sizeof(double));
  b += ts->next * sizeof(double);
  memcpy(ts->g_out, b, ts->next * sizeof(double));
  b += ts->next * sizeof(double);
  memcpy(ts->states_dmax, b, 3 * ts->nf * sizeof(double));
  raw_counters c;
  cvode_counters(ts, &c);
  ts->base.steps += c.steps;
  ts->base.rhs += c.rhs;
  ts->base.nni += c.nni;
  ts->base.etf += c.etf;
  ts->base.ncf += c.ncf;
  ts->pend = c;
  ts->pending = 1;
  ts->reinits++;
  int flag = CVodeReInit(ts->mem, ts->t, ts->y);
  if (flag < 0) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: restart: %s",
                       CVodeGetReturnFlagName(flag));
  }
  return LDPMP_SUCCESS;
}
