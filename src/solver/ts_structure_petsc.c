/* The structure integrator's PETSc backend (ts_structure_backend.h; part
 * of the CVODE adapter, ts_structure_cvode.c): the adapter of SUNDIALS'
 * nvecpetsc, built with PETSc (solver.backend = "petsc").
 *
 * - State vectors: PETSc Vecs wrapped by N_VMake_Petsc, so that CVODE's
 *   vector algebra and its norms (the error test) run as PETSc operations
 *   on PETSC_COMM_WORLD: on one rank a sequential Vec; on P ranks an MPI
 *   Vec split in contiguous blocks by PETSc. The state stays the model's
 *   (facet by facet: viscous strains of every unit, dissipation density).
 * - The model (ts_structure_model.c) works on the whole state, as the
 *   lattice does on the replicated layout (docs/parallel.md): on P ranks
 *   vector_data gathers the whole vector on every rank (one VecScatter to
 *   all, created once) and vector_release writes this rank's block back.
 *   Every rank then evaluates the same rates, and the linear solves, the
 *   force and tangent assembly are the distributed ones of the PETSc
 *   linear-solver backend and the lattice.
 * - Linear solvers: KSP/PC through the PETSc adapter of ldpmp_linsolve
 *   (linsolve_petsc.c) with the solver.petsc options; ksp = pc = "auto"
 *   for the Newton matrix, which is not symmetric with the Eyring shift:
 *   GMRES with the non-SPD preconditioner of ldpmp_linsolve_petsc_auto_pc.
 *   Each solve's relative residual is at most 1e-2 of time_rtol, so that
 *   the iterative equilibrium stays below what the error test admits. */
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_petsc.h>
#include <petscvec.h>

#include "solver/ts_structure_backend.h"
#include "solver/ts_structure_impl.h"

#define LENT_MAX 4 /* gathered vectors on loan at once */

typedef struct {
  PetscMPIInt size;
  VecScatter toall;        /* P > 1: a state vector to every rank */
  Vec full[LENT_MAX];      /* P > 1: the gathered copies */
  sunrealtype *lent[LENT_MAX]; /* their arrays on loan (NULL: free) */
  N_Vector lent_to[LENT_MAX];
  int uses[LENT_MAX];      /* the same vector asked for again: one loan */
  ldpmp_linsolve_petsc_options glassy, newton;
} petsc_backend;

static int pb_create(const ldpmp_ts_structure *ts, void **content) {
  petsc_backend *b = calloc(1, sizeof *b);
  if (b == NULL) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "structure integrator (petsc)");
  }
  PetscBool up = PETSC_FALSE;
  PetscInitialized(&up);
  if (!up) {
    free(b);
    return LDPMP_ERROR(LDPMP_EINVAL, "structure integrator (petsc): PETSc "
                       "is not initialised (solver.backend is not petsc)");
  }
  MPI_Comm_size(PETSC_COMM_WORLD, &b->size);
  /* solve tolerance: at most 1e-2 of the integrator's */
  b->glassy = ts->s->opt.petsc;
  double rt = 1e-2 * ts->opt.rtol;
  if (!(b->glassy.rtol <= rt)) {
    b->glassy.rtol = rt;
  }
  /* pc = "auto": the glassy stiffness is factorised once for the whole
     run and solved at every right-hand side, so a direct factorisation
     (MUMPS) pays for itself at the first few solves; the Newton matrix as
     a tangent that is not SPD */
  if (strcmp(b->glassy.pc, "auto") == 0) {
    snprintf(b->glassy.pc, sizeof b->glassy.pc, "mumps");
  }
  b->newton = b->glassy;
  if (strcmp(ts->s->opt.petsc.pc, "auto") == 0) {
    snprintf(b->newton.pc, sizeof b->newton.pc, "%s",
             ldpmp_linsolve_petsc_auto_pc(ts->nred, 0));
  }
  if (strcmp(b->newton.ksp, "auto") == 0) {
    snprintf(b->newton.ksp, sizeof b->newton.ksp, "gmres");
  }
  ldpmp_log_info("structure integrator: state on PETSc vectors (nvecpetsc) "
                 "over %d rank%s; glassy stiffness ksp %s pc %s, Newton "
                 "matrix ksp %s pc %s, solves to rtol %g",
                 (int)b->size, b->size > 1 ? "s" : "", b->glassy.ksp,
                 b->glassy.pc, b->newton.ksp, b->newton.pc, b->glassy.rtol);
  *content = b;
  return LDPMP_SUCCESS;
}

static void pb_destroy(void *content) {
  petsc_backend *b = content;
  if (b == NULL) {
    return;
  }
  for (int i = 0; i < LENT_MAX; i++) {
    if (b->full[i]) {
      VecDestroy(&b->full[i]);
    }
  }
  if (b->toall) {
    VecScatterDestroy(&b->toall);
  }
  free(b);
}

static N_Vector pb_vector_create(void *content, size_t n, SUNContext ctx) {
  petsc_backend *b = content;
  Vec x = NULL;
  PetscErrorCode e =
      b->size == 1 ? VecCreateSeq(PETSC_COMM_SELF, (PetscInt)n, &x)
                   : VecCreateMPI(PETSC_COMM_WORLD, PETSC_DECIDE,
                                  (PetscInt)n, &x);
  e = e ? e : VecSet(x, 0.0);
  if (!e && b->size > 1 && b->toall == NULL) {
    e = VecScatterCreateToAll(x, &b->toall, &b->full[0]);
    for (int i = 1; i < LENT_MAX && !e; i++) {
      e = VecDuplicate(b->full[0], &b->full[i]);
    }
  }
  if (e) {
    if (x) {
      VecDestroy(&x);
    }
    return NULL;
  }
  N_Vector v = N_VMake_Petsc(x, ctx);
  if (v == NULL) {
    VecDestroy(&x);
    return NULL;
  }
  /* the N_Vector owns its Vec: N_VDestroy destroys it (its clones own
     theirs already) */
  ((N_VectorContent_Petsc)v->content)->own_data = SUNTRUE;
  N_VEnableFusedOps_Petsc(v, SUNTRUE);
  return v;
}

static sunrealtype *pb_vector_data(void *content, N_Vector v) {
  petsc_backend *b = content;
  Vec x = N_VGetVector_Petsc(v);
  PetscScalar *a = NULL;
  if (b->size == 1) {
    return VecGetArray(x, &a) ? NULL : a;
  }
  for (int j = 0; j < LENT_MAX; j++) {
    if (b->lent[j] && b->lent_to[j] == v) {
      b->uses[j]++;
      return b->lent[j];
    }
  }
  int i = 0;
  while (i < LENT_MAX && b->lent[i]) {
    i++;
  }
  if (i == LENT_MAX) {
    return NULL;
  }
  if (VecScatterBegin(b->toall, x, b->full[i], INSERT_VALUES,
                      SCATTER_FORWARD) ||
      VecScatterEnd(b->toall, x, b->full[i], INSERT_VALUES,
                    SCATTER_FORWARD) ||
      VecGetArray(b->full[i], &a)) {
    return NULL;
  }
  b->lent[i] = a;
  b->lent_to[i] = v;
  b->uses[i] = 1;
  return a;
}

static void pb_vector_release(void *content, N_Vector v, sunrealtype *data) {
  petsc_backend *b = content;
  Vec x = N_VGetVector_Petsc(v);
  if (data == NULL) {
    return;
  }
  if (b->size == 1) {
    VecRestoreArray(x, &data);
    return;
  }
  for (int i = 0; i < LENT_MAX; i++) {
    if (b->lent[i] != data) {
      continue;
    }
    if (--b->uses[i] > 0) {
      return;
    }
    /* this rank's block of the gathered entries back into v */
    PetscInt lo = 0, hi = 0;
    PetscScalar *loc = NULL;
    VecGetOwnershipRange(x, &lo, &hi);
    if (VecGetArray(x, &loc) == 0) {
      memcpy(loc, data + lo, (size_t)(hi - lo) * sizeof(PetscScalar));
      VecRestoreArray(x, &loc);
    }
    VecRestoreArray(b->full[i], &data);
    b->lent[i] = NULL;
    b->lent_to[i] = NULL;
    return;
  }
}

static int pb_linsolve(void *content, const ldpmp_ts_structure *ts,
                       ldpmp_linsolve_kind kind, int spd,
                       ldpmp_linsolve **out) {
  petsc_backend *b = content;
  return ldpmp_solver_linsolve_create_(ts->s, kind,
                                       spd ? &b->glassy : &b->newton, out);
}

static const ts_structure_backend_ops petsc_ops = {
    .name = "petsc",
    .create = pb_create,
    .destroy = pb_destroy,
    .vector_create = pb_vector_create,
    .vector_data = pb_vector_data,
    .vector_release = pb_vector_release,
    .linsolve_create = pb_linsolve,
};

const ts_structure_backend_ops *ts_structure_backend_petsc(void) {
  return &petsc_ops;
}
