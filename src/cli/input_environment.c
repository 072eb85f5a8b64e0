/* Input schema and reader of the `environment` group of `ldpmp run`. SI
 * units (K, J/mol, s). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/input_environment.h"


static const ldpmp_key history_keys[] = {
    {.name = "times", .type = LDPMP_KEY_REAL_ARRAY, .unit = "s",
     .min_count = 1, .max_count = LDPMP_HISTORY_MAX,
     .doc = "times of the history points, strictly increasing (the value is "
            "linear in between and constant outside; required with values)"},
    {.name = "values", .type = LDPMP_KEY_REAL_ARRAY,
     .min_count = 1, .max_count = LDPMP_HISTORY_MAX, .range = "(0, inf)",
     .doc = "values at those times (one per time; required with times)"},
    {.name = NULL}};

const ldpmp_key ldpmp_schema_environment[] = {
    {.name = "shift", .type = LDPMP_KEY_ENUM, .choices = "none|arrhenius|wlf",
     .def = "none",
     .doc = "temperature shift a_T on every relaxation time theta_mu: "
            "arrhenius a_T = exp(E_a/R (1/T - 1/T_ref)); wlf log10 a_T = "
            "-C1 (T - T_ref)/(C2 + T - T_ref)"},
    {.name = "activation_energy", .type = LDPMP_KEY_REAL, .unit = "J/mol",
     .def = "0", .range = "[0, inf)", .doc = "Arrhenius activation energy E_a"},
    {.name = "reference_temperature", .type = LDPMP_KEY_REAL, .unit = "K",
     .range = "(0, inf)",
     .doc = "T_ref at which the chain's theta_mu hold; default "
            "material.leonov.temperature"},
    {.name = "wlf_c1", .type = LDPMP_KEY_REAL, .unit = "1", .def = "17.44",
     .doc = "WLF constant C1"},
    {.name = "wlf_c2", .type = LDPMP_KEY_REAL, .unit = "K", .def = "51.6",
     .range = "(0, inf)", .doc = "WLF constant C2 (C2 + T - T_ref > 0 over "
                                 "the whole history)"},
    {.name = "temperature", .type = LDPMP_KEY_GROUP, .children = history_keys,
     .doc = "temperature history T(t), K (absent: constant "
            "material.leonov.temperature); sigma_D0 = k T / V follows it when "
            "material.leonov.activation_volume is given"},
    {.name = "humidity_shift", .type = LDPMP_KEY_GROUP,
     .children = history_keys,
     .doc = "humidity shift factor history a_H(t) > 0 multiplying every "
            "theta_mu (< 1: moisture accelerates creep); absent: 1"},
    {.name = NULL}};

static int read_history(const ldpmp_input *in, const char *group,
                        ldpmp_history *h) {
  char pt[128], pv[128], q[160];
  size_t n, i;
  snprintf(pt, sizeof pt, "environment.%s.times", group);
  snprintf(pv, sizeof pv, "environment.%s.values", group);
  h->count = 0;
  if (!ldpmp_input_has(in, pt) && !ldpmp_input_has(in, pv)) {
    snprintf(q, sizeof q, "environment.%s", group);
    if (ldpmp_input_has(in, q)) {
      return ldpmp_input_error(in, q, "expected times and values");
    }
    return LDPMP_SUCCESS;
  }
  if (!ldpmp_input_has(in, pt)) {
    return ldpmp_input_error(in, pt, "missing (values are given)");
  }
  n = ldpmp_input_count(in, pt);
  if (ldpmp_input_count(in, pv) != n) {
    return ldpmp_input_error(in, pv, "expected one value per time (%zu), got %zu",
                             n, ldpmp_input_count(in, pv));
  }
  for (i = 0; i < n; i++) {
    snprintf(q, sizeof q, "%s.[%zu]", pt, i);
    h->t[i] = ldpmp_input_real(in, q);
    snprintf(q, sizeof q, "%s.[%zu]", pv, i);
    h->v[i] = ldpmp_input_real(in, q);
  }
  h->count = n;
  return LDPMP_SUCCESS;
}

int ldpmp_cli_read_environment(const ldpmp_input *in, const ldpmp_material *m,
                               ldpmp_environment *e) {
  const char *bad = NULL;
  char p[160];
  int rc;
  ldpmp_environment_defaults(e, m);
  e->law.kind = (ldpmp_shift_kind)ldpmp_input_enum(in, "environment.shift");
  e->law.activation_energy = ldpmp_input_real(in, "environment.activation_energy");
  if (ldpmp_input_has(in, "environment.reference_temperature")) {
    e->law.reference_temperature =
        ldpmp_input_real(in, "environment.reference_temperature");
  }
  e->law.c1 = ldpmp_input_real(in, "environment.wlf_c1");
  e->law.c2 = ldpmp_input_real(in, "environment.wlf_c2");
  if ((rc = read_history(in, "temperature", &e->temperature)) != 0 ||
      (rc = read_history(in, "humidity_shift", &e->humidity_factor)) != 0) {
    return rc;
  }
  if (ldpmp_environment_validate(e, &bad) != LDPMP_SUCCESS) {
    char msg[512];
    snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
    snprintf(p, sizeof p, "environment.%s", bad ? bad : "shift");
    return ldpmp_input_error(in, p, "%s", msg);
  }
  if (e->temperature.count > 1 && isfinite(m->sigma_D0) &&
      !(m->activation_volume > 0.0)) {
    ldpmp_log_warn("environment.temperature varies but sigma_D0 is given "
                   "directly: it stays %g Pa; give "
                   "material.leonov.activation_volume for sigma_D0 = k T / V",
                   m->sigma_D0);
  }
  return LDPMP_SUCCESS;
}
