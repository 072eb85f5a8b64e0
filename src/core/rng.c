/* ldpmp core: seeded random numbers (GSL mt19937). */
#include <stdlib.h>

#include <gsl/gsl_rng.h>

#include "ldpmp/core.h"

struct ldpmp_rng {
  gsl_rng *r;
};

int ldpmp_rng_create(uint64_t seed, ldpmp_rng **out) {
  ldpmp_rng *rng = calloc(1, sizeof *rng);
  if (!rng) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "rng: out of memory");
  }
  rng->r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!rng->r) {
    free(rng);
    return LDPMP_ERROR(LDPMP_ENOMEM, "rng: out of memory");
  }
  /* mt19937 takes an unsigned long seed; fold 64 bits. */
  gsl_rng_set(rng->r, (unsigned long)(seed ^ (seed >> 32)));
  *out = rng;
  return LDPMP_SUCCESS;
}

void ldpmp_rng_destroy(ldpmp_rng **rng) {
  if (!rng || !*rng) {
    return;
  }
  gsl_rng_free((*rng)->r);
  free(*rng);
  *rng = NULL;
}

double ldpmp_rng_uniform(ldpmp_rng *rng) { return gsl_rng_uniform(rng->r); }

double ldpmp_rng_range(ldpmp_rng *rng, double lo, double hi) {
  return lo + (hi - lo) * gsl_rng_uniform(rng->r);
}
