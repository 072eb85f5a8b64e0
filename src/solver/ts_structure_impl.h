/* Internals of the structure-level integrator (include/ldpmp/ts_structure.h),
 * shared by its two files:
 * - ts_structure_model.c: the model without SUNDIALS: equilibrium with the
 *   glassy stiffness for a viscous state, facet stresses and rates, the
 *   facet-local preconditioner's algebra, facet states for output, the
 *   range check, the loading's segment helpers;
 * - ts_structure_cvode.c: the CVODE adapter (creation, callbacks, advance,
 *   counters, checkpoint).
 *
 * State layout: facet k owns y[k*nk .. k*nk + nk - 1], nk = 3M + 1: the
 * viscous strains e_mu (unit mu, component c at 3 mu + c; components ND,
 * M, L) and, last, the viscous dissipation density (J/m^3). */
#ifndef LDPMP_TS_STRUCTURE_IMPL_H
#define LDPMP_TS_STRUCTURE_IMPL_H

#include "ldpmp/ts_structure.h"
#include "material/facet_impl.h"
#include "solver/solver_impl.h"

struct ts_structure_cvode;

typedef struct {
  long steps, rhs, nni, etf, ncf, lin_rhs, lin, pe, ps;
} raw_counters;

/* the constants of one material */
typedef struct {
  const ldpmp_material *m;
  size_t M; /* its Maxwell units (<= the state's M) */
  double E_V, E_D, sigma_D0;
  double E_mu[LDPMP_MATERIAL_CHAIN_MAX], inv_Eth[LDPMP_MATERIAL_CHAIN_MAX],
      inv_th[LDPMP_MATERIAL_CHAIN_MAX];
} ts_structure_material;

struct ldpmp_ts_structure {
  ldpmp_solver *s;
  ldpmp_lattice *lat;
  const ldpmp_mesh *mesh;
  const ldpmp_material *m; /* the first material */
  ldpmp_ts_structure_options opt;
  /* M: the most Maxwell units of any material; a facet of a material with
     fewer keeps zeros in the rest of its state */
  size_t nf, M, nk, ndof, next, nred;
  int boundaries; /* fracture or compaction on: check the range per step */
  /* material constants, per material; facet k has mat[fmat[k]] (fmat NULL:
     one material) */
  size_t nmat;
  ts_structure_material *mat;
  unsigned *fmat;
  double E_D; /* the first material's, the scale of the dissipation atol */
  /* glassy stiffness, reduced */
  ldpmp_linsolve *ls;
  double *kfull, *kred;
  /* work vectors */
  double *v, *u, *eps, *sig, *f, *g, *b;
  /* preconditioner data per facet: g/theta_mu in pd[k*(M) + mu], the
   * rank-one vectors a (3M) and b (3M) */
  double *pg, *pa, *pb;
  int *prank; /* nonzero if facet k has a rank-one term */
  double *psd; /* sigma_D of facet k at the last Jacobian (3 per facet) */
  /* the direct Newton solver: facet tangents, the Newton matrix on the
     displacements (lattice pattern and reduced), its factorisation and the
     gamma it was built with */
  double *ntan, *nkfull, *nkred;
  ldpmp_linsolve *nls;
  double ngamma;
  /* last output */
  double t, tcur, *v_out, *g_out;
  double *states_dmax; /* running history maxima (3 per facet) */
  ldpmp_facet_state *states;
  ldpmp_facet_integrator **fw; /* range check, one per material */
  /* segments */
  size_t nseg;
  double *seg_end;
  /* CVODE (its types stay in the adapter, ts_structure_cvode.c) */
  struct ts_structure_cvode *cv;
  ldpmp_ts_structure_stats acc;  /* own counters (solves, times) */
  raw_counters base; /* CVODE's, before the last re-init */
  /* the linear solver's counters restart only at the first CVode call
     after a re-init: their values at the re-init, folded in then */
  raw_counters pend;
  int pending;
  long reinits;
  double strain_scale; /* the loading's strain scale (atol = rtol x it) */
  char fail_msg[512];
};

/* the constants of the material of facet k */
static inline const ts_structure_material *
ts_structure_facet_material(const struct ldpmp_ts_structure *ts, size_t k) {
  return ts->mat + (ts->fmat ? ts->fmat[k] : 0);
}

/* Compiled kernels on a serial N_Vector's operation table (clones inherit
 * them); ts_structure_nvector.c */
struct _generic_N_Vector;
void ts_structure_nvector_kernels(struct _generic_N_Vector *v);

/* CPU time of the process, s */
double ts_structure_cpu_seconds(void);

/* ts->f: the internal forces of the facet stresses ts->sig (summed over
 * the ranks of a distributed run) */
int ts_structure_forces(ldpmp_ts_structure *ts);

/* Equilibrium at time t for viscous state y: ts->v (extended values),
 * ts->u, ts->eps (facet strains), ts->sig (facet stresses). */
int ts_structure_equilibrium(ldpmp_ts_structure *ts, double t,
                             const double *y);

/* Rates yd of viscous state y at time t (equilibrium first); with
 * want_prec, the preconditioner data too. 0, or 1 (recoverable: a failed
 * solve or a shift factor overflow, described in ts->fail_msg). */
int ts_structure_rates(ldpmp_ts_structure *ts, double t, const double *y,
                       double *yd, int want_prec);

/* z = (I - gamma J_local)^-1 r, facet by facet (Sherman-Morrison) */
void ts_structure_precond_solve(const ldpmp_ts_structure *ts, double gamma,
                                const double *r, double *z);

/* Direct Newton solver (ts->opt.krylov == 0) on the facet-local data of
 * the last ts_structure_rates with want_prec: setup builds and factorises
 * the Newton matrix condensed on the displacements, S = K_g - gamma G
 * (I - gamma J_local)^-1 C B, with the lattice's assembly; solve applies
 * (I - gamma J)^-1 (J the full Jacobian of the rates, equilibrium
 * included; Woodbury), scaled by 2 / (1 + gamma / gamma_setup) when gamma
 * moved since the setup. 0, or 1 (recoverable, ts->fail_msg). */
int ts_structure_newton_setup(ldpmp_ts_structure *ts, double gamma);
int ts_structure_newton_solve(ldpmp_ts_structure *ts, double gamma,
                              const double *r, double *x);

/* The loading's strain scale: the largest, over the segment ends, of the
 * RMS over facets of the deviatoric strain magnitude |eps_D| of the glassy
 * response (viscous strains zero) to the loading there; 0 for a loading
 * that is zero throughout. Uses the work vectors. */
int ts_structure_strain_scale(ldpmp_ts_structure *ts, double *scale);

/* index of the segment containing time t (t < its end), or nseg */
size_t ts_structure_segment_of(const ldpmp_ts_structure *ts, double t);

/* do the channel rates change at the end of segment q? */
int ts_structure_rate_jump(const ldpmp_ts_structure *ts, size_t q);

/* Facet states of viscous state y at the current equilibrium (ts->eps,
 * ts->sig) into ts->states (history maxima updated). */
void ts_structure_build_states(ldpmp_ts_structure *ts, const double *y);

/* With fracture or compaction on: is every facet inside the boundaries at
 * (t, y)? LDPMP_EFAILED naming facet, nodes, time and cause if not. */
int ts_structure_check_range(ldpmp_ts_structure *ts, double t,
                             const double *y);

#endif /* LDPMP_TS_STRUCTURE_IMPL_H */
