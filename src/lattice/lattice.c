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
#ifdef _OPENMP
#include <omp.h>
#endif

#include "lattice/lattice_impl.h"
#include "ldpmp/shift.h"

void ldpmp_lattice_options_defaults(ldpmp_lattice_options *o) {
  memset(o, 0, sizeof *o);
  o->volstrain = LDPMP_LATTICE_VOLSTRAIN_TET;
  o->integrator = LDPMP_FACET_INTEGRATOR_EXPLICIT;
  ldpmp_facet_integrator_options_defaults(&o->integrator_options);
  o->threads = 0;
  o->exclude_crack = 1;
}

void ldpmp_lattice_facet_bmatrix(const double xi[3], const double xj[3],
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
  free(L->facet_mat);
  free(L->elem_rel);
  if (L->work) {
    for (size_t t = 0; t < (size_t)L->threads * L->mat_count; t++) {
      ldpmp_facet_integrator_destroy(&L->work[t]);
    }
    free(L->work);
  }
  free(L->thread_stats);
  free(L->scratch);
  free(L->elem_mine);
  free(L->elem_owner);
  free(L->facet_owner);
  free(L->rank_bytes);
  free(L->sync_buf);
  free(L);
  *plat = NULL;
}

/* Eq. 4 row of tetrahedron e: eps_V,e = bv . u with bv = sum_k vw_k
 * Gamma_k l_k / (3 Omega_e0) B_N,k (vw_k = 1 without crack exclusion) */
void lattice_tet_volumetric_row(ldpmp_lattice *L, size_t e) {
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
  double d = ldpmp_facet_damage(L->mats + lattice_facet_mat(L, k), st);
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
static void update_volumetric_weights(ldpmp_lattice *L, double dt,
                                      double *released) {
  if (!L->facet_vw) {
    return;
  }
  double p = L->relax_p; /* of the last (converged) evaluate */
  for (size_t e = 0; e < L->elem_count; e++) {
    if (L->elem_mine && !L->elem_mine[e]) {
      continue; /* another rank's element */
    }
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
      *released -= s * p * off;
      if (L->elem_rel) {
        L->elem_rel[e] -= s * p * off;
      }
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
    lattice_tet_volumetric_row(L, e);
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


int ldpmp_lattice_create(const ldpmp_mesh *mesh, const ldpmp_material *mat,
                         const ldpmp_lattice_options *opt,
                         ldpmp_lattice **out) {
  return ldpmp_lattice_create_materials(mesh, mat, 1, NULL, opt, out);
}

int ldpmp_lattice_create_materials(const ldpmp_mesh *mesh,
                                   const ldpmp_material *materials,
                                   size_t material_count,
                                   const unsigned *facet_material,
                                   const ldpmp_lattice_options *opt,
                                   ldpmp_lattice **out) {
  int rc;
  if (!mesh || !materials || !out || material_count == 0) {
    return LDPMP_ERROR(LDPMP_EINVAL, "lattice_create: NULL argument");
  }
  *out = NULL;
  const ldpmp_material *mat = materials;
  for (size_t m = 1; m < material_count; m++) {
    if (materials[m].split != mat->split) {
      return LDPMP_ERROR(LDPMP_EINVAL,
                         "lattice: material %zu has another split than "
                         "material 0 (one split for all materials)",
                         m);
    }
  }
  if (facet_material) {
    for (size_t k = 0; k < mesh->facet_count; k++) {
      if (facet_material[k] >= material_count) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "lattice: facet %zu has material %u of %zu", k,
                           facet_material[k], material_count);
      }
    }
  }
  ldpmp_lattice *L = calloc(1, sizeof *L);
  if (!L) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory");
  }
  L->mesh = mesh;
  L->mat = mat;
  L->mats = materials;
  L->mat_count = material_count;
  if (facet_material) {
    L->facet_mat = malloc((mesh->facet_count + 1) * sizeof(unsigned));
    if (!L->facet_mat) {
      free(L);
      return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory");
    }
    memcpy(L->facet_mat, facet_material,
           mesh->facet_count * sizeof(unsigned));
  }
  if (opt) {
    L->opt = *opt;
  } else {
    ldpmp_lattice_options_defaults(&L->opt);
  }
  L->vd = (mat->split != LDPMP_MATERIAL_SPLIT_CLASSICAL);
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
    ldpmp_lattice_facet_bmatrix(mesh->node_x + 3 * i, mesh->node_x + 3 * j,
                        mesh->facet_centroid + 3 * k, mesh->facet_n + 3 * k,
                        mesh->facet_m + 3 * k, mesh->facet_l + 3 * k, len,
                        L->B + 36 * k);
    L->gamma_l[k] = mesh->facet_proj_area[k] * len;
    ldpmp_facet_state_init(L->mats + lattice_facet_mat(L, k), &L->st_old[k]);
    L->st_new[k] = L->st_old[k];
  }
  int fracture = 0;
  for (size_t m = 0; m < material_count; m++) {
    fracture |= materials[m].fracture;
  }
  if (L->vd && fracture && L->opt.volstrain != LDPMP_LATTICE_VOLSTRAIN_TET) {
    ldpmp_log_warn("lattice: volumetric strain '%s' counts crack opening as "
                   "volumetric strain, which locks cracks; use 'tet' for "
                   "fracture (docs/formulation.md, \"Volumetric strain and "
                   "cracks\")",
                   L->opt.volstrain == LDPMP_LATTICE_VOLSTRAIN_CELL ? "cell"
                                                            : "volume");
  } else if (L->vd && fracture && !L->opt.exclude_crack) {
    ldpmp_log_warn("lattice: crack opening is counted in eps_V "
                   "(exclude_crack_opening = false): cracks lock");
  }
  if (L->vd && L->opt.volstrain == LDPMP_LATTICE_VOLSTRAIN_CELL) {
    rc = lattice_build_cell_elements(L);
  } else {
    rc = lattice_build_tet_elements(L);
  }
  if (rc) {
    goto fail;
  }
  if (L->exclude_crack && facet_material) {
    L->elem_rel = calloc(L->elem_count + 1, sizeof(double));
    if (!L->elem_rel) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory");
      goto fail;
    }
  }
  rc = lattice_build_pattern(L);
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
  L->work = calloc((size_t)nt * material_count, sizeof *L->work);
  L->thread_stats = calloc((size_t)nt, sizeof *L->thread_stats);
  size_t nd = 6 * L->max_stencil;
  L->scratch = malloc((nd * nd + 10 * nd + 64) * sizeof(double));
  if (!L->work || !L->thread_stats || !L->scratch) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory (workspaces)");
    goto fail;
  }
  for (size_t t = 0; t < (size_t)nt * material_count; t++) {
    rc = ldpmp_facet_integrator_create(materials + t % material_count,
                                       L->opt.integrator,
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

int ldpmp_lattice_set_environment(ldpmp_lattice *lat, double rate_factor,
                                  double sigma_D0) {
  for (size_t t = 0; t < (size_t)lat->threads * lat->mat_count; t++) {
    size_t m = t % lat->mat_count;
    /* several materials: each keeps its own sigma_D0 */
    int rc = ldpmp_facet_integrator_set_environment(
        lat->work[t], rate_factor,
        lat->mat_count == 1 ? sigma_D0 : lat->mats[m].sigma_D0);
    if (rc) {
      return rc;
    }
  }
  return LDPMP_SUCCESS;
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
size_t ldpmp_lattice_material_count(const ldpmp_lattice *lat) {
  return lat->mat_count;
}
const ldpmp_material *ldpmp_lattice_material_at(const ldpmp_lattice *lat,
                                                size_t index) {
  return index < lat->mat_count ? lat->mats + index : NULL;
}
size_t ldpmp_lattice_facet_material(const ldpmp_lattice *lat, size_t facet) {
  return lattice_facet_mat(lat, facet);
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


void ldpmp_lattice_commit(ldpmp_lattice *L, const double *u) {
  size_t nf = L->facet_count;
  /* distributed: this rank's elements only, their released energy summed
     over the ranks below (one number; the states stay with their rank) */
  double rel_local = 0.0;
  double *released = L->comm ? &rel_local : &L->released;
  L->gathered = 0;
  if (L->elem_hs) {
    /* the last reweighting changed the internal force at fixed stress by
       sum_e hs_e 2 dbv_e; over this step's motion that force change did the
       work hs_e dbv_e . du (trapezoidal, as the external work is summed),
       which no load supplied */
    for (size_t e = 0; e < L->elem_count; e++) {
      if (L->elem_hs[e] == 0.0 || (L->elem_mine && !L->elem_mine[e])) {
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
      *released -= L->elem_hs[e] * w;
      if (L->elem_rel) {
        L->elem_rel[e] -= L->elem_hs[e] * w;
      }
    }
  }
  if (L->sig_prev) {
    memcpy(L->sig_prev, L->sig_old, 4 * nf * sizeof(double));
  }
  memcpy(L->st_old, L->st_new, nf * sizeof(ldpmp_facet_state));
  memcpy(L->eps_old, L->eps_new, 4 * nf * sizeof(double));
  memcpy(L->sig_old, L->sig_new, 4 * nf * sizeof(double));
  memcpy(L->u_old, u, L->dof_count * sizeof(double));
  update_volumetric_weights(L, L->dt_eval, released);
  if (L->comm && L->facet_vw) {
    lattice_dist_reduce(L, &rel_local, 1);
    L->released += rel_local;
  }
}

void ldpmp_lattice_energies(const ldpmp_lattice *L, double *internal,
                            double *dissipated) {
  double wi = 0.0, ed = 0.0;
  for (size_t k = 0; k < L->facet_count; k++) {
    if (L->facet_owner && L->facet_owner[k] != L->rank) {
      continue; /* summed on its rank */
    }
    double w = L->gamma_l[k];
    wi += w * L->st_old[k].work;
    ed += w * ldpmp_facet_dissipated(&L->st_old[k]);
  }
  if (L->comm) {
    double v[2] = {wi, ed};
    lattice_dist_reduce(L, v, 2);
    wi = v[0];
    ed = v[1];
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

double ldpmp_lattice_trial_damage_growth(const ldpmp_lattice *L) {
  double g = 0.0;
  for (size_t k = 0; k < L->facet_count; k++) {
    g = fmax(g, L->st_new[k].damage - L->st_old[k].damage);
  }
  return g;
}

void ldpmp_lattice_energies_grouped(const ldpmp_lattice *L,
                                    const size_t *facet_group,
                                    size_t group_count, double *internal,
                                    double *dissipated) {
  for (size_t g = 0; g < group_count; g++) {
    internal[g] = dissipated[g] = 0.0;
  }
  for (size_t k = 0; k < L->facet_count; k++) {
    if (L->facet_owner && L->facet_owner[k] != L->rank) {
      continue; /* summed on its rank */
    }
    size_t g = facet_group[k];
    double w = L->gamma_l[k];
    internal[g] += w * L->st_old[k].work;
    dissipated[g] += w * ldpmp_facet_dissipated(&L->st_old[k]);
  }
  /* the energy released by crack exclusion in element e (no node did its
     work: dissipated in the crack) goes to the element's facets in
     proportion to Gamma_k l_k */
  for (size_t e = 0; L->elem_rel && e < L->elem_count; e++) {
    double rel = L->elem_rel[e], wsum = 0.0;
    if (rel == 0.0 || (L->elem_mine && !L->elem_mine[e])) {
      continue;
    }
    size_t p0 = L->elem_facet_ptr[e], p1 = L->elem_facet_ptr[e + 1];
    for (size_t p = p0; p < p1; p++) {
      wsum += L->gamma_l[L->elem_facets[p]];
    }
    for (size_t p = p0; p < p1 && wsum != 0.0; p++) {
      size_t k = L->elem_facets[p];
      double share = rel * L->gamma_l[k] / wsum;
      internal[facet_group[k]] += share;
      dissipated[facet_group[k]] += share;
    }
  }
  if (L->comm) {
    lattice_dist_reduce(L, internal, group_count);
    lattice_dist_reduce(L, dissipated, group_count);
  }
  /* not kept per element (a lattice of ldpmp_lattice_create): the first
     group */
  if (group_count > 0 && !L->elem_rel) {
    internal[0] += L->released;
    dissipated[0] += L->released;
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
         (lat->exclude_crack ? (50 * lat->elem_count + 2) * sizeof(double) : 0) +
         (lat->elem_rel ? lat->elem_count * sizeof(double) : 0);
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
    p += sizeof(double);
    if (lat->elem_rel) {
      memcpy(p, lat->elem_rel, lat->elem_count * sizeof(double));
    }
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
    p += sizeof(double);
    if (lat->elem_rel) {
      memcpy(lat->elem_rel, p, lat->elem_count * sizeof(double));
    }
    for (size_t e = 0; e < lat->elem_count; e++) {
      lattice_tet_volumetric_row(lat, e); /* from the restored weights */
    }
  }
  memcpy(lat->st_new, lat->st_old, nf * sizeof(ldpmp_facet_state));
  memcpy(lat->eps_new, lat->eps_old, 4 * nf * sizeof(double));
  memcpy(lat->sig_new, lat->sig_old, 4 * nf * sizeof(double));
  lat->gathered = 1; /* every rank loaded the whole state */
}

