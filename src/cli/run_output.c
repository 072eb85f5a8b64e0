/* ldpmp run: output folder rule, run.json, crack statistics, VTK frames
 * and the mesostructure group. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <fnmatch.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/run_output.h"
#include "ldpmp/geometry.h"
#include "ldpmp/facet.h"
#include "ldpmp/parallel.h"

/* ------------------------------------------------------ output folder */

/* the files a run writes into its folder (and nothing else is touched) */
static const char *const run_files[] = {
    "run.csv",        "run.json",      "nodes.pvd",     "facets.pvd",
    "nodes_*.vtu",    "facets_*.vtu",  "particles.vtu", "tets.vtu",
    "facets.vtu",     "mesostructure.vtm", "checkpoint.bin", "curve.png",
    "compliance.png", "modulus.png",   "damage.png",    "crack_widths.png",
    "cracks.png",     "*.tmp.*"};

static int is_run_file(const char *name) {
  for (size_t k = 0; k < sizeof run_files / sizeof run_files[0]; k++) {
    if (fnmatch(run_files[k], name, 0) == 0) {
      return 1;
    }
  }
  return 0;
}

static int mkdir_p(const char *path) {
  char buf[2048];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++) {
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
        return LDPMP_ERROR(LDPMP_EIO, "cannot create folder %s: %s", buf,
                           strerror(errno));
      }
      *p = '/';
    }
  }
  if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot create folder %s: %s", buf,
                       strerror(errno));
  }
  return LDPMP_SUCCESS;
}

static int run_dir(const char *dir, int overwrite, int restart, int act) {
  DIR *d = opendir(dir);
  if (!d) {
    return act ? mkdir_p(dir) : LDPMP_SUCCESS;
  }
  size_t found = 0, removed = 0;
  char first[256] = "";
  int rc = LDPMP_SUCCESS;
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    if (!is_run_file(e->d_name)) {
      continue;
    }
    if (!found) {
      snprintf(first, sizeof first, "%s", e->d_name);
    }
    found++;
    if (act && overwrite && !restart) {
      char p[2400];
      snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
      if (remove(p) != 0) {
        rc = LDPMP_ERROR(LDPMP_EIO, "--overwrite: cannot remove %s: %s", p,
                         strerror(errno));
        break;
      }
      removed++;
    }
  }
  closedir(d);
  if (rc) {
    return rc;
  }
  if (found && !overwrite && !restart) {
    return LDPMP_ERROR(LDPMP_EINPUT,
                       "%s holds %zu files of an earlier run (%s, ...); "
                       "refusing to mix two runs: give --overwrite to "
                       "delete them first, --restart to continue that run, "
                       "or another folder (-o DIR or output.name)",
                       dir, found, first);
  }
  if (removed) {
    ldpmp_log_info("--overwrite: removed %zu files of the earlier run in %s",
                   removed, dir);
  }
  return LDPMP_SUCCESS;
}

int ldpmp_cli_run_dir_check(const char *dir, int overwrite, int restart) {
  return run_dir(dir, overwrite, restart, 0);
}

int ldpmp_cli_run_dir_prepare(const char *dir, int overwrite, int restart) {
  return run_dir(dir, overwrite, restart, 1);
}

/* ------------------------------------------------------------ run.json */

void ldpmp_cli_run_meta_init(const ldpmp_input *in, const ldpmp_run_config *cfg,
                             const ldpmp_specimen *spec,
                             ldpmp_cli_run_meta *meta) {
  memset(meta, 0, sizeof *meta);
  size_t nch = cfg->loading.channel_count;
  meta->channel_count = nch;
  size_t np = ldpmp_input_count(in, "boundary.platens");
  for (size_t ch = 0; ch < nch; ch++) {
    int c = cfg->channel_component[ch];
    meta->sign[ch] = 1.0;
    for (size_t p = 0; p < np; p++) {
      char key[160];
      snprintf(key, sizeof key, "boundary.platens.[%zu].name", p);
      if (strcmp(ldpmp_input_string(in, key), cfg->channel_platen[ch]) != 0) {
        continue;
      }
      snprintf(key, sizeof key, "boundary.platens.[%zu].face", p);
      const char *face = ldpmp_input_has(in, key) ? ldpmp_input_string(in, key)
                                                  : NULL;
      snprintf(key, sizeof key, "boundary.platens.[%zu].band_axis", p);
      const char *band = ldpmp_input_string(in, key);
      if (!face || c > 2 || (band && strcmp(band, "none") != 0) ||
          face[0] - 'x' != c) {
        break; /* no nominal stress: not a whole face pushed along its
                  normal */
      }
      snprintf(meta->face[ch], sizeof meta->face[ch], "%s", face);
      meta->sign[ch] = face[1] == '-' ? -1.0 : 1.0;
      ldpmp_specimen_section(spec, c, &meta->area[ch], &meta->length[ch]);
      break;
    }
  }
  const ldpmp_loading *ld = &cfg->loading;
  size_t ns = ld->segment_count;
  int hold = ns >= 2 && ld->channel_value[0][ns - 1] != 0.0 &&
             ld->channel_value[0][ns - 1] == ld->channel_value[0][ns - 2];
  if (hold) {
    meta->kind = ld->channel_force[0] ? "creep" : "relaxation";
  } else if (spec->shape == LDPMP_SPECIMEN_ANCHOR) {
    meta->kind = "pull-out";
  } else if (nch > 1) {
    meta->kind = "multiaxial";
  } else if (meta->area[0] == 0.0) {
    meta->kind = "bending";
  } else {
    meta->kind = meta->sign[0] * ld->channel_value[0][ns - 1] >= 0.0
                     ? "tension"
                     : "compression";
  }
}

double ldpmp_cli_ligament_area(const ldpmp_cli_run_meta *meta,
                               const ldpmp_specimen *spec) {
  double lig = ldpmp_specimen_ligament_area(spec);
  if (lig > 0.0) {
    return lig;
  }
  if (strcmp(meta->kind, "tension") == 0 && meta->channel_count == 1) {
    return meta->area[0];
  }
  return 0.0;
}

int ldpmp_cli_run_meta_write(const char *path, const ldpmp_cli_run_meta *meta,
                             const ldpmp_run_config *cfg,
                             const ldpmp_specimen *spec,
                             const ldpmp_cli_run_result *result) {
  char tmp[1400];
  snprintf(tmp, sizeof tmp, "%s.tmp.run", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s: %s", tmp,
                       strerror(errno));
  }
  static const char *comp[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  fprintf(f, "{\n  \"kind\": \"%s\",\n  \"crack_damage\": %g,\n",
          meta->kind, LDPMP_CLI_CRACK_DAMAGE);
  fprintf(f,
          "  \"specimen\": {\"shape\": \"%s\", \"size\": [%.17g, %.17g, "
          "%.17g], \"notch_width\": %.17g, \"notch_depth\": %.17g, "
          "\"rod_diameter\": %.17g},\n",
          ldpmp_specimen_shape_name(spec->shape), spec->size[0], spec->size[1], spec->size[2],
          spec->notch_width, spec->notch_depth, spec->rod_diameter);
  fprintf(f, "  \"channels\": [\n");
  for (size_t ch = 0; ch < meta->channel_count; ch++) {
    fprintf(f,
            "    {\"platen\": \"%s\", \"component\": \"%s\", \"control\": "
            "\"%s\", \"face\": \"%s\", \"area_m2\": %.17g, \"length_m\": "
            "%.17g}%s\n",
            cfg->channel_platen[ch], comp[cfg->channel_component[ch]],
            cfg->loading.channel_force[ch] ? "force" : "displacement",
            meta->face[ch], meta->area[ch], meta->length[ch],
            ch + 1 < meta->channel_count ? "," : "");
  }
  fprintf(f, "  ],\n");
  if (result != NULL && result->ligament_area > 0.0) {
    const double g = result->dissipated / result->ligament_area;
    fprintf(f,
            "  \"result\": {\"dissipated_J\": %.17g, \"ligament_area_m2\": "
            "%.17g, \"dissipated_per_ligament_J_m2\": %.17g, \"G_ft_J_m2\": "
            "%.17g, \"ratio_to_G_ft\": %.17g},\n",
            result->dissipated, result->ligament_area, g, result->G_ft,
            result->G_ft > 0.0 ? g / result->G_ft : 0.0);
  }
  if (result != NULL && result->mats != NULL) {
    ldpmp_cli_materials_json(f, result->mats, result->lat);
  }
  fprintf(f, "  \"units\": {\"time\": \"s\", \"length\": \"m\", "
             "\"force\": \"N\", \"stress\": \"Pa\", \"strain\": \"1\"}\n}\n");
  int bad = ferror(f) != 0;
  if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s", path);
  }
  return LDPMP_SUCCESS;
}

/* the dissipated energy per ligament area next to the facets' G_ft, on
 * stdout and in run.json (rewritten), where the run has a crack plane */
int ldpmp_cli_report_dissipation(const char *json,
                                 const ldpmp_cli_run_meta *meta,
                                 const ldpmp_run_config *cfg,
                                 const ldpmp_specimen *spec,
                                 const ldpmp_cli_materials *mats,
                                 const ldpmp_lattice *lat, double dissipated) {
  const ldpmp_material *mat = &mats->mat[mats->default_material];
  ldpmp_cli_run_result res = {.dissipated = dissipated,
                              .ligament_area =
                                  ldpmp_cli_ligament_area(meta, spec),
                              .G_ft = mat->G_ft,
                              .mats = mats->multi ? mats : NULL,
                              .lat = lat};
  if (!mat->fracture || !(res.ligament_area > 0.0) || !isfinite(dissipated)) {
    res.ligament_area = 0.0; /* no result entry */
    return mats->multi ? ldpmp_cli_run_meta_write(json, meta, cfg, spec, &res)
                       : LDPMP_SUCCESS;
  }
  const double g = dissipated / res.ligament_area;
  if (ldpmp_log_get_level() != LDPMP_LOG_QUIET) {
    printf("dissipated energy %.4g J over the %s %.4g mm^2: %.4g J/m^2 "
           "= %.3g x the facets' G_ft (%.4g J/m^2)\n",
           dissipated,
           spec->shape == LDPMP_SPECIMEN_ANCHOR ? "bond area pi d h_ef"
                                                : "ligament",
           1e6 * res.ligament_area, g, g / mat->G_ft, mat->G_ft);
    fflush(stdout);
  }
  return ldpmp_cli_run_meta_write(json, meta, cfg, spec, &res);
}

int ldpmp_cli_run_identity(const ldpmp_input *in, int estimate,
                           char **identity) {
  /* what defines the state: the output settings and the loading after the
   * restart point may change */
  static const char *const id_one[] = {
      "specimen", "particles", "material", "environment", "boundary",
      "solver",   "loading",   NULL};
  /* several materials: their groups too (absent with one material, whose
     identity stays what it was) */
  static const char *const id_many[] = {
      "specimen", "particles", "materials", "default_material", "regions",
      "interfaces", "interface_rule", "environment", "boundary",
      "solver",   "loading",   NULL};
  const char *const *id_include =
      ldpmp_input_has(in, "materials") ? id_many : id_one;
  static const char *const id_exclude[] = {
      "solver.threads", "loading.segments", "loading.channels.[].values",
      NULL};
  size_t idlen = 0;
  *identity = NULL;
  FILE *idf = open_memstream(identity, &idlen);
  if (!idf || ldpmp_input_write_flat(in, idf, id_include, id_exclude) ||
      (estimate && fputs("--error-estimate = on;\n", idf) < 0) ||
      fclose(idf) != 0) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "out of memory");
  }
  return LDPMP_SUCCESS;
}

/* ---------------------------------------------------------- cracks */

void ldpmp_cli_crack_stats(const ldpmp_mesh *mesh, const ldpmp_lattice *lat,
                           double *count, double *area, double *max_opening) {
  const ldpmp_facet_state *st = ldpmp_lattice_states(lat);
  double n = 0, a = 0, w = 0;
  for (size_t k = 0; k < mesh->facet_count; k++) {
    if (!ldpmp_lattice_facet_is_local(lat, k)) {
      continue; /* counted on its rank */
    }
    double o = ldpmp_facet_crack_opening(&st[k]);
    const ldpmp_material *mat =
        ldpmp_lattice_material_at(lat, ldpmp_lattice_facet_material(lat, k));
    w = fmax(w, o);
    if (ldpmp_facet_damage(mat, &st[k]) >= LDPMP_CLI_CRACK_DAMAGE) {
      n += 1;
      a += mesh->facet_area[k];
    }
  }
  const ldpmp_comm *c = ldpmp_comm_world();
  int ranks = ldpmp_comm_size(c);
  if (ranks > 1) {
    /* summed in rank order; the largest opening from every rank's own
       slot (a sum of zeros elsewhere), the same bits on every rank */
    double *v = calloc(2 + (size_t)ranks, sizeof(double));
    if (!v) {
      ldpmp_log_error("out of memory");
      ldpmp_comm_abort(c, 1);
      return;
    }
    v[0] = n;
    v[1] = a;
    v[2 + ldpmp_comm_rank(c)] = w;
    if (ldpmp_comm_sum(c, v, 2 + (size_t)ranks) != LDPMP_SUCCESS) {
      ldpmp_log_error("%s", ldpmp_error_message());
      ldpmp_comm_abort(c, 1);
    }
    n = v[0];
    a = v[1];
    for (int r = 0; r < ranks; r++) {
      w = r == 0 ? v[2] : fmax(w, v[2 + r]);
    }
    free(v);
  }
  *count = n;
  *area = a;
  *max_opening = w;
}

/* ------------------------------------------------------------ frames */

int ldpmp_cli_frames_init(ldpmp_cli_frames *w, const char *dir,
                          const ldpmp_mesh *mesh, const ldpmp_lattice *lat,
                          const ldpmp_solver *solver, size_t channel_count,
                          const size_t *ch_dof, const char *const *disp_cols,
                          const char *const *force_cols) {
  memset(w, 0, sizeof *w);
  snprintf(w->dir, sizeof w->dir, "%s", dir);
  w->mesh = mesh;
  w->lat = lat;
  w->solver = solver;
  w->channel_count = channel_count;
  for (size_t ch = 0; ch < channel_count; ch++) {
    w->ch_dof[ch] = ch_dof[ch];
    snprintf(w->ch_disp[ch], sizeof w->ch_disp[ch], "%s", disp_cols[ch]);
    snprintf(w->ch_force[ch], sizeof w->ch_force[ch], "%s", force_cols[ch]);
  }
  LDPMP_CHECK(ldpmp_facet_surface_create(mesh, 0.0, &w->surface));
  size_t nn = mesh->node_count, nf = mesh->facet_count;
  size_t np = w->surface->point_count;
  size_t nbuf = 6 * nn + 3 * np + 8 * nf + 2 * nf + nn + 1;
  w->buf = malloc(nbuf * sizeof(double));
  if (!w->buf) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "out of memory for the VTK output");
  }
  char path[1300];
  snprintf(path, sizeof path, "%s/nodes.pvd", dir);
  LDPMP_CHECK(ldpmp_pvd_create(path, &w->pvd_nodes));
  snprintf(path, sizeof path, "%s/facets.pvd", dir);
  LDPMP_CHECK(ldpmp_pvd_create(path, &w->pvd_facets));
  return LDPMP_SUCCESS;
}

void ldpmp_cli_frames_free(ldpmp_cli_frames *w) {
  ldpmp_pvd_destroy(&w->pvd_nodes);
  ldpmp_pvd_destroy(&w->pvd_facets);
  ldpmp_facet_surface_destroy(&w->surface);
  free(w->buf);
  w->buf = NULL;
}

int ldpmp_cli_frames_write(ldpmp_cli_frames *w, long step, double time) {
  const ldpmp_mesh *M = w->mesh;
  size_t nn = M->node_count, nf = M->facet_count;
  size_t np = w->surface->point_count;
  const double *u = ldpmp_solver_displacement(w->solver);
  const double *v = ldpmp_solver_ext_values(w->solver);
  const double *g = ldpmp_solver_ext_forces(w->solver);
  double *disp = w->buf, *rot = disp + 3 * nn, *sdisp = rot + 3 * nn;
  double *crack = sdisp + 3 * np, *dmg = crack + nf, *sn = dmg + nf,
         *stt = sn + nf, *ev = stt + nf, *en = ev + nf, *creep = en + nf;
  for (size_t a = 0; a < nn; a++) {
    for (int c = 0; c < 3; c++) {
      disp[3 * a + c] = u[6 * a + c];
      rot[3 * a + c] = u[6 * a + 3 + c];
    }
  }
  ldpmp_facet_surface_displacement(w->surface, M, u, sdisp);

  /* field data: time, step and the applied controls and their reactions */
  double tstep = (double)step;
  ldpmp_vtk_array fd[2 + 2 * LDPMP_LOADING_CHANNEL_MAX];
  size_t nfd = 0;
  fd[nfd++] = (ldpmp_vtk_array){"TimeValue", LDPMP_VTK_FLOAT64, 1, &time};
  fd[nfd++] = (ldpmp_vtk_array){"step", LDPMP_VTK_FLOAT64, 1, &tstep};
  for (size_t ch = 0; ch < w->channel_count; ch++) {
    fd[nfd++] = (ldpmp_vtk_array){w->ch_disp[ch], LDPMP_VTK_FLOAT64, 1,
                                  &v[w->ch_dof[ch]]};
    fd[nfd++] = (ldpmp_vtk_array){w->ch_force[ch], LDPMP_VTK_FLOAT64, 1,
                                  &g[w->ch_dof[ch]]};
  }

  ldpmp_vtk_array pd[] = {
      {"displacement_m", LDPMP_VTK_FLOAT64, 3, disp},
      {"rotation_rad", LDPMP_VTK_FLOAT64, 3, rot},
      {"radius_m", LDPMP_VTK_FLOAT64, 1, M->node_radius},
      {"kind", LDPMP_VTK_UINT8, 1, M->node_kind},
  };
  ldpmp_vtu_desc d = {.point_count = nn,
                      .points = M->node_x,
                      .cell_count = nn,
                      .cell_type = LDPMP_VTK_VERTEX,
                      .point_data = pd,
                      .point_data_count = 4,
                      .field_data = fd,
                      .field_data_count = nfd};
  char name[64], path[1200];
  snprintf(name, sizeof name, "nodes_%06ld.vtu", step);
  snprintf(path, sizeof path, "%s/%s", w->dir, name);
  LDPMP_CHECK(ldpmp_vtk_write_vtu(path, &d));
  LDPMP_CHECK(ldpmp_pvd_add(w->pvd_nodes, time, 0, name));

  const ldpmp_facet_state *st = ldpmp_lattice_states(w->lat);
  const double *eps = ldpmp_lattice_committed_strain(w->lat);
  const double *sig = ldpmp_lattice_committed_stress(w->lat);
  for (size_t k = 0; k < nf; k++) {
    crack[k] = ldpmp_facet_crack_opening(&st[k]);
    dmg[k] = ldpmp_facet_damage(
        ldpmp_lattice_material_at(w->lat,
                                  ldpmp_lattice_facet_material(w->lat, k)),
        &st[k]);
    sn[k] = sig[4 * k] + sig[4 * k + 1];
    stt[k] = hypot(sig[4 * k + 2], sig[4 * k + 3]);
    ev[k] = eps[4 * k];
    en[k] = eps[4 * k + 1];
    creep[k] = ldpmp_facet_creep_strain(&st[k]);
  }
  ldpmp_vtk_array spd[] = {{"displacement_m", LDPMP_VTK_FLOAT64, 3, sdisp}};
  ldpmp_vtk_array cd[] = {
      {"crack_opening_m", LDPMP_VTK_FLOAT64, 1, crack},
      {"damage", LDPMP_VTK_FLOAT64, 1, dmg},
      {"sigma_N_Pa", LDPMP_VTK_FLOAT64, 1, sn},
      {"sigma_T_Pa", LDPMP_VTK_FLOAT64, 1, stt},
      {"eps_V", LDPMP_VTK_FLOAT64, 1, ev},
      {"eps_N", LDPMP_VTK_FLOAT64, 1, en},
      {"creep_strain", LDPMP_VTK_FLOAT64, 1, creep},
      {"nodes", LDPMP_VTK_SIZE, 2, M->facet_nodes},
      {"normal", LDPMP_VTK_FLOAT64, 3, M->facet_n},
      {"area_m2", LDPMP_VTK_FLOAT64, 1, M->facet_area},
  };
  ldpmp_vtu_desc df = {.point_count = np,
                       .points = w->surface->points,
                       .cell_count = nf,
                       .cell_type = LDPMP_VTK_TRIANGLE,
                       .connectivity = w->surface->triangles,
                       .point_data = spd,
                       .point_data_count = 1,
                       .cell_data = cd,
                       .cell_data_count = sizeof cd / sizeof cd[0],
                       .field_data = fd,
                       .field_data_count = nfd};
  snprintf(name, sizeof name, "facets_%06ld.vtu", step);
  snprintf(path, sizeof path, "%s/%s", w->dir, name);
  LDPMP_CHECK(ldpmp_vtk_write_vtu(path, &df));
  LDPMP_CHECK(ldpmp_pvd_add(w->pvd_facets, time, 0, name));
  return LDPMP_SUCCESS;
}

int ldpmp_cli_frames_mesostructure(ldpmp_cli_frames *w) {
  const ldpmp_mesh *m = w->mesh;
  size_t nn = m->node_count, nt = m->tet_count, nf = m->facet_count;
  size_t nmax = nn > nt ? nn : nt;
  size_t *ids = malloc((nmax ? nmax : 1) * sizeof *ids);
  if (!ids) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "out of memory for the VTK output");
  }
  for (size_t i = 0; i < nmax; i++) {
    ids[i] = i;
  }
  char path[1300];
  int rc;
  ldpmp_vtk_array pd[] = {{"radius_m", LDPMP_VTK_FLOAT64, 1, m->node_radius},
                          {"kind", LDPMP_VTK_UINT8, 1, m->node_kind},
                          {"cell_volume_m3", LDPMP_VTK_FLOAT64, 1,
                           m->cell_volume},
                          {"node_id", LDPMP_VTK_SIZE, 1, ids}};
  ldpmp_vtu_desc d = {.point_count = nn, .points = m->node_x,
                      .cell_count = nn, .cell_type = LDPMP_VTK_VERTEX,
                      .point_data = pd, .point_data_count = 4};
  snprintf(path, sizeof path, "%s/particles.vtu", w->dir);
  rc = ldpmp_vtk_write_vtu(path, &d);
  if (!rc) {
    ldpmp_vtk_array cd[] = {{"volume_m3", LDPMP_VTK_FLOAT64, 1, m->tet_volume},
                            {"tet_id", LDPMP_VTK_SIZE, 1, ids}};
    ldpmp_vtu_desc td = {.point_count = nn, .points = m->node_x,
                         .cell_count = nt, .cell_type = LDPMP_VTK_TETRA,
                         .connectivity = m->tet_nodes, .cell_data = cd,
                         .cell_data_count = 2};
    snprintf(path, sizeof path, "%s/tets.vtu", w->dir);
    rc = ldpmp_vtk_write_vtu(path, &td);
  }
  if (!rc) {
    /* several materials: each facet's material index (run.json's order) */
    int multi = ldpmp_lattice_material_count(w->lat) > 1;
    size_t *mat = multi ? malloc((nf + 1) * sizeof *mat) : NULL;
    for (size_t k = 0; mat && k < nf; k++) {
      mat[k] = ldpmp_lattice_facet_material(w->lat, k);
    }
    ldpmp_vtk_array cd[] = {
        {"nodes", LDPMP_VTK_SIZE, 2, m->facet_nodes},
        {"normal", LDPMP_VTK_FLOAT64, 3, m->facet_n},
        {"area_m2", LDPMP_VTK_FLOAT64, 1, m->facet_area},
        {"projected_area_m2", LDPMP_VTK_FLOAT64, 1, m->facet_proj_area},
        {"length_m", LDPMP_VTK_FLOAT64, 1, m->facet_length},
        {"material", LDPMP_VTK_SIZE, 1, mat}};
    ldpmp_vtu_desc fd = {.point_count = w->surface->point_count,
                         .points = w->surface->points,
                         .cell_count = nf, .cell_type = LDPMP_VTK_TRIANGLE,
                         .connectivity = w->surface->triangles,
                         .cell_data = cd, .cell_data_count = mat ? 6 : 5};
    snprintf(path, sizeof path, "%s/facets.vtu", w->dir);
    rc = multi && !mat ? LDPMP_ERROR(LDPMP_ENOMEM, "out of memory")
                       : ldpmp_vtk_write_vtu(path, &fd);
    free(mat);
  }
  free(ids);
  if (!rc) {
    const char *names[] = {"particles", "facets", "tetrahedra"};
    const char *files[] = {"particles.vtu", "facets.vtu", "tets.vtu"};
    snprintf(path, sizeof path, "%s/mesostructure.vtm", w->dir);
    rc = ldpmp_vtk_write_vtm(path, names, files, 3);
  }
  return rc;
}

double ldpmp_cli_progress_done(long nsteps, const ldpmp_driver *d,
                               long completed) {
  if (nsteps > 0) {
    return (double)completed;
  }
  double f = ldpmp_driver_fraction(d);
  return f > 0.0 ? f : 0.0;
}

void ldpmp_cli_progress_where(long nsteps, const ldpmp_driver *d, long step,
                              char *buf, size_t size) {
  double f = nsteps > 0 ? -1.0 : ldpmp_driver_fraction(d);
  if (nsteps > 0) {
    snprintf(buf, size, "step %ld/%ld", step, nsteps);
  } else if (f >= 0.0) {
    snprintf(buf, size, "step %ld, %.1f %% of the horizon", step, 100.0 * f);
  } else {
    snprintf(buf, size, "step %ld", step);
  }
}

/* ------------------------------------------------------------ restart */

/* keep the header and the first @p rows data lines of a CSV (restart);
   times[k] (k = 1..rows, if not NULL) is the time column (the second) of
   data row k, printed with %.17g and so read back exactly */
int ldpmp_cli_csv_truncate(const char *path, long rows, double *times) {
  FILE *f = fopen(path, "r");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot read %s for the restart", path);
  }
  char tmp[1400];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *g = fopen(tmp, "w");
  if (!g) {
    fclose(f);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s", tmp);
  }
  char *line = NULL;
  size_t cap = 0;
  long n = 0;
  while (getline(&line, &cap, f) > 0 && n <= rows) {
    fputs(line, g);
    if (times && n > 0) {
      const char *c = strchr(line, ',');
      times[n] = c ? strtod(c + 1, NULL) : NAN;
    }
    n++;
  }
  free(line);
  fclose(f);
  if (fclose(g) != 0 || rename(tmp, path) != 0) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot rewrite %s", path);
  }
  if (n <= rows) {
    return LDPMP_ERROR(LDPMP_EIO,
                       "%s has %ld rows but the checkpoint is at step %ld",
                       path, n > 0 ? n - 1 : 0, rows);
  }
  return LDPMP_SUCCESS;
}

static int cmp_long(const void *a, const void *b) {
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* restart: list in the .pvd series every frame on disk up to step @p s0
 * (times[k]: the time of step k from run.csv; step 0 at t = 0) and remove
 * the frames of later steps */
int ldpmp_cli_relist_frames(ldpmp_cli_frames *w, long s0, const double *times) {
  DIR *dir = opendir(w->dir);
  if (!dir) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot read folder %s: %s", w->dir,
                       strerror(errno));
  }
  size_t n = 0, cap = 64;
  long *steps = malloc(cap * sizeof *steps);
  struct dirent *e;
  while (steps && (e = readdir(dir)) != NULL) {
    const char *nm = e->d_name;
    if (strlen(nm) != strlen("nodes_000000.vtu") ||
        strncmp(nm, "nodes_", 6) != 0 || strcmp(nm + 12, ".vtu") != 0 ||
        strspn(nm + 6, "0123456789") != 6) {
      continue;
    }
    long k = strtol(nm + 6, NULL, 10);
    if (n == cap) {
      long *grown = realloc(steps, 2 * cap * sizeof *steps);
      if (!grown) {
        free(steps);
        steps = NULL;
        break;
      }
      steps = grown;
      cap *= 2;
    }
    steps[n++] = k;
  }
  closedir(dir);
  if (!steps) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "out of memory");
  }
  qsort(steps, n, sizeof *steps, cmp_long);
  int rc = LDPMP_SUCCESS;
  for (size_t i = 0; i < n && rc == LDPMP_SUCCESS; i++) {
    long k = steps[i];
    char nodes[64], facets[64], path[1300];
    snprintf(nodes, sizeof nodes, "nodes_%06ld.vtu", k);
    snprintf(facets, sizeof facets, "facets_%06ld.vtu", k);
    snprintf(path, sizeof path, "%s/%s", w->dir, facets);
    if (k > s0) {
      remove(path);
      snprintf(path, sizeof path, "%s/%s", w->dir, nodes);
      remove(path);
      ldpmp_log_info("removed the frame of step %ld, after the checkpoint", k);
      continue;
    }
    if (access(path, F_OK) != 0) {
      continue; /* half a frame: not listed */
    }
    double t = k == 0 ? 0.0 : times[k];
    if ((rc = ldpmp_pvd_add(w->pvd_nodes, t, 0, nodes)) == 0) {
      rc = ldpmp_pvd_add(w->pvd_facets, t, 0, facets);
    }
  }
  free(steps);
  return rc;
}

