/* Internal interface of the facet law (not installed). The model is written
 * once here (rate equations, shift factor, return to the boundaries); the
 * explicit integrator (facet.c) and the CVODE adapter (facet_cvode.c) both
 * call it. SI units. */
#ifndef LDPMP_FACET_IMPL_H
#define LDPMP_FACET_IMPL_H

#include "ldpmp/material.h"

struct ldpmp_facet_integrator {
  const ldpmp_material *m;
  ldpmp_integrator_kind kind;
  ldpmp_integrator_options opt;
  void *cvode; /* adapter workspace (facet_cvode.c), NULL for explicit */
  double inv_E[LDPMP_CHAIN_MAX];     /* 1/E_mu */
  double inv_theta[LDPMP_CHAIN_MAX]; /* 1/theta_mu */
  double half_inv_E[LDPMP_CHAIN_MAX]; /* 0.5/E_mu */
  double inv_theta_min; /* min over the units of 1/theta_mu (0: no units) */
  size_t state_bytes; /* bytes of a state that carry information */
  int overstress;     /* cvode + fracture + overstress_time > 0 */
  /* Constants of the material derived once at creation, so that the hot
   * path of ldpmp_facet_advance has no divisions by material constants and
   * no repeated square roots (the material must not change afterwards). */
  int vd;               /* m->split == LDPMP_SPLIT_VD */
  int eyring;           /* sigma_D0 finite: nonlinear shift factor */
  double inv_sigma_D0;  /* 1/sigma_D0, 1/Pa */
  double inv_E_V;       /* 1/E_V, 1/Pa */
  double inv_E_D;       /* 1/E_D, 1/Pa */
  /* crack closure: shares of the contact stress on sigma_V and sigma_ND
   * and 1/(E_V + E_D) of its potential (classical split: 1, 0, 1/E_N) */
  double closure_V, closure_D, inv_E_VD;
  double sqrt_alpha;    /* sqrt(E_D/E_V) */
  /* rationalised Eq. 30 as a function of (cos omega, sin omega) */
  double st_num;        /* f_t (xi2^2 - 2 xi3), Pa^3 */
  double st_2xi1sq;     /* 2 xi1^2, Pa^2 */
  double st_xi2;        /* 2 mu0 f_t - f_s, Pa */
  double st_xi3;        /* 2 mu0^2 f_t^2 - f_s^2, Pa^2 */
  double st_saft;       /* sqrt(alpha) f_t, Pa */
  double st_saftxi2;    /* sqrt(alpha) f_t xi2, Pa^2 */
  /* elastic-domain test: sigma_t0(omega) >= strength_lo for all omega and
   * w_f(omega) >= wf_lo (Eq. 27 lies between w_ft and w_fs) */
  double strength_lo;   /* Pa, a safe lower bound of Eq. 30 on [0, pi/2] */
  double inv_wf_lo;     /* 1/min(w_ft, w_fs), 1/m */
};

/* 1/a_sigma(s) = sigma_D0 sinh(s/sigma_D0)/s (Eq. 12 inverted) at the
 * equivalent deviatoric stress s >= 0; *dg_over_s (may be NULL) receives
 * (d(1/a)/ds)/s, finite at s = 0. Returns NaN if sinh would overflow. */
double ldpmp_facet_inv_shift(double s, double sigma_D0, double *dg_over_s);

/* Chain ODE of Eqs. 10-11 in vector form: y = unit stresses (3 per unit,
 * components ND, M, L), tau = time since t_n, eps_D(tau) = eps_D0 + rate
 * tau. ydot = dy/dtau. Returns 0, or 1 (recoverable) if the shift factor
 * overflows. */
int ldpmp_facet_chain_rhs(const ldpmp_material *m, double tau, const double *y,
                          const double eps_D0[3], const double rate[3],
                          double *ydot);
/* Dense Jacobian d ydot / d y, row-major n x n with n = 3 chain_count. */
int ldpmp_facet_chain_jac(const ldpmp_material *m, double tau, const double *y,
                          const double eps_D0[3], const double rate[3],
                          double *jac);

/* The instantaneous deviatoric modulus of Eq. 15 over dt with shift factor
 * a (a = 1/inv_shift). */
double ldpmp_facet_instantaneous_modulus(const ldpmp_material *m, double dt,
                                         double a);

/* Deviatoric strain vector (ND, M, L) of a total strain (V, N, M, L), for
 * the split of m. */
void ldpmp_facet_dev_strain(const ldpmp_material *m, const double eps[4],
                            double eps_D[3]);

/* Everything after the chain update: volumetric part, compaction, fracture
 * and friction boundaries, crack/creep strains, energies, tangent. s holds
 * old history and the NEW unit stresses sig_mu and their total sig_D_eff
 * (long-term unit included) on entry. Ehat = dsigma_D /
 * deps_D of the chain over the step (Eq. 15, long-term unit included).
 * d_given: NaN = solve the rate-independent return for d; otherwise the
 * damage at the step end from the overstress ODE. */
int ldpmp_facet_finish(const ldpmp_facet_integrator *w, double length,
                       const double eps_old[4], const double eps_new[4],
                       const ldpmp_facet_state *old, ldpmp_facet_state *s,
                       double Ehat, double d_given, double sigma[4],
                       double tangent[16], ldpmp_facet_stats *stats);

/* d sigma_t0 / d omega of the rationalised Eq. 30 (Pa/rad). */
double ldpmp_facet_strength_t0_domega(const ldpmp_material *m, double omega);

/* One facet step seen from inside an ODE solver: eps(tau) = eps_old +
 * rate tau for tau in [0, dt]. */
typedef struct {
  double eps_old[4];
  double rate[4];
  double length;
  const ldpmp_facet_state *old;
  double K; /* volumetric modulus of the step */
} ldpmp_facet_step;

/* Volumetric modulus of a step from the old state (compaction unloading). */
double ldpmp_facet_step_modulus(const ldpmp_material *m,
                                const ldpmp_facet_state *old);

/* Overstress of the fracture/friction boundary at time tau for unit
 * stresses y[0..3M-1] and damage d = y[3M]:
 *   phi = ((1-d) S - B exp(-w_max(d)/w_f)) / f_t
 * (S, B of the return mapping, history of the step start). grad (may be
 * NULL) receives d phi / d y (3M + 1 entries). */
double ldpmp_facet_overstress(const ldpmp_facet_integrator *w,
                              const ldpmp_facet_step *c, double tau,
                              const double *y, double *grad);

/* CVODE adapter (facet_cvode.c). */
int ldpmp_facet_cvode_create(ldpmp_facet_integrator *w);
void ldpmp_facet_cvode_destroy(ldpmp_facet_integrator *w);
/* Integrate the chain from old->sig_mu over dt into s->sig_mu (and, if
 * d_end != NULL, the damage as the overstress ODE from old->damage); sets
 * s->h_last, s->sig_D_eff and *Ehat (Eq. 15 at the end-of-step shift
 * factor). */
int ldpmp_facet_cvode_chain(ldpmp_facet_integrator *w, const ldpmp_facet_step *c,
                            const double eps_D_old[3], const double eps_D_new[3],
                            double dt, const ldpmp_facet_state *old,
                            ldpmp_facet_state *s, double *Ehat, double *d_end,
                            ldpmp_facet_stats *stats);

#endif
