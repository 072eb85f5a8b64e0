/* The return to the boundaries of the facet law (not installed): after an
 * integrator has advanced the Maxwell chain over a step, the volumetric
 * part, the compaction boundary (Eq. 34), fracture and friction (Eqs.
 * 25-37, boundary functions of facet_model.h), crack and creep strains,
 * energies and the tangent. Written once here and inlined into each
 * integrator's step (the hot path: no call, constant arguments folded).
 * See docs/formulation.md "Facet law". SI units. */
#ifndef LDPMP_FACET_RETURN_H
#define LDPMP_FACET_RETURN_H

#include <float.h>
#include <math.h>
#include <stddef.h>

#include "material/facet_impl.h"

#if defined(__GNUC__)
#define LDPMP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define LDPMP_ALWAYS_INLINE inline
#endif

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

/* Everything after the chain update: volumetric part, compaction, fracture
 * and friction boundaries, crack/creep strains, energies, tangent. s holds
 * old history and the NEW unit stresses sig_mu and their total sig_D_eff
 * (long-term unit included) on entry. eD / eD_old: deviatoric strains of
 * eps_new / eps_old. Ehat = dsigma_D / deps_D of the chain over the step
 * (Eq. 15, long-term unit included). d_given: NaN = solve the
 * rate-independent return for d; otherwise the damage at the step end from
 * the overstress ODE. psiD_given: the stored deviatoric energy of s's unit
 * stresses (the explicit scheme accumulates it on the fly), NULL to
 * compute it here. Always inlined, so that each integrator gets its own
 * copy. */
static LDPMP_ALWAYS_INLINE int ldpmp_facet_return(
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
  K = ldpmp_model_step_modulus(m, old);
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
          B = dmax(0.0, ldpmp_model_friction_s0(m, sN, NULL)); /* Eq. 36/37 */
          bound = (1.0 - 1e-9) * B;
        }
        /* Elastic-domain test, exact in effect: the boundary value at
         * d_old is B exp(-w_max(d_old)/w_f) >= bound exp(-w_max/w_f,lo); a
         * trial stress below that leaves d = d_old, as the solve would
         * (h(d_old) <= 0), without Eq. 26-27 (atan2, pow) or Eq. 30. */
        if (w->regularise) {
          /* the snap-back rule scales B by rho <= 1 and w_f by 1/rho:
           * rho B = min(B, sqrt(s K w_f B / l)) grows with B and w_f, so
           * it is >= the same expression at the lower bounds, and
           * exp(-w rho / w_f) >= exp(-w / w_f,lo) */
          bound *= ldpmp_model_snapback_factor(S, bound, w->wf_lo, aN, aT,
                                               length, m->E_D);
        }
        wlo = wmax_of(d, aN, aT, old->wN_max, old->wT_max, NULL);
        if (wlo > 0.0) {
          bound *= exp(-wlo * w->inv_wf_lo);
        }
        if (!isnan(d_given)) {
          d = dmin(1.0, dmax(old->damage, d_given)); /* overstress ODE */
        } else if (!((1.0 - d) * S <= bound)) {
          /* Eq. 26 from the history maxima; Eq. 27 */
          const double wf =
              ldpmp_model_wf(m, atan2(s->epsN_eq_max, w->sqrt_alpha * s->epsT_max));
          if (tension) {
            /* Eq. 23: tan omega = sqrt(alpha) sigma_N / sigma_T, so cos
             * and sin of omega are ratios: no atan2, cos, sin */
            const double y = w->sqrt_alpha * sN;
            const double inv_r = 1.0 / sqrt(y * y + T * T);
            B = ldpmp_model_strength_t0(&w->eq30, T * inv_r, y * inv_r,
                                        NULL); /* Eq. 30 */
          }
          double Bs = B, wfs = wf;
          if (w->regularise) { /* the snap-back rule (facet_model.h) */
            const double rho =
                ldpmp_model_snapback_factor(S, B, wf, aN, aT, length, m->E_D);
            if (rho < 1.0) {
              Bs = rho * B;
              wfs = wf / rho;
            }
          }
          if (solve_damage(S, Bs, wfs, aN, aT, old->wN_max, old->wT_max,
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

#endif
