/* Private: the PETSc adapter's solver object, shared by linsolve_petsc.c
 * (KSP/PC, one process and distributed) and linsolve_petsc_dist.c (the
 * distributed layout: partition, renumbering, MPIAIJ assembly). The only
 * header that includes PETSc. */
#ifndef LDPMP_LINSOLVE_PETSC_IMPL_H
#define LDPMP_LINSOLVE_PETSC_IMPL_H

#include <petscksp.h>

#include "ldpmp/linsolve.h"

typedef struct {
  ldpmp_linsolve_petsc_options opt;
  size_t n;       /* reduced unknowns */
  size_t N;       /* rows of the blocked numbering (6 per block) */
  int bs;         /* 6, or 1 without block information */
  long *full_of;  /* per unknown: its row in the blocked numbering */
  size_t nnz;     /* of the reduced CSC pattern */
  PetscInt *map;  /* per CSC entry: its position in the AIJ value array */
  PetscInt *fixed_pos; /* AIJ positions of the decoupled diagonals */
  size_t fixed_count;
  int *diag_p;    /* per unknown: CSC position of its diagonal, -1: none */
  Mat A;
  Vec b, x;
  KSP ksp;
  MatNullSpace nsp;
  int spd;        /* CG while nonzero (auto) */
  int switched_logged;
  ldpmp_linsolve_stats st;
  /* distributed (more than one rank on PETSC_COMM_WORLD): the blocks are
     renumbered so that each rank owns a contiguous range of rows */
  int dist;
  const int *colptr, *rowind; /* the configuration's pattern */
  PetscMPIInt rank, size;
  PetscInt rstart, rend;  /* this rank's rows */
  int *owner;             /* per block (configuration's numbering): rank */
  PetscInt *rows;         /* per unknown: its global row (= full_of) */
  PetscInt *colrows;      /* scratch: one column's rows */
  double *colvals;        /* scratch: one column's values */
  PetscInt *fixed_rows;   /* this rank's decoupled rows */
  size_t fixed_local;
  unsigned char *row_fixed; /* per local row: decoupled */
  VecScatter toall;       /* the solution to every rank */
  Vec xall;
  /* preconditioner reuse (petsc_same_tangent): digest of the tangent
     values the preconditioner was last set up from */
  unsigned long long tangent_digest;
  int have_digest;
  /* split preconditioning (one process, linsolve_petsc_split.c): the
     Krylov method on A, preconditioned by an AMG (pcs) built on a second,
     symmetric positive definite matrix P of the same pattern */
  Mat P;
  PC pcs;
  int split;     /* 1: the KSP's PC applies pcs */
  int stage;     /* pc = gamg-spd: 0 SPD (AMG-CG on A), 1 GMRES on A with the
                    AMG of the last tangent CG converged on (in P),
                    2 MUMPS LU */
  int a_proven;  /* pc = gamg-spd: CG converged on the values now in A */
  int kept;      /* pc = gamg-spd: P holds such a tangent */
} petsc_solver;

/* pc = gamg-spd: GMRES iterations with the AMG of the kept SPD tangent
   before MUMPS LU takes over */
#define LDPMP_PETSC_SPLIT_MAX_ITERATIONS 200

/* PETSc error codes become ldpmp errors naming the call */
#define PCHK(call)                                                           \
  do {                                                                       \
    PetscErrorCode ierr_ = (call);                                           \
    if (ierr_) {                                                             \
      return LDPMP_ERROR(LDPMP_ENUMERIC, "PETSc: %s failed (error %d)",      \
                         #call, (int)ierr_);                                 \
    }                                                                        \
  } while (0)

/* linsolve_petsc_dist.c: the owner of every block (PT-Scotch or recursive
   coordinate bisection) and the blocks renumbered rank by rank
   (s->full_of, rstart, rend); the MPIAIJ matrix, vectors, scatter and KSP
   on PETSC_COMM_WORLD from the replicated pattern (pi, pj); each rank's
   part of the tangent added into it */
int petsc_dist_layout(petsc_solver *s, const ldpmp_linsolve_config *cfg);
int petsc_dist_matrix(petsc_solver *s, const PetscInt *pi,
                      const PetscInt *pj);
int petsc_dist_assemble(petsc_solver *s, const double *values);

/* preconditioner reuse: GAMG's interpolation rebuilt at every set-up (the
   preconditioner a function of the matrix alone, so that a restart is
   bit-exact) unless PETSc's options say otherwise; 1 on every rank if the
   tangent values equal (by a 64-bit digest, on every rank) those of the
   last set-up, so that its preconditioner is reused (the matrix itself is
   always updated: a digest collision would cost Krylov iterations, not
   accuracy); a failed set-up forgets the digest */
int petsc_reuse_defaults(void);
int petsc_same_tangent(petsc_solver *s, const double *values);
/* linsolve_petsc.c: the reduced tangent's values into M (one process; A
   or P), decoupled rows on the mean diagonal */
int petsc_fill_local(petsc_solver *s, Mat M, const double *values);
/* linsolve_petsc_split.c: pcs (opt.pc's AMG, gamg for auto) set up on P
   and the KSP made GMRES (ksp = auto) on A with pcs as its preconditioner
   (a PCSHELL), right-preconditioned on the true residual */
int petsc_split_setup(petsc_solver *s);
/* the factor_pc operation: A <- values, P <- pc_values, split set up */
int petsc_split_factor(void *content, const double *values,
                       const double *pc_values);

#endif
