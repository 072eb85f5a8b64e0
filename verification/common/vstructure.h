/* Shared by verification study 12 (structure integrator) and
 * bench/bench_structure.c: one lattice specimen (a 6 mm cube between
 * bonded platens) under a constant platen force, ramped in 1 s and held to
 * 1e9 s; the explicit grid scheme on nested geometric grids and the
 * structure-level CVODE integrator at a given rtol; the creep displacement
 * at the nodes of the coarsest grid (n_d = 4 steps per decade). SI units.
 *
 * The loading: segment 0 the 1 s ramp (n_d uniform steps), segments 1..9
 * the decades 10^(j-1) .. 10^j s (n_d steps each, growth 10^(1/n_d)):
 * with n_d doubled and the growth square-rooted the grid is nested, so
 * every n_d = 4 node is a node of every finer grid. The structure
 * integrator uses the n_d = 4 grid as its output times (its own steps are
 * its own). */
#ifndef LDPMP_VERIFY_VSTRUCTURE_H
#define LDPMP_VERIFY_VSTRUCTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ldpmp/driver.h"
#include "ldpmp/geometry.h"
#include "ldpmp/lattice.h"
#include "ldpmp/solver.h"
#include "ldpmp/ts_structure.h"
#include "../../tests/platen_rig.h"

#define VS_DECADES 9
#define VS_ND0 4                      /* output points per decade */
#define VS_NOUT (VS_ND0 * (VS_DECADES + 1)) /* ramp + 9 decades */
#define VS_FORCE 360.0                /* N on 36 mm^2: 10 MPa axial */

static inline double vs_cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline ldpmp_mesh *vs_mesh(void) {
  ldpmp_specimen sp;
  memset(&sp, 0, sizeof sp);
  sp.shape = LDPMP_SPECIMEN_BOX;
  sp.size[0] = sp.size[1] = sp.size[2] = 0.006;
  ldpmp_particles_options po;
  ldpmp_particles_options_defaults(&po);
  po.d_min = 2.0e-3;
  po.d_max = 2.5e-3;
  po.volume_fraction = 0.25;
  po.allow_shortfall = 1;
  po.seed = 5;
  ldpmp_mesh *m = NULL;
  if (ldpmp_geometry_generate(&sp, &po, &m, NULL)) {
    fprintf(stderr, "geometry: %s\n", ldpmp_error_message());
    return NULL;
  }
  return m;
}

/* E 3 GPa, nu 0.35, four units of 0.3 GPa at theta = 1e1, 1e3, 1e5, 1e7 s;
 * eyring: sigma_D0 = 2 MPa (the specimen carries ~5-8 MPa of deviatoric
 * facet stress: shift factors 0.1-0.5) */
static inline void vs_material(ldpmp_material *m, int eyring) {
  ldpmp_material_defaults(m);
  m->E = 3.0e9;
  m->nu = 0.35;
  m->chain_count = 4;
  for (int k = 0; k < 4; k++) {
    m->chain[k].E_mu = 0.3e9;
    m->chain[k].theta_mu = pow(10.0, 1.0 + 2.0 * k);
  }
  if (eyring) {
    m->sigma_D0 = 2.0e6;
  }
  const char *bad;
  if (ldpmp_material_finalize(m, &bad)) {
    fprintf(stderr, "material: %s\n", ldpmp_error_message());
  }
}

/* nd steps per decade (a multiple of VS_ND0) */
static inline void vs_loading(ldpmp_loading *ld, long nd) {
  memset(ld, 0, sizeof *ld);
  ld->segment_count = 1 + VS_DECADES;
  ld->segment[0] = (ldpmp_loading_segment){1.0, nd, 1.0};
  for (int j = 1; j <= VS_DECADES; j++) {
    double t0 = pow(10.0, j - 1), t1 = pow(10.0, j);
    ld->segment[j] = (ldpmp_loading_segment){t1 - t0, nd, pow(10.0, 1.0 / nd)};
  }
  ld->channel_count = 1;
  ld->channel_force[0] = 1;
  for (int j = 0; j <= VS_DECADES; j++) {
    ld->channel_value[0][j] = -VS_FORCE;
  }
}

typedef struct {
  ldpmp_lattice *lat;
  ldpmp_bc *bc;
  ldpmp_solver *S;
  size_t dof;
  ldpmp_loading ld;
} vs_rig;

/* the rig with facet integrator `method` (explicit or per-facet CVODE) */
static inline int vs_rig_create_with(const ldpmp_mesh *M,
                                     const ldpmp_material *mat, long nd,
                                     ldpmp_facet_integrator_method method,
                                     vs_rig *r) {
  memset(r, 0, sizeof *r);
  vs_loading(&r->ld, nd);
  ldpmp_lattice_options lo;
  ldpmp_lattice_options_defaults(&lo);
  lo.threads = 1;
  lo.integrator = method;
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  so.rtol_force = 1e-11;
  test_platen_rig pr;
  int rc = test_platen_rig_create(M, mat, &r->ld, &lo, LDPMP_BC_DOF_FORCE, &so,
                                  &pr);
  r->lat = pr.lat;
  r->bc = pr.bc;
  r->S = pr.S;
  r->dof = pr.dof;
  return rc;
}

static inline int vs_rig_create(const ldpmp_mesh *M, const ldpmp_material *mat,
                                long nd, vs_rig *r) {
  return vs_rig_create_with(M, mat, nd, LDPMP_FACET_INTEGRATOR_EXPLICIT, r);
}

static inline void vs_rig_destroy(vs_rig *r) {
  ldpmp_solver_destroy(&r->S);
  ldpmp_bc_destroy(&r->bc);
  ldpmp_lattice_destroy(&r->lat);
}

typedef struct {
  double u[VS_NOUT + 1]; /* displacement at the n_d = 4 nodes (u[0] = 0) */
  double cpu;            /* CPU seconds of the time loop */
  long steps;            /* global steps (grid) or CVODE steps */
  long facet_evals;      /* facet updates (grid) / facet rate evaluations */
  long rhs, solves, factorizations, newton, krylov;
  long newton_factorizations; /* structure: of the Newton matrix */
  long err_test_fails, conv_fails; /* structure: CVODE's failures */
  long steps_decade[VS_DECADES + 1]; /* [0] the ramp, [j] decade j */
  double seconds_solve, seconds_facet, seconds_other;
  double seconds_kin; /* structure: strains + force assembly (CPU) */
} vs_result;

/* grid scheme, nd steps per decade, facet integrator `method` (the
 * per-facet CVODE at its default facet_rtol) */
static inline int vs_run_grid_with(const ldpmp_mesh *M,
                                   const ldpmp_material *mat, long nd,
                                   ldpmp_facet_integrator_method method,
                                   vs_result *res) {
  memset(res, 0, sizeof *res);
  vs_rig r;
  int rc = vs_rig_create_with(M, mat, nd, method, &r);
  long n = ldpmp_loading_step_count(&r.ld), every = nd / VS_ND0;
  double c0 = vs_cpu();
  for (long i = 1; i <= n && !rc; i++) {
    ldpmp_solver_stats ss;
    memset(&ss, 0, sizeof ss);
    double t0 = ldpmp_loading_time(&r.ld, i - 1);
    double t1 = ldpmp_loading_time(&r.ld, i);
    rc = ldpmp_solver_solve(r.S, t0, t1, &ss);
    if (rc) {
      break;
    }
    ldpmp_solver_accept(r.S, t1);
    res->newton += ss.iterations;
    res->factorizations += ss.factorizations;
    res->facet_evals += ss.lattice.facet.advances;
    res->seconds_facet += ss.lattice.facet_seconds;
    if (i % every == 0) {
      res->u[i / every] = -ldpmp_solver_ext_values(r.S)[r.dof];
    }
  }
  res->cpu = vs_cpu() - c0;
  res->steps = n;
  for (int j = 0; j <= VS_DECADES; j++) {
    res->steps_decade[j] = nd;
  }
  ldpmp_linsolve_stats ls;
  ldpmp_solver_linear_stats(r.S, &ls);
  res->solves = ls.solves;
  res->seconds_solve = ls.factor_seconds + ls.solve_seconds;
  res->seconds_other = res->cpu - res->seconds_solve - res->seconds_facet;
  vs_rig_destroy(&r);
  return rc;
}

/* explicit grid scheme, nd steps per decade */
static inline int vs_run_grid(const ldpmp_mesh *M, const ldpmp_material *mat,
                              long nd, vs_result *res) {
  return vs_run_grid_with(M, mat, nd, LDPMP_FACET_INTEGRATOR_EXPLICIT, res);
}

/* structure integrator at rtol; outputs at the n_d = 4 nodes */
static inline int vs_run_structure(const ldpmp_mesh *M,
                                   const ldpmp_material *mat, double rtol,
                                   vs_result *res) {
  memset(res, 0, sizeof *res);
  vs_rig r;
  int rc = vs_rig_create(M, mat, VS_ND0, &r);
  ldpmp_ts_structure *ts = NULL;
  ldpmp_ts_structure_options to;
  ldpmp_ts_structure_options_defaults(&to);
  to.rtol = rtol;
  double c0 = vs_cpu();
  if (!rc) {
    rc = ldpmp_ts_structure_create(r.S, &to, &ts);
  }
  long n = ldpmp_loading_step_count(&r.ld);
  for (long i = 1; i <= n && !rc; i++) {
    ldpmp_ts_structure_stats d;
    rc = ldpmp_ts_structure_advance(ts, ldpmp_loading_time(&r.ld, i), &d);
    res->steps_decade[(i - 1) / VS_ND0] += d.steps;
    res->u[i] = -ldpmp_solver_ext_values(r.S)[r.dof];
  }
  res->cpu = vs_cpu() - c0;
  if (!rc) {
    ldpmp_ts_structure_stats st;
    ldpmp_ts_structure_get_stats(ts, &st);
    res->steps = st.steps;
    res->facet_evals = st.facet_evals;
    res->rhs = st.rhs_evals;
    res->factorizations = st.factorizations + st.newton_factorizations;
    res->newton_factorizations = st.newton_factorizations;
    res->solves = st.solves + st.newton_solves;
    res->newton = st.nonlin_iters;
    res->krylov = st.lin_iters;
    res->err_test_fails = st.err_test_fails;
    res->conv_fails = st.conv_fails;
    res->seconds_solve = st.seconds_solve;
    res->seconds_facet = st.seconds_facet;
    res->seconds_other = res->cpu - st.seconds_solve - st.seconds_facet;
    res->seconds_kin = st.seconds_strain + st.seconds_assembly;
  }
  ldpmp_ts_structure_destroy(&ts);
  vs_rig_destroy(&r);
  return rc;
}

/* max over the hold (1 s .. 1e9 s) of |a - ref| / max |ref| */
static inline double vs_error(const double *a, const double *ref) {
  double e = 0.0, s = 0.0;
  for (int i = VS_ND0; i <= VS_NOUT; i++) {
    e = fmax(e, fabs(a[i] - ref[i]));
    s = fmax(s, fabs(ref[i]));
  }
  return e / s;
}

#endif
