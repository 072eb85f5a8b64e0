/**
 * @file lattice.c
 * @brief LDPM lattice: facet kinematics, volumetric strain options,
 *        virtual-work forces and tangent, CSC assembly (pattern and scatter
 *        map built once). SI units.
 *
 * Elements: the unit of assembly is a group of facets that share one
 * stencil (the set of nodes their strains depend on):
 *  - TET and VOLUME options and the classical split: one element per
 *    tetrahedron (4 nodes, its 12 facets);
 *  - CELL option: one element per facet, stencil = the two cells' nodes
 *    (node i, node j and all their lattice neighbours).
 * Each element stores one dense volumetric row bv (6 * stencil DOFs); each
 * facet its 3x12 map B and the local positions of its nodes i, j.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "ldpmp/lattice.h"

struct ldpmp_lattice {
  const ldpmp_mesh *mesh;
  const ldpmp_material *mat;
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
  ldpmp_facet_integrator **work;
  ldpmp_facet_stats *thread_stats;
  double *scratch; /* per-thread scratch for assembly (serial part) */
};

void ldpmp_lattice_options_defaults(ldpmp_lattice_options *o) {
  memset(o, 0, sizeof *o);
  o->volstrain = LDPMP_VOLSTRAIN_TET;
  o->integrator = LDPMP_INTEGRATOR_EXPLICIT;
  ldpmp_integrator_options_defaults(&o->integrator_options);
  o->threads = 0;
  o->numerical_tangent = 1;
  o->exclude_crack = 1;
}

static double now_seconds(void) {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
}

void ldpmp_facet_bmatrix(const double xi[3], const double xj[3],
                         const double c[3], const double n[3],
                         const double m[3], const double l[3], double length,
                         double B[36]) {
  const double *dir[3] = {n, m, l};
  double ri[3], rj[3];
  ldpmp_vec3_sub(c, xi, ri);
  ldpmp_vec3_sub(c, xj, rj);
  for (int a = 0; a < 3; a++) {
    double rixd[3], rjxd[3];
    /* d.(theta x r) = theta.(r x d) */
    ldpmp_vec3_cross(ri, dir[a], rixd);
    ldpmp_vec3_cross(rj, dir[a], rjxd);
    double *row = B + 12 * a;
    for (int q = 0; q < 3; q++) {
      row[q] = -dir[a][q] / length;
      row[3 + q] = -rixd[q] / length;
      row[6 + q] = dir[a][q] / length;
      row[9 + q] = rjxd[q] / length;
    }
  }
}

/* ------------------------------------------------------------ helpers */

static int cmp_int(const void *a, const void *b) {
  int x = *(const int *)a, y = *(const int *)b;
  return (x > y) - (x < y);
}

static int find_sorted(const int *v, int n, int key) {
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

static void stats_add(ldpmp_facet_stats *a, const ldpmp_facet_stats *b) {
  a->advances += b->advances;
  a->steps += b->steps;
  a->rhs_evals += b->rhs_evals;
  a->jac_evals += b->jac_evals;
  a->failures += b->failures;
  a->damage_solves += b->damage_solves;
}

void ldpmp_lattice_destroy(ldpmp_lattice **plat) {
  if (!plat || !*plat) {
    return;
  }
  ldpmp_lattice *L = *plat;
  free(L->elem_voff);
  free(L->elem_dbv);
  free(L->elem_hs);
  free(L->facet_wst);
  free(L->B);
  free(L->gamma_l);
  free(L->facet_li);
  free(L->facet_lj);
  free(L->facet_elem);
  free(L->elem_node_ptr);
  free(L->elem_nodes);
  free(L->elem_facet_ptr);
  free(L->elem_facets);
  free(L->elem_bv);
  free(L->facet_vw);
  free(L->elem_pair);
  free(L->elem_pair_ptr);
  free(L->adj_ptr);
  free(L->adj);
  free(L->colptr);
  free(L->rowind);
  free(L->st_old);
  free(L->st_new);
  free(L->eps_old);
  free(L->eps_new);
  free(L->sig_old);
  free(L->sig_new);
  free(L->tan_new);
  free(L->u_old);
  free(L->sig_prev);
  if (L->work) {
    for (int t = 0; t < L->threads; t++) {
      ldpmp_facet_integrator_destroy(&L->work[t]);
    }
    free(L->work);
  }
  free(L->thread_stats);
  free(L->scratch);
  free(L);
  *plat = NULL;
}

/* Eq. 4 row of tetrahedron e: eps_V,e = bv . u with bv = sum_k vw_k
 * Gamma_k l_k / (3 Omega_e0) B_N,k (vw_k = 1 without crack exclusion) */
static void tet_volumetric_row(ldpmp_lattice *L, size_t e) {
  double *bv = L->elem_bv + 24 * e;
  double vol0 = L->mesh->tet_volume[e];
  memset(bv, 0, 24 * sizeof(double));
  for (int q = 0; q < 12; q++) {
    size_t k = 12 * e + q;
    double w = L->gamma_l[k] / (3.0 * vol0);
    if (L->facet_vw) {
      w *= L->facet_vw[k];
    }
    const double *bn = L->B + 36 * k; /* row N */
    int li = L->facet_li[k], lj = L->facet_lj[k];
    for (int d = 0; d < 6; d++) {
      bv[6 * li + d] += w * bn[d];
      bv[6 * lj + d] += w * bn[6 + d];
    }
  }
}

/* Committed weight of facet k in the crack-excluding eps_V: the share of
 * its normal strain that is not crack opening under the secant damage law,
 * 1 - d while the facet is in tension (sigma_N,eff > 0), 1 in compression
 * (the crack is closed). */
static double facet_volumetric_weight(const ldpmp_lattice *L, size_t k) {
  const ldpmp_facet_state *st = &L->st_old[k];
  double d = ldpmp_facet_damage(L->mat, st);
  if (!(d > 0.0) || !(st->sig_V_eff + st->sig_D_eff[0] > 0.0)) {
    return 1.0;
  }
  return 1.0 - d;
}

/* At a commit (committed states, stresses and u_old current; dt the
 * committed step): add the work the facets did on the applied share p of
 * the pending drops (trapezoidal, as the facet law integrates its work),
 * keep the rest pending, then refresh the weights and rebuild the rows of
 * the tetrahedra whose weights changed, adding the drop of eps_V,e at u_old
 * that the new row implies to the pending part (so eps_V,e is continuous
 * in u at the commit), and keeping the row change and the stress for the
 * work of the force change over the next step. */
static void update_volumetric_weights(ldpmp_lattice *L, double dt) {
  if (!L->facet_vw) {
    return;
  }
  double p = L->relax_p; /* of the last (converged) evaluate */
  for (size_t e = 0; e < L->elem_count; e++) {
    double *bv = L->elem_bv + 24 * e;
    const size_t *nodes = L->elem_nodes + 4 * e;
    double off = L->elem_voff[e];
    if (off != 0.0 && p > 0.0) {
      double s = 0.0;
      for (int q = 0; q < 12; q++) {
        size_t k = 12 * e + q;
        const double *so = L->sig_prev + 4 * k, *sn = L->sig_old + 4 * k;
        s += L->gamma_l[k] * 0.5 * ((so[0] - so[1]) + (sn[0] - sn[1]));
      }
      /* the facets' strain changed by p off at no node motion */
      L->released -= s * p * off;
      L->elem_voff[e] = off = (1.0 - p) * off;
    }
    int changed = 0;
    for (int q = 0; q < 12; q++) {
      size_t k = 12 * e + q;
      double w = facet_volumetric_weight(L, k);
      {
        /* the weight for the next step: the committed share, extrapolated
           linearly from the last two commits to the end of the next step
           (a predictor: the lag of plain committed weights costs first
           order in the dissipated energy), clipped to [0, 1] */
        double wp = L->facet_wst[k];
        L->facet_wst[k] = w;
        w = 2.0 * w - wp;
        w = w < 0.0 ? 0.0 : (w > 1.0 ? 1.0 : w);
      }
      if (w != L->facet_vw[k]) {
        L->facet_vw[k] = w;
        changed = 1;
      }
    }
    double *dbv = L->elem_dbv + 24 * e;
    if (!changed) {
      if (L->elem_hs[e] != 0.0) {
        memset(dbv, 0, 24 * sizeof(double));
        L->elem_hs[e] = 0.0;
      }
      continue;
    }
    double before = 0.0, after = 0.0;
    memcpy(dbv, bv, 24 * sizeof(double));
    for (int a = 0; a < 4; a++) {
      for (int d = 0; d < 6; d++) {
        before += bv[6 * a + d] * L->u_old[6 * nodes[a] + (size_t)d];
      }
    }
    tet_volumetric_row(L, e);
    for (int a = 0; a < 4; a++) {
      for (int d = 0; d < 6; d++) {
        after += bv[6 * a + d] * L->u_old[6 * nodes[a] + (size_t)d];
      }
    }
    L->elem_voff[e] = off + (after - before);
    {
      double hs = 0.0;
      for (int q = 0; q < 24; q++) {
        dbv[q] = bv[q] - dbv[q];
      }
      for (int q = 0; q < 12; q++) {
        size_t k = 12 * e + q;
        const double *sn = L->sig_old + 4 * k;
        hs += L->gamma_l[k] * 0.5 * (sn[0] - sn[1]);
      }
      L->elem_hs[e] = hs;
    }
  }
  L->dt_ref = dt;
}

/* Build elements for the per-tet options. */
static int build_tet_elements(ldpmp_lattice *L) {
  const ldpmp_mesh *M = L->mesh;
  size_t ne = M->tet_count;
  L->elem_count = ne;
  L->elem_node_ptr = malloc((ne + 1) * sizeof(size_t));
  L->elem_nodes = malloc(4 * ne * sizeof(size_t));
  L->elem_facet_ptr = malloc((ne + 1) * sizeof(size_t));
  L->elem_facets = malloc(12 * ne * sizeof(size_t));
  if (!L->elem_node_ptr || !L->elem_nodes || !L->elem_facet_ptr ||
      !L->elem_facets) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (elements)");
  }
  for (size_t e = 0; e <= ne; e++) {
    L->elem_node_ptr[e] = 4 * e;
    L->elem_facet_ptr[e] = 12 * e;
  }
  for (size_t e = 0; e < ne; e++) {
    for (int a = 0; a < 4; a++) {
      L->elem_nodes[4 * e + a] = M->tet_nodes[4 * e + a];
    }
    for (int q = 0; q < 12; q++) {
      size_t k = 12 * e + q;
      L->elem_facets[12 * e + q] = k;
      L->facet_elem[k] = e;
      size_t i = M->facet_nodes[2 * k], j = M->facet_nodes[2 * k + 1];
      L->facet_li[k] = L->facet_lj[k] = -1;
      for (int a = 0; a < 4; a++) {
        if (M->tet_nodes[4 * e + a] == i) {
          L->facet_li[k] = a;
        }
        if (M->tet_nodes[4 * e + a] == j) {
          L->facet_lj[k] = a;
        }
      }
      if (L->facet_li[k] < 0 || L->facet_lj[k] < 0 || i == j) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "lattice: facet %zu (nodes %zu-%zu) does not "
                           "join two nodes of its tetrahedron %zu",
                           k, i, j, e);
      }
    }
  }
  L->max_stencil = 4;
  if (!L->vd) {
    return LDPMP_SUCCESS;
  }
  L->elem_bv = calloc(24 * ne, sizeof(double));
  if (L->opt.exclude_crack && L->opt.volstrain == LDPMP_VOLSTRAIN_TET &&
      L->mat->fracture) {
    L->exclude_crack = 1;
    L->facet_vw = malloc(12 * ne * sizeof(double));
    L->elem_voff = calloc(ne + 1, sizeof(double));
    L->facet_wst = malloc(12 * ne * sizeof(double));
    L->elem_dbv = calloc(24 * ne + 1, sizeof(double));
    L->elem_hs = calloc(ne + 1, sizeof(double));
    L->relax_p = 1.0;
    L->sig_prev = calloc(48 * ne + 1, sizeof(double));
    if (L->facet_vw && L->facet_wst) {
      for (size_t k = 0; k < 12 * ne; k++) {
        L->facet_vw[k] = L->facet_wst[k] = 1.0;
      }
    }
  }
  if (!L->elem_bv ||
      (L->exclude_crack && (!L->facet_vw || !L->elem_voff || !L->sig_prev ||
                            !L->elem_dbv || !L->elem_hs || !L->facet_wst))) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (bv)");
  }
  for (size_t e = 0; e < ne; e++) {
    double *bv = L->elem_bv + 24 * e;
    double vol0 = M->tet_volume[e];
    if (!(vol0 > 0.0)) {
      return LDPMP_ERROR(LDPMP_EINVAL,
                         "lattice: tetrahedron %zu has non-positive initial "
                         "volume %g m^3",
                         e, vol0);
    }
    if (L->opt.volstrain == LDPMP_VOLSTRAIN_TET) {
      tet_volumetric_row(L, e);
    } else { /* linearised volume change, translations only */
      const double *x[4];
      for (int a = 0; a < 4; a++) {
        x[a] = M->node_x + 3 * M->tet_nodes[4 * e + a];
      }
      double e1[3], e2[3], e3[3], g[4][3];
      ldpmp_vec3_sub(x[1], x[0], e1);
      ldpmp_vec3_sub(x[2], x[0], e2);
      ldpmp_vec3_sub(x[3], x[0], e3);
      ldpmp_vec3_cross(e2, e3, g[1]);
      ldpmp_vec3_cross(e3, e1, g[2]);
      ldpmp_vec3_cross(e1, e2, g[3]);
      double vol = ldpmp_vec3_dot(e1, g[1]) / 6.0;
      for (int q = 0; q < 3; q++) {
        g[1][q] /= 6.0;
        g[2][q] /= 6.0;
        g[3][q] /= 6.0;
        g[0][q] = -(g[1][q] + g[2][q] + g[3][q]);
      }
      if (!(vol > 0.0)) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "lattice: tetrahedron %zu has non-positive "
                           "oriented volume %g m^3",
                           e, vol);
      }
      for (int a = 0; a < 4; a++) {
        for (int q = 0; q < 3; q++) {
          bv[6 * a + q] = g[a][q] / (3.0 * vol);
        }
      }
    }
  }
  return LDPMP_SUCCESS;
}

/* Build elements for the per-cell option: one element per facet. */
static int build_cell_elements(ldpmp_lattice *L) {
  const ldpmp_mesh *M = L->mesh;
  size_t nn = M->node_count, nf = M->facet_count;
  int rc = LDPMP_SUCCESS;
  /* node -> facets */
  size_t *nf_ptr = calloc(nn + 1, sizeof(size_t));
  size_t *nf_list = malloc(2 * nf * sizeof(size_t));
  double *dist = malloc(2 * nf * sizeof(double)); /* d_ik, d_jk */
  double *vcell = calloc(nn, sizeof(double));
  size_t *fill = calloc(nn, sizeof(size_t));
  int **nbr = calloc(nn, sizeof(int *));
  int *nbr_n = calloc(nn, sizeof(int));
  double *g = NULL;
  size_t *g_ptr = NULL;
  if (!nf_ptr || !nf_list || !dist || !vcell || !fill || !nbr || !nbr_n) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cells)");
    goto done;
  }
  for (size_t k = 0; k < nf; k++) {
    nf_ptr[M->facet_nodes[2 * k] + 1]++;
    nf_ptr[M->facet_nodes[2 * k + 1] + 1]++;
  }
  for (size_t a = 0; a < nn; a++) {
    nf_ptr[a + 1] += nf_ptr[a];
  }
  for (size_t k = 0; k < nf; k++) {
    for (int s = 0; s < 2; s++) {
      size_t a = M->facet_nodes[2 * k + s];
      nf_list[nf_ptr[a] + fill[a]++] = k;
    }
    const double *xi = M->node_x + 3 * M->facet_nodes[2 * k];
    const double *xj = M->node_x + 3 * M->facet_nodes[2 * k + 1];
    const double *c = M->facet_centroid + 3 * k;
    const double *n = M->facet_n + 3 * k;
    double r[3];
    ldpmp_vec3_sub(c, xi, r);
    double di = ldpmp_vec3_dot(n, r);
    ldpmp_vec3_sub(xj, c, r);
    double dj = ldpmp_vec3_dot(n, r);
    double lk = M->facet_length[k];
    /* the facet plane position along the edge; clamp into the edge */
    if (di < 1e-6 * lk) {
      di = 1e-6 * lk;
    }
    if (dj < 1e-6 * lk) {
      dj = 1e-6 * lk;
    }
    dist[2 * k] = di;
    dist[2 * k + 1] = dj;
    vcell[M->facet_nodes[2 * k]] += M->facet_proj_area[k] * di / 3.0;
    vcell[M->facet_nodes[2 * k + 1]] += M->facet_proj_area[k] * dj / 3.0;
  }
  /* neighbours of each node (including itself), sorted */
  for (size_t a = 0; a < nn; a++) {
    size_t cnt = nf_ptr[a + 1] - nf_ptr[a];
    nbr[a] = malloc((2 * cnt + 1) * sizeof(int));
    if (!nbr[a]) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cells)");
      goto done;
    }
    int m = 0;
    nbr[a][m++] = (int)a;
    for (size_t p = nf_ptr[a]; p < nf_ptr[a + 1]; p++) {
      size_t k = nf_list[p];
      nbr[a][m++] = (int)M->facet_nodes[2 * k];
      nbr[a][m++] = (int)M->facet_nodes[2 * k + 1];
    }
    qsort(nbr[a], (size_t)m, sizeof(int), cmp_int);
    int u = 0;
    for (int q = 0; q < m; q++) {
      if (u == 0 || nbr[a][q] != nbr[a][u - 1]) {
        nbr[a][u++] = nbr[a][q];
      }
    }
    nbr_n[a] = u;
  }
  /* cell volumetric rows g_a over the DOFs of nbr[a] */
  g_ptr = malloc((nn + 1) * sizeof(size_t));
  if (!g_ptr) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cells)");
    goto done;
  }
  g_ptr[0] = 0;
  for (size_t a = 0; a < nn; a++) {
    g_ptr[a + 1] = g_ptr[a] + 6 * (size_t)nbr_n[a];
  }
  g = calloc(g_ptr[nn], sizeof(double));
  if (!g) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cells)");
    goto done;
  }
  for (size_t a = 0; a < nn; a++) {
    if (nf_ptr[a + 1] == nf_ptr[a]) {
      continue;
    }
    if (!(vcell[a] > 0.0)) {
      rc = LDPMP_ERROR(LDPMP_EINVAL,
                       "lattice: cell of node %zu has non-positive volume "
                       "%g m^3 (sum Gamma d / 3)",
                       a, vcell[a]);
      goto done;
    }
    for (size_t p = nf_ptr[a]; p < nf_ptr[a + 1]; p++) {
      size_t k = nf_list[p];
      int side = (M->facet_nodes[2 * k] == a) ? 0 : 1;
      double w = M->facet_proj_area[k] * dist[2 * k + side] /
                 (3.0 * vcell[a]);
      const double *bn = L->B + 36 * k;
      int ii = find_sorted(nbr[a], nbr_n[a], (int)M->facet_nodes[2 * k]);
      int jj = find_sorted(nbr[a], nbr_n[a], (int)M->facet_nodes[2 * k + 1]);
      for (int d = 0; d < 6; d++) {
        g[g_ptr[a] + 6 * ii + d] += w * bn[d];
        g[g_ptr[a] + 6 * jj + d] += w * bn[6 + d];
      }
    }
  }
  /* one element per facet: stencil = nbr[i] U nbr[j] */
  L->elem_count = nf;
  L->elem_node_ptr = malloc((nf + 1) * sizeof(size_t));
  L->elem_facet_ptr = malloc((nf + 1) * sizeof(size_t));
  L->elem_facets = malloc(nf * sizeof(size_t));
  if (!L->elem_node_ptr || !L->elem_facet_ptr || !L->elem_facets) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cells)");
    goto done;
  }
  L->elem_node_ptr[0] = 0;
  for (size_t k = 0; k < nf; k++) {
    size_t i = M->facet_nodes[2 * k], j = M->facet_nodes[2 * k + 1];
    /* size of the union of two sorted lists */
    int p = 0, q = 0, u = 0;
    while (p < nbr_n[i] || q < nbr_n[j]) {
      if (q >= nbr_n[j] || (p < nbr_n[i] && nbr[i][p] < nbr[j][q])) {
        p++;
      } else if (p >= nbr_n[i] || nbr[j][q] < nbr[i][p]) {
        q++;
      } else {
        p++;
        q++;
      }
      u++;
    }
    L->elem_node_ptr[k + 1] = L->elem_node_ptr[k] + (size_t)u;
    L->elem_facet_ptr[k] = k;
    L->elem_facets[k] = k;
    L->facet_elem[k] = k;
  }
  L->elem_facet_ptr[nf] = nf;
  L->elem_nodes = malloc(L->elem_node_ptr[nf] * sizeof(size_t));
  L->elem_bv = calloc(6 * L->elem_node_ptr[nf], sizeof(double));
  if (!L->elem_nodes || !L->elem_bv) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (cell stencils)");
    goto done;
  }
  L->max_stencil = 0;
  for (size_t k = 0; k < nf; k++) {
    size_t i = M->facet_nodes[2 * k], j = M->facet_nodes[2 * k + 1];
    size_t *out = L->elem_nodes + L->elem_node_ptr[k];
    double *bv = L->elem_bv + 6 * L->elem_node_ptr[k];
    double wi = dist[2 * k] / (dist[2 * k] + dist[2 * k + 1]);
    double wj = 1.0 - wi;
    int p = 0, q = 0, u = 0;
    while (p < nbr_n[i] || q < nbr_n[j]) {
      int take_i = 0, take_j = 0;
      if (q >= nbr_n[j] || (p < nbr_n[i] && nbr[i][p] < nbr[j][q])) {
        take_i = 1;
      } else if (p >= nbr_n[i] || nbr[j][q] < nbr[i][p]) {
        take_j = 1;
      } else {
        take_i = take_j = 1;
      }
      out[u] = take_i ? (size_t)nbr[i][p] : (size_t)nbr[j][q];
      for (int d = 0; d < 6; d++) {
        if (take_i) {
          bv[6 * u + d] += wi * g[g_ptr[i] + 6 * p + d];
        }
        if (take_j) {
          bv[6 * u + d] += wj * g[g_ptr[j] + 6 * q + d];
        }
      }
      if (out[u] == i) {
        L->facet_li[k] = u;
      }
      if (out[u] == j) {
        L->facet_lj[k] = u;
      }
      p += take_i;
      q += take_j;
      u++;
    }
    if ((size_t)u > L->max_stencil) {
      L->max_stencil = (size_t)u;
    }
  }
done:
  if (nbr) {
    for (size_t a = 0; a < nn; a++) {
      free(nbr[a]);
    }
  }
  free(nbr);
  free(nbr_n);
  free(nf_ptr);
  free(nf_list);
  free(dist);
  free(vcell);
  free(fill);
  free(g);
  free(g_ptr);
  return rc;
}

/* Node graph from the element stencils and the CSC pattern. */
static int build_pattern(ldpmp_lattice *L) {
  size_t nn = L->node_count;
  size_t *cnt = calloc(nn + 1, sizeof(size_t));
  int *pairs = NULL;
  if (!cnt) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (pattern)");
  }
  for (size_t e = 0; e < L->elem_count; e++) {
    size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
    for (size_t b = 0; b < ns; b++) {
      cnt[L->elem_nodes[L->elem_node_ptr[e] + b] + 1] += ns;
    }
  }
  /* every node gets itself (isolated nodes too) */
  size_t *ptr = malloc((nn + 1) * sizeof(size_t));
  if (!ptr) {
    free(cnt);
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (pattern)");
  }
  ptr[0] = 0;
  for (size_t a = 0; a < nn; a++) {
    ptr[a + 1] = ptr[a] + cnt[a + 1] + 1;
  }
  pairs = malloc(ptr[nn] * sizeof(int));
  size_t *fill = calloc(nn, sizeof(size_t));
  if (!pairs || !fill) {
    free(cnt);
    free(ptr);
    free(pairs);
    free(fill);
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (pattern)");
  }
  for (size_t a = 0; a < nn; a++) {
    pairs[ptr[a] + fill[a]++] = (int)a;
  }
  for (size_t e = 0; e < L->elem_count; e++) {
    const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
    size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
    for (size_t b = 0; b < ns; b++) {
      for (size_t a = 0; a < ns; a++) {
        pairs[ptr[nodes[b]] + fill[nodes[b]]++] = (int)nodes[a];
      }
    }
  }
  L->adj_ptr = malloc((nn + 1) * sizeof(int));
  if (!L->adj_ptr) {
    free(cnt);
    free(ptr);
    free(pairs);
    free(fill);
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (pattern)");
  }
  size_t total = 0;
  for (size_t a = 0; a < nn; a++) {
    int *v = pairs + ptr[a];
    size_t m = fill[a];
    qsort(v, m, sizeof(int), cmp_int);
    size_t u = 0;
    for (size_t q = 0; q < m; q++) {
      if (u == 0 || v[q] != v[u - 1]) {
        v[u++] = v[q];
      }
    }
    fill[a] = u;
    total += u;
  }
  L->adj = malloc(total * sizeof(int));
  if (!L->adj) {
    free(cnt);
    free(ptr);
    free(pairs);
    free(fill);
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (pattern)");
  }
  L->adj_ptr[0] = 0;
  for (size_t a = 0; a < nn; a++) {
    memcpy(L->adj + L->adj_ptr[a], pairs + ptr[a], fill[a] * sizeof(int));
    L->adj_ptr[a + 1] = L->adj_ptr[a] + (int)fill[a];
  }
  free(cnt);
  free(ptr);
  free(pairs);
  free(fill);

  /* DOF-level CSC: column 6b+c lists rows 6a..6a+5 for a in adj(b) */
  size_t nd = L->dof_count;
  L->nnz = 36 * (size_t)L->adj_ptr[nn];
  if (L->nnz > (size_t)2147483647) {
    return LDPMP_ERROR(LDPMP_ENOMEM,
                       "lattice: %zu nonzeros exceed the 32-bit index range",
                       L->nnz);
  }
  L->colptr = malloc((nd + 1) * sizeof(int));
  L->rowind = malloc(L->nnz * sizeof(int));
  if (!L->colptr || !L->rowind) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (CSC, %zu nnz)",
                       L->nnz);
  }
  for (size_t b = 0; b < nn; b++) {
    int deg = L->adj_ptr[b + 1] - L->adj_ptr[b];
    for (int c = 0; c < 6; c++) {
      size_t col = 6 * b + (size_t)c;
      int start = 36 * L->adj_ptr[b] + c * 6 * deg;
      L->colptr[col] = start;
      for (int q = 0; q < deg; q++) {
        int a = L->adj[L->adj_ptr[b] + q];
        for (int r = 0; r < 6; r++) {
          L->rowind[start + 6 * q + r] = 6 * a + r;
        }
      }
    }
  }
  L->colptr[nd] = (int)L->nnz;

  /* scatter map: index of node a in adj(b) per element node pair */
  size_t pair_total = 0;
  for (size_t e = 0; e < L->elem_count; e++) {
    size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
    pair_total += ns * ns;
  }
  if (pair_total <= ((size_t)64 << 20)) {
    L->elem_pair_ptr = malloc((L->elem_count + 1) * sizeof(size_t));
    L->elem_pair = malloc((pair_total ? pair_total : 1) * sizeof(int));
    if (!L->elem_pair_ptr || !L->elem_pair) {
      return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (scatter map)");
    }
    size_t off = 0;
    for (size_t e = 0; e < L->elem_count; e++) {
      const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
      size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
      L->elem_pair_ptr[e] = off;
      for (size_t b = 0; b < ns; b++) {
        const int *v = L->adj + L->adj_ptr[nodes[b]];
        int deg = L->adj_ptr[nodes[b] + 1] - L->adj_ptr[nodes[b]];
        for (size_t a = 0; a < ns; a++) {
          L->elem_pair[off + b * ns + a] = find_sorted(v, deg, (int)nodes[a]);
        }
      }
      off += ns * ns;
    }
    L->elem_pair_ptr[L->elem_count] = off;
  }
  return LDPMP_SUCCESS;
}

int ldpmp_lattice_create(const ldpmp_mesh *mesh, const ldpmp_material *mat,
                         const ldpmp_lattice_options *opt,
                         ldpmp_lattice **out) {
  int rc;
  if (!mesh || !mat || !out) {
    return LDPMP_ERROR(LDPMP_EINVAL, "lattice_create: NULL argument");
  }
  *out = NULL;
  ldpmp_lattice *L = calloc(1, sizeof *L);
  if (!L) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory");
  }
  L->mesh = mesh;
  L->mat = mat;
  if (opt) {
    L->opt = *opt;
  } else {
    ldpmp_lattice_options_defaults(&L->opt);
  }
  L->vd = (mat->split != LDPMP_SPLIT_CLASSICAL);
  L->node_count = mesh->node_count;
  L->dof_count = 6 * mesh->node_count;
  L->facet_count = mesh->facet_count;
  size_t nf = L->facet_count;
  if (nf != 12 * mesh->tet_count) {
    rc = LDPMP_ERROR(LDPMP_EINVAL,
                     "lattice: mesh has %zu facets for %zu tetrahedra "
                     "(expected 12 per tetrahedron)",
                     nf, mesh->tet_count);
    goto fail;
  }
  L->B = malloc(36 * nf * sizeof(double));
  L->gamma_l = malloc(nf * sizeof(double));
  L->facet_li = malloc(nf * sizeof(int));
  L->facet_lj = malloc(nf * sizeof(int));
  L->facet_elem = malloc(nf * sizeof(size_t));
  L->st_old = malloc((nf ? nf : 1) * sizeof(ldpmp_facet_state));
  L->st_new = malloc((nf ? nf : 1) * sizeof(ldpmp_facet_state));
  L->eps_old = calloc(4 * nf + 1, sizeof(double));
  L->eps_new = calloc(4 * nf + 1, sizeof(double));
  L->sig_old = calloc(4 * nf + 1, sizeof(double));
  L->sig_new = calloc(4 * nf + 1, sizeof(double));
  L->tan_new = calloc(16 * nf + 1, sizeof(double));
  L->u_old = calloc(L->dof_count + 1, sizeof(double));
  if (!L->B || !L->gamma_l || !L->facet_li || !L->facet_lj ||
      !L->facet_elem || !L->st_old || !L->st_new || !L->eps_old ||
      !L->eps_new || !L->sig_old || !L->sig_new || !L->tan_new ||
      !L->u_old) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (%zu facets)", nf);
    goto fail;
  }
  for (size_t k = 0; k < nf; k++) {
    size_t i = mesh->facet_nodes[2 * k], j = mesh->facet_nodes[2 * k + 1];
    double len = mesh->facet_length[k];
    if (i >= mesh->node_count || j >= mesh->node_count || !(len > 0.0)) {
      rc = LDPMP_ERROR(LDPMP_EINVAL,
                       "lattice: facet %zu has bad nodes (%zu, %zu) or "
                       "length %g m",
                       k, i, j, len);
      goto fail;
    }
    ldpmp_facet_bmatrix(mesh->node_x + 3 * i, mesh->node_x + 3 * j,
                        mesh->facet_centroid + 3 * k, mesh->facet_n + 3 * k,
                        mesh->facet_m + 3 * k, mesh->facet_l + 3 * k, len,
                        L->B + 36 * k);
    L->gamma_l[k] = mesh->facet_proj_area[k] * len;
    ldpmp_facet_state_init(mat, &L->st_old[k]);
    L->st_new[k] = L->st_old[k];
  }
  if (L->vd && mat->fracture && L->opt.volstrain != LDPMP_VOLSTRAIN_TET) {
    ldpmp_log_warn("lattice: volumetric strain '%s' counts crack opening as "
                   "volumetric strain, which locks cracks; use 'tet' for "
                   "fracture (docs/formulation.md, \"Volumetric strain and "
                   "cracks\")",
                   L->opt.volstrain == LDPMP_VOLSTRAIN_CELL ? "cell"
                                                            : "volume");
  } else if (L->vd && mat->fracture && !L->opt.exclude_crack) {
    ldpmp_log_warn("lattice: crack opening is counted in eps_V "
                   "(exclude_crack_opening = false): cracks lock");
  }
  if (L->vd && L->opt.volstrain == LDPMP_VOLSTRAIN_CELL) {
    rc = build_cell_elements(L);
  } else {
    rc = build_tet_elements(L);
  }
  if (rc) {
    goto fail;
  }
  rc = build_pattern(L);
  if (rc) {
    goto fail;
  }
  /* threads and integrators */
  int nt = 1;
#ifdef _OPENMP
  nt = L->opt.threads > 0 ? L->opt.threads : omp_get_max_threads();
#endif
  if (nt < 1) {
    nt = 1;
  }
  L->threads = nt;
  L->work = calloc((size_t)nt, sizeof *L->work);
  L->thread_stats = calloc((size_t)nt, sizeof *L->thread_stats);
  size_t nd = 6 * L->max_stencil;
  L->scratch = malloc((nd * nd + 10 * nd + 64) * sizeof(double));
  if (!L->work || !L->thread_stats || !L->scratch) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (workspaces)");
    goto fail;
  }
  for (int t = 0; t < nt; t++) {
    rc = ldpmp_facet_integrator_create(mat, L->opt.integrator,
                                       &L->opt.integrator_options,
                                       &L->work[t]);
    if (rc) {
      goto fail;
    }
  }
  *out = L;
  return LDPMP_SUCCESS;
fail:
  ldpmp_lattice_destroy(&L);
  return rc;
}

size_t ldpmp_lattice_dof_count(const ldpmp_lattice *lat) {
  return lat->dof_count;
}
const ldpmp_mesh *ldpmp_lattice_mesh(const ldpmp_lattice *lat) {
  return lat->mesh;
}
const ldpmp_material *ldpmp_lattice_material(const ldpmp_lattice *lat) {
  return lat->mat;
}

void ldpmp_lattice_pattern(const ldpmp_lattice *lat, size_t *n,
                           const int **colptr, const int **rowind) {
  if (n) {
    *n = lat->dof_count;
  }
  if (colptr) {
    *colptr = lat->colptr;
  }
  if (rowind) {
    *rowind = lat->rowind;
  }
}

/* strains of the facets of element e from u */
static void element_strains(const ldpmp_lattice *L, size_t e, const double *u,
                            double *eps) {
  const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
  size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
  double ev = 0.0;
  if (L->vd) {
    const double *bv = L->elem_bv + 6 * L->elem_node_ptr[e];
    for (size_t a = 0; a < ns; a++) {
      const double *ua = u + 6 * nodes[a];
      for (int d = 0; d < 6; d++) {
        ev += bv[6 * a + d] * ua[d];
      }
    }
    if (L->elem_voff) {
      ev -= (1.0 - L->relax_p) * L->elem_voff[e];
    }
  }
  for (size_t p = L->elem_facet_ptr[e]; p < L->elem_facet_ptr[e + 1]; p++) {
    size_t k = L->elem_facets[p];
    const double *B = L->B + 36 * k;
    const double *ui = u + 6 * nodes[L->facet_li[k]];
    const double *uj = u + 6 * nodes[L->facet_lj[k]];
    double *ek = eps + 4 * k;
    ek[0] = ev;
    for (int r = 0; r < 3; r++) {
      double s = 0.0;
      for (int d = 0; d < 6; d++) {
        s += B[12 * r + d] * ui[d] + B[12 * r + 6 + d] * uj[d];
      }
      ek[1 + r] = s;
    }
  }
}

int ldpmp_lattice_strains(const ldpmp_lattice *lat, const double *u,
                          double *eps) {
  for (size_t e = 0; e < lat->elem_count; e++) {
    element_strains(lat, e, u, eps);
  }
  return LDPMP_SUCCESS;
}

/* Generalised stress s and tangent C = ds/deps for facet k (see header). */
static void facet_generalised(const ldpmp_lattice *L, size_t k, double s[4],
                              double C[16]) {
  const double *sg = L->sig_new + 4 * k;
  const double *T = L->tan_new + 16 * k;
  if (L->vd) {
    s[0] = sg[0] - sg[1];
    s[1] = sg[1];
    s[2] = sg[2];
    s[3] = sg[3];
    if (C) {
      for (int b = 0; b < 4; b++) {
        C[b] = T[b] - T[4 + b];
        C[4 + b] = T[4 + b];
        C[8 + b] = T[8 + b];
        C[12 + b] = T[12 + b];
      }
    }
  } else {
    s[0] = 0.0;
    s[1] = sg[0] + sg[1];
    s[2] = sg[2];
    s[3] = sg[3];
    if (C) {
      for (int b = 0; b < 4; b++) {
        C[b] = 0.0;
        C[4 + b] = (b == 0) ? 0.0 : T[b] + T[4 + b];
        C[8 + b] = (b == 0) ? 0.0 : T[8 + b];
        C[12 + b] = (b == 0) ? 0.0 : T[12 + b];
      }
    }
  }
}

typedef struct {
  size_t facet;
  int status;
  char message[512];
} facet_failure;

int ldpmp_lattice_evaluate(ldpmp_lattice *L, const double *u, double dt,
                           double *f_int, double *kvalues,
                           ldpmp_lattice_stats *stats) {
  const ldpmp_mesh *M = L->mesh;
  double t0 = now_seconds();
  /* share of the pending eps_V drops (crack exclusion) this step applies */
  L->dt_eval = dt;
  L->relax_p = (L->dt_ref > 0.0 && dt < L->dt_ref) ? dt / L->dt_ref : 1.0;
  /* 1. strains (pure kinematics) */
  ldpmp_lattice_strains(L, u, L->eps_new);
  /* 2. facet updates in parallel; deterministic per facet */
  facet_failure fail = {(size_t)-1, 0, ""};
  long nf = (long)L->facet_count;
  for (int t = 0; t < L->threads; t++) {
    memset(&L->thread_stats[t], 0, sizeof L->thread_stats[t]);
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(L->threads)
#endif
  {
    int tid = 0;
#ifdef _OPENMP
    tid = omp_get_thread_num();
#endif
    ldpmp_facet_integrator *w = L->work[tid];
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (long kk = 0; kk < nf; kk++) {
      size_t k = (size_t)kk;
      int rc = ldpmp_facet_advance(
          w, M->facet_length[k], L->eps_old + 4 * k, L->eps_new + 4 * k, dt,
          &L->st_old[k], &L->st_new[k], L->sig_new + 4 * k,
          L->tan_new + 16 * k, &L->thread_stats[tid]);
      if (rc == LDPMP_SUCCESS && L->opt.numerical_tangent &&
          ldpmp_facet_damage(L->mat, &L->st_new[k]) > 0.0) {
        /* forward differences of the facet law on a damaged facet */
        const double *en = L->eps_new + 4 * k;
        double emax = 0.0;
        for (int b = 0; b < 4; b++) {
          emax = fmax(emax, fabs(en[b]));
        }
        double h = 1e-7 * fmax(emax, 1e-6);
        double ep[4], sp[4];
        ldpmp_facet_state tmp;
        double *T = L->tan_new + 16 * k;
        const double *s0 = L->sig_new + 4 * k;
        for (int b = 0; b < 4 && rc == LDPMP_SUCCESS; b++) {
          memcpy(ep, en, sizeof ep);
          ep[b] += h;
          rc = ldpmp_facet_advance(w, M->facet_length[k], L->eps_old + 4 * k,
                                   ep, dt, &L->st_old[k], &tmp, sp, NULL,
                                   &L->thread_stats[tid]);
          for (int a = 0; a < 4; a++) {
            T[4 * a + b] = (sp[a] - s0[a]) / h;
          }
        }
      }
      int bad = (rc != LDPMP_SUCCESS);
      for (int q = 0; q < 4 && !bad; q++) {
        bad = !isfinite(L->sig_new[4 * k + q]);
      }
      if (bad) {
#ifdef _OPENMP
#pragma omp critical(ldpmp_lattice_fail)
#endif
        {
          if (k < fail.facet) {
            fail.facet = k;
            fail.status = rc ? rc : LDPMP_ENUMERIC;
            snprintf(fail.message, sizeof fail.message, "%s",
                     rc ? ldpmp_error_message() : "non-finite stress");
          }
        }
      }
    }
  }
  double t1 = now_seconds();
  if (stats) {
    memset(stats, 0, sizeof *stats);
    for (int t = 0; t < L->threads; t++) {
      stats_add(&stats->facet, &L->thread_stats[t]);
    }
    stats->facet_seconds = t1 - t0;
  }
  if (fail.status) {
    const double *e = L->eps_new + 4 * fail.facet;
    return LDPMP_ERROR(
        fail.status,
        "facet %zu (nodes %zu-%zu): %s [eps_V=%.6g eps_N=%.6g eps_M=%.6g "
        "eps_L=%.6g, dt=%g s]",
        fail.facet, M->facet_nodes[2 * fail.facet],
        M->facet_nodes[2 * fail.facet + 1], fail.message, e[0], e[1], e[2],
        e[3], dt);
  }
  /* 3. serial assembly in fixed element order */
  memset(f_int, 0, L->dof_count * sizeof(double));
  if (kvalues) {
    memset(kvalues, 0, L->nnz * sizeof(double));
  }
  size_t ndmax = 6 * L->max_stencil;
  double *Kl = L->scratch;
  double *fl = Kl + ndmax * ndmax;
  double *H = fl + ndmax;  /* sum_k w C[0][x] B_x (nd) */
  double *H2 = H + ndmax;  /* sum_k w C[x][0] B_x (nd) */
  for (size_t e = 0; e < L->elem_count; e++) {
    const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
    size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
    size_t nd = 6 * ns;
    memset(fl, 0, nd * sizeof(double));
    if (kvalues) {
      memset(Kl, 0, nd * nd * sizeof(double));
      memset(H, 0, 2 * ndmax * sizeof(double));
    }
    const double *bv = L->vd ? L->elem_bv + 6 * L->elem_node_ptr[e] : NULL;
    double s0sum = 0.0, c00sum = 0.0;
    /* K = sum_k w B_k^T C_k B_k with B_k = [bv; B3_k] and bv shared by the
       element's facets: the bv-bv, bv-B3 and B3-B3 parts are accumulated
       separately (B3_k lives on the 12 DOFs of nodes i, j) */
    for (size_t p = L->elem_facet_ptr[e]; p < L->elem_facet_ptr[e + 1];
         p++) {
      size_t k = L->elem_facets[p];
      double s[4], C[16];
      facet_generalised(L, k, s, kvalues ? C : NULL);
      double w = L->gamma_l[k];
      const double *B = L->B + 36 * k;
      size_t idx[12];
      for (int d = 0; d < 6; d++) {
        idx[d] = 6 * (size_t)L->facet_li[k] + (size_t)d;
        idx[6 + d] = 6 * (size_t)L->facet_lj[k] + (size_t)d;
      }
      s0sum += w * s[0];
      for (int q = 0; q < 12; q++) {
        fl[idx[q]] += w * (s[1] * B[q] + s[2] * B[12 + q] + s[3] * B[24 + q]);
      }
      if (!kvalues) {
        continue;
      }
      c00sum += w * C[0];
      /* CB3 = w Cxx B3 (3 x 12), h = w C0x B3, h2 = w Cx0 B3 */
      double CB3[36];
      for (int a = 0; a < 3; a++) {
        double c1 = w * C[4 * (a + 1) + 1], c2 = w * C[4 * (a + 1) + 2],
               c3 = w * C[4 * (a + 1) + 3];
        for (int q = 0; q < 12; q++) {
          CB3[12 * a + q] = c1 * B[q] + c2 * B[12 + q] + c3 * B[24 + q];
        }
      }
      if (bv) {
        double a1 = w * C[1], a2 = w * C[2], a3 = w * C[3];
        double b1 = w * C[4], b2 = w * C[8], b3 = w * C[12];
        for (int q = 0; q < 12; q++) {
          H[idx[q]] += a1 * B[q] + a2 * B[12 + q] + a3 * B[24 + q];
          H2[idx[q]] += b1 * B[q] + b2 * B[12 + q] + b3 * B[24 + q];
        }
      }
      /* Kl[col q][row r] += sum_a B3[a][r] CB3[a][q] */
      for (int q = 0; q < 12; q++) {
        double *kc = Kl + idx[q] * nd;
        double c0 = CB3[q], c1 = CB3[12 + q], c2 = CB3[24 + q];
        for (int r = 0; r < 12; r++) {
          kc[idx[r]] += B[r] * c0 + B[12 + r] * c1 + B[24 + r] * c2;
        }
      }
    }
    if (bv) {
      for (size_t q = 0; q < nd; q++) {
        fl[q] += s0sum * bv[q];
      }
      if (kvalues) {
        for (size_t q = 0; q < nd; q++) {
          double *kc = Kl + q * nd;
          double cq = c00sum * bv[q] + H[q];
          double bq = bv[q];
          if (cq == 0.0 && bq == 0.0) {
            continue;
          }
          for (size_t r = 0; r < nd; r++) {
            kc[r] += bv[r] * cq + H2[r] * bq;
          }
        }
      }
    }
    /* scatter */
    for (size_t a = 0; a < ns; a++) {
      double *fa = f_int + 6 * nodes[a];
      for (int d = 0; d < 6; d++) {
        fa[d] += fl[6 * a + (size_t)d];
      }
    }
    if (!kvalues) {
      continue;
    }
    for (size_t b = 0; b < ns; b++) {
      size_t nb = nodes[b];
      int deg = L->adj_ptr[nb + 1] - L->adj_ptr[nb];
      for (size_t a = 0; a < ns; a++) {
        int idx = L->elem_pair
                      ? L->elem_pair[L->elem_pair_ptr[e] + b * ns + a]
                      : find_sorted(L->adj + L->adj_ptr[nb], deg,
                                    (int)nodes[a]);
        for (int c = 0; c < 6; c++) {
          size_t col = 6 * nb + (size_t)c;
          double *dst = kvalues + L->colptr[col] + 6 * idx;
          const double *src = Kl + (6 * b + (size_t)c) * nd + 6 * a;
          for (int r = 0; r < 6; r++) {
            dst[r] += src[r];
          }
        }
      }
    }
  }
  if (stats) {
    stats->assembly_seconds = now_seconds() - t1;
  }
  return LDPMP_SUCCESS;
}

int ldpmp_lattice_set_numerical_tangent(ldpmp_lattice *lat, int on) {
  int old = lat->opt.numerical_tangent;
  lat->opt.numerical_tangent = on;
  return old;
}

void ldpmp_lattice_commit(ldpmp_lattice *L, const double *u) {
  size_t nf = L->facet_count;
  if (L->elem_hs) {
    /* the last reweighting changed the internal force at fixed stress by
       sum_e hs_e 2 dbv_e; over this step's motion that force change did the
       work hs_e dbv_e . du (trapezoidal, as the external work is summed),
       which no load supplied */
    for (size_t e = 0; e < L->elem_count; e++) {
      if (L->elem_hs[e] == 0.0) {
        continue;
      }
      const double *dbv = L->elem_dbv + 24 * e;
      const size_t *nodes = L->elem_nodes + 4 * e;
      double w = 0.0;
      for (int a = 0; a < 4; a++) {
        for (int d = 0; d < 6; d++) {
          size_t g = 6 * nodes[a] + (size_t)d;
          w += dbv[6 * a + d] * (u[g] - L->u_old[g]);
        }
      }
      L->released -= L->elem_hs[e] * w;
    }
  }
  if (L->sig_prev) {
    memcpy(L->sig_prev, L->sig_old, 4 * nf * sizeof(double));
  }
  memcpy(L->st_old, L->st_new, nf * sizeof(ldpmp_facet_state));
  memcpy(L->eps_old, L->eps_new, 4 * nf * sizeof(double));
  memcpy(L->sig_old, L->sig_new, 4 * nf * sizeof(double));
  memcpy(L->u_old, u, L->dof_count * sizeof(double));
  update_volumetric_weights(L, L->dt_eval);
}

void ldpmp_lattice_energies(const ldpmp_lattice *L, double *internal,
                            double *dissipated) {
  double wi = 0.0, ed = 0.0;
  for (size_t k = 0; k < L->facet_count; k++) {
    double w = L->gamma_l[k];
    wi += w * L->st_old[k].work;
    ed += w * ldpmp_facet_dissipated(&L->st_old[k]);
  }
  /* the facets' work includes the work on the eps_V drops of crack
   * exclusion, done by no node: the energy they release (stored elastic
   * volumetric energy of a cracking tetrahedron) is dissipated in the crack */
  if (internal) {
    *internal = wi + L->released;
  }
  if (dissipated) {
    *dissipated = ed + L->released;
  }
}

const ldpmp_facet_state *ldpmp_lattice_states(const ldpmp_lattice *lat) {
  return lat->st_old;
}
const double *ldpmp_lattice_committed_strain(const ldpmp_lattice *lat) {
  return lat->eps_old;
}
const double *ldpmp_lattice_committed_stress(const ldpmp_lattice *lat) {
  return lat->sig_old;
}

size_t ldpmp_lattice_state_bytes(const ldpmp_lattice *lat) {
  size_t nf = lat->facet_count;
  return nf * sizeof(ldpmp_facet_state) + 8 * nf * sizeof(double) +
         lat->dof_count * sizeof(double) +
         (lat->exclude_crack ? (50 * lat->elem_count + 2) * sizeof(double) : 0);
}

void ldpmp_lattice_state_save(const ldpmp_lattice *lat, void *buf) {
  size_t nf = lat->facet_count;
  char *p = buf;
  memcpy(p, lat->st_old, nf * sizeof(ldpmp_facet_state));
  p += nf * sizeof(ldpmp_facet_state);
  memcpy(p, lat->eps_old, 4 * nf * sizeof(double));
  p += 4 * nf * sizeof(double);
  memcpy(p, lat->sig_old, 4 * nf * sizeof(double));
  p += 4 * nf * sizeof(double);
  memcpy(p, lat->u_old, lat->dof_count * sizeof(double));
  if (lat->exclude_crack) {
    p += lat->dof_count * sizeof(double);
    memcpy(p, lat->elem_voff, lat->elem_count * sizeof(double));
    p += lat->elem_count * sizeof(double);
    memcpy(p, lat->elem_dbv, 24 * lat->elem_count * sizeof(double));
    p += 24 * lat->elem_count * sizeof(double);
    memcpy(p, lat->elem_hs, lat->elem_count * sizeof(double));
    p += lat->elem_count * sizeof(double);
    memcpy(p, lat->facet_vw, 12 * lat->elem_count * sizeof(double));
    p += 12 * lat->elem_count * sizeof(double);
    memcpy(p, lat->facet_wst, 12 * lat->elem_count * sizeof(double));
    p += 12 * lat->elem_count * sizeof(double);
    memcpy(p, &lat->released, sizeof(double));
    p += sizeof(double);
    memcpy(p, &lat->dt_ref, sizeof(double));
  }
}

void ldpmp_lattice_state_load(ldpmp_lattice *lat, const void *buf) {
  size_t nf = lat->facet_count;
  const char *p = buf;
  memcpy(lat->st_old, p, nf * sizeof(ldpmp_facet_state));
  p += nf * sizeof(ldpmp_facet_state);
  memcpy(lat->eps_old, p, 4 * nf * sizeof(double));
  p += 4 * nf * sizeof(double);
  memcpy(lat->sig_old, p, 4 * nf * sizeof(double));
  p += 4 * nf * sizeof(double);
  memcpy(lat->u_old, p, lat->dof_count * sizeof(double));
  if (lat->exclude_crack) {
    p += lat->dof_count * sizeof(double);
    memcpy(lat->elem_voff, p, lat->elem_count * sizeof(double));
    p += lat->elem_count * sizeof(double);
    memcpy(lat->elem_dbv, p, 24 * lat->elem_count * sizeof(double));
    p += 24 * lat->elem_count * sizeof(double);
    memcpy(lat->elem_hs, p, lat->elem_count * sizeof(double));
    p += lat->elem_count * sizeof(double);
    memcpy(lat->facet_vw, p, 12 * lat->elem_count * sizeof(double));
    p += 12 * lat->elem_count * sizeof(double);
    memcpy(lat->facet_wst, p, 12 * lat->elem_count * sizeof(double));
    p += 12 * lat->elem_count * sizeof(double);
    memcpy(&lat->released, p, sizeof(double));
    p += sizeof(double);
    memcpy(&lat->dt_ref, p, sizeof(double));
    for (size_t e = 0; e < lat->elem_count; e++) {
      tet_volumetric_row(lat, e); /* from the restored weights */
    }
  }
  memcpy(lat->st_new, lat->st_old, nf * sizeof(ldpmp_facet_state));
  memcpy(lat->eps_new, lat->eps_old, 4 * nf * sizeof(double));
  memcpy(lat->sig_new, lat->sig_old, 4 * nf * sizeof(double));
}
