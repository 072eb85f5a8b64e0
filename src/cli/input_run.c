/* ldpmp CLI: schema and reading of the `ldpmp run` groups boundary, loading,
 * solver, output (SI units). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/input_environment.h"
#include "cli/input_geometry.h"
#include "cli/input_enum.h"
#include "cli/input_material.h"
#include "cli/input_regions.h"
#include "cli/input_petsc.h"
#include "cli/input_run.h"
#include "cli/input_indirect.h"
#include "cli/input_mesostructure.h"

#define FACES "x-|x+|y-|y+|z-|z+|rod|wall"

#define SELECTOR_KEYS \
    {.name = "face", .type = LDPMP_KEY_ENUM, .choices = FACES, \
     .doc = "specimen face whose surface nodes are selected (cylinder: z- " \
            "and z+ are the ends; anchor: rod = the rod's surface, wall = " \
            "the borehole wall, z- and z+ the annulus' ends)"}, \
    {.name = "nearest", .type = LDPMP_KEY_REAL_ARRAY, .unit = "m", \
     .min_count = 3, .max_count = 3, \
     .doc = "select the single node nearest to this point instead of a face"}, \
    {.name = "band_axis", .type = LDPMP_KEY_ENUM, .choices = "none|x|y|z", \
     .def = "none", \
     .doc = "restrict the face to a band |x_axis - band_center| <= " \
            "band_width/2 (support and load lines of bending)"}, \
    {.name = "band_center", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0", \
     .doc = "band centre coordinate"}, \
    {.name = "band_width", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0", \
     .range = "[0, inf)", .doc = "band width"}, \
    {.name = "tolerance", .type = LDPMP_KEY_REAL, .unit = "m", .def = "-1", \
     .doc = "distance from the face plane counted as on the face; < 0: " \
            "1e-6 of the specimen size"},


static const ldpmp_key support_keys[] = {
    SELECTOR_KEYS
    {.name = "components", .type = LDPMP_KEY_STRING, .required = 1,
     .doc = "fixed components: comma-separated among ux,uy,uz,rx,ry,rz, or "
            "'u' (translations), 'r' (rotations), 'all'"},
    {.name = NULL}};

static const ldpmp_key platen_keys[] = {
    {.name = "name", .type = LDPMP_KEY_STRING, .required = 1,
     .doc = "platen name used by loading.channels"},
    SELECTOR_KEYS
    {.name = "contact", .type = LDPMP_KEY_ENUM,
     .choices = "bonded|frictionless", .def = "bonded",
     .doc = "bonded: nodes move with the platen (translations and "
            "rotations); frictionless: only the normal translation is tied"},
    {.name = "normal", .type = LDPMP_KEY_ENUM, .choices = "auto|x|y|z",
     .def = "auto", .doc = "platen normal axis (auto: from the face)"},
    {.name = "free", .type = LDPMP_KEY_STRING, .def = "",
     .doc = "platen components left free (unloaded), e.g. 'rx,ry' for a "
            "hinged platen; all others are held at 0 unless loaded"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_boundary[] = {
    {.name = "supports", .type = LDPMP_KEY_LIST, .children = support_keys,
     .doc = "node sets with fixed (zero) components"},
    {.name = "platens", .type = LDPMP_KEY_LIST, .children = platen_keys,
     .max_count = 16,
     .doc = "rigid platens: a face's nodes tied to one 6-DOF master"},
    {.name = NULL}};

static const ldpmp_key segment_keys[] = {
    {.name = "duration", .type = LDPMP_KEY_REAL, .unit = "s", .required = 1,
     .range = "(0, inf)", .doc = "segment duration (real time matters: "
                                 "viscoelasticity)"},
    {.name = "steps", .type = LDPMP_KEY_INT, .def = "10",
     .range = "[1, 1000000]",
     .doc = "number of time steps in the segment"},
    {.name = "growth", .type = LDPMP_KEY_REAL, .def = "1", .range = "(0, inf)",
     .doc = "ratio of consecutive time steps (> 1: geometric growth for "
            "long holds, e.g. 1.5 for decades of creep in tens of steps)"},
    {.name = NULL}};

static const ldpmp_key channel_keys[] = {
    {.name = "platen", .type = LDPMP_KEY_STRING, .required = 1,
     .doc = "name of the loaded platen"},
    {.name = "component", .type = LDPMP_KEY_ENUM,
     .choices = "ux|uy|uz|rx|ry|rz", .required = 1,
     .doc = "loaded platen component"},
    {.name = "control", .type = LDPMP_KEY_ENUM, .choices = "displacement|force",
     .def = "displacement",
     .doc = "displacement (m, rad) or force (N, N m) control, for the whole "
            "history"},
    {.name = "values", .type = LDPMP_KEY_REAL_ARRAY, .required = 1,
     .min_count = 1,
     .doc = "value at the end of each segment (start 0; linear in time "
            "within a segment): m, rad, N or N m"},
    {.name = NULL}};

static const ldpmp_key measure_set_keys[] = {
    SELECTOR_KEYS
    {.name = NULL}};

static const ldpmp_key measure_keys[] = {
    {.name = "a", .type = LDPMP_KEY_GROUP, .children = measure_set_keys,
     .doc = "first node set (face or nearest, as boundary selectors); the "
            "measure subtracts its mean displacement (omit: absolute "
            "displacement of set b)"},
    {.name = "b", .type = LDPMP_KEY_GROUP, .children = measure_set_keys,
     .doc = "second node set (face or nearest); required"},
    {.name = "component", .type = LDPMP_KEY_ENUM, .choices = "ux|uy|uz",
     .def = "ux", .doc = "displacement component measured"},
    {.name = NULL}};

static const ldpmp_key indirect_keys[] = {
    {.name = "measure", .type = LDPMP_KEY_GROUP, .children = measure_keys,
     .doc = "required: controlled measure m = mean over b minus mean over a of the "
            "component (an extensometer, a crack-mouth opening)"},
    {.name = "target", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0",
     .doc = "required, nonzero: the run ends when the measure reaches this value (its sign "
            "is the direction)"},
    {.name = "increment", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0",
     .range = "[0, inf)",
     .doc = "required, > 0: measure increment of the first step"},
    {.name = "min_increment", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0",
     .range = "[0, inf)",
     .doc = "smallest increment after cuts; 0: increment / 2^max_cuts"},
    {.name = "max_increment", .type = LDPMP_KEY_REAL, .unit = "m", .def = "0",
     .range = "[0, inf)",
     .doc = "largest increment after growth; 0: increment (bounds the "
            "predictor's overshoot near a peak, docs/formulation.md)"},
    {.name = "growth", .type = LDPMP_KEY_REAL, .def = "1.5",
     .range = "(1, 10]",
     .doc = "increment factor after an easy step (divisor after a cut)"},
    {.name = "easy_iterations", .type = LDPMP_KEY_INT, .def = "4",
     .range = "[0, 1000]",
     .doc = "a step converged in at most this many Newton iterations and "
            "without a cut grows the next increment"},
    {.name = "hard_iterations", .type = LDPMP_KEY_INT, .def = "8",
     .range = "[0, 1000]",
     .doc = "a step that needed more Newton iterations (cut attempts "
            "included) shrinks the next increment by growth; 0: off"},
    {.name = "dissipation_increment", .type = LDPMP_KEY_REAL, .unit = "J",
     .def = "0", .range = "[0, inf)",
     .doc = "> 0: dissipated energy aimed at per step; the next increment "
            "is scaled by it over the last step's dissipation (within "
            "[1/growth^2, growth]); 0: off"},
    {.name = "max_steps", .type = LDPMP_KEY_INT, .def = "0",
     .range = "[0, inf)", .doc = "stop after this many steps (0: no limit)"},
    {.name = "switch_dissipation", .type = LDPMP_KEY_REAL, .unit = "J",
     .def = "-1",
     .doc = ">= 0: start under load control along the pattern and switch to "
            "the measure once the dissipated energy exceeds this (or load "
            "control fails to converge); < 0: the measure from the start"},
    {.name = "lambda_increment", .type = LDPMP_KEY_REAL, .def = "0.05",
     .range = "(0, inf)",
     .doc = "load-factor step under load control before the switch"},
    {.name = "arc", .type = LDPMP_KEY_GROUP, .children = ldpmp_schema_indirect_arc,
     .doc = "dissipation-based arc-length control taking over from the "
            "measure once energy is dissipated (follows a path that turns "
            "back in the measure itself)"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_loading[] = {
    {.name = "segments", .type = LDPMP_KEY_LIST, .children = segment_keys,
     .required = 1, .min_count = 1, .max_count = LDPMP_LOADING_SEGMENT_MAX,
     .doc = "the time grid: ramp, hold, unload, reload ..."},
    {.name = "channels", .type = LDPMP_KEY_LIST, .children = channel_keys,
     .required = 1, .min_count = 1, .max_count = LDPMP_LOADING_CHANNEL_MAX,
     .doc = "loaded platen components and their histories (two for "
            "biaxial loading)"},
    {.name = "indirect", .type = LDPMP_KEY_GROUP, .children = indirect_keys,
     .doc = "indirect displacement control (follows snap-back): the load "
            "factor lambda scales the channels' values at the end of the "
            "single segment (the pattern) and each step advances the "
            "measure instead; the segment's duration is the time from "
            "measure 0 to the target (its steps are not used). Omitted: "
            "the channels' histories are applied as given"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_run_solver[] = {
    {.name = "backend", .type = LDPMP_KEY_ENUM, .choices = "suitesparse|petsc",
     .def = "suitesparse",
     .doc = "linear algebra: suitesparse = the direct solvers of "
            "solver.linear; petsc = PETSc KSP with AMG or MUMPS "
            "(solver.petsc; only in an ldpmp configured with PETSc). Both "
            "run ldpmp's Newton iteration"},
    {.name = "petsc", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_solver_petsc,
     .doc = "PETSc backend: Krylov method, preconditioner, tolerances, "
            "options passed through"},
    {.name = "linear", .type = LDPMP_KEY_ENUM,
     .choices = "auto|klu|cholmod|umfpack", .def = "auto",
     .doc = "sparse direct solver; auto: CHOLMOD while the tangent is "
            "symmetric positive definite, else KLU (< 750 unknowns) or "
            "UMFPACK (measured: docs/formulation.md, \"Linear solver on the "
            "softening branch\")"},
    {.name = "newton", .type = LDPMP_KEY_ENUM,
     .choices = "full|modified|initial", .def = "full",
     .doc = "full: refactor every iteration; modified: once per step; "
            "initial: keep one factor across steps while it converges"},
    {.name = "rtol", .type = LDPMP_KEY_REAL, .def = "1e-6",
     .range = "(0, 1)", .doc = "residual tolerance relative to the "
                               "reaction/load scale (the largest reached "
                               "so far in the run)"},
    {.name = "atol_force", .type = LDPMP_KEY_REAL, .unit = "N", .def = "0",
     .range = "[0, inf)",
     .doc = "absolute residual floor; 0: 1e-10 E l_mean^2"},
    {.name = "max_iterations", .type = LDPMP_KEY_INT, .def = "30",
     .range = "[1, 1000]", .doc = "Newton iterations per (sub)step"},
    {.name = "max_cuts", .type = LDPMP_KEY_INT, .def = "8",
     .range = "[0, 30]", .doc = "step halvings before the run stops"},
    {.name = "line_search", .type = LDPMP_KEY_BOOL, .def = "true",
     .doc = "backtracking line search on the residual norm"},
    {.name = "facet_integrator", .type = LDPMP_KEY_ENUM,
     .choices = LDPMP_FACET_INTEGRATOR_NAMES, .def = "explicit",
     .doc = "facet law integrator (paper's explicit scheme or CVODE)"},
    {.name = "facet_rtol", .type = LDPMP_KEY_REAL, .def = "1e-6",
     .range = "(0, 1)", .doc = "CVODE relative tolerance"},
    {.name = "facet_atol", .type = LDPMP_KEY_REAL, .unit = "Pa", .def = "1e-3",
     .range = "(0, inf)", .doc = "CVODE absolute tolerance"},
    {.name = "overstress_time", .type = LDPMP_KEY_REAL, .unit = "s",
     .doc = "cvode only: > 0 integrates damage as the overstress ODE "
            "dd/dt = <phi>/overstress_time (rate-independent as it -> 0); 0: "
            "the rate-independent return at step ends (as in ldpmp facet)",
     .def = "0", .range = "[0, inf)"},
    {.name = "time_integration", .type = LDPMP_KEY_ENUM,
     .choices = "grid|structure|adaptive", .def = "grid",
     .doc = "grid: the loading's step grid, each step solved by Newton with "
            "the facet integrator (the paper's scheme); structure: the "
            "viscous strains of every facet under one CVODE integrator "
            "(BDF, error control by time_rtol/time_atol, own steps; the "
            "grid's step ends are output times only), equilibrium solved "
            "with the glassy stiffness; viscoelasticity without damage or "
            "compaction only (the run stops if a facet reaches a boundary), "
            "material.split = vd; adaptive: the paper's scheme with the "
            "global step chosen by step doubling to time_rtol/time_atol on "
            "displacements and creep strains, one row per accepted step, "
            "segment ends hit exactly (the grid's step counts set only the "
            "first step; solver.rtol is lowered to 1e-3 time_rtol)"},
    {.name = "time_rtol", .type = LDPMP_KEY_REAL, .def = "1e-6",
     .range = "[1e-12, 0.1]",
     .doc = "relative tolerance of the error-controlled time integration "
            "(time_integration = structure or adaptive; adaptive: on the "
            "creep strains per unit of log time, each Maxwell unit's part "
            "over its memory min(t, tau), and on each step's node "
            "translations)"},
    {.name = "time_atol", .type = LDPMP_KEY_REAL, .def = "0",
     .range = "[0, 1]",
     .doc = "absolute tolerance on the viscous (creep) strains (adaptive: "
            "times the specimen's largest side on displacements); 0: "
            "structure: time_rtol times the loading's strain scale (the RMS "
            "deviatoric facet strain of the glassy response at the largest "
            "segment-end load), so the error tracks time_rtol also while "
            "creep strains are small; adaptive: 1e-4 time_rtol"},
    {.name = "volumetric_strain", .type = LDPMP_KEY_ENUM,
     .choices = "tet|volume|cell", .def = "tet",
     .doc = "eps_V: tet = Eq. 4 per tetrahedron; volume = linearised volume "
            "change; cell = per particle cell (less locking near nu = 0.5)"},
    {.name = "exclude_crack_opening", .type = LDPMP_KEY_BOOL, .def = "true",
     .doc = "tet option with fracture: keep crack opening out of eps_V "
            "(each facet's normal strain increment weighted by 1 - d in "
            "tension); false = Eq. 4 on total strains, which locks cracks"},
    {.name = "tangent", .type = LDPMP_KEY_ENUM,
     .choices = "numerical|material|symmetrised",
     .def = "numerical",
     .doc = "on damaged facets: forward differences of the facet law "
            "(consistent, non-symmetric), the facet law's secant tangent "
            "(symmetric: CHOLMOD under linear = auto, more iterations), or "
            "the consistent one symmetrised (K + K^T)/2 (CHOLMOD while it "
            "stays positive definite)"},
    {.name = "threads", .type = LDPMP_KEY_INT, .def = "0", .range = "[0, 256]",
     .doc = "OpenMP threads of the facet loop (0: OMP_NUM_THREADS/all)"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_output[] = {
    {.name = "name", .type = LDPMP_KEY_STRING, .def = "run",
     .doc = "run name: results go to <directory>/<name>/"},
    {.name = "directory", .type = LDPMP_KEY_STRING, .def = "vtk_out",
     .doc = "output folder"},
    {.name = "vtk_every", .type = LDPMP_KEY_INT, .def = "1", .range = "[0, inf)",
     .doc = "write VTK files every N steps (0: first and last only)"},
    {.name = "checkpoint_every", .type = LDPMP_KEY_INT, .def = "10",
     .range = "[0, inf)",
     .doc = "write a restart checkpoint every N steps (0: never)"},
    {.name = "plot", .type = LDPMP_KEY_BOOL, .def = "true",
     .doc = "make the PNG figures at the end (curve, damage, crack widths, "
            "crack pattern; scripts/plot_run.py)"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_run[] = {
    {.name = "specimen", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_specimen, .required = 1,
     .doc = "specimen shape and size"},
    {.name = "particles", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_particles, .doc = "filler particles"},
    {.name = "mesostructure", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_mesostructure,
     .doc = "run a mesostructure read from files (written by `ldpmp mesh` "
            "or another LDPM preprocessor) instead of generating one"},
    {.name = "material", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_material_optional,
     .doc = "facet material law (required unless materials is given; then "
            "E is required)"},
    LDPMP_CLI_SCHEMA_MATERIALS_KEYS,
    {.name = "environment", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_environment,
     .doc = "temperature and humidity histories and the temperature shift "
            "law of the relaxation times"},
    {.name = "boundary", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_boundary, .required = 1,
     .doc = "supports and platens"},
    {.name = "loading", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_loading, .required = 1,
     .doc = "loading protocol"},
    {.name = "solver", .type = LDPMP_KEY_GROUP,
     .children = ldpmp_schema_run_solver, .doc = "nonlinear and linear solver"},
    {.name = "output", .type = LDPMP_KEY_GROUP, .children = ldpmp_schema_output,
     .doc = "results"},
    {.name = NULL}};

int ldpmp_cli_read_run(const ldpmp_input *in, ldpmp_run_config *cfg) {
  char p[256];
  memset(cfg, 0, sizeof *cfg);
  ldpmp_solver_options_defaults(&cfg->solver);
  ldpmp_lattice_options_defaults(&cfg->lattice);
  ldpmp_loading *ld = &cfg->loading;
  ld->segment_count = ldpmp_input_count(in, "loading.segments");
  for (size_t s = 0; s < ld->segment_count; s++) {
    snprintf(p, sizeof p, "loading.segments.[%zu].duration", s);
    ld->segment[s].duration = ldpmp_input_real(in, p);
    snprintf(p, sizeof p, "loading.segments.[%zu].steps", s);
    ld->segment[s].steps = ldpmp_input_int(in, p);
    snprintf(p, sizeof p, "loading.segments.[%zu].growth", s);
    ld->segment[s].growth = ldpmp_input_real(in, p);
  }
  if (ldpmp_input_has(in, "loading.indirect") && ld->segment_count != 1) {
    return ldpmp_input_error(in, "loading.segments",
                             "expected one segment with loading.indirect "
                             "(its channel values are the pattern), got %zu",
                             ld->segment_count);
  }
  ld->channel_count = ldpmp_input_count(in, "loading.channels");
  for (size_t c = 0; c < ld->channel_count; c++) {
    snprintf(p, sizeof p, "loading.channels.[%zu].values", c);
    size_t nv = ldpmp_input_count(in, p);
    if (nv != ld->segment_count) {
      return ldpmp_input_error(in, p,
                               "expected one value per segment (%zu), got %zu",
                               ld->segment_count, nv);
    }
    for (size_t s = 0; s < nv; s++) {
      char q[300];
      snprintf(q, sizeof q, "%s.[%zu]", p, s);
      ld->channel_value[c][s] = ldpmp_input_real(in, q);
    }
    snprintf(p, sizeof p, "loading.channels.[%zu].control", c);
    static const ldpmp_cli_enum control[] = {
        {"displacement", 0}, {"force", 1}, {NULL, 0}};
    ld->channel_force[c] = ldpmp_cli_enum_value(in, p, control);
    snprintf(p, sizeof p, "loading.channels.[%zu].platen", c);
    snprintf(cfg->channel_platen[c], sizeof cfg->channel_platen[c], "%s",
             ldpmp_input_string(in, p));
    snprintf(p, sizeof p, "loading.channels.[%zu].component", c);
    cfg->channel_component[c] = ldpmp_input_enum(in, p);
    for (size_t c2 = 0; c2 < c; c2++) {
      if (strcmp(cfg->channel_platen[c], cfg->channel_platen[c2]) == 0 &&
          cfg->channel_component[c] == cfg->channel_component[c2]) {
        return ldpmp_input_error(in, p,
                                 "platen '%s' component already loaded by "
                                 "loading.channels.[%zu]",
                                 cfg->channel_platen[c], c2);
      }
    }
  }
  if (ldpmp_input_has(in, "loading.indirect")) {
    int rc = ldpmp_cli_read_indirect(in, cfg);
    if (rc) {
      return rc;
    }
  }
  ldpmp_solver_options *so = &cfg->solver;
  static const ldpmp_cli_enum linear[] = {{"auto", LDPMP_LINSOLVE_AUTO},
                                          {"klu", LDPMP_LINSOLVE_KLU},
                                          {"cholmod", LDPMP_LINSOLVE_CHOLMOD},
                                          {"umfpack", LDPMP_LINSOLVE_UMFPACK},
                                          {NULL, LDPMP_LINSOLVE_AUTO}};
  static const ldpmp_cli_enum newton[] = {{"full", LDPMP_SOLVER_NEWTON_FULL},
                                          {"modified", LDPMP_SOLVER_NEWTON_MODIFIED},
                                          {"initial", LDPMP_SOLVER_NEWTON_INITIAL},
                                          {NULL, LDPMP_SOLVER_NEWTON_FULL}};
  static const ldpmp_cli_enum volstrain[] = {{"tet", LDPMP_LATTICE_VOLSTRAIN_TET},
                                             {"volume", LDPMP_LATTICE_VOLSTRAIN_VOLUME},
                                             {"cell", LDPMP_LATTICE_VOLSTRAIN_CELL},
                                             {NULL, LDPMP_LATTICE_VOLSTRAIN_TET}};
  static const ldpmp_cli_enum tangent[] = {
      {"numerical", LDPMP_LATTICE_TANGENT_DIFFERENCED},
      {"material", LDPMP_LATTICE_TANGENT_LAW},
      {"symmetrised", LDPMP_LATTICE_TANGENT_SYMMETRISED},
      {NULL, LDPMP_LATTICE_TANGENT_DIFFERENCED}};
  so->linear = (ldpmp_linsolve_kind)ldpmp_cli_enum_value(in, "solver.linear",
                                                       linear);
  int rcb = ldpmp_cli_read_solver_backend(in, so);
  if (rcb) {
    return rcb;
  }
  so->newton = (ldpmp_solver_newton_kind)ldpmp_cli_enum_value(in, "solver.newton",
                                                       newton);
  so->rtol_force = ldpmp_input_real(in, "solver.rtol");
  so->atol_force = ldpmp_input_real(in, "solver.atol_force");
  so->max_iterations = (int)ldpmp_input_int(in, "solver.max_iterations");
  so->max_cuts = (int)ldpmp_input_int(in, "solver.max_cuts");
  so->line_search = ldpmp_input_bool(in, "solver.line_search");
  ldpmp_lattice_options *lo = &cfg->lattice;
  /* by name through the library's registry (the schema checked it) */
  (void)ldpmp_facet_integrator_from_name(
      ldpmp_input_string(in, "solver.facet_integrator"), &lo->integrator);
  lo->integrator_options.rtol = ldpmp_input_real(in, "solver.facet_rtol");
  lo->integrator_options.atol = ldpmp_input_real(in, "solver.facet_atol");
  lo->integrator_options.overstress_time =
      ldpmp_input_real(in, "solver.overstress_time");
  cfg->time_integration = (int)ldpmp_input_enum(in, "solver.time_integration");
  ldpmp_ts_structure_options_defaults(&cfg->structure);
  cfg->structure.rtol = ldpmp_input_real(in, "solver.time_rtol");
  cfg->structure.atol = ldpmp_input_real(in, "solver.time_atol");
  ldpmp_scheme_adaptive_options_defaults(&cfg->adaptive);
  cfg->adaptive.rtol = cfg->structure.rtol;
  cfg->adaptive.atol = cfg->structure.atol;
  cfg->adaptive.max_rejections = so->max_cuts > 0 ? so->max_cuts : 1;
  if (cfg->time_integration == 2 &&
      so->rtol_force > 1e-3 * cfg->adaptive.rtol) {
    /* Newton's error must lie well below the step-doubling difference */
    so->rtol_force = fmax(1e-3 * cfg->adaptive.rtol, 1e-12);
  }
  lo->volstrain =
      (ldpmp_lattice_volstrain_kind)ldpmp_cli_enum_value(in, "solver.volumetric_strain",
                                                 volstrain);
  lo->threads = (int)ldpmp_input_int(in, "solver.threads");
  so->tangent = (ldpmp_lattice_tangent_kind)ldpmp_cli_enum_value(in, "solver.tangent",
                                                         tangent);
  lo->exclude_crack = ldpmp_input_bool(in, "solver.exclude_crack_opening");
  const char *name = ldpmp_input_string(in, "output.name");
  if (!name[0] || strchr(name, '/') || strlen(name) >= sizeof cfg->name) {
    return ldpmp_input_error(in, "output.name",
                             "expected a non-empty file name without '/' "
                             "(< 128 characters)");
  }
  snprintf(cfg->name, sizeof cfg->name, "%s", name);
  const char *dir = ldpmp_input_string(in, "output.directory");
  if (!dir[0] || strlen(dir) >= sizeof cfg->directory) {
    return ldpmp_input_error(in, "output.directory",
                             "expected a non-empty folder name");
  }
  snprintf(cfg->directory, sizeof cfg->directory, "%s", dir);
  cfg->vtk_every = ldpmp_input_int(in, "output.vtk_every");
  cfg->checkpoint_every = ldpmp_input_int(in, "output.checkpoint_every");
  cfg->plot = ldpmp_input_bool(in, "output.plot");
  /* platen names unique and channels referring to existing platens */
  size_t np = ldpmp_input_count(in, "boundary.platens");
  for (size_t a = 0; a < np; a++) {
    snprintf(p, sizeof p, "boundary.platens.[%zu].name", a);
    const char *na = ldpmp_input_string(in, p);
    for (size_t b = 0; b < a; b++) {
      char q[256];
      snprintf(q, sizeof q, "boundary.platens.[%zu].name", b);
      if (strcmp(na, ldpmp_input_string(in, q)) == 0) {
        return ldpmp_input_error(in, p, "platen name '%s' used twice", na);
      }
    }
  }
  for (size_t c = 0; c < ld->channel_count; c++) {
    int found = 0;
    for (size_t a = 0; a < np && !found; a++) {
      snprintf(p, sizeof p, "boundary.platens.[%zu].name", a);
      found = strcmp(ldpmp_input_string(in, p), cfg->channel_platen[c]) == 0;
    }
    if (!found) {
      snprintf(p, sizeof p, "loading.channels.[%zu].platen", c);
      return ldpmp_input_error(in, p, "no platen named '%s' in "
                                      "boundary.platens",
                               cfg->channel_platen[c]);
    }
  }
  /* selectors: face or nearest */
  const char *groups[2] = {"boundary.supports", "boundary.platens"};
  for (int g = 0; g < 2; g++) {
    size_t n = ldpmp_input_count(in, groups[g]);
    for (size_t a = 0; a < n; a++) {
      char f[256], q[256];
      snprintf(f, sizeof f, "%s.[%zu].face", groups[g], a);
      snprintf(q, sizeof q, "%s.[%zu].nearest", groups[g], a);
      if (!ldpmp_input_has(in, f) && !ldpmp_input_has(in, q)) {
        snprintf(f, sizeof f, "%s.[%zu]", groups[g], a);
        return ldpmp_input_error(in, f, "expected 'face' or 'nearest'");
      }
    }
  }
  return LDPMP_SUCCESS;
}

/* parse "ux,uy,rz" / "u" / "r" / "all" into a bit mask; -1 on error */
static int parse_components(const char *s) {
  static const char *const names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  unsigned mask = 0;
  char buf[128];
  snprintf(buf, sizeof buf, "%s", s);
  char *save = NULL;
  for (char *tok = strtok_r(buf, ", ", &save); tok;
       tok = strtok_r(NULL, ", ", &save)) {
    if (strcmp(tok, "all") == 0) {
      mask |= 63u;
    } else if (strcmp(tok, "u") == 0) {
      mask |= 7u;
    } else if (strcmp(tok, "r") == 0) {
      mask |= 56u;
    } else {
      int found = 0;
      for (int c = 0; c < 6; c++) {
        if (strcmp(tok, names[c]) == 0) {
          mask |= 1u << c;
          found = 1;
        }
      }
      if (!found) {
        return -1;
      }
    }
  }
  return (int)mask;
}

/* nodes selected by the selector at path prefix; malloc'ed */
int ldpmp_cli_select_nodes(const ldpmp_input *in, const char *prefix,
                           const ldpmp_mesh *M, size_t **out, size_t *count,
                           int *face_axis) {
  char p[256];
  *out = NULL;
  *count = 0;
  *face_axis = -1;
  size_t *sel = malloc((M->node_count + 1) * sizeof(size_t));
  if (!sel) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "out of memory");
  }
  snprintf(p, sizeof p, "%s.nearest", prefix);
  if (ldpmp_input_has(in, p)) {
    double x[3];
    for (int c = 0; c < 3; c++) {
      char q[300];
      snprintf(q, sizeof q, "%s.[%d]", p, c);
      x[c] = ldpmp_input_real(in, q);
    }
    size_t best = 0;
    double bd = INFINITY;
    for (size_t a = 0; a < M->node_count; a++) {
      double r[3];
      ldpmp_vec3_sub(M->node_x + 3 * a, x, r);
      double d = ldpmp_vec3_dot(r, r);
      if (d < bd) {
        bd = d;
        best = a;
      }
    }
    sel[0] = best;
    *out = sel;
    *count = 1;
    return LDPMP_SUCCESS;
  }
  snprintf(p, sizeof p, "%s.face", prefix);
  int face = ldpmp_input_enum(in, p);
  if (face >= 6) {
    /* the anchor's rod or borehole wall (axis z) */
    char t[256];
    snprintf(t, sizeof t, "%s.tolerance", prefix);
    double tol = ldpmp_input_real(in, t);
    size_t n = 0;
    if (ldpmp_anchor_select(M, face == 6 ? LDPMP_ANCHOR_ROD : LDPMP_ANCHOR_WALL,
                            tol < 0 ? 1e-6 * M->specimen.size[0] : tol, sel,
                            &n) != LDPMP_SUCCESS || n == 0) {
      free(sel);
      return ldpmp_input_error(in, p, "selects no node (\"rod\" and \"wall\" "
                                      "exist for specimen.shape = \"anchor\")");
    }
    *out = sel;
    *count = n;
    *face_axis = 2;
    return LDPMP_SUCCESS;
  }
  int axis = face / 2, upper = face % 2;
  double size[3] = {M->specimen.size[0], M->specimen.size[1],
                    M->specimen.size[2]};
  double plane = upper ? size[axis] : 0.0;
  char q[256];
  snprintf(q, sizeof q, "%s.tolerance", prefix);
  double tol = ldpmp_input_real(in, q);
  double smax = fmax(fmax(size[0], size[1]), size[2]);
  if (tol < 0) {
    tol = 1e-6 * smax;
  }
  snprintf(q, sizeof q, "%s.band_axis", prefix);
  int band = ldpmp_input_enum(in, q) - 1;
  snprintf(q, sizeof q, "%s.band_center", prefix);
  double bc = ldpmp_input_real(in, q);
  snprintf(q, sizeof q, "%s.band_width", prefix);
  double bw = ldpmp_input_real(in, q);
  size_t n = 0;
  for (size_t a = 0; a < M->node_count; a++) {
    const double *x = M->node_x + 3 * a;
    if (fabs(x[axis] - plane) > tol) {
      continue;
    }
    if (band >= 0 && fabs(x[band] - bc) > 0.5 * bw + tol) {
      continue;
    }
    sel[n++] = a;
  }
  if (n == 0) {
    free(sel);
    return ldpmp_input_error(in, p,
                             "selects no node (face plane at %g m, "
                             "tolerance %g m%s)",
                             plane, tol,
                             band >= 0 ? ", with the band restriction" : "");
  }
  *out = sel;
  *count = n;
  *face_axis = axis;
  return LDPMP_SUCCESS;
}

int ldpmp_cli_build_bc(const ldpmp_input *in, const ldpmp_mesh *mesh,
                       const ldpmp_run_config *cfg, ldpmp_bc **out) {
  ldpmp_bc *bc = NULL;
  int rc = ldpmp_bc_create(mesh, &bc);
  if (rc) {
    return rc;
  }
  char p[256];
  size_t ns = ldpmp_input_count(in, "boundary.supports");
  for (size_t a = 0; a < ns && !rc; a++) {
    snprintf(p, sizeof p, "boundary.supports.[%zu]", a);
    char q[300];
    snprintf(q, sizeof q, "%s.components", p);
    int mask = parse_components(ldpmp_input_string(in, q));
    if (mask <= 0) {
      rc = ldpmp_input_error(in, q,
                             "expected components among ux,uy,uz,rx,ry,rz "
                             "(comma-separated), u, r or all");
      break;
    }
    size_t *nodes = NULL, cnt = 0;
    int axis;
    rc = ldpmp_cli_select_nodes(in, p, mesh, &nodes, &cnt, &axis);
    if (!rc) {
      rc = ldpmp_bc_fix(bc, nodes, cnt, (unsigned)mask);
      if (rc) {
        char msg[512];
        snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
        rc = ldpmp_input_error(in, p, "%s", msg);
      }
    }
    free(nodes);
  }
  size_t np = ldpmp_input_count(in, "boundary.platens");
  for (size_t a = 0; a < np && !rc; a++) {
    snprintf(p, sizeof p, "boundary.platens.[%zu]", a);
    size_t *nodes = NULL, cnt = 0;
    int axis;
    rc = ldpmp_cli_select_nodes(in, p, mesh, &nodes, &cnt, &axis);
    if (rc) {
      break;
    }
    char q[300];
    snprintf(q, sizeof q, "%s.normal", p);
    int nsel = ldpmp_input_enum(in, q);
    int normal = nsel > 0 ? nsel - 1 : axis;
    if (normal < 0) {
      free(nodes);
      rc = ldpmp_input_error(in, q, "give the normal axis for a platen "
                                    "selected by 'nearest'");
      break;
    }
    snprintf(q, sizeof q, "%s.contact", p);
    static const ldpmp_cli_enum contacts[] = {
        {"bonded", LDPMP_BC_CONTACT_BONDED},
        {"frictionless", LDPMP_BC_CONTACT_FRICTIONLESS},
        {NULL, LDPMP_BC_CONTACT_BONDED}};
    ldpmp_bc_contact contact =
        (ldpmp_bc_contact)ldpmp_cli_enum_value(in, q, contacts);
    int platen = -1;
    rc = ldpmp_bc_add_platen(bc, nodes, cnt, contact, normal, &platen);
    free(nodes);
    if (rc) {
      char msg[512];
      snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
      rc = ldpmp_input_error(in, p, "%s", msg);
      break;
    }
    snprintf(q, sizeof q, "%s.free", p);
    const char *fr = ldpmp_input_string(in, q);
    if (fr && fr[0]) {
      int mask = parse_components(fr);
      if (mask < 0) {
        rc = ldpmp_input_error(in, q, "expected components among "
                                      "ux,uy,uz,rx,ry,rz");
        break;
      }
      for (int c = 0; c < 6; c++) {
        if (mask & (1 << c)) {
          ldpmp_bc_set(bc, ldpmp_bc_platen_dof(bc, platen, c), LDPMP_BC_DOF_FREE,
                       -1, 0.0);
        }
      }
    }
    /* channels on this platen */
    snprintf(q, sizeof q, "%s.name", p);
    const char *pname = ldpmp_input_string(in, q);
    for (size_t c = 0; c < cfg->loading.channel_count; c++) {
      if (strcmp(cfg->channel_platen[c], pname) != 0) {
        continue;
      }
      ldpmp_bc_set(bc,
                   ldpmp_bc_platen_dof(bc, platen, cfg->channel_component[c]),
                   cfg->loading.channel_force[c] ? LDPMP_BC_DOF_FORCE
                                                 : LDPMP_BC_DOF_PRESCRIBED,
                   (int)c, 1.0);
    }
  }
  if (rc) {
    ldpmp_bc_destroy(&bc);
    return rc;
  }
  *out = bc;
  return LDPMP_SUCCESS;
}
