/* ldpmp CLI: resource estimate and limit before a mesostructure is built.
 *
 * Memory of `ldpmp run` = RUN_BASE_BYTES + RUN_BYTES_PER_FACET * facets
 * + RUN_BYTES_PER_UNKNOWN * unknowns (6 per node), measured (peak RSS,
 * VmHWM) on tension runs of 15.5k and 191k facets: before the first
 * factorisation 2.13 kB per facet at both sizes (mesh, lattice state,
 * tangent pattern); the rest per unknown grew with the factor's fill from
 * 14 kB (1.6k unknowns) to 24 kB (17.6k, KLU) and 28 kB (235k, CHOLMOD,
 * bench/tension_large.cfg). The largest figures are used, so the estimate
 * is high by up to half at small sizes and close at large ones (see
 * docs/formulation.md, "Resources before work"). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/resources.h"

#define RUN_BASE_BYTES (16.0 * 1048576.0)
#define RUN_BYTES_PER_FACET 2200.0
#define RUN_BYTES_PER_UNKNOWN 28000.0

static double max_memory = -1.0; /* < 0: available memory; inf: none */

int ldpmp_cli_set_max_memory(const char *text) {
  if (strcmp(text, "none") == 0) {
    max_memory = INFINITY;
    return 0;
  }
  char *end = NULL;
  double v = strtod(text, &end);
  if (end == text || !(v > 0) || !isfinite(v)) {
    return -1;
  }
  const char *units = "KMGT";
  if (*end) {
    const char *u = strchr(units, *end == 'k' ? 'K' : *end);
    if (!u || (end[1] && strcmp(end + 1, "B") != 0 && strcmp(end + 1, "iB"))) {
      return -1;
    }
    v *= pow(1024.0, (double)(u - units + 1));
  }
  max_memory = v;
  return 0;
}

/* MemAvailable of /proc/meminfo, else free physical pages; bytes, or
 * INFINITY when neither can be read */
static double available_memory(void) {
  FILE *f = fopen("/proc/meminfo", "r");
  if (f) {
    char line[256];
    while (fgets(line, sizeof line, f)) {
      unsigned long long kb;
      if (sscanf(line, "MemAvailable: %llu kB", &kb) == 1) {
        fclose(f);
        return 1024.0 * (double)kb;
      }
    }
    fclose(f);
  }
#if defined(_SC_AVPHYS_PAGES) && defined(_SC_PAGESIZE)
  long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  if (pages > 0 && size > 0) {
    return (double)pages * (double)size;
  }
#endif
  return INFINITY;
}

static void human_bytes(char *out, size_t size, double b) {
  const char *unit[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int k = 0;
  while (b >= 1024.0 && k < 6) {
    b /= 1024.0;
    k++;
  }
  snprintf(out, size, "%.3g %s", b, unit[k]);
}

int ldpmp_cli_generate(const ldpmp_input *in, const ldpmp_specimen *spec,
                       const ldpmp_particles_options *opt,
                       ldpmp_cli_workload workload, ldpmp_mesh **mesh,
                       ldpmp_geometry_stats *stats) {
  ldpmp_geometry_size est;
  LDPMP_CHECK(ldpmp_geometry_estimate(spec, opt, &est));
  double unknowns = 6.0 * est.node_count;
  double bytes = RUN_BASE_BYTES + est.mesh_bytes;
  if (workload == LDPMP_CLI_LATTICE) {
    bytes = RUN_BASE_BYTES + RUN_BYTES_PER_FACET * est.facet_count +
            RUN_BYTES_PER_UNKNOWN * unknowns;
  }
  double limit = max_memory >= 0 ? max_memory : available_memory();
  const char *limit_kind = max_memory >= 0 ? "--max-memory" : "available memory";
  char need[32], have[32];
  human_bytes(need, sizeof need, bytes);
  human_bytes(have, sizeof have, limit);
  ldpmp_log_debug("resources (estimate): %.3g particles, %.3g surface nodes, "
                  "%.3g facets, %.3g unknowns; memory about %s (limit %s, "
                  "%s)",
                  est.particle_count, est.surface_node_count, est.facet_count,
                  unknowns, need, isfinite(limit) ? have : "none", limit_kind);
  if (bytes > limit) {
    return ldpmp_input_error(
        in, "particles.d_min",
        "the mesostructure would have about %.3g particles and %.3g facets "
        "(%.3g unknowns) and need about %s of memory, more than the limit of "
        "%s (%s); raise particles.d_min, shrink the specimen or lower "
        "particles.volume_fraction (or set the limit: ldpmp --max-memory "
        "SIZE ...)",
        est.particle_count, est.facet_count, unknowns, need, have, limit_kind);
  }
  int rc = ldpmp_geometry_generate(spec, opt, mesh, stats);
  if (rc == LDPMP_EFAILED) {
    /* the placement could not reach the volume fraction: an input problem;
     * the library's message gives the fraction reached and what to change */
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
    return ldpmp_input_error(in, "particles.volume_fraction", "%s", msg);
  }
  return rc;
}
