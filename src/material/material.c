/* Facet material parameters: defaults, derivation, validation, and the
 * boundary functions of the paper (Eqs. 27, 30, 34, 36, 37). SI units. */
#include <math.h>
#include <string.h>

#include "ldpmp/material.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void ldpmp_material_defaults(ldpmp_material *m) {
  memset(m, 0, sizeof(*m));
  m->split = LDPMP_SPLIT_VD;
  m->E = 3.0e9;
  m->nu = 0.35;
  m->alpha_classical = 0.25;
  m->chain_count = 0;
  m->E_long = -1.0;
  m->sigma_D0 = INFINITY;
  m->temperature = 296.0;
  m->activation_volume = 0.0;
  m->fracture = 0;
  m->f_t = 60e6;
  m->f_s = 90e6;
  m->G_ft = 200.0;
  m->G_fs = 1000.0;
  m->mu0 = 0.2;
  m->n_t = 0.2;
  m->friction = LDPMP_FRICTION_EXPONENTIAL;
  m->compaction = 0;
  m->f_Nc0 = 150e6;
  m->H_c0 = 0.1 * 3.0e9;
  m->eps_Ncf = 0.2;
}

#define BAD(key, ...)                                   \
  do {                                                  \
    if (bad_key != NULL) {                              \
      *bad_key = (key);                                 \
    }                                                   \
    return LDPMP_ERROR(LDPMP_EINPUT, __VA_ARGS__);      \
  } while (0)

static int positive_finite(double x) { return isfinite(x) && x > 0.0; }

/* Key paths for the chain entries (relative to the material group). */
static const char *const chain_theta_keys[LDPMP_CHAIN_MAX] = {
    "leonov.chain.[0].theta",  "leonov.chain.[1].theta",
    "leonov.chain.[2].theta",  "leonov.chain.[3].theta",
    "leonov.chain.[4].theta",  "leonov.chain.[5].theta",
    "leonov.chain.[6].theta",  "leonov.chain.[7].theta",
    "leonov.chain.[8].theta",  "leonov.chain.[9].theta",
    "leonov.chain.[10].theta", "leonov.chain.[11].theta",
    "leonov.chain.[12].theta", "leonov.chain.[13].theta",
    "leonov.chain.[14].theta", "leonov.chain.[15].theta"};
static const char *const chain_E_keys[LDPMP_CHAIN_MAX] = {
    "leonov.chain.[0].E",  "leonov.chain.[1].E",  "leonov.chain.[2].E",
    "leonov.chain.[3].E",  "leonov.chain.[4].E",  "leonov.chain.[5].E",
    "leonov.chain.[6].E",  "leonov.chain.[7].E",  "leonov.chain.[8].E",
    "leonov.chain.[9].E",  "leonov.chain.[10].E", "leonov.chain.[11].E",
    "leonov.chain.[12].E", "leonov.chain.[13].E", "leonov.chain.[14].E",
    "leonov.chain.[15].E"};

int ldpmp_material_finalize(ldpmp_material *m, const char **bad_key) {
  size_t i;
  double sum = 0.0;
  if (bad_key != NULL) {
    *bad_key = NULL;
  }
  m->finalized = 0;
  if (!positive_finite(m->E)) {
    BAD("E", "Young's modulus E must be positive and finite (got %g Pa)", m->E);
  }
  if (m->split == LDPMP_SPLIT_VD) {
    if (!(m->nu > -1.0 && m->nu < 0.5)) {
      BAD("nu", "Poisson ratio nu must lie in (-1, 0.5) (got %g)", m->nu);
    }
    m->E_V = m->E / (1.0 - 2.0 * m->nu); /* Eq. 9 */
    m->E_D = m->E / (1.0 + m->nu);       /* E_D^0 */
    m->alpha = m->E_D / m->E_V;          /* Eq. 24 */
  } else if (m->split == LDPMP_SPLIT_CLASSICAL) {
    if (!(m->alpha_classical > 0.0 && m->alpha_classical <= 1.0)) {
      BAD("alpha", "classical split: alpha must lie in (0, 1] (got %g)",
          m->alpha_classical);
    }
    m->E_V = m->E;
    m->E_D = m->alpha_classical * m->E;
    m->alpha = m->alpha_classical;
    /* the equivalent isotropic constants under affine strain */
    m->nu = (1.0 - m->alpha) / (4.0 + m->alpha);
  } else {
    BAD("split", "unknown split %d", (int)m->split);
  }

  if (m->chain_count > LDPMP_CHAIN_MAX) {
    BAD("leonov.chain", "at most %d Maxwell units (got %zu)", LDPMP_CHAIN_MAX,
        m->chain_count);
  }
  for (i = 0; i < m->chain_count; i++) {
    if (!positive_finite(m->chain[i].E_mu)) {
      BAD(chain_E_keys[i], "unit modulus must be positive and finite (got %g Pa)",
          m->chain[i].E_mu);
    }
    if (!positive_finite(m->chain[i].theta_mu)) {
      BAD(chain_theta_keys[i],
          "relaxation time must be positive and finite (got %g s); use "
          "leonov.E_long for a unit of infinite relaxation time",
          m->chain[i].theta_mu);
    }
    sum += m->chain[i].E_mu;
  }
  if (m->E_long < 0.0) {
    m->E_long_eff = m->E_D - sum;
    if (m->E_long_eff < -1e-9 * m->E_D) {
      BAD("leonov.chain",
          "unit moduli sum to %.6g Pa, more than E_D = E/(1+nu) = %.6g Pa",
          sum, m->E_D);
    }
    if (m->E_long_eff < 0.0) {
      m->E_long_eff = 0.0;
    }
  } else {
    if (!isfinite(m->E_long)) {
      BAD("leonov.E_long", "long-term modulus must be finite");
    }
    if (fabs(sum + m->E_long - m->E_D) > 1e-6 * m->E_D) {
      BAD("leonov.E_long",
          "unit moduli plus E_long sum to %.9g Pa but must equal E_D = "
          "%s = %.9g Pa (omit E_long to take the remainder)",
          sum + m->E_long,
          m->split == LDPMP_SPLIT_VD ? "E/(1+nu)" : "alpha E0", m->E_D);
    }
    m->E_long_eff = m->E_long;
  }

  if (m->activation_volume > 0.0) {
    if (isfinite(m->sigma_D0)) {
      BAD("leonov.sigma_D0",
          "give either sigma_D0 or activation_volume (with temperature), not "
          "both");
    }
    if (!positive_finite(m->temperature)) {
      BAD("leonov.temperature", "temperature must be positive (got %g K)",
          m->temperature);
    }
    if (!isfinite(m->activation_volume)) {
      BAD("leonov.activation_volume", "activation volume must be finite");
    }
    /* tau_0 = k T / V, used as the facet's sigma_D0 (formulation.md) */
    m->sigma_D0 = LDPMP_BOLTZMANN * m->temperature / m->activation_volume;
  } else if (m->activation_volume < 0.0 || isnan(m->activation_volume)) {
    BAD("leonov.activation_volume", "activation volume must be positive");
  }
  if (!(m->sigma_D0 > 0.0)) {
    BAD("leonov.sigma_D0", "characteristic stress must be positive (got %g Pa)",
        m->sigma_D0);
  }

  if (m->fracture) {
    if (!positive_finite(m->f_t)) {
      BAD("fracture.f_t", "tensile strength must be positive (got %g Pa)", m->f_t);
    }
    if (!positive_finite(m->f_s)) {
      BAD("fracture.f_s", "shear strength must be positive (got %g Pa)", m->f_s);
    }
    if (!positive_finite(m->G_ft)) {
      BAD("fracture.G_ft", "tensile fracture energy must be positive (got %g J/m^2)",
          m->G_ft);
    }
    if (!positive_finite(m->G_fs)) {
      BAD("fracture.G_fs", "shear fracture energy must be positive (got %g J/m^2)",
          m->G_fs);
    }
    if (!(isfinite(m->mu0) && m->mu0 >= 0.0)) {
      BAD("fracture.mu0", "friction coefficient must be >= 0 (got %g)", m->mu0);
    }
    if (!(isfinite(m->n_t) && m->n_t >= 0.0)) {
      BAD("fracture.n_t", "exponent n_t must be >= 0 (got %g)", m->n_t);
    }
    if (m->f_s < 2.0 * m->mu0 * m->f_t) {
      BAD("fracture.f_s",
          "Eq. 30-32 need f_s >= 2 mu0 f_t = %g Pa (got f_s = %g Pa)",
          2.0 * m->mu0 * m->f_t, m->f_s);
    }
    if (m->friction != LDPMP_FRICTION_EXPONENTIAL &&
        m->friction != LDPMP_FRICTION_LINEAR) {
      BAD("fracture.friction", "unknown friction law %d", (int)m->friction);
    }
    m->w_ft = m->G_ft / m->f_t;
    m->w_fs = m->G_fs / m->f_s;
  }
  if (m->compaction || (m->fracture && m->friction == LDPMP_FRICTION_EXPONENTIAL)) {
    if (!positive_finite(m->f_Nc0)) {
      BAD("compaction.f_Nc0", "compaction stress must be positive (got %g Pa)",
          m->f_Nc0);
    }
  }
  if (m->compaction) {
    if (!positive_finite(m->H_c0)) {
      BAD("compaction.H_c0", "hardening modulus must be positive (got %g Pa)",
          m->H_c0);
    }
    m->eps_Nc0 = m->f_Nc0 / m->E_V;
    if (!(isfinite(m->eps_Ncf) && m->eps_Ncf > m->eps_Nc0)) {
      BAD("compaction.eps_Ncf",
          "lock strain must exceed eps_Nc0 = f_Nc0/E_V = %g (got %g)",
          m->eps_Nc0, m->eps_Ncf);
    }
  } else if (m->f_Nc0 > 0.0) {
    m->eps_Nc0 = m->f_Nc0 / m->E_V;
  }
  m->finalized = 1;
  return LDPMP_SUCCESS;
}

/* Eq. 30 in rationalised form. With N0 = sqrt(alpha) f_t xi2 c + xi3 s,
 * D = (xi2 s + sqrt(alpha) f_t c)^2 and R = 2 xi1^2 [D + alpha f_t^2 c^2 -
 * xi3 s^2], the identity xi2^2 - xi3 = 2 xi1^2 gives R - N0^2 = D (xi2^2 -
 * 2 xi3), so (N0 + sqrt R)/D = (xi2^2 - 2 xi3)/(sqrt R - N0): no division
 * by D, hence no removable singularity at Eq. 31. */
double ldpmp_material_strength_t0(const ldpmp_material *m, double omega) {
  const double ft = m->f_t, fs = m->f_s, mu = m->mu0;
  const double sa = sqrt(m->alpha);
  const double xi1 = mu * ft - fs;
  const double xi2 = 2.0 * mu * ft - fs;
  const double xi3 = 2.0 * mu * mu * ft * ft - fs * fs;
  const double c = cos(omega), s = sin(omega);
  const double u = sa * ft * c;
  const double D = (xi2 * s + u) * (xi2 * s + u);
  const double N0 = sa * ft * xi2 * c + xi3 * s;
  double R = 2.0 * xi1 * xi1 * (D + u * u - xi3 * s * s);
  if (R < 0.0) {
    R = 0.0;
  }
  return ft * (xi2 * xi2 - 2.0 * xi3) / (sqrt(R) - N0);
}

double ldpmp_material_wf(const ldpmp_material *m, double omega) {
  double r;
  if (omega < 0.0) {
    omega = 0.0;
  }
  if (omega > 0.5 * M_PI) {
    omega = 0.5 * M_PI;
  }
  r = (0.5 * M_PI - omega) / (0.5 * M_PI + omega);
  if (m->n_t == 0.0) {
    return m->w_fs; /* r^0 = 1 (also at omega = pi/2 by continuity of n_t->0) */
  }
  return m->w_ft + (m->w_fs - m->w_ft) * pow(r, m->n_t); /* Eq. 27 */
}

double ldpmp_material_friction_s0(const ldpmp_material *m, double sigma_N) {
  if (m->friction == LDPMP_FRICTION_LINEAR) {
    return m->f_s - sigma_N * m->mu0; /* Eq. 37 */
  }
  return m->f_s + m->mu0 * m->f_Nc0 * (-expm1(sigma_N / m->f_Nc0)); /* Eq. 36 */
}

double ldpmp_material_compaction_boundary(const ldpmp_material *m,
                                          double eps_Neq, double *slope) {
  const double span = m->eps_Ncf - m->eps_Nc0;
  const double den = m->eps_Ncf + eps_Neq;
  if (den <= 0.0) {
    if (slope != NULL) {
      *slope = INFINITY;
    }
    return -INFINITY;
  }
  if (slope != NULL) {
    *slope = m->H_c0 * span / den;
  }
  return -m->f_Nc0 + m->H_c0 * span * log(den / span); /* Eq. 34 */
}

double ldpmp_material_snapback_length(const ldpmp_material *m) {
  double a, b;
  if (!m->fracture) {
    return INFINITY;
  }
  a = m->G_ft / (m->f_t * m->f_t);
  b = m->G_fs / (m->f_s * m->f_s);
  return m->E_D * (a < b ? a : b);
}
