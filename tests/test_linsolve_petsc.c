/* Linear solvers through the operation table: the rigid-body modes (a free
 * lattice's tangent maps them to zero), and, when ldpmp is built with
 * PETSc, the PETSc backend (GAMG-CG, BoomerAMG, MUMPS) against CHOLMOD on
 * one reduced lattice system, CG's switch to GMRES on an indefinite matrix,
 * and a Krylov solve that does not converge reported as LDPMP_ECONVERGE;
 * the rule of pc = "auto" against the table of docs/formulation.md
 * ("Benchmark of the PETSc backend") and its switch from GAMG-CG to
 * MUMPS-GMRES on an indefinite matrix.
 * Without PETSc: selecting the backend is LDPMP_EINVAL. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/lattice.h"
#include "ldpmp/linsolve.h"
#include "mesh_util.h"
#include "tap.h"

/* docs/formulation.md, "Benchmark of the PETSc backend": the measured best
   preconditioner for an SPD (elastic) tangent and for a softening one */
#define DOC_PC_SPD "gamg"
#define DOC_PC_SOFTENING "mumps"
/* the shift that makes K - s I indefinite for the gamg-spd case */
#define SPD_SHIFT 0.1

static void kmul(size_t n, const int *cp, const int *ri, const double *v,
                 const double *x, double *y) {
  memset(y, 0, n * sizeof(double));
  for (size_t j = 0; j < n; j++) {
    for (int p = cp[j]; p < cp[j + 1]; p++) {
      y[ri[p]] += v[p] * x[j];
    }
  }
}

static double maxabs(size_t n, const double *x) {
  double m = 0.0;
  for (size_t i = 0; i < n; i++) {
    m = fmax(m, fabs(x[i]));
  }
  return m;
}

/* the reduced system: the lattice's DOFs without nodes 0..2 (fixed) */
typedef struct {
  size_t n;
  int *cp, *ri;
  double *kv;
  long *dof; /* per unknown: its lattice DOF */
} reduced;

static void reduce(size_t nd, const int *cp, const int *ri, const double *kv,
                   size_t nfix, reduced *r) {
  long *red = malloc(nd * sizeof(long));
  r->n = nd - nfix;
  r->dof = malloc(r->n * sizeof(long));
  r->cp = calloc(r->n + 1, sizeof(int));
  r->ri = malloc((size_t)cp[nd] * sizeof(int));
  r->kv = malloc((size_t)cp[nd] * sizeof(double));
  for (size_t d = 0; d < nd; d++) {
    red[d] = d < nfix ? -1 : (long)(d - nfix);
    if (d >= nfix) {
      r->dof[d - nfix] = (long)d;
    }
  }
  int q = 0;
  for (size_t j = nfix; j < nd; j++) {
    for (int p = cp[j]; p < cp[j + 1]; p++) {
      if (red[ri[p]] >= 0) {
        r->ri[q] = (int)red[ri[p]];
        r->kv[q++] = kv[p];
      }
    }
    r->cp[j - nfix + 1] = q;
  }
  free(red);
}

/* Under AddressSanitizer: full stacks, so that tests/fuzz/lsan.supp can
   recognise OpenMPI's own allocations (its libraries have no frame
   pointers); ASAN_OPTIONS from the environment still apply on top. */
const char *__asan_default_options(void);
const char *__asan_default_options(void) { return "fast_unwind_on_malloc=0"; }

/* ks = K - frac * mean|diag(K)| I (a malloc'd copy of r's values) */
static double *shifted(const reduced *r, double frac) {
  double *ks = malloc(((size_t)r->cp[r->n] + 1) * sizeof(double));
  double dmean = 0.0;
  for (size_t j = 0; j < r->n; j++) {
    for (int p = r->cp[j]; p < r->cp[j + 1]; p++) {
      dmean += r->ri[p] == (int)j ? fabs(r->kv[p]) / (double)r->n : 0.0;
    }
  }
  for (size_t j = 0; j < r->n; j++) {
    for (int p = r->cp[j]; p < r->cp[j + 1]; p++) {
      ks[p] = r->kv[p] - (r->ri[p] == (int)j ? frac * dmean : 0.0);
    }
  }
  return ks;
}

/* the largest |K x - b| relative to the largest |b| */
static double rel_residual(const reduced *r, const double *k, const double *x,
                           const double *b, double *y) {
  kmul(r->n, r->cp, r->ri, k, x, y);
  double res = 0.0;
  for (size_t i = 0; i < r->n; i++) {
    res = fmax(res, fabs(y[i] - b[i]));
  }
  return res / maxabs(r->n, b);
}

int main(void) {
  /* OpenMPI's components stay loaded, so that their frames have names */
  setenv("OMPI_MCA_mca_base_component_disable_dlclose", "1", 0);
  tap_plan(14);
  /* the policy is built with or without PETSc */
  tap_ok(strcmp(ldpmp_linsolve_petsc_auto_pc(3000, 1), DOC_PC_SPD) == 0 &&
             strcmp(ldpmp_linsolve_petsc_auto_pc(1000000, 1), DOC_PC_SPD) ==
                 0,
         "pc auto rule: SPD tangent -> %s at 3k and 1M unknowns", DOC_PC_SPD);
  tap_ok(strcmp(ldpmp_linsolve_petsc_auto_pc(3000, 0), DOC_PC_SOFTENING) ==
                 0 &&
             strcmp(ldpmp_linsolve_petsc_auto_pc(1000000, 0),
                    DOC_PC_SOFTENING) == 0,
         "pc auto rule: not SPD -> %s at 3k and 1M unknowns",
         DOC_PC_SOFTENING);
  ldpmp_mesh *M = test_box_mesh(0.010, 0.010, 0.012, 3.0e-3, 5);
  if (!tap_ok(M != NULL, "mesh generated")) {
    return tap_done();
  }
  ldpmp_material mat;
  test_chain_material(&mat, 0.3);
  ldpmp_lattice *L = NULL;
  ldpmp_lattice_create(M, &mat, NULL, &L);
  size_t nd_pattern;
  const int *cp, *ri;
  ldpmp_lattice_pattern(L, &nd_pattern, &cp, &ri);
  /* the reduced system below fixes nodes 0..2 (18 DOFs); nd is a copy
     whose address is not taken, so that the compiler keeps nd > 18 */
  const size_t nd = nd_pattern;
  if (nd <= 18) {
    tap_diag("lattice of %zu DOFs, not more than the 18 fixed ones", nd);
    ldpmp_lattice_destroy(&L);
    ldpmp_mesh_destroy(&M);
    return 1;
  }
  double *kv = calloc((size_t)cp[nd], sizeof(double));
  double *u = calloc(nd, sizeof(double)), *f = calloc(nd, sizeof(double));
  double *y = calloc(nd, sizeof(double));
  ldpmp_lattice_evaluate(L, u, 0.0, LDPMP_LATTICE_TANGENT_LAW, f, kv, NULL);
  size_t nb = M->node_count;
  printf("# %zu nodes, %zu unknowns, %d nonzeros\n", nb, nd, cp[nd]);

  /* ---- rigid-body modes: K m = 0 for the free lattice, |K m| relative to
     |K| |m| at rounding level (a wrong sign of the rotation coupling
     gives O(1)) */
  double *modes = malloc(36 * nb * sizeof(double));
  ldpmp_linsolve_rigid_body_modes(nb, M->node_x, modes);
  double kmax = maxabs((size_t)cp[nd], kv), worst = 0.0;
  for (int m = 0; m < 6; m++) {
    const double *v = modes + (size_t)m * nd;
    kmul(nd, cp, ri, kv, v, y);
    worst = fmax(worst, maxabs(nd, y) / (kmax * maxabs(nd, v)));
  }
  tap_ok(worst < 1e-10, "K maps the six rigid-body modes to zero (worst "
                        "|K m| / (|K| |m|) = %.2e)", worst);

  /* ---- the reduced system and CHOLMOD's solution */
  reduced r;
  reduce(nd, cp, ri, kv, 18, &r);
  double *b = calloc(r.n, sizeof(double)), *x0 = calloc(r.n, sizeof(double));
  double *x = calloc(r.n, sizeof(double)), *yr = calloc(r.n, sizeof(double));
  for (size_t i = 0; i < r.n; i++) {
    b[i] = 1e3 * sin(0.37 * (double)i);
  }
  ldpmp_linsolve *ls = NULL;
  int ok = ldpmp_linsolve_create(LDPMP_LINSOLVE_CHOLMOD, r.n, r.cp, r.ri,
                                 &ls) == 0 &&
           ldpmp_linsolve_factor(ls, r.kv) == 0 &&
           ldpmp_linsolve_solve(ls, b, x0) == 0;
  ldpmp_linsolve_destroy(&ls);
  tap_ok(ok, "CHOLMOD solves the reduced system (%zu unknowns)", r.n);

  ldpmp_linsolve_config cfg;
  ldpmp_linsolve_config_defaults(&cfg);
  cfg.backend = LDPMP_LINSOLVE_BACKEND_PETSC;
  cfg.n = r.n;
  cfg.colptr = r.cp;
  cfg.rowind = r.ri;
  cfg.block_count = nb;
  cfg.block_dof = r.dof;
  cfg.block_xyz = M->node_x;
  ldpmp_linsolve_petsc_options po;
  ldpmp_linsolve_petsc_options_defaults(&po);
  cfg.backend_options = &po;
  if (!ldpmp_linsolve_petsc_ops()) {
    int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
    tap_ok(rc == LDPMP_EINVAL && ls == NULL,
           "built without PETSc: the petsc backend is refused (%s)",
           ldpmp_error_message());
    for (int k = 0; k < 6; k++) {
      tap_ok(1, "# SKIP no PETSc in this build");
    }
  } else {
    /* each preconditioner at rtol 1e-10: the residual |K x - b| <= 1e-10
       |b| is what the KSP promises (checked here by our own product), and
       x agrees with CHOLMOD to cond(K) * rtol (measured cond of this
       lattice with fixed nodes: ~1e4, so 1e-6 leaves margin) */
    const char *pcs[3] = {"gamg", "hypre", "mumps"};
    for (int k = 0; k < 3; k++) {
      snprintf(po.pc, sizeof po.pc, "%s", pcs[k]);
      po.rtol = 1e-10;
      ldpmp_linsolve_stats st = {0};
      int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
      rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv);
      rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv); /* second setup */
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st);
      }
      ldpmp_linsolve_destroy(&ls);
      kmul(r.n, r.cp, r.ri, r.kv, x, yr);
      double res = 0.0, dx = 0.0;
      for (size_t i = 0; i < r.n; i++) {
        res = fmax(res, fabs(yr[i] - b[i]));
        dx = fmax(dx, fabs(x[i] - x0[i]));
      }
      double rres = res / maxabs(r.n, b), rdx = dx / maxabs(r.n, x0);
      tap_ok(rc == 0 && rres < 1e-9 && rdx < 1e-6 && st.factorizations == 2,
             "petsc %s: |Kx-b|/|b| = %.1e, |x - x_cholmod|/|x| = %.1e, %ld "
             "iterations (%s)", pcs[k], rres, rdx, st.iterations,
             rc ? ldpmp_error_message() : "ok");
    }
    /* pc = auto (the default) on K: GAMG with CG, iterations > 1 */
    ldpmp_linsolve_petsc_options_defaults(&po);
    po.rtol = 1e-10;
    {
      ldpmp_linsolve_stats st = {0};
      int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
      rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv);
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st);
      }
      ldpmp_linsolve_destroy(&ls);
      double dx = 0.0;
      for (size_t i = 0; i < r.n; i++) {
        dx = fmax(dx, fabs(x[i] - x0[i]));
      }
      tap_ok(rc == 0 && st.iterations > 1 && dx < 1e-6 * maxabs(r.n, x0),
             "pc auto on K: an iterative solve (%ld iterations), |x - "
             "x_cholmod|/|x| = %.1e (%s)", st.iterations,
             dx / maxabs(r.n, x0), rc ? ldpmp_error_message() : "ok");
    }
    /* pc = auto on K - s I, s = half the mean diagonal: symmetric and
       indefinite (many negative eigenvalues, as a softening tangent has
       some): CG with GAMG fails on it, the solver moves to GMRES with
       MUMPS LU; the residual is recomputed here */
    {
      double *ks = shifted(&r, 0.5);
      ldpmp_linsolve_stats st = {0};
      int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
      rc = rc ? rc : ldpmp_linsolve_factor(ls, ks);
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st);
      }
      ldpmp_linsolve_destroy(&ls);
      double res = rel_residual(&r, ks, x, b, yr);
      tap_ok(rc == 0 && res < 1e-9 && st.factorizations == 2,
             "pc auto on an indefinite K - s I: GAMG-CG fails, MUMPS "
             "solves it (|Kx-b|/|b| = %.1e, %ld setups) (%s)", res,
             st.factorizations, rc ? ldpmp_error_message() : "ok");
      free(ks);
    }
    /* split preconditioning (ldpmp_linsolve_factor_pc): GMRES on K with
       the AMG built on P = K converges as GAMG on K does */
    {
      ldpmp_linsolve_petsc_options_defaults(&po);
      snprintf(po.ksp, sizeof po.ksp, "gmres");
      snprintf(po.pc, sizeof po.pc, "gamg");
      po.rtol = 1e-10;
      ldpmp_linsolve_stats st = {0};
      int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
      rc = rc ? rc : ldpmp_linsolve_factor_pc(ls, r.kv, r.kv);
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st);
      }
      ldpmp_linsolve_destroy(&ls);
      double dx = 0.0;
      for (size_t i = 0; i < r.n; i++) {
        dx = fmax(dx, fabs(x[i] - x0[i]));
      }
      tap_ok(rc == 0 && st.iterations > 1 && st.iterations < 100 &&
                 dx < 1e-6 * maxabs(r.n, x0),
             "factor_pc(K, K): GMRES with the AMG of P, %ld iterations, "
             "|x - x_cholmod|/|x| = %.1e (%s)", st.iterations,
             dx / maxabs(r.n, x0), rc ? ldpmp_error_message() : "ok");
    }
    /* pc = gamg-spd: GAMG-CG on K (converges: K is kept), then K - s I
       with s = 0.1 of the mean diagonal (indefinite: CG fails); GMRES
       with the AMG of the kept K does not converge on it in 200
       iterations (nor with s = 0.01 or 0.002), so MUMPS takes over and
       solves it: four set-ups (GAMG of K, GAMG of K - s I, the AMG of the
       kept K, MUMPS). The residual is recomputed here */
    {
      ldpmp_linsolve_petsc_options_defaults(&po);
      snprintf(po.pc, sizeof po.pc, "gamg-spd");
      po.rtol = 1e-10;
      double *ks = shifted(&r, SPD_SHIFT);
      ldpmp_linsolve_stats st0 = {0}, st = {0};
      int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
      rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv);
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st0);
      }
      rc = rc ? rc : ldpmp_linsolve_factor(ls, ks);
      rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
      if (ls) {
        ldpmp_linsolve_get_stats(ls, &st);
      }
      ldpmp_linsolve_destroy(&ls);
      double res = rel_residual(&r, ks, x, b, yr);
      tap_ok(rc == 0 && res < 1e-9 && st.factorizations == 4 &&
                 st.iterations - st0.iterations > 200,
             "pc gamg-spd on K then K - s I: solved (|Kx-b|/|b| = %.1e; "
             "%ld setups, %ld iterations after K's %ld) (%s)", res,
             st.factorizations, st.iterations - st0.iterations,
             st0.iterations, rc ? ldpmp_error_message() : "ok");
      free(ks);
    }
    ldpmp_linsolve_petsc_options_defaults(&po);
    /* -K is negative definite: CG (auto) breaks down on it, GMRES takes
       over and solves it (x = -x_cholmod) */
    for (size_t p = 0; p < (size_t)r.cp[r.n]; p++) {
      r.kv[p] = -r.kv[p];
    }
    snprintf(po.pc, sizeof po.pc, "jacobi");
    po.rtol = 1e-10;
    int rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
    rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv);
    rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
    ldpmp_linsolve_destroy(&ls);
    double dx = 0.0;
    for (size_t i = 0; i < r.n; i++) {
      dx = fmax(dx, fabs(x[i] + x0[i]));
    }
    tap_ok(rc == 0 && dx < 1e-5 * maxabs(r.n, x0),
           "ksp auto on -K: CG breaks down, GMRES solves it (|x + "
           "x_cholmod|/|x| = %.1e)", dx / maxabs(r.n, x0));
    /* a Krylov solve that cannot converge in 3 iterations */
    snprintf(po.ksp, sizeof po.ksp, "cg");
    snprintf(po.pc, sizeof po.pc, "none");
    po.max_iterations = 3;
    for (size_t p = 0; p < (size_t)r.cp[r.n]; p++) {
      r.kv[p] = -r.kv[p];
    }
    rc = ldpmp_linsolve_create_from(NULL, &cfg, &ls);
    rc = rc ? rc : ldpmp_linsolve_factor(ls, r.kv);
    rc = rc ? rc : ldpmp_linsolve_solve(ls, b, x);
    ldpmp_linsolve_destroy(&ls);
    tap_ok(rc == LDPMP_ECONVERGE &&
               strstr(ldpmp_error_message(), "did not converge") != NULL,
           "3 CG iterations without preconditioner: LDPMP_ECONVERGE (%s)",
           ldpmp_error_message());
  }
  free(r.cp);
  free(r.ri);
  free(r.kv);
  free(r.dof);
  free(b);
  free(x0);
  free(x);
  free(yr);
  free(modes);
  free(kv);
  free(u);
  free(f);
  free(y);
  ldpmp_lattice_destroy(&L);
  ldpmp_mesh_destroy(&M);
  return tap_done();
}
