/* Verification study 13: the adaptive global step of the paper's scheme
 * (solver.time_integration = "adaptive", src/driver/scheme_adaptive.c) on
 * study 12's lattice creep (a 6 mm cube, constant platen force, 1 s ramp,
 * hold to 1e9 s; verification/common/vstructure.h), linear and Eyring
 * chain. Reference: the structure integrator at rtol 1e-10, cross-checked
 * against the Richardson extrapolation of the explicit grids at 128 and
 * 256 (full: 256 and 512) steps per decade. Error:
 * max over the output times 1, 10, .., 1e9 s of |u - u_ref| over
 * max |u_ref|. Checks: error within [0.1, 10] rtol at every rtol (linear
 * 1e-3 .. 1e-7, Eyring 1e-3 .. 1e-6; quick: one decade less; 1e-2 run and
 * reported, not checked); cost per decade at the tightest rtol (accepted
 * steps in each decade 1..1e9 s): the busiest decade at most 4x the median
 * decade, and the last three decades at most 3x the first three (study
 * 12's growth check). Writes runs.csv and steps.csv. See README.md. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime in vcommon.h */
#include "../common/vcommon.h"
#include "../common/vstructure.h"

/* the adaptive scheme stops at every segment end: vs_loading's segments
 * (the 1 s ramp, then one per decade), so the output times are the decade
 * ends 1, 10, .., 1e9 s (a denser output grid would set the steps at loose
 * tolerances) */
static double decade_error(const double *a, const double *ref) {
  double e = 0.0, s = 0.0;
  for (int i = VS_ND0; i <= VS_NOUT; i += VS_ND0) {
    e = fmax(e, fabs(a[i] - ref[i]));
    s = fmax(s, fabs(ref[i]));
  }
  return e / s;
}

typedef struct {
  vs_result *res;
  const ldpmp_loading *ld;
  const ldpmp_solver *S;
  size_t dof;
  long rejected;
} row_ctx;

static int on_row(void *user, ldpmp_driver *d, const ldpmp_driver_row *row) {
  row_ctx *c = user;
  (void)d;
  const ldpmp_scheme_step_info *in = row->info;
  double t = in->time;
  /* decade of the step end: [0] ramp, [j] 10^(j-1) .. 10^j s */
  int j = t <= 1.0 + 1e-12 ? 0 : (int)ceil(log10(t) - 1e-12);
  c->res->steps_decade[j < 0 ? 0 : j > VS_DECADES ? VS_DECADES : j]++;
  c->res->steps++;
  c->res->newton += in->iterations;
  c->res->facet_evals += in->lattice.facet.advances;
  c->rejected += in->cuts;
  for (int k = 0; k <= VS_DECADES; k++) {
    if (fabs(pow(10.0, k) - t) <= 1e-12 * t) {
      c->res->u[VS_ND0 * (k + 1)] = -ldpmp_solver_ext_values(c->S)[c->dof];
    }
  }
  return 0;
}

static int run_adaptive(const ldpmp_mesh *M, const ldpmp_material *mat,
                        double rtol, vs_result *res, long *rejected) {
  memset(res, 0, sizeof *res);
  vs_rig r;
  int rc = vs_rig_create(M, mat, VS_ND0, &r);
  ldpmp_solver_destroy(&r.S);
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  so.rtol_force = fmax(1e-3 * rtol, 1e-12); /* as ldpmp run sets it */
  if (!rc) {
    rc = ldpmp_solver_create(r.lat, r.bc, &r.ld, &so, &r.S);
  }
  ldpmp_scheme_adaptive_options ao;
  ldpmp_scheme_adaptive_options_defaults(&ao);
  ao.rtol = rtol;
  ldpmp_driver_options dopt;
  ldpmp_driver_options_defaults(&dopt);
  ldpmp_driver *d = NULL;
  row_ctx ctx = {.res = res, .ld = &r.ld, .S = r.S, .dof = r.dof};
  double c0 = vs_cpu();
  if (!rc) {
    rc = ldpmp_scheme_adaptive_create(r.S, &ao, &dopt.scheme);
  }
  if (!rc) {
    dopt.solver = r.S;
    rc = ldpmp_driver_create(&dopt, &d);
  }
  if (!rc) {
    ldpmp_driver_callbacks cb = {.user = &ctx, .row = on_row};
    ldpmp_driver_set_callbacks(d, &cb);
    rc = ldpmp_driver_run(d, -1);
  }
  res->cpu = vs_cpu() - c0;
  *rejected = ctx.rejected;
  ldpmp_driver_destroy(&d);
  vs_rig_destroy(&r);
  return rc;
}

static void study(const ldpmp_mesh *M, int eyring, FILE *runs, FILE *steps) {
  const char *lab = eyring ? "Eyring" : "linear";
  ldpmp_material mat;
  vs_material(&mat, eyring);
  vs_result ref, g1, g2;
  const double rtol_ref = 1e-10;
  VC_TRY(vs_run_structure(M, &mat, rtol_ref, &ref));
  vc_note("%s: reference = structure integrator at rtol %.0e (%ld steps)",
          lab, rtol_ref, ref.steps);
  /* cross-check: Richardson extrapolation of the explicit grids at 128 and
   * 256 (full form: 256 and 512) steps per decade (order 2, with the
   * Eyring shift 1) */
  const long nd = vc_quick ? 256 : 512;
  VC_TRY(vs_run_grid(M, &mat, nd / 2, &g1));
  VC_TRY(vs_run_grid(M, &mat, nd, &g2));
  const double f = eyring ? 1.0 : 3.0;
  double rich[VS_NOUT + 1];
  for (int i = 0; i <= VS_NOUT; i++) {
    rich[i] = g2.u[i] + (g2.u[i] - g1.u[i]) / f;
  }
  const double eg = decade_error(g2.u, ref.u), er = decade_error(rich, ref.u);
  fprintf(runs, "%s,grid,%ld,%.6e,%ld,%ld,%.4f,0\n", lab, nd, eg, g2.steps,
          g2.facet_evals, g2.cpu);
  vc_note("%s: explicit grid at %ld steps per decade differs from the "
          "reference by %.3e of the displacement, its Richardson "
          "extrapolation (with %ld per decade) by %.3e", lab, nd, eg, nd / 2,
          er);
  /* the checked tolerances: four (linear: five) decades from 1e-3; rtol
   * 1e-2 is run too and reported (README: the steps are then as long as
   * the decade stops allow) */
  const double rtols[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  const double *rt = rtols + 1;
  const int nr = (vc_quick ? 3 : 4) + !eyring;
  char what[200];
  snprintf(what, sizeof what, "%s: reference against the Richardson "
           "extrapolation of the grids, / tightest rtol", lab);
  vc_check_le(what, er / rt[nr - 1], 0.1);
  double lo = INFINITY, hi = 0.0, busy = 0.0, growth = 0.0;
  for (int k = -1; k < nr; k++) {
    vs_result a;
    long rej = 0;
    int rc = run_adaptive(M, &mat, rt[k], &a, &rej);
    if (rc) {
      vc_note("%s: adaptive at rtol %.0e failed: %s", lab, rt[k],
              ldpmp_error_message());
      vc_check_le("adaptive run failed (count)", 1.0, 0.0);
      continue;
    }
    double e = decade_error(a.u, ref.u);
    if (k >= 0) {
      lo = fmin(lo, e / rt[k]);
      hi = fmax(hi, e / rt[k]);
    }
    long mn = a.steps_decade[1], mx = a.steps_decade[1];
    long sorted[VS_DECADES];
    for (int j = 1; j <= VS_DECADES; j++) {
      mn = a.steps_decade[j] < mn ? a.steps_decade[j] : mn;
      mx = a.steps_decade[j] > mx ? a.steps_decade[j] : mx;
      fprintf(steps, "%s,%g,%d,%ld\n", lab, rt[k], j, a.steps_decade[j]);
      /* insertion sort, for the median */
      int i = j - 1;
      while (i > 0 && sorted[i - 1] > a.steps_decade[j]) {
        sorted[i] = sorted[i - 1];
        i--;
      }
      sorted[i] = a.steps_decade[j];
    }
    if (k == nr - 1) {
      const long med = sorted[VS_DECADES / 2];
      const long *sd = a.steps_decade;
      busy = (double)mx / (double)(med > 0 ? med : 1);
      growth = (double)(sd[VS_DECADES - 2] + sd[VS_DECADES - 1] +
                        sd[VS_DECADES]) /
               (double)(sd[1] + sd[2] + sd[3] > 0 ? sd[1] + sd[2] + sd[3] : 1);
      vc_note("%s: rtol %.0e: steps per decade %ld .. %ld, median %ld: "
              "busiest / quietest %.3g (reported, not checked: README)",
              lab, rt[k], mn, mx, med, (double)mx / (double)(mn > 0 ? mn : 1));
    }
    fprintf(runs, "%s,adaptive,%g,%.6e,%ld,%ld,%.4f,%ld\n", lab, rt[k], e,
            a.steps, a.facet_evals, a.cpu, rej);
    vc_note("%s: adaptive rtol %.0e: error %.3e (%.3g rtol), %ld steps "
            "(%ld rejected), %ld-%ld per decade, %.2f s CPU", lab, rt[k], e,
            e / rt[k], a.steps, rej, mn, mx, a.cpu);
  }
  snprintf(what, sizeof what, "%s: error/rtol over rtol %.0e .. %.0e, smallest",
           lab, rt[0], rt[nr - 1]);
  vc_check_range(what, lo, 0.1, 10.0);
  snprintf(what, sizeof what, "%s: error/rtol over rtol %.0e .. %.0e, largest",
           lab, rt[0], rt[nr - 1]);
  vc_check_range(what, hi, 0.1, 10.0);
  snprintf(what, sizeof what, "%s: steps per decade 1..1e9 s, busiest / "
           "median decade (rtol %.0e)", lab, rt[nr - 1]);
  vc_check_le(what, busy, 4.0);
  snprintf(what, sizeof what, "%s: steps per decade, last three / first "
           "three decades (rtol %.0e)", lab, rt[nr - 1]);
  vc_check_le(what, growth, 3.0);
}

int main(int argc, char **argv) {
  vc_init(argc, argv);
  ldpmp_mesh *M = vs_mesh();
  if (!M) {
    return 1;
  }
  FILE *runs = vc_open("runs.csv");
  FILE *steps = vc_open("steps.csv");
  fprintf(runs, "chain,method,parameter,error,steps,facet_evals,cpu_s,"
                "rejected\n");
  fprintf(steps, "chain,rtol,decade,steps\n");
  study(M, 0, runs, steps);
  study(M, 1, runs, steps);
  fclose(runs);
  fclose(steps);
  ldpmp_mesh_destroy(&M);
  return vc_finish();
}
