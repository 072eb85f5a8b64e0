/**
 * @file linsolve_petsc.c
 * @brief The PETSc adapter (with linsolve_petsc_dist.c, its distributed
 *        layout, the only files that include PETSc): ldpmp_linsolve on
 *        KSP/PC. The reduced tangent is laid out in the blocked numbering of
 *        6-DOF nodes (3 translations, 3 rotations) as an AIJ matrix with
 *        block size 6 (prescribed and tied DOFs of the numbering become
 *        decoupled rows with the mean diagonal, right-hand side 0), so that
 *        smoothed-aggregation AMG (GAMG) aggregates whole nodes and gets the
 *        six rigid-body modes of the particle lattice as near-null space;
 *        hypre BoomerAMG and MUMPS (LU) are the other preconditioners, all
 *        reachable through PETSc's own options as well. PetscInitialize on
 *        the first solver created, PetscFinalize at exit. On more than
 *        one rank (mpiexec) the matrix is MPIAIJ on PETSC_COMM_WORLD with
 *        each rank's rows contiguous (linsolve_petsc_dist.c).
 */
#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ldpmp/linsolve.h"
#include "ldpmp/parallel.h"
#include "solver/linsolve_petsc_impl.h"

static int petsc_started; /* 1: ldpmp called PetscInitialize */

static double wall(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}


static void finalize_petsc(void) {
  if (petsc_started) {
    PetscFinalize();
    petsc_started = 0;
  }
}

static int start_petsc(void) {
  PetscBool done = PETSC_FALSE;
  PetscInitialized(&done);
  if (done) {
    return LDPMP_SUCCESS;
  }
  /* no argv: PETSc reads PETSC_OPTIONS (and the input's pass-through
     string below); ldpmp's own command line is not PETSc's. ldpmp keeps
     its signal handling (SIGINT writes the last step, sanitizers catch
     SIGSEGV) */
  PetscOptionsSetValue(NULL, "-no_signal_handler", NULL);
  if (PetscInitializeNoArguments()) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "PETSc: PetscInitialize failed");
  }
  /* errors come back as codes, reported as ldpmp errors */
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  petsc_started = 1;
  atexit(finalize_petsc);
  return LDPMP_SUCCESS;
}

static void ps_destroy(void *content);

/* CSR of the blocked matrix: rows 0..N-1; row full_of[i] holds the reduced
   row i, a decoupled row holds its diagonal only. map[p] is where CSC entry
   p lands. */
static int build_pattern(petsc_solver *s, const ldpmp_linsolve_config *cfg,
                         PetscInt **pi, PetscInt **pj) {
  size_t n = s->n, N = s->N;
  const int *cp = cfg->colptr, *ri = cfg->rowind;
  long *red_of = malloc((N + 1) * sizeof(long));
  PetscInt *rowptr = calloc(N + 2, sizeof(PetscInt));
  if (!red_of || !rowptr) {
    free(red_of);
    free(rowptr);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  for (size_t r = 0; r < N; r++) {
    red_of[r] = -1;
  }
  for (size_t i = 0; i < n; i++) {
    red_of[s->full_of[i]] = (long)i;
  }
  /* row lengths: the pattern is symmetric, so reduced row i has as many
     entries as column i */
  s->fixed_count = 0;
  for (size_t r = 0; r < N; r++) {
    long i = red_of[r];
    rowptr[r + 1] = i < 0 ? 1 : (PetscInt)(cp[i + 1] - cp[i]);
    s->fixed_count += i < 0;
  }
  for (size_t r = 0; r < N; r++) {
    rowptr[r + 1] += rowptr[r];
  }
  PetscInt nz = rowptr[N];
  PetscInt *colind = malloc(((size_t)nz + 1) * sizeof(PetscInt));
  PetscInt *next = malloc((N + 1) * sizeof(PetscInt));
  s->map = malloc((s->nnz + 1) * sizeof(PetscInt));
  s->fixed_pos = malloc((s->fixed_count + 1) * sizeof(PetscInt));
  if (!colind || !next || !s->map || !s->fixed_pos) {
    free(red_of);
    free(rowptr);
    free(colind);
    free(next);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  memcpy(next, rowptr, N * sizeof(PetscInt));
  /* visiting the blocked columns in increasing order fills every row in
     increasing column order (AIJ wants sorted rows) */
  size_t f = 0;
  for (size_t c = 0; c < N; c++) {
    long j = red_of[c];
    if (j < 0) {
      colind[next[c]] = (PetscInt)c;
      s->fixed_pos[f++] = next[c]++;
      continue;
    }
    for (int p = cp[j]; p < cp[j + 1]; p++) {
      long r = s->full_of[ri[p]];
      colind[next[r]] = (PetscInt)c;
      s->map[p] = next[r]++;
    }
  }
  free(next);
  free(red_of);
  *pi = rowptr;
  *pj = colind;
  return LDPMP_SUCCESS;
}

/* the six rigid-body modes (ldpmp_linsolve_rigid_body_modes) as GAMG's
   near-null space, orthonormalised (PETSc wants an orthonormal basis) */
static int build_near_null(petsc_solver *s, const ldpmp_linsolve_config *cfg) {
  size_t nb = cfg->block_count;
  double *modes = malloc((36 * nb + 1) * sizeof(double));
  if (!modes) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  ldpmp_linsolve_rigid_body_modes(nb, cfg->block_xyz, modes);
  Vec v[6];
  PetscErrorCode e = 0;
  int made = 0;
  for (int m = 0; m < 6 && !e; m++) {
    e = VecDuplicate(s->x, &v[m]);
    made += !e;
    PetscScalar *a = NULL;
    e = e ? e : VecGetArray(v[m], &a);
    if (!e && !s->dist) {
      memcpy(a, modes + (size_t)m * 6 * nb, 6 * nb * sizeof(double));
    } else if (!e) {
      /* this rank's rows of the renumbered blocks */
      for (size_t i = 0; i < s->n; i++) {
        long r = s->full_of[i];
        if (r >= s->rstart && r < s->rend) {
          a[r - s->rstart] = modes[(size_t)m * 6 * nb + cfg->block_dof[i]];
        }
      }
    }
    e = e ? e : VecRestoreArray(v[m], &a);
  }
  free(modes);
  for (int m = 0; m < 6 && !e; m++) {
    for (int k = 0; k < m && !e; k++) {
      PetscScalar dot;
      e = VecDot(v[m], v[k], &dot);
      e = e ? e : VecAXPY(v[m], -dot, v[k]);
    }
    e = e ? e : VecNormalize(v[m], NULL);
  }
  e = e ? e : MatNullSpaceCreate(s->dist ? PETSC_COMM_WORLD : PETSC_COMM_SELF,
                                 PETSC_FALSE, 6, v, &s->nsp);
  for (int m = 0; m < made; m++) {
    VecDestroy(&v[m]);
  }
  e = e ? e : MatSetNearNullSpace(s->A, s->nsp);
  if (e) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "linsolve (petsc): near-null space "
                       "not set (PETSc error %d)", (int)e);
  }
  return LDPMP_SUCCESS;
}

/* pc = auto and gamg-spd: the preconditioner follows the tangent's class
   (auto: ldpmp_linsolve_petsc_auto_pc, linsolve_policy.c) */
static int adaptive_pc(const petsc_solver *s) {
  return strcmp(s->opt.pc, "auto") == 0 || strcmp(s->opt.pc, "gamg-spd") == 0;
}

/* the measured choice for the tangent's class */
static const char *pc_name(const petsc_solver *s) {
  if (s->split) {
    return "AMG of an SPD matrix";
  }
  return adaptive_pc(s) ? ldpmp_linsolve_petsc_auto_pc(s->n, s->spd)
                        : s->opt.pc;
}

/* pc = gamg-spd (with ksp = auto, one process): the last tangent CG
   converged on is kept in P for the preconditioner of a softening one */
static int keeps_spd(const petsc_solver *s) {
  return strcmp(s->opt.pc, "gamg-spd") == 0 &&
         strcmp(s->opt.ksp, "auto") == 0 && !s->dist;
}

static const char *ksp_name(const petsc_solver *s) {
  if (strcmp(s->opt.ksp, "auto") == 0 && s->split) {
    return KSPGMRES;
  }
  if (strcmp(s->opt.ksp, "auto") == 0) {
    /* with the direct MUMPS factor GMRES checks its residual (1 iteration)
       whatever the symmetry */
    return s->spd && strcmp(pc_name(s), "mumps") != 0 ? KSPCG : KSPGMRES;
  }
  return s->opt.ksp;
}

/* the Krylov method, its residual on the true (unpreconditioned) residual
   |b - A x| so that rtol means the same for every method: CG and MINRES
   with left preconditioning, GMRES and BiCGStab with right */
static int set_ksp_type(petsc_solver *s) {
  const char *t = ksp_name(s);
  PCHK(KSPSetType(s->ksp, t));
  if (strcmp(t, KSPPREONLY) == 0) {
    return LDPMP_SUCCESS;
  }
  if (strcmp(t, KSPCG) != 0 && strcmp(t, KSPMINRES) != 0) {
    PCHK(KSPSetPCSide(s->ksp, PC_RIGHT));
  }
  PCHK(KSPSetNormType(s->ksp, KSP_NORM_UNPRECONDITIONED));
  return LDPMP_SUCCESS;
}

static int configure_ksp(petsc_solver *s) {
  PC pc;
  int rc = set_ksp_type(s);
  if (rc) {
    return rc;
  }
  PCHK(KSPGetPC(s->ksp, &pc));
  const char *name = pc_name(s);
  if (strcmp(name, "mumps") == 0) {
    PCHK(PCSetType(pc, PCLU));
    PCHK(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  } else if (strcmp(name, "hypre") == 0) {
    PCHK(PCSetType(pc, PCHYPRE));
    PCHK(PCHYPRESetType(pc, "boomeramg"));
  } else {
    PCHK(PCSetType(pc, name));
  }
  PCHK(KSPSetTolerances(s->ksp, s->opt.rtol, s->opt.atol, PETSC_DEFAULT,
                        s->opt.max_iterations));
  PCHK(KSPSetInitialGuessNonzero(s->ksp, PETSC_FALSE));
  /* PETSc's options database last: PETSC_OPTIONS and the pass-through
     string override the input's choices */
  PCHK(KSPSetFromOptions(s->ksp));
  return LDPMP_SUCCESS;
}


static int ps_create(const ldpmp_linsolve_config *cfg, void **out) {
  *out = NULL;
  int rc = start_petsc();
  if (rc) {
    return rc;
  }
  petsc_solver *s = calloc(1, sizeof *s);
  if (!s) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  if (cfg->backend_options) {
    s->opt = *(const ldpmp_linsolve_petsc_options *)cfg->backend_options;
  } else {
    ldpmp_linsolve_petsc_options_defaults(&s->opt);
  }
  s->st.active = LDPMP_LINSOLVE_PETSC;
  s->spd = 1;
  s->n = cfg->n;
  s->nnz = (size_t)cfg->colptr[cfg->n];
  s->colptr = cfg->colptr;
  s->rowind = cfg->rowind;
  s->full_of = malloc((s->n + 1) * sizeof(long));
  s->diag_p = malloc((s->n + 1) * sizeof(int));
  if (!s->full_of || !s->diag_p) {
    ps_destroy(s);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  if (cfg->block_dof && cfg->block_count > 0) {
    s->bs = 6;
    s->N = 6 * cfg->block_count;
    for (size_t i = 0; i < s->n; i++) {
      s->full_of[i] = cfg->block_dof[i];
    }
  } else {
    s->bs = 1;
    s->N = s->n;
    for (size_t i = 0; i < s->n; i++) {
      s->full_of[i] = (long)i;
    }
  }
  for (size_t j = 0; j < s->n; j++) {
    s->diag_p[j] = -1;
    for (int p = cfg->colptr[j]; p < cfg->colptr[j + 1]; p++) {
      if (cfg->rowind[p] == (int)j) {
        s->diag_p[j] = p;
      }
    }
  }
  if (s->opt.options[0]) {
    PetscErrorCode e = PetscOptionsInsertString(NULL, s->opt.options);
    /* PETSC_OPTIONS (read at initialisation) has the last word */
    const char *env = getenv("PETSC_OPTIONS");
    e = e || !env ? e : PetscOptionsInsertString(NULL, env);
    if (e) {
      ps_destroy(s);
      return LDPMP_ERROR(LDPMP_EINVAL,
                         "linsolve (petsc): PETSc options '%s' not understood",
                         s->opt.options);
    }
  }
  if ((rc = petsc_reuse_defaults()) != 0) {
    ps_destroy(s);
    return rc;
  }
  MPI_Comm_size(PETSC_COMM_WORLD, &s->size);
  MPI_Comm_rank(PETSC_COMM_WORLD, &s->rank);
  if (s->size > 1) {
    if (s->bs != 6 || !cfg->block_xyz) {
      ps_destroy(s);
      return LDPMP_ERROR(LDPMP_EINVAL, "linsolve (petsc): a distributed "
                         "solve needs the 6-DOF block layout");
    }
    s->dist = 1;
    if ((rc = petsc_dist_layout(s, cfg)) != 0) {
      ps_destroy(s);
      return rc;
    }
  }
  PetscInt *pi = NULL, *pj = NULL;
  rc = build_pattern(s, cfg, &pi, &pj);
  if (rc) {
    ps_destroy(s);
    return rc;
  }
  if (s->dist) {
    rc = petsc_dist_matrix(s, pi, pj);
    free(pi);
    free(pj);
    if (rc || (rc = build_near_null(s, cfg)) != 0 ||
        (rc = configure_ksp(s)) != 0) {
      ps_destroy(s);
      return rc;
    }
    *out = s;
    return LDPMP_SUCCESS;
  }
  PetscErrorCode e = MatCreate(PETSC_COMM_SELF, &s->A);
  e = e ? e : MatSetSizes(s->A, (PetscInt)s->N, (PetscInt)s->N,
                          (PetscInt)s->N, (PetscInt)s->N);
  e = e ? e : MatSetBlockSize(s->A, s->bs);
  e = e ? e : MatSetType(s->A, MATSEQAIJ);
  e = e ? e : MatSeqAIJSetPreallocationCSR(s->A, pi, pj, NULL);
  e = e ? e : MatSetOption(s->A, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE);
  free(pi);
  free(pj);
  e = e ? e : MatCreateVecs(s->A, &s->x, &s->b);
  e = e ? e : KSPCreate(PETSC_COMM_SELF, &s->ksp);
  if (e) {
    ps_destroy(s);
    return LDPMP_ERROR(LDPMP_ENUMERIC,
                       "linsolve (petsc): matrix of %zu rows not created "
                       "(PETSc error %d)", s->N, (int)e);
  }
  if (s->bs == 6 && cfg->block_xyz && (rc = build_near_null(s, cfg)) != 0) {
    ps_destroy(s);
    return rc;
  }
  if ((rc = configure_ksp(s)) != 0) {
    ps_destroy(s);
    return rc;
  }
  *out = s;
  return LDPMP_SUCCESS;
}

/* ksp = auto: the tangent is not SPD (CG, or with pc = auto the SPD
   preconditioner, failed on it): GMRES from now on, and with pc = auto the
   preconditioner for a non-SPD tangent, set up on the current matrix */
static int switch_to_general(petsc_solver *s, const char *why) {
  int auto_pc = adaptive_pc(s);
  const char *was = pc_name(s);
  s->spd = 0;
  int cap = LDPMP_PETSC_SPLIT_MAX_ITERATIONS;
  if (keeps_spd(s) && s->kept && s->stage == 0) {
    /* GMRES on the tangent with the AMG of the last tangent CG converged
       on (kept in P): no factorisation */
    ldpmp_log_info("linear solver (petsc): CG with %s failed (%s), the "
                   "tangent is not SPD; using GMRES preconditioned by the "
                   "AMG of the last SPD tangent (MUMPS LU if it fails)",
                   was, why);
    s->stage = 1;
    s->switched_logged = 1;
    int keep = s->opt.max_iterations;
    s->opt.max_iterations = cap < keep ? cap : keep;
    int rc = petsc_split_setup(s);
    s->opt.max_iterations = keep;
    return rc;
  }
  s->stage = 2;
  s->split = 0;
  if (!s->switched_logged) {
    ldpmp_log_info("linear solver (petsc): CG with %s failed (%s), the "
                   "tangent is not SPD; using GMRES%s%s from now on",
                   was, why, auto_pc ? " with " : "",
                   auto_pc ? pc_name(s) : "");
    s->switched_logged = 1;
  }
  int rc = auto_pc ? configure_ksp(s) : set_ksp_type(s);
  if (rc || !auto_pc) {
    return rc;
  }
  double t = wall();
  PetscErrorCode e = KSPSetUp(s->ksp);
  s->st.factor_seconds += wall() - t;
  s->st.factorizations++;
  if (e) {
    return LDPMP_ERROR(LDPMP_ESINGULAR,
                       "PETSc preconditioner setup (%s) failed (error %d): "
                       "singular tangent",
                       pc_name(s), (int)e);
  }
  return LDPMP_SUCCESS;
}

int petsc_fill_local(petsc_solver *s, Mat M, const double *values) {
  double dm = 0.0;
  for (size_t j = 0; j < s->n; j++) {
    dm += s->diag_p[j] >= 0 ? fabs(values[s->diag_p[j]]) / (double)s->n : 0;
  }
  if (!(dm > 0.0)) {
    dm = 1.0;
  }
  PetscScalar *a;
  PCHK(MatSeqAIJGetArray(M, &a));
  for (size_t p = 0; p < s->nnz; p++) {
    a[s->map[p]] = values[p];
  }
  for (size_t f = 0; f < s->fixed_count; f++) {
    a[s->fixed_pos[f]] = dm;
  }
  PCHK(MatSeqAIJRestoreArray(M, &a));
  return LDPMP_SUCCESS;
}

/* pc = gamg-spd, GMRES with the AMG of the kept SPD tangent failed: MUMPS LU
   on the tangent from now on */
static int switch_to_direct(petsc_solver *s, const char *why) {
  ldpmp_log_info("linear solver (petsc): GMRES with the AMG of the last SPD "
                 "tangent failed (%s); using MUMPS LU from now on", why);
  s->stage = 2;
  s->split = 0;
  int rc = configure_ksp(s);
  if (rc) {
    return rc;
  }
  PCHK(KSPSetOperators(s->ksp, s->A, s->A));
  double t = wall();
  PetscErrorCode e = KSPSetUp(s->ksp);
  s->st.factor_seconds += wall() - t;
  s->st.factorizations++;
  if (e) {
    return LDPMP_ERROR(LDPMP_ESINGULAR, "PETSc preconditioner setup (mumps) "
                       "failed (error %d): singular tangent", (int)e);
  }
  return LDPMP_SUCCESS;
}

static int factor_local(void *content, const double *values) {
  petsc_solver *s = content;
  long bad = -1;
  for (size_t p = 0; p < s->nnz && bad < 0; p++) {
    bad = isfinite(values[p]) ? -1 : (long)p;
  }
  if (s->dist) {
    /* all ranks fail together */
    long any = bad;
    MPI_Allreduce(&bad, &any, 1, MPI_LONG, MPI_MAX, PETSC_COMM_WORLD);
    bad = any;
  }
  if (bad >= 0) {
    return LDPMP_ERROR(LDPMP_ENUMERIC,
                       "linsolve: non-finite matrix entry at position %ld",
                       bad);
  }
  if (s->dist) {
    int rc = petsc_dist_assemble(s, values);
    if (rc) {
      return rc;
    }
    goto setup;
  }
  if (s->a_proven && s->stage == 0 && keeps_spd(s)) {
    /* the tangent CG converged on, kept for the preconditioner of a
       softening tangent (GMRES with its AMG) before A is overwritten */
    if (!s->P) {
      PCHK(MatDuplicate(s->A, MAT_COPY_VALUES, &s->P));
      PCHK(MatSetNearNullSpace(s->P, s->nsp));
    } else {
      PCHK(MatCopy(s->A, s->P, SAME_NONZERO_PATTERN));
    }
    s->kept = 1;
  }
  s->a_proven = 0;
  int rcf = petsc_fill_local(s, s->A, values);
  if (rcf) {
    return rcf;
  }
  if (s->split) {
    /* the AMG of P is kept: A alone changes */
    PCHK(KSPSetOperators(s->ksp, s->A, s->A));
    return LDPMP_SUCCESS;
  }
setup:;
  double t = wall();
  PCHK(KSPSetOperators(s->ksp, s->A, s->A));
  PetscErrorCode e = KSPSetUp(s->ksp);
  s->st.factor_seconds += wall() - t;
  s->st.factorizations++;
  PC pc;
  PCFailedReason why = PC_NOERROR;
  if (!e) {
    PCHK(KSPGetPC(s->ksp, &pc));
    PCHK(PCGetFailedReason(pc, &why));
  }
  if ((e || why != PC_NOERROR) && s->spd && adaptive_pc(s) &&
      strcmp(s->opt.ksp, "auto") == 0) {
    return switch_to_general(s, "its setup failed");
  }
  if (e) {
    return LDPMP_ERROR(LDPMP_ESINGULAR,
                       "PETSc preconditioner setup (%s) failed (error %d): "
                       "singular or unsuitable tangent",
                       pc_name(s), (int)e);
  }
  if (why != PC_NOERROR) {
    return LDPMP_ERROR(LDPMP_ESINGULAR,
                       "PETSc preconditioner setup (%s) failed: %s",
                       pc_name(s), PCFailedReasons[why]);
  }
  return LDPMP_SUCCESS;
}

static int solve_local(void *content, const double *b, double *x) {
  petsc_solver *s = content;
  double t = wall();
  PetscScalar *a;
  PCHK(VecSet(s->b, 0.0));
  PCHK(VecGetArray(s->b, &a));
  for (size_t i = 0; i < s->n; i++) {
    long r = s->full_of[i];
    if (!s->dist) {
      a[r] = b[i];
    } else if (r >= s->rstart && r < s->rend) {
      a[r - s->rstart] = b[i]; /* b is the same on every rank */
    }
  }
  PCHK(VecRestoreArray(s->b, &a));
  KSPConvergedReason why;
  PetscInt its = 0;
  for (int attempt = 0;; attempt++) {
    PetscErrorCode e = KSPSolve(s->ksp, s->b, s->x);
    if (e) {
      s->st.solve_seconds += wall() - t;
      return LDPMP_ERROR(LDPMP_ENUMERIC, "PETSc KSPSolve (%s, %s) failed "
                         "(error %d)", ksp_name(s), pc_name(s), (int)e);
    }
    PCHK(KSPGetConvergedReason(s->ksp, &why));
    PCHK(KSPGetIterationNumber(s->ksp, &its));
    s->st.iterations += its;
    /* auto: CG while the tangent behaves as SPD; an indefinite tangent
       (softening) switches to GMRES for good, as the direct auto policy
       leaves CHOLMOD for an LU. With pc = auto any failure of CG with the
       SPD preconditioner switches (AMG-CG diverges on a softening
       tangent rather than breaking down) */
    int indefinite = why == KSP_DIVERGED_INDEFINITE_PC ||
                     why == KSP_DIVERGED_INDEFINITE_MAT ||
                     why == KSP_DIVERGED_BREAKDOWN ||
                     adaptive_pc(s);
    int rc = LDPMP_SUCCESS, retry = 0;
    if (why < 0 && indefinite && attempt == 0 && s->spd &&
        strcmp(s->opt.ksp, "auto") == 0) {
      rc = switch_to_general(s, KSPConvergedReasons[why]);
      retry = 1;
    } else if (why < 0 && attempt < 2 && s->stage == 1 && keeps_spd(s)) {
      rc = switch_to_direct(s, KSPConvergedReasons[why]);
      retry = 1;
    }
    if (rc) {
      s->st.solve_seconds += wall() - t;
      return rc;
    }
    if (!retry) {
      break;
    }
  }
  s->a_proven = why > 0 && s->stage == 0 && s->spd;
  s->st.solves++;
  s->st.solve_seconds += wall() - t;
  if (why < 0) {
    PetscReal rn = 0;
    KSPGetResidualNorm(s->ksp, &rn);
    return LDPMP_ERROR(LDPMP_ECONVERGE,
                       "PETSc KSP (%s, %s) did not converge: %s after %d "
                       "iterations (residual %.3e, rtol %g)",
                       ksp_name(s), pc_name(s), KSPConvergedReasons[why],
                       (int)its, (double)rn, s->opt.rtol);
  }
  const PetscScalar *xa;
  Vec xs = s->x;
  if (s->dist) {
    /* the whole solution on every rank (each rank's Newton update) */
    PCHK(VecScatterBegin(s->toall, s->x, s->xall, INSERT_VALUES,
                         SCATTER_FORWARD));
    PCHK(VecScatterEnd(s->toall, s->x, s->xall, INSERT_VALUES,
                       SCATTER_FORWARD));
    xs = s->xall;
  }
  PCHK(VecGetArrayRead(xs, &xa));
  for (size_t i = 0; i < s->n; i++) {
    x[i] = xa[s->full_of[i]];
  }
  PCHK(VecRestoreArrayRead(xs, &xa));
  for (size_t i = 0; i < s->n; i++) {
    if (!isfinite(x[i])) {
      return LDPMP_ERROR(LDPMP_ENUMERIC,
                         "linear solve (petsc) produced a non-finite value "
                         "at unknown %zu", i);
    }
  }
  return LDPMP_SUCCESS;
}

/* on several ranks an error seen by one rank (after PETSc's collective
   calls) is returned on all, with its message, so that no rank goes on
   alone into the next collective call */
static int ps_factor(void *content, const double *values) {
  petsc_solver *s = content;
  /* the same tangent as at the last set-up (e.g. elastic, or a linear
     viscoelastic step of the same length): its preconditioner is kept,
     the matrix updated (linsolve_petsc_dist.c) */
  int same = petsc_same_tangent(s, values);
  PCHK(KSPSetReusePreconditioner(s->ksp, same ? PETSC_TRUE : PETSC_FALSE));
  int rc = factor_local(content, values);
  PCHK(KSPSetReusePreconditioner(s->ksp, PETSC_FALSE));
  if (rc) {
    s->have_digest = 0;
  }
  return s->dist ? ldpmp_comm_agree(ldpmp_comm_world(), rc) : rc;
}

static int ps_solve(void *content, const double *b, double *x) {
  int rc = solve_local(content, b, x);
  return ((petsc_solver *)content)->dist
             ? ldpmp_comm_agree(ldpmp_comm_world(), rc)
             : rc;
}

static void ps_get_stats(const void *content, ldpmp_linsolve_stats *st) {
  *st = ((const petsc_solver *)content)->st;
}

static void ps_destroy(void *content) {
  petsc_solver *s = content;
  if (!s) {
    return;
  }
  KSPDestroy(&s->ksp);
  VecScatterDestroy(&s->toall);
  VecDestroy(&s->xall);
  free(s->owner);
  free(s->colrows);
  free(s->colvals);
  free(s->fixed_rows);
  free(s->row_fixed);
  PCDestroy(&s->pcs);
  MatDestroy(&s->P);
  MatNullSpaceDestroy(&s->nsp);
  VecDestroy(&s->b);
  VecDestroy(&s->x);
  MatDestroy(&s->A);
  free(s->full_of);
  free(s->diag_p);
  free(s->map);
  free(s->fixed_pos);
  free(s);
}

static const int *ps_block_owner(const void *content) {
  const petsc_solver *s = content;
  return s->dist ? s->owner : NULL;
}

static const ldpmp_linsolve_ops petsc_ops = {
    .name = "petsc",
    .create = ps_create,
    .factor = ps_factor,
    .solve = ps_solve,
    .get_stats = ps_get_stats,
    .set_active = NULL,
    .destroy = ps_destroy,
    .block_owner = ps_block_owner,
    .factor_pc = petsc_split_factor,
};

const ldpmp_linsolve_ops *ldpmp_linsolve_petsc_ops(void) { return &petsc_ops; }
