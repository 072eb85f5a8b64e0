/**
 * @file solver.h
 * @brief Quasi-static solver of the LDPM lattice: sparse linear solvers
 *        (KLU, CHOLMOD, UMFPACK behind one interface), boundary conditions
 *        (supports, rigid platens tied to a 6-DOF master), loading channels
 *        over a piecewise-linear time grid, Newton with line search, held
 *        (modified) tangents and step cutting.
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

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------- linear solvers */

typedef enum {
  LDPMP_LINEAR_AUTO = 0, /**< CHOLMOD while the matrix is symmetric positive
                              definite; otherwise KLU (n < 20000) or
                              UMFPACK; the choice is logged */
  LDPMP_LINEAR_KLU = 1,
  LDPMP_LINEAR_CHOLMOD = 2,
  LDPMP_LINEAR_UMFPACK = 3
} ldpmp_linear_kind;

const char *ldpmp_linear_name(ldpmp_linear_kind kind);

typedef struct {
  long analyses;        /**< symbolic analyses (once per pattern) */
  long factorizations;  /**< numeric (re)factorisations */
  long solves;
  double analyze_seconds, factor_seconds, solve_seconds;
  double factor_nnz;    /**< nonzeros of the factor(s) of the last factor */
  ldpmp_linear_kind active; /**< the library in use */
} ldpmp_linsolve_stats;

typedef struct ldpmp_linsolve ldpmp_linsolve;

/**
 * Linear solver for the square CSC pattern (n, colptr, rowind) (sorted row
 * indices, symmetric pattern, arrays must outlive the solver). The symbolic
 * analysis is done at the first factorisation and never again.
 */
int ldpmp_linsolve_create(ldpmp_linear_kind kind, size_t n, const int *colptr,
                          const int *rowind, ldpmp_linsolve **out);
/** Numeric factorisation of @p values (nnz, in the pattern). Returns
 *  LDPMP_ESINGULAR for a singular (or, for CHOLMOD alone, indefinite)
 *  matrix. */
int ldpmp_linsolve_factor(ldpmp_linsolve *s, const double *values);
/** Solve A x = b with the last factorisation (x may alias b). */
int ldpmp_linsolve_solve(ldpmp_linsolve *s, const double *b, double *x);
void ldpmp_linsolve_get_stats(const ldpmp_linsolve *s,
                              ldpmp_linsolve_stats *st);
void ldpmp_linsolve_destroy(ldpmp_linsolve **s);
/** AUTO only: continue with library @p kind (restart: the choice made
 *  before the checkpoint). No-op for an explicitly chosen library. */
void ldpmp_linsolve_set_active(ldpmp_linsolve *s, ldpmp_linear_kind kind);

/* ------------------------------------------------ boundary conditions */

/** Kind of an extended DOF. */
typedef enum {
  LDPMP_DOF_FREE = 0,
  LDPMP_DOF_PRESCRIBED = 1,
  LDPMP_DOF_FORCE = 2
} ldpmp_dof_kind;

/** Platen contact. */
typedef enum {
  LDPMP_CONTACT_BONDED = 0,      /**< translations and rotations tied */
  LDPMP_CONTACT_FRICTIONLESS = 1 /**< only the normal translation tied */
} ldpmp_contact;

/** Boundary conditions on a lattice (opaque builder). */
typedef struct ldpmp_bc ldpmp_bc;

int ldpmp_bc_create(const ldpmp_mesh *mesh, ldpmp_bc **out);
void ldpmp_bc_destroy(ldpmp_bc **bc);

/**
 * Fix (prescribe zero) DOF components @p comp_mask (bit c for DOF c of the
 * node, 0..5 = ux uy uz rx ry rz) of the @p count nodes.
 */
int ldpmp_bc_fix(ldpmp_bc *bc, const size_t *nodes, size_t count,
                 unsigned comp_mask);
/**
 * Add a rigid platen tying @p nodes to a new 6-DOF master placed at their
 * centroid; @p normal_axis (0..2) is the platen normal (used by
 * frictionless contact). All master DOFs start PRESCRIBED zero.
 * @param[out] platen index of the new platen.
 */
int ldpmp_bc_add_platen(ldpmp_bc *bc, const size_t *nodes, size_t count,
                        ldpmp_contact contact, int normal_axis, int *platen);
/** Extended index of component c (0..5) of platen p. */
size_t ldpmp_bc_platen_dof(const ldpmp_bc *bc, int platen, int c);
/** Number of extended DOFs. */
size_t ldpmp_bc_ext_count(const ldpmp_bc *bc);
/** Set an extended DOF's kind and loading channel (channel < 0: value 0).
 *  The value applied is scale * channel value (m, rad or N, N m). */
int ldpmp_bc_set(ldpmp_bc *bc, size_t ext_dof, ldpmp_dof_kind kind,
                 int channel, double scale);

/**
 * The rigid-body modes of the whole specimen (3 translations, 3 rotations
 * about its centroid) left unconstrained by the prescribed DOFs. Writes a
 * human-readable description to @p buf (e.g. "translation y; rotation
 * about z (through 0.01, 0.01, 0.02 m)") and returns the number of free
 * combinations (0: all six are blocked).
 */
int ldpmp_bc_free_rigid_modes(const ldpmp_bc *bc, char *buf, size_t size);

/* ------------------------------------------------------ loading history */

/** A time segment: duration (s), number of steps, step growth ratio
 *  (dt_{i+1} = growth dt_i; 1 = uniform; > 1 for long holds). */
typedef struct {
  double duration;
  long steps;
  double growth;
} ldpmp_segment;

#define LDPMP_CHANNEL_MAX 8
#define LDPMP_SEGMENT_MAX 64

/** Loading: the time grid (segments) and per channel its control kind and
 *  the value at the end of each segment (start value 0, linear in time
 *  within a segment). */
typedef struct {
  size_t segment_count;
  ldpmp_segment segment[LDPMP_SEGMENT_MAX];
  size_t channel_count;
  int channel_force[LDPMP_CHANNEL_MAX]; /**< 0 displacement, 1 force */
  double channel_value[LDPMP_CHANNEL_MAX][LDPMP_SEGMENT_MAX];
} ldpmp_loading;

/** Total number of steps and the time at the end of global step @p step
 *  (1-based; step 0 is t = 0). */
long ldpmp_loading_step_count(const ldpmp_loading *ld);
double ldpmp_loading_time(const ldpmp_loading *ld, long step);
/** Value of channel @p ch at time @p t (piecewise linear). */
double ldpmp_loading_value(const ldpmp_loading *ld, size_t ch, double t);

/* --------------------------------------------------------------- solver */

typedef enum {
  LDPMP_NEWTON_FULL = 0,     /**< refactor every iteration */
  LDPMP_NEWTON_MODIFIED = 1, /**< factor once per step, reuse in it */
  LDPMP_NEWTON_INITIAL = 2   /**< keep one factor across steps; refactor
                                  only when an iteration stalls */
} ldpmp_newton_kind;

typedef struct {
  ldpmp_linear_kind linear;
  ldpmp_newton_kind newton;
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
   *  unloading); default LDPMP_TANGENT_DIFFERENCED */
  ldpmp_tangent_kind tangent;
} ldpmp_solver_options;

void ldpmp_solver_options_defaults(ldpmp_solver_options *o);

typedef struct ldpmp_solver ldpmp_solver;

/** Statistics of one Newton solve (ldpmp_solver_solve). */
typedef struct {
  int iterations;       /**< Newton iterations */
  int factorizations;
  double residual;      /**< final |R| (N), set on success */
  ldpmp_lattice_stats lattice; /**< summed over the evaluations */
} ldpmp_solve_stats;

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
                       ldpmp_solve_stats *st);
/** Commit the trial state of the last successful solve, at time @p t1. */
void ldpmp_solver_accept(ldpmp_solver *s, double t1);
/** Temperature / humidity environment of the run (NULL: none; must
 *  outlive the solver): every solve on [t0, t1] first sets the facet law's
 *  shift factors from ldpmp_environment_step. */
void ldpmp_solver_set_environment(ldpmp_solver *s, const ldpmp_environment *env);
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
/** Nonzeros of the reduced matrix and its size. */
void ldpmp_solver_reduced_size(const ldpmp_solver *s, size_t *n, size_t *nnz);

/** Committed solver state (time, work, force scale, regularisation,
 *  active linear solver, extended values and forces, node DOFs) as bytes,
 *  for checkpoints; the lattice's own state is saved by the lattice. */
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
                                double *lambda, ldpmp_solve_stats *st);

#ifdef __cplusplus
}
#endif
#endif /* LDPMP_SOLVER_H */
