/**
 * @file solver.h
 * @brief Quasi-static solver of the LDPM lattice: reduction to the free
 *        unknowns, Newton with line search and held (modified) tangents on
 *        one time interval. Its parts have their own headers, included
 *        here: linsolve.h (sparse linear solvers), bc.h (boundary
 *        conditions), loading.h (loading history); the time stepping is
 *        the driver's (driver.h).
 *
 * Units: SI (m, rad, N, N m, s, J).
 *
 * Extended DOFs: the 6 DOFs of every node (6a..6a+5) followed by the 6 DOFs
 * of every platen master (6 node_count + 6p ...). Each extended DOF is FREE,
 * PRESCRIBED (zero, or a channel's displacement history times a scale) or
 * FORCE (free, loaded by a channel's force history). A node DOF tied to a
 * platen is a SLAVE: u_s = u_m + theta_m x (x_s - x_m) (translations, bonded
 * contact: all three; frictionless: the platen normal only) and theta_s =
 * theta_m (bonded). The reduced unknowns are the FREE and FORCE DOFs;
 * the reduced tangent T^T K T is assembled through a scatter list built once.
 */
#ifndef LDPMP_SOLVER_H
#define LDPMP_SOLVER_H

#include <stddef.h>
#include "ldpmp/core.h"
#include "ldpmp/lattice.h"
#include "ldpmp/shift.h"
#include "ldpmp/linsolve.h"
#include "ldpmp/bc.h"
#include "ldpmp/loading.h"

LDPMP_BEGIN_DECLS

/* --------------------------------------------------------------- solver */

typedef enum {
  LDPMP_SOLVER_NEWTON_FULL = 0,     /**< refactor every iteration */
  LDPMP_SOLVER_NEWTON_MODIFIED = 1, /**< factor once per step, reuse in it */
  LDPMP_SOLVER_NEWTON_INITIAL = 2   /**< keep one factor across steps; refactor
                                  only when an iteration stalls */
} ldpmp_solver_newton_kind;

typedef struct {
  ldpmp_linsolve_kind linear; /**< SuiteSparse library (backend suitesparse) */
  ldpmp_linsolve_backend backend; /**< default LDPMP_LINSOLVE_BACKEND_SUITESPARSE */
  ldpmp_linsolve_petsc_options petsc; /**< backend petsc */
  ldpmp_solver_newton_kind newton;
  double rtol_force;   /**< residual tolerance relative to the force scale
                            (the larger of the current one and the largest
                            of the converged steps so far) */
  double atol_force;   /**< absolute residual floor (N); <= 0: automatic
                            (1e-10 E l_mean^2) */
  int max_iterations;  /**< per (sub)step */
  int max_cuts;        /**< halvings of a step before giving up */
  int line_search;     /**< nonzero: backtracking on |R| */
  /** tangent of the first max_iterations/2 iterations of a solve (then
   *  the facet law's, which does not stall at kinks of the law: onset,
   *  unloading); default LDPMP_LATTICE_TANGENT_DIFFERENCED */
  ldpmp_lattice_tangent_kind tangent;
} ldpmp_solver_options;

void ldpmp_solver_options_defaults(ldpmp_solver_options *o);

typedef struct ldpmp_solver ldpmp_solver;

/** Statistics of one Newton solve (ldpmp_solver_solve). */
typedef struct {
  int iterations;       /**< Newton iterations */
  int factorizations;
  double residual;      /**< final |R| (N), set on success */
  ldpmp_lattice_stats lattice; /**< summed over the evaluations */
} ldpmp_solver_stats;

/**
 * Create a solver on @p lat with boundary conditions @p bc and loading
 * @p ld (all must outlive the solver). Builds the reduced pattern and the
 * linear solver (analysis at the first factorisation).
 * @return LDPMP_ESINGULAR naming the free rigid-body modes if the supports
 *         leave some unconstrained.
 */
int ldpmp_solver_create(ldpmp_lattice *lat, const ldpmp_bc *bc,
                        const ldpmp_loading *ld,
                        const ldpmp_solver_options *opt, ldpmp_solver **out);
void ldpmp_solver_destroy(ldpmp_solver **s);

/**
 * Newton on the interval (@p t0, @p t1) from the committed state (at t0):
 * the boundary values at t1, the facet laws over dt = t1 - t0. The
 * converged state is left as the trial (ldpmp_solver_trial_values) and is
 * committed only by ldpmp_solver_accept. @p st accumulates (+=) iterations,
 * factorisations and lattice statistics; its residual is set on success.
 * @return LDPMP_ECONVERGE, LDPMP_ENUMERIC or LDPMP_ESINGULAR when Newton
 *         fails (the committed state is untouched; a smaller interval may
 *         succeed), other codes for errors no interval can fix.
 */
int ldpmp_solver_solve(ldpmp_solver *s, double t0, double t1,
                       ldpmp_solver_stats *st);
/** Commit the trial state of the last successful solve, at time @p t1. */
void ldpmp_solver_accept(ldpmp_solver *s, double t1);
/** Temperature / humidity environment of the run (NULL: none; must
 *  outlive the solver): every solve on [t0, t1] first sets the facet law's
 *  shift factors from ldpmp_environment_step. */
void ldpmp_solver_set_environment(ldpmp_solver *s, const ldpmp_environment *env);
/** The environment set by ldpmp_solver_set_environment (NULL: none). */
const ldpmp_environment *ldpmp_solver_environment(const ldpmp_solver *s);
/** Observer of the Newton iterations of ldpmp_solver_solve and
 *  ldpmp_solver_solve_indirect: called after every iteration with its
 *  number within the solve (1-based) and the residual norm |R| (N) it
 *  left. It runs on the solving thread and must not call the solver. */
typedef void (*ldpmp_solver_monitor)(void *user, int iteration,
                                     double residual);
/** Install @p fn (NULL: none) with its @p user pointer. */
void ldpmp_solver_set_monitor(ldpmp_solver *s, ldpmp_solver_monitor fn,
                              void *user);
/** Committed time (s) and cumulative external work (J). */
double ldpmp_solver_time(const ldpmp_solver *s);
double ldpmp_solver_external_work(const ldpmp_solver *s);
/** Extended DOF values of the last solve's trial state. */
const double *ldpmp_solver_trial_values(const ldpmp_solver *s);
/** The lattice, boundary conditions, loading and options it runs on. */
ldpmp_lattice *ldpmp_solver_lattice(const ldpmp_solver *s);
const ldpmp_loading *ldpmp_solver_loading(const ldpmp_solver *s);
const ldpmp_solver_options *ldpmp_solver_get_options(const ldpmp_solver *s);
/** Numbers of node DOFs and extended DOFs. */
void ldpmp_solver_sizes(const ldpmp_solver *s, size_t *dofs,
                        size_t *ext_dofs);

/** Current extended DOF values (node DOFs then platen masters). */
const double *ldpmp_solver_ext_values(const ldpmp_solver *s);
/** Generalised forces on the extended DOFs (reactions at prescribed DOFs,
 *  N or N m) of the committed state. */
const double *ldpmp_solver_ext_forces(const ldpmp_solver *s);
/** Full node displacement/rotation vector (6 node_count). */
const double *ldpmp_solver_displacement(const ldpmp_solver *s);
/** Linear-solver statistics. */
void ldpmp_solver_linear_stats(const ldpmp_solver *s, ldpmp_linsolve_stats *st);
/** The tangent's diagonal shift (it keeps separated fragments from making
 *  the matrix singular; the residual is unchanged). Default (off): 1e-10
 *  of the mean diagonal entry on every entry. That mean is set by the
 *  translational entries and is about 1e-4 of a rotational one, so
 *  Newton's first iteration leaves about 1e-4 of the step's increment in
 *  the rotations (and in the facet strains they enter), while the moment
 *  residual (N m) is already far below the force tolerance (N): the solve
 *  stops there. On: 1e-10 |K_ii| + 1e-14 of the mean on entry i, so every
 *  DOF converges to about 1e-8 of its increment in that iteration. The
 *  adaptive scheme, which compares two solutions of the same step, turns
 *  it on; off keeps runs on a prescribed grid as they were. */
void ldpmp_solver_set_scaled_shift(ldpmp_solver *s, int on);
/** Nonzeros of the reduced matrix and its size. */
void ldpmp_solver_reduced_size(const ldpmp_solver *s, size_t *n, size_t *nnz);

/** Committed solver state (time, work, force scale, regularisation,
 *  active linear solver, extended values and forces, node DOFs) as bytes,
 *  for checkpoints; the lattice's own state (facet states, creep strains)
 *  is saved by the lattice (ldpmp_lattice_state_save). Going back to an
 *  earlier state takes both: restoring only this one leaves the facets as
 *  the last commit left them, and the next solve continues from those. */
size_t ldpmp_solver_state_bytes(const ldpmp_solver *s);
void ldpmp_solver_state_save(const ldpmp_solver *s, void *buf);
/** Restore a saved state (the next solve refactorises). */
void ldpmp_solver_state_load(ldpmp_solver *s, const void *buf);

/* ------------------------------------ indirect displacement control */

/**
 * Weights c (one per extended DOF) of the controlled measure
 * m = c . v = mean over @p nodes_b of u_comp - mean over @p nodes_a of
 * u_comp (component @p comp 0..2; a node tied to a platen contributes
 * through the platen master). @p count_a may be 0 (m is then the mean
 * displacement of the set b). @p c holds ext_dofs values.
 */
int ldpmp_solver_measure_weights(const ldpmp_solver *s, const size_t *nodes_a,
                                 size_t count_a, const size_t *nodes_b,
                                 size_t count_b, int comp, double *c);

/**
 * Newton on the interval (@p t0, @p t1) with the load factor lambda as an
 * extra unknown (bordered Newton, src/solver/control_indirect.c): every
 * prescribed DOF is lambda times its reference value and every force DOF
 * carries lambda times its reference force, the reference being the
 * loading's channel values at the end of its first segment; the
 * constraint c . v = @p m_target closes the system. Each iteration solves
 * K du_R = R and K du_q = q (q = dR/dlambda) with one factorisation, and
 * d lambda follows from the linear constraint. @p lambda holds the
 * committed load factor on entry and the converged one on success. The
 * converged state is the trial (commit with ldpmp_solver_accept); errors
 * as ldpmp_solver_solve. @p c == NULL: the constraint is lambda =
 * @p m_target (plain load control along the same pattern).
 */
int ldpmp_solver_solve_indirect(ldpmp_solver *s, double t0, double t1,
                                const double *c, double m_target,
                                double *lambda, ldpmp_solver_stats *st);

/**
 * Dissipation-based arc-length step (src/solver/control_dissipation.c;
 * Gutierrez 2004, Verhoosel et al. 2009): the bordered Newton of
 * ldpmp_solver_solve_indirect with the constraint that the step releases
 * @p tau (J, > 0) in the secant form
 * 1/2 (R0 lambda - R lambda0) + 1/2 (lambda0 Fref . v - lambda Fref . v0),
 * R = P . g the reaction on the displacement pattern P, Fref the force
 * pattern, index 0 the committed state (docs/formulation.md,
 * "Dissipation-based arc-length control"). The constraint is met to
 * 1e-6 tau. A path that releases nothing (elastic unloading everywhere,
 * or lambda0 = 0) is LDPMP_ESINGULAR; otherwise errors as
 * ldpmp_solver_solve. @p lambda: committed on entry, converged on
 * success (commit with ldpmp_solver_accept).
 */
int ldpmp_solver_solve_dissipation(ldpmp_solver *s, double t0, double t1,
                                   double tau, double *lambda,
                                   ldpmp_solver_stats *st);

/* ------------------------------------------------- deprecated names
 * The names before the one-prefix-per-header rule, kept for one release
 * so that code written against them still compiles; they will be removed
 * in the next release. Define LDPMP_NO_DEPRECATED to hide them. */
#ifndef LDPMP_NO_DEPRECATED
#define LDPMP_NEWTON_FULL LDPMP_SOLVER_NEWTON_FULL
#define LDPMP_NEWTON_MODIFIED LDPMP_SOLVER_NEWTON_MODIFIED
#define LDPMP_NEWTON_INITIAL LDPMP_SOLVER_NEWTON_INITIAL
typedef ldpmp_solver_newton_kind ldpmp_newton_kind;
typedef ldpmp_solver_stats ldpmp_solve_stats;
#endif /* LDPMP_NO_DEPRECATED */

LDPMP_END_DECLS
#endif /* LDPMP_SOLVER_H */
