/* Dissipation-based arc-length control (src/solver/control_dissipation.c,
 * the arc phase of src/driver/scheme_indirect.c) on the 1-D bar of
 * tests/bar_util.h whose closed form snaps back (docs/formulation.md,
 * "Indirect displacement control" and "Dissipation-based arc-length
 * control"):
 *  1. the constraint's derivatives (dG/dv on the unknowns, dG/dlambda)
 *     against central differences of G at a softening state;
 *  2. on an elastic state the constraint cannot be met: LDPMP_ESINGULAR;
 *  3. a run that starts on the weak opening and switches to the arc once
 *     energy is dissipated: every state on the closed form, the branch on
 *     which the end displacement U decreases traced under the arc, each arc
 *     step dissipating its prescribed energy (facet law), the energy
 *     balance, the total dissipation against the closed form;
 *  4. against it, the end displacement U as the measure (no arc): no
 *     state on the snap-back branch, the energy released in one jump;
 *  5. a run stopped inside the arc phase and restarted from its checkpoint
 *     ends on the same bits;
 *  6. bad options are refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bar_util.h"
#include "internal.h"
#include "tap.h"

static const bar_spec spec = {.tets = 3, .l = 0.5e-3, .A = 1e-6,
                              .A_w = 0.8e-6, .weak = 4, .E = 3e9,
                              .f_t = 20e6, .G_ft = 100.0};

/* dissipated energy of the bar at force F on the softening branch (secant
   unloading, formulation.md): A_w [G_ft (1 - s/f_t) - s w / 2] */
static double bar_dissipated(const bar_spec *b, double F) {
  double s = F / b->A_w, w = bar_soft_w(b, F);
  return b->A_w * (b->G_ft * (1.0 - s / b->f_t) - 0.5 * s * w);
}

typedef struct {
  const bar_rig *r;
  long rows, arc_rows, arc_rows_u_down;
  double err, wbal, wmax, U_turn, U_prev, lambda, F_end, dis_err, tau_sum;
  double D_end, jump;
  int columns_ok, saw_arc;
} obs;

static int on_row(void *user, ldpmp_driver *d, const ldpmp_driver_row *row) {
  obs *o = user;
  const bar_spec *b = &o->r->sp;
  (void)d;
  o->rows++;
  if (row->extra_count != 6 || strcmp(row->extra_name[4], "step_dissipation") ||
      strcmp(row->extra_name[5], "arc_tau")) {
    o->columns_ok = 0;
    return 0;
  }
  double F = bar_force(o->r), U = bar_end(o->r), m = bar_opening(o->r);
  double Uc = m <= b->l * b->f_t / b->E * (1.0 + 1e-12)
                  ? bar_compliance(b) * F
                  : bar_soft_U(b, F);
  o->err = fmax(o->err, fabs(U - Uc) / (bar_compliance(b) * b->f_t * b->A_w));
  if (row->extra_value[3] == 2.0) {
    o->saw_arc = 1;
    o->arc_rows++;
    if (U < o->U_prev) {
      o->arc_rows_u_down++;
    }
    double tau = row->extra_value[5];
    o->tau_sum += tau;
    o->dis_err = fmax(o->dis_err, fabs(row->extra_value[4] - tau) / tau);
  }
  o->U_prev = U;
  o->jump = fmax(o->jump, row->extra_value[4]);
  o->wmax = fmax(o->wmax, fabs(row->info->external_work));
  o->wbal = fmax(o->wbal, fabs(row->info->external_work -
                               row->info->internal_work));
  if (m > b->l * b->f_t / b->E) {
    o->U_turn = fmin(o->U_turn, U);
  }
  o->lambda = row->extra_value[0];
  o->F_end = F;
  o->D_end = row->info->dissipated;
  return 0;
}

/* measure: 0 the weak opening, 1 the end displacement */
static int run(int measure, double switch_at, long stop_after,
               const char *restart_from, const char *ckpt, obs *o,
               double *v_out, double *g_out) {
  bar_rig r;
  if (bar_rig_create(&spec, 1.0, 10, 1e-9, &r)) {
    return 1;
  }
  size_t ne;
  ldpmp_solver_sizes(r.S, NULL, &ne);
  double *c = malloc(ne * sizeof(double));
  size_t na = measure ? 0 : (size_t)spec.weak,
         nb = measure ? 3 * (size_t)spec.tets : na + 1;
  int rc = ldpmp_solver_measure_weights(r.S, &na, 1, &nb, 1, 0, c);
  ldpmp_scheme_indirect_options io;
  ldpmp_scheme_indirect_options_defaults(&io);
  io.weights = c;
  io.increment = 2.5e-7;
  io.max_increment = 5e-7;
  io.target = measure ? 4e-5 : 2e-5;
  io.rate = 1e-5;
  io.arc_dissipation = 1e-6;     /* J: 1/80 of G_ft A_w */
  io.arc_max_dissipation = 2e-6;
  io.arc_switch_dissipation = switch_at;
  ldpmp_driver_options dopt;
  ldpmp_driver_options_defaults(&dopt);
  dopt.solver = r.S;
  dopt.checkpoint_path = ckpt;
  dopt.checkpoint_every = 0;
  ldpmp_driver *d = NULL;
  if (!rc) {
    rc = ldpmp_scheme_indirect_create(r.S, &io, &dopt.scheme);
  }
  if (!rc) {
    rc = ldpmp_driver_create(&dopt, &d);
  }
  memset(o, 0, sizeof *o);
  o->r = &r;
  o->columns_ok = 1;
  o->U_turn = INFINITY;
  ldpmp_driver_callbacks cb = {.user = o, .row = on_row};
  if (!rc) {
    ldpmp_driver_set_callbacks(d, &cb);
  }
  if (!rc && restart_from) {
    rc = ldpmp_driver_restart(d, restart_from);
  }
  if (!rc) {
    rc = ldpmp_driver_run(d, stop_after);
  }
  if (rc) {
    printf("# run: %s\n", ldpmp_error_message());
  }
  if (v_out) {
    memcpy(v_out, ldpmp_solver_ext_values(r.S), ne * sizeof(double));
    memcpy(g_out, ldpmp_solver_ext_forces(r.S), ne * sizeof(double));
  }
  if (o->wmax > 0) {
    o->wbal /= o->wmax;
  }
  ldpmp_driver_destroy(&d);
  bar_rig_destroy(&r);
  free(c);
  return rc;
}

/* G at (v_trial, lambda) after a fresh evaluation */
static double g_at(bar_rig *r, ldpmp_bordered_constraint *con, const double *P,
                   const double *Fref, double lam) {
  ldpmp_solver *s = r->S;
  ldpmp_lattice_stats ls;
  memset(&ls, 0, sizeof ls);
  for (size_t e = 0; e < s->ext_count; e++) {
    if (s->bc->kind[e] == LDPMP_BC_DOF_PRESCRIBED) {
      s->v_trial[e] = lam * P[e];
    }
  }
  if (ldpmp_solver_bordered_evaluate_(s, 1e-3, &ls)) {
    printf("# evaluate: %s\n", ldpmp_error_message());
    return NAN;
  }
  return con->value(con->content, s, P, Fref, lam);
}

/* 1 and 2 */
static void derivative_tests(void) {
  bar_rig r;
  if (bar_rig_create(&spec, 1.0, 10, 1e-9, &r)) {
    tap_ok(0, "rig");
    return;
  }
  ldpmp_solver *s = r.S;
  size_t ne = s->ext_count;
  double *c = malloc(ne * sizeof(double));
  size_t na = (size_t)spec.weak, nb = na + 1;
  ldpmp_solver_measure_weights(s, &na, 1, &nb, 1, 0, c);
  ldpmp_solver_stats st;
  memset(&st, 0, sizeof st);
  /* elastic: the weak opening at half its peak value */
  double lam = 0.0, m_peak = spec.l * spec.f_t / spec.E;
  int rc = ldpmp_solver_solve_indirect(s, 0.0, 1e-3, c, 0.5 * m_peak, &lam,
                                       &st);
  if (!rc) {
    ldpmp_solver_accept(s, 1e-3);
  }
  double lam_e = lam;
  int r2 = ldpmp_solver_solve_dissipation(s, 1e-3, 2e-3, 1e-7, &lam, &st);
  tap_ok(rc == 0 && r2 == LDPMP_ESINGULAR && lam == lam_e,
         "elastic state: the arc step is refused as singular (%s)",
         ldpmp_error_message());
  /* softening: the weak opening at 3 times its peak value */
  lam = lam_e;
  rc = ldpmp_solver_solve_indirect(s, 1e-3, 2e-3, c, 3.0 * m_peak, &lam, &st);
  if (!rc) {
    ldpmp_solver_accept(s, 2e-3);
  }
  ldpmp_solver_dissipation_ x;
  ldpmp_bordered_constraint con;
  double *P = malloc((4 * ne + s->dof_count) * sizeof(double));
  double *Fref = P + ne, *w = Fref + ne, *d = w + ne, *v0 = d + ne;
  double lam0 = lam;
  rc |= ldpmp_solver_dissipation_init_(s, 1e-7, &x, &con);
  ldpmp_solver_pattern_(s, P, Fref);
  rc |= con.begin(con.content, s, P, Fref, lam0);
  /* a trial state further on the softening branch: the weak segment
     opens, the rest unloads (lambda a little smaller) */
  memcpy(s->v_trial, s->v, ne * sizeof(double));
  for (size_t a = (size_t)spec.weak + 1; a <= 3 * (size_t)spec.tets; a++) {
    s->v_trial[6 * a] += 0.2 * m_peak;
  }
  double lt = 0.99 * lam0;
  memcpy(v0, s->v_trial, ne * sizeof(double));
  double G0 = g_at(&r, &con, P, Fref, lt), wl = 0.0;
  con.gradient(con.content, s, P, Fref, lt, w, &wl);
  /* a direction on the unknowns (ux of the free nodes) and lambda */
  double dl = 0.3 * lam0;
  double dot = wl * dl;
  for (size_t e = 0; e < ne; e++) {
    d[e] = 0.0;
  }
  for (size_t a = 1; a < 3 * (size_t)spec.tets; a++) {
    d[6 * a] = m_peak * (0.3 + 0.1 * (double)(a % 3)) * (a > (size_t)spec.weak ? 1.0 : 0.5);
    dot += w[6 * a] * d[6 * a];
  }
  /* central differences over two step sizes (the difference that remains
     is the facet law's own tangent against its stress, ~1e-9) */
  double errs[2];
  for (int k = 0; k < 2; k++) {
    double h = (k ? 5e-4 : 1e-3);
    for (size_t e = 0; e < ne; e++) {
      s->v_trial[e] = v0[e] + h * d[e];
    }
    double Gp = g_at(&r, &con, P, Fref, lt + h * dl);
    for (size_t e = 0; e < ne; e++) {
      s->v_trial[e] = v0[e] - h * d[e];
    }
    double Gm = g_at(&r, &con, P, Fref, lt - h * dl);
    errs[k] = fabs((Gp - Gm) / (2.0 * h) - dot) / fabs(dot);
  }
  tap_ok(rc == 0 && isfinite(G0) && errs[1] < 1e-6,
         "dG/dv . d + dG/dlambda dl = %.9e J against central differences: "
         "relative error %.1e (h) and %.1e (h/2)", dot, errs[0], errs[1]);
  /* the lambda part alone (the prescribed DOFs move with lambda) */
  memcpy(s->v_trial, v0, ne * sizeof(double));
  double h = 1e-4 * lam0;
  double Gp = g_at(&r, &con, P, Fref, lt + h);
  memcpy(s->v_trial, v0, ne * sizeof(double));
  double Gm = g_at(&r, &con, P, Fref, lt - h);
  memcpy(s->v_trial, v0, ne * sizeof(double));
  g_at(&r, &con, P, Fref, lt);
  con.gradient(con.content, s, P, Fref, lt, w, &wl);
  double el = fabs((Gp - Gm) / (2.0 * h) - wl) / fabs(wl);
  tap_ok(el < 1e-6, "dG/dlambda = %.9e J against central differences: "
         "relative error %.1e", wl, el);
  ldpmp_solver_dissipation_free_(&x);
  free(P);
  free(c);
  bar_rig_destroy(&r);
}

int main(void) {
  tap_plan(15);
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  const bar_spec *b = &spec;
  const double U_peak = bar_compliance(b) * b->f_t * b->A_w;
  const double F_star = b->G_ft / b->f_t / bar_compliance(b);
  const double U_min = bar_soft_U(b, F_star);

  derivative_tests();

  /* 3 */
  obs o;
  size_t ne = 6 * (3 * (size_t)spec.tets + 1);
  double *v1 = malloc(4 * ne * sizeof(double)), *g1 = v1 + ne, *v2 = g1 + ne,
         *g2 = v2 + ne;
  int rc = run(0, 0.0, -1, NULL, NULL, &o, v1, g1);
  tap_ok(rc == 0 && o.columns_ok && o.arc_rows > 20,
         "opening, then the arc once energy is dissipated: %ld rows, %ld "
         "under the arc", o.rows, o.arc_rows);
  tap_ok(o.err < 1e-7, "every state on the closed form: %.2e U_peak", o.err);
  tap_ok(o.arc_rows_u_down > 10 &&
             fabs(o.U_turn - U_min) < 1e-3 * (U_peak - U_min),
         "the snap-back under the arc: U decreases over %ld arc steps, its "
         "smallest value %.5e m against %.5e m (U_peak %.5e m)",
         o.arc_rows_u_down, o.U_turn, U_min, U_peak);
  tap_ok(o.dis_err < 1e-5,
         "each arc step dissipates its prescribed energy (facet law): "
         "largest relative difference %.1e", o.dis_err);
  tap_ok(o.wbal < 1e-9, "energy balance |W_ext - W_int| / W_ext,max = %.1e",
         o.wbal);
  double Dc = bar_dissipated(b, o.F_end);
  tap_ok(fabs(o.D_end - Dc) < 1e-2 * b->G_ft * b->A_w,
         "dissipated energy at the end %.6e J, closed form %.6e J (G_ft A_w "
         "%.3e J)", o.D_end, Dc, b->G_ft * b->A_w);

  /* 4 */
  obs ou;
  rc = run(1, 1e9, -1, NULL, NULL, &ou, NULL, NULL);
  tap_ok(rc == 0 && !ou.saw_arc && ou.U_turn > U_peak &&
             ou.jump > 0.3 * b->G_ft * b->A_w,
         "end displacement as the measure (no arc): no state on the "
         "snap-back branch (smallest U past the peak %.5e m > U_peak), one "
         "step dissipates %.2e J = %.2f G_ft A_w (the jump the arc avoids)",
         ou.U_turn, ou.jump, ou.jump / (b->G_ft * b->A_w));

  /* 5 */
  char ck[64];
  snprintf(ck, sizeof ck, "test_arc_%ld.ckpt", (long)getpid());
  obs oa, ob;
  long stop = o.rows - o.arc_rows / 2;
  rc = run(0, 0.0, stop, NULL, ck, &oa, NULL, NULL);
  tap_ok(rc == 0 && oa.rows == stop && oa.saw_arc,
         "run stopped inside the arc phase, after step %ld", stop);
  rc = run(0, 0.0, -1, ck, ck, &ob, v2, g2);
  tap_ok(rc == 0 && oa.rows + ob.rows == o.rows && ob.saw_arc,
         "restart continues under the arc (%ld + %ld rows = %ld)", oa.rows,
         ob.rows, o.rows);
  tap_ok(memcmp(v1, v2, ne * sizeof(double)) == 0 &&
             memcmp(g1, g2, ne * sizeof(double)) == 0 &&
             memcmp(&o.lambda, &ob.lambda, sizeof(double)) == 0,
         "restart: values, forces and load factor bit for bit");
  remove(ck);

  /* 6 */
  {
    bar_rig r;
    bar_rig_create(&spec, 1.0, 10, 1e-9, &r);
    double *c = calloc(ne, sizeof(double));
    ldpmp_scheme_indirect_options io;
    ldpmp_scheme_indirect_options_defaults(&io);
    io.weights = c;
    io.increment = 1e-7;
    io.target = 1e-5;
    io.rate = 1.0;
    io.arc_dissipation = 1e-6;
    io.arc_min_dissipation = 2e-6;
    ldpmp_scheme sc;
    int r1 = ldpmp_scheme_indirect_create(r.S, &io, &sc);
    io.arc_min_dissipation = 0.0;
    io.arc_max_dissipation = 0.5e-6;
    int r2 = ldpmp_scheme_indirect_create(r.S, &io, &sc);
    io.arc_max_dissipation = 0.0;
    io.arc_switch_dissipation = -1.0;
    int r3 = ldpmp_scheme_indirect_create(r.S, &io, &sc);
    ldpmp_solver_stats st;
    memset(&st, 0, sizeof st);
    double lam = 0.0;
    int r4 = ldpmp_solver_solve_dissipation(r.S, 0.0, 1.0, 0.0, &lam, &st);
    tap_ok(r1 == LDPMP_EINVAL && r2 == LDPMP_EINVAL && r3 == LDPMP_EINVAL,
           "arc_min > arc, arc_max < arc, a negative switch refused");
    tap_ok(r4 == LDPMP_EINVAL, "tau = 0 refused (%s)", ldpmp_error_message());
    free(c);
    bar_rig_destroy(&r);
  }
  free(v1);
  return tap_done();
}
