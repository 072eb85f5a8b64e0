/* The LDPM-P facet law: model functions shared by both integrators, the
 * explicit exponential scheme of Eqs. 13-17, and the return to the
 * boundaries (Eqs. 25-37). SI units. See docs/formulation.md "Facet law". */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "material/facet_impl.h"

/* inline max/min (fmax/fmin are library calls at -O2; no NaN can reach
 * these: inputs are checked finite) */
static inline double dmax(double a, double b) { return a > b ? a : b; }
static inline double dmin(double a, double b) { return a < b ? a : b; }

#define M_PI_VALUE 3.14159265358979323846

void ldpmp_integrator_options_defaults(ldpmp_integrator_options *o) {
  o->rtol = 1e-6;
  o->atol = 1e-3;
  o->max_steps = 5000;
  o->overstress_time = 0.0;
}

void ldpmp_facet_state_init(const ldpmp_material *m, ldpmp_facet_state *s) {
  (void)m;
  memset(s, 0, sizeof(*s));
}

double ldpmp_facet_inv_shift(double s, double sigma_D0, double *dg_over_s) {
  double x;
  if (!isfinite(sigma_D0)) {
    if (dg_over_s != NULL) {
      *dg_over_s = 0.0;
    }
    return 1.0;
  }
  x = s / sigma_D0;
  if (x > 700.0) {
    if (dg_over_s != NULL) {
      *dg_over_s = NAN;
    }
    return NAN;
  }
  if (x < 1e-3) {
    double x2 = x * x;
    if (dg_over_s != NULL) {
      *dg_over_s = (1.0 / 3.0 + x2 / 30.0) / (sigma_D0 * sigma_D0);
    }
    return 1.0 + x2 / 6.0 + x2 * x2 / 120.0;
  }
  if (dg_over_s != NULL) {
    *dg_over_s = (x * cosh(x) - sinh(x)) / (x * x * x * sigma_D0 * sigma_D0);
  }
  return sinh(x) / x;
}

void ldpmp_facet_dev_strain(const ldpmp_material *m, const double eps[4],
                            double eps_D[3]) {
  eps_D[0] = (m->split == LDPMP_SPLIT_VD) ? eps[1] - eps[0] : 0.0; /* Eq. 5 */
  eps_D[1] = eps[2];
  eps_D[2] = eps[3];
}

static void dev_stress(const ldpmp_material *m, const double *y,
                       const double eps_D[3], double sD[3]) {
  size_t mu;
  int i;
  for (i = 0; i < 3; i++) {
    sD[i] = m->E_long_eff * eps_D[i];
  }
  for (mu = 0; mu < m->chain_count; mu++) {
    for (i = 0; i < 3; i++) {
      sD[i] += y[3 * mu + i];
    }
  }
}

static double norm3(const double v[3]) {
  return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

int ldpmp_facet_chain_rhs(const ldpmp_material *m, double tau, const double *y,
                          const double eps_D0[3], const double rate[3],
                          double *ydot) {
  double eD[3], sD[3], g;
  size_t mu;
  int i;
  for (i = 0; i < 3; i++) {
    eD[i] = eps_D0[i] + rate[i] * tau;
  }
  dev_stress(m, y, eD, sD);
  g = ldpmp_facet_inv_shift(norm3(sD), m->sigma_D0, NULL);
  if (!isfinite(g)) {
    return 1;
  }
  for (mu = 0; mu < m->chain_count; mu++) {
    const double E = m->chain[mu].E_mu, th = m->chain[mu].theta_mu;
    for (i = 0; i < 3; i++) {
      /* Eq. 10-11: d sigma_mu/dt = E_mu (d eps_D/dt - sigma_mu/(eta_mu a)) */
      ydot[3 * mu + i] = E * rate[i] - y[3 * mu + i] * g / th;
    }
  }
  return 0;
}

int ldpmp_facet_chain_jac(const ldpmp_material *m, double tau, const double *y,
                          const double eps_D0[3], const double rate[3],
                          double *jac) {
  double eD[3], sD[3], g, dgs;
  const size_t n = 3 * m->chain_count;
  size_t mu, nu;
  int i, j;
  for (i = 0; i < 3; i++) {
    eD[i] = eps_D0[i] + rate[i] * tau;
  }
  dev_stress(m, y, eD, sD);
  g = ldpmp_facet_inv_shift(norm3(sD), m->sigma_D0, &dgs);
  if (!isfinite(g) || !isfinite(dgs)) {
    return 1;
  }
  for (mu = 0; mu < m->chain_count; mu++) {
    const double th = m->chain[mu].theta_mu;
    for (i = 0; i < 3; i++) {
      const size_t row = 3 * mu + (size_t)i;
      for (nu = 0; nu < m->chain_count; nu++) {
        for (j = 0; j < 3; j++) {
          const size_t col = 3 * nu + (size_t)j;
          double v = -(y[row] / th) * dgs * sD[j];
          if (row == col) {
            v -= g / th;
          }
          jac[row * n + col] = v;
        }
      }
    }
  }
  return 0;
}

/* lambda = (1 - exp(-x))/x with its limit 1 at x = 0 */
static double lambda_of(double x) {
  if (x < 1e-12) {
    return 1.0 - 0.5 * x;
  }
  if (!isfinite(x)) {
    return 0.0;
  }
  return -expm1(-x) / x;
}

double ldpmp_facet_instantaneous_modulus(const ldpmp_material *m, double dt,
                                         double a) {
  double E = m->E_long_eff;
  size_t mu;
  for (mu = 0; mu < m->chain_count; mu++) {
    /* Eq. 15 */
    E += m->chain[mu].E_mu * lambda_of(dt / (m->chain[mu].theta_mu * a));
  }
  return E;
}

/* 1/a_sigma = sinh(x)/x at x = |sigma_D|/sigma_D0 >= 0 (Eq. 12 inverted),
 * as ldpmp_facet_inv_shift but inline and with sinh written through one
 * expm1 (the fdlibm/glibc formula for x < 22, 0.5 exp(x) above): the hot
 * path pays one exponential for the shift factor, not a libm sinh call with
 * its error-handling wrapper. NaN beyond x = 700 (overflow). */
static inline double inv_shift_of_x(double x) {
  if (x < 1e-3) {
    const double x2 = x * x;
    return 1.0 + x2 / 6.0 + x2 * x2 / 120.0;
  }
  if (x < 22.0) {
    /* sinh x = (t + t/(t+1))/2 = (2t - t^2/(t+1))/2 = t (t+2) / (2 (t+1))
     * with t = expm1(x) > 0: no cancellation, one division */
    const double t = expm1(x);
    return 0.5 * t * (t + 2.0) / ((t + 1.0) * x);
  }
  if (x > 700.0) {
    return NAN;
  }
  return 0.5 * exp(x) / x;
}

/* Exponential algorithm, Eqs. 14-16, unit by unit, shift factor frozen at
 * t_n: one expm1 per unit, reused for exp(-x) (Eq. 16) and lambda (Eq. 15).
 * Part 1, the transcendentals: the shift factor g = 1/a_sigma(t_n) and, per
 * unit, x_mu = dt g / theta_mu and em_mu = expm1(-x_mu). Called first in the
 * update, in a loop of its own, so that almost nothing is live across the
 * calls (every floating-point register is caller-saved: no spills). */
static inline int explicit_exps(const ldpmp_facet_integrator *w, double dt,
                                const ldpmp_facet_state *old, double *dtg_out,
                                double x[], double em[]) {
  const ldpmp_material *m = w->m;
  const size_t M = m->chain_count;
  double g = 1.0, dtg;
  size_t mu;
  if (w->eyring) {
    /* sigma_D(t_n) of the state (kept in the state to avoid a unit loop) */
    const double *so = old->sig_D_eff;
    g = inv_shift_of_x(sqrt(so[0] * so[0] + so[1] * so[1] + so[2] * so[2]) *
                       w->inv_sigma_D0);
    if (!isfinite(g)) {
      return LDPMP_ERROR(LDPMP_ENUMERIC,
                         "facet: shift factor a_sigma underflows at |sigma_D| = "
                         "%g Pa (sigma_D0 = %g Pa)",
                         norm3(old->sig_D_eff), m->sigma_D0);
    }
  }
  /* x_mu = dt / (theta_mu a_sigma(t_n)), a = 1/g frozen at t_n; x is never
   * NaN (dt, g finite) and expm1(-inf) = -1 */
  dtg = dt * g;
  for (mu = 0; mu < M; mu++) {
    x[mu] = dtg * w->inv_theta[mu];
    em[mu] = expm1(-x[mu]); /* exp(-x) - 1 */
  }
  *dtg_out = dtg;
  return LDPMP_SUCCESS;
}

/* Part 2, the units (no calls): writes s->sig_mu[0..M-1], s->sig_D_eff,
 * *Ehat (Eq. 15) and psiD, the stored deviatoric energy of the new unit
 * stresses and the long-term unit (accumulated here, in the order
 * ldpmp_facet_finish would use, so the units are visited once). */
/* GCC's basic-block (SLP) vectorizer packs 2 of the 3 components and
 * shuffles: measured 12% slower per update at 16 units (and 10% more
 * instructions) than the scalar loop. GCC cannot inline a function with its
 * own optimize attribute: one call per update. */
#if defined(__GNUC__) && !defined(__clang__)
#define LDPMP_NO_SLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define LDPMP_NO_SLP
#endif
LDPMP_NO_SLP static void explicit_units(const ldpmp_facet_integrator *w,
                                  const double eD_old[3], const double eD_new[3],
                                  double dtg, const double x[], const double em[],
                                  const ldpmp_facet_state *old,
                                  ldpmp_facet_state *s, double *Ehat,
                                  double psiD[3]) {
  const ldpmp_material *m = w->m;
  const size_t M = m->chain_count;
  const double El = m->E_long_eff;
  double dE[3], Eh, s0, s1, s2, p0, p1, p2;
  size_t mu;
  /* sums in scalars (registers), not through the output arrays */
  dE[0] = eD_new[0] - eD_old[0];
  dE[1] = eD_new[1] - eD_old[1];
  dE[2] = eD_new[2] - eD_old[2];
  s0 = El * eD_new[0];
  s1 = El * eD_new[1];
  s2 = El * eD_new[2];
  p0 = 0.5 * El * eD_new[0] * eD_new[0];
  p1 = 0.5 * El * eD_new[1] * eD_new[1];
  p2 = 0.5 * El * eD_new[2] * eD_new[2];
  Eh = El;
  /* Eq. 14 with Eqs. 15-16 unit by unit: sigma_mu(t_n+1) = exp(-x)
   * sigma_mu(t_n) + E_mu lambda_mu d eps_D, lambda_mu = -expm1(-x_mu)/x_mu.
   * Stored energy 0.5 |sigma_mu|^2 / E_mu (0.5/E_mu precomputed: the same
   * bits as (0.5 s) s / E_mu, scaling by 0.5 is exact). */
  if (dtg < 1e300 && dtg > 1e-300 && dtg * w->inv_theta_min > 1e-300) {
    /* every x_mu in (1e-300, inf): 1/x_mu = theta_mu / (dt g), one
     * division per update instead of one per unit, no branch per unit */
    const double inv_dtg = 1.0 / dtg;
    for (mu = 0; mu < M; mu++) {
      const double E = m->chain[mu].E_mu;
      const double beta = 1.0 + em[mu];
      const double Elam = -em[mu] * (m->chain[mu].theta_mu * inv_dtg) * E;
      const double h = w->half_inv_E[mu];
      const double *so = old->sig_mu[mu];
      double *sn = s->sig_mu[mu];
      const double a0 = beta * so[0] + Elam * dE[0];
      const double a1 = beta * so[1] + Elam * dE[1];
      const double a2 = beta * so[2] + Elam * dE[2];
      sn[0] = a0;
      sn[1] = a1;
      sn[2] = a2;
      s0 += a0;
      s1 += a1;
      s2 += a2;
      p0 += a0 * a0 * h;
      p1 += a1 * a1 * h;
      p2 += a2 * a2 * h;
      Eh += Elam;
    }
  } else { /* dt = 0, or extreme relaxation times: lambda per unit */
    for (mu = 0; mu < M; mu++) {
      const double E = m->chain[mu].E_mu;
      const double beta = 1.0 + em[mu];
      const double Elam = (x[mu] > 1e-300) ? -em[mu] / x[mu] * E : E;
      const double h = w->half_inv_E[mu];
      const double *so = old->sig_mu[mu];
      double *sn = s->sig_mu[mu];
      const double a0 = beta * so[0] + Elam * dE[0];
      const double a1 = beta * so[1] + Elam * dE[1];
      const double a2 = beta * so[2] + Elam * dE[2];
      sn[0] = a0;
      sn[1] = a1;
      sn[2] = a2;
      s0 += a0;
      s1 += a1;
      s2 += a2;
      p0 += a0 * a0 * h;
      p1 += a1 * a1 * h;
      p2 += a2 * a2 * h;
      Eh += Elam;
    }
  }
  s->sig_D_eff[0] = s0;
  s->sig_D_eff[1] = s1;
  s->sig_D_eff[2] = s2;
  psiD[0] = p0;
  psiD[1] = p1;
  psiD[2] = p2;
  *Ehat = Eh;
}

/* Damage on a boundary: find d in [d_old, 1] with
 *   h(d) = (1 - d) S - B exp(-w_max(d)/w_f) = 0,
 * w_max(d) = sqrt(max(wN0, d aN)^2 + max(wT0, d aT)^2). Safeguarded Newton
 * from d_old (the smallest crack growth when several roots exist). */
static double wmax_of(double d, double aN, double aT, double wN0, double wT0,
                      double *dw) {
  double wN = d * aN, wT = d * aT, dN = aN, dT = aT, w;
  if (wN < wN0) {
    wN = wN0;
    dN = 0.0;
  }
  if (wT < wT0) {
    wT = wT0;
    dT = 0.0;
  }
  w = sqrt(wN * wN + wT * wT);
  if (dw != NULL) {
    *dw = (w > 0.0) ? (wN * dN + wT * dT) / w : sqrt(dN * dN + dT * dT);
  }
  return w;
}

static int solve_damage(double S, double B, double wf, double aN, double aT,
                        double wN0, double wT0, double d_old, double *d_out) {
  double lo = d_old, hi = 1.0, d = d_old, h, dh, dw, w, ex;
  const double tol = 1e-13 * dmax(B, 1.0);
  int it;
  w = wmax_of(d, aN, aT, wN0, wT0, &dw);
  ex = (w > 0.0) ? exp(-w / wf) : 1.0; /* exp(-0) = 1 exactly */
  h = (1.0 - d) * S - B * ex;
  if (!(h > 0.0)) {
    *d_out = d_old;
    return 0;
  }
  for (it = 0; it < 200; it++) {
    double dn;
    if (it > 0) { /* the first iterate is d_old, evaluated above */
      w = wmax_of(d, aN, aT, wN0, wT0, &dw);
      ex = (w > 0.0) ? exp(-w / wf) : 1.0;
      h = (1.0 - d) * S - B * ex;
    }
    if (fabs(h) <= tol) {
      *d_out = d;
      return 1;
    }
    if (h > 0.0) {
      lo = d;
    } else {
      hi = d;
    }
    if (hi - lo <= 4.0 * DBL_EPSILON * hi) {
      break;
    }
    dh = -S + B * ex * dw / wf;
    dn = (dh < 0.0) ? d - h / dh : 0.5 * (lo + hi);
    if (!(dn > lo && dn < hi)) {
      dn = 0.5 * (lo + hi);
    }
    d = dn;
  }
  /* bracket collapsed at the resolution of d: take the side on or inside
   * the boundary (h <= 0), so the stress never exceeds it */
  *d_out = hi;
  return 1;
}

double ldpmp_facet_step_modulus(const ldpmp_material *m,
                                const ldpmp_facet_state *old) {
  double K = m->E_V;
  if (m->compaction && old->compacted && old->sigma[0] + old->sigma[1] < 0.0) {
    double sl;
    (void)ldpmp_material_compaction_boundary(m, old->epsN_eq_min, &sl);
    if (isfinite(sl) && sl > K) {
      K = sl;
    }
  }
  return K;
}

double ldpmp_facet_strength_t0_domega(const ldpmp_material *m, double omega) {
  const double ft = m->f_t, fs = m->f_s, mu = m->mu0;
  const double sa = sqrt(m->alpha);
  const double xi1 = mu * ft - fs;
  const double xi2 = 2.0 * mu * ft - fs;
  const double xi3 = 2.0 * mu * mu * ft * ft - fs * fs;
  const double c = cos(omega), s = sin(omega);
  const double u = sa * ft * c, du = -sa * ft * s;
  const double q = xi2 * s + u, dq = xi2 * c + du;
  const double D = q * q, dD = 2.0 * q * dq;
  const double N0 = sa * ft * xi2 * c + xi3 * s;
  const double dN0 = -sa * ft * xi2 * s + xi3 * c;
  const double R = 2.0 * xi1 * xi1 * (D + u * u - xi3 * s * s);
  const double dR = 2.0 * xi1 * xi1 * (dD + 2.0 * u * du - 2.0 * xi3 * s * c);
  const double sq = sqrt(R > 0.0 ? R : 0.0), den = sq - N0;
  if (!(sq > 0.0)) {
    return 0.0;
  }
  return -ft * (xi2 * xi2 - 2.0 * xi3) * (0.5 * dR / sq - dN0) / (den * den);
}

double ldpmp_facet_overstress(const ldpmp_facet_integrator *w,
                              const ldpmp_facet_step *c, double tau,
                              const double *y, double *grad) {
  const ldpmp_material *m = w->m;
  const ldpmp_facet_state *old = c->old;
  const int vd = (m->split == LDPMP_SPLIT_VD);
  const size_t M = m->chain_count, n = 3 * M;
  const double alpha = m->alpha, sa = sqrt(alpha);
  const double d = y[n];
  double e[4], e0[4], eD[3], eD0[3], sD[3], eV, eV0, eNeq, eT, sV, dsV = 0.0;
  double sN, T, S, B, wf, aN = 0.0, aT, daN = 0.0, daT, WN, WT, wv, ex;
  double gS[3], gB[3], gW[3], dWd, phi_num, dSdN = 0.0, dSdT = 0.0, dBdN = 0.0,
         dBdT = 0.0, dNd0;
  int i, onN, onT;
  size_t mu;
  for (i = 0; i < 4; i++) {
    e0[i] = c->eps_old[i];
    e[i] = c->eps_old[i] + c->rate[i] * tau;
  }
  ldpmp_facet_dev_strain(m, e, eD);
  ldpmp_facet_dev_strain(m, e0, eD0);
  for (i = 0; i < 3; i++) {
    sD[i] = m->E_long_eff * eD[i];
    for (mu = 0; mu < M; mu++) {
      sD[i] += y[3 * mu + (size_t)i];
    }
  }
  eV = vd ? e[0] : e[1];
  eV0 = vd ? e0[0] : e0[1];
  eNeq = vd ? eV + alpha * eD[0] : eV;
  eT = sqrt(eD[1] * eD[1] + eD[2] * eD[2]);
  sV = old->sig_V_eff + c->K * (eV - eV0);
  if (m->compaction && eNeq < 0.0) {
    double bc = ldpmp_material_compaction_boundary(m, eNeq, NULL);
    if (isfinite(bc) && sV + sD[0] < bc) {
      sV = bc - sD[0];
      dsV = -1.0; /* d sigma_V / d sigma_ND on the compaction boundary */
    }
  }
  sN = sV + sD[0];
  dNd0 = 1.0 + dsV;
  T = sqrt(sD[1] * sD[1] + sD[2] * sD[2]);
  wf = ldpmp_material_wf(m, atan2(dmax(old->epsN_eq_max, eNeq),
                                  sa * dmax(old->epsT_max, eT)));
  aT = c->length * T / m->E_D;
  daT = c->length / m->E_D;
  if (sN > 0.0) {
    const double om = atan2(sa * sN, T), r2 = alpha * sN * sN + T * T;
    const double dB = ldpmp_facet_strength_t0_domega(m, om);
    S = sqrt(sN * sN + T * T / alpha);
    B = ldpmp_material_strength_t0(m, om);
    dSdN = sN / S;
    dSdT = T / (alpha * S);
    dBdN = dB * sa * T / r2;
    dBdT = -dB * sa * sN / r2;
    {
      double v = sV / m->E_V + sD[0] / m->E_D;
      if (v > 0.0) {
        aN = c->length * v;
        daN = c->length * (dsV / m->E_V + 1.0 / m->E_D);
      }
    }
  } else {
    S = T;
    dSdT = 1.0;
    B = ldpmp_material_friction_s0(m, sN);
    dBdN = (m->friction == LDPMP_FRICTION_LINEAR) ? -m->mu0
                                                  : -m->mu0 * exp(sN / m->f_Nc0);
    if (B < 0.0) {
      B = 0.0;
      dBdN = 0.0;
    }
  }
  WN = d * aN;
  onN = WN > old->wN_max;
  if (!onN) {
    WN = old->wN_max;
  }
  WT = d * aT;
  onT = WT > old->wT_max;
  if (!onT) {
    WT = old->wT_max;
  }
  wv = sqrt(WN * WN + WT * WT);
  ex = exp(-wv / wf);
  phi_num = (1.0 - d) * S - B * ex;
  if (grad == NULL) {
    return phi_num / m->f_t;
  }
  /* derivatives with respect to the deviatoric stress components */
  {
    const double tN = (wv > 0.0 && onN) ? WN / wv * d : 0.0; /* dw/daN */
    const double tT = (wv > 0.0 && onT) ? WT / wv * d : 0.0; /* dw/daT */
    double dT[3] = {0.0, 0.0, 0.0};
    if (T > 0.0) {
      dT[1] = sD[1] / T;
      dT[2] = sD[2] / T;
    }
    for (i = 0; i < 3; i++) {
      const double dN = (i == 0) ? dNd0 : 0.0;
      gS[i] = dSdN * dN + dSdT * dT[i];
      gB[i] = dBdN * dN + dBdT * dT[i];
      gW[i] = tN * ((i == 0) ? daN : 0.0) + tT * daT * dT[i];
    }
    dWd = (wv > 0.0) ? ((onN ? WN * aN : 0.0) + (onT ? WT * aT : 0.0)) / wv
                     : 0.0;
  }
  for (mu = 0; mu < M; mu++) {
    for (i = 0; i < 3; i++) {
      grad[3 * mu + (size_t)i] =
          ((1.0 - d) * gS[i] - gB[i] * ex + B * ex * gW[i] / wf) / m->f_t;
    }
  }
  grad[n] = (-S + B * ex * dWd / wf) / m->f_t;
  return phi_num / m->f_t;
}

#if defined(__GNUC__)
#define LDPMP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define LDPMP_ALWAYS_INLINE inline
#endif

/* w_f(omega) of Eq. 27, as ldpmp_material_wf (same expression), inline */
static inline double wf_of(const ldpmp_material *m, double omega) {
  double r;
  if (omega < 0.0) {
    omega = 0.0;
  }
  if (omega > 0.5 * M_PI_VALUE) {
    omega = 0.5 * M_PI_VALUE;
  }
  if (m->n_t == 0.0) {
    return m->w_fs;
  }
  r = (0.5 * M_PI_VALUE - omega) / (0.5 * M_PI_VALUE + omega);
  return m->w_ft + (m->w_fs - m->w_ft) * pow(r, m->n_t); /* Eq. 27 */
}

/* sigma_t0 of the rationalised Eq. 30 (as ldpmp_material_strength_t0) from
 * c = cos omega, s = sin omega, with the material constants precomputed:
 * no trigonometric call when omega comes from a stress ratio (Eq. 23). */
static inline double strength_t0_cs(const ldpmp_facet_integrator *w, double c,
                                    double s) {
  const double u = w->st_saft * c;
  const double q = w->st_xi2 * s + u;
  const double N0 = w->st_saftxi2 * c + w->st_xi3 * s;
  double R = w->st_2xi1sq * (q * q + u * u - w->st_xi3 * s * s);
  if (R < 0.0) {
    R = 0.0;
  }
  return w->st_num / (sqrt(R) - N0);
}

/* Frictional strength of Eq. 36/37 (as ldpmp_material_friction_s0), inline */
static inline double friction_s0_of(const ldpmp_material *m, double sigma_N) {
  if (m->friction == LDPMP_FRICTION_LINEAR) {
    return m->f_s - sigma_N * m->mu0; /* Eq. 37 */
  }
  return m->f_s + m->mu0 * m->f_Nc0 * (-expm1(sigma_N / m->f_Nc0)); /* Eq. 36 */
}

static inline double step_modulus_of(const ldpmp_material *m,
                                     const ldpmp_facet_state *old) {
  double K = m->E_V;
  if (m->compaction && old->compacted && old->sigma[0] + old->sigma[1] < 0.0) {
    double sl;
    (void)ldpmp_material_compaction_boundary(m, old->epsN_eq_min, &sl);
    if (isfinite(sl) && sl > K) {
      K = sl;
    }
  }
  return K;
}

static inline void dev_strain_of(int vd, const double eps[4], double eps_D[3]) {
  eps_D[0] = vd ? eps[1] - eps[0] : 0.0; /* Eq. 5 */
  eps_D[1] = eps[2];
  eps_D[2] = eps[3];
}

/* The body of ldpmp_facet_finish. eD / eD_old: deviatoric strains of
 * eps_new / eps_old. psiD_given: the stored deviatoric energy of s's unit
 * stresses (explicit_units accumulates it on the fly), NULL to compute it
 * here. Always inlined, so that each caller gets its own copy. */
static LDPMP_ALWAYS_INLINE int finish_impl(
    const ldpmp_facet_integrator *w, double length, const double eps_old[4],
    const double eps_new[4], const double eD[3], const double eD_old[3],
    const ldpmp_facet_state *old, ldpmp_facet_state *s, double Ehat,
    double d_given, const double *psiD_given, double sigma[4],
    double tangent[16], ldpmp_facet_stats *stats) {
  const ldpmp_material *m = w->m;
  const int vd = w->vd;
  const double alpha = m->alpha;
  double sD[3], eV, eV_old, eNeq, eT, K, sV, slope = 0.0;
  double d = old->damage, fac_all = 1.0, fac_T = 1.0, contact = 0.0;
  int tension = 1, on_compaction = 0, i;
  double psi, psiV, psiD[3];

  for (i = 0; i < 3; i++) {
    sD[i] = s->sig_D_eff[i];
  }
  /* the volumetric slot carries eps_V (VD) or the whole eps_N (classical) */
  eV = vd ? eps_new[0] : eps_new[1];
  eV_old = vd ? eps_old[0] : eps_old[1];
  eNeq = vd ? eV + alpha * eD[0] : eV; /* Eq. 18 */
  eT = sqrt(eD[1] * eD[1] + eD[2] * eD[2]);

  /* volumetric part, Eq. 9/13, with the compaction unloading modulus */
  K = step_modulus_of(m, old);
  sV = old->sig_V_eff + K * (eV - eV_old);

  /* compaction boundary, Eq. 34: sigma_N >= sigma_bc(eps_N^eq) */
  if (m->compaction && eNeq < 0.0) {
    double bc = ldpmp_material_compaction_boundary(m, eNeq, &slope);
    if (isfinite(bc) && sV + sD[0] < bc) {
      sV = bc - sD[0];
      on_compaction = 1;
    }
  }
  s->sig_V_eff = sV;
  s->compacted = old->compacted || on_compaction;
  s->epsN_eq_min = dmin(old->epsN_eq_min, eNeq);
  s->epsN_eq_max = dmax(old->epsN_eq_max, eNeq);
  s->epsT_max = dmax(old->epsT_max, eT);

  /* fracture (Eqs. 25-33) and friction (Eqs. 35-37) */
  {
    const double sN = sV + sD[0];
    tension = (sN > 0.0);
    if (m->fracture || d > 0.0) {
      const double T = sqrt(sD[1] * sD[1] + sD[2] * sD[2]);
      const double aT = length * T * w->inv_E_D;
      double aN = 0.0, S, B = 0.0;
      if (tension) {
        aN = length * dmax(0.0, sV * w->inv_E_V + sD[0] * w->inv_E_D);
      }
      if (m->fracture) {
        double wlo, bound;
        if (tension) {
          S = sqrt(sN * sN + T * T / alpha); /* Eq. 22 */
          bound = w->strength_lo;            /* <= Eq. 30 at any omega */
        } else {
          S = T;
          B = dmax(0.0, friction_s0_of(m, sN)); /* Eq. 36/37 */
          bound = (1.0 - 1e-9) * B;
        }
        /* Elastic-domain test, exact in effect: the boundary value at
         * d_old is B exp(-w_max(d_old)/w_f) >= bound exp(-w_max/w_f,lo); a
         * trial stress below that leaves d = d_old, as the solve would
         * (h(d_old) <= 0), without Eq. 26-27 (atan2, pow) or Eq. 30. */
        wlo = wmax_of(d, aN, aT, old->wN_max, old->wT_max, NULL);
        if (wlo > 0.0) {
          bound *= exp(-wlo * w->inv_wf_lo);
        }
        if (!isnan(d_given)) {
          d = dmin(1.0, dmax(old->damage, d_given)); /* overstress ODE */
        } else if (!((1.0 - d) * S <= bound)) {
          /* Eq. 26 from the history maxima; Eq. 27 */
          const double wf =
              wf_of(m, atan2(s->epsN_eq_max, w->sqrt_alpha * s->epsT_max));
          if (tension) {
            /* Eq. 23: tan omega = sqrt(alpha) sigma_N / sigma_T, so cos
             * and sin of omega are ratios: no atan2, cos, sin */
            const double y = w->sqrt_alpha * sN;
            const double inv_r = 1.0 / sqrt(y * y + T * T);
            B = strength_t0_cs(w, T * inv_r, y * inv_r); /* Eq. 30 */
          }
          if (solve_damage(S, B, wf, aN, aT, old->wN_max, old->wT_max,
                           old->damage, &d) &&
              stats != NULL) {
            stats->damage_solves++;
          }
        }
      }
      s->wN_max = dmax(old->wN_max, d * aN);
      s->wT_max = dmax(old->wT_max, d * aT);
    } else {
      /* d = 0 and no fracture: d aN = d aT = 0 */
      s->wN_max = dmax(old->wN_max, 0.0);
      s->wT_max = dmax(old->wT_max, 0.0);
    }
    s->damage = d;
    s->w_eq_max = sqrt(s->wN_max * s->wN_max + s->wT_max * s->wT_max); /* Eq. 28 */
  }
  if (tension) {
    fac_all = 1.0 - d;
    fac_T = 1.0 - d;
  } else {
    fac_all = 1.0 - d;
    fac_T = 1.0 - d;
    /* crack closure, continuous at sigma_N,eff = 0: the damaged
     * effective stresses plus the contact stress of the potential
     * d <sigma_N,eff>_-^2 / (2 (E_V + E_D)), whose gradient in
     * (eps_V, eps_ND) is d sigma_N,eff (E_V, E_D) / (E_V + E_D); sigma_N =
     * sigma_V + sigma_ND is then undamaged in compression, and each
     * component is continuous through the switch (docs/formulation.md,
     * "Crack closure") */
    contact = d * (sV + sD[0]);
  }

  /* stresses: secant damage on the effective stresses */
  sigma[0] = fac_all * sV + contact * w->closure_V;
  sigma[1] = fac_all * sD[0] + contact * w->closure_D;
  sigma[2] = fac_T * sD[1];
  sigma[3] = fac_T * sD[2];
  /* crack strains, Eq. 29: eps - sigma/E - eps_creep */
  s->eps_crack[0] = (sV - sigma[0]) * w->inv_E_V;
  s->eps_crack[1] = (sD[0] - sigma[1]) * w->inv_E_D;
  s->eps_crack[2] = (1.0 - fac_T) * sD[1] * w->inv_E_D;
  s->eps_crack[3] = (1.0 - fac_T) * sD[2] * w->inv_E_D;
  /* a division, not * inv_E_D: an elastic chain (sD = E_D eD) must give a
   * creep strain of exactly 0, not round-off noise in the output fields */
  for (i = 0; i < 3; i++) {
    s->eps_creep[i] = eD[i] - sD[i] / m->E_D;
  }

  /* energies: work by the trapezoidal rule, stored energy of the state */
  s->work = old->work + 0.5 * (old->sigma[0] + sigma[0]) * (eV - eV_old);
  s->work += 0.5 * (old->sigma[1] + sigma[1]) * (eD[0] - eD_old[0]);
  s->work += 0.5 * (old->sigma[2] + sigma[2]) * (eD[1] - eD_old[1]);
  s->work += 0.5 * (old->sigma[3] + sigma[3]) * (eD[2] - eD_old[2]);
  {
    double Kc = m->E_V;
    if (s->compacted && sigma[0] + sigma[1] < 0.0) {
      double sl;
      (void)ldpmp_material_compaction_boundary(m, s->epsN_eq_min, &sl);
      if (isfinite(sl) && sl > Kc) {
        Kc = sl;
      }
      psiV = 0.5 * sV * sV / Kc;
    } else {
      psiV = 0.5 * sV * sV * w->inv_E_V;
    }
    if (psiD_given != NULL) {
      for (i = 0; i < 3; i++) {
        psiD[i] = psiD_given[i];
      }
    } else {
      size_t mu;
      for (i = 0; i < 3; i++) {
        psiD[i] = 0.5 * m->E_long_eff * eD[i] * eD[i];
        for (mu = 0; mu < m->chain_count; mu++) {
          psiD[i] += 0.5 * s->sig_mu[mu][i] * s->sig_mu[mu][i] * w->inv_E[mu];
        }
      }
    }
    psi = fac_all * (psiV + psiD[0]) + fac_T * (psiD[1] + psiD[2]);
    if (contact != 0.0) {
      psi += 0.5 * contact * (sV + sD[0]) * w->inv_E_VD;
    }
    s->dissipated = s->work - psi;
  }

  for (i = 0; i < 4; i++) {
    s->eps_old[i] = eps_new[i];
    s->sigma[i] = sigma[i];
  }
  if (tangent != NULL) {
    /* consistent viscoelastic / compaction part of the effective stresses
     * (rows V, ND, M, L), then the secant damage factors (rows V, ND:
     * fac_all; rows M, L: fac_T) and, in compression, the contact rows */
    double r[16];
    for (i = 0; i < 16; i++) {
      r[i] = 0.0;
    }
    if (vd) {
      r[0 * 4 + 0] = K;
      r[1 * 4 + 1] = Ehat;
      r[1 * 4 + 0] = -Ehat;
    } else {
      r[0 * 4 + 1] = K;
    }
    r[2 * 4 + 2] = Ehat;
    r[3 * 4 + 3] = Ehat;
    if (on_compaction) {
      if (vd) {
        r[0 * 4 + 0] = slope * (1.0 - alpha) + Ehat;
        r[0 * 4 + 1] = slope * alpha - Ehat;
      } else {
        r[0 * 4 + 1] = slope;
      }
    }
    /* the nonzero entries times their row factor; f * 0 = +0 */
    for (i = 0; i < 4; i++) {
      tangent[i] = fac_all * r[i];
      tangent[4 + i] = fac_all * r[4 + i];
      tangent[8 + i] = fac_T * r[8 + i];
      tangent[12 + i] = fac_T * r[12 + i];
    }
    if (contact != 0.0) {
      for (i = 0; i < 4; i++) {
        const double dn = d * (r[i] + r[4 + i]); /* d sigma_N,eff */
        tangent[i] += w->closure_V * dn;
        tangent[4 + i] += w->closure_D * dn;
      }
    }
  }
  return LDPMP_SUCCESS;
}

int ldpmp_facet_finish(const ldpmp_facet_integrator *w, double length,
                       const double eps_old[4], const double eps_new[4],
                       const ldpmp_facet_state *old, ldpmp_facet_state *s,
                       double Ehat, double d_given, double sigma[4],
                       double tangent[16], ldpmp_facet_stats *stats) {
  double eD[3], eD_old[3];
  dev_strain_of(w->vd, eps_new, eD);
  dev_strain_of(w->vd, eps_old, eD_old);
  return finish_impl(w, length, eps_old, eps_new, eD, eD_old, old, s, Ehat,
                     d_given, NULL, sigma, tangent, stats);
}

int ldpmp_facet_integrator_create(const ldpmp_material *m,
                                  ldpmp_integrator_kind kind,
                                  const ldpmp_integrator_options *opt,
                                  ldpmp_facet_integrator **out) {
  ldpmp_facet_integrator *w;
  *out = NULL;
  if (m == NULL || !m->finalized) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "facet integrator: material not finalized");
  }
  if (kind != LDPMP_INTEGRATOR_EXPLICIT && kind != LDPMP_INTEGRATOR_CVODE) {
    return LDPMP_ERROR(LDPMP_EINVAL, "facet integrator: unknown kind %d",
                       (int)kind);
  }
  w = calloc(1, sizeof(*w));
  if (w == NULL) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "facet integrator: out of memory");
  }
  w->m = m;
  w->kind = kind;
  {
    size_t mu;
    for (mu = 0; mu < m->chain_count; mu++) {
      w->inv_E[mu] = 1.0 / m->chain[mu].E_mu;
      w->inv_theta[mu] = 1.0 / m->chain[mu].theta_mu;
      w->half_inv_E[mu] = 0.5 * w->inv_E[mu];
      w->inv_theta_min = (mu == 0) ? w->inv_theta[0]
                                   : dmin(w->inv_theta_min, w->inv_theta[mu]);
    }
    w->state_bytes = offsetof(ldpmp_facet_state, sig_mu) +
                     m->chain_count * sizeof(double[3]);
  }
  w->vd = (m->split == LDPMP_SPLIT_VD);
  w->eyring = isfinite(m->sigma_D0);
  w->inv_sigma_D0 = w->eyring ? 1.0 / m->sigma_D0 : 0.0;
  w->inv_E_V = 1.0 / m->E_V;
  w->inv_E_D = 1.0 / m->E_D;
  if (w->vd) {
    w->closure_V = m->E_V / (m->E_V + m->E_D);
    w->closure_D = m->E_D / (m->E_V + m->E_D);
    w->inv_E_VD = 1.0 / (m->E_V + m->E_D);
  } else { /* the volumetric slot carries the whole sigma_N */
    w->closure_V = 1.0;
    w->closure_D = 0.0;
    w->inv_E_VD = w->inv_E_V;
  }
  w->sqrt_alpha = sqrt(m->alpha);
  if (m->fracture) {
    /* the constants of ldpmp_material_strength_t0, same expressions */
    const double ft = m->f_t, fs = m->f_s, mu = m->mu0;
    const double xi1 = mu * ft - fs;
    const double xi2 = 2.0 * mu * ft - fs;
    const double xi3 = 2.0 * mu * mu * ft * ft - fs * fs;
    const int samples = 4096;
    double lo = INFINITY, slope = 0.0, wf_lo;
    int k;
    w->st_num = ft * (xi2 * xi2 - 2.0 * xi3);
    w->st_2xi1sq = 2.0 * xi1 * xi1;
    w->st_xi2 = xi2;
    w->st_xi3 = xi3;
    w->st_saft = w->sqrt_alpha * ft;
    w->st_saftxi2 = w->sqrt_alpha * ft * xi2;
    /* a lower bound of sigma_t0 on [0, pi/2]: the sampled minimum less
     * half a sample spacing times the largest sampled slope, less 1% */
    for (k = 0; k <= samples; k++) {
      const double om = 0.5 * M_PI_VALUE * (double)k / (double)samples;
      lo = dmin(lo, ldpmp_material_strength_t0(m, om));
      slope = dmax(slope, fabs(ldpmp_facet_strength_t0_domega(m, om)));
    }
    lo -= 0.5 * (0.5 * M_PI_VALUE / (double)samples) * slope;
    w->strength_lo = (lo > 0.0 && isfinite(lo)) ? 0.99 * lo : 0.0;
    wf_lo = dmin(m->w_ft, m->w_fs);
    w->inv_wf_lo = 1.0 / wf_lo;
  }
  if (opt != NULL) {
    w->opt = *opt;
  } else {
    ldpmp_integrator_options_defaults(&w->opt);
  }
  if (!(w->opt.overstress_time >= 0.0) || !isfinite(w->opt.overstress_time)) {
    free(w);
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "facet integrator: overstress_time must be >= 0 (got %g s)",
                       opt->overstress_time);
  }
  w->overstress = (kind == LDPMP_INTEGRATOR_CVODE && m->fracture &&
                   w->opt.overstress_time > 0.0);
  if (!(w->opt.rtol > 0.0) || !(w->opt.atol > 0.0) || w->opt.max_steps <= 0) {
    free(w);
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "facet integrator: rtol, atol and max_steps must be "
                       "positive (got %g, %g, %ld)",
                       opt->rtol, opt->atol, opt->max_steps);
  }
  if (kind == LDPMP_INTEGRATOR_CVODE) {
    int rc = ldpmp_facet_cvode_create(w);
    if (rc != LDPMP_SUCCESS) {
      free(w);
      return rc;
    }
  }
  *out = w;
  return LDPMP_SUCCESS;
}

void ldpmp_facet_integrator_destroy(ldpmp_facet_integrator **w) {
  if (w == NULL || *w == NULL) {
    return;
  }
  ldpmp_facet_cvode_destroy(*w);
  free(*w);
  *w = NULL;
}

ldpmp_integrator_kind ldpmp_facet_integrator_kind(
    const ldpmp_facet_integrator *w) {
  return w->kind;
}

/* The argument checks of ldpmp_facet_advance, in their order, with their
 * messages (the slow path: called only if the one-line test fails). */
static int advance_check_args(const ldpmp_material *m, double length,
                              const double eps_old[4], const double eps_new[4],
                              double dt) {
  int i;
  if (!(dt >= 0.0) || !isfinite(dt)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "facet advance: dt must be >= 0 (got %g s)", dt);
  }
  if (m->fracture && !(length > 0.0 && isfinite(length))) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "facet advance: length must be positive (got %g m)", length);
  }
  for (i = 0; i < 4; i++) {
    if (!isfinite(eps_old[i]) || !isfinite(eps_new[i])) {
      return LDPMP_ERROR(LDPMP_ENUMERIC,
                         "facet advance: non-finite strain component %d", i);
    }
  }
  return LDPMP_SUCCESS;
}

int ldpmp_facet_advance(ldpmp_facet_integrator *w, double length,
                        const double eps_old[4], const double eps_new[4],
                        double dt, const ldpmp_facet_state *old,
                        ldpmp_facet_state *new_state, double sigma[4],
                        double tangent[16], ldpmp_facet_stats *stats) {
  const ldpmp_material *m;
  ldpmp_facet_state s;
  double eD_old[3], eD_new[3], Ehat = 0.0, sig[4], tan_local[16];
  double d_ode = NAN;
  int i, rc;

  if (w == NULL || old == NULL || new_state == NULL || sigma == NULL) {
    return LDPMP_ERROR(LDPMP_EINVAL, "facet advance: NULL argument");
  }
  m = w->m;

  /* dt >= 0 finite, strains finite, length > 0 with fracture: one test on
   * the hot path (a sum of finite numbers is finite unless it overflows,
   * then the detailed test passes too), the detailed one (first failure,
   * its message) if it fails */
  if (!(dt >= 0.0) ||
      !isfinite(dt + ((eps_old[0] + eps_old[1]) + (eps_old[2] + eps_old[3])) +
                ((eps_new[0] + eps_new[1]) + (eps_new[2] + eps_new[3]))) ||
      (m->fracture && !(length > 0.0 && isfinite(length)))) {
    rc = advance_check_args(m, length, eps_old, eps_new, dt);
    if (rc != LDPMP_SUCCESS) {
      return rc;
    }
  }
  if (stats != NULL) {
    stats->advances++;
  }
  if (w->kind == LDPMP_INTEGRATOR_CVODE && dt > 0.0 &&
      (m->chain_count > 0 || w->overstress)) {
    ldpmp_facet_step c;
    dev_strain_of(w->vd, eps_old, eD_old);
    dev_strain_of(w->vd, eps_new, eD_new);
    memcpy(&s, old, w->state_bytes);
    for (i = 0; i < 4; i++) {
      c.eps_old[i] = eps_old[i];
      c.rate[i] = (eps_new[i] - eps_old[i]) / dt;
    }
    c.length = length;
    c.old = old;
    c.K = ldpmp_facet_step_modulus(m, old);
    rc = ldpmp_facet_cvode_chain(w, &c, eD_old, eD_new, dt, old, &s, &Ehat,
                                 w->overstress ? &d_ode : NULL, stats);
    if (rc == LDPMP_SUCCESS) {
      rc = finish_impl(w, length, eps_old, eps_new, eD_new, eD_old, old, &s,
                       Ehat, d_ode, NULL, sig,
                       tangent != NULL ? tan_local : NULL, stats);
    }
  } else {
    /* the explicit hot path: the exponentials first, then every field of s
     * is written (units, finish) except h_last, the CVODE step memory,
     * which passes through */
    double psiD[3] = {0.0, 0.0, 0.0}, dtg = 0.0;
    double x[LDPMP_CHAIN_MAX], em[LDPMP_CHAIN_MAX];
    rc = explicit_exps(w, dt, old, &dtg, x, em);
    if (stats != NULL) {
      stats->steps++;
    }
    if (rc == LDPMP_SUCCESS) {
      dev_strain_of(w->vd, eps_old, eD_old);
      dev_strain_of(w->vd, eps_new, eD_new);
      s.h_last = old->h_last;
      /* the padding after `compacted` (deterministic bytes in checkpoints) */
      memset((char *)&s + offsetof(ldpmp_facet_state, compacted), 0,
             offsetof(ldpmp_facet_state, sig_mu) -
                 offsetof(ldpmp_facet_state, compacted));
      explicit_units(w, eD_old, eD_new, dtg, x, em, old, &s, &Ehat, psiD);
      rc = finish_impl(w, length, eps_old, eps_new, eD_new, eD_old, old, &s,
                       Ehat, NAN, psiD, sig, tangent != NULL ? tan_local : NULL,
                       stats);
    }
  }
  if (rc == LDPMP_SUCCESS &&
      !isfinite((sig[0] + sig[1]) + (sig[2] + sig[3]))) {
    for (i = 0; i < 4; i++) {
      if (!isfinite(sig[i])) {
        rc = LDPMP_ERROR(LDPMP_ENUMERIC,
                         "facet advance: stress component %d is not finite "
                         "(eps_new = %g %g %g %g, dt = %g s)",
                         i, eps_new[0], eps_new[1], eps_new[2], eps_new[3], dt);
        break;
      }
    }
  }
  if (rc != LDPMP_SUCCESS) {
    if (stats != NULL) {
      stats->failures++;
    }
    return rc;
  }
  memcpy(new_state, &s, w->state_bytes);
  for (i = 0; i < 4; i++) {
    sigma[i] = sig[i];
  }
  if (tangent != NULL) {
    memcpy(tangent, tan_local, sizeof(tan_local));
  }
  return LDPMP_SUCCESS;
}

double ldpmp_facet_crack_opening(const ldpmp_facet_state *s) {
  return s->w_eq_max;
}

double ldpmp_facet_damage(const ldpmp_material *m, const ldpmp_facet_state *s) {
  (void)m;
  return s->damage;
}

double ldpmp_facet_creep_strain(const ldpmp_facet_state *s) {
  return norm3(s->eps_creep);
}

double ldpmp_facet_dissipated(const ldpmp_facet_state *s) {
  return s->dissipated;
}
