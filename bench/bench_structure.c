/* Benchmark: the structure-level CVODE integrator against the best fixed
 * geometric grid of the explicit scheme, at equal measured error over
 * 1 s .. 1e9 s of creep (the specimen of verification study 12:
 * verification/common/vstructure.h), linear and Eyring chain, in one run.
 *
 * Error: max over the output times (4 per decade, 1 s .. 1e9 s) of the
 * displacement error relative to the largest displacement, against the
 * structure integrator at rtol 1e-10 (study 12 cross-checks that reference
 * against Richardson-extrapolated grids). CPU: process CPU time of the
 * time loop (setup excluded for both). For a target error the CPU time of
 * each method is interpolated log-log between the two measured runs that
 * bracket it; a target outside a method's measured range is extrapolated
 * from its two nearest runs and marked "(extrapolated)", and the measured
 * bound is printed beside it: a target finer than the finest run costs at
 * least that run's CPU (ratio >= ...), one coarser than the coarsest run
 * at most the coarsest run's (ratio <= ...).
 * The grid sweep goes down to 2048 (linear) and 4096 (Eyring) steps per
 * decade so that the 1e-8 linear and 1e-6 Eyring targets are bracketed by
 * measured runs (about 75 s of CPU for the finest Eyring grid).
 * Targets of the issue: at 1e-6 linear >= 3x, Eyring >= 30x; at 1e-8
 * linear >= 10x; at 1e-3 no slower (ratio >= 1). */
#define _POSIX_C_SOURCE 200809L
#include "../verification/common/vstructure.h"

typedef struct {
  double err[16], cpu[16];
  int n;
} curve;

/* the measured bound of an extrapolated CPU time: the finest run's CPU if
 * e is below every measured error (*lower = 1), else the coarsest run's */
static double cpu_bound(const curve *c, double e, int *lower) {
  double emin = c->err[0], emax = c->err[0], cmin = c->cpu[0],
         cmax = c->cpu[0];
  for (int i = 1; i < c->n; i++) {
    if (c->err[i] < emin) {
      emin = c->err[i];
      cmin = c->cpu[i];
    }
    if (c->err[i] > emax) {
      emax = c->err[i];
      cmax = c->cpu[i];
    }
  }
  *lower = e < emin;
  return *lower ? cmin : cmax;
}

/* CPU at error e (log-log); *extra = 1 if outside the measured range */
static double cpu_at(const curve *c, double e, int *extra) {
  /* sort by error descending (CPU ascending) */
  int idx[16];
  for (int i = 0; i < c->n; i++) {
    idx[i] = i;
  }
  for (int i = 0; i < c->n; i++) {
    for (int j = i + 1; j < c->n; j++) {
      if (c->err[idx[j]] > c->err[idx[i]]) {
        int t = idx[i];
        idx[i] = idx[j];
        idx[j] = t;
      }
    }
  }
  int a = 0, b = 1;
  *extra = 1;
  for (int i = 0; i + 1 < c->n; i++) {
    if (c->err[idx[i]] >= e && c->err[idx[i + 1]] <= e) {
      a = i;
      b = i + 1;
      *extra = 0;
      break;
    }
  }
  if (*extra && e < c->err[idx[c->n - 1]]) {
    a = c->n - 2;
    b = c->n - 1;
  }
  double x0 = log(c->err[idx[a]]), x1 = log(c->err[idx[b]]);
  double y0 = log(c->cpu[idx[a]]), y1 = log(c->cpu[idx[b]]);
  if (x1 == x0) {
    return exp(y0);
  }
  return exp(y0 + (y1 - y0) * (log(e) - x0) / (x1 - x0));
}

static int run_chain(const ldpmp_mesh *M, int eyring) {
  const char *lab = eyring ? "Eyring" : "linear";
  ldpmp_material mat;
  vs_material(&mat, eyring);
  vs_result ref, r;
  if (vs_run_structure(M, &mat, 1e-10, &ref)) {
    printf("reference failed: %s\n", ldpmp_error_message());
    return 1;
  }
  printf("%s chain: reference (structure, rtol 1e-10): %ld steps, %.2f s\n",
         lab, ref.steps, ref.cpu);
  curve g = {{0}, {0}, 0}, s = {{0}, {0}, 0};
  printf("  %-10s %10s %10s %8s %8s %8s %8s %8s %10s %9s\n", "method",
         "setting", "error", "cpu_s", "steps", "RHS", "Newton", "fact",
         "facet_ev", "etf/ncf");
  /* down to the finest grid whose error is below the finest target (1e-8
     linear: second order, 2048 steps per decade; 1e-6 Eyring: first
     order, 4096), so that every verdict rests on an interpolation between
     two measured runs */
  const long nds[] = {4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096};
  int ng = eyring ? 11 : 10;
  for (int k = 0; k < ng; k++) {
    if (vs_run_grid(M, &mat, nds[k], &r)) {
      printf("grid failed: %s\n", ldpmp_error_message());
      return 1;
    }
    g.err[g.n] = vs_error(r.u, ref.u);
    g.cpu[g.n++] = r.cpu;
    printf("  %-10s %6ld/dec %10.3e %8.3f %8ld %8s %8ld %8ld %10ld\n",
           "grid", nds[k], g.err[g.n - 1], r.cpu, r.steps, "-", r.newton,
           r.factorizations, r.facet_evals);
  }
  const double rt[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
  vs_result r6;
  memset(&r6, 0, sizeof r6);
  for (int k = 0; k < 8; k++) {
    if (vs_run_structure(M, &mat, rt[k], &r)) {
      printf("structure failed: %s\n", ldpmp_error_message());
      return 1;
    }
    if (rt[k] == 1e-6) {
      r6 = r;
    }
    s.err[s.n] = vs_error(r.u, ref.u);
    s.cpu[s.n++] = r.cpu;
    printf("  %-10s %10.0e %10.3e %8.3f %8ld %8ld %8ld %8ld %10ld %4ld/%-4ld\n",
           "structure", rt[k], s.err[s.n - 1], r.cpu, r.steps, r.rhs,
           r.newton, r.factorizations, r.facet_evals, r.err_test_fails,
           r.conv_fails);
  }
  const double targets[] = {1e-3, 1e-6, 1e-8};
  const double goal_lin[] = {1.0, 3.0, 10.0}, goal_ey[] = {1.0, 30.0, 0.0};
  for (int k = 0; k < 3; k++) {
    int xg, xs;
    double cg = cpu_at(&g, targets[k], &xg), cs = cpu_at(&s, targets[k], &xs);
    double goal = eyring ? goal_ey[k] : goal_lin[k];
    printf("RATIO %s error %.0e: grid %.3f s%s, structure %.3f s%s: "
           "grid/structure = %.2f", lab, targets[k], cg,
           xg ? " (extrapolated)" : "", cs, xs ? " (extrapolated)" : "",
           cg / cs);
    if (goal > 0.0) {
      printf(" (target >= %.0f: %s%s)", goal,
             cg / cs >= goal ? "met" : "NOT met",
             (xg || xs) ? " on the extrapolation" : "");
    }
    printf("\n");
    if (xg || xs) {
      /* the measured bound: grid bound over structure bound, both in the
         direction that keeps the statement true */
      int lg = 0, ls = 0;
      double bg = xg ? cpu_bound(&g, targets[k], &lg) : cg;
      double bs = xs ? cpu_bound(&s, targets[k], &ls) : cs;
      /* grid lower bound / structure upper bound (or measured) gives a
         lower bound of the ratio; grid upper / structure lower an upper */
      if ((!xg || lg) && (!xs || !ls)) {
        printf("  measured bound: grid/structure >= %.2f (grid >= %.3f s: "
               "%s; structure %s %.3f s)%s\n", bg / bs, bg,
               xg ? "its finest run is still coarser" : "measured",
               xs ? "<=" : "=", bs,
               goal > 0.0 ? (bg / bs >= goal ? ": target met on measured "
                                              "figures"
                                            : ": target not shown met on "
                                              "measured figures")
                          : "");
      } else if ((!xg || !lg) && (!xs || ls)) {
        printf("  measured bound: grid/structure <= %.2f (grid <= %.3f s: "
               "%s; structure %s %.3f s)%s\n", bg / bs, bg,
               xg ? "its coarsest run is already finer" : "measured",
               xs ? ">=" : "=", bs,
               goal > 0.0 ? (bg / bs < goal ? ": target NOT met on measured "
                                             "figures"
                                           : "")
                          : "");
      }
    }
  }
  if (r6.steps > 0) {
    double st = (double)r6.steps;
    printf("  per-step cost, structure rtol 1e-6: %.2f RHS, %.2f Newton, "
           "%.2f Krylov, %.2f sparse solves (equilibrium and Newton), %.0f "
           "facet evaluations, %.3f factorisations of the Newton matrix "
           "(%ld in all, plus %ld of the glassy stiffness); CPU per step "
           "%.3f ms = sparse solves, Newton-matrix assembly and "
           "factorisations %.3f + facet rates %.3f + strains and force "
           "assemblies (equilibrium and Newton solves) %.3f + rest (CVODE: "
           "vector algebra, step control) %.3f\n",
           (double)r6.rhs / st, (double)r6.newton / st,
           (double)r6.krylov / st, (double)r6.solves / st,
           (double)r6.facet_evals / st,
           (double)r6.newton_factorizations / st, r6.newton_factorizations,
           r6.factorizations - r6.newton_factorizations,
           1e3 * r6.cpu / st, 1e3 * r6.seconds_solve / st,
           1e3 * r6.seconds_facet / st, 1e3 * r6.seconds_kin / st,
           1e3 * (r6.seconds_other - r6.seconds_kin) / st);
  }
  if (vs_run_grid(M, &mat, 32, &r) == 0) {
    double st = (double)r.steps;
    printf("  per-step cost, grid 32/decade: %.2f Newton, %.2f "
           "factorisations, %.2f solves, %.0f facet advances; CPU per step "
           "%.3f ms (wall-clock inside it, under the machine's load: linear "
           "solver %.3f ms, facet updates %.3f ms)\n",
           (double)r.newton / st, (double)r.factorizations / st,
           (double)r.solves / st, (double)r.facet_evals / st,
           1e3 * r.cpu / st, 1e3 * r.seconds_solve / st,
           1e3 * r.seconds_facet / st);
  }
  return 0;
}

int main(void) {
  setvbuf(stdout, NULL, _IOLBF, 0);
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  ldpmp_mesh *M = vs_mesh();
  if (!M) {
    return 1;
  }
  printf("bench_structure: creep 1 s .. 1e9 s of a 6 mm cube (%zu nodes, %zu "
         "facets), %.0f N; one thread\n", M->node_count, M->facet_count,
         VS_FORCE);
  int rc = run_chain(M, 0);
  if (!rc) {
    rc = run_chain(M, 1);
  }
  ldpmp_mesh_destroy(&M);
  return rc;
}
