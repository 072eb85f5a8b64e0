/* ldpmp run: quasi-static lattice test -> CSV per step, VTK XML series
 * (.pvd), load-displacement PNG, restart checkpoints. */
#define _POSIX_C_SOURCE 200809L
#define _GNU_SOURCE
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/input_environment.h"
#include "cli/input_geometry.h"
#include "cli/input_material.h"
#include "cli/input_mesostructure.h"
#include "cli/input_regions.h"
#include "cli/input_run.h"
#include "cli/plot.h"
#include "cli/resources.h"
#include "cli/run_output.h"
#include "cli/run_parallel.h"
#include "cli/run_scheme.h"
#include "ldpmp/csv.h"
#include "ldpmp/driver.h"
#include "ldpmp/geometry.h"
#include "ldpmp/lattice.h"
#include "ldpmp/parallel.h"
#include "ldpmp/solver.h"
#include "ldpmp/vtk.h"

static volatile sig_atomic_t interrupted = 0;

static void on_sigint(int sig) {
  (void)sig;
  interrupted = 1;
}

static void usage(FILE *f) {
  fprintf(f,
          "Usage: ldpmp run [options] FILE.cfg\n"
          "\n"
          "Quasi-static lattice test of a particle-filled polymer specimen\n"
          "under a loading history (tension, compression, bending, creep,\n"
          "relaxation). Results in <output.directory>/<output.name>/:\n"
          "  run.csv        one row per step (time, control values, reactions,\n"
          "                 energies and their balance error, iterations,\n"
          "                 nominal stress and strain, cracked facets)\n"
          "  run.json       test kind, specimen, loaded areas and lengths\n"
          "  nodes.pvd      node displacements and rotations (ParaView)\n"
          "  facets.pvd     facets with crack opening, damage, stresses\n"
          "  mesostructure.vtm  particles, facets and tetrahedra\n"
          "  curve.png      the test's curve (stress-strain, creep, relaxation,\n"
          "                 load-displacement), damage.png, crack_widths.png,\n"
          "                 cracks.png (scripts/plot_run.py, render_cracks.py)\n"
          "  checkpoint.bin restart point (ldpmp run --restart FILE.cfg)\n"
          "\n"
          "Options:\n"
          "  -o, --output DIR  results in DIR/<output.name>/ (output.directory)\n"
          "  --overwrite       delete an earlier run's files in that folder first\n"
          "                    (without it such a folder is refused)\n"
          "  --restart         continue from the last checkpoint\n"
          "  --stop-after N    stop (with a checkpoint) after step N\n"
          "  --error-estimate  run a reference at a 10x tighter tolerance (grid:\n"
          "                    10 substeps per step) alongside; run.csv gets\n"
          "                    the differences as global_error_* columns\n"
          "  --threads N       OpenMP threads of the facet loop\n"
          "  --no-plot         do not make PNG plots\n"
          "  --help-input      list every input key\n"
          "  -q, -v            quiet / verbose\n"
          "  -h, --help        this help\n"
          "Exit status: 0 done, 1 the run failed or was interrupted (the last\n"
          "converged state is written), 2 bad usage or input.\n");
}

/* most extra (scheme statistics) columns of run.csv */
#define RUN_EXTRA_MAX 16

static int write_vtk(ldpmp_cli_frames *w, long step, double time) {
  return ldpmp_cli_frames_write(w, step, time);
}

/* nominal stress and strain per channel and the crack columns of a row */
static size_t run_plot_columns(const ldpmp_cli_run_meta *meta,
                               const ldpmp_mesh *mesh,
                               const ldpmp_lattice *lat, const double *v,
                               const double *g, const size_t *ch_dof,
                               double *row) {
  size_t q = 0;
  for (size_t ch = 0; ch < meta->channel_count; ch++) {
    if (meta->area[ch] > 0) {
      row[q++] = meta->sign[ch] * g[ch_dof[ch]] / meta->area[ch];
      row[q++] = meta->sign[ch] * v[ch_dof[ch]] / meta->length[ch];
    }
  }
  ldpmp_cli_crack_stats(mesh, lat, &row[q], &row[q + 1], &row[q + 2]);
  return q + 3;
}

/* a displacement-controlled channel that moves without a reaction: nothing
   holds the specimen against it (e.g. only the loading platen is bonded) */
typedef struct {
  int warned;
  int carried[LDPMP_LOADING_CHANNEL_MAX]; /* once the reaction was real, a later
                                     drop is fracture, not a missing support */
} reaction_check;

static void check_reaction(reaction_check *r, const ldpmp_cli_run_meta *meta,
                           const ldpmp_run_config *cfg,
                           const ldpmp_material *mat,
                           const ldpmp_specimen *spec, const double *v,
                           const double *g, const size_t *ch_dof) {
  if (r->warned) {
    return;
  }
  double L = fmax(spec->size[0], fmax(spec->size[1], spec->size[2]));
  double lmin = fmin(spec->size[0], fmin(spec->size[1], spec->size[2]));
  for (size_t ch = 0; ch < meta->channel_count; ch++) {
    if (cfg->loading.channel_force[ch] || cfg->channel_component[ch] > 2) {
      continue;
    }
    /* force the specimen would carry if the motion strained it as a whole:
       E * (smallest side)^2 * displacement / (largest side) */
    double scale = mat->E * lmin * lmin * fabs(v[ch_dof[ch]]) / L;
    if (!(scale > 0)) {
      continue;
    }
    double ratio = fabs(g[ch_dof[ch]]) / scale;
    if (ratio >= 1e-3) {
      r->carried[ch] = 1;
    }
    if (ratio < 1e-6 && !r->carried[ch]) {
      static const char *comp[] = {"ux", "uy", "uz"};
      ldpmp_log_warn("loading.channels.[%zu] (platen %s, %s) moves by %.3g m "
                     "but its reaction is only %.3g N (%.1e of the %.3g N "
                     "the specimen would carry if that motion strained it): "
                     "nothing holds the specimen against this platen; check "
                     "the boundary (a fixed platen or supports); results "
                     "are a rigid-body motion",
                     ch, cfg->channel_platen[ch],
                     comp[cfg->channel_component[ch]], fabs(v[ch_dof[ch]]),
                     fabs(g[ch_dof[ch]]), ratio, scale);
      r->warned = 1;
      return;
    }
  }
}

/* the CLI's observers of the driver: CSV rows, VTK frames, progress, SIGINT */
typedef struct {
  ldpmp_cli_frames *vw;
  ldpmp_csv *csv;
  size_t nch;
  const size_t *ch_dof;
  ldpmp_progress *prog;
  long nsteps;
  const ldpmp_cli_run_meta *meta;
  const ldpmp_run_config *cfg;
  const ldpmp_material *mat;
  const ldpmp_cli_materials *mats;
  const ldpmp_specimen *spec;
  const ldpmp_mesh *mesh;
  const ldpmp_lattice *lat;
  ldpmp_cli_reference *ref; /* --error-estimate */
  reaction_check react;
  double row_clock;  /* wall clock (s) at the previous row */
  double dissipated; /* J, at the last row */
} run_observer;

static double wall_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int on_row(void *user, ldpmp_driver *d, const ldpmp_driver_row *r) {
  run_observer *o = user;
  const ldpmp_scheme_step_info *info = r->info;
  ldpmp_solver *solver = ldpmp_driver_solver(d);
  const double *v = ldpmp_solver_ext_values(solver);
  const double *g = ldpmp_solver_ext_forces(solver);
  double row[64 + RUN_EXTRA_MAX + 4 * LDPMP_LOADING_CHANNEL_MAX + 4 +
             2 * LDPMP_CLI_GROUP_MAX];
  size_t q = 0;
  row[q++] = (double)info->step;
  row[q++] = info->time;
  for (size_t ch = 0; ch < o->nch; ch++) {
    row[q++] = v[o->ch_dof[ch]];
    row[q++] = g[o->ch_dof[ch]];
  }
  double scale = fmax(fabs(info->external_work), fabs(info->internal_work));
  row[q++] = info->external_work;
  row[q++] = info->internal_work;
  row[q++] = info->internal_work - info->dissipated;
  row[q++] = info->dissipated;
  row[q++] = scale > 0 ? (info->external_work - info->internal_work) / scale
                       : 0.0;
  row[q++] = info->iterations;
  row[q++] = info->cuts;
  row[q++] = info->factorizations;
  row[q++] = info->residual;
  row[q++] = (double)info->lattice.facet.advances;
  row[q++] = (double)info->lattice.facet.steps;
  row[q++] = (double)info->lattice.facet.rhs_evals;
  row[q++] = (double)info->lattice.facet.failures;
  row[q++] = info->lattice.facet_seconds;
  row[q++] = info->lattice.assembly_seconds;
  const double now = wall_clock();
  row[q++] = now - o->row_clock; /* step_seconds */
  o->row_clock = now;
  o->dissipated = info->dissipated;
  q += run_plot_columns(o->meta, o->mesh, o->lat, v, g, o->ch_dof, row + q);
  /* several materials: the energies per region and interface */
  ldpmp_cli_energy_values(o->mats, o->lat, row + q);
  q += o->mats->multi ? 2 * o->mats->group_count : 0;
  /* the scheme's columns last, as in the header */
  for (size_t k = 0; k < r->extra_count && k < RUN_EXTRA_MAX; k++) {
    row[q++] = r->extra_value[k];
  }
  /* the estimated global error last */
  int rc = o->ref ? ldpmp_cli_reference_row(o->ref, info->time, solver,
                                            row + q) : 0;
  if (rc) {
    return rc;
  }
  check_reaction(&o->react, o->meta, o->cfg, o->mat, o->spec, v, g,
                 o->ch_dof);
  return ldpmp_csv_row(o->csv, row);
}

static int on_frame(void *user, ldpmp_driver *d, long step, double time) {
  (void)d;
  return write_vtk(((run_observer *)user)->vw, step, time);
}

static void on_progress(void *user, ldpmp_driver *d,
                        const ldpmp_scheme_step_info *info) {
  run_observer *o = user;
  if (o->ref && ldpmp_driver_checkpoint_step(d) == info->step &&
      ldpmp_cli_reference_checkpoint(o->ref, info->step) != 0) {
    ldpmp_log_warn("%s", ldpmp_error_message()); /* restart not possible */
  }
  char where[96], note[256];
  ldpmp_cli_progress_where(o->nsteps, d, info->step, where, sizeof where);
  snprintf(note, sizeof note, "%s, t = %.4g s, %d it, %d cuts", where,
           info->time, info->iterations, info->cuts);
  ldpmp_progress_update(o->prog,
                        ldpmp_cli_progress_done(o->nsteps, d, info->step), note);
}

/* within a step: Newton iteration, residual and cuts so far, so that a
 * long step (many iterations, cuts) shows it is working */
static void on_iteration(void *user, ldpmp_driver *d,
                         const ldpmp_driver_iteration *it) {
  run_observer *o = user;
  char where[96], note[256];
  ldpmp_cli_progress_where(o->nsteps, d, it->step, where, sizeof where);
  snprintf(note, sizeof note,
           "%s, t = %.4g..%.4g s, iteration %d (%d in the step), |R| = %.3g N, "
           "%d cuts",
           where, it->t0, it->t1, it->iteration, it->step_iterations,
           it->residual, it->cuts);
  ldpmp_progress_update(
      o->prog, ldpmp_cli_progress_done(o->nsteps, d, it->step - 1), note);
}

static int on_stop(void *user) {
  (void)user;
  return interrupted != 0;
}

int ldpmp_cmd_run(int argc, char **argv) {
  static const struct option longopts[] = {
      {"help", no_argument, NULL, 'h'},
      {"help-input", no_argument, NULL, 'H'},
      {"restart", no_argument, NULL, 'r'},
      {"output", required_argument, NULL, 'o'},
      {"overwrite", no_argument, NULL, 'O'},
      {"stop-after", required_argument, NULL, 's'},
      {"error-estimate", no_argument, NULL, 'e'},
      {"threads", required_argument, NULL, 't'},
      {"no-plot", no_argument, NULL, 'p'},
      {"quiet", no_argument, NULL, 'q'},
      {"verbose", no_argument, NULL, 'v'},
      {NULL, 0, NULL, 0}};
  int restart = 0, no_plot = 0, threads = -1, overwrite = 0, estimate = 0;
  const char *out_dir = NULL;
  long stop_after = -1;
  int c;
  optind = 1;
  while ((c = getopt_long(argc, argv, "hqvo:", longopts, NULL)) != -1) {
    switch (c) {
    case 'h':
      usage(stdout);
      return LDPMP_EXIT_OK;
    case 'H':
      ldpmp_input_print_schema(stdout, ldpmp_schema_run, "", 0);
      return LDPMP_EXIT_OK;
    case 'r':
      restart = 1;
      break;
    case 'o':
      out_dir = optarg;
      break;
    case 'O':
      overwrite = 1;
      break;
    case 's':
      stop_after = strtol(optarg, NULL, 10);
      break;
    case 'e':
      estimate = 1;
      break;
    case 't':
      threads = (int)strtol(optarg, NULL, 10);
      break;
    case 'p':
      no_plot = 1;
      break;
    case 'q':
      ldpmp_log_set_level(LDPMP_LOG_QUIET);
      break;
    case 'v':
      ldpmp_log_set_level(LDPMP_LOG_DEBUG);
      break;
    default:
      usage(stderr);
      return LDPMP_EXIT_USAGE;
    }
  }
  if (optind != argc - 1) {
    usage(stderr);
    return LDPMP_EXIT_USAGE;
  }
  const char *file = argv[optind];

  int rc, exit_code = LDPMP_EXIT_FAILED;
  ldpmp_input *in = NULL;
  ldpmp_mesh *mesh = NULL;
  ldpmp_lattice *lat = NULL;
  ldpmp_bc *bc = NULL;
  ldpmp_solver *solver = NULL;
  ldpmp_driver *driver = NULL;
  ldpmp_cli_reference *ref = NULL;
  double *times = NULL;
  char *identity = NULL;
  ldpmp_csv *csv = NULL;
  ldpmp_cli_frames vw;
  memset(&vw, 0, sizeof vw);
  static ldpmp_run_config cfg;
  ldpmp_specimen spec;
  ldpmp_particles_options popt;
  static ldpmp_cli_materials mats;
  const ldpmp_material *mat = &mats.mat[0];
  static ldpmp_environment env;

  /* ---- all input checks before any work */
  rc = ldpmp_input_open(file, ldpmp_schema_run, &in);
  if (!rc) {
    rc = ldpmp_cli_read_geometry(in, &spec, &popt);
  }
  if (!rc) {
    rc = ldpmp_cli_read_materials(in, &mats);
    mat = &mats.mat[mats.default_material];
  }
  if (!rc) {
    rc = ldpmp_cli_read_run(in, &cfg);
  }
  if (!rc) {
    rc = ldpmp_cli_read_environment(in, mat, &env);
  }
  if (!rc) {
    rc = ldpmp_cli_materials_check_environment(in, &mats, &env);
  }
  if (!rc) {
    rc = ldpmp_cli_check_scheme(in, &cfg, mat, &env, estimate);
  }
  if (rc) {
    ldpmp_cli_report_error();
    ldpmp_input_destroy(&in);
    return ldpmp_cli_exit_code(rc);
  }
  if (threads >= 0) {
    cfg.lattice.threads = threads;
  }
  if (out_dir) {
    snprintf(cfg.directory, sizeof cfg.directory, "%s", out_dir);
  }
  char dir[1100], path[1300];
  snprintf(dir, sizeof dir, "%s/%s", cfg.directory, cfg.name);
  if ((rc = ldpmp_cli_run_dir_check(dir, overwrite, restart)) != 0) {
    ldpmp_cli_report_error();
    ldpmp_input_destroy(&in);
    return ldpmp_cli_exit_code(rc);
  }
  ldpmp_cli_run_meta meta;
  ldpmp_cli_run_meta_init(in, &cfg, &spec, &meta);

  /* ---- mesostructure, lattice, boundary conditions */
  ldpmp_geometry_stats gst;
  rc = ldpmp_cli_mesostructure(in, &spec, &popt, LDPMP_CLI_LATTICE, &mesh,
                               &gst);
  if (rc) {
    goto fail;
  }
  ldpmp_log_info("mesostructure: %zu particles, %zu surface nodes, %zu "
                 "tetrahedra, %zu facets",
                 gst.particle_count, gst.surface_node_count, mesh->tet_count,
                 mesh->facet_count);
  /* the material of every facet; what each material's snapback rule does
     to its facets, before the first step */
  rc = ldpmp_cli_assign_materials(in, &mats, mesh);
  if (!rc) {
    rc = ldpmp_cli_materials_snapback(in, &mats, mesh, popt.d_max);
  }
  if (rc) {
    goto fail;
  }
  rc = ldpmp_cli_build_bc(in, mesh, &cfg, &bc);
  if (rc) {
    goto fail;
  }
  rc = ldpmp_cli_lattice_create(&mats, mesh, &cfg.lattice, &lat);
  if (rc) {
    goto fail;
  }
  rc = ldpmp_solver_create(lat, bc, &cfg.loading, &cfg.solver, &solver);
  if (rc) {
    if (rc == LDPMP_ESINGULAR) {
      char msg[2048];
      snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
      rc = ldpmp_input_error(in, "boundary", "%s", msg);
    }
    goto fail;
  }
  if (ldpmp_environment_active(&env)) {
    ldpmp_solver_set_environment(solver, &env);
  }

  /* ---- output */
  if ((rc = ldpmp_cli_run_dir_prepare(dir, overwrite, restart)) != 0) {
    goto fail;
  }
  const char *comp_names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  size_t nch = cfg.loading.channel_count;
  static char colbuf[LDPMP_LOADING_CHANNEL_MAX * 2][96];
  const char *cols[64 + RUN_EXTRA_MAX + 2 * LDPMP_LOADING_CHANNEL_MAX + 1 +
                   2 * LDPMP_CLI_GROUP_MAX];
  size_t ncol = 0;
  cols[ncol++] = "step";
  cols[ncol++] = "time";
  for (size_t ch = 0; ch < nch; ch++) {
    const char *unit_d = cfg.channel_component[ch] < 3 ? "m" : "rad";
    const char *unit_f = cfg.channel_component[ch] < 3 ? "N" : "N_m";
    snprintf(colbuf[2 * ch], sizeof colbuf[0], "%s_%s_disp_%s",
             cfg.channel_platen[ch], comp_names[cfg.channel_component[ch]],
             unit_d);
    snprintf(colbuf[2 * ch + 1], sizeof colbuf[0], "%s_%s_force_%s",
             cfg.channel_platen[ch], comp_names[cfg.channel_component[ch]],
             unit_f);
    cols[ncol++] = colbuf[2 * ch];
    cols[ncol++] = colbuf[2 * ch + 1];
  }
  const char *tail[] = {"external_work_J", "internal_work_J", "stored_J",
                        "dissipated_J", "energy_error", "newton_iterations",
                        "step_cuts", "factorizations", "residual_N",
                        "facet_advances", "facet_steps", "facet_rhs_evals",
                        "facet_failures", "facet_seconds", "assembly_seconds",
                        "step_seconds"};
  for (size_t q = 0; q < sizeof tail / sizeof tail[0]; q++) {
    cols[ncol++] = tail[q];
  }
  /* the columns of the plots: nominal stress and strain of every channel
     pushing a whole face along its normal, the cracked facets */
  static char nomcol[LDPMP_LOADING_CHANNEL_MAX * 2][96];
  for (size_t ch = 0; ch < nch; ch++) {
    if (meta.area[ch] > 0) {
      snprintf(nomcol[2 * ch], sizeof nomcol[0], "%s_%s_stress_Pa",
               cfg.channel_platen[ch], comp_names[cfg.channel_component[ch]]);
      snprintf(nomcol[2 * ch + 1], sizeof nomcol[0], "%s_%s_strain",
               cfg.channel_platen[ch], comp_names[cfg.channel_component[ch]]);
      cols[ncol++] = nomcol[2 * ch];
      cols[ncol++] = nomcol[2 * ch + 1];
    }
  }
  cols[ncol++] = "cracked_facets";
  cols[ncol++] = "cracked_area_m2";
  cols[ncol++] = "max_crack_opening_m";
  ncol += ldpmp_cli_energy_columns(&mats, cols + ncol);
  /* extended DOF of each channel */
  size_t ch_dof[LDPMP_LOADING_CHANNEL_MAX];
  {
    size_t np = ldpmp_input_count(in, "boundary.platens");
    for (size_t ch = 0; ch < nch; ch++) {
      for (size_t p = 0; p < np; p++) {
        char key[128];
        snprintf(key, sizeof key, "boundary.platens.[%zu].name", p);
        if (strcmp(ldpmp_input_string(in, key), cfg.channel_platen[ch]) == 0) {
          ch_dof[ch] =
              ldpmp_bc_platen_dof(bc, (int)p, cfg.channel_component[ch]);
        }
      }
    }
  }
  {
    const char *dcols[LDPMP_LOADING_CHANNEL_MAX], *fcols[LDPMP_LOADING_CHANNEL_MAX];
    for (size_t ch = 0; ch < nch; ch++) {
      dcols[ch] = colbuf[2 * ch];
      fcols[ch] = colbuf[2 * ch + 1];
    }
    if ((rc = ldpmp_cli_frames_init(&vw, dir, mesh, lat, solver, nch, ch_dof,
                                    dcols, fcols)) != 0) {
      goto fail;
    }
  }
  snprintf(path, sizeof path, "%s/run.json", dir);
  if ((rc = ldpmp_cli_run_meta_write(path, &meta, &cfg, &spec, NULL)) != 0) {
    goto fail;
  }
  char csv_path[1300], ck_path[1300];
  snprintf(csv_path, sizeof csv_path, "%s/run.csv", dir);
  snprintf(ck_path, sizeof ck_path, "%s/checkpoint.bin", dir);
  if ((rc = ldpmp_cli_run_identity(in, estimate, &identity)) != 0) {
    goto fail;
  }
  ldpmp_driver_options dopt;
  ldpmp_driver_options_defaults(&dopt);
  dopt.solver = solver;
  dopt.identity = identity;
  dopt.output_every = cfg.vtk_every;
  dopt.checkpoint_every = cfg.checkpoint_every;
  dopt.checkpoint_path = ck_path;
  if ((rc = ldpmp_cli_make_scheme(in, mesh, &cfg, solver, 0,
                                   &dopt.scheme)) != 0) {
    goto fail;
  }
  if ((rc = ldpmp_driver_create(&dopt, &driver)) != 0) {
    goto fail;
  }
  {
    const char *const *extra;
    size_t nextra = ldpmp_driver_extra_columns(driver, &extra);
    if (nextra > RUN_EXTRA_MAX) {
      rc = LDPMP_ERROR(LDPMP_EINVAL, "run.csv: %zu scheme columns, at most %d",
                       nextra, RUN_EXTRA_MAX);
      goto fail;
    }
    for (size_t k = 0; k < nextra; k++) {
      cols[ncol++] = extra[k];
    }
  }
  if (estimate) {
    snprintf(path, sizeof path, "%s/checkpoint_reference.bin", dir);
    if ((rc = ldpmp_cli_reference_create(in, mesh, &mats, &cfg, &env, bc,
                                         ch_dof, identity, path, &ref)) != 0) {
      goto fail;
    }
    const char *const *names;
    size_t n = ldpmp_cli_reference_columns(ref, &names);
    for (size_t k = 0; k < n; k++) {
      cols[ncol++] = names[k];
    }
    ldpmp_log_info("error estimate: a reference run at a %dx tighter "
                   "tolerance alongside (global_error_* columns)",
                   LDPMP_CLI_REFERENCE_FACTOR);
  }
  long nsteps = ldpmp_driver_step_count(driver);
  if (restart) {
    /* on several ranks every rank continues from rank 0's checkpoint; the
       others' run.csv and frames are fresh in their scratch folders */
    char ck_from[sizeof ck_path];
    snprintf(ck_from, sizeof ck_from, "%s", ck_path);
    rc = ldpmp_cli_parallel_restart_path(ck_from, sizeof ck_from);
    rc = rc ? rc : ldpmp_driver_restart(driver, ck_from);
    if ((rc = ldpmp_comm_agree(ldpmp_comm_world(), rc)) != 0) {
      goto fail;
    }
    long s0 = ldpmp_driver_current_step(driver);
    if (ref && (rc = ldpmp_cli_reference_restart(ref, s0)) != 0) {
      goto fail;
    }
    ldpmp_log_info("restart from %s at step %ld (t = %g s)", ck_path, s0,
                   ldpmp_driver_time(driver));
    times = calloc((size_t)s0 + 1, sizeof(double));
    if (!times) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "out of memory");
      goto fail;
    }
    if (!ldpmp_cli_parallel_writer()) {
      rc = ldpmp_csv_open(csv_path, cols, ncol, &csv);
    } else if ((rc = ldpmp_cli_csv_truncate(csv_path, s0, times)) == 0) {
      rc = ldpmp_csv_append(csv_path, ncol, &csv);
    }
    if (rc) {
      goto fail;
    }
    /* the frames on disk up to the checkpoint, back into the series
     * (whatever output.vtk_every was, and the frame of an interrupted
     * step); frames after it are of steps that will be run again */
    if (ldpmp_cli_parallel_writer() &&
        (rc = ldpmp_cli_relist_frames(&vw, s0, times)) != 0) {
      goto fail;
    }
  } else {
    if ((rc = ldpmp_csv_open(csv_path, cols, ncol, &csv)) != 0) {
      goto fail;
    }
    if ((rc = ldpmp_cli_frames_mesostructure(&vw)) != 0) {
      goto fail;
    }
  }

  struct sigaction sa, old_sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_sa);
  interrupted = 0;

  run_observer obs = {.vw = &vw,
                      .csv = csv,
                      .nch = nch,
                      .ch_dof = ch_dof,
                      .nsteps = nsteps,
                      .meta = &meta,
                      .cfg = &cfg,
                      .mat = mat,
                      .mats = &mats,
                      .spec = &spec,
                      .mesh = mesh,
                      .lat = lat,
                      .ref = ref,
                      .row_clock = wall_clock(),
                      .dissipated = NAN};
  /* total: the planned steps, or (not known) the horizon's fraction 1 */
  ldpmp_progress_create("run", nsteps > 0 ? (double)nsteps : 1.0, &obs.prog);
  ldpmp_driver_callbacks cb = {.user = &obs,
                               .row = on_row,
                               .frame = on_frame,
                               .progress = on_progress,
                               .iteration = on_iteration,
                               .stop = on_stop};
  ldpmp_driver_set_callbacks(driver, &cb);
  int run_rc = ldpmp_driver_run(driver, stop_after);
  ldpmp_progress_destroy(&obs.prog);
  sigaction(SIGINT, &old_sa, NULL);
  if (run_rc) {
    /* the driver kept the last converged state on disk */
    char msg[2048];
    snprintf(msg, sizeof msg, "%s%s", ldpmp_error_message(),
             run_rc == LDPMP_EINTERRUPTED ? ", continue with --restart" : "");
    int st = ldpmp_error_status();
    /* say what is on disk, not what should be */
    char ck[96];
    long ck_step = ldpmp_driver_checkpoint_step(driver);
    if (ck_step >= 0) {
      snprintf(ck, sizeof ck, "checkpoint.bin at step %ld", ck_step);
    } else {
      snprintf(ck, sizeof ck, "no checkpoint");
    }
    ldpmp_error_raise(st ? st : run_rc, __FILE__, __LINE__,
                      "%s (last converged step %ld; on disk in %s: run.csv "
                      "complete to step %zu, %s)",
                      msg, ldpmp_driver_current_step(driver), dir,
                      csv ? ldpmp_csv_rows(csv) : (size_t)0, ck);
    rc = run_rc;
    goto fail;
  }
  ldpmp_csv_close(&csv);
  ldpmp_linsolve_stats lst;
  ldpmp_solver_linear_stats(solver, &lst);
  ldpmp_log_info("done: %ld steps; linear solver %s: %ld analyses, %ld "
                 "factorisations (%.3g s), %ld solves (%.3g s, %ld Krylov "
                 "iterations); results in %s",
                 ldpmp_driver_current_step(driver),
                 ldpmp_linsolve_name(lst.active), lst.analyses,
                 lst.factorizations, lst.factor_seconds, lst.solves,
                 lst.solve_seconds, lst.iterations, dir);
  if ((rc = ldpmp_cli_report_dissipation(path, &meta, &cfg, &spec, &mats,
                                          lat, obs.dissipated)) != 0) {
    goto fail;
  }
  if (cfg.plot && !no_plot && stop_after < 0) {
    const char *args[] = {dir, NULL};
    if (ldpmp_cli_plot("plot_run.py", args) == 0) {
      ldpmp_log_info("plots: curve.png, damage.png, crack_widths.png in %s",
                     dir);
    }
    char pvd[1300], png2[1300];
    snprintf(pvd, sizeof pvd, "%s/facets.pvd", dir);
    snprintf(png2, sizeof png2, "%s/cracks.png", dir);
    const char *args2[] = {pvd, png2, "-1", NULL};
    if (ldpmp_cli_plot("render_cracks.py", args2) == 0) {
      ldpmp_log_info("crack pattern: %s", png2);
    }
  }
  exit_code = LDPMP_EXIT_OK;
  goto cleanup;
fail:
  ldpmp_cli_report_error();
  exit_code = ldpmp_cli_exit_code(rc);
cleanup:
  ldpmp_csv_close(&csv);
  ldpmp_cli_frames_free(&vw);
  free(times);
  free(identity);
  ldpmp_cli_reference_destroy(&ref);
  ldpmp_driver_destroy(&driver);
  ldpmp_solver_destroy(&solver);
  ldpmp_lattice_destroy(&lat);
  ldpmp_bc_destroy(&bc);
  ldpmp_mesh_destroy(&mesh);
  ldpmp_cli_materials_free(&mats);
  ldpmp_input_destroy(&in);
  return exit_code;
}
