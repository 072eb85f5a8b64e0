/**
 * @file material.h
 * @brief The LDPM-P facet law: parameters, per-facet state, and two
 *        integrators (the paper's explicit exponential scheme and CVODE)
 *        of the same rate equations, each bound through an operation
 *        table (src/material/facet_impl.h).
 *
 * Units: SI throughout (Pa, m, s, J/m^3). Equation numbers refer to
 * shared/reference/ldpm-p-paper.md; every decision the paper leaves open is
 * written down in docs/formulation.md, section "Facet law".
 *
 * Strain / stress component order used by every array of this header:
 *   eps   [0]=eps_V, [1]=eps_N, [2]=eps_M, [3]=eps_L   (total strains, 1)
 *   sigma [0]=sigma_V, [1]=sigma_ND, [2]=sigma_M, [3]=sigma_L  (Pa)
 * with sigma_N = sigma_V + sigma_ND and eps_ND = eps_N - eps_V (Eq. 5).
 *
 * Ownership: ldpmp_material and ldpmp_facet_state are plain structs owned
 * by the caller (memcpy-able). ldpmp_facet_integrator is an opaque
 * workspace, ONE PER THREAD (it holds the SUNContext and CVODE memory).
 */
#ifndef LDPMP_MATERIAL_H
#define LDPMP_MATERIAL_H

#include <stddef.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

/** Maximum number of Maxwell units of the deviatoric chain (PEEK has 16). */
#define LDPMP_CHAIN_MAX 16

/** Boltzmann constant (J/K), for sigma_D0 = k T / V. */
#define LDPMP_BOLTZMANN 1.380649e-23

/** Volumetric-deviatoric split (the paper) or the classical LDPM N-T split. */
typedef enum {
  LDPMP_SPLIT_VD = 0,       /**< Eqs. 5, 9-12, 24: E_V, E_D from E, nu */
  LDPMP_SPLIT_CLASSICAL = 1 /**< normal modulus E0 = E, shear alpha*E0; eps_V
                                 ignored; nu capped at 0.25 */
} ldpmp_split;

/** Frictional shear strength law under compression. */
typedef enum {
  LDPMP_FRICTION_EXPONENTIAL = 0, /**< Eq. 36 */
  LDPMP_FRICTION_LINEAR = 1       /**< Eq. 37 */
} ldpmp_friction_law;

/** What the fracture/friction boundaries do on a facet longer than its
 *  characteristic length (docs/formulation.md, "Snap-back"). */
typedef enum {
  LDPMP_SNAPBACK_REGULARISE = 0, /**< default: the strength of such a facet
                                      is scaled by sqrt(s l_c / l) and w_f by
                                      its inverse (l_c = K w_f / B of the
                                      current state, s =
                                      LDPMP_SNAPBACK_MARGIN), so that it
                                      dissipates the fracture energy of the
                                      law, B w_f per unit area */
  LDPMP_SNAPBACK_OFF = 1         /**< the unregularised law (for studies):
                                      long facets snap back and dissipate
                                      more than B w_f per unit area */
} ldpmp_snapback;

/** The regularised facet sits at this fraction of its (scaled)
 *  characteristic length: its softening slope at the peak is
 *  -K s / (1 - s) = -9 K, finite. Facets shorter than s l_c are unchanged. */
#define LDPMP_SNAPBACK_MARGIN 0.9

/** One Maxwell unit of the generalized Leonov chain. */
typedef struct {
  double E_mu;     /**< deviatoric modulus of the unit, Pa (> 0) */
  double theta_mu; /**< relaxation time, s (> 0); eta_0,mu = E_mu theta_mu */
} ldpmp_maxwell_unit;

/** Facet material parameters (SI). Fill with ldpmp_material_defaults(),
 *  set fields, then call ldpmp_material_finalize(). */
typedef struct {
  ldpmp_split split;     /**< default LDPMP_SPLIT_VD */
  double E;              /**< Young's modulus, Pa (classical: E0, normal
                              facet modulus) */
  double nu;             /**< Poisson ratio, (-1, 0.5) (VD only) */
  double alpha_classical;/**< classical split: shear/normal ratio, (0, 1] */

  /* generalized Leonov chain on the deviatoric components (ND, M, L) */
  size_t chain_count;                        /**< 0 .. LDPMP_CHAIN_MAX */
  ldpmp_maxwell_unit chain[LDPMP_CHAIN_MAX]; /**< the Maxwell units */
  double E_long;   /**< long-term (rubbery) unit, theta = infinity, Pa;
                        < 0 (default): E_D - sum E_mu (the remainder) */
  double sigma_D0; /**< characteristic deviatoric stress of Eq. 12, Pa;
                        INFINITY (default) = linear viscoelastic, unless
                        activation_volume > 0 */
  double temperature;       /**< K, for sigma_D0 = k T / V */
  double activation_volume; /**< m^3; > 0 selects sigma_D0 = k T / V */

  /* fracture (Eqs. 25-33) and friction (Eqs. 35-37) */
  int fracture;   /**< nonzero: fracture / frictional boundaries active */
  double f_t;     /**< tensile strength, Pa */
  double f_s;     /**< shear strength, Pa */
  double G_ft;    /**< tensile fracture energy, J/m^2 */
  double G_fs;    /**< shear fracture energy, J/m^2 */
  double mu0;     /**< friction coefficient, 1 */
  double n_t;     /**< exponent of Eq. 27, 1 */
  ldpmp_friction_law friction; /**< default exponential (Eq. 36) */
  ldpmp_snapback snapback;      /**< default LDPMP_SNAPBACK_REGULARISE */

  /* compaction (Eq. 34) */
  int compaction; /**< nonzero: compaction boundary active */
  double f_Nc0;   /**< compaction onset stress, Pa (also used by Eq. 36) */
  double H_c0;    /**< initial hardening modulus, Pa */
  double eps_Ncf; /**< asymptotic (lock) strain, 1, > eps_Nc0 */

  /* derived by ldpmp_material_finalize() */
  double E_V;     /**< E/(1-2nu) (classical: E0), Pa */
  double E_D;     /**< E/(1+nu) (classical: alpha E0), Pa */
  double alpha;   /**< E_D / E_V */
  double w_ft;    /**< G_ft / f_t, m */
  double w_fs;    /**< G_fs / f_s, m */
  double eps_Nc0; /**< f_Nc0 / E_V */
  double E_long_eff; /**< resolved long-term modulus, Pa */
  int finalized;  /**< set by finalize */
} ldpmp_material;

/** Epoxy-like defaults: E = 3 GPa, nu = 0.35, no chain (elastic deviatoric
 *  response), linear viscosity, fracture and compaction off but with
 *  typical values filled in (f_t 60 MPa, f_s 90 MPa, G_ft 200 J/m^2, G_fs
 *  1000 J/m^2, mu0 0.2, n_t 0.2, f_Nc0 150 MPa, H_c0 0.1 E, eps_Ncf 0.2). */
void ldpmp_material_defaults(ldpmp_material *m);

/**
 * Derive E_V, E_D, alpha, w_ft, w_fs, eps_Nc0, sigma_D0 (from T and V) and
 * validate every parameter. On failure returns LDPMP_EINPUT with a message
 * and sets *bad_field (if bad_field != NULL) to the name of the offending
 * field of ldpmp_material, e.g. "f_s", "nu", "chain" (the unit moduli
 * together), "chain[2].theta_mu" (one unit; the string lives in a
 * per-thread buffer until the next call).
 */
int ldpmp_material_finalize(ldpmp_material *m, const char **bad_field);

/** Strength limit sigma_t0(omega) of Eq. 30 (Pa), omega in [0, pi/2],
 *  evaluated in the rationalised form that has no removable singularity
 *  (docs/formulation.md). */
double ldpmp_material_strength_t0(const ldpmp_material *m, double omega);
/** w_f(omega) of Eq. 27 (m). */
double ldpmp_material_wf(const ldpmp_material *m, double omega);
/** Frictional shear strength sigma_s0(sigma_N) of Eq. 36 or 37 (Pa). */
double ldpmp_material_friction_s0(const ldpmp_material *m, double sigma_N);
/** Compaction boundary sigma_bc(eps_N^eq) of Eq. 34 (Pa) and its slope
 *  (Pa, may be NULL); -INFINITY at or beyond the lock strain -eps_Ncf. */
double ldpmp_material_compaction_boundary(const ldpmp_material *m,
                                          double eps_Neq, double *slope);

/** Longest facet (m) whose softening does not snap back under strain
 *  control, estimated as E_D min(G_ft/f_t^2, G_fs/f_s^2) (pure tension with
 *  eps_V = 0, pure shear): the characteristic length l_ch. Unregularised
 *  (LDPMP_SNAPBACK_OFF), longer facets dissipate more than G_f per unit
 *  area; the default rule scales their strength (docs/formulation.md,
 *  "Snap-back"). INFINITY without fracture. */
double ldpmp_material_snapback_length(const ldpmp_material *m);

/** Strength factor rho = min(1, sqrt(s l_ch / l)) that the regularisation
 *  applies to a facet of length @p length in pure tension (eps_V = 0) or
 *  pure shear, l_ch = ldpmp_material_snapback_length(), s =
 *  LDPMP_SNAPBACK_MARGIN (1 with LDPMP_SNAPBACK_OFF or without fracture).
 *  States with a higher strength (friction under compression) get a
 *  smaller factor at run time. */
double ldpmp_material_strength_factor(const ldpmp_material *m, double length);

/** What the snap-back rule does (or, with LDPMP_SNAPBACK_OFF, would do) to
 *  a set of facets, before any step, in pure tension or shear. */
typedef struct {
  size_t count;        /**< facets surveyed */
  size_t regularised;  /**< facets with length > s l_ch (factor < 1) */
  double fraction;     /**< regularised / count */
  double factor_mean;  /**< mean strength factor over the regularised ones
                            (1 if none) */
  double factor_worst; /**< smallest factor (1 if none) */
  double length_max;   /**< longest facet, m */
  double l_ch;         /**< ldpmp_material_snapback_length(), m */
  double size_scale;   /**< s l_ch / length_max (<= 1: the factor by which
                            the particle sizes would have to shrink so that
                            no facet needs the rule; > 1: none needs it) */
} ldpmp_snapback_survey;

/** Survey @p n facet lengths (m) under the rule of material @p m. */
void ldpmp_material_snapback_survey(const ldpmp_material *m,
                                    const double *lengths, size_t n,
                                    ldpmp_snapback_survey *out);

/** Per-facet state: plain, fixed size, memcpy-able. Stresses are
 *  "effective" (undamaged) where so noted. */
typedef struct {
  double sig_V_eff;   /**< effective volumetric stress, Pa */
  double sig_D_eff[3];/**< effective deviatoric stress (ND, M, L) = sum of
                           the units + long-term unit, Pa */
  double damage;      /**< fracture/friction damage d in [0, 1) */
  double wN_max;      /**< max normal crack opening (w_V + w_ND)_max, m */
  double wT_max;      /**< max shear crack opening, m */
  double w_eq_max;    /**< w_max^eq of Eq. 28, m */
  double epsN_eq_max; /**< max eps_N^eq reached (>= 0), for Eq. 26 */
  double epsT_max;    /**< max eps_T reached, for Eq. 26 */
  double epsN_eq_min; /**< min eps_N^eq reached (<= 0), compaction history */
  double eps_old[4];  /**< total strains of the state (V, N, M, L) */
  double sigma[4];    /**< stresses of the state (V, ND, M, L), Pa */
  double eps_crack[4];/**< crack strains (V, ND, M, L), Eq. 29 */
  double eps_creep[3];/**< creep strains (ND, M, L) = eps_D - sigma_D,eff/E_D */
  double work;        /**< cumulative work density int sigma . d eps, J/m^3 */
  double dissipated;  /**< work - stored energy, J/m^3 */
  double h_last;      /**< last CVODE internal step, s (0: none yet) */
  int compacted;      /**< nonzero once on the compaction boundary */
  /* last, so that only the units in use need copying */
  double sig_mu[LDPMP_CHAIN_MAX][3]; /**< Maxwell unit stresses on (ND,M,L),
                                          effective, Pa */
} ldpmp_facet_state;

/** Virgin state: zero stresses and history. */
void ldpmp_facet_state_init(const ldpmp_material *m, ldpmp_facet_state *s);

typedef enum {
  LDPMP_INTEGRATOR_EXPLICIT = 0, /**< Eqs. 13-17 + return to the boundaries */
  LDPMP_INTEGRATOR_CVODE = 1     /**< CVODE BDF/Newton, analytic dense Jacobian */
} ldpmp_integrator_kind;

typedef struct {
  double rtol;     /**< CVODE relative tolerance (default 1e-6) */
  double atol;     /**< CVODE absolute tolerance on unit stresses, Pa
                        (default 1e-3) */
  long max_steps;  /**< CVODE max internal steps per advance (default 5000) */
  double overstress_time; /**< s. CVODE only: > 0 poses fracture/friction
                               damage as the overstress ODE
                               dd/dt = <phi>/overstress_time (phi the
                               boundary violation / f_t; analytic Jacobian
                               row); converges to the rate-independent law
                               at first order as it tends to 0.
                               0 (default): the rate-independent return at
                               each step end, as the explicit scheme. */
} ldpmp_integrator_options;
void ldpmp_integrator_options_defaults(ldpmp_integrator_options *o);

/** Statistics accumulated by ldpmp_facet_advance (zero-initialise). */
typedef struct {
  long advances;  /**< calls */
  long steps;     /**< integrator steps (explicit: 1 per advance) */
  long rhs_evals; /**< right-hand side evaluations (CVODE) */
  long jac_evals; /**< Jacobian evaluations (CVODE) */
  long failures;  /**< CVODE error-test + nonlinear failures; failed advances */
  long damage_solves; /**< return-mapping solves on a boundary */
} ldpmp_facet_stats;

typedef struct ldpmp_facet_integrator ldpmp_facet_integrator;

/** Create a workspace for material @p m (finalized; must outlive it and
 *  must not change while the workspace is in use: constants derived from it
 *  are computed here, once, for the hot path). */
int ldpmp_facet_integrator_create(const ldpmp_material *m,
                                  ldpmp_integrator_kind kind,
                                  const ldpmp_integrator_options *opt,
                                  ldpmp_facet_integrator **out);
/** NULL-safe; sets *w to NULL. */
void ldpmp_facet_integrator_destroy(ldpmp_facet_integrator **w);
ldpmp_integrator_kind ldpmp_facet_integrator_kind(const ldpmp_facet_integrator *w);

/**
 * Advance one facet from t_n to t_n + dt, strains linear in time over the
 * step (dt >= 0; dt = 0 is an instantaneous, elastic-glassy response).
 * eps_old/eps_new: total strains at t_n and t_n+1 (order V, N, M, L).
 * sigma out: (sigma_V, sigma_ND, sigma_M, sigma_L) at t_n+1, Pa.
 * tangent out (may be NULL): 4x4 row-major d sigma[a] / d eps_new[b]:
 * consistent for the viscoelastic and compaction parts, secant for damage
 * (docs/formulation.md). @p old is never modified. length = l_ij (m).
 * Returns LDPMP_SUCCESS or LDPMP_ENUMERIC / LDPMP_EINVAL (message names the
 * problem); never returns NaN silently.
 */
int ldpmp_facet_advance(ldpmp_facet_integrator *w, double length,
                        const double eps_old[4], const double eps_new[4],
                        double dt, const ldpmp_facet_state *old,
                        ldpmp_facet_state *new_state, double sigma[4],
                        double tangent[16], ldpmp_facet_stats *stats);

/**
 * Mixed strain/stress control of one facet step (for drivers and tests):
 * components a with stress_controlled[a] != 0 have their strain eps_new[a]
 * solved by Newton (with the tangent of ldpmp_facet_advance) so that the
 * stress measure S_a equals target[a], where S_0 = sigma_V,
 * S_1 = sigma_N = sigma_V + sigma_ND, S_2 = sigma_M, S_3 = sigma_L (Pa).
 * On entry eps_new holds the prescribed strains and the initial guess of
 * the controlled ones; on exit the solution. *iterations (may be NULL)
 * receives the Newton iterations. Returns LDPMP_ECONVERGE if Newton fails
 * (e.g. a stress target above the strength), or an advance error.
 */
int ldpmp_facet_advance_mixed(ldpmp_facet_integrator *w, double length,
                              const double eps_old[4], double eps_new[4],
                              const int stress_controlled[4],
                              const double target[4], double dt,
                              const ldpmp_facet_state *old,
                              ldpmp_facet_state *new_state, double sigma[4],
                              ldpmp_facet_stats *stats, int *iterations);

/** w_max^eq (m). */
double ldpmp_facet_crack_opening(const ldpmp_facet_state *s);
/** Damage 0..1. */
double ldpmp_facet_damage(const ldpmp_material *m, const ldpmp_facet_state *s);
/** Norm of the creep (viscous deviatoric) strain. */
double ldpmp_facet_creep_strain(const ldpmp_facet_state *s);
/** Cumulative dissipated energy density (J/m^3): fracture + compaction +
 *  friction + viscous, as work minus stored energy. */
double ldpmp_facet_dissipated(const ldpmp_facet_state *s);

LDPMP_END_DECLS
#endif /* LDPMP_MATERIAL_H */
