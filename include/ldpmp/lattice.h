/**
 * @file lattice.h
 * @brief The LDPM lattice: 6-DOF nodes, facet kinematics (Eqs. 1-3), the
 *        volumetric strain options (Eq. 4 per tetrahedron, linearised volume
 *        change, per-particle cell), internal forces by virtual work, the
 *        tangent and its sparse (CSC) assembly with the pattern and scatter
 *        map built once.
 *
 * Units: SI throughout (m, rad, Pa, N, N m, J, s).
 *
 * DOF numbering: node a owns DOFs 6a..6a+5 = (u_x, u_y, u_z, theta_x,
 * theta_y, theta_z).
 *
 * Kinematics of facet k between nodes i and j with centroid c (Eqs. 1-3):
 *   u_C = [u_j + theta_j x (c - x_j)] - [u_i + theta_i x (c - x_i)],
 *   eps_N = n.u_C / l, eps_M = m.u_C / l, eps_L = l_vec.u_C / l.
 *
 * Virtual work with the volumetric-deviatoric split: the facet law returns
 * (sigma_V, sigma_ND, sigma_M, sigma_L) for the strains (eps_V, eps_N, eps_M,
 * eps_L) and the internal work density is
 *   sigma_V d eps_V + sigma_ND d(eps_N - eps_V) + sigma_M d eps_M + sigma_L d eps_L,
 * so the generalised stress conjugate to (eps_V, eps_N, eps_M, eps_L) is
 * s = (sigma_V - sigma_ND, sigma_ND, sigma_M, sigma_L) and
 *   f_int = sum_k Gamma_k l_k B_k^T s_k,  K = sum_k Gamma_k l_k B_k^T P T_k B_k
 * where B_k (4 x stencil DOFs) has the volumetric row (which couples every
 * node of the tetrahedron, or of the two cells) on top of the 3x12 facet map.
 * With the classical split (material without V-D split) the volumetric row
 * is dropped and s = (0, sigma_N, sigma_M, sigma_L). See docs/formulation.md,
 * section "Lattice and solver".
 *
 * Threading: ldpmp_lattice_evaluate() runs the facet updates in parallel
 * (OpenMP, one facet integrator per thread) and assembles serially in a
 * fixed order, so results are bit-identical for any thread count.
 */
#ifndef LDPMP_LATTICE_H
#define LDPMP_LATTICE_H

#include <stddef.h>
#include "ldpmp/core.h"
#include "ldpmp/mesh.h"
#include "ldpmp/facet.h"
#include "ldpmp/parallel.h"

LDPMP_BEGIN_DECLS

/** How the volumetric strain eps_V handed to a facet is computed. */
typedef enum {
  /** Eq. 4: eps_V,e = 1/(3 Omega_e0) sum_{k in tet} Gamma_k l_k eps_N,k
   *  (default; one constraint per tetrahedron). */
  LDPMP_LATTICE_VOLSTRAIN_TET = 0,
  /** Linearised volume change of the tetrahedron (Omega_e - Omega_e0) /
   *  (3 Omega_e0) from the node translations. */
  LDPMP_LATTICE_VOLSTRAIN_VOLUME = 1,
  /** Per particle cell: eps_V,i = 1/(3 V_i) sum_{k in cell i} Gamma_k d_ik
   *  eps_N,k with V_i = 1/3 sum Gamma_k d_ik; a facet uses the d-weighted
   *  mean of its two cells (wider stencil, about one constraint per node). */
  LDPMP_LATTICE_VOLSTRAIN_CELL = 2
} ldpmp_lattice_volstrain_kind;

/** Lattice options (plain struct; fill with ldpmp_lattice_options_defaults). */
typedef struct {
  ldpmp_lattice_volstrain_kind volstrain; /**< default LDPMP_LATTICE_VOLSTRAIN_TET */
  ldpmp_facet_integrator_method integrator; /**< facet integrator, default explicit */
  ldpmp_facet_integrator_options integrator_options;
  int threads; /**< OpenMP threads for the facet loop; 0 = runtime default */
  /** nonzero (default): with the TET option and fracture on, the crack
   *  opening is kept out of eps_V. Each facet's normal strain increment
   *  enters Eq. 4 weighted by its committed share that is not crack
   *  opening (1 - d in tension, 1 in compression), so eps_V,e advances by
   *  bv_e . (u - u_old) with bv_e rebuilt at every commit. Without it an
   *  opening crack inflates eps_V of its tetrahedra, loads and damages
   *  their intact facets and locks the specimen (docs/formulation.md,
   *  "Volumetric strain and cracks"). 0: Eq. 4 on the total strains. */
  int exclude_crack;
} ldpmp_lattice_options;

void ldpmp_lattice_options_defaults(ldpmp_lattice_options *o);

/** Opaque lattice (holds per-facet states, kinematics, sparse pattern). */
typedef struct ldpmp_lattice ldpmp_lattice;

/**
 * Build the lattice on @p mesh with material @p mat (finalized). Both must
 * outlive the lattice. Builds the B maps, the volumetric rows, the CSC
 * pattern of the full 6*node_count system and the scatter map; initialises
 * all facet states.
 * @return LDPMP_SUCCESS, LDPMP_EINVAL (degenerate facet/tet), LDPMP_ENOMEM.
 */
int ldpmp_lattice_create(const ldpmp_mesh *mesh, const ldpmp_material *mat,
                         const ldpmp_lattice_options *opt,
                         ldpmp_lattice **out);

/**
 * Build the lattice with several materials: facet k follows
 * @p materials[@p facet_material[k]] (its fracture, Leonov chain, Eyring
 * shift, V-D split moduli; docs/formulation.md, "Several materials").
 * @p materials (material_count, finalized, one split for all) must
 * outlive the lattice; @p facet_material (facet_count indices, copied) may
 * be NULL: every facet material 0. ldpmp_lattice_create(mesh, mat, ...) is
 * this with one material and no index. With an index, the energy released
 * by crack exclusion is kept per tetrahedron (for
 * ldpmp_lattice_energies_grouped) and carried by the state.
 * @return as ldpmp_lattice_create; LDPMP_EINVAL for an index out of range
 *         or materials of different splits.
 */
int ldpmp_lattice_create_materials(const ldpmp_mesh *mesh,
                                   const ldpmp_material *materials,
                                   size_t material_count,
                                   const unsigned *facet_material,
                                   const ldpmp_lattice_options *opt,
                                   ldpmp_lattice **out);
void ldpmp_lattice_destroy(ldpmp_lattice **lat);

/** Number of DOFs (6 * node_count). */
size_t ldpmp_lattice_dof_count(const ldpmp_lattice *lat);
const ldpmp_mesh *ldpmp_lattice_mesh(const ldpmp_lattice *lat);
/** The (first, default) material. */
const ldpmp_material *ldpmp_lattice_material(const ldpmp_lattice *lat);
/** Number of materials (1 for ldpmp_lattice_create). */
size_t ldpmp_lattice_material_count(const ldpmp_lattice *lat);
/** Material @p index (NULL if out of range). */
const ldpmp_material *ldpmp_lattice_material_at(const ldpmp_lattice *lat,
                                                size_t index);
/** Index of the material of facet @p facet. */
size_t ldpmp_lattice_facet_material(const ldpmp_lattice *lat, size_t facet);

/** CSC pattern of the full tangent (square, n = dof_count, symmetric
 *  pattern, row indices sorted in each column). Arrays owned by lat. */
void ldpmp_lattice_pattern(const ldpmp_lattice *lat, size_t *n,
                           const int **colptr, const int **rowind);

/**
 * Facet strains for displacement vector @p u (dof_count): eps (4*facet_count,
 * order eps_V, eps_N, eps_M, eps_L) — the volumetric strain per the chosen
 * option (0 with the classical split). No state change; with crack
 * exclusion (ldpmp_lattice_options.exclude_crack) eps_V is the committed
 * value plus the weighted increment from the committed displacements.
 */
int ldpmp_lattice_strains(const ldpmp_lattice *lat, const double *u,
                          double *eps);

/** Per-facet statistics and results of the last evaluate. */
typedef struct {
  ldpmp_facet_stats facet; /**< summed over facets */
  double facet_seconds;    /**< wall time of the facet updates */
  double assembly_seconds; /**< wall time of residual + tangent assembly */
} ldpmp_lattice_stats;

/** Facet tangent wanted from an evaluation. */
typedef enum {
  LDPMP_LATTICE_TANGENT_LAW = 0,        /**< the facet law's own (secant) tangent */
  LDPMP_LATTICE_TANGENT_DIFFERENCED = 1, /**< on facets with damage > 0, forward
                                     differences of ldpmp_facet_advance (4
                                     extra advances per such facet,
                                     non-symmetric; fast Newton past the
                                     peak); the law's tangent elsewhere */
  LDPMP_LATTICE_TANGENT_SYMMETRISED = 2 /**< the lattice evaluates it as
                                     DIFFERENCED; the solver factorises
                                     (K + K^T)/2 of the reduced matrix */
} ldpmp_lattice_tangent_kind;

/**
 * Trial evaluation at displacement @p u (the converged state is u_old, set by
 * the last ldpmp_lattice_commit, time step @p dt in s): every facet is
 * advanced from its committed state (never modified here) with strains
 * linear in time; the internal force vector f_int (dof_count, N and N m) and,
 * if @p kvalues is not NULL, the tangent values in the lattice pattern
 * (nnz doubles) are assembled, with the facet tangent @p tangent. (With
 * LDPMP_LATTICE_TANGENT_DIFFERENCED the damaged facets are differenced even when
 * @p kvalues is NULL; the facet statistics count those advances.)
 * @return LDPMP_SUCCESS or LDPMP_ENUMERIC (message names facet and problem).
 */
int ldpmp_lattice_evaluate(ldpmp_lattice *lat, const double *u, double dt,
                           ldpmp_lattice_tangent_kind tangent, double *f_int,
                           double *kvalues, ldpmp_lattice_stats *stats);

/** Environmental shift of the facet law for the following evaluations
 *  (ldpmp_facet_integrator_set_environment on every thread's workspace):
 *  relaxation times theta_mu / rate_factor, Eyring sigma_D0 (with
 *  several materials each keeps its own sigma_D0; the rate factor applies
 *  to all). */
int ldpmp_lattice_set_environment(ldpmp_lattice *lat, double rate_factor,
                                  double sigma_D0);

/**
 * Internal forces f = sum_k Gamma_k l_k B_k^T s_k (dof_count) of given facet
 * stresses @p sigma (4 per facet: sigma_V, sigma_ND, sigma_M, sigma_L), the
 * same virtual-work assembly as ldpmp_lattice_evaluate, without any facet
 * update (the committed and trial states are not touched).
 */
void ldpmp_lattice_assemble_forces(ldpmp_lattice *lat, const double *sigma,
                                   double *f);

/**
 * Tangent values in the lattice pattern (nnz doubles) of given facet
 * tangents @p tangent (16 per facet, d sigma / d eps row-major: rows
 * sigma_V, sigma_ND, sigma_M, sigma_L, columns eps_V, eps_N, eps_M, eps_L),
 * the same assembly as ldpmp_lattice_evaluate's; no facet update. For
 * schemes with their own facet tangent (the structure-level integrator's
 * Newton matrix).
 */
void ldpmp_lattice_assemble_tangent(ldpmp_lattice *lat, const double *tangent,
                                    double *kvalues);

/**
 * Replace the committed state by displacements @p u and facet states
 * @p states (facet_count; their `sigma` fields become the committed
 * stresses, the committed strains are recomputed from u). For schemes that
 * integrate the facet internal variables themselves (the structure-level
 * integrator) and hand their state back for output and checks. Crack
 * exclusion weights are not rebuilt (such schemes run without damage).
 */
void ldpmp_lattice_set_committed(ldpmp_lattice *lat, const double *u,
                                 const ldpmp_facet_state *states);


/**
 * Distribute the lattice over the ranks of @p comm (no-op on one rank):
 * @p node_owner (node_count) gives each node's rank; an element (and its
 * facets) belongs to the rank of its first node. From then on
 * ldpmp_lattice_evaluate advances and assembles only this rank's facets:
 * f_int is summed over the ranks (the same on every rank), @p kvalues
 * holds this rank's part of the tangent (the distributed linear solver
 * adds the parts), a facet failure on any rank is returned on every rank,
 * and ldpmp_lattice_commit commits this rank's facets only: the committed
 * state of another rank's facet is not current here (see
 * ldpmp_lattice_facet_is_local, ldpmp_lattice_gather_state). Energies are
 * summed over the ranks (every rank returns the same bits). @p comm must
 * outlive the lattice; the mesh and the displacements stay replicated.
 * Every call on a distributed lattice but the accessors is collective.
 */
int ldpmp_lattice_distribute(ldpmp_lattice *lat, const ldpmp_comm *comm,
                             const int *node_owner);

/** 1 if this rank advances and commits facet @p facet (always 1 on a
 *  lattice that is not distributed). */
int ldpmp_lattice_facet_is_local(const ldpmp_lattice *lat, size_t facet);

/** Collective: the committed state of every facet (and tetrahedron) of
 *  all ranks onto rank 0, for output and checkpoints (ldpmp_lattice_states,
 *  _committed_strain/_stress, _state_save read it there until the next
 *  commit). The other ranks' arrays are unchanged. No-op on one rank. */
int ldpmp_lattice_gather_state(ldpmp_lattice *lat);

/** Accept the last trial evaluation as the converged state at u. */
void ldpmp_lattice_commit(ldpmp_lattice *lat, const double *u);

/** Energies of the committed state (J): internal work sum_k Gamma_k l_k
 *  work_k (the facet law's cumulative work density int sigma . d eps) and
 *  dissipated sum_k Gamma_k l_k ldpmp_facet_dissipated(k); the stored
 *  energy is internal - dissipated. */
void ldpmp_lattice_energies(const ldpmp_lattice *lat, double *internal,
                            double *dissipated);

/** Largest increase of a facet's damage in the last trial evaluation over
 *  the committed state (0 when every facet holds or unloads; one process:
 *  the facets of this rank after ldpmp_lattice_distribute). */
double ldpmp_lattice_trial_damage_growth(const ldpmp_lattice *lat);

/** The energies of ldpmp_lattice_energies by group of facets: facet k
 *  belongs to group @p facet_group[k] < @p group_count; internal[g] and
 *  dissipated[g] (J, group_count each) sum to the totals (to rounding).
 *  The energy released by crack exclusion in a tetrahedron is shared by
 *  its facets in proportion to Gamma_k l_k (kept per tetrahedron by a
 *  lattice of ldpmp_lattice_create_materials with an index; otherwise it
 *  all goes to group 0). */
void ldpmp_lattice_energies_grouped(const ldpmp_lattice *lat,
                                    const size_t *facet_group,
                                    size_t group_count, double *internal,
                                    double *dissipated);

/** Committed per-facet data for output. Arrays of facet_count (or 4x). */
const ldpmp_facet_state *ldpmp_lattice_states(const ldpmp_lattice *lat);
/** Committed strains (4 per facet) and stresses (4 per facet:
 *  sigma_V, sigma_ND, sigma_M, sigma_L). */
const double *ldpmp_lattice_committed_strain(const ldpmp_lattice *lat);
const double *ldpmp_lattice_committed_stress(const ldpmp_lattice *lat);

/** Raw state access for checkpoints: committed states, strains, stresses
 *  (restored verbatim). */
size_t ldpmp_lattice_state_bytes(const ldpmp_lattice *lat);
void ldpmp_lattice_state_save(const ldpmp_lattice *lat, void *buf);
void ldpmp_lattice_state_load(ldpmp_lattice *lat, const void *buf);

/**
 * Facet kinematic map (Eqs. 1-3): the 3x12 row-major matrix B with
 * (eps_N, eps_M, eps_L) = B (u_i, theta_i, u_j, theta_j).
 */
void ldpmp_lattice_facet_bmatrix(const double xi[3], const double xj[3],
                         const double c[3], const double n[3],
                         const double m[3], const double l[3], double length,
                         double B[36]);

/* ------------------------------------------------- deprecated names
 * The names before the one-prefix-per-header rule, kept for one release
 * so that code written against them still compiles; they will be removed
 * in the next release. Define LDPMP_NO_DEPRECATED to hide them. */
#ifndef LDPMP_NO_DEPRECATED
#define LDPMP_VOLSTRAIN_TET LDPMP_LATTICE_VOLSTRAIN_TET
#define LDPMP_VOLSTRAIN_VOLUME LDPMP_LATTICE_VOLSTRAIN_VOLUME
#define LDPMP_VOLSTRAIN_CELL LDPMP_LATTICE_VOLSTRAIN_CELL
typedef ldpmp_lattice_volstrain_kind ldpmp_volstrain_kind;
#define LDPMP_TANGENT_LAW LDPMP_LATTICE_TANGENT_LAW
#define LDPMP_TANGENT_DIFFERENCED LDPMP_LATTICE_TANGENT_DIFFERENCED
#define LDPMP_TANGENT_SYMMETRISED LDPMP_LATTICE_TANGENT_SYMMETRISED
typedef ldpmp_lattice_tangent_kind ldpmp_tangent_kind;
#define ldpmp_facet_bmatrix ldpmp_lattice_facet_bmatrix
#endif /* LDPMP_NO_DEPRECATED */

LDPMP_END_DECLS
#endif /* LDPMP_LATTICE_H */
