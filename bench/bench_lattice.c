/* make bench: lattice and solver costs on random prisms of increasing size.
 *
 * Per size (particle count set by the prism edge; default about 1k and 5k
 * particles, add 20k with LDPMP_BENCH_LARGE=1 or pass edge lengths in mm as
 * arguments):
 *  - time of one facet-update pass and one assembly (residual + tangent);
 *  - KLU, CHOLMOD and UMFPACK on the same matrix (the elastic tangent with
 *    the bottom-face nodes fixed): analysis, factorisation, solve, and the
 *    ratios against CHOLMOD measured in the same run (KLU is skipped above
 *    LDPMP_BENCH_KLU_MAX unknowns, default 40000: its factor fill on 3D
 *    lattices grows too fast, 464 s at 61.5k unknowns on this machine class);
 *  - peak resident memory per DOF (getrusage);
 *  - Newton iterations per step, full against modified, in a short tension
 *    run into the softening range (smallest size only).
 * Output: one CSV line per measurement (prefix "csv,") and a summary. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "ldpmp/geometry.h"
#include "ldpmp/lattice.h"
#include "ldpmp/solver.h"

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double peak_mib(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / 1024.0;
}

static void material(ldpmp_material *m) {
  ldpmp_material_defaults(m);
  m->E = 3.0e9;
  m->nu = 0.35;
  m->fracture = 1;
  m->f_t = 10.0e6;
  m->f_s = 20.0e6;
  m->G_ft = 200.0;
  m->G_fs = 1000.0;
  m->mu0 = 0.2;
  m->friction = LDPMP_FRICTION_LINEAR;
  const char *bad;
  ldpmp_material_finalize(m, &bad);
}

static ldpmp_mesh *mesh_of(double edge) {
  ldpmp_specimen sp;
  memset(&sp, 0, sizeof sp);
  sp.shape = LDPMP_SPECIMEN_BOX;
  sp.size[0] = sp.size[1] = edge;
  sp.size[2] = edge;
  ldpmp_particles_options po;
  ldpmp_particles_options_defaults(&po);
  po.d_min = 2.0e-3;
  po.d_max = 4.0e-3;
  po.volume_fraction = 0.35;
  po.allow_shortfall = 1;
  po.seed = 1;
  ldpmp_mesh *m = NULL;
  if (ldpmp_geometry_generate(&sp, &po, &m, NULL)) {
    fprintf(stderr, "bench_lattice: %s\n", ldpmp_error_message());
  }
  return m;
}

static int newton_run(const ldpmp_mesh *M, const ldpmp_material *mat,
                      ldpmp_newton_kind nk, double *it_per_step,
                      long *factorizations, long *analyses) {
  ldpmp_lattice *L = NULL;
  ldpmp_bc *bc = NULL;
  ldpmp_solver *S = NULL;
  size_t *bot = malloc(M->node_count * sizeof(size_t));
  size_t *top = malloc(M->node_count * sizeof(size_t));
  size_t nb = 0, nt = 0;
  for (size_t a = 0; a < M->node_count; a++) {
    double z = M->node_x[3 * a + 2];
    if (z < 1e-9) {
      bot[nb++] = a;
    }
    if (z > M->specimen.size[2] - 1e-9) {
      top[nt++] = a;
    }
  }
  ldpmp_loading ld;
  memset(&ld, 0, sizeof ld);
  ld.segment_count = 1;
  ld.segment[0] = (ldpmp_segment){1.0, 12, 1.0};
  ld.channel_count = 1;
  /* into the nonlinear range: 1.2 x the elastic strain at f_t */
  ld.channel_value[0][0] = 1.2 * mat->f_t / mat->E * M->specimen.size[2];
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  so.newton = nk;
  so.rtol_force = 1e-4;
  so.max_iterations = 60;
  int pb, pt, rc = ldpmp_lattice_create(M, mat, NULL, &L);
  if (!rc) {
    rc = ldpmp_bc_create(M, &bc);
  }
  if (!rc) {
    rc = ldpmp_bc_add_platen(bc, bot, nb, LDPMP_CONTACT_BONDED, 2, &pb);
  }
  if (!rc) {
    rc = ldpmp_bc_add_platen(bc, top, nt, LDPMP_CONTACT_BONDED, 2, &pt);
  }
  if (!rc) {
    rc = ldpmp_bc_set(bc, ldpmp_bc_platen_dof(bc, pt, 2), LDPMP_DOF_PRESCRIBED,
                      0, 1.0);
  }
  if (!rc) {
    rc = ldpmp_solver_create(L, bc, &ld, &so, &S);
  }
  long its = 0, steps = 0;
  for (int k = 0; k < 12 && !rc; k++) {
    ldpmp_step_info info;
    rc = ldpmp_solver_step(S, &info);
    if (!rc) {
      its += info.iterations;
      steps++;
    }
  }
  if (rc) {
    fprintf(stderr, "bench_lattice: newton run: %s\n", ldpmp_error_message());
  }
  ldpmp_linsolve_stats st;
  memset(&st, 0, sizeof st);
  if (S) {
    ldpmp_solver_linear_stats(S, &st);
  }
  *it_per_step = steps ? (double)its / (double)steps : NAN;
  *factorizations = st.factorizations;
  *analyses = st.analyses;
  ldpmp_solver_destroy(&S);
  ldpmp_bc_destroy(&bc);
  ldpmp_lattice_destroy(&L);
  free(bot);
  free(top);
  return rc;
}

int main(int argc, char **argv) {
  double edges[8];
  int ne = 0;
  for (int i = 1; i < argc && ne < 8; i++) {
    edges[ne++] = 1e-3 * atof(argv[i]);
  }
  if (ne == 0) {
    edges[ne++] = 0.038; /* ~1k particles */
    edges[ne++] = 0.065; /* ~5k */
    if (getenv("LDPMP_BENCH_LARGE")) {
      edges[ne++] = 0.103; /* ~20k */
    }
  }
  size_t klu_max = getenv("LDPMP_BENCH_KLU_MAX")
                       ? (size_t)atol(getenv("LDPMP_BENCH_KLU_MAX"))
                       : 40000;
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  ldpmp_material mat;
  material(&mat);
  printf("csv,particles,nodes,facets,dofs,nnz,facet_update_s,assembly_s,"
         "solver,analyze_s,factor_s,solve_s,factor_nnz,peak_MiB,"
         "peak_bytes_per_dof\n");
  for (int s = 0; s < ne; s++) {
    double t0 = wall();
    ldpmp_mesh *M = mesh_of(edges[s]);
    if (!M) {
      continue;
    }
    size_t particles = 0;
    for (size_t a = 0; a < M->node_count; a++) {
      particles += M->node_kind[a] == LDPMP_NODE_PARTICLE;
    }
    double t_mesh = wall() - t0;
    ldpmp_lattice *L = NULL;
    if (ldpmp_lattice_create(M, &mat, NULL, &L)) {
      fprintf(stderr, "bench_lattice: %s\n", ldpmp_error_message());
      ldpmp_mesh_destroy(&M);
      continue;
    }
    size_t n;
    const int *cp, *ri;
    ldpmp_lattice_pattern(L, &n, &cp, &ri);
    size_t nnz = (size_t)cp[n];
    double *u = calloc(n, sizeof(double)), *f = calloc(n, sizeof(double));
    double *kv = calloc(nnz, sizeof(double));
    /* a small affine stretch so the facet law does its elastic work */
    for (size_t a = 0; a < M->node_count; a++) {
      u[6 * a + 2] = 1e-4 * M->node_x[3 * a + 2];
    }
    ldpmp_lattice_stats ls;
    double tf = 0, ta = 0;
    int reps = 3;
    for (int r = 0; r < reps; r++) {
      ldpmp_lattice_evaluate(L, u, 0.0, f, kv, &ls);
      tf += ls.facet_seconds / reps;
      ta += ls.assembly_seconds / reps;
    }
    /* Dirichlet on the bottom-face nodes (identity rows/columns) */
    char *fixed = calloc(n, 1);
    for (size_t a = 0; a < M->node_count; a++) {
      if (M->node_x[3 * a + 2] < 1e-9) {
        memset(fixed + 6 * a, 1, 6);
      }
    }
    for (size_t j = 0; j < n; j++) {
      for (int p = cp[j]; p < cp[j + 1]; p++) {
        if (fixed[j] || fixed[ri[p]]) {
          kv[p] = ((size_t)ri[p] == j) ? 1.0 : 0.0;
        }
      }
    }
    double *b = calloc(n, sizeof(double)), *x = calloc(n, sizeof(double));
    for (size_t d = 0; d < n; d++) {
      b[d] = fixed[d] ? 0.0 : sin(0.1 * (double)d);
    }
    double fac[4] = {NAN, NAN, NAN, NAN};
    ldpmp_linear_kind kinds[3] = {LDPMP_LINEAR_CHOLMOD, LDPMP_LINEAR_UMFPACK,
                                  LDPMP_LINEAR_KLU};
    for (int q = 0; q < 3; q++) {
      if (kinds[q] == LDPMP_LINEAR_KLU && n > klu_max) {
        printf("# %zu unknowns: KLU skipped (> LDPMP_BENCH_KLU_MAX = %zu)\n",
               n, klu_max);
        continue;
      }
      ldpmp_linsolve *ls2 = NULL;
      ldpmp_linsolve_create(kinds[q], n, cp, ri, &ls2);
      int rc = ldpmp_linsolve_factor(ls2, kv);
      if (!rc) {
        rc = ldpmp_linsolve_factor(ls2, kv); /* numeric refactorisation */
      }
      if (!rc) {
        rc = ldpmp_linsolve_solve(ls2, b, x);
      }
      ldpmp_linsolve_stats st;
      ldpmp_linsolve_get_stats(ls2, &st);
      if (rc) {
        printf("# %s failed: %s\n", ldpmp_linear_name(kinds[q]),
               ldpmp_error_message());
      }
      /* factor_s: the second (numeric only) factorisation */
      double tfac = st.factor_seconds / (double)st.factorizations;
      fac[kinds[q]] = tfac;
      double pk = peak_mib();
      printf("csv,%zu,%zu,%zu,%zu,%zu,%.4f,%.4f,%s,%.4f,%.4f,%.5f,%.0f,%.1f,"
             "%.0f\n",
             particles, M->node_count, M->facet_count, n, nnz, tf, ta,
             ldpmp_linear_name(kinds[q]), st.analyze_seconds, tfac,
             st.solve_seconds, st.factor_nnz, pk, pk * 1048576.0 / (double)n);
      fflush(stdout);
      ldpmp_linsolve_destroy(&ls2);
    }
    printf("# %zu particles (%zu nodes, %zu facets, %zu DOFs, %zu nnz; mesh "
           "%.1f s): facet updates %.4f s + assembly %.4f s per iteration; "
           "factorisation cholmod %.3f s, umfpack %.3f s (x%.1f), klu %.3f s "
           "(x%.1f); facets+assembly / cholmod factor = %.2f\n",
           particles, M->node_count, M->facet_count, n, nnz, t_mesh, tf, ta,
           fac[LDPMP_LINEAR_CHOLMOD], fac[LDPMP_LINEAR_UMFPACK],
           fac[LDPMP_LINEAR_UMFPACK] / fac[LDPMP_LINEAR_CHOLMOD],
           fac[LDPMP_LINEAR_KLU],
           fac[LDPMP_LINEAR_KLU] / fac[LDPMP_LINEAR_CHOLMOD],
           (tf + ta) / fac[LDPMP_LINEAR_CHOLMOD]);
    free(fixed);
    free(b);
    free(x);
    free(u);
    free(f);
    free(kv);
    ldpmp_lattice_destroy(&L);
    ldpmp_mesh_destroy(&M);
  }
  /* Newton full vs modified on a small prism (each iteration refactors in
     full Newton, so this is kept small) */
  {
    ldpmp_mesh *M = mesh_of(0.022);
    if (M) {
      size_t particles = 0;
      for (size_t a = 0; a < M->node_count; a++) {
        particles += M->node_kind[a] == LDPMP_NODE_PARTICLE;
      }
      double itf, itm;
      long ff, fm, af, am;
      double t0 = wall();
      newton_run(M, &mat, LDPMP_NEWTON_FULL, &itf, &ff, &af);
      double t1 = wall();
      newton_run(M, &mat, LDPMP_NEWTON_MODIFIED, &itm, &fm, &am);
      double t2 = wall();
      printf("# Newton, %zu particles, 12-step tension ramp to 1.2 x the "
             "cracking strain: full %.2f iterations/step (%ld "
             "factorisations, %.1f s), modified %.2f iterations/step (%ld "
             "factorisations, %.1f s); symbolic analyses per run: %ld, %ld\n",
             particles, itf, ff, t1 - t0, itm, fm, t2 - t1, af, am);
      printf("csv_newton,%zu,full,%.3f,%ld,%ld,%.2f\ncsv_newton,%zu,modified,"
             "%.3f,%ld,%ld,%.2f\n",
             particles, itf, ff, af, t1 - t0, particles, itm, fm, am, t2 - t1);
      ldpmp_mesh_destroy(&M);
    }
  }
  printf("# peak resident memory of the whole run: %.1f MiB\n", peak_mib());
  return 0;
}
