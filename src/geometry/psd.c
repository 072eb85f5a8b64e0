/* ldpmp geometry: filler size distribution (Fuller curve, sieve table),
 * truncated to [d_min, d_max], and sampling by the inverse CDF of the number
 * distribution. Units: diameters in m, volumes in m^3. */
#include <math.h>
#include <stdlib.h>

#include "geometry_impl.h"

/* Piecewise description of the truncated distribution: breakpoints D[0] =
 * d_min < ... < D[n] = d_max with the volume CDF Fv and number CDF Fn at
 * them. Within a sieve interval the volume density is constant (linear
 * interpolation of the passing fraction), so the number density is
 * proportional to d^-3 there. */
typedef struct {
  size_t n; /* intervals */
  double D[LDPMP_SIEVE_MAX + 2];
  double Fv[LDPMP_SIEVE_MAX + 2];
  double Fn[LDPMP_SIEVE_MAX + 2];
} psd_table;

static double sieve_interp(const ldpmp_particles_options *o, double d) {
  size_t n = o->sieve_count;
  if (d <= o->sieve_diameter[0]) {
    return o->sieve_passing[0];
  }
  if (d >= o->sieve_diameter[n - 1]) {
    return o->sieve_passing[n - 1];
  }
  for (size_t k = 0; k + 1 < n; k++) {
    double a = o->sieve_diameter[k], b = o->sieve_diameter[k + 1];
    if (d <= b) {
      double t = (b > a) ? (d - a) / (b - a) : 1.0;
      return o->sieve_passing[k] +
             t * (o->sieve_passing[k + 1] - o->sieve_passing[k]);
    }
  }
  return o->sieve_passing[n - 1];
}

static void sieve_table(const ldpmp_particles_options *o, psd_table *t) {
  size_t n = 0;
  t->D[0] = o->d_min;
  for (size_t k = 0; k < o->sieve_count; k++) {
    double d = o->sieve_diameter[k];
    if (d > t->D[n] && d < o->d_max) {
      t->D[++n] = d;
    }
  }
  t->D[++n] = o->d_max;
  t->n = n;
  double f0 = sieve_interp(o, o->d_min), f1 = sieve_interp(o, o->d_max);
  double span = f1 - f0;
  double wsum = 0.0;
  t->Fn[0] = 0.0;
  for (size_t k = 0; k <= n; k++) {
    t->Fv[k] = span > 0 ? (sieve_interp(o, t->D[k]) - f0) / span : 0.0;
  }
  for (size_t k = 0; k < n; k++) {
    double a = t->D[k], b = t->D[k + 1];
    double c = (t->Fv[k + 1] - t->Fv[k]) / (b - a); /* volume density */
    /* number density c d^-3 / (pi/6); integral over [a,b] of d^-3 */
    wsum += c * 0.5 * (1.0 / (a * a) - 1.0 / (b * b));
    t->Fn[k + 1] = wsum;
  }
  for (size_t k = 1; k <= n; k++) {
    t->Fn[k] = wsum > 0 ? t->Fn[k] / wsum : 0.0;
  }
  t->Fn[n] = 1.0;
}

double ldpmp_psd_passing(const ldpmp_particles_options *o, double d) {
  if (d <= o->d_min) {
    return 0.0;
  }
  if (d >= o->d_max) {
    return 1.0;
  }
  if (o->psd == LDPMP_PSD_SIEVE) {
    double f0 = sieve_interp(o, o->d_min), f1 = sieve_interp(o, o->d_max);
    return (sieve_interp(o, d) - f0) / (f1 - f0);
  }
  double q = o->fuller_exponent;
  return (pow(d, q) - pow(o->d_min, q)) /
         (pow(o->d_max, q) - pow(o->d_min, q));
}

double ldpmp_psd_simulated_share(const ldpmp_particles_options *o) {
  if (o->psd == LDPMP_PSD_SIEVE) {
    return sieve_interp(o, o->d_max) - sieve_interp(o, o->d_min);
  }
  return 1.0 - pow(o->d_min / o->d_max, o->fuller_exponent);
}

double ldpmp_geometry_target_fraction(const ldpmp_particles_options *o) {
  if (o->filler_fraction > 0) {
    return o->filler_fraction * ldpmp_psd_simulated_share(o);
  }
  return o->volume_fraction;
}

double ldpmp_psd_number_cdf(const ldpmp_particles_options *o, double d) {
  if (d <= o->d_min) {
    return 0.0;
  }
  if (d >= o->d_max) {
    return 1.0;
  }
  if (o->psd == LDPMP_PSD_SIEVE) {
    psd_table t;
    sieve_table(o, &t);
    for (size_t k = 0; k < t.n; k++) {
      double a = t.D[k], b = t.D[k + 1];
      if (d <= b) {
        double part = (1.0 / (a * a) - 1.0 / (d * d));
        double full = (1.0 / (a * a) - 1.0 / (b * b));
        return t.Fn[k] + (t.Fn[k + 1] - t.Fn[k]) * part / full;
      }
    }
    return 1.0;
  }
  double q = 3.0 - o->fuller_exponent;
  double a = pow(o->d_min, -q), b = pow(o->d_max, -q);
  return (a - pow(d, -q)) / (a - b);
}

static int cmp_desc(const void *pa, const void *pb) {
  double a = *(const double *)pa, b = *(const double *)pb;
  return (a < b) - (a > b);
}

int ldpmp_psd_sample(const ldpmp_particles_options *o, double target_volume,
                     ldpmp_rng *rng, double **out, size_t *count) {
  *out = NULL;
  *count = 0;
  if (!(target_volume > 0) || !(o->d_min > 0) || !(o->d_max > o->d_min)) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "psd_sample: need target volume > 0 and 0 < d_min < "
                       "d_max (got %g, %g, %g)",
                       target_volume, o->d_min, o->d_max);
  }
  psd_table t;
  double qf = 3.0 - o->fuller_exponent, a = 0, b = 0;
  if (o->psd == LDPMP_PSD_SIEVE) {
    sieve_table(o, &t);
  } else {
    a = pow(o->d_min, -qf);
    b = pow(o->d_max, -qf);
  }
  size_t cap = 1024, n = 0;
  double *d = malloc(cap * sizeof *d);
  if (!d) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "psd_sample: out of memory");
  }
  double vol = 0.0;
  const double c6 = LDPMP_GEOM_PI / 6.0;
  for (;;) {
    double u = ldpmp_rng_uniform(rng), di;
    if (o->psd == LDPMP_PSD_SIEVE) {
      size_t k = 0;
      while (k + 1 < t.n && u > t.Fn[k + 1]) {
        k++;
      }
      double lo = t.D[k], hi = t.D[k + 1];
      double span = t.Fn[k + 1] - t.Fn[k];
      double s = span > 0 ? (u - t.Fn[k]) / span : 0.0;
      double ia = 1.0 / (lo * lo), ib = 1.0 / (hi * hi);
      di = 1.0 / sqrt(ia - s * (ia - ib));
    } else {
      di = pow(a - u * (a - b), -1.0 / qf);
    }
    if (di < o->d_min) {
      di = o->d_min;
    }
    if (di > o->d_max) {
      di = o->d_max;
    }
    double v = c6 * di * di * di;
    if (vol + v >= target_volume) {
      /* keep the last one only if it brings the total closer */
      if (vol + v - target_volume < target_volume - vol || n == 0) {
        if (n == cap) {
          double *nd = realloc(d, 2 * cap * sizeof *d);
          if (!nd) {
            free(d);
            return LDPMP_ERROR(LDPMP_ENOMEM, "psd_sample: out of memory");
          }
          d = nd;
          cap *= 2;
        }
        d[n++] = di;
      }
      break;
    }
    if (n == cap) {
      double *nd = realloc(d, 2 * cap * sizeof *d);
      if (!nd) {
        free(d);
        return LDPMP_ERROR(LDPMP_ENOMEM, "psd_sample: out of memory");
      }
      d = nd;
      cap *= 2;
    }
    d[n++] = di;
    vol += v;
  }
  qsort(d, n, sizeof *d, cmp_desc);
  *out = d;
  *count = n;
  return LDPMP_SUCCESS;
}
