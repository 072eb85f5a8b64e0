/* Indirect displacement control (src/solver/control_indirect.c,
 * src/driver/scheme_indirect.c) on the 1-D bar of tests/bar_util.h whose
 * closed form snaps back (docs/formulation.md, "Indirect displacement
 * control"):
 *  1. a displacement pattern traced through the snap-back: every step on
 *     the closed form, U decreasing on part of the softening branch,
 *     energy balance W_ext = W_int, the CSV columns of the scheme;
 *  2. a force pattern (the end loaded by lambda times 1 N): the same
 *     curve, lambda = F;
 *  3. a run stopped at step 20 and restarted from its checkpoint ends on
 *     the same bits (values, forces, load factor) as the uninterrupted run;
 *  4. load control switching to the measure: first steps under load
 *     control, the measure takes over when load control finds no
 *     equilibrium past the peak, the curve still the closed form;
 *  5. bad options are refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bar_util.h"
#include "tap.h"

static const bar_spec spec = {.tets = 3, .l = 0.5e-3, .A = 1e-6,
                              .A_w = 0.8e-6, .weak = 4, .E = 3e9,
                              .f_t = 20e6, .G_ft = 100.0};

typedef struct {
  const bar_rig *r;
  long rows;
  double err, wbal, wmax, U_turn, lambda, measure, F_end;
  int columns_ok, saw_load, saw_measure, back_to_load;
  int force_pattern;
  /* horizon fraction: non-decreasing over the rows, its last value, and
     the step count the driver announces */
  double fraction_last;
  int fraction_ok;
  long step_count;
} obs;

static int on_row(void *user, ldpmp_driver *d, const ldpmp_driver_row *row) {
  obs *o = user;
  const bar_spec *b = &o->r->sp;
  o->rows++;
  double f = ldpmp_driver_fraction(d);
  if (!(f >= o->fraction_last && f <= 1.0)) {
    o->fraction_ok = 0;
  }
  o->fraction_last = f;
  if (row->extra_count != 6 || strcmp(row->extra_name[0], "load_factor") ||
      strcmp(row->extra_name[1], "measure") ||
      strcmp(row->extra_name[3], "control")) {
    o->columns_ok = 0;
    return 0;
  }
  double F = bar_force(o->r), U = bar_end(o->r), m = bar_opening(o->r);
  double lam = row->extra_value[0];
  /* the load factor is the end displacement (pattern 1 m) or force (1 N) */
  double lam_expected = o->force_pattern ? F : U;
  double lam_scale = o->force_pattern ? b->f_t * b->A_w
                                      : bar_compliance(b) * b->f_t * b->A_w;
  if (fabs(lam - lam_expected) > 1e-8 * lam_scale ||
      fabs(row->extra_value[1] - m) > 1e-12 * fabs(m)) {
    o->columns_ok = 0;
  }
  if (row->extra_value[3] == 0.0) {
    o->saw_load = 1;
    if (o->saw_measure) {
      o->back_to_load = 1;
    }
  } else {
    o->saw_measure = 1;
  }
  double Uc = m <= b->l * b->f_t / b->E * (1.0 + 1e-12)
                  ? bar_compliance(b) * F
                  : bar_soft_U(b, F);
  o->err = fmax(o->err, fabs(U - Uc) / (bar_compliance(b) * b->f_t * b->A_w));
  o->wmax = fmax(o->wmax, fabs(row->info->external_work));
  o->wbal = fmax(o->wbal, fabs(row->info->external_work -
                               row->info->internal_work));
  if (m > b->l * b->f_t / b->E) {
    o->U_turn = fmin(o->U_turn, U);
  }
  o->lambda = lam;
  o->measure = m;
  o->F_end = F;
  return 0;
}

static int run(int force_pattern, double switch_at, long stop_after,
               const char *restart_from, const char *ckpt, obs *o,
               double *v_out, double *g_out) {
  bar_rig r;
  if (bar_rig_create(&spec, 1.0, 10, 1e-9, &r)) {
    return 1;
  }
  if (force_pattern) {
    ldpmp_bc_set(r.bc, r.end_dof, LDPMP_BC_DOF_FORCE, 0, 1.0);
    ldpmp_solver_destroy(&r.S);
    ldpmp_solver_options so;
    ldpmp_solver_options_defaults(&so);
    so.rtol_force = 1e-9;
    if (ldpmp_solver_create(r.lat, r.bc, &r.ld, &so, &r.S)) {
      printf("# %s\n", ldpmp_error_message());
      return 1;
    }
  }
  size_t ne;
  ldpmp_solver_sizes(r.S, NULL, &ne);
  double *c = malloc(ne * sizeof(double));
  size_t na = (size_t)spec.weak, nb = na + 1;
  int rc = ldpmp_solver_measure_weights(r.S, &na, 1, &nb, 1, 0, c);
  ldpmp_scheme_indirect_options io;
  ldpmp_scheme_indirect_options_defaults(&io);
  io.weights = c;
  io.increment = 2.5e-7;
  io.max_increment = 5e-7;
  io.target = 2e-5;
  io.rate = 1e-5;
  if (switch_at >= 0.0) {
    io.switch_dissipation = switch_at;
    io.lambda_increment = 1e-6; /* m of end displacement */
  }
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
  o->fraction_ok = 1;
  o->U_turn = INFINITY;
  o->force_pattern = force_pattern;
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
  o->step_count = d ? ldpmp_driver_step_count(d) : 0;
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

int main(void) {
  tap_plan(18);
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  const bar_spec *b = &spec;
  const double U_peak = bar_compliance(b) * b->f_t * b->A_w;
  const double F_star = b->G_ft / b->f_t / bar_compliance(b);
  const double U_min = bar_soft_U(b, F_star);
  size_t ne = 6 * (3 * (size_t)spec.tets + 1);
  double *v1 = malloc(ne * sizeof(double)), *g1 = malloc(ne * sizeof(double));
  double *v2 = malloc(ne * sizeof(double)), *g2 = malloc(ne * sizeof(double));

  /* 1 */
  obs o;
  int rc = run(0, -1.0, -1, NULL, NULL, &o, v1, g1);
  tap_ok(rc == 0 && o.rows > 30, "displacement pattern: %ld steps to the "
         "target", o.rows);
  tap_ok(o.columns_ok, "columns load_factor (= U), measure (= opening), "
         "control");
  tap_ok(o.err < 1e-7, "every step on the closed form: %.2e U_peak", o.err);
  tap_ok(fabs(o.U_turn - U_min) < 1e-3 * (U_peak - U_min),
         "the snap-back is traced: smallest U past the peak %.5e m, closed "
         "form %.5e m (U_peak %.5e m)", o.U_turn, U_min, U_peak);
  tap_ok(o.wbal < 1e-9, "energy balance |W_ext - W_int| / W_ext,max = %.1e",
         o.wbal);
  tap_ok(fabs(o.measure - 2e-5) < 1e-15, "the run ends on the target "
         "measure (%.15g m)", o.measure);
  tap_ok(o.step_count == -1 && o.fraction_ok &&
             fabs(o.fraction_last - 1.0) < 1e-12,
         "steps not known in advance (%ld): the horizon fraction (measure "
         "over target) grows to %.12g at the end", o.step_count,
         o.fraction_last);
  double lam_end = o.lambda;

  /* 2 */
  obs of;
  rc = run(1, -1.0, -1, NULL, NULL, &of, NULL, NULL);
  tap_ok(rc == 0 && of.columns_ok && of.err < 1e-7,
         "force pattern: lambda = F and the closed form (%.2e U_peak)",
         of.err);
  tap_ok(fabs(of.F_end - o.F_end) < 1e-6 * b->f_t * b->A_w,
         "force pattern ends on the force of the displacement pattern "
         "(%.9g N vs %.9g N)", of.F_end, o.F_end);

  /* 3 */
  char ck[64];
  snprintf(ck, sizeof ck, "test_indirect_%ld.ckpt", (long)getpid());
  obs oa, ob;
  rc = run(0, -1.0, 20, NULL, ck, &oa, NULL, NULL);
  tap_ok(rc == 0 && oa.rows == 20, "run stopped after step 20 (%ld rows)",
         oa.rows);
  rc = run(0, -1.0, -1, ck, ck, &ob, v2, g2);
  tap_ok(rc == 0 && oa.rows + ob.rows == o.rows,
         "restart continues from step 21 (%ld + %ld rows = %ld)", oa.rows,
         ob.rows, o.rows);
  tap_ok(memcmp(v1, v2, ne * sizeof(double)) == 0 &&
             memcmp(g1, g2, ne * sizeof(double)) == 0,
         "restart: values and forces bit for bit");
  tap_ok(memcmp(&ob.lambda, &lam_end, sizeof(double)) == 0,
         "restart: load factor bit for bit (%.17g)", ob.lambda);
  remove(ck);

  /* 4 */
  obs os;
  rc = run(0, 0.0, -1, NULL, NULL, &os, NULL, NULL);
  tap_ok(rc == 0 && os.saw_load && os.saw_measure && !os.back_to_load,
         "switch: load control first, then the measure for good");
  tap_ok(os.err < 1e-7 && fabs(os.U_turn - U_min) < 1e-3 * (U_peak - U_min),
         "switch: closed form (%.2e U_peak) and snap-back traced", os.err);
  tap_ok(os.wbal < 1e-9, "switch: energy balance %.1e", os.wbal);

  /* 5 */
  {
    bar_rig r;
    bar_rig_create(&spec, 1.0, 10, 1e-9, &r);
    double *c = calloc(ne, sizeof(double));
    ldpmp_scheme_indirect_options io;
    ldpmp_scheme_indirect_options_defaults(&io);
    io.weights = c;
    io.increment = 1e-7;
    io.target = 1e-5;
    ldpmp_scheme sc;
    int r1 = ldpmp_scheme_indirect_create(r.S, &io, &sc); /* no rate */
    io.rate = 1.0;
    io.max_increment = 0.5e-7;
    int r2 = ldpmp_scheme_indirect_create(r.S, &io, &sc);
    size_t bad = 999;
    int r3 = ldpmp_solver_measure_weights(r.S, NULL, 0, &bad, 1, 0, c);
    tap_ok(r1 == LDPMP_EINVAL && r2 == LDPMP_EINVAL,
           "options without a rate or with max_increment < increment "
           "refused");
    tap_ok(r3 == LDPMP_EINVAL, "a measure on a missing node refused (%s)",
           ldpmp_error_message());
    free(c);
    bar_rig_destroy(&r);
  }
  free(v1);
  free(g1);
  free(v2);
  free(g2);
  return tap_done();
}
