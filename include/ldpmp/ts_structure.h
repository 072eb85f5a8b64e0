/**
 * @file ts_structure.h
 * @brief Structure-level time integration of a viscoelastic lattice: the
 *        internal variables of every facet (viscous strains of every
 *        Maxwell unit) under ONE CVODE integrator, equilibrium enforced
 *        algebraically at every right-hand side with the glassy stiffness
 *        (one sparse factorisation per run).
 *
 * Formulation (docs/formulation.md, "Structure-level time integration"):
 * state y = the viscous strains e_mu (3 per unit: ND, M, L) of every facet
 * and unit, plus every facet's viscous dissipation density (for the
 * energies; absolute tolerance atol 1e-3 E_D). For a state y and time t, the unit
 * stresses are sigma_mu = E_mu (eps_D - e_mu), the volumetric stress
 * E_V eps_V and the long-term unit E_long eps_D (Eqs. 9-10), so the
 * internal forces are K_g u - G y with the glassy (instantaneous) stiffness
 * K_g, constant while no facet damages. Equilibrium with the prescribed
 * DOFs of the loading at t is then the linear solve
 *   K_g,rr u_r = f_ext,r(t) - [T^T f_int(u_p(t), y)]_r,
 * and the rate equations (Eqs. 10-12) give
 *   de_mu/dt = sigma_mu / (E_mu theta_mu a_sigma(|sigma_D|)).
 * CVODE BDF, Newton on the exact Jacobian (default): the Newton matrix
 * condensed on the displacements, factorised by KLU when CVODE rebuilds
 * it (with the Eyring shift from Jacobian data re-evaluated at every
 * rebuild), the facet-local part (a diagonal plus a rank-one term per
 * facet) inverted by Sherman-Morrison; or, with krylov set, Newton-Krylov:
 * SPGMR with difference-quotient Jacobian-vector products, preconditioned
 * by the facet-local Jacobian.
 *
 * Valid range: the V-D split, no facet on a fracture, friction or
 * compaction boundary. With fracture or compaction on, the state is checked
 * after every internal step against the facet law's boundaries
 * (ldpmp_facet_advance at dt = 0): a facet that would damage or compact
 * stops the run with LDPMP_EFAILED naming facet, time and cause.
 */
#ifndef LDPMP_TS_STRUCTURE_H
#define LDPMP_TS_STRUCTURE_H

#include <stddef.h>
#include "ldpmp/solver.h"

LDPMP_BEGIN_DECLS

typedef struct {
  double rtol;     /**< CVODE relative tolerance (default 1e-6) */
  double atol;     /**< absolute tolerance on viscous strains (1);
                        <= 0 (default): rtol times the loading's strain
                        scale (the RMS deviatoric facet strain of the
                        glassy response at the largest segment-end load) */
  long max_steps;  /**< internal steps per advance (default 1000000) */
  int krylov;      /**< 0 (default): Newton on the exact Jacobian solved
                        directly; nonzero: SPGMR (Newton-Krylov) */
  int precondition; /**< with krylov: nonzero (default): facet-local
                         preconditioner */
  int max_krylov;  /**< with krylov: SPGMR Krylov dimension (default 5) */
} ldpmp_ts_structure_options;

void ldpmp_ts_structure_options_defaults(ldpmp_ts_structure_options *o);

/** Counters (cumulative, or per advance as returned by advance). */
typedef struct {
  long steps;          /**< CVODE internal steps */
  long rhs_evals;      /**< right-hand sides (CVODE + difference quotients) */
  long nonlin_iters;   /**< Newton iterations */
  long lin_iters;      /**< SPGMR iterations */
  long prec_setups, prec_solves; /**< facet-local Jacobian evaluations and
                                      solves (direct solver or
                                      preconditioner) */
  long err_test_fails; /**< error-test failures */
  long conv_fails;     /**< nonlinear convergence failures */
  long reinits;        /**< re-initialisations (load-rate jumps) */
  int order;           /**< order of the last step */
  double last_step;    /**< size of the last step, s */
  double local_error;  /**< CVODE's estimated local error of its last step
                            in units of the tolerance (weighted RMS norm,
                            <= 1 for an accepted step; current value) */
  long solves;         /**< sparse equilibrium solves (one per RHS and
                            output) */
  long factorizations; /**< factorisations of the glassy stiffness (1 per
                            run) */
  long newton_factorizations; /**< factorisations of the Newton matrix on
                                   the displacements (direct solver: when
                                   CVODE rebuilds its Newton matrix) */
  long newton_solves;  /**< solves with it (one per Newton iteration) */
  long facet_evals;    /**< facet rate evaluations (facets x RHS) */
  double seconds_solve, seconds_strain, seconds_assembly, seconds_facet,
      seconds_total;   /**< CPU time (s): sparse solves, strains, force
                            assembly, facet rates, everything */
} ldpmp_ts_structure_stats;

typedef struct ldpmp_ts_structure ldpmp_ts_structure;

/**
 * Create the integrator on solver @p s (its lattice, boundary conditions
 * and loading; at step 0, the lattice in its virgin state). Factorises the
 * reduced glassy stiffness. Errors: LDPMP_EINPUT (classical split, or a
 * material that is not viscoelastic-only ready), LDPMP_ESINGULAR.
 */
int ldpmp_ts_structure_create(ldpmp_solver *s,
                              const ldpmp_ts_structure_options *opt,
                              ldpmp_ts_structure **out);
void ldpmp_ts_structure_destroy(ldpmp_ts_structure **ts);

/**
 * Integrate to @p t_out (> current time; segment ends are hit exactly with
 * CVODE's stop time, output by CVODE's interpolant) and write the state at
 * t_out into the solver and its lattice: extended values and forces,
 * displacements, committed facet states (stresses, unit stresses, creep
 * strains, work and dissipated energy), time; the solver's external work
 * grows by the trapezoid of forces times increments since the last output.
 * @p delta (may be NULL) receives the counters of this advance (order and
 * last_step: current values).
 */
int ldpmp_ts_structure_advance(ldpmp_ts_structure *ts, double t_out,
                               ldpmp_ts_structure_stats *delta);

/** Cumulative counters. */
void ldpmp_ts_structure_get_stats(const ldpmp_ts_structure *ts,
                                  ldpmp_ts_structure_stats *st);

/** Restart state (the viscous state at the last output time, the last
 *  output's values and forces): a restored integrator re-initialises CVODE
 *  there, so a restarted run continues to the tolerance, not bit for bit
 *  (the BDF history starts anew). */
size_t ldpmp_ts_structure_state_bytes(const ldpmp_ts_structure *ts);
void ldpmp_ts_structure_state_save(const ldpmp_ts_structure *ts, void *buf);
int ldpmp_ts_structure_state_load(ldpmp_ts_structure *ts, const void *buf);

LDPMP_END_DECLS
#endif /* LDPMP_TS_STRUCTURE_H */
