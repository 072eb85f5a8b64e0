/* ldpmp geometry: random sequential addition of particles with a spatial
 * hash grid (uniform cells; each particle is registered in every cell its
 * ball, inflated by half the gap, overlaps), so each trial costs O(1).
 * Units: m. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "geometry_impl.h"

typedef struct {
  double lo[3], h;
  size_t n[3];
  uint32_t *head; /* per cell: 1 + first entry, 0 = empty */
  uint32_t *next; /* per entry: 1 + next entry */
  uint32_t *pid;  /* per entry: particle */
  size_t entries, cap;
} hash_grid;

static void grid_free(hash_grid *g) {
  free(g->head);
  free(g->next);
  free(g->pid);
}

static int grid_init(hash_grid *g, const double lo[3], const double hi[3],
                     double h) {
  /* keep the cell count bounded (<= 2^25) */
  for (;;) {
    size_t total = 1;
    for (int k = 0; k < 3; k++) {
      g->n[k] = (size_t)ceil((hi[k] - lo[k]) / h);
      if (g->n[k] < 1) {
        g->n[k] = 1;
      }
      total *= g->n[k];
    }
    if (total <= ((size_t)1 << 25)) {
      g->h = h;
      g->lo[0] = lo[0];
      g->lo[1] = lo[1];
      g->lo[2] = lo[2];
      g->head = calloc(total, sizeof *g->head);
      g->cap = 1024;
      g->entries = 0;
      g->next = malloc(g->cap * sizeof *g->next);
      g->pid = malloc(g->cap * sizeof *g->pid);
      if (!g->head || !g->next || !g->pid) {
        grid_free(g);
        return LDPMP_ERROR(LDPMP_ENOMEM, "placement: out of memory for grid");
      }
      return LDPMP_SUCCESS;
    }
    h *= 1.25;
  }
}

static void cell_range(const hash_grid *g, const double x[3], double r,
                       size_t c0[3], size_t c1[3]) {
  for (int k = 0; k < 3; k++) {
    double a = floor((x[k] - r - g->lo[k]) / g->h);
    double b = floor((x[k] + r - g->lo[k]) / g->h);
    if (a < 0) {
      a = 0;
    }
    if (b > (double)(g->n[k] - 1)) {
      b = (double)(g->n[k] - 1);
    }
    c0[k] = (size_t)a;
    c1[k] = (size_t)(b < a ? a : b);
  }
}

static int grid_insert(hash_grid *g, const double x[3], double reach,
                       uint32_t id) {
  size_t c0[3], c1[3];
  cell_range(g, x, reach, c0, c1);
  for (size_t k = c0[2]; k <= c1[2]; k++) {
    for (size_t j = c0[1]; j <= c1[1]; j++) {
      for (size_t i = c0[0]; i <= c1[0]; i++) {
        size_t c = (k * g->n[1] + j) * g->n[0] + i;
        if (g->entries == g->cap) {
          size_t nc = 2 * g->cap;
          uint32_t *nn = realloc(g->next, nc * sizeof *nn);
          if (!nn) {
            return LDPMP_ERROR(LDPMP_ENOMEM, "placement: out of memory");
          }
          g->next = nn;
          uint32_t *np = realloc(g->pid, nc * sizeof *np);
          if (!np) {
            return LDPMP_ERROR(LDPMP_ENOMEM, "placement: out of memory");
          }
          g->pid = np;
          g->cap = nc;
        }
        g->next[g->entries] = g->head[c];
        g->pid[g->entries] = id;
        g->head[c] = (uint32_t)(g->entries + 1);
        g->entries++;
      }
    }
  }
  return LDPMP_SUCCESS;
}

/* nonzero if a ball (x, r) keeps the gap to all placed particles */
static int grid_free_at(const hash_grid *g, const double x[3], double r,
                        double gap, const double *centres,
                        const double *radii) {
  size_t c0[3], c1[3];
  cell_range(g, x, r + 0.5 * gap, c0, c1);
  for (size_t k = c0[2]; k <= c1[2]; k++) {
    for (size_t j = c0[1]; j <= c1[1]; j++) {
      for (size_t i = c0[0]; i <= c1[0]; i++) {
        size_t c = (k * g->n[1] + j) * g->n[0] + i;
        for (uint32_t e = g->head[c]; e; e = g->next[e - 1]) {
          uint32_t p = g->pid[e - 1];
          const double *y = centres + 3 * (size_t)p;
          double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
          double s = r + radii[p] + gap;
          if (dx * dx + dy * dy + dz * dz < s * s) {
            return 0;
          }
        }
      }
    }
  }
  return 1;
}

int ldpmp_geometry_place(const ldpmp_specimen *spec,
                         const ldpmp_particles_options *opt,
                         const double *diameters, size_t count, ldpmp_rng *rng,
                         double **centres_out, size_t *placed,
                         ldpmp_geometry_stats *stats) {
  *centres_out = NULL;
  *placed = 0;
  if (count >= UINT32_MAX / 2) {
    return LDPMP_ERROR(LDPMP_EINVAL, "placement: too many particles (%zu)",
                       count);
  }
  const double gap = ldpmp_geometry_gap(opt);
  const double clear = ldpmp_geometry_clearance(opt);
  double lo[3], hi[3];
  ldpmp_specimen_bbox(spec, lo, hi);
  double *centres = malloc((count ? 3 * count : 3) * sizeof *centres);
  double *radii = malloc((count ? count : 1) * sizeof *radii);
  hash_grid g = {0};
  if (!centres || !radii) {
    free(centres);
    free(radii);
    return LDPMP_ERROR(LDPMP_ENOMEM, "placement: out of memory");
  }
  /* cells about the smallest particle size: a small particle registers in
   * at most 8 cells, a large one in ~(d_max/d_min + 1)^3 */
  int rc = grid_init(&g, lo, hi, opt->d_min + gap);
  if (rc != LDPMP_SUCCESS) {
    free(centres);
    free(radii);
    return rc;
  }
  const double Vspec = ldpmp_specimen_volume(spec);
  double vol = 0.0;
  long attempts = 0;
  size_t n = 0;
  ldpmp_progress *prog = NULL;
  if (count >= 20000 &&
      ldpmp_progress_create("particle placement", (double)count, &prog) !=
          LDPMP_SUCCESS) {
    prog = NULL; /* progress is optional */
  }
  for (size_t p = 0; p < count; p++) {
    if (prog && (p & 1023) == 0) {
      ldpmp_progress_update(prog, (double)p, NULL);
    }
    double r = 0.5 * diameters[p];
    double m = r + clear; /* centre must be this far from the surface */
    double x[3];
    int ok = 0;
    for (long t = 0; t < opt->max_attempts; t++) {
      attempts++;
      for (int k = 0; k < 3; k++) {
        x[k] = ldpmp_rng_range(rng, lo[k] + m, hi[k] - m);
      }
      if (spec->shape != LDPMP_SPECIMEN_BOX &&
          ldpmp_specimen_surface_distance(spec, x) < m) {
        continue;
      }
      if (grid_free_at(&g, x, r, gap, centres, radii)) {
        ok = 1;
        break;
      }
    }
    if (!ok) {
      ldpmp_progress_destroy(&prog);
      double achieved = vol / Vspec;
      if (!opt->allow_shortfall) {
        free(centres);
        free(radii);
        grid_free(&g);
        if (stats) {
          stats->particle_count = n;
          stats->achieved_fraction = achieved;
          stats->placement_attempts = attempts;
        }
        return LDPMP_ERROR(
            LDPMP_EFAILED,
            "particle placement: particle %zu of %zu (d = %g m) found no room "
            "after %ld attempts; achieved volume fraction %.4f of target "
            "%.4f. Lower particles.volume_fraction, raise "
            "particles.max_attempts, or set particles.allow_shortfall = true",
            p + 1, count, 2.0 * r, opt->max_attempts, achieved,
            opt->volume_fraction);
      }
      ldpmp_log_warn("particle placement: particle %zu of %zu (d = %g m) "
                     "found no room after %ld attempts; continuing with %zu "
                     "particles, volume fraction %.4f of target %.4f "
                     "(allow_shortfall)",
                     p + 1, count, 2.0 * r, opt->max_attempts, n,
                     vol / Vspec, opt->volume_fraction);
      break;
    }
    centres[3 * n] = x[0];
    centres[3 * n + 1] = x[1];
    centres[3 * n + 2] = x[2];
    radii[n] = r;
    rc = grid_insert(&g, x, r + 0.5 * gap, (uint32_t)n);
    if (rc != LDPMP_SUCCESS) {
      ldpmp_progress_destroy(&prog);
      free(centres);
      free(radii);
      grid_free(&g);
      return rc;
    }
    vol += LDPMP_GEOM_PI / 6.0 * diameters[p] * diameters[p] * diameters[p];
    n++;
  }
  if (prog) {
    ldpmp_progress_update(prog, (double)count, NULL);
    ldpmp_progress_destroy(&prog);
  }
  grid_free(&g);
  free(radii);
  if (stats) {
    stats->particle_count = n;
    stats->achieved_fraction = vol / Vspec;
    stats->placement_attempts = attempts;
  }
  *centres_out = centres;
  *placed = n;
  return LDPMP_SUCCESS;
}
