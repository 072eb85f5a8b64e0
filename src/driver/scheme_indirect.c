/**
 * @file scheme_indirect.c
 * @brief Time-stepping scheme "indirect": indirect displacement control.
 *        Each global step advances the controlled measure m (a relative
 *        displacement of two node sets) by the current increment, the load
 *        factor following from the bordered Newton solve
 *        (ldpmp_solver_solve_indirect). A step whose solve fails is split
 *        into halved substeps (at most max_cuts halvings); the next step's
 *        increment is cut after a step that needed cuts and grown after an
 *        easy one. Optionally the run starts under load control on the
 *        same pattern and switches to the measure once the dissipated
 *        energy exceeds a threshold, and the dissipation-based arc-length
 *        control (ldpmp_solver_solve_dissipation) may take over from the
 *        measure once energy is dissipated. docs/formulation.md, "Indirect
 *        displacement control" and "Dissipation-based arc-length
 *        control".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/driver.h"

typedef struct {
  ldpmp_solver *solver;
  ldpmp_scheme_indirect_options o;
  double *c;       /* measure weights (ext DOFs) */
  size_t next;
  double dir;      /* sign of the target */
  double seconds_per_metre;
  /* committed state (checkpointed) */
  double lambda, measure, h, h_lambda;
  int phase;       /* 0: load control, 1: measure, 2: dissipation */
  double tau;      /* next arc step's release (J) */
  double hold;     /* < 0: none; else the dissipated energy (J) when the
                      arc handed back: the measure keeps the steps until
                      tau more is dissipated */
  double dm_last;  /* |measure increment| of the last step (m) */
  double progress; /* largest measure / target so far */
  double step_dissipation, step_tau; /* of the last step (J) */
  /* step in progress */
  double dx;       /* this step's increment of lambda (phase 0) or m */
  int step_phase;
  double last_increment;
  double dissipated0; /* dissipated energy at the step's start (J) */
} indirect;

void ldpmp_scheme_indirect_options_defaults(ldpmp_scheme_indirect_options *o) {
  memset(o, 0, sizeof *o);
  o->easy_iterations = 4;
  o->growth = 1.5;
  o->max_cuts = 8;
  o->switch_dissipation = -1.0;
  o->hard_iterations = 8;
  o->dissipation_increment = 0.0;
  o->arc_dissipation = 0.0;
  o->arc_min_dissipation = 0.0;
  o->arc_max_dissipation = 0.0;
  o->arc_switch_dissipation = 0.0;
}

static double dissipated_now(const indirect *x) {
  double internal, dissipated;
  ldpmp_lattice_energies(ldpmp_solver_lattice(x->solver), &internal,
                         &dissipated);
  return dissipated;
}

static double measure_of(const indirect *x, const double *v) {
  double m = 0.0;
  for (size_t e = 0; e < x->next; e++) {
    m += x->c[e] * v[e];
  }
  return m;
}

static int ind_finished(void *content, long step, double t) {
  indirect *x = content;
  (void)t;
  if (x->o.max_steps > 0 && step >= x->o.max_steps) {
    return 1;
  }
  return x->phase >= 1 &&
         x->dir * (x->o.target - x->measure) <= 1e-12 * fabs(x->o.target);
}

static int ind_begin_step(void *content, long step, double t,
                          double *t_end) {
  indirect *x = content;
  (void)step;
  double internal, dissipated;
  ldpmp_lattice_energies(ldpmp_solver_lattice(x->solver), &internal,
                         &dissipated);
  x->dissipated0 = dissipated;
  if (x->phase == 0) {
    if (dissipated > x->o.switch_dissipation) {
      x->phase = 1;
      ldpmp_log_info("indirect control: dissipation %.3e J exceeds %.3e J "
                     "at step %ld (load factor %.6g): the measure takes over",
                     dissipated, x->o.switch_dissipation, step, x->lambda);
    }
  }
  if (x->phase == 1 && x->o.arc_dissipation > 0.0 && x->hold < 0.0 &&
      dissipated > x->o.arc_switch_dissipation) {
    x->phase = 2;
    ldpmp_log_info("indirect control: dissipation %.3e J exceeds %.3e J at "
                   "step %ld (measure %.6g m): the dissipation control takes "
                   "over (%.3e J per step)",
                   dissipated, x->o.arc_switch_dissipation, step, x->measure,
                   x->tau);
  }
  x->step_phase = x->phase;
  if (x->phase == 2) {
    double rest = x->dir * (x->o.target - x->measure);
    double dm = fmin(x->o.max_increment,
                     fmax(x->o.min_increment, x->dm_last));
    if (rest <= dm) {
      x->step_phase = 1; /* the measure lands the run on its target */
    } else {
      x->dx = x->tau;
      *t_end = t + dm * x->seconds_per_metre;
      return LDPMP_SUCCESS;
    }
  }
  if (x->step_phase == 0) {
    x->dx = x->h_lambda;
    *t_end = t + x->h_lambda / x->o.lambda_increment * x->o.increment *
                     x->seconds_per_metre;
  } else {
    double rest = x->o.target - x->measure;
    x->dx = x->dir * x->h;
    if (fabs(x->dx) >= fabs(rest) * (1.0 - 1e-9) ||
        fabs(rest) - fabs(x->dx) < 0.25 * x->o.min_increment) {
      x->dx = rest; /* land on the target, no sliver step after it */
    }
    *t_end = t + fabs(x->dx) * x->seconds_per_metre;
  }
  return LDPMP_SUCCESS;
}

static int ind_substeps(indirect *x, ldpmp_solver *solver, double t,
                        double t_end, ldpmp_solver_stats *st, int *ncuts);
static int ind_arc(indirect *x, ldpmp_solver *solver, double t,
                   double t_end, ldpmp_solver_stats *st, int *ncuts);

static int recoverable(int rc) {
  return rc == LDPMP_ECONVERGE || rc == LDPMP_ENUMERIC ||
         rc == LDPMP_ESINGULAR;
}

/* the iteration rule of the next step's size: 1/growth after cuts or a
   hard step, growth after an easy one */
static double step_factor(const indirect *x, int cuts, long iterations) {
  if (cuts > 0 || (x->o.hard_iterations > 0 &&
                   iterations > x->o.hard_iterations)) {
    return 1.0 / x->o.growth;
  }
  return iterations <= x->o.easy_iterations ? x->o.growth : 1.0;
}

/* the measure takes the step over from the committed state */
static int measure_takes_over(indirect *x, ldpmp_solver *solver,
                              double t_end, ldpmp_solver_stats *st,
                              int *cuts) {
  x->phase = x->step_phase = 1;
  double rest = x->o.target - x->measure;
  x->dx = x->dir * x->h;
  if (fabs(x->dx) >= fabs(rest)) {
    x->dx = rest;
  }
  return ind_substeps(x, solver, ldpmp_solver_time(solver), t_end, st, cuts);
}

static int ind_advance(void *content, ldpmp_solver *solver, double t,
                       double t_end, ldpmp_scheme_step_info *info) {
  indirect *x = content;
  ldpmp_solver_stats acc;
  memset(&acc, 0, sizeof acc);
  int cuts = 0, arc_cuts = 0;
  const double m_start = x->measure;
  x->step_tau = 0.0;
  int rc = x->step_phase == 2 ? ind_arc(x, solver, t, t_end, &acc, &cuts)
                              : ind_substeps(x, solver, t, t_end, &acc,
                                             &cuts);
  if (rc && x->step_phase == 0 && recoverable(rc)) {
    /* load control finds no equilibrium (a limit point): the measure takes
       over from the committed state, for the rest of this step too */
    ldpmp_log_info("indirect control: load control failed at load factor "
                   "%.6g (%s): the measure takes over",
                   x->lambda, ldpmp_error_message());
    rc = measure_takes_over(x, solver, t_end, &acc, &cuts);
  }
  if (rc && x->step_phase == 2 && recoverable(rc)) {
    /* the arc cannot release its energy: the measure takes this step */
    ldpmp_log_info("indirect control: dissipation control failed at "
                   "measure %.6g m (%s): the measure takes over",
                   x->measure, ldpmp_error_message());
    x->hold = dissipated_now(x);
    arc_cuts = cuts; /* the measure's increment is not cut for them */
    cuts = 0;
    rc = measure_takes_over(x, solver, t_end, &acc, &cuts);
  }
  if (rc && x->step_phase == 1 && x->o.arc_dissipation > 0.0 &&
      recoverable(rc) && dissipated_now(x) > 0.0) {
    /* no equilibrium at the next measure (the path turns back in it):
       the dissipation control takes the step over */
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
    ldpmp_log_info("indirect control: the measure failed at %.6g m (%s): "
                   "the dissipation control takes over",
                   x->measure, msg);
    x->phase = x->step_phase = 2;
    x->hold = -1.0;
    x->dx = x->tau;
    int rc2 = ind_arc(x, solver, ldpmp_solver_time(solver), t_end, &acc,
                      &cuts);
    if (rc2) {
      char msg2[1024];
      snprintf(msg2, sizeof msg2, "%s", ldpmp_error_message());
      return LDPMP_ERROR(rc2, "indirect control: neither the measure (%s) "
                              "nor the dissipation control finds the next "
                              "state (%s)", msg, msg2);
    }
    rc = 0;
  }
  if (rc) {
    return rc;
  }
  x->step_dissipation = dissipated_now(x) - x->dissipated0;
  x->dm_last = fabs(x->measure - m_start);
  if (x->o.target != 0.0) {
    x->progress = fmax(x->progress, x->measure / x->o.target);
  }
  if (x->hold >= 0.0 && x->step_phase == 1 &&
      dissipated_now(x) - x->hold >= x->tau) {
    x->hold = -1.0; /* tau released again: the arc may take over */
  }
  const int load = x->step_phase == 0;
  info->iterations = acc.iterations;
  info->factorizations = acc.factorizations;
  info->residual = acc.residual;
  info->lattice = acc.lattice;
  info->cuts = cuts + arc_cuts;
  if (x->step_phase == 2) {
    /* the next release: grown after an easy step, cut after a hard one */
    double f = step_factor(x, cuts, acc.iterations);
    x->last_increment = x->measure - m_start;
    x->tau = fmin(x->o.arc_max_dissipation,
                  fmax(x->o.arc_min_dissipation, x->step_tau * f));
    return LDPMP_SUCCESS;
  }
  /* the next increment */
  double *h = load ? &x->h_lambda : &x->h;
  double hmin = load ? 0.0 : x->o.min_increment;
  double hmax = load ? x->o.lambda_increment : x->o.max_increment;
  x->last_increment = x->dx;
  double f = step_factor(x, cuts, acc.iterations);
  if (!load && x->o.dissipation_increment > 0.0) {
    /* aim the next step at the prescribed dissipation (the step's own
       dissipation predicts the next one's per unit of the measure) */
    double internal, dissipated;
    ldpmp_lattice_energies(ldpmp_solver_lattice(solver), &internal,
                           &dissipated);
    double dd = dissipated - x->dissipated0;
    double fd = dd > 0.0 ? x->o.dissipation_increment / dd : x->o.growth;
    double g2 = 1.0 / (x->o.growth * x->o.growth);
    f = fmin(f, fmax(g2, fmin(x->o.growth, fd)));
  }
  *h = fmin(hmax, fmax(hmin, *h * f));
  return LDPMP_SUCCESS;
}

/* one arc step from the committed state at t: the release tau, halved
   after a failure down to arc_min_dissipation; an elastic path
   (LDPMP_ESINGULAR) is not retried */
static int ind_arc(indirect *x, ldpmp_solver *solver, double t,
                   double t_end, ldpmp_solver_stats *st, int *ncuts) {
  double tau = x->tau;
  for (int cuts = 0;; cuts++) {
    double lam = x->lambda;
    int rc = ldpmp_solver_solve_dissipation(solver, t, t_end, tau, &lam, st);
    double grow = rc == LDPMP_SUCCESS
                      ? ldpmp_lattice_trial_damage_growth(
                            ldpmp_solver_lattice(solver))
                      : 0.0;
    if (rc == LDPMP_SUCCESS && (!(lam * x->lambda > 0.0) || !(grow > 0.0))) {
      /* the release met without the path of the loading: by reversing
         the load, or with no facet's damage growing (the specimen unloads
         and facets dissipate in friction, or a closed crack cycles): a
         smaller release, else the measure */
      rc = LDPMP_ERROR(LDPMP_ECONVERGE, "dissipation control: the release "
                       "of %.3e J is met at load factor %.6g (from %.6g) "
                       "%s", tau, lam, x->lambda,
                       grow > 0.0 ? "" : "with no facet's damage growing");
    }
    if (rc == LDPMP_SUCCESS) {
      ldpmp_solver_accept(solver, t_end);
      x->lambda = lam;
      x->measure = measure_of(x, ldpmp_solver_ext_values(solver));
      x->step_tau = tau;
      *ncuts += cuts;
      return LDPMP_SUCCESS;
    }
    if (rc == LDPMP_ESINGULAR || !recoverable(rc) || cuts >= x->o.max_cuts ||
        0.5 * tau < x->o.arc_min_dissipation * 0.999) {
      *ncuts += cuts;
      return rc;
    }
    ldpmp_log_debug("indirect control: halving the release at measure "
                    "%.6g m (%s)", x->measure, ldpmp_error_message());
    tau *= 0.5;
  }
}

/* the substeps of one step from the committed state at t */
static int ind_substeps(indirect *x, ldpmp_solver *solver, double t,
                        double t_end, ldpmp_solver_stats *st, int *ncuts) {
  ldpmp_solver_stats acc = *st;
  const int load = x->step_phase == 0;
  const double x0 = load ? x->lambda : x->measure, x1 = x0 + x->dx;
  double xa = x0, ta = t, hs = x->dx;
  int cuts = 0, consecutive = 0;
  while (fabs(x1 - xa) > 1e-14 * fabs(x->dx)) {
    double xb = fabs(hs) >= fabs(x1 - xa) * (1.0 - 1e-12) ? x1 : xa + hs;
    double tb = xb == x1 ? t_end : t + (t_end - t) * (xb - x0) / x->dx;
    double lam = x->lambda;
    int rc = ldpmp_solver_solve_indirect(solver, ta, tb, load ? NULL : x->c,
                                         xb, &lam, &acc);
    if (rc == LDPMP_SUCCESS) {
      ldpmp_solver_accept(solver, tb);
      x->lambda = lam;
      x->measure = measure_of(x, ldpmp_solver_ext_values(solver));
      if (!load) {
        x->measure = xb; /* the constraint holds to rounding: keep the
                            grid exact */
      }
      xa = xb;
      ta = tb;
      if (consecutive > 0) {
        hs *= x->o.growth;
        consecutive = 0;
      }
      continue;
    }
    if (rc != LDPMP_ECONVERGE && rc != LDPMP_ENUMERIC &&
        rc != LDPMP_ESINGULAR) {
      *st = acc;
      return rc;
    }
    cuts++;
    consecutive++;
    if (consecutive > x->o.max_cuts ||
        fabs(0.5 * hs) < (load ? 1e-12 : x->o.min_increment) * 0.999) {
      char msg[1024];
      snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
      *st = acc;
      *ncuts += cuts;
      return LDPMP_ERROR(rc,
                         "indirect control, %s %.6g -> %.6g (t = %g s): no "
                         "convergence after %d cuts; last error: %s",
                         load ? "load factor" : "measure", xa, xa + hs, ta,
                         consecutive - 1, msg);
    }
    ldpmp_log_debug("indirect control: cutting the substep at %s %.6g (%s)",
                    load ? "load factor" : "measure", xa,
                    ldpmp_error_message());
    hs *= 0.5;
  }

  *st = acc;
  *ncuts += cuts;
  return LDPMP_SUCCESS;
}

#define IND_COLUMNS 6
static size_t ind_ncol(void *content) {
  (void)content;
  return IND_COLUMNS;
}
static const char *ind_name(void *content, size_t i) {
  (void)content;
  static const char *const names[IND_COLUMNS] = {
      "load_factor", "measure", "increment", "control", "step_dissipation",
      "arc_tau"};
  return i < IND_COLUMNS ? names[i] : "";
}
static void ind_values(void *content, double *v) {
  indirect *x = content;
  v[0] = x->lambda;
  v[1] = x->measure;
  v[2] = x->last_increment;
  v[3] = (double)x->step_phase;
  v[4] = x->step_dissipation;
  v[5] = x->step_tau;
}

/* checkpoint (doubles): lambda, measure, h, h_lambda, last increment,
   phase (0/1/2), tau, hold (J, < 0: none), dm_last, progress, step
   dissipation, step tau, step phase */
#define IND_STATE 13
static size_t ind_bytes(void *content) {
  (void)content;
  return IND_STATE * sizeof(double);
}
static void ind_save(void *content, void *buf) {
  indirect *x = content;
  const double a[IND_STATE] = {
      x->lambda,   x->measure,          x->h,
      x->h_lambda, x->last_increment,   (double)x->phase,
      x->tau,      x->hold,             x->dm_last,
      x->progress, x->step_dissipation, x->step_tau,
      (double)x->step_phase};
  memcpy(buf, a, sizeof a);
}
static int ind_load(void *content, const void *buf) {
  indirect *x = content;
  double a[IND_STATE];
  memcpy(a, buf, sizeof a);
  if (!(a[5] == 0.0 || a[5] == 1.0 || a[5] == 2.0) || !(a[2] > 0.0) ||
      !isfinite(a[7]) ||
      !(a[12] == 0.0 || a[12] == 1.0 || a[12] == 2.0)) {
    return LDPMP_ERROR(LDPMP_EIO, "indirect control: bad checkpoint state");
  }
  x->lambda = a[0];
  x->measure = a[1];
  x->h = a[2];
  x->h_lambda = a[3];
  x->last_increment = a[4];
  x->phase = (int)a[5];
  x->tau = a[6];
  x->hold = a[7];
  x->dm_last = a[8];
  x->progress = a[9];
  x->step_dissipation = a[10];
  x->step_tau = a[11];
  x->step_phase = (int)a[12];
  return LDPMP_SUCCESS;
}

static void ind_destroy(void *content) {
  indirect *x = content;
  if (x) {
    free(x->c);
    free(x);
  }
}

/* progress: the measure against its target (or the step limit) */
static double ind_fraction(void *content, long step, double t) {
  const indirect *x = content;
  (void)t;
  double f = x->progress;
  if (x->o.max_steps > 0) {
    f = fmax(f, (double)step / (double)x->o.max_steps);
  }
  return f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
}

static const ldpmp_scheme_ops indirect_ops = {
    .name = "indirect",
    .finished = ind_finished,
    .begin_step = ind_begin_step,
    .advance = ind_advance,
    .column_count = ind_ncol,
    .column_name = ind_name,
    .column_values = ind_values,
    .state_bytes = ind_bytes,
    .state_save = ind_save,
    .state_load = ind_load,
    .destroy = ind_destroy,
    .fraction = ind_fraction,
};

int ldpmp_scheme_indirect_create(ldpmp_solver *solver,
                                 const ldpmp_scheme_indirect_options *opt,
                                 ldpmp_scheme *out) {
  out->content = NULL;
  out->ops = NULL;
  if (!solver || !opt || !opt->weights) {
    return LDPMP_ERROR(LDPMP_EINVAL, "indirect control: NULL argument");
  }
  if (!(opt->increment > 0.0) || !(opt->rate > 0.0) ||
      !(opt->target != 0.0) || !isfinite(opt->target) ||
      !(opt->growth > 1.0) || opt->max_cuts < 0 ||
      (opt->switch_dissipation >= 0.0 && !(opt->lambda_increment > 0.0))) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "indirect control: needs increment > 0, rate > 0, "
                       "target != 0, growth > 1, max_cuts >= 0 and, with a "
                       "switch, lambda_increment > 0");
  }
  indirect *x = calloc(1, sizeof *x);
  if (!x) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "indirect control: out of memory");
  }
  x->solver = solver;
  x->o = *opt;
  ldpmp_solver_sizes(solver, NULL, &x->next);
  x->c = malloc((x->next + 1) * sizeof(double));
  if (!x->c) {
    free(x);
    return LDPMP_ERROR(LDPMP_ENOMEM, "indirect control: out of memory");
  }
  memcpy(x->c, opt->weights, x->next * sizeof(double));
  if (!(x->o.min_increment > 0.0)) {
    x->o.min_increment = opt->increment / pow(2.0, (double)opt->max_cuts);
  }
  if (!(x->o.max_increment > 0.0)) {
    x->o.max_increment = opt->increment;
  }
  if (x->o.min_increment > opt->increment ||
      x->o.max_increment < opt->increment) {
    free(x->c);
    free(x);
    return LDPMP_ERROR(LDPMP_EINVAL, "indirect control: expected "
                                     "min_increment <= increment <= "
                                     "max_increment");
  }
  x->dir = opt->target > 0.0 ? 1.0 : -1.0;
  x->seconds_per_metre = 1.0 / opt->rate;
  x->h = opt->increment;
  x->h_lambda = opt->lambda_increment;
  x->phase = opt->switch_dissipation >= 0.0 ? 0 : 1;
  x->step_phase = x->phase;
  x->measure = measure_of(x, ldpmp_solver_ext_values(solver));
  x->progress = x->measure / opt->target;
  if (x->o.arc_dissipation > 0.0) {
    if (!(x->o.arc_min_dissipation > 0.0)) {
      x->o.arc_min_dissipation =
          x->o.arc_dissipation / pow(2.0, (double)opt->max_cuts);
    }
    if (!(x->o.arc_max_dissipation > 0.0)) {
      x->o.arc_max_dissipation = x->o.arc_dissipation;
    }
    if (x->o.arc_min_dissipation > x->o.arc_dissipation ||
        x->o.arc_max_dissipation < x->o.arc_dissipation ||
        !(x->o.arc_switch_dissipation >= 0.0)) {
      free(x->c);
      free(x);
      return LDPMP_ERROR(LDPMP_EINVAL, "indirect control: expected "
                                       "arc_min_dissipation <= "
                                       "arc_dissipation <= "
                                       "arc_max_dissipation and "
                                       "arc_switch_dissipation >= 0");
    }
  }
  x->tau = x->o.arc_dissipation;
  x->hold = -1.0;
  x->dm_last = x->h;
  out->content = x;
  out->ops = &indirect_ops;
  return LDPMP_SUCCESS;
}
