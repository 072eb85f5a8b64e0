/* ldpmp CLI: reading of loading.indirect (the indirect displacement
 * control and its dissipation-based arc-length phase, loading.indirect.arc).
 * SI units. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/input_indirect.h"

const ldpmp_key ldpmp_schema_indirect_arc[] = {
    {.name = "dissipation", .type = LDPMP_KEY_REAL, .unit = "J", .def = "0",
     .range = "[0, inf)",
     .doc = "> 0: energy released in the first arc step (the secant form "
            "of docs/formulation.md, \"Dissipation-based arc-length "
            "control\"); 0: no arc"},
    {.name = "min_dissipation", .type = LDPMP_KEY_REAL, .unit = "J",
     .def = "0", .range = "[0, inf)",
     .doc = "smallest release after cuts; 0: dissipation / 2^max_cuts"},
    {.name = "max_dissipation", .type = LDPMP_KEY_REAL, .unit = "J",
     .def = "0", .range = "[0, inf)",
     .doc = "largest release after growth; 0: dissipation"},
    {.name = "switch_dissipation", .type = LDPMP_KEY_REAL, .unit = "J",
     .def = "0", .range = "[0, inf)",
     .doc = "the arc takes over at the start of a step once the dissipated "
            "energy exceeds this (and within any step whose measure finds "
            "no equilibrium once energy is dissipated)"},
    {.name = NULL}};

static int read_arc(const ldpmp_input *in, ldpmp_scheme_indirect_options *io) {
  io->arc_dissipation = ldpmp_input_real(in, "loading.indirect.arc.dissipation");
  io->arc_min_dissipation =
      ldpmp_input_real(in, "loading.indirect.arc.min_dissipation");
  io->arc_max_dissipation =
      ldpmp_input_real(in, "loading.indirect.arc.max_dissipation");
  io->arc_switch_dissipation =
      ldpmp_input_real(in, "loading.indirect.arc.switch_dissipation");
  if (!ldpmp_input_has(in, "loading.indirect.arc")) {
    return LDPMP_SUCCESS;
  }
  if (!(io->arc_dissipation > 0.0)) {
    return ldpmp_input_error(in, "loading.indirect.arc.dissipation",
                             "expected a positive energy (J) with the arc "
                             "group");
  }
  if (io->arc_min_dissipation > io->arc_dissipation) {
    return ldpmp_input_error(in, "loading.indirect.arc.min_dissipation",
                             "expected at most dissipation (%g J)",
                             io->arc_dissipation);
  }
  if (io->arc_max_dissipation > 0.0 &&
      io->arc_max_dissipation < io->arc_dissipation) {
    return ldpmp_input_error(in, "loading.indirect.arc.max_dissipation",
                             "expected 0 or at least dissipation (%g J)",
                             io->arc_dissipation);
  }
  return LDPMP_SUCCESS;
}

int ldpmp_cli_read_indirect(const ldpmp_input *in, ldpmp_run_config *cfg) {
  const ldpmp_loading *ld = &cfg->loading;
  ldpmp_scheme_indirect_options *io = &cfg->indirect_opt;
  ldpmp_scheme_indirect_options_defaults(io);
  cfg->indirect = 1;
  static const char *const need[4] = {
      "loading.indirect.measure", "loading.indirect.measure.b",
      "loading.indirect.target", "loading.indirect.increment"};
  for (int k = 0; k < 4; k++) {
    if (!ldpmp_input_has(in, need[k])) {
      return ldpmp_input_error(in, "loading.indirect",
                               "missing required key %s", need[k]);
    }
  }
  io->target = ldpmp_input_real(in, "loading.indirect.target");
  if (!(io->target != 0.0)) {
    return ldpmp_input_error(in, "loading.indirect.target",
                             "expected a nonzero measure");
  }
  io->increment = ldpmp_input_real(in, "loading.indirect.increment");
  if (!(io->increment > 0.0)) {
    return ldpmp_input_error(in, "loading.indirect.increment",
                             "expected a positive increment");
  }
  io->min_increment = ldpmp_input_real(in, "loading.indirect.min_increment");
  io->max_increment = ldpmp_input_real(in, "loading.indirect.max_increment");
  if (io->min_increment > io->increment) {
    return ldpmp_input_error(in, "loading.indirect.min_increment",
                             "expected at most increment (%g m)",
                             io->increment);
  }
  if (io->max_increment > 0.0 && io->max_increment < io->increment) {
    return ldpmp_input_error(in, "loading.indirect.max_increment",
                             "expected 0 or at least increment (%g m)",
                             io->increment);
  }
  if (io->increment > fabs(io->target)) {
    return ldpmp_input_error(in, "loading.indirect.increment",
                             "expected at most |target| (%g m)",
                             fabs(io->target));
  }
  io->growth = ldpmp_input_real(in, "loading.indirect.growth");
  io->easy_iterations =
      (int)ldpmp_input_int(in, "loading.indirect.easy_iterations");
  io->hard_iterations =
      (int)ldpmp_input_int(in, "loading.indirect.hard_iterations");
  io->dissipation_increment =
      ldpmp_input_real(in, "loading.indirect.dissipation_increment");
  io->max_steps = ldpmp_input_int(in, "loading.indirect.max_steps");
  io->switch_dissipation =
      ldpmp_input_real(in, "loading.indirect.switch_dissipation");
  io->lambda_increment =
      ldpmp_input_real(in, "loading.indirect.lambda_increment");
  io->rate = fabs(io->target) / ld->segment[0].duration;
  int any = 0;
  for (size_t c = 0; c < ld->channel_count; c++) {
    any |= ld->channel_value[c][0] != 0.0;
  }
  if (!any) {
    return ldpmp_input_error(in, "loading.channels",
                             "with loading.indirect at least one channel "
                             "needs a nonzero value (the pattern)");
  }
  const char *sets[2] = {"loading.indirect.measure.a",
                         "loading.indirect.measure.b"};
  for (int k = 0; k < 2; k++) {
    char f[128], q[128];
    snprintf(f, sizeof f, "%s.face", sets[k]);
    snprintf(q, sizeof q, "%s.nearest", sets[k]);
    if (ldpmp_input_has(in, sets[k]) && !ldpmp_input_has(in, f) &&
        !ldpmp_input_has(in, q)) {
      return ldpmp_input_error(in, sets[k], "expected 'face' or 'nearest'");
    }
  }
  return read_arc(in, io);
}
