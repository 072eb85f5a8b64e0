/* make bench: the linear solvers of both backends side by side on the same
 * lattice systems.
 *
 * Sizes: prism edges in mm, from the arguments or LDPMP_BENCH_PETSC_EDGES
 * (default "30": about 420 particles, so that make bench stays short;
 * "65" is about 6k particles, "103" about 28.6k, "150" about 100k;
 * LDPMP_BENCH_LARGE=1 means "65 103"). Per size, the problems
 * (LDPMP_BENCH_PETSC_PROBLEMS, default "elastic softening band"):
 *  - elastic: the elastic tangent (bottom-face nodes fixed, removed from the
 *    unknowns);
 *  - softening: the tangent of one Newton iteration after an affine stretch
 *    of the whole prism to 1.5 x the strain at f_t (every facet loaded
 *    past its peak softens: the consistent tangent is non-symmetric and
 *    indefinite, the worst case);
 *  - band: the tangent of one Newton iteration of a localised crack: the
 *    prism stretched to 0.8 x the strain at f_t with a band of 2 d_max at
 *    mid-height stretched to 3 x it (the state of a tension test after its
 *    peak: a softening band in an elastic, unloading body).
 * LDPMP_BENCH_PETSC_SKIP lists problem:solver pairs left out (e.g.
 * "elastic:umfpack": the big sizes).
 * Right-hand side: the Newton residual of the stretched state, -f at the
 * free DOFs (f: the internal forces; no external load).
 * Solvers (LDPMP_BENCH_PETSC_SOLVERS: a space-separated subset of the
 * labels below, default all): CHOLMOD, UMFPACK (SuiteSparse); MUMPS LU
 * and MUMPS Cholesky (PETSc; Cholesky on the elastic problem only: it
 * reads one triangle), GAMG-CG, GAMG-GMRES, BoomerAMG-CG,
 * BoomerAMG-GMRES with PETSc's defaults (GAMG with the six rigid-body
 * modes), and two AMG set-ups for non-symmetric indefinite tangents:
 * gamg-ns (FGMRES(100), GAMG on the symmetrised graph, GMRES(4)+SOR level
 * smoothers in place of Chebyshev-Jacobi, which needs a positive spectrum)
 * and boomeramg-ns (GMRES(100), BoomerAMG with nodal (6-DOF) coarsening,
 * HMIS, ext+i interpolation, strong threshold 0.5, l1-scaled Jacobi
 * relaxation, which stays finite on negative or small diagonals), and,
 * on the softening problems only, split preconditioning
 * (ldpmp_linsolve_factor_pc): GMRES on the tangent with GAMG or BoomerAMG
 * built on a symmetric positive definite matrix, the secant tangent of the
 * same state (gamg-secant, boomeramg-secant) or the elastic tangent
 * (gamg-elastic, boomeramg-elastic; what pc = gamg-spd keeps is the last
 * tangent CG converged on). Every
 * Krylov solve to |r| <= 1e-8 |b| on the unpreconditioned residual, at
 * most LDPMP_BENCH_PETSC_MAXIT (default 300) iterations; the true
 * residual |Kx - b| / |b| is recomputed here and printed, and |b| with
 * each problem (for the residual a failed solve stopped at).
 *
 * Each solver runs in its own child process (fork), so that PETSc options
 * of one do not reach the next, a crash or an out-of-memory stop ends only
 * that case, and its peak memory is its own: peak_MiB is the child's
 * high-water resident set (VmHWM, reset through /proc/self/clear_refs when
 * the child starts, after PETSc's start-up and malloc_trim) minus its
 * resident set then (the mesh and the matrix it shares with the parent,
 * the libraries); held_MiB is what the solver holds
 * after its solve (malloc'd bytes with the solver alive minus before it:
 * factors, AMG hierarchy, Krylov vectors, PETSc's copy of the matrix).
 * LDPMP_BENCH_MEM_GIB caps each child's address space (setrlimit): a case
 * that needs more fails as out of memory instead of pushing the machine
 * into swap. PETSc and MPI start-up (startup_s) is timed apart from the
 * set-up (symbolic + numeric factorisation, or the AMG hierarchy).
 *
 * Times: wall (_s) and CPU time of the process (_cpu_s: run with
 * OMP_NUM_THREADS=OPENBLAS_NUM_THREADS=1; on a shared machine the CPU time
 * is the cost, the wall time depends on the other jobs).
 * The ratio printed is the CPU time of (setup + solve) against the
 * baseline measured in
 * the same run: CHOLMOD (elastic), UMFPACK (softening, band: CHOLMOD
 * refuses an indefinite matrix), else the first of MUMPS LU or the first
 * solver that succeeded. UMFPACK is skipped above LDPMP_BENCH_UMFPACK_MAX
 * unknowns (default 100000). Output: CSV lines "csv,..." and a summary. */
#define _GNU_SOURCE /* mallinfo2 */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ldpmp/geometry.h"
#include "ldpmp/lattice.h"
#include "ldpmp/linsolve.h"

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* bytes held by malloc (arena and mmap'd blocks): the solver's own
   memory is the difference with the solver alive (PETSc, MUMPS, hypre and
   SuiteSparse all allocate through malloc); resident-set differences are
   useless here, freed heap is reused without returning to the system */
static double cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double heap_mib(void) {
  struct mallinfo2 m = mallinfo2();
  return (double)(m.uordblks + m.hblkhd) / 1048576.0;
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
  m->friction = LDPMP_MATERIAL_FRICTION_LINEAR;
  const char *bad;
  ldpmp_material_finalize(m, &bad);
}

static ldpmp_mesh *mesh_of(double edge) {
  ldpmp_specimen sp;
  memset(&sp, 0, sizeof sp);
  sp.shape = LDPMP_SPECIMEN_BOX;
  sp.size[0] = sp.size[1] = sp.size[2] = edge;
  ldpmp_particles_options po;
  ldpmp_particles_options_defaults(&po);
  po.d_min = 2.0e-3;
  po.d_max = 4.0e-3;
  po.volume_fraction = 0.35;
  po.allow_shortfall = 1;
  po.seed = 1;
  ldpmp_mesh *m = NULL;
  if (ldpmp_geometry_generate(&sp, &po, &m, NULL)) {
    fprintf(stderr, "bench_petsc: %s\n", ldpmp_error_message());
  }
  return m;
}

/* the reduced system: DOFs of the nodes above the bottom face */
typedef struct {
  size_t n;
  int *cp, *ri;
  double *kv, *b, *x;
  long *dof;
  int *src;          /* per reduced entry: its position in the lattice's */
  double *pv[3];     /* preconditioner matrices (NULL: not made): [1] the
                        secant tangent at the same state, [2] the elastic
                        tangent */
} reduced;

static void reduced_free(reduced *r) {
  free(r->cp);
  free(r->ri);
  free(r->kv);
  free(r->b);
  free(r->x);
  free(r->dof);
  free(r->src);
  free(r->pv[1]);
  free(r->pv[2]);
}

/* rhs: the Newton residual -f at the free DOFs (f = the lattice's internal
   forces at the stretched state, no external load: the out-of-balance
   force of the affine field, on the surface nodes for the elastic
   problem, throughout the damaged zone for the softening ones) */
static void reduce(const ldpmp_mesh *M, size_t nd, const int *cp,
                   const int *ri, const double *kv, const double *f,
                   reduced *r) {
  long *red = malloc(nd * sizeof(long));
  r->n = 0;
  for (size_t d = 0; d < nd; d++) {
    red[d] = M->node_x[3 * (d / 6) + 2] < 1e-9 ? -1 : (long)r->n++;
  }
  r->dof = malloc(r->n * sizeof(long));
  r->cp = calloc(r->n + 1, sizeof(int));
  r->ri = malloc((size_t)cp[nd] * sizeof(int));
  r->kv = malloc((size_t)cp[nd] * sizeof(double));
  r->src = malloc((size_t)cp[nd] * sizeof(int));
  r->pv[0] = r->pv[1] = r->pv[2] = NULL;
  r->b = malloc(r->n * sizeof(double));
  r->x = malloc(r->n * sizeof(double));
  int q = 0;
  for (size_t j = 0; j < nd; j++) {
    if (red[j] < 0) {
      continue;
    }
    r->dof[red[j]] = (long)j;
    for (int p = cp[j]; p < cp[j + 1]; p++) {
      if (red[ri[p]] >= 0) {
        r->ri[q] = (int)red[ri[p]];
        r->src[q] = p;
        r->kv[q++] = kv[p];
      }
    }
    r->cp[red[j] + 1] = q;
  }
  for (size_t i = 0; i < r->n; i++) {
    r->b[i] = -f[r->dof[i]];
  }
  free(red);
}

typedef struct {
  const char *label;
  ldpmp_linsolve_backend backend;
  ldpmp_linsolve_kind kind;
  const char *ksp, *pc, *options;
  int pmat; /* 0: preconditioner of the tangent itself; 1: of the secant
               tangent at the same state, 2: of the elastic tangent
               (ldpmp_linsolve_factor_pc) */
} solver_case;

typedef struct {
  int rc, died;
  double startup_s, setup_s, solve_s, setup_cpu, solve_cpu;
  double held_mib, peak_mib, res;
  long its;
  char why[240];
} result;

/* a field of /proc/self/status in MiB (VmRSS, VmHWM), -1: unknown */
static double status_mib(const char *key) {
  char line[256];
  double kib = -1.0;
  size_t k = strlen(key);
  FILE *f = fopen("/proc/self/status", "r");
  while (f && fgets(line, sizeof line, f)) {
    if (strncmp(line, key, k) == 0 && line[k] == ':') {
      kib = atof(line + k + 1);
      break;
    }
  }
  if (f) {
    fclose(f);
  }
  return kib < 0 ? -1.0 : kib / 1024.0;
}

/* resets the high-water resident set to the current one (Linux >= 4.0) */
static void reset_peak(void) {
  FILE *f = fopen("/proc/self/clear_refs", "w");
  if (f) {
    fputs("5", f);
    fclose(f);
  }
}

/* Krylov iterations allowed (LDPMP_BENCH_PETSC_MAXIT, default 300) */
static int max_iterations(void) {
  const char *s = getenv("LDPMP_BENCH_PETSC_MAXIT");
  return s && atoi(s) > 0 ? atoi(s) : 300;
}

/* tiny PETSc solve: PetscInitialize and MPI start-up outside the timing */
static double petsc_startup(void) {
  int cp[2] = {0, 1}, ri[1] = {0};
  double one = 1.0, b = 1.0, x = 0.0;
  ldpmp_linsolve_config cfg;
  ldpmp_linsolve_config_defaults(&cfg);
  cfg.backend = LDPMP_LINSOLVE_BACKEND_PETSC;
  cfg.n = 1;
  cfg.colptr = cp;
  cfg.rowind = ri;
  ldpmp_linsolve_petsc_options po;
  ldpmp_linsolve_petsc_options_defaults(&po);
  snprintf(po.pc, sizeof po.pc, "none");
  cfg.backend_options = &po;
  ldpmp_linsolve *ls = NULL;
  double t0 = wall();
  if (!ldpmp_linsolve_create_from(NULL, &cfg, &ls) &&
      !ldpmp_linsolve_factor(ls, &one)) {
    ldpmp_linsolve_solve(ls, &b, &x);
  }
  ldpmp_linsolve_destroy(&ls);
  return wall() - t0;
}

static result run_case(const solver_case *c, const ldpmp_mesh *M,
                       reduced *r) {
  result out;
  memset(&out, 0, sizeof out);
  if (c->backend == LDPMP_LINSOLVE_BACKEND_PETSC) {
    out.startup_s = petsc_startup();
  }
  /* peak: the high-water resident set past the resident set here (the
     mesh and the matrix shared with the parent, the libraries loaded);
     free heap goes back to the system first so that the solver's memory
     is new pages */
  malloc_trim(0);
  reset_peak();
  double base_mib = status_mib("VmRSS");
  ldpmp_linsolve_config cfg;
  ldpmp_linsolve_config_defaults(&cfg);
  cfg.backend = c->backend;
  cfg.kind = c->kind;
  cfg.n = r->n;
  cfg.colptr = r->cp;
  cfg.rowind = r->ri;
  cfg.block_count = M->node_count;
  cfg.block_dof = r->dof;
  cfg.block_xyz = M->node_x;
  ldpmp_linsolve_petsc_options po;
  ldpmp_linsolve_petsc_options_defaults(&po);
  if (c->ksp) {
    snprintf(po.ksp, sizeof po.ksp, "%s", c->ksp);
    snprintf(po.pc, sizeof po.pc, "%s", c->pc);
  }
  if (c->options) {
    snprintf(po.options, sizeof po.options, "%s", c->options);
  }
  po.rtol = 1e-8;
  po.max_iterations = max_iterations();
  cfg.backend_options = &po;
  double m0 = heap_mib();
  ldpmp_linsolve *ls = NULL;
  double t0 = wall(), c0 = cpu();
  out.rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
  out.rc = out.rc ? out.rc
                  : ldpmp_linsolve_factor_pc(ls, r->kv, r->pv[c->pmat]);
  double t1 = wall(), c1 = cpu();
  out.rc = out.rc ? out.rc : ldpmp_linsolve_solve(ls, r->b, r->x);
  double t2 = wall(), c2 = cpu();
  out.setup_cpu = c1 - c0;
  out.solve_cpu = c2 - c1;
  out.held_mib = heap_mib() - m0;
  out.setup_s = t1 - t0;
  out.solve_s = t2 - t1;
  if (ls) {
    ldpmp_linsolve_stats st;
    ldpmp_linsolve_get_stats(ls, &st);
    out.its = st.iterations;
  }
  if (out.rc) {
    snprintf(out.why, sizeof out.why, "%s", ldpmp_error_message());
  } else {
    double rn = 0.0, bn = 0.0;
    double *y = calloc(r->n, sizeof(double));
    for (size_t j = 0; j < r->n; j++) {
      for (int p = r->cp[j]; p < r->cp[j + 1]; p++) {
        y[r->ri[p]] += r->kv[p] * r->x[j];
      }
    }
    for (size_t i = 0; i < r->n; i++) {
      rn += (y[i] - r->b[i]) * (y[i] - r->b[i]);
      bn += r->b[i] * r->b[i];
    }
    out.res = sqrt(rn / bn);
    free(y);
  }
  out.peak_mib = status_mib("VmHWM") - base_mib;
  ldpmp_linsolve_destroy(&ls);
  return out;
}

/* the case in a child process: its own PETSc options database, its own
   failure, its own peak memory */
static result run_forked(const solver_case *c, const ldpmp_mesh *M,
                         reduced *r) {
  result out;
  memset(&out, 0, sizeof out);
  int fd[2];
  if (pipe(fd)) {
    out.rc = -1;
    snprintf(out.why, sizeof out.why, "pipe failed");
    return out;
  }
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const char *cap = getenv("LDPMP_BENCH_MEM_GIB");
    if (cap && atof(cap) > 0) {
      struct rlimit rl;
      rl.rlim_cur = rl.rlim_max = (rlim_t)(atof(cap) * 1073741824.0);
      setrlimit(RLIMIT_AS, &rl);
    }
    /* peak: the child's high-water resident set past its resident set
       here (the mesh and the matrix it shares with the parent) */
    result res = run_case(c, M, r);
    ssize_t w = write(fd[1], &res, sizeof res);
    fflush(stdout);
    _exit(w == (ssize_t)sizeof res ? 0 : 1);
  }
  close(fd[1]);
  ssize_t got = 0;
  if (pid > 0) {
    char *dst = (char *)&out;
    while (got < (ssize_t)sizeof out) {
      ssize_t k = read(fd[0], dst + got, sizeof out - (size_t)got);
      if (k <= 0) {
        break;
      }
      got += k;
    }
  }
  close(fd[0]);
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0 ||
      got != (ssize_t)sizeof out) {
    memset(&out, 0, sizeof out);
    out.rc = -1;
    out.died = 1;
    snprintf(out.why, sizeof out.why, "the solver's process %s %d",
             WIFSIGNALED(status) ? "was killed by signal" : "exited with",
             WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
  }
  return out;
}

/* the nodes' displacement of a problem: uz(z) piecewise linear */
static void stretch(const ldpmp_mesh *M, const ldpmp_material *mat,
                    int problem, double edge, double *u) {
  double et = mat->f_t / mat->E;
  double w = 8.0e-3, z0 = 0.5 * (edge - w), z1 = z0 + w;
  for (size_t a = 0; a < M->node_count; a++) {
    double z = M->node_x[3 * a + 2], uz;
    if (problem == 0) {
      uz = 1e-4 * z;
    } else if (problem == 1) {
      uz = 1.5 * et * z;
    } else {
      double lo = z < z0 ? z : z0, mid = z < z0 ? 0 : (z < z1 ? z : z1) - z0;
      double hi = z > z1 ? z - z1 : 0;
      uz = 0.8 * et * (lo + hi) + 3.0 * et * mid;
    }
    u[6 * a + 2] = uz;
  }
}

static int listed(const char *env, const char *def, const char *name) {
  const char *s = getenv(env) ? getenv(env) : def;
  size_t k = strlen(name);
  for (const char *p = s; (p = strstr(p, name)) != NULL; p += k) {
    int left = p == s || p[-1] == ' ' || p[-1] == ',';
    int right = p[k] == '\0' || p[k] == ' ' || p[k] == ',';
    if (left && right) {
      return 1;
    }
  }
  return 0;
}

#define GAMG_NS                                                              \
  "-ksp_type fgmres -ksp_gmres_restart 100 -pc_gamg_sym_graph true "        \
  "-mg_levels_ksp_type gmres -mg_levels_ksp_max_it 4 "                      \
  "-mg_levels_pc_type sor"
#define HYPRE_NS                                                             \
  "-ksp_gmres_restart 100 -pc_hypre_boomeramg_nodal_coarsen 6 "             \
  "-pc_hypre_boomeramg_coarsen_type HMIS "                                  \
  "-pc_hypre_boomeramg_interp_type ext+i "                                  \
  "-pc_hypre_boomeramg_strong_threshold 0.5 "                               \
  "-pc_hypre_boomeramg_relax_type_all l1scaled-Jacobi"

int main(int argc, char **argv) {
  ldpmp_log_set_level(LDPMP_LOG_WARN);
  ldpmp_material mat;
  material(&mat);
  double edges[8];
  int ne = 0;
  for (int i = 1; i < argc && ne < 8; i++) {
    edges[ne++] = 1e-3 * atof(argv[i]);
  }
  if (ne == 0) {
    const char *s = getenv("LDPMP_BENCH_PETSC_EDGES");
    s = s ? s : getenv("LDPMP_BENCH_LARGE") ? "65 103" : "30";
    char *end;
    for (double v = strtod(s, &end); end != s && ne < 8;
         s = end, v = strtod(s, &end)) {
      edges[ne++] = 1e-3 * v;
    }
  }
  size_t umf_max = getenv("LDPMP_BENCH_UMFPACK_MAX")
                       ? (size_t)atol(getenv("LDPMP_BENCH_UMFPACK_MAX"))
                       : 100000;
  const solver_case cases[] = {
      {"cholmod", LDPMP_LINSOLVE_BACKEND_SUITESPARSE, LDPMP_LINSOLVE_CHOLMOD,
       NULL, NULL, NULL, 0},
      {"umfpack", LDPMP_LINSOLVE_BACKEND_SUITESPARSE, LDPMP_LINSOLVE_UMFPACK,
       NULL, NULL, NULL, 0},
      {"mumps-lu", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO, "gmres",
       "mumps", NULL, 0},
      {"mumps-cholesky", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "mumps", "-pc_type cholesky", 0},
      {"gamg-cg", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO, "cg",
       "gamg", NULL, 0},
      {"gamg-gmres", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "gamg", NULL, 0},
      {"gamg-ns", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO, "gmres",
       "gamg", GAMG_NS, 0},
      {"boomeramg-cg", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO, "cg",
       "hypre", NULL, 0},
      {"boomeramg-gmres", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "hypre", NULL, 0},
      {"boomeramg-ns", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "hypre", HYPRE_NS, 0},
      /* GMRES on the tangent, the AMG built on an SPD matrix (softening
         problems only): the secant tangent of the same state, or the
         elastic tangent (what pc = auto keeps: the last tangent CG
         converged on) */
      {"gamg-secant", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "gamg", NULL, 1},
      {"gamg-elastic", LDPMP_LINSOLVE_BACKEND_PETSC, LDPMP_LINSOLVE_AUTO,
       "gmres", "gamg", NULL, 2},
      {"boomeramg-secant", LDPMP_LINSOLVE_BACKEND_PETSC,
       LDPMP_LINSOLVE_AUTO, "gmres", "hypre", NULL, 1},
      {"boomeramg-elastic", LDPMP_LINSOLVE_BACKEND_PETSC,
       LDPMP_LINSOLVE_AUTO, "gmres", "hypre", NULL, 2}};
  const int ncase = (int)(sizeof cases / sizeof cases[0]);
  const char *problems[] = {"elastic", "softening", "band"};
  if (!ldpmp_linsolve_petsc_ops()) {
    printf("# bench_petsc: ldpmp built without PETSc: SuiteSparse only\n");
  }
  printf("# every Krylov solve to |r| <= 1e-8 |b| (unpreconditioned), "
         "at most %d iterations\n", max_iterations());
  printf("csv,problem,particles,unknowns,nnz,solver,startup_s,setup_s,"
         "solve_s,setup_cpu_s,solve_cpu_s,iterations,true_rel_residual,"
         "held_MiB,"
         "held_bytes_per_unknown,peak_MiB,peak_bytes_per_unknown,"
         "time_ratio_vs_baseline,baseline\n");
  for (int e = 0; e < ne; e++) {
    ldpmp_mesh *M = mesh_of(edges[e]);
    if (!M) {
      continue;
    }
    size_t particles = 0;
    for (size_t a = 0; a < M->node_count; a++) {
      particles += M->node_kind[a] == LDPMP_NODE_PARTICLE;
    }
    for (int problem = 0; problem < 3; problem++) {
      const char *pname = problems[problem];
      if (!listed("LDPMP_BENCH_PETSC_PROBLEMS", "elastic softening band",
                  pname)) {
        continue;
      }
      ldpmp_lattice *L = NULL;
      if (ldpmp_lattice_create(M, &mat, NULL, &L)) {
        fprintf(stderr, "bench_petsc: %s\n", ldpmp_error_message());
        break;
      }
      size_t nd;
      const int *cp, *ri;
      ldpmp_lattice_pattern(L, &nd, &cp, &ri);
      double *u = calloc(nd, sizeof(double)), *f = calloc(nd, sizeof(double));
      double *kv = calloc((size_t)cp[nd], sizeof(double));
      stretch(M, &mat, problem, edges[e], u);
      ldpmp_lattice_evaluate(L, u, 0.0, LDPMP_LATTICE_TANGENT_DIFFERENCED, f,
                             kv, NULL);
      reduced r;
      reduce(M, nd, cp, ri, kv, f, &r);
      int want[3] = {0, 0, 0};
      for (int k = 0; k < ncase && problem > 0; k++) {
        want[cases[k].pmat] |=
            listed("LDPMP_BENCH_PETSC_SOLVERS", cases[k].label,
                   cases[k].label);
      }
      for (int w = 1; w < 3; w++) {
        if (!want[w]) {
          continue;
        }
        /* the secant tangent at the stretched state, or the elastic one
           (zero displacement) */
        if (w == 2) {
          memset(u, 0, nd * sizeof(double));
        }
        ldpmp_lattice_evaluate(L, u, 0.0, LDPMP_LATTICE_TANGENT_LAW, f, kv,
                               NULL);
        size_t q = (size_t)r.cp[r.n];
        r.pv[w] = malloc((q + 1) * sizeof(double));
        for (size_t p = 0; p < q; p++) {
          r.pv[w][p] = kv[r.src[p]];
        }
      }
      free(u);
      free(f);
      free(kv);
      ldpmp_lattice_destroy(&L);
      double base = NAN;
      const char *base_name = "none";
      for (int k = 0; k < ncase; k++) {
        const solver_case *c = &cases[k];
        if (!listed("LDPMP_BENCH_PETSC_SOLVERS", c->label, c->label) ||
            (c->backend == LDPMP_LINSOLVE_BACKEND_PETSC &&
             !ldpmp_linsolve_petsc_ops())) {
          continue;
        }
        char pl[64];
        snprintf(pl, sizeof pl, "%s:%s", pname, c->label);
        if (listed("LDPMP_BENCH_PETSC_SKIP", "", pl)) {
          continue;
        }
        if ((problem > 0 && !r.pv[c->pmat] && c->pmat) ||
            (problem == 0 && c->pmat)) {
          continue; /* SPD preconditioner matrices: softening only */
        }
        if (problem > 0 && c->options && strstr(c->options, "cholesky")) {
          continue; /* reads one triangle: not for a non-symmetric K */
        }
        if (c->kind == LDPMP_LINSOLVE_UMFPACK && r.n > umf_max) {
          printf("# %s: umfpack skipped (%zu > LDPMP_BENCH_UMFPACK_MAX)\n",
                 pname, r.n);
          continue;
        }
        /* CHOLMOD, MUMPS Cholesky and CG need an SPD matrix: on the
           softening tangents they run to show that they refuse it */
        result res = run_forked(c, M, &r);
        double t = res.setup_cpu + res.solve_cpu;
        /* baseline: CHOLMOD (elastic), UMFPACK (softening, band); else
           MUMPS LU; else the first solver that succeeded */
        int pref = problem == 0 ? c->kind == LDPMP_LINSOLVE_CHOLMOD
                                : c->kind == LDPMP_LINSOLVE_UMFPACK;
        int second = !strcmp(c->label, "mumps-lu");
        if (!res.rc && (pref || isnan(base) ||
                        (second && strcmp(base_name, "cholmod") &&
                         strcmp(base_name, "umfpack")))) {
          base = t;
          base_name = c->label;
        }
        if (res.rc) {
          printf("# %s %s failed: %s\n", pname, c->label, res.why);
        }
        printf("csv,%s,%zu,%zu,%d,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%ld,%.1e,%.1f,"
               "%.0f,%.1f,%.0f,%.3f,%s%s\n",
               pname, particles, r.n, r.cp[r.n], c->label, res.startup_s,
               res.setup_s, res.solve_s, res.setup_cpu, res.solve_cpu,
               res.its, res.rc ? NAN : res.res,
               res.held_mib, res.held_mib * 1048576.0 / (double)r.n,
               res.peak_mib, res.peak_mib * 1048576.0 / (double)r.n,
               res.rc ? NAN : t / base, base_name, res.rc ? ",FAILED" : "");
        fflush(stdout);
      }
      double bn = 0.0;
      for (size_t i = 0; i < r.n; i++) {
        bn += r.b[i] * r.b[i];
      }
      printf("# %s, %zu particles, %zu unknowns, |b| = %.3e N: ratio = CPU "
             "time of (setup + solve) / %s's in this run\n",
             pname, particles, r.n, sqrt(bn), base_name);
      reduced_free(&r);
    }
    ldpmp_mesh_destroy(&M);
  }
  return 0;
}
