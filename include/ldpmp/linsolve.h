/**
 * @file linsolve.h
 * @brief Sparse linear solvers behind one operation table.
 *
 * A linear solver is an ldpmp_linsolve {content, ops}: the content pointer
 * belongs to one adapter (src/solver/linsolve_suitesparse.c: KLU, CHOLMOD,
 * UMFPACK; src/solver/linsolve_petsc.c: PETSc KSP/PC when configured) and
 * the ops table binds it. Callers use the ldpmp_linsolve_* functions below,
 * which dispatch through the table, so a new library is a new adapter file
 * and an ops table, and no caller changes.
 *
 * Units: SI (m, rad, N, N m, s).
 */
#ifndef LDPMP_LINSOLVE_H
#define LDPMP_LINSOLVE_H

#include <stddef.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

/* ------------------------------------------------------- linear solvers */

typedef enum {
  LDPMP_LINSOLVE_AUTO = 0, /**< ldpmp_linsolve_auto_choice: CHOLMOD while
                                the matrix is symmetric positive definite;
                                otherwise KLU (n < LDPMP_LINSOLVE_KLU_MAX)
                                or UMFPACK; the choice is logged */
  LDPMP_LINSOLVE_KLU = 1,
  LDPMP_LINSOLVE_CHOLMOD = 2,
  LDPMP_LINSOLVE_UMFPACK = 3,
  LDPMP_LINSOLVE_PETSC = 4 /**< PETSc KSP/PC (stats.active of the PETSc
                                backend) */
} ldpmp_linsolve_kind;

/** Backend: the library family an ldpmp_linsolve is created from. */
typedef enum {
  LDPMP_LINSOLVE_BACKEND_SUITESPARSE = 0, /**< default, always built */
  LDPMP_LINSOLVE_BACKEND_PETSC = 1        /**< only when configured with
                                               PETSc */
} ldpmp_linsolve_backend;

const char *ldpmp_linsolve_name(ldpmp_linsolve_kind kind);
const char *ldpmp_linsolve_backend_name(ldpmp_linsolve_backend backend);

/** Unknowns from which `auto` factorises a tangent that is not symmetric
 *  positive definite with UMFPACK instead of KLU (bench/bench_linsolve.c,
 *  docs/formulation.md "Linear solver on the softening branch"). */
#define LDPMP_LINSOLVE_KLU_MAX 750

/**
 * The SuiteSparse library `auto` uses for a matrix of @p n unknowns:
 * CHOLMOD when @p spd (symmetric, and positive definite as far as known:
 * auto tries CHOLMOD and moves on when it reports an indefinite matrix),
 * otherwise KLU below LDPMP_LINSOLVE_KLU_MAX unknowns and UMFPACK from
 * there.
 */
ldpmp_linsolve_kind ldpmp_linsolve_auto_choice(size_t n, int spd);

/**
 * The PETSc preconditioner solver.petsc.pc = "auto" uses for a tangent of
 * @p n unknowns (bench/bench_petsc.c, docs/formulation.md "Benchmark of the
 * PETSc backend"): "gamg" (smoothed aggregation with the rigid-body modes,
 * with CG) while the tangent is symmetric positive definite as far as
 * known (@p spd), "mumps" (LU, with GMRES) once CG or the preconditioner's
 * setup has failed on it: no algebraic multigrid converged on a softening
 * tangent. The same choice at every measured size (3.4k-69k unknowns).
 */
const char *ldpmp_linsolve_petsc_auto_pc(size_t n, int spd);

typedef struct {
  long analyses;        /**< symbolic analyses (once per pattern) */
  long factorizations;  /**< numeric (re)factorisations, or preconditioner
                             setups of an iterative solver */
  long solves;
  long iterations;      /**< Krylov iterations over all solves (0 for a
                             direct solver) */
  double analyze_seconds, factor_seconds, solve_seconds;
  double factor_nnz;    /**< nonzeros of the factor(s) of the last factor
                             (0 when unknown) */
  ldpmp_linsolve_kind active; /**< the library in use */
} ldpmp_linsolve_stats;

/**
 * What a solver is created for: the square CSC pattern (n, colptr, rowind)
 * (sorted row indices, symmetric pattern; arrays must outlive the solver)
 * and, for block-aware iterative solvers, where each unknown sits in a
 * blocked numbering of 6-DOF nodes (3 translations, 3 rotations).
 * Fill it with ldpmp_linsolve_config_defaults() first.
 */
typedef struct {
  ldpmp_linsolve_backend backend;
  ldpmp_linsolve_kind kind; /**< SuiteSparse library (AUTO, KLU, ...) */
  size_t n;
  const int *colptr, *rowind;
  /* optional block structure (NULL block_dof: none) */
  size_t block_count;      /**< blocks of 6 DOF (nodes, platen masters) */
  const long *block_dof;   /**< per unknown: 6 * block + component */
  const double *block_xyz; /**< per block: its position (3 doubles, m) */
  int spd_hint;            /**< 1: the caller expects an SPD matrix */
  const void *backend_options; /**< backend's own options (PETSc:
                                    ldpmp_linsolve_petsc_options *),
                                    NULL: defaults */
} ldpmp_linsolve_config;

void ldpmp_linsolve_config_defaults(ldpmp_linsolve_config *cfg);

/**
 * Options of the PETSc backend (solver.petsc in an input file). PETSc's
 * own options database (PETSC_OPTIONS, the pass-through string @p options)
 * is applied last and overrides the choices here.
 */
typedef struct {
  char ksp[32];  /**< Krylov method: auto (CG while the tangent is SPD,
                      GMRES after CG breaks down on an indefinite one),
                      cg, gmres, minres, bcgs, preonly */
  char pc[32];   /**< preconditioner: auto (default:
                      ldpmp_linsolve_petsc_auto_pc), gamg (smoothed
                      aggregation with the six rigid-body modes),
                      gamg-spd (GAMG-CG while the tangent is SPD, then
                      GMRES preconditioned by the GAMG of the last
                      tangent CG converged on, MUMPS LU if that fails;
                      one process, ksp = auto), hypre
                      (BoomerAMG), mumps (LU, direct), jacobi, none */
  double rtol;   /**< relative residual reduction of each solve */
  double atol;   /**< absolute residual (N) */
  int max_iterations;
  char partition[16]; /**< on more than one MPI rank: "rcb" (recursive
                           coordinate bisection, default, repeatable) or
                           "ptscotch" (graph partitioning of the node
                           graph; differs from run to run) */
  char options[1024]; /**< PETSc options string ("-ksp_monitor ..."),
                           "" : none */
} ldpmp_linsolve_petsc_options;

void ldpmp_linsolve_petsc_options_defaults(ldpmp_linsolve_petsc_options *o);

/**
 * The six rigid-body modes of @p block_count 6-DOF nodes at @p xyz (3 per
 * node, m) in the blocked numbering (6 * node + component: ux uy uz rx ry
 * rz): modes[m * 6 * block_count + ...], m = 0..2 the unit translations,
 * m = 3..5 the unit rotations about x, y, z through the centroid (rotation
 * DOFs theta = e_a, translations theta x (x - centroid)). Not normalised.
 * A free lattice's tangent maps every one of them to zero; the PETSc
 * backend gives them to GAMG as near-null space.
 */
void ldpmp_linsolve_rigid_body_modes(size_t block_count, const double *xyz,
                                     double *modes);

/** Operation table of a linear-solver adapter. */
typedef struct ldpmp_linsolve_ops {
  const char *name;
  /** Create the content for @p cfg. */
  int (*create)(const ldpmp_linsolve_config *cfg, void **content);
  /** Numeric factorisation (direct) or preconditioner setup (iterative)
   *  of @p values (nnz, in the pattern). LDPMP_ESINGULAR for a singular
   *  (or, for CHOLMOD alone, indefinite) matrix. */
  int (*factor)(void *content, const double *values);
  /** A x = b with the last factor (x may alias b). */
  int (*solve)(void *content, const double *b, double *x);
  void (*get_stats)(const void *content, ldpmp_linsolve_stats *st);
  /** optional (NULL: no-op): continue with library @p kind (restart) */
  void (*set_active)(void *content, ldpmp_linsolve_kind kind);
  void (*destroy)(void *content);
  /** optional (NULL: one process): per block of the configuration, the
   *  MPI rank that owns it in a distributed solver, NULL when the solver
   *  is not distributed */
  const int *(*block_owner)(const void *content);
  /** optional (NULL: factor(values), pc_values ignored): an iterative
   *  solver solves with the matrix @p values and builds its
   *  preconditioner from @p pc_values (same pattern; e.g. a symmetric
   *  positive definite secant stiffness for an AMG on an indefinite
   *  tangent) */
  int (*factor_pc)(void *content, const double *values,
                   const double *pc_values);
} ldpmp_linsolve_ops;

/** A linear solver: adapter content bound by its operation table. */
typedef struct ldpmp_linsolve {
  void *content;
  const ldpmp_linsolve_ops *ops;
} ldpmp_linsolve;

/** The SuiteSparse adapter (KLU, CHOLMOD, UMFPACK). */
const ldpmp_linsolve_ops *ldpmp_linsolve_suitesparse_ops(void);
/** The PETSc adapter's table, NULL when ldpmp was built without PETSc. */
const ldpmp_linsolve_ops *ldpmp_linsolve_petsc_ops(void);

/** Create a solver through @p ops (NULL: the backend named in @p cfg).
 *  LDPMP_EINVAL when the backend is not built in. */
int ldpmp_linsolve_create_from(const ldpmp_linsolve_ops *ops,
                               const ldpmp_linsolve_config *cfg,
                               ldpmp_linsolve **out);
/** SuiteSparse solver of library @p kind for the pattern (n, colptr,
 *  rowind); the symbolic analysis is done at the first factorisation and
 *  never again. */
int ldpmp_linsolve_create(ldpmp_linsolve_kind kind, size_t n,
                          const int *colptr, const int *rowind,
                          ldpmp_linsolve **out);
int ldpmp_linsolve_factor(ldpmp_linsolve *s, const double *values);
/** Factorise (direct) or set up (iterative) for the matrix @p values with
 *  the preconditioner built from @p pc_values (same pattern): PETSc
 *  solves A x = b by its Krylov method with the preconditioner of P; a
 *  direct solver (or @p pc_values NULL) is ldpmp_linsolve_factor(values).
 *  On several MPI ranks the PETSc backend refuses it (LDPMP_EINVAL). */
int ldpmp_linsolve_factor_pc(ldpmp_linsolve *s, const double *values,
                             const double *pc_values);
int ldpmp_linsolve_solve(ldpmp_linsolve *s, const double *b, double *x);
void ldpmp_linsolve_get_stats(const ldpmp_linsolve *s,
                              ldpmp_linsolve_stats *st);
void ldpmp_linsolve_destroy(ldpmp_linsolve **s);
/** AUTO only: continue with library @p kind (restart: the choice made
 *  before the checkpoint). No-op for an explicitly chosen library and for
 *  backends without a choice. */
/** Per block of the configuration, the MPI rank that owns it when the
 *  solver is distributed over several ranks (PETSc backend under mpiexec);
 *  NULL otherwise. */
const int *ldpmp_linsolve_block_owner(const ldpmp_linsolve *s);
void ldpmp_linsolve_set_active(ldpmp_linsolve *s, ldpmp_linsolve_kind kind);

/* Deprecated names (kept so that existing callers compile; use the
   ldpmp_linsolve_* / LDPMP_LINSOLVE_* names). */
typedef ldpmp_linsolve_kind ldpmp_linear_kind;
#define LDPMP_LINEAR_AUTO LDPMP_LINSOLVE_AUTO
#define LDPMP_LINEAR_KLU LDPMP_LINSOLVE_KLU
#define LDPMP_LINEAR_CHOLMOD LDPMP_LINSOLVE_CHOLMOD
#define LDPMP_LINEAR_UMFPACK LDPMP_LINSOLVE_UMFPACK
#define ldpmp_linear_name ldpmp_linsolve_name

LDPMP_END_DECLS
#endif /* LDPMP_LINSOLVE_H */
