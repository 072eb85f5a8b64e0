/* Private: the lattice object, shared by lattice.c (life cycle, commit,
 * state), lattice_build.c (elements, volumetric rows, CSC pattern) and
 * lattice_eval.c (strains, facet updates, tangent, assembly). SI units. */
#ifndef LDPMP_LATTICE_IMPL_H
#define LDPMP_LATTICE_IMPL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/lattice.h"
#include "ldpmp/parallel.h"

struct ldpmp_lattice {
  const ldpmp_mesh *mesh;
  const ldpmp_material *mat; /* the first (default) material */
  /* several materials (ldpmp_lattice_create_materials): facet k follows
     mats[facet_mat[k]]; one material: mats = mat, facet_mat NULL */
  const ldpmp_material *mats;
  size_t mat_count;
  unsigned *facet_mat;
  /* crack exclusion with several materials: the energy released per
     element (the share of `released` of element e), for energies by
     group of facets; NULL with one material */
  double *elem_rel;
  ldpmp_lattice_options opt;
  int vd; /* volumetric-deviatoric split */
  size_t node_count, dof_count, facet_count, elem_count;

  double *B;       /* 36 per facet */
  double *gamma_l; /* Gamma_k l_k per facet (m^3) */
  int *facet_li, *facet_lj;
  size_t *facet_elem;

  size_t *elem_node_ptr; /* elem_count + 1 */
  size_t *elem_nodes;
  size_t *elem_facet_ptr;
  size_t *elem_facets;
  double *elem_bv;  /* 6 * elem_node_ptr[e] offset; NULL without V-D */
  /* crack exclusion (TET option): eps_V,e = bv_e . u - (1 - p) o_e with
   * bv_e = sum_k vw_k Gamma_k l_k / (3 Omega_e0) B_N,k, vw_k the committed
   * weight of facet k (1 - d in tension, 1 in compression), rebuilt at
   * each commit; o_e (elem_voff) the part of the eps_V drops of the
   * reweightings not yet applied, p = min(1, dt / dt_ref) the share a step
   * applies (all of it in a full step, less in a cut one, so that step
   * cutting also shrinks the drop); elem_dbv (24 per element) the change
   * of bv_e at the last commit and elem_hs = 1/2 sum_k Gamma_k l_k
   * (sigma_V - sigma_ND)_k then, for the work of the force change the
   * reweighting caused; released = the energy given up by both (J) */
  int exclude_crack;
  double *facet_vw, *elem_voff, *elem_dbv, *elem_hs;
  double *facet_wst; /* committed (not extrapolated) weights */
  double released, dt_ref, relax_p, dt_eval;
  int *elem_pair;   /* per element ns*ns: index of node a in adj(b); NULL if
                       too large (then binary search) */
  size_t *elem_pair_ptr;
  size_t max_stencil;

  /* node graph and CSC pattern */
  int *adj_ptr, *adj;
  int *colptr, *rowind;
  size_t nnz;

  /* states */
  ldpmp_facet_state *st_old, *st_new;
  double *eps_old, *eps_new, *sig_old, *sig_new, *tan_new;
  double *u_old;
  double *sig_prev; /* stresses of the commit before (crack exclusion) */

  int threads;
  /* threads x mat_count workspaces: thread t, material m at
     t * mat_count + m */
  ldpmp_facet_integrator **work;
  ldpmp_facet_stats *thread_stats;
  double *scratch; /* per-thread scratch for assembly (serial part) */

  /* distributed run (ldpmp_lattice_distribute; NULL comm: all local):
     this rank advances, commits and assembles the facets of the elements
     it owns; the other facets' states are stale here (gathered on rank 0
     by ldpmp_lattice_gather_state for output); f_int, statistics, energies
     and `released` are summed over the ranks (lattice_dist.c) */
  const ldpmp_comm *comm;
  int rank, ranks;
  unsigned char *elem_mine;  /* per element: owned by this rank */
  int *elem_owner;           /* per element: its rank */
  int *facet_owner;          /* per facet: its element's rank */
  size_t *rank_bytes;        /* per rank: bytes of its facet and element
                                records (ldpmp_lattice_gather_state) */
  char *sync_buf;            /* gathered records (rank 0), own (others) */
  int gathered;              /* rank 0 holds every facet's committed state
                                (since the last commit) */
};

/* lattice_dist.c: the forces and facet statistics of all ranks after the
   assembly; the agreed status of a facet pass; x[0..n) summed over the
   ranks in rank order (ends the run if the exchange fails) */
int lattice_dist_sum(ldpmp_lattice *L, double *f_int,
                     ldpmp_lattice_stats *stats);
int lattice_dist_agree(const ldpmp_lattice *L, int status);
void lattice_dist_reduce(const ldpmp_lattice *L, double *x, size_t n);

/* position of key in the sorted v[0..n), -1 if absent */
static inline int find_sorted(const int *v, int n, int key) {
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (v[mid] == key) {
      return mid;
    }
    if (v[mid] < key) {
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return -1;
}

/* index of the material of facet k */
static inline size_t lattice_facet_mat(const ldpmp_lattice *L, size_t k) {
  return L->facet_mat ? (size_t)L->facet_mat[k] : 0;
}

/* the volumetric row bv of tetrahedron element e from the committed
   weights (lattice.c) */
void lattice_tet_volumetric_row(ldpmp_lattice *L, size_t e);
/* element lists, volumetric rows and the CSC pattern (lattice_build.c) */
int lattice_build_tet_elements(ldpmp_lattice *L);
int lattice_build_cell_elements(ldpmp_lattice *L);
int lattice_build_pattern(ldpmp_lattice *L);

#endif
