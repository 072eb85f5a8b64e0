/* ldpmp geometry: the whole pipeline (diameters, placement, surface nodes,
 * Delaunay, notch filtering, tessellation) and the text summary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "specimen_shape.h"

/* nonzero if the tet centroid lies outside the specimen (the notch) */
static int tet_outside(const ldpmp_specimen *spec, const double *x,
                       const size_t *v) {
  double c[3] = {0, 0, 0};
  for (int a = 0; a < 4; a++) {
    for (int k = 0; k < 3; k++) {
      c[k] += 0.25 * x[3 * v[a] + k];
    }
  }
  return ldpmp_specimen_surface_distance(spec, c) < 0.0;
}

int ldpmp_geometry_generate(const ldpmp_specimen *spec,
                            const ldpmp_particles_options *opt,
                            ldpmp_mesh **out, ldpmp_geometry_stats *stats_out) {
  if (!out) {
    return LDPMP_ERROR(LDPMP_EINVAL, "geometry_generate: out is NULL");
  }
  *out = NULL;
  const char *bad_key = NULL;
  int rc = ldpmp_geometry_validate(spec, opt, &bad_key);
  if (rc != LDPMP_SUCCESS) {
    return rc;
  }
  ldpmp_geometry_stats st;
  memset(&st, 0, sizeof st);
  st.specimen_volume = ldpmp_specimen_volume(spec);
  st.target_fraction = ldpmp_geometry_target_fraction(opt);
  st.gap = ldpmp_geometry_gap(opt);

  ldpmp_rng *rng = NULL;
  double *diam = NULL, *centres = NULL, *surf = NULL, *x = NULL;
  size_t *tets = NULL, *used = NULL;
  ldpmp_mesh *mesh = NULL;
  size_t nd = 0, np = 0, ns = 0, nt = 0, flat = 0;

  double t0 = ldpmp_geometry_now();
  rc = ldpmp_rng_create(opt->seed, &rng);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  rc = ldpmp_psd_sample(opt, st.target_fraction * st.specimen_volume, rng,
                        &diam, &nd);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  st.particle_target = nd;
  rc = ldpmp_geometry_place(spec, opt, diam, nd, rng, &centres, &np, &st);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  double t1 = ldpmp_geometry_now();
  st.time_placement = t1 - t0;
  rc = ldpmp_geometry_surface_nodes(spec, opt, centres, diam, np, rng, &surf,
                                    &ns);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  double t2 = ldpmp_geometry_now();
  st.time_surface = t2 - t1;
  st.surface_node_count = ns;
  size_t nn = np + ns;
  x = malloc(3 * nn * sizeof *x);
  if (!x) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "geometry: out of memory");
    goto fail;
  }
  memcpy(x, centres, 3 * np * sizeof *x);
  memcpy(x + 3 * np, surf, 3 * ns * sizeof *x);
  free(centres);
  centres = NULL;
  free(surf);
  surf = NULL;
  if (nn >= 20000) {
    ldpmp_log_info("geometry: %zu particles + %zu surface nodes placed; "
                   "Delaunay (Qhull) of %zu nodes ...",
                   np, ns, nn);
  }
  rc = ldpmp_geometry_delaunay(x, nn, &tets, &nt, &flat);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  st.flat_tets_removed = flat;
  /* drop tets outside a non-convex domain */
  const ldpmp_specimen_ops *ops = ldpmp_specimen_ops_of(spec);
  size_t kept = 0;
  for (size_t e = 0; e < nt; e++) {
    if (ops->nonconvex && !ops->tet_outside &&
        tet_outside(spec, x, tets + 4 * e)) {
      st.outside_tets_removed++;
      continue;
    }
    if (ops->nonconvex && ops->tet_outside) {
      double xv[4][3], rv[4];
      for (int a = 0; a < 4; a++) {
        size_t v = tets[4 * e + (size_t)a];
        memcpy(xv[a], x + 3 * v, sizeof xv[a]);
        rv[a] = v < np ? 0.5 * diam[v] : 0.5 * opt->d_min;
      }
      if (ops->tet_outside(spec, (const double(*)[3])xv, rv)) {
        st.outside_tets_removed++;
        continue;
      }
    }
    memmove(tets + 4 * kept, tets + 4 * e, 4 * sizeof *tets);
    kept++;
  }
  nt = kept;
  if (nt == 0) {
    rc = LDPMP_ERROR(LDPMP_ENUMERIC,
                     "geometry: the Delaunay tetrahedralisation of %zu nodes "
                     "has no tetrahedron (all flat)",
                     nn);
    goto fail;
  }
  /* nodes referenced by no tet (duplicates Qhull merged, nodes left in the
   * notch) are dropped and the rest renumbered, keeping the order */
  used = calloc(nn, sizeof *used);
  if (!used) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "geometry: out of memory");
    goto fail;
  }
  for (size_t k = 0; k < 4 * nt; k++) {
    used[tets[k]] = 1;
  }
  size_t nkeep = 0, np_keep = 0;
  for (size_t i = 0; i < nn; i++) {
    if (used[i]) {
      used[i] = ++nkeep; /* 1-based new index */
      if (i < np) {
        np_keep++;
      }
    }
  }
  if (nkeep < nn) {
    ldpmp_log_warn("geometry: %zu node(s) belong to no tetrahedron and were "
                   "dropped (%zu particles)",
                   nn - nkeep, np - np_keep);
  }
  rc = ldpmp_mesh_alloc(nkeep, nt, &mesh);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  mesh->specimen = *spec;
  for (size_t i = 0; i < nn; i++) {
    if (!used[i]) {
      continue;
    }
    size_t j = used[i] - 1;
    memcpy(mesh->node_x + 3 * j, x + 3 * i, 3 * sizeof *x);
    if (i < np) {
      mesh->node_radius[j] = 0.5 * diam[i];
      mesh->node_kind[j] = LDPMP_NODE_PARTICLE;
    } else {
      mesh->node_radius[j] = 0.5 * opt->d_min;
      mesh->node_kind[j] = LDPMP_NODE_SURFACE;
    }
  }
  for (size_t k = 0; k < 4 * nt; k++) {
    mesh->tet_nodes[k] = used[tets[k]] - 1;
  }
  if (np_keep < np) {
    /* recompute the achieved fraction from the particles kept */
    double v = 0;
    for (size_t j = 0; j < mesh->node_count; j++) {
      if (mesh->node_kind[j] == LDPMP_NODE_PARTICLE) {
        double r = mesh->node_radius[j];
        v += 4.0 / 3.0 * LDPMP_GEOM_PI * r * r * r;
      }
    }
    st.achieved_fraction = v / st.specimen_volume;
    st.particle_count = np_keep;
  }
  st.surface_node_count = nkeep - np_keep;
  free(tets);
  tets = NULL;
  free(x);
  x = NULL;
  free(used);
  used = NULL;
  double t3 = ldpmp_geometry_now();
  st.time_delaunay = t3 - t2;
  rc = ldpmp_geometry_tessellate(mesh);
  if (rc != LDPMP_SUCCESS) {
    goto fail;
  }
  double t4 = ldpmp_geometry_now();
  st.time_tessellation = t4 - t3;
  st.tet_count = mesh->tet_count;
  st.facet_count = mesh->facet_count;
  st.mesh_volume = mesh->volume;
  st.facet_area_min = INFINITY;
  st.facet_area_max = 0;
  double asum = 0;
  for (size_t k = 0; k < mesh->facet_count; k++) {
    double a = mesh->facet_area[k];
    asum += a;
    st.facet_area_min = fmin(st.facet_area_min, a);
    st.facet_area_max = fmax(st.facet_area_max, a);
  }
  st.facet_area_mean = mesh->facet_count ? asum / (double)mesh->facet_count : 0;
  st.edge_min = INFINITY;
  st.edge_max = 0;
  for (size_t k = 0; k < mesh->facet_count; k += 2) {
    st.edge_min = fmin(st.edge_min, mesh->facet_length[k]);
    st.edge_max = fmax(st.edge_max, mesh->facet_length[k]);
  }
  free(diam);
  ldpmp_rng_destroy(&rng);
  if (stats_out) {
    *stats_out = st;
  }
  *out = mesh;
  return LDPMP_SUCCESS;

fail:
  if (stats_out) {
    *stats_out = st;
  }
  ldpmp_mesh_destroy(&mesh);
  free(used);
  free(tets);
  free(x);
  free(surf);
  free(centres);
  free(diam);
  ldpmp_rng_destroy(&rng);
  return rc;
}

void ldpmp_geometry_print_summary(FILE *f, const ldpmp_mesh *m,
                                  const ldpmp_geometry_stats *s) {
  const ldpmp_specimen *sp = &m->specimen;
  const ldpmp_specimen_ops *ops = ldpmp_specimen_ops_of(sp);
  fprintf(f, "ldpmp mesostructure summary (SI units)\n");
  fprintf(f, "specimen            : %s %g x %g x %g m", ops->label,
          sp->size[0], sp->size[1], sp->size[2]);
  if (ops->describe) {
    ops->describe(sp, f);
  }
  fprintf(f, "\n");
  fprintf(f, "specimen volume     : %.6e m^3\n", s->specimen_volume);
  fprintf(f, "mesh volume         : %.6e m^3 (ratio %.6f)\n", s->mesh_volume,
          s->mesh_volume / s->specimen_volume);
  fprintf(f, "particles           : %zu placed of %zu drawn\n",
          s->particle_count, s->particle_target);
  fprintf(f, "surface nodes       : %zu\n", s->surface_node_count);
  fprintf(f, "nodes               : %zu\n", m->node_count);
  fprintf(f, "tetrahedra          : %zu (flat removed %zu, outside the "
             "specimen removed %zu)\n",
          s->tet_count, s->flat_tets_removed, s->outside_tets_removed);
  fprintf(f, "facets              : %zu\n", s->facet_count);
  fprintf(f, "volume fraction     : %.4f achieved, %.4f target\n",
          s->achieved_fraction, s->target_fraction);
  fprintf(f, "min gap             : %.4e m\n", s->gap);
  fprintf(f, "placement attempts  : %ld\n", s->placement_attempts);
  fprintf(f, "rearrangement       : %zu particles placed by overlap, %ld "
             "sweeps\n",
          s->rearranged_particles, s->rearrangement_sweeps);
  fprintf(f, "facet area          : min %.4e  max %.4e  mean %.4e m^2\n",
          s->facet_area_min, s->facet_area_max, s->facet_area_mean);
  fprintf(f, "edge length         : min %.4e  max %.4e m\n", s->edge_min,
          s->edge_max);
  fprintf(f, "wall time           : placement %.3f s, surface %.3f s, "
             "Delaunay %.3f s, tessellation %.3f s\n",
          s->time_placement, s->time_surface, s->time_delaunay,
          s->time_tessellation);
}
