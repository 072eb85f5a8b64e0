/* Structure-level CVODE integrator of a viscoelastic lattice: the CVODE
 * adapter of include/ldpmp/ts_structure.h (with ts_structure_nvector.c and
 * ts_structure_sunls.c, the files of the solver that include SUNDIALS; the
 * model is ts_structure_model.c). See the
 * header, src/solver/ts_structure_impl.h and docs/formulation.md,
 * "Structure-level time integration".
 *
 * Callback status: 0 ok, 1 recoverable (shift factor overflow, a failed
 * solve), -1 unrecoverable. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sundials/sundials_types.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "solver/ts_structure_backend.h"
#include "solver/ts_structure_impl.h"
#include "solver/ts_structure_sunls.h"

struct ts_structure_cvode {
  SUNContext ctx;
  void *mem;
  N_Vector y;
  N_Vector scratch; /* rates of a Jacobian evaluation, interpolated state */
  SUNLinearSolver LS;
  const ts_structure_backend_ops *bk; /* vectors and linear solvers */
  void *bkc;                          /* and its content */
};

/* the entries of a state vector (ts_structure_backend.h) */
static sunrealtype *vdata(const ldpmp_ts_structure *ts, N_Vector v) {
  return ts->cv->bk->vector_data(ts->cv->bkc, v);
}

static void vrelease(const ldpmp_ts_structure *ts, N_Vector v,
                     sunrealtype *d) {
  ts->cv->bk->vector_release(ts->cv->bkc, v, d);
}

/* rates of y into yd (scratch), with the preconditioner data if asked */
static int rates(ldpmp_ts_structure *ts, sunrealtype t, N_Vector y,
                 N_Vector yd, int want_prec) {
  sunrealtype *a = vdata(ts, y), *b = vdata(ts, yd);
  int rc = ts_structure_rates(ts, t, a, b, want_prec);
  vrelease(ts, yd, b);
  vrelease(ts, y, a);
  return rc;
}

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  ldpmp_ts_structure *ts = user;
  return rates(ts, t, y, ydot, 0);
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
  (void)fy;
  int rc = rates(ts, t, y, ts->cv->scratch, 1);
  *jcur = SUNTRUE;
  return rc;
}

/* CVODE's psetup for the direct solver: the facet-local Jacobian at (t, y)
 * unless jok, then the Newton matrix at gamma */
static int dsetup_fn(sunrealtype t, N_Vector y, N_Vector fy,
                     sunbooleantype jok, sunbooleantype *jcur,
                     sunrealtype gamma, void *user) {
  ldpmp_ts_structure *ts = user;
  (void)fy;
  *jcur = SUNFALSE;
  if (!jok || ts->ngamma == 0.0) {
    int rc = rates(ts, t, y, ts->cv->scratch, 1);
    if (rc) {
      return rc;
    }
    *jcur = SUNTRUE;
  }
  return ts_structure_newton_setup(ts, gamma);
}

static int dsolve_fn(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r,
                     N_Vector z, sunrealtype gamma, sunrealtype delta, int lr,
                     void *user) {
  ldpmp_ts_structure *ts = user;
  (void)t;
  (void)y;
  (void)fy;
  (void)delta;
  (void)lr;
  sunrealtype *rd = vdata(ts, r), *zd = vdata(ts, z);
  int rc = ts_structure_newton_solve(ts, gamma, rd, zd);
  vrelease(ts, z, zd);
  vrelease(ts, r, rd);
  return rc;
}

/* z = (I - gamma J_local)^-1 r (ts_structure_model.c) */
static int psolve_fn(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r,
                     N_Vector z, sunrealtype gamma, sunrealtype delta, int lr,
                     void *user) {
  (void)t;
  (void)y;
  (void)fy;
  (void)delta;
  (void)lr;
  ldpmp_ts_structure *ts = user;
  sunrealtype *rd = vdata(ts, r), *zd = vdata(ts, z);
  ts_structure_precond_solve(ts, gamma, rd, zd);
  vrelease(ts, z, zd);
  vrelease(ts, r, rd);
  return 0;
}

void ldpmp_ts_structure_destroy(ldpmp_ts_structure **pts) {
  if (pts == NULL || *pts == NULL) {
    return;
  }
  ldpmp_ts_structure *ts = *pts;
  if (ts->cv) {
    if (ts->cv->mem) {
      CVodeFree(&ts->cv->mem);
    }
    if (ts->cv->LS) {
      SUNLinSolFree(ts->cv->LS);
    }
    if (ts->cv->y) {
      N_VDestroy(ts->cv->y);
    }
    if (ts->cv->scratch) {
      N_VDestroy(ts->cv->scratch);
    }
    if (ts->cv->ctx) {
      SUNContext_Free(&ts->cv->ctx);
    }
    if (ts->cv->bk && ts->cv->bk->destroy) {
      ts->cv->bk->destroy(ts->cv->bkc);
    }
    free(ts->cv);
  }
  ldpmp_linsolve_destroy(&ts->ls);
  for (size_t q = 0; ts->fw && q < ts->nmat; q++) {
    ldpmp_facet_integrator_destroy(&ts->fw[q]);
  }
  free(ts->fw);
  free(ts->mat);
  free(ts->fmat);
  ldpmp_linsolve_destroy(&ts->nls);
  free(ts->psd);
  free(ts->ntan);
  free(ts->nkfull);
  free(ts->nkred);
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
  if (m->split != LDPMP_MATERIAL_SPLIT_VD) {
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
  ts->cv = calloc(1, sizeof *ts->cv);
  if (ts->cv == NULL) {
    free(ts);
    return LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
  }
  /* vectors and linear solvers: solver.backend's */
  ts->cv->bk = s->opt.backend == LDPMP_LINSOLVE_BACKEND_PETSC
                   ? ts_structure_backend_petsc()
                   : ts_structure_backend_serial();
  if (ts->cv->bk == NULL) {
    free(ts->cv);
    free(ts);
    return LDPMP_ERROR(LDPMP_EUNSUPPORTED, "structure integrator: the petsc "
                       "backend is not built in");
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
  ts->nf = ts->mesh->facet_count;
  ts->nmat = ldpmp_lattice_material_count(s->lat);
  ts->mat = calloc(ts->nmat, sizeof *ts->mat);
  ts->fw = calloc(ts->nmat, sizeof *ts->fw);
  if (!ts->mat || !ts->fw) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
    goto fail;
  }
  ts->M = 0;
  for (size_t q = 0; q < ts->nmat; q++) {
    const ldpmp_material *mq = ldpmp_lattice_material_at(s->lat, q);
    ts_structure_material *mt = &ts->mat[q];
    mt->m = mq;
    mt->M = mq->chain_count;
    mt->E_V = mq->E_V;
    mt->E_D = mq->E_D;
    mt->sigma_D0 = mq->sigma_D0;
    for (size_t mu = 0; mu < mt->M; mu++) {
      mt->E_mu[mu] = mq->chain[mu].E_mu;
      mt->inv_th[mu] = 1.0 / mq->chain[mu].theta_mu;
      mt->inv_Eth[mu] = 1.0 / (mq->chain[mu].E_mu * mq->chain[mu].theta_mu);
    }
    ts->M = mt->M > ts->M ? mt->M : ts->M;
    ts->boundaries |= mq->fracture || mq->compaction;
  }
  if (ts->nmat > 1) {
    ts->fmat = malloc((ts->nf + 1) * sizeof *ts->fmat);
    if (!ts->fmat) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
      goto fail;
    }
    for (size_t k = 0; k < ts->nf; k++) {
      ts->fmat[k] = (unsigned)ldpmp_lattice_facet_material(s->lat, k);
    }
  }
  ts->nk = 3 * ts->M + 1;
  ts->ndof = s->dof_count;
  ts->next = s->ext_count;
  ts->nred = s->reduced_count;
  ts->E_D = m->E_D;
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
  ts->psd = calloc(3 * nf + 1, sizeof(double));
  if (!ts->opt.krylov) {
    ts->ntan = calloc(16 * nf + 1, sizeof(double));
    ts->nkfull = calloc(nnz + 1, sizeof(double));
    ts->nkred = calloc(s->reduced_nnz + 1, sizeof(double));
    if (!ts->ntan || !ts->nkfull || !ts->nkred) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %zu facets", nf);
      goto fail;
    }
  }
  ts->v_out = calloc(ts->next, sizeof(double));
  ts->g_out = calloc(ts->next, sizeof(double));
  ts->states = calloc(nf + 1, sizeof(ldpmp_facet_state));
  ts->states_dmax = calloc(3 * nf + 1, sizeof(double));
  ts->nseg = s->ld->segment_count;
  ts->seg_end = calloc(ts->nseg + 1, sizeof(double));
  if (!ts->kfull || !ts->kred || !ts->v || !ts->u || !ts->eps || !ts->sig ||
      !ts->f || !ts->g || !ts->b || !ts->pg || !ts->pa || !ts->pb ||
      !ts->prank || !ts->psd || !ts->v_out || !ts->g_out || !ts->states ||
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
  rc = ldpmp_lattice_evaluate(ts->lat, ts->u, 0.0, LDPMP_LATTICE_TANGENT_LAW,
                              ts->f, ts->kfull, NULL);
  if (rc) {
    goto fail;
  }
  for (size_t q = 0; q < s->scatter_count; q++) {
    ts->kred[s->scatter_reduced[q]] += s->scatter_coef[q] * ts->kfull[s->scatter_full[q]];
  }
  ldpmp_linear_kind lk = s->opt.linear == LDPMP_LINEAR_AUTO
                             ? LDPMP_LINEAR_CHOLMOD
                             : s->opt.linear;
  if (ts->cv->bk->create &&
      (rc = ts->cv->bk->create(ts, &ts->cv->bkc)) != 0) {
    goto fail;
  }
  rc = ts->cv->bk->linsolve_create(ts->cv->bkc, ts, lk, 1, &ts->ls);
  if (rc) {
    goto fail;
  }
  if (!ts->opt.krylov) {
    /* the Newton matrix: non-symmetric with the Eyring shift (LU) */
    rc = ts->cv->bk->linsolve_create(ts->cv->bkc, ts, LDPMP_LINSOLVE_KLU, 0,
                                     &ts->nls);
    if (rc) {
      goto fail;
    }
  }
  double c0 = ts_structure_cpu_seconds();
  rc = ldpmp_linsolve_factor(ts->ls, ts->kred);
  ts->acc.seconds_solve += ts_structure_cpu_seconds() - c0;
  ts->acc.factorizations++;
  if (rc) {
    rc = LDPMP_ERROR(rc, "structure integrator: glassy stiffness: %s",
                     ldpmp_error_message());
    goto fail;
  }
  if (ts->boundaries) {
    ldpmp_facet_integrator_options io;
    ldpmp_facet_integrator_options_defaults(&io);
    for (size_t q = 0; q < ts->nmat && !rc; q++) {
      rc = ldpmp_facet_integrator_create(ts->mat[q].m,
                                         LDPMP_FACET_INTEGRATOR_EXPLICIT, &io,
                                         &ts->fw[q]);
    }
    if (rc) {
      goto fail;
    }
  }
  /* absolute tolerance: by default rtol times the loading's strain scale,
     so that a strain error of rtol times the strains the load causes is
     what the error test admits, also while a unit's viscous strain is
     still far below that scale */
  double scale = 0.0;
  rc = ts_structure_strain_scale(ts, &scale);
  if (rc) {
    goto fail;
  }
  ts->strain_scale = scale > 0.0 ? scale : 1e-4;
  if (ts->opt.atol <= 0.0) {
    ts->opt.atol = ts->opt.rtol * ts->strain_scale;
  }
  /* CVODE */
  sunindextype ny = (sunindextype)(nf * ts->nk);
  if (SUNContext_Create(NULL, &ts->cv->ctx) != 0) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: SUNContext");
    goto fail;
  }
  ts->cv->y = ts->cv->bk->vector_create(ts->cv->bkc, (size_t)ny, ts->cv->ctx);
  if (!ts->cv->y) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %ld unknowns",
                     (long)ny);
    goto fail;
  }
  ts->cv->scratch = N_VClone(ts->cv->y);
  if (!ts->cv->scratch) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: %ld unknowns",
                     (long)ny);
    goto fail;
  }
  ts->cv->mem = CVodeCreate(CV_BDF, ts->cv->ctx);
  if (ts->cv->mem == NULL) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: CVodeCreate");
    goto fail;
  }
  CHECK_CV(CVodeInit(ts->cv->mem, rhs_fn, 0.0, ts->cv->y), "CVodeInit");
  CHECK_CV(CVodeSetUserData(ts->cv->mem, ts), "CVodeSetUserData");
  {
    /* absolute tolerances: atol on the viscous strains, atol E_D times the
       strain scale on the dissipation densities (J/m^3: the energy density
       of a strain error atol at the stress scale) */
    N_Vector av = N_VClone(ts->cv->y);
    if (av == NULL) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator");
      goto fail;
    }
    double *a = vdata(ts, av);
    for (size_t k = 0; k < nf; k++) {
      for (size_t i = 0; i < 3 * M; i++) {
        a[ts->nk * k + i] = ts->opt.atol;
      }
      a[ts->nk * k + 3 * M] = ts->opt.atol * ts->E_D * ts->strain_scale;
    }
    vrelease(ts, av, a);
    int flag = CVodeSVtolerances(ts->cv->mem, ts->opt.rtol, av);
    N_VDestroy(av);
    CHECK_CV(flag, "CVodeSVtolerances");
  }
  CHECK_CV(CVodeSetMaxNumSteps(ts->cv->mem, ts->opt.max_steps),
           "CVodeSetMaxNumSteps");
  if (ts->opt.krylov) {
    ts->cv->LS = SUNLinSol_SPGMR(
        ts->cv->y, ts->opt.precondition ? SUN_PREC_LEFT : SUN_PREC_NONE,
        ts->opt.max_krylov, ts->cv->ctx);
  } else {
    ts->cv->LS = ts_structure_direct_ls(ts->cv->ctx);
  }
  if (ts->cv->LS == NULL) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator: linear solver");
    goto fail;
  }
  CHECK_CV(CVodeSetLinearSolver(ts->cv->mem, ts->cv->LS, NULL),
           "CVodeSetLinearSolver");
  if (ts->opt.krylov && ts->opt.precondition) {
    CHECK_CV(CVodeSetPreconditioner(ts->cv->mem, psetup_fn, psolve_fn),
             "CVodeSetPreconditioner");
  } else if (!ts->opt.krylov) {
    CHECK_CV(CVodeSetPreconditioner(ts->cv->mem, dsetup_fn, dsolve_fn),
             "CVodeSetPreconditioner");
  }
  /* With the Eyring shift the Jacobian follows the stresses (the rank-one
     term of d a_sigma / d sigma is steep: d ln(1/a_sigma) / d ln|sigma_D|
     = 3.5 at |sigma_D| = 4.5 sigma_D0): re-evaluate the facet-local
     Jacobian data at every rebuild of the Newton matrix instead of CVODE's
     default of every 51 steps. A rebuild costs an assembly and a
     factorisation; the re-evaluation adds one rate evaluation to it. With
     the default a Newton matrix dozens of steps old, built for stresses
     that had since redistributed, let Newton accept poorly converged
     iterates on the most stressed facets, and the run went into cascades
     of convergence failures (docs/formulation.md, "Structure-level time
     integration"). A linear chain's Jacobian is constant: no
     re-evaluation. */
  for (size_t q = 0; q < ts->nmat; q++) {
    if (isfinite(ts->mat[q].sigma_D0)) {
      CHECK_CV(CVodeSetJacEvalFrequency(ts->cv->mem, 1),
               "CVodeSetJacEvalFrequency");
      break;
    }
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

/* CVODE's counters since the last (re-)initialisation: the integrator's
 * (reset by CVodeReInit) and the linear solver's (reset at the first
 * CVode call after it) */
static void cvode_counters(const ldpmp_ts_structure *ts, raw_counters *c) {
  long v;
  memset(c, 0, sizeof *c);
  CVodeGetNumSteps(ts->cv->mem, &v);
  c->steps = v;
  CVodeGetNumRhsEvals(ts->cv->mem, &v);
  c->rhs = v;
  CVodeGetNumNonlinSolvIters(ts->cv->mem, &v);
  c->nni = v;
  CVodeGetNumErrTestFails(ts->cv->mem, &v);
  c->etf = v;
  CVodeGetNumNonlinSolvConvFails(ts->cv->mem, &v);
  c->ncf = v;
  CVodeGetNumLinRhsEvals(ts->cv->mem, &v);
  c->lin_rhs = v;
  CVodeGetNumLinIters(ts->cv->mem, &v);
  c->lin = v;
  CVodeGetNumPrecEvals(ts->cv->mem, &v);
  c->pe = v;
  CVodeGetNumPrecSolves(ts->cv->mem, &v);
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
  /* the direct solver's own (ts->acc) or the preconditioner's */
  st->prec_setups += ts->base.pe + c.pe;
  st->prec_solves += ts->base.ps + c.ps;
  st->reinits = ts->reinits;
  int q;
  sunrealtype h;
  if (CVodeGetLastOrder(ts->cv->mem, &q) == CV_SUCCESS) {
    st->order = q;
  }
  if (CVodeGetLastStep(ts->cv->mem, &h) == CV_SUCCESS) {
    st->last_step = h;
  }
  /* CVODE's estimated local error of its last step, in units of the
   * tolerance: the weighted RMS norm its error test holds <= 1 */
  st->local_error = 0.0;
  if (st->steps > 0) {
    N_Vector ele = N_VClone(ts->cv->y), ewt = N_VClone(ts->cv->y);
    if (ele && ewt &&
        CVodeGetEstLocalErrors(ts->cv->mem, ele) == CV_SUCCESS &&
        CVodeGetErrWeights(ts->cv->mem, ewt) == CV_SUCCESS) {
      st->local_error = N_VWrmsNorm(ele, ewt);
    }
    if (ele) {
      N_VDestroy(ele);
    }
    if (ewt) {
      N_VDestroy(ewt);
    }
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
  double c_start = ts_structure_cpu_seconds();
  ldpmp_ts_structure_stats before;
  ldpmp_ts_structure_get_stats(ts, &before);
  if (!(t_out > ts->t)) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "structure integrator: output time %g s is not after "
                       "%g s", t_out, ts->t);
  }
  sunrealtype tret = ts->tcur; /* CVODE's time (one-step mode: >= ts->t) */
  while (1) {
    size_t q = ts_structure_segment_of(ts, tret);
    if (q >= ts->nseg) {
      q = ts->nseg - 1;
    }
    /* stop only where the loading's rate jumps (or at the end): across a
       segment end with an unchanged rate the solution stays smooth and
       CVODE's steps need not be cut to land on it */
    while (q + 1 < ts->nseg && !ts_structure_rate_jump(ts, q)) {
      q++;
    }
    double tstop = ts->seg_end[q];
    double target = fmin(t_out, tstop);
    CVodeSetStopTime(ts->cv->mem, tstop);
    int flag = CV_SUCCESS;
    while (tret < target * (1.0 - 1e-15)) {
      flag = CVode(ts->cv->mem, target, ts->cv->y, &tret, CV_ONE_STEP);
      fold_pending(ts);
      if (flag < 0) {
        break;
      }
      if (ts->boundaries && tret <= target) {
        sunrealtype *yd = vdata(ts, ts->cv->y);
        rc = ts_structure_check_range(ts, tret, yd);
        vrelease(ts, ts->cv->y, yd);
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
      N_Vector yo = ts->cv->scratch;
      int f2 = CVodeGetDky(ts->cv->mem, target, 0, yo);
      if (f2 < 0) {
        return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: "
                           "CVodeGetDky at %g s: %s", target,
                           CVodeGetReturnFlagName(f2));
      }
      sunrealtype *yd = vdata(ts, yo);
      rc = ts_structure_equilibrium(ts, target, yd);
      if (rc == LDPMP_SUCCESS) {
        ts_structure_build_states(ts, yd);
      }
      vrelease(ts, yo, yd);
      ts->tcur = tret;
      if (rc) {
        return rc;
      }
      break; /* target == t_out here (tstop is never passed) */
    }
    tret = target;
    ts->tcur = tret;
    if (target >= tstop * (1.0 - 1e-15) && q + 1 < ts->nseg &&
        ts_structure_rate_jump(ts, q)) {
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
      int f3 = CVodeReInit(ts->cv->mem, tstop, ts->cv->y);
      if (f3 < 0) {
        return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: "
                           "CVodeReInit: %s", CVodeGetReturnFlagName(f3));
      }
    }
    if (tret >= t_out * (1.0 - 1e-15)) {
      sunrealtype *yd = vdata(ts, ts->cv->y);
      rc = ts_structure_equilibrium(ts, t_out, yd);
      if (rc == LDPMP_SUCCESS) {
        ts_structure_build_states(ts, yd);
      }
      vrelease(ts, ts->cv->y, yd);
      if (rc) {
        return rc;
      }
      break;
    }
  }
  /* hand the state at t_out to the solver and the lattice */
  if ((rc = ts_structure_forces(ts)) != 0) {
    return rc;
  }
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
  ts->acc.seconds_total += ts_structure_cpu_seconds() - c_start;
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
    delta->newton_factorizations -= before.newton_factorizations;
    delta->newton_solves -= before.newton_solves;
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
  N_Vector yo = NULL, ys = ts->cv->y;
  if (ts->tcur > ts->t) {
    yo = N_VClone(ts->cv->y);
    if (yo && CVodeGetDky(ts->cv->mem, ts->t, 0, yo) >= 0) {
      ys = yo;
    }
  }
  sunrealtype *yd = vdata(ts, ys);
  memcpy(b, yd, ts->nf * ts->nk * sizeof(double));
  vrelease(ts, ys, yd);
  if (yo) {
    N_VDestroy(yo);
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
  sunrealtype *yd = vdata(ts, ts->cv->y);
  memcpy(yd, b, ts->nf * ts->nk * sizeof(double));
  vrelease(ts, ts->cv->y, yd);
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
  int flag = CVodeReInit(ts->cv->mem, ts->t, ts->cv->y);
  if (flag < 0) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "structure integrator: restart: %s",
                       CVodeGetReturnFlagName(flag));
  }
  return LDPMP_SUCCESS;
}
