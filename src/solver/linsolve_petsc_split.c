/**
 * @file linsolve_petsc_split.c
 * @brief Part of the PETSc adapter (with linsolve_petsc.c): split
 *        preconditioning for a tangent that is not positive definite. An
 *        algebraic multigrid needs a positive spectrum (its Chebyshev-Jacobi
 *        smoothers, its aggregation), which a softening tangent has not;
 *        the Krylov method (GMRES) therefore runs on the true tangent A
 *        while the AMG is built on a second, symmetric positive definite
 *        matrix P of the same pattern (the secant stiffness, or the last
 *        tangent on which CG converged) and applied through a PCSHELL, so
 *        that no part of the AMG ever sees A. P is set up once and reused
 *        while A changes from one Newton iteration to the next.
 *        docs/formulation.md, "Benchmark of the PETSc backend".
 */
#include "config.h"

#include <string.h>
#include <time.h>

#include "ldpmp/linsolve.h"
#include "solver/linsolve_petsc_impl.h"

static double wall(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static PetscErrorCode shell_apply(PC pc, Vec x, Vec y) {
  petsc_solver *s = NULL;
  PetscErrorCode e = PCShellGetContext(pc, &s);
  return e ? e : PCApply(s->pcs, x, y);
}

/* the AMG on P: opt.pc when it names one (gamg, hypre), GAMG otherwise;
   its own options prefix (-spd_pc_gamg_threshold ...) */
static int build_pcs(petsc_solver *s) {
  const char *name = strcmp(s->opt.pc, "hypre") == 0 ? "hypre" : "gamg";
  if (!s->pcs) {
    PCHK(PCCreate(PETSC_COMM_SELF, &s->pcs));
    PCHK(PCSetOptionsPrefix(s->pcs, "spd_"));
  }
  PCHK(PCSetOperators(s->pcs, s->P, s->P));
  if (strcmp(name, "hypre") == 0) {
    PCHK(PCSetType(s->pcs, PCHYPRE));
    PCHK(PCHYPRESetType(s->pcs, "boomeramg"));
  } else {
    PCHK(PCSetType(s->pcs, PCGAMG));
  }
  PCHK(PCSetFromOptions(s->pcs));
  double t = wall();
  PetscErrorCode e = PCSetUp(s->pcs);
  PCFailedReason why = PC_NOERROR;
  if (!e) {
    PCHK(PCGetFailedReason(s->pcs, &why));
  }
  s->st.factor_seconds += wall() - t;
  s->st.factorizations++;
  if (e || why != PC_NOERROR) {
    return LDPMP_ERROR(LDPMP_ESINGULAR,
                       "PETSc preconditioner setup (%s on the SPD matrix) "
                       "failed: %s",
                       name, e ? "PETSc error" : PCFailedReasons[why]);
  }
  return LDPMP_SUCCESS;
}

int petsc_split_setup(petsc_solver *s) {
  if (!s->P) {
    return LDPMP_ERROR(LDPMP_EINVAL, "linsolve (petsc): no matrix for the "
                       "preconditioner");
  }
  int rc = build_pcs(s);
  if (rc) {
    return rc;
  }
  const char *ksp = strcmp(s->opt.ksp, "auto") == 0 ? KSPGMRES : s->opt.ksp;
  PC pc;
  PCHK(KSPSetType(s->ksp, ksp));
  if (strcmp(ksp, KSPCG) != 0 && strcmp(ksp, KSPMINRES) != 0) {
    PCHK(KSPSetPCSide(s->ksp, PC_RIGHT));
  }
  PCHK(KSPSetNormType(s->ksp, KSP_NORM_UNPRECONDITIONED));
  PCHK(KSPGetPC(s->ksp, &pc));
  PCHK(PCSetType(pc, PCSHELL));
  PCHK(PCShellSetContext(pc, s));
  PCHK(PCShellSetApply(pc, shell_apply));
  PCHK(PCShellSetName(pc, "AMG of the SPD matrix"));
  PCHK(KSPSetTolerances(s->ksp, s->opt.rtol, s->opt.atol, PETSC_DEFAULT,
                        s->opt.max_iterations));
  PCHK(KSPSetInitialGuessNonzero(s->ksp, PETSC_FALSE));
  PCHK(KSPSetFromOptions(s->ksp));
  PCHK(KSPSetOperators(s->ksp, s->A, s->A));
  PCHK(KSPSetUp(s->ksp));
  s->split = 1;
  return LDPMP_SUCCESS;
}

int petsc_split_factor(void *content, const double *values,
                       const double *pc_values) {
  petsc_solver *s = content;
  if (s->dist) {
    return LDPMP_ERROR(LDPMP_EINVAL, "linsolve (petsc): a separate "
                       "preconditioner matrix is not available on several "
                       "ranks");
  }
  if (!s->P) {
    PCHK(MatDuplicate(s->A, MAT_DO_NOT_COPY_VALUES, &s->P));
    if (s->nsp) {
      PCHK(MatSetNearNullSpace(s->P, s->nsp));
    }
  }
  int rc = petsc_fill_local(s, s->A, values);
  rc = rc ? rc : petsc_fill_local(s, s->P, pc_values);
  s->stage = 1;
  s->spd = 0;
  return rc ? rc : petsc_split_setup(s);
}
