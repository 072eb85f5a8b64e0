/**
 * @file scheme.h
 * @brief Time-stepping schemes of the run driver (driver.h): the results
 *        of one step, the operation table a scheme implements (content
 *        pointer + ops, as SUNDIALS binds its solvers) and the schemes
 *        ldpmp provides (segment grid, indirect displacement control,
 *        structure-level CVODE). Adding one: docs/driver.md.
 *
 * Units: SI (m, rad, N, N m, s, J).
 */
#ifndef LDPMP_SCHEME_H
#define LDPMP_SCHEME_H

#include <stddef.h>
#include "ldpmp/core.h"
#include "ldpmp/lattice.h"
#include "ldpmp/solver.h"
#include "ldpmp/ts_structure.h"

LDPMP_BEGIN_DECLS

/** Results of one completed (global) step: the unit of output. */
typedef struct {
  long step;            /**< global step index (1-based) */
  double time;          /**< s */
  int iterations;       /**< Newton iterations of the step (all substeps) */
  int cuts;             /**< rejected substeps (grid scheme: halvings) */
  int factorizations;   /**< in this step */
  double residual;      /**< final |R| (N) */
  double external_work; /**< cumulative, J */
  double internal_work; /**< cumulative (facet law), J */
  double dissipated;    /**< J */
  ldpmp_lattice_stats lattice; /**< summed over the step's evaluations */
} ldpmp_scheme_step_info;

/** A solved substep handed to a scheme for its verdict. */
typedef struct {
  long step;     /**< the global step being advanced (1-based) */
  double t_begin, t_end; /**< the global step's interval (s) */
  double t0, t1; /**< the substep just tried (s) */
  int status;    /**< LDPMP_SUCCESS, or the solver's error code (Newton
                      failure LDPMP_ECONVERGE, LDPMP_ENUMERIC,
                      LDPMP_ESINGULAR) */
  const ldpmp_solver_stats *stats; /**< of this attempt */
  int rejected;  /**< substeps rejected so far in this global step */
} ldpmp_scheme_trial;

/** A scheme's verdict on a trial. */
typedef enum {
  LDPMP_SCHEME_ACCEPT = 0, /**< commit the trial state and go on */
  LDPMP_SCHEME_REJECT = 1  /**< drop it; propose again from t0 */
} ldpmp_scheme_verdict;

/**
 * Operations of a time-stepping scheme. The driver's loop for global step
 * n (from the committed time t):
 *
 *     begin_step(n, t, &t_end)
 *     while t < t_end:
 *         propose(t, t_end, &t1)             t < t1 <= t_end
 *         status = ldpmp_solver_solve(solver, t, t1, &stats)
 *         judge(solver, trial, &verdict)     error estimate, step control
 *         ACCEPT: ldpmp_solver_accept(solver, t1); t = t1
 *         REJECT: t unchanged
 *     end_step(n)                            statistics for the row
 *
 * judge() sees the solver with the trial state still in place (its
 * ldpmp_solver_trial_* accessors), so an error estimate can be computed
 * there; a nonzero return from judge() ends the run with that error
 * (e.g. the smallest step is reached). A scheme that integrates a whole
 * step itself (a structure-level SUNDIALS integrator) sets advance(); the
 * driver then calls it instead of the loop above.
 * Optional members may be NULL.
 */
typedef struct ldpmp_scheme_ops {
  const char *name;
  /** Planned number of global steps, -1 if not known in advance
   *  (progress display, checkpoint validation). Optional. */
  long (*step_count)(void *content);
  /** Whether the history ends at committed time @p t after step @p step. */
  int (*finished)(void *content, long step, double t);
  /** Start global step @p step (1-based) at time @p t; set its end. */
  int (*begin_step)(void *content, long step, double t, double *t_end);
  /** End of the next substep from @p t. */
  int (*propose)(void *content, double t, double t_end, double *t1);
  /** Verdict on a solved (or failed) substep. */
  int (*judge)(void *content, ldpmp_solver *solver,
               const ldpmp_scheme_trial *trial, ldpmp_scheme_verdict *verdict);
  /** Optional: the whole global step at once (replaces propose/judge). */
  int (*advance)(void *content, ldpmp_solver *solver, double t,
                 double t_end, ldpmp_scheme_step_info *info);
  /** Optional: per-step statistics written as extra output columns, after
   *  the driver's own. Names stay valid as long as the scheme lives. */
  size_t (*column_count)(void *content);
  const char *(*column_name)(void *content, size_t i);
  void (*column_values)(void *content, double *values);
  /** Optional: scheme state carried by checkpoints (bytes, save, load). */
  size_t (*state_bytes)(void *content);
  void (*state_save)(void *content, void *buf);
  int (*state_load)(void *content, const void *buf);
  void (*destroy)(void *content);
  /** Optional: the fraction (0..1) of the scheme's horizon reached at
   *  committed time @p t after step @p step (progress display; schemes
   *  whose step count is not known in advance). */
  double (*fraction)(void *content, long step, double t);
} ldpmp_scheme_ops;

/** A scheme: content plus its operations. */
typedef struct {
  void *content;
  const ldpmp_scheme_ops *ops;
} ldpmp_scheme;

/**
 * The prescribed segment grid of @p ld (ldpmp_loading_time) with step
 * cutting: a substep that fails to converge is halved (at most
 * @p max_cuts times per step), after a cut the substep grows by 1.5 up to
 * the end of the step. @p ld must outlive the scheme.
 */
int ldpmp_scheme_grid_create(const ldpmp_loading *ld, int max_cuts,
                             ldpmp_scheme *out);

/** The same global steps, each solved as @p substeps equal substeps
 *  (>= 1; 1 is ldpmp_scheme_grid_create): a grid refined by that factor
 *  whose rows fall on the prescribed grid's step ends. */
int ldpmp_scheme_grid_refined_create(const ldpmp_loading *ld, int max_cuts,
                                     long substeps, ldpmp_scheme *out);

/** Options of the indirect displacement control scheme. */
typedef struct {
  /** Weights of the controlled measure m = c . v, one per extended DOF
   *  (ldpmp_solver_measure_weights); copied at creation. */
  const double *weights;
  double increment;     /**< measure increment of the first step (m, > 0) */
  double min_increment; /**< smallest increment after cuts (m); <= 0:
                             increment / 2^max_cuts */
  double max_increment; /**< largest increment after growth (m); <= 0:
                             increment */
  double target;        /**< the run ends when m reaches it (m; its sign is
                             the direction) */
  double rate;          /**< |dm/dt| (m/s): a step of dm lasts |dm| / rate */
  int easy_iterations;  /**< grow the increment after a step that converged
                             in at most this many iterations, no cut */
  double growth;        /**< growth (and, inversely, cut) factor, > 1 */
  int max_cuts;         /**< consecutive cuts before the run stops */
  long max_steps;       /**< stop after this many steps (<= 0: no limit) */
  /** Optional start under load control on the same pattern: while the
   *  dissipated energy is at most switch_dissipation (J) the load factor
   *  advances by lambda_increment per step; then the measure takes over.
   *  switch_dissipation < 0 (default): indirect control from the start. */
  double switch_dissipation;
  double lambda_increment;
  /** Shrink the next increment by @c growth after a step that needed more
   *  than this many Newton iterations (cut attempts included); <= 0: off.
   *  Default 8. */
  int hard_iterations;
  /** Dissipated energy per step aimed at (J, > 0; <= 0: off, the
   *  default): after each step of the measure the next increment is scaled
   *  by dissipation_increment / (the step's dissipation), within
   *  [1/growth^2, growth], so that steps shorten before the crack runs
   *  (docs/formulation.md, "Indirect displacement control"). */
  double dissipation_increment;
  /** Dissipation-based arc-length control (ldpmp_solver_solve_dissipation)
   *  after the measure: arc_dissipation > 0 (J) is the energy released in
   *  the first such step (<= 0: off, the default). It takes over from the
   *  measure at the start of a step once the dissipated energy exceeds
   *  arc_switch_dissipation (J, default 0), or within a step whose measure
   *  increment finds no equilibrium after its cuts; it hands the step
   *  back to the measure when it cannot release its energy (the path
   *  would unload elastically everywhere, or no convergence down to
   *  arc_min_dissipation), and takes over again once the measure has
   *  dissipated the release it could not meet (the cuts of its attempts
   *  do not shorten the measure's increment). The released energy per
   *  step grows by @c growth after easy steps and shrinks after hard
   *  ones, within [arc_min_dissipation, arc_max_dissipation] (<= 0:
   *  arc_dissipation / 2^max_cuts and arc_dissipation). An arc step lasts
   *  the last step's measure increment over @c rate (bounded by
   *  [min_increment, max_increment]); near the target the measure lands
   *  the run on it. docs/formulation.md, "Dissipation-based arc-length
   *  control". */
  double arc_dissipation;
  double arc_min_dissipation;
  double arc_max_dissipation;
  double arc_switch_dissipation;
} ldpmp_scheme_indirect_options;

void ldpmp_scheme_indirect_options_defaults(ldpmp_scheme_indirect_options *o);

/**
 * Indirect displacement control (src/driver/scheme_indirect.c): the load
 * factor lambda scales the loading's reference pattern (its channel values
 * at the end of the first segment) and each step advances the measure by
 * the current increment (ldpmp_solver_solve_indirect), cut by @c growth
 * on failure and grown by it after easy steps; optionally the
 * dissipation-based arc-length control takes over (arc_dissipation).
 * Extra columns: load_factor, measure, increment (of the measure in the
 * step), control (0 load, 1 measure, 2 dissipation), step_dissipation (J,
 * the facets' dissipated energy in the step), arc_tau (J, the release
 * prescribed in an arc step, else 0). The scheme's state (lambda,
 * measure, increments, phase) is checkpointed.
 * @p solver must outlive the scheme.
 */
int ldpmp_scheme_indirect_create(ldpmp_solver *solver,
                                 const ldpmp_scheme_indirect_options *opt,
                                 ldpmp_scheme *out);

/**
 * Scheme "structure": the viscous state of the whole lattice under one
 * CVODE integrator (ldpmp_ts_structure, include/ldpmp/ts_structure.h) on
 * @p solver (at t = 0; its loading's step ends become the output times).
 * For viscoelastic histories without damage or compaction; stops with
 * LDPMP_EFAILED if a facet reaches a boundary. Restart continues to the
 * tolerance (CVODE re-initialised), not bit for bit.
 */
int ldpmp_scheme_structure_create(ldpmp_solver *solver,
                                  const ldpmp_ts_structure_options *opt,
                                  ldpmp_scheme *out);

/** Options of the adaptive global step (src/driver/scheme_adaptive.c). */
typedef struct {
  double rtol;         /**< relative tolerance on node translations and
                            creep strains (default 1e-4), per unit of log
                            time (docs/formulation.md, "Adaptive global
                            step") */
  double atol;         /**< absolute tolerance on creep strains (1);
                            displacements: atol times the specimen's largest
                            side; <= 0 (default): 1e-4 rtol */
  double initial_step; /**< s; <= 0 (default): the loading grid's first */
  double min_step;     /**< s; <= 0 (default): 1e-18 of the history (a
                            step below 1e-12 of its start time also stops
                            the run) */
  double max_step;     /**< s; <= 0 (default): none */
  int max_rejections;  /**< rejections in a row before the run stops (20) */
  /** Nonzero: each global step ends where the last
   *  ldpmp_scheme_adaptive_follow() call said (or at a segment end before
   *  it), with as many accepted steps as the tolerance needs (the
   *  reference run of an error estimate, on another run's output times). */
  int follow;
} ldpmp_scheme_adaptive_options;

void ldpmp_scheme_adaptive_options_defaults(ldpmp_scheme_adaptive_options *o);

/**
 * Scheme "adaptive": the paper's scheme (either facet integrator) with the
 * global step chosen from a local error estimate. Each attempted step h is
 * solved once whole and once as two halves from the same restored solver
 * and lattice state; the difference, root-mean-square over the node
 * translations (against theirs) and over the facets' creep strains
 * (against the facet strains), divided by (2^p - 1) (p = 2, 1 with the
 * Eyring shift) and by min(1, h/t), is the error E (<= 1: the two halves
 * are accepted). Next step: PI controller on the step in log time, h/t;
 * rejection: the state of the step start is restored. Steps end exactly
 * at segment ends; each accepted step is a global step (a row). Node
 * rotations are not in the norm; the solver is switched to the scaled
 * diagonal shift (ldpmp_solver_set_scaled_shift) so that both solutions
 * are converged in every DOF, and the Newton tolerance must lie well
 * below rtol (ldpmp run sets it to 1e-3 rtol).
 * Extra columns: local_error (E), local_error_u_m, local_error_creep
 * (largest differences), step_s, rejected_steps. Checkpoints carry the
 * controller state: a restart continues bit for bit. @p solver must
 * outlive the scheme.
 */
int ldpmp_scheme_adaptive_create(ldpmp_solver *solver,
                                 const ldpmp_scheme_adaptive_options *opt,
                                 ldpmp_scheme *out);
/** Follow mode: end the next global step of @p scheme (adaptive, created
 *  with follow set) at @p t_end. */
int ldpmp_scheme_adaptive_follow(ldpmp_scheme *scheme, double t_end);

/* ------------------------------------------------- deprecated names
 * The names before the one-prefix-per-header rule, kept for one release
 * so that code written against them still compiles; they will be removed
 * in the next release. Define LDPMP_NO_DEPRECATED to hide them. */
#ifndef LDPMP_NO_DEPRECATED
typedef ldpmp_scheme_step_info ldpmp_step_info;
typedef ldpmp_scheme_indirect_options ldpmp_indirect_options;
typedef ldpmp_scheme_adaptive_options ldpmp_adaptive_options;
#define ldpmp_indirect_options_defaults ldpmp_scheme_indirect_options_defaults
#define ldpmp_adaptive_options_defaults ldpmp_scheme_adaptive_options_defaults
#endif /* LDPMP_NO_DEPRECATED */

LDPMP_END_DECLS
#endif /* LDPMP_SCHEME_H */
