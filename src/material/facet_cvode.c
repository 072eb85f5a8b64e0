/* The CVODE facet integrator: the only file that includes SUNDIALS, bound
 * through ldpmp_facet_cvode_ops. One SUNContext + CVODE memory per
 * integrator object (= per thread), its content, re-initialised per facet
 * step with CVodeReInit; BDF, Newton, dense linear solver with the
 * analytic Jacobian of facet_law.c; then the return to the boundaries of
 * facet_return.h. Steps with nothing to integrate (dt = 0, no Maxwell
 * unit and no overstress ODE) are the explicit step. Status mapping:
 * CVODE callbacks return 0 (ok), 1 (recoverable: shift factor overflow);
 * CVODE failures become LDPMP_ENUMERIC with the flag name. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_types.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "material/facet_impl.h"
#include "material/facet_return.h"

typedef struct {
  const ldpmp_facet_integrator *w;
  const ldpmp_facet_step *step; /* the step being integrated */
  int overstress;               /* last unknown is the damage */
  double inv_tau;               /* 1 / overstress_time */
  double *grad;                 /* 3M + 1 scratch */
  sunindextype nchain;          /* 3M */
  SUNContext ctx;
  void *mem;
  N_Vector y;
  SUNMatrix A;
  SUNLinearSolver LS;
  sunindextype n;
  const ldpmp_material *m;
  double eps_D0[3];
  double rate[3];
  double *jac; /* n x n row-major scratch */
  int initialised;
} cvode_ws;

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  cvode_ws *ws = user;
  double *yv = N_VGetArrayPointer(y), *yd = N_VGetArrayPointer(ydot);
  int rc = 0;
  if (ws->nchain > 0) {
    rc = ldpmp_facet_chain_rhs(ws->w->m, t, yv, ws->eps_D0, ws->rate, yd);
  }
  if (rc == 0 && ws->overstress) {
    double phi = ldpmp_facet_overstress(ws->w, ws->step, t, yv, NULL);
    if (!isfinite(phi)) {
      return 1;
    }
    yd[ws->nchain] = phi > 0.0 ? phi * ws->inv_tau : 0.0;
  }
  return rc;
}

static int jac_fn(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
                  void *user, N_Vector t1, N_Vector t2, N_Vector t3) {
  cvode_ws *ws = user;
  const sunindextype nc = ws->nchain;
  double *yv = N_VGetArrayPointer(y);
  sunindextype i, j;
  int rc = 0;
  (void)fy;
  (void)t1;
  (void)t2;
  (void)t3;
  if (nc > 0) {
    rc = ldpmp_facet_chain_jac(ws->w->m, t, yv, ws->eps_D0, ws->rate, ws->jac);
    if (rc != 0) {
      return rc;
    }
  }
  for (i = 0; i < nc; i++) {
    for (j = 0; j < nc; j++) {
      SM_ELEMENT_D(J, i, j) = ws->jac[i * nc + j];
    }
  }
  if (ws->overstress) {
    double phi = ldpmp_facet_overstress(ws->w, ws->step, t, yv, ws->grad);
    if (!isfinite(phi)) {
      return 1;
    }
    for (i = 0; i < nc; i++) {
      SM_ELEMENT_D(J, i, nc) = 0.0; /* the chain does not see damage */
    }
    for (j = 0; j <= nc; j++) {
      SM_ELEMENT_D(J, nc, j) = phi > 0.0 ? ws->grad[j] * ws->inv_tau : 0.0;
    }
  }
  return 0;
}

static void quiet_err(int code, const char *module, const char *function,
                      char *msg, void *user) {
  (void)code;
  (void)module;
  (void)function;
  (void)user; /* errors are reported through the return flag */
  if (getenv("LDPMP_CVODE_DEBUG") != NULL) {
    fprintf(stderr, "cvode: %s\n", msg);
  }
}

static void cvode_destroy(ldpmp_facet_integrator *w) {
  cvode_ws *ws;
  if (w == NULL || w->content == NULL) {
    return;
  }
  ws = w->content;
  if (ws->mem != NULL) {
    CVodeFree(&ws->mem);
  }
  if (ws->LS != NULL) {
    SUNLinSolFree(ws->LS);
  }
  if (ws->A != NULL) {
    SUNMatDestroy(ws->A);
  }
  if (ws->y != NULL) {
    N_VDestroy(ws->y);
  }
  if (ws->ctx != NULL) {
    SUNContext_Free(&ws->ctx);
  }
  free(ws->jac);
  free(ws->grad);
  free(ws);
  w->content = NULL;
}

static int cvode_create(ldpmp_facet_integrator *w) {
  cvode_ws *ws = calloc(1, sizeof(*ws));
  const char *what = "";
  int flag;
  if (ws == NULL) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "cvode: out of memory");
  }
  w->content = ws;
  ws->m = w->m;
  ws->w = w;
  ws->overstress = w->m->fracture && w->opt.overstress_time > 0.0;
  ws->inv_tau = ws->overstress ? 1.0 / w->opt.overstress_time : 0.0;
  ws->nchain = (sunindextype)(3 * w->m->chain_count);
  ws->n = ws->nchain + (ws->overstress ? 1 : 0);
  if (ws->n == 0) {
    return LDPMP_SUCCESS; /* no Maxwell unit, no damage ODE */
  }
#if SUNDIALS_VERSION_MAJOR >= 7
  flag = SUNContext_Create(SUN_COMM_NULL, &ws->ctx);
#else
  flag = SUNContext_Create(NULL, &ws->ctx);
#endif
  if (flag != 0) {
    what = "SUNContext_Create";
    goto fail;
  }
  ws->jac = malloc(sizeof(double) * (size_t)(ws->n * ws->n));
  ws->grad = malloc(sizeof(double) * (size_t)(ws->n + 1));
  ws->y = N_VNew_Serial(ws->n, ws->ctx);
  ws->A = SUNDenseMatrix(ws->n, ws->n, ws->ctx);
  if (ws->jac == NULL || ws->grad == NULL || ws->y == NULL || ws->A == NULL) {
    what = "allocation";
    goto fail;
  }
  ws->LS = SUNLinSol_Dense(ws->y, ws->A, ws->ctx);
  ws->mem = CVodeCreate(CV_BDF, ws->ctx);
  if (ws->LS == NULL || ws->mem == NULL) {
    what = "CVodeCreate";
    goto fail;
  }
  N_VConst(0.0, ws->y);
  if (CVodeInit(ws->mem, rhs_fn, 0.0, ws->y) != CV_SUCCESS) {
    what = "CVodeInit";
    goto fail;
  }
  if (CVodeSStolerances(ws->mem, w->opt.rtol, w->opt.atol) != CV_SUCCESS) {
    what = "CVodeSStolerances";
    goto fail;
  }
  if (CVodeSetUserData(ws->mem, ws) != CV_SUCCESS ||
      CVodeSetLinearSolver(ws->mem, ws->LS, ws->A) != CV_SUCCESS ||
      CVodeSetJacFn(ws->mem, jac_fn) != CV_SUCCESS ||
      CVodeSetMaxNumSteps(ws->mem, w->opt.max_steps) != CV_SUCCESS ||
      CVodeSetErrHandlerFn(ws->mem, quiet_err, NULL) != CV_SUCCESS) {
    what = "CVode settings";
    goto fail;
  }
  return LDPMP_SUCCESS;
fail:
  cvode_destroy(w);
  return LDPMP_ERROR(LDPMP_ENOMEM, "cvode: %s failed", what);
}

/* Integrate the chain from old->sig_mu over dt into s->sig_mu (and, if
 * d_end != NULL, the damage as the overstress ODE from old->damage); sets
 * s->h_last, s->sig_D_eff and *Ehat (Eq. 15 at the end-of-step shift
 * factor). */
static int cvode_chain(ldpmp_facet_integrator *w, const ldpmp_facet_step *c,
                       const double eps_D_old[3], const double eps_D_new[3],
                       double dt, const ldpmp_facet_state *old,
                       ldpmp_facet_state *s, double *Ehat, double *d_end,
                       ldpmp_facet_stats *stats) {
  cvode_ws *ws = w->content;
  const ldpmp_material *m = w->m;
  double *y, t = 0.0, h0, sD[3], g;
  long nst = 0, nfe = 0, nje = 0, netf = 0, ncf = 0;
  sunrealtype hlast = 0.0;
  size_t mu;
  int i, flag, attempt;

  ws->step = c;
  for (i = 0; i < 3; i++) {
    ws->eps_D0[i] = eps_D_old[i];
    ws->rate[i] = (eps_D_new[i] - eps_D_old[i]) / dt;
  }
  y = N_VGetArrayPointer(ws->y);
  for (mu = 0; mu < m->chain_count; mu++) {
    for (i = 0; i < 3; i++) {
      y[3 * mu + i] = old->sig_mu[mu][i];
    }
  }
  if (ws->overstress) {
    y[ws->nchain] = old->damage;
  }
  h0 = old->h_last;
  if (!(h0 > 0.0) || h0 > dt) {
    h0 = 0.0; /* let CVODE estimate */
  }
  /* first try from the facet's last internal step; if that start fails
   * (e.g. a macro step much longer or a load jump: the error test fails
   * repeatedly at t = 0), retry once with CVODE's own initial step */
  for (attempt = 0; attempt < 2; attempt++) {
    if (attempt == 1) {
      for (mu = 0; mu < m->chain_count; mu++) {
        for (i = 0; i < 3; i++) {
          y[3 * mu + i] = old->sig_mu[mu][i];
        }
      }
      if (ws->overstress) {
        y[ws->nchain] = old->damage;
      }
      h0 = 0.0;
    }
    t = 0.0;
    flag = CVodeReInit(ws->mem, 0.0, ws->y);
    if (flag == CV_SUCCESS) {
      flag = CVodeSetInitStep(ws->mem, h0);
    }
    if (flag == CV_SUCCESS) {
      flag = CVodeSetStopTime(ws->mem, dt);
    }
    if (flag == CV_SUCCESS) {
      flag = CVode(ws->mem, dt, ws->y, &t, CV_NORMAL);
    }
    (void)CVodeGetNumSteps(ws->mem, &nst);
    (void)CVodeGetNumRhsEvals(ws->mem, &nfe);
    (void)CVodeGetNumJacEvals(ws->mem, &nje);
    (void)CVodeGetNumErrTestFails(ws->mem, &netf);
    (void)CVodeGetNumNonlinSolvConvFails(ws->mem, &ncf);
    (void)CVodeGetLastStep(ws->mem, &hlast);
    if (stats != NULL) {
      stats->steps += nst;
      stats->rhs_evals += nfe;
      stats->jac_evals += nje;
      stats->failures += netf + ncf;
    }
    if (flag >= 0 || h0 == 0.0 ||
        (flag != CV_ERR_FAILURE && flag != CV_CONV_FAILURE)) {
      break;
    }
  }
  if (flag < 0) {
    /* the name is malloc'ed by SUNDIALS: free it after formatting */
    char *name = CVodeGetReturnFlagName(flag);
    int rc = LDPMP_ERROR(LDPMP_ENUMERIC,
                         "cvode: %s at t = %g of dt = %g s after %ld steps "
                         "(deviatoric strain %g %g %g -> %g %g %g)",
                         name != NULL ? name : "unknown flag", t, dt, nst,
                         eps_D_old[0], eps_D_old[1], eps_D_old[2], eps_D_new[0],
                         eps_D_new[1], eps_D_new[2]);
    free(name);
    return rc;
  }
  for (mu = 0; mu < m->chain_count; mu++) {
    for (i = 0; i < 3; i++) {
      s->sig_mu[mu][i] = y[3 * mu + i];
    }
  }
  s->h_last = hlast;
  if (d_end != NULL) {
    *d_end = ws->overstress ? y[ws->nchain] : NAN;
  }
  for (i = 0; i < 3; i++) {
    sD[i] = m->E_long_eff * eps_D_new[i];
    for (mu = 0; mu < m->chain_count; mu++) {
      sD[i] += y[3 * mu + i];
    }
  }
  for (i = 0; i < 3; i++) {
    s->sig_D_eff[i] = sD[i];
  }
  g = ldpmp_facet_inv_shift(sqrt(sD[0] * sD[0] + sD[1] * sD[1] + sD[2] * sD[2]),
                            m->sigma_D0, NULL);
  if (!isfinite(g)) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "cvode: shift factor overflow at end of step");
  }
  *Ehat = ldpmp_facet_instantaneous_modulus(m, dt, 1.0 / g);
  return LDPMP_SUCCESS;
}

static int cvode_step(ldpmp_facet_integrator *w, double length,
                      const double eps_old[4], const double eps_new[4],
                      double dt, const ldpmp_facet_state *old,
                      ldpmp_facet_state *s, double sigma[4], double tangent[16],
                      ldpmp_facet_stats *stats) {
  const cvode_ws *ws = w->content;
  const ldpmp_material *m = w->m;
  ldpmp_facet_step c;
  double eD_old[3], eD_new[3], Ehat = 0.0, d_ode = NAN;
  int i, rc;
  if (!(dt > 0.0) || !(m->chain_count > 0 || ws->overstress)) {
    return ldpmp_facet_explicit_step(w, length, eps_old, eps_new, dt, old, s,
                                     sigma, tangent, stats);
  }
  ldpmp_model_dev_strain(w->vd, eps_old, eD_old);
  ldpmp_model_dev_strain(w->vd, eps_new, eD_new);
  memcpy(s, old, w->state_bytes);
  for (i = 0; i < 4; i++) {
    c.eps_old[i] = eps_old[i];
    c.rate[i] = (eps_new[i] - eps_old[i]) / dt;
  }
  c.length = length;
  c.old = old;
  c.K = ldpmp_model_step_modulus(m, old);
  rc = cvode_chain(w, &c, eD_old, eD_new, dt, old, s, &Ehat,
                   ws->overstress ? &d_ode : NULL, stats);
  if (rc != LDPMP_SUCCESS) {
    return rc;
  }
  return ldpmp_facet_return(w, length, eps_old, eps_new, eD_new, eD_old, old, s,
                            Ehat, d_ode, NULL, sigma, tangent, stats);
}

const ldpmp_facet_integrator_ops ldpmp_facet_cvode_ops = {
    .name = "cvode",
    .create = cvode_create,
    .destroy = cvode_destroy,
    .step = cvode_step,
};
