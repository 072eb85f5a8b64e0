/**
 * @file scheme_adaptive.c
 * @brief Time-stepping scheme "adaptive": the global step of the paper's
 *        scheme (either facet integrator) chosen from an estimate of its
 *        local error. Step doubling (one step h against two of h/2 from
 *        the same restored state), each Maxwell unit's error per unit
 *        of its memory (log time until it relaxes), accept/reject and a
 *        PI step controller in log time; docs/formulation.md, "Adaptive
 *        global step". SI units.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/driver.h"
#include "ldpmp/shift.h"
#include "material/facet_model.h"

#define NCOL 5

typedef struct {
  ldpmp_solver *s;
  ldpmp_scheme_adaptive_options o;
  size_t ndof, nfacet;
  double *u1, *c1;  /* one-step solution: node DOFs, creep strains */
  double *f1;       /* one-step solution per facet: eps_D (3), unit stresses */
  size_t nmu;       /* most units of any material; f1's stride 3 + 3 nmu */
  void *state;      /* solver + lattice state at the step start */
  size_t solver_bytes, state_bytes;
  double *stops;    /* segment ends, increasing */
  size_t nstops;
  double t_end, min_step, atol_u, atol_c;
  int order; /* of the scheme in the global step: 2, 1 with the Eyring shift */
  /* controller (carried by checkpoints) */
  double h, e_prev;
  /* follow mode: end of the global step in progress */
  double follow_end;
  /* the global step in progress, for the output columns */
  double col[NCOL];
} adaptive;

static const char *const col_names[NCOL] = {
    "local_error", "local_error_u_m", "local_error_creep", "step_s",
    "rejected_steps"};

void ldpmp_scheme_adaptive_options_defaults(ldpmp_scheme_adaptive_options *o) {
  memset(o, 0, sizeof *o);
  o->rtol = 1e-4;
  o->max_rejections = 20;
}

static void ad_destroy(void *content) {
  adaptive *a = content;
  if (a) {
    free(a->u1);
    free(a->c1);
    free(a->f1);
    free(a->state);
    free(a->stops);
    free(a);
  }
}

static long ad_step_count(void *content) {
  (void)content;
  return -1;
}

static int ad_finished(void *content, long step, double t) {
  const adaptive *a = content;
  (void)step;
  return t >= a->t_end * (1.0 - 1e-14);
}

/* the first segment end strictly after t */
static double next_stop(const adaptive *a, double t) {
  for (size_t i = 0; i < a->nstops; i++) {
    if (a->stops[i] > t * (1.0 + 1e-14) + 1e-300) {
      return a->stops[i];
    }
  }
  return a->t_end;
}

/* end of a step of proposed size h from t towards stop: the stop itself
 * when it is within 5% more than h, half way to it when it is within 2h
 * (no sliver step before the stop) */
static double step_end(const adaptive *a, double t, double h, double stop) {
  if (a->o.max_step > 0.0) {
    h = fmin(h, a->o.max_step);
  }
  if (t + 1.05 * h >= stop) {
    return stop;
  }
  return t + 2.0 * h > stop ? t + 0.5 * (stop - t) : t + h;
}

static int ad_begin_step(void *content, long step, double t, double *t_end) {
  adaptive *a = content;
  if (ad_finished(a, step, t)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "loading history finished");
  }
  if (a->o.follow) {
    if (!(a->follow_end > t)) {
      return LDPMP_ERROR(LDPMP_EINVAL,
                         "adaptive: no step end after t = %.9g s was set "
                         "(ldpmp_scheme_adaptive_follow)", t);
    }
    *t_end = fmin(a->follow_end, next_stop(a, t));
  } else {
    *t_end = step_end(a, t, a->h, next_stop(a, t));
  }
  return LDPMP_SUCCESS;
}

static void copy_creep(const adaptive *a, double *c, double *f) {
  const ldpmp_facet_state *st =
      ldpmp_lattice_states(ldpmp_solver_lattice(a->s));
  const size_t stride = 3 + 3 * a->nmu;
  for (size_t k = 0; k < a->nfacet; k++) {
    memcpy(c + 3 * k, st[k].eps_creep, 3 * sizeof(double));
    memcpy(f + stride * k, st[k].eps_old + 1, 3 * sizeof(double));
    memcpy(f + stride * k + 3, st[k].sig_mu, 3 * a->nmu * sizeof(double));
  }
}

/* The weighted creep-strain difference of one facet (3 components) over
 * the step [t1 - h, t1]: unit mu's own part (E_mu lambda_mu de - ds_mu) /
 * E_D, de the deviatoric strain difference, ds_mu the unit stress
 * difference, lambda_mu = (1 - exp(-x))/x with x = h / tau_mu (the part
 * of ds_mu a strain difference de at the step end explains, Eq. 15), over
 * the unit's memory w_mu = min(1, h / min(t1, tau_mu)), tau_mu =
 * theta_mu a_sigma / rate (rate: the environment's, 1 without); Sigma_mu
 * of those; docs/formulation.md, "Adaptive global step" */
static void facet_creep_error(const ldpmp_material *m, double rate,
                              double sigma_D0, const ldpmp_facet_state *st,
                              const double *f1, double h, double t1,
                              double e[3]) {
  double de[3], g = rate;
  e[0] = e[1] = e[2] = 0.0;
  if (m->chain_count == 0) {
    return;
  }
  for (int c = 0; c < 3; c++) {
    de[c] = st->eps_old[1 + c] - f1[c];
  }
  if (isfinite(sigma_D0)) {
    const double x = ldpmp_model_norm3(st->sig_D_eff) / sigma_D0;
    const double gs = ldpmp_model_inv_shift(x);
    g *= isfinite(gs) ? gs : 1.0;
  }
  for (size_t mu = 0; mu < m->chain_count; mu++) {
    const double tau = m->chain[mu].theta_mu / g, x = h / tau;
    const double lam = x > 1e-6 ? -expm1(-x) / x : 1.0 - 0.5 * x;
    const double w = fmin(1.0, h / fmin(t1, tau));
    const double Em = m->chain[mu].E_mu * lam;
    for (int c = 0; c < 3; c++) {
      const double ds = st->sig_mu[mu][c] - f1[3 + 3 * mu + (size_t)c];
      e[c] += (Em * de[c] - ds) / (m->E_D * w);
    }
  }
}

/* E: the difference of the committed (two half steps) and the one-step
 * solution, the larger of E_u (root-mean-square over the node
 * translations, against their root-mean-square: this step's own error of
 * the displacement, an image of the state's errors) and E_c (root-mean-
 * square over every facet's weighted creep-strain differences,
 * facet_creep_error, against the root-mean-square facet strain, of which
 * the creep strains are a part: the errors that persist; E_u per unit of
 * log time once a facet is damaged or compacted), over (2^p - 1)
 * (the share of the half steps' own error in the difference, p the
 * scheme's order); docs/formulation.md, "Adaptive global step" */
static double error_norm(adaptive *a, double t0, double t1) {
  const double h = t1 - t0;
  ldpmp_lattice *lat = ldpmp_solver_lattice(a->s);
  const double *u = ldpmp_solver_displacement(a->s);
  const ldpmp_facet_state *st = ldpmp_lattice_states(lat);
  const ldpmp_environment *env = ldpmp_solver_environment(a->s);
  const size_t nmat = ldpmp_lattice_material_count(lat);
  const size_t stride = 3 + 3 * a->nmu;
  double rate = 1.0, sD0_env = NAN;
  if (env != NULL && ldpmp_environment_step(env, t0, t1, &rate, &sD0_env)) {
    rate = 1.0; /* the solve itself has just used it: not reached */
  }
  double eu = 0.0, ec = 0.0, su = 0.0, yu = 0.0, sc = 0.0, ye = 0.0;
  size_t nu = 0;
  int irreversible = 0; /* a facet damaged or compacted */
  for (size_t i = 0; i < a->ndof; i++) {
    if (i % 6 < 3) { /* translations; rotations: see the header */
      const double d = u[i] - a->u1[i];
      eu = fmax(eu, fabs(d));
      su += d * d;
      yu += u[i] * u[i];
      nu++;
    }
  }
  for (size_t k = 0; k < a->nfacet; k++) {
    const size_t mi = nmat > 1 ? ldpmp_lattice_facet_material(lat, k) : 0;
    const ldpmp_material *m = ldpmp_lattice_material_at(lat, mi);
    /* with several materials each keeps its own sigma_D0
     * (ldpmp_lattice_set_environment) */
    const double sD0 = (env != NULL && nmat == 1) ? sD0_env : m->sigma_D0;
    double e[3];
    facet_creep_error(m, rate, sD0, st + k, a->f1 + stride * k, h, t1, e);
    for (int c = 0; c < 3; c++) {
      ec = fmax(ec, fabs(st[k].eps_creep[c] - a->c1[3 * k + (size_t)c]));
      sc += e[c] * e[c];
    }
    for (int c = 0; c < 4; c++) {
      ye += st[k].eps_old[c] * st[k].eps_old[c];
    }
    irreversible |= st[k].damage > 0.0 || st[k].compacted;
  }
  const double n_u = (double)(nu > 0 ? nu : 1);
  const double n_f = (double)(a->nfacet > 0 ? a->nfacet : 1);
  const double p = (double)((1 << a->order) - 1);
  /* the displacement's difference persists through irreversible facet
   * states (damage, compaction), not only through the units: then it is
   * measured per unit of log time, like a unit that has not relaxed */
  const double wu = irreversible ? fmin(1.0, h / t1) : 1.0;
  const double Eu =
      sqrt(su / n_u) / (a->atol_u + a->o.rtol * sqrt(yu / n_u)) / (p * wu);
  const double Ec = sqrt(sc / (3.0 * n_f)) /
                    (a->atol_c + a->o.rtol * sqrt(ye / (4.0 * n_f))) / p;
  const double E = fmax(Eu, Ec);
  if (E <= 1.0) { /* the columns report accepted steps */
    a->col[0] = fmax(a->col[0], E);
    a->col[1] = fmax(a->col[1], eu);
    a->col[2] = fmax(a->col[2], ec);
  }
  ldpmp_log_debug("adaptive: t = %.6g s, h/t = %.3g: E_u %.3g, E_c %.3g", t1,
                  h / t1, Eu, Ec);
  return E;
}

static void add_stats(ldpmp_scheme_step_info *inf, const ldpmp_solver_stats *x) {
  inf->iterations += x->iterations;
  inf->factorizations += x->factorizations;
  inf->residual = x->residual;
  ldpmp_lattice_stats *l = &inf->lattice;
  const ldpmp_lattice_stats *m = &x->lattice;
  l->facet.advances += m->facet.advances;
  l->facet.steps += m->facet.steps;
  l->facet.rhs_evals += m->facet.rhs_evals;
  l->facet.jac_evals += m->facet.jac_evals;
  l->facet.failures += m->facet.failures;
  l->facet.damage_solves += m->facet.damage_solves;
  l->facet_seconds += m->facet_seconds;
  l->assembly_seconds += m->assembly_seconds;
}

/* one solve t0 -> t1 from the committed state, committed on success */
static int solve_accept(adaptive *a, double t0, double t1,
                        ldpmp_scheme_step_info *inf) {
  ldpmp_solver_stats st;
  memset(&st, 0, sizeof st);
  int rc = ldpmp_solver_solve(a->s, t0, t1, &st);
  add_stats(inf, &st);
  if (rc == LDPMP_SUCCESS) {
    ldpmp_solver_accept(a->s, t1);
  }
  return rc;
}

static void save(adaptive *a) {
  ldpmp_solver_state_save(a->s, a->state);
  ldpmp_lattice_state_save(ldpmp_solver_lattice(a->s),
                           (char *)a->state + a->solver_bytes);
}

static void load(adaptive *a) {
  ldpmp_solver_state_load(a->s, a->state);
  ldpmp_lattice_state_load(ldpmp_solver_lattice(a->s),
                           (const char *)a->state + a->solver_bytes);
}

static int recoverable(int rc) {
  return rc == LDPMP_ECONVERGE || rc == LDPMP_ENUMERIC ||
         rc == LDPMP_ESINGULAR;
}

/* one attempt of the step [t, t1]: the one-step solution, then (from the
 * restored start) the two half steps; the half steps stay committed */
static int attempt(adaptive *a, double t, double t1, ldpmp_scheme_step_info *inf) {
  save(a);
  /* every solve starts from a restored state, so that an attempt does not
   * depend on how its start was reached (a restart from a checkpoint, a
   * rejection before it): bit-for-bit reproducible */
  load(a);
  int rc = solve_accept(a, t, t1, inf);
  if (rc == LDPMP_SUCCESS) {
    memcpy(a->u1, ldpmp_solver_displacement(a->s), a->ndof * sizeof(double));
    copy_creep(a, a->c1, a->f1);
    load(a);
    const double tm = t + 0.5 * (t1 - t);
    rc = solve_accept(a, t, tm, inf);
    if (rc == LDPMP_SUCCESS) {
      rc = solve_accept(a, tm, t1, inf);
    }
  }
  return rc;
}

/* the global step [T0, T1]: accepted steps until T1 (one, unless a
 * rejection shortened the first, or in follow mode) */
static int ad_advance(void *content, ldpmp_solver *solver, double T0,
                      double T1, ldpmp_scheme_step_info *inf) {
  adaptive *a = content;
  (void)solver;
  double t = T0, E = 0.0;
  int rej = 0;
  memset(a->col, 0, sizeof a->col);
  while (t < T1) {
    const double t1 = step_end(a, t, a->h, T1);
    const double h = t1 - t;
    if ((h < a->min_step || h < 1e-12 * t) && t1 < T1) {
      return LDPMP_ERROR(LDPMP_ECONVERGE,
                         "adaptive: step %.3g s below the smallest step "
                         "%.3g s at t = %.9g s (last error estimate %.3g of "
                         "the tolerance)", h, a->min_step, t, E);
    }
    int rc = attempt(a, t, t1, inf);
    if (rc != LDPMP_SUCCESS && !recoverable(rc)) {
      load(a);
      return rc;
    }
    E = rc == LDPMP_SUCCESS ? error_norm(a, t, t1) : INFINITY;
    if (E <= 1.0) {
      /* accept: PI controller (Gustafsson) in log time. E is of order p
       * in rho = h / t1 (the step in units of log time), so rho is what
       * the controller scales: the next step spans rho_new = rho fac of
       * its end time (at most 0.9: a tenfold time per step). A step
       * shortened to hit a stop keeps the unshortened proposal, carried
       * to the new start in log time (h t1 / t). */
      const double En = fmax(E, 1e-10), k = (double)a->order;
      double fac = 0.9 * pow(En, -0.3 / k) * pow(a->e_prev / En, 0.4 / k);
      fac = fmin(4.0, fmax(0.2, fac));
      if (h >= 0.999 * a->h || fac < 1.0) {
        const double rho = fmin(0.9, fmin(1.0, h / t1) * fac);
        a->h = rho * t1 / (1.0 - rho);
      } else if (t > 0.0) {
        a->h *= t1 / t;
      }
      a->e_prev = En;
      a->col[3] = h;
      t = t1;
      rej = 0;
      continue;
    }
    /* reject: back to the state at t, a smaller step */
    load(a);
    a->col[4] += 1.0;
    inf->cuts++;
    if (++rej > a->o.max_rejections) {
      return LDPMP_ERROR(LDPMP_ECONVERGE,
                         "adaptive: %d rejected steps in a row at t = %.9g s "
                         "(last step %.3g s, error %.3g of the tolerance%s)",
                         rej - 1, t, h, E,
                         isfinite(E) ? "" : ": Newton failed");
    }
    ldpmp_log_debug("adaptive: reject h = %.3g s at t = %.9g s (E = %.3g)",
                    h, t, E);
    a->h = h * (isfinite(E) ? fmax(0.2, pow(0.9 / E, 1.0 / a->order))
                            : 0.25);
  }
  return LDPMP_SUCCESS;
}

static size_t ad_column_count(void *content) {
  (void)content;
  return NCOL;
}

static const char *ad_column_name(void *content, size_t i) {
  (void)content;
  return i < NCOL ? col_names[i] : "";
}

static void ad_column_values(void *content, double *values) {
  memcpy(values, ((adaptive *)content)->col, NCOL * sizeof(double));
}

static size_t ad_state_bytes(void *content) {
  (void)content;
  return 2 * sizeof(double);
}

static void ad_state_save(void *content, void *buf) {
  const adaptive *a = content;
  const double v[2] = {a->h, a->e_prev};
  memcpy(buf, v, sizeof v);
}

static int ad_state_load(void *content, const void *buf) {
  adaptive *a = content;
  double v[2];
  memcpy(v, buf, sizeof v);
  if (!(v[0] > 0.0) || !isfinite(v[0]) || !(v[1] > 0.0)) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "adaptive: bad scheme state in the checkpoint");
  }
  a->h = v[0];
  a->e_prev = v[1];
  return LDPMP_SUCCESS;
}

static const ldpmp_scheme_ops adaptive_ops = {
    .name = "adaptive",
    .step_count = ad_step_count,
    .finished = ad_finished,
    .begin_step = ad_begin_step,
    .advance = ad_advance,
    .column_count = ad_column_count,
    .column_name = ad_column_name,
    .column_values = ad_column_values,
    .state_bytes = ad_state_bytes,
    .state_save = ad_state_save,
    .state_load = ad_state_load,
    .destroy = ad_destroy,
};

int ldpmp_scheme_adaptive_follow(ldpmp_scheme *scheme, double t_end) {
  if (!scheme || scheme->ops != &adaptive_ops) {
    return LDPMP_ERROR(LDPMP_EINVAL, "not an adaptive scheme");
  }
  ((adaptive *)scheme->content)->follow_end = t_end;
  return LDPMP_SUCCESS;
}

int ldpmp_scheme_adaptive_create(ldpmp_solver *solver,
                                 const ldpmp_scheme_adaptive_options *o,
                                 ldpmp_scheme *out) {
  out->content = NULL;
  out->ops = NULL;
  if (!(o->rtol > 0.0 && o->rtol < 1.0) || !(o->atol >= 0.0) ||
      !isfinite(o->atol) || o->max_rejections < 1 ||
      !isfinite(o->initial_step) || !isfinite(o->min_step) ||
      !isfinite(o->max_step)) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "adaptive: rtol %g must be in (0, 1), atol %g >= 0, "
                       "max_rejections %d >= 1, step bounds finite",
                       o->rtol, o->atol, o->max_rejections);
  }
  adaptive *a = calloc(1, sizeof *a);
  if (!a) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "adaptive: out of memory");
  }
  const ldpmp_loading *ld = ldpmp_solver_loading(solver);
  const ldpmp_lattice *lat = ldpmp_solver_lattice(solver);
  const ldpmp_mesh *M = ldpmp_lattice_mesh(lat);
  a->s = solver;
  a->o = *o;
  /* the two solutions of a step are compared: every DOF converged (the
   * default shift leaves 1e-4 of a step's increment in the rotations) */
  ldpmp_solver_set_scaled_shift(solver, 1);
  /* the exponential algorithm is second order in the global step; with
   * the shift factor frozen over the step, first order */
  a->order = 2;
  for (size_t m = 0; m < ldpmp_lattice_material_count(lat); m++) {
    if (isfinite(ldpmp_lattice_material_at(lat, m)->sigma_D0)) {
      a->order = 1; /* any material with the shift */
    }
  }
  ldpmp_solver_sizes(solver, &a->ndof, NULL);
  a->nfacet = M->facet_count;
  for (size_t m = 0; m < ldpmp_lattice_material_count(lat); m++) {
    const size_t n = ldpmp_lattice_material_at(lat, m)->chain_count;
    a->nmu = n > a->nmu ? n : a->nmu;
  }
  const double L = fmax(M->specimen.size[0],
                        fmax(M->specimen.size[1], M->specimen.size[2]));
  a->atol_c = o->atol > 0.0 ? o->atol : 1e-4 * o->rtol;
  a->atol_u = a->atol_c * L;
  a->solver_bytes = ldpmp_solver_state_bytes(solver);
  a->state_bytes = a->solver_bytes + ldpmp_lattice_state_bytes(lat);
  a->u1 = malloc((a->ndof + 1) * sizeof(double));
  a->c1 = malloc((3 * a->nfacet + 1) * sizeof(double));
  a->f1 = malloc(((3 + 3 * a->nmu) * a->nfacet + 1) * sizeof(double));
  a->state = malloc(a->state_bytes + 1);
  a->stops = malloc((ld->segment_count + 1) * sizeof(double));
  if (!a->u1 || !a->c1 || !a->f1 || !a->state || !a->stops) {
    ad_destroy(a);
    return LDPMP_ERROR(LDPMP_ENOMEM, "adaptive: out of memory");
  }
  double T = 0.0;
  for (size_t i = 0; i < ld->segment_count; i++) {
    T += ld->segment[i].duration;
    a->stops[a->nstops++] = T;
  }
  a->t_end = T;
  /* first step: the prescribed grid's first step */
  a->h = o->initial_step > 0.0 ? o->initial_step : ldpmp_loading_time(ld, 1);
  /* a creep history from 0 to 1e9 s starts with steps of milliseconds at
   * tight tolerances (the solution grows from 0): the floor is far below */
  a->min_step = o->min_step > 0.0 ? o->min_step : 1e-18 * a->t_end;
  a->e_prev = 1.0;
  out->content = a;
  out->ops = &adaptive_ops;
  return LDPMP_SUCCESS;
}
