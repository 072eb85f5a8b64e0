/* The structure-level CVODE integrator (include/ldpmp/ts_structure.h)
 * against references it does not compute itself:
 *  1. closed form: a lattice with ONE free DOF (every other node DOF held
 *     at zero) under a force ramped in 1 ms and held to 1e6 s, one linear
 *     Maxwell unit plus the long-term unit. Every facet strain is
 *     proportional to that DOF q (eps_k = q c_k, c_k from
 *     ldpmp_lattice_strains of a unit displacement), so with
 *     K0 = sum w (E_V v^2 + E_long |d|^2), A = sum w |d|^2 (w = Gamma l,
 *     d = (n - v, m, l) the deviatoric part of c) equilibrium is
 *     F(t) = K0 q + A z with dz/dt = E_1 dq/dt - z/theta, i.e.
 *     z' = (E_1 F'/K0 - z/theta)/c, c = 1 + E_1 A/K0: closed form.
 *     At rtol 1e-5 and 1e-8: the error at every output time tracks rtol.
 *  2. creep of a cube between bonded platens under a constant force, the
 *     shared three-unit linear chain: against the grid scheme (the paper's
 *     explicit update) on nested geometric grids of 50 and 100 steps,
 *     Richardson-extrapolated (second order); the structure run must agree
 *     within 10 rtol plus the reference's own error estimate.
 *  3. the same with the Eyring shift (sigma_D0 = 2 MPa at ~10 MPa of
 *     deviatoric stress): the grid scheme is first order there; 100 and
 *     200 steps, extrapolated; a control shows the shift matters.
 *  4. relaxation under a held platen displacement (prescribed DOF): the
 *     reaction force against the grid scheme, extrapolated.
 *  5. with fracture on and a strength below the creep stresses, the run
 *     stops with LDPMP_EFAILED naming the facet instead of going on.
 *  6. the Eyring chain on verification study 12's cube (stresses
 *     redistributing under shift factors of 0.1-0.5) at rtol 1e-3 and
 *     1e-4: no cascade of Newton convergence failures, and the looser
 *     tolerance takes fewer steps (with the Jacobian re-used over CVODE's
 *     default 51 steps: 38 failures and 316 steps at 1e-3, 256 at 1e-4). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime in vstructure.h */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/lattice.h"
#include "ldpmp/solver.h"
#include "ldpmp/ts_structure.h"
#include "mesh_util.h"
#include "platen_rig.h"
#include "tap.h"
#include "../verification/common/vstructure.h"

/* ------------------------------------------------------ 1. closed form */

/* nonzero: Newton-Krylov (SPGMR) instead of the direct Newton solver */
static int g_krylov = 0;

static void one_unit_material(ldpmp_material *m) {
  ldpmp_material_defaults(m);
  m->E = 3.0e9;
  m->nu = 0.3;
  m->chain_count = 1;
  m->chain[0].E_mu = 1.2e9;
  m->chain[0].theta_mu = 100.0;
  const char *bad;
  ldpmp_material_finalize(m, &bad);
}

/* q(t) of the header, force ramp F t/tr to tr, then held */
static double closed_q(double t, double F, double tr, double K0, double A,
                       double E1, double theta) {
  double c = 1.0 + E1 * A / K0, tau = c * theta;
  double alpha = E1 * F / (K0 * tr * c);
  double z, Ft;
  if (t <= tr) {
    z = alpha * tau * (-expm1(-t / tau));
    Ft = F * t / tr;
  } else {
    z = alpha * tau * (-expm1(-tr / tau)) * exp(-(t - tr) / tau);
    Ft = F;
  }
  return (Ft - A * z) / K0;
}

static double test_closed(const ldpmp_mesh *M, double rtol, long *steps) {
  ldpmp_material mat;
  one_unit_material(&mat);
  ldpmp_lattice_options lo;
  ldpmp_lattice_options_defaults(&lo);
  ldpmp_lattice *L = NULL;
  ldpmp_bc *bc = NULL;
  ldpmp_solver *S = NULL;
  ldpmp_ts_structure *ts = NULL;
  double worst = -1.0;
  /* the node nearest the centre carries the free DOF */
  size_t a0 = 0;
  double best = INFINITY;
  for (size_t a = 0; a < M->node_count; a++) {
    double d2 = 0.0;
    for (int i = 0; i < 3; i++) {
      double x = M->node_x[3 * a + i] - 0.5 * M->specimen.size[i];
      d2 += x * x;
    }
    if (d2 < best) {
      best = d2;
      a0 = a;
    }
  }
  size_t *others = malloc(M->node_count * sizeof(size_t));
  size_t no = 0;
  for (size_t a = 0; a < M->node_count; a++) {
    if (a != a0) {
      others[no++] = a;
    }
  }
  ldpmp_loading ld;
  memset(&ld, 0, sizeof ld);
  const double F = 50.0, tr = 1e-3;
  ld.segment_count = 2;
  ld.segment[0] = (ldpmp_segment){tr, 4, 1.0};
  ld.segment[1] = (ldpmp_segment){1.0e6 - tr, 60, 1.3};
  ld.channel_count = 1;
  ld.channel_force[0] = 1;
  ld.channel_value[0][0] = F;
  ld.channel_value[0][1] = F;
  int rc = ldpmp_lattice_create(M, &mat, &lo, &L);
  if (!rc) {
    rc = ldpmp_bc_create(M, &bc);
  }
  if (!rc) {
    rc = ldpmp_bc_fix(bc, others, no, 0x3f);
  }
  if (!rc) {
    rc = ldpmp_bc_fix(bc, &a0, 1, 0x3b);
  }
  if (!rc) {
    rc = ldpmp_bc_set(bc, 6 * a0 + 2, LDPMP_DOF_FORCE, 0, 1.0);
  }
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  if (!rc) {
    rc = ldpmp_solver_create(L, bc, &ld, &so, &S);
  }
  ldpmp_ts_structure_options to;
  ldpmp_ts_structure_options_defaults(&to);
  to.rtol = rtol;
  to.krylov = g_krylov;
  if (!rc) {
    rc = ldpmp_ts_structure_create(S, &to, &ts);
  }
  /* K0 and A from the strains of a unit displacement of the DOF */
  size_t nd = ldpmp_lattice_dof_count(L ? L : NULL);
  double *u1 = calloc(nd, sizeof(double));
  double *eps = malloc(4 * M->facet_count * sizeof(double));
  double K0 = 0.0, A = 0.0;
  if (!rc) {
    u1[6 * a0 + 2] = 1.0;
    ldpmp_lattice_strains(L, u1, eps);
    for (size_t k = 0; k < M->facet_count; k++) {
      double w = M->facet_proj_area[k] * M->facet_length[k];
      const double *e = eps + 4 * k;
      double d2 = (e[1] - e[0]) * (e[1] - e[0]) + e[2] * e[2] + e[3] * e[3];
      K0 += w * (mat.E_V * e[0] * e[0] + mat.E_long_eff * d2);
      A += w * d2;
    }
    worst = 0.0;
    double qmax = 0.0;
    long n = ldpmp_loading_step_count(&ld);
    for (long i = 1; i <= n && !rc; i++) {
      double t = ldpmp_loading_time(&ld, i);
      rc = ldpmp_ts_structure_advance(ts, t, NULL);
      if (rc) {
        break;
      }
      double q = ldpmp_solver_displacement(S)[6 * a0 + 2];
      double qc = closed_q(t, F, tr, K0, A, mat.chain[0].E_mu,
                           mat.chain[0].theta_mu);
      qmax = fmax(qmax, fabs(qc));
      worst = fmax(worst, fabs(q - qc));
    }
    worst /= qmax;
    ldpmp_ts_structure_stats st;
    ldpmp_ts_structure_get_stats(ts, &st);
    *steps = st.steps;
    double q0 = closed_q(tr, F, tr, K0, A, mat.chain[0].E_mu,
                         mat.chain[0].theta_mu);
    printf("# closed form: q grows x%.3f from the ramp end to 1e6 s; rtol "
           "%.0e: %ld steps, %ld RHS, %ld lin. iters, error %.3g\n",
           qmax / q0, rtol, st.steps, st.rhs_evals, st.lin_iters, worst);
  }
  if (rc) {
    printf("# closed form: %s\n", ldpmp_error_message());
    worst = -1.0;
  }
  free(u1);
  free(eps);
  free(others);
  ldpmp_ts_structure_destroy(&ts);
  ldpmp_solver_destroy(&S);
  ldpmp_bc_destroy(&bc);
  ldpmp_lattice_destroy(&L);
  return worst;
}

/* ------------------------------------------- 2-5. platens, grid scheme */

typedef test_platen_rig rig;

static int rig_create(const ldpmp_mesh *M, const ldpmp_material *mat,
                      const ldpmp_loading *ld, int force, rig *r) {
  ldpmp_solver_options so;
  ldpmp_solver_options_defaults(&so);
  so.rtol_force = 1e-11;
  return test_platen_rig_create(
      M, mat, ld, NULL, force ? LDPMP_BC_DOF_FORCE : LDPMP_BC_DOF_PRESCRIBED,
      &so, r);
}

/* ramp in 1 s (n/25 steps), hold to 1e6 s (n steps, growth g) */
static void creep_loading(ldpmp_loading *ld, int force, double value,
                          long n, double g) {
  memset(ld, 0, sizeof *ld);
  ld->segment_count = 2;
  ld->segment[0] = (ldpmp_segment){1.0, n / 25, 1.0};
  ld->segment[1] = (ldpmp_segment){1.0e6 - 1.0, n, g};
  ld->channel_count = 1;
  ld->channel_force[0] = force;
  ld->channel_value[0][0] = value;
  ld->channel_value[0][1] = value;
}

/* the response (displacement under force, force under displacement) at
 * every step of the grid (out, n + 5 values incl. t = 0) */
static int run_grid(const ldpmp_mesh *M, const ldpmp_material *mat,
                    int force, double value, long n, double g, double *out) {
  ldpmp_loading ld;
  creep_loading(&ld, force, value, n, g);
  rig r;
  int rc = rig_create(M, mat, &ld, force, &r);
  long ns = ldpmp_loading_step_count(&ld);
  out[0] = 0.0;
  for (long i = 1; i <= ns && !rc; i++) {
    ldpmp_solve_stats ss;
    memset(&ss, 0, sizeof ss);
    double t0 = ldpmp_loading_time(&ld, i - 1), t1 = ldpmp_loading_time(&ld, i);
    rc = ldpmp_solver_solve(r.S, t0, t1, &ss);
    if (rc) {
      break;
    }
    ldpmp_solver_accept(r.S, t1);
    out[i] = force ? ldpmp_solver_ext_values(r.S)[r.dof]
                   : ldpmp_solver_ext_forces(r.S)[r.dof];
  }
  if (rc) {
    printf("# grid: %s\n", ldpmp_error_message());
  }
  test_platen_rig_destroy(&r);
  return rc;
}

static int run_structure(const ldpmp_mesh *M, const ldpmp_material *mat,
                         int force, double value, long n, double g,
                         double rtol, double *out,
                         ldpmp_ts_structure_stats *st) {
  ldpmp_loading ld;
  creep_loading(&ld, force, value, n, g);
  rig r;
  int rc = rig_create(M, mat, &ld, force, &r);
  ldpmp_ts_structure *ts = NULL;
  ldpmp_ts_structure_options to;
  ldpmp_ts_structure_options_defaults(&to);
  to.rtol = rtol;
  to.krylov = g_krylov;
  if (!rc) {
    rc = ldpmp_ts_structure_create(r.S, &to, &ts);
  }
  long ns = ldpmp_loading_step_count(&ld);
  out[0] = 0.0;
  for (long i = 1; i <= ns && !rc; i++) {
    rc = ldpmp_ts_structure_advance(ts, ldpmp_loading_time(&ld, i), NULL);
    out[i] = force ? ldpmp_solver_ext_values(r.S)[r.dof]
                   : ldpmp_solver_ext_forces(r.S)[r.dof];
  }
  if (!rc && st) {
    ldpmp_ts_structure_get_stats(ts, st);
  }
  ldpmp_ts_structure_destroy(&ts);
  test_platen_rig_destroy(&r);
  return rc;
}

/* structure run (outputs on the n-step grid) against the Richardson
 * extrapolation of grid runs with n and 2n steps (growth g and sqrt g:
 * nested), order p; returns the max error and the reference's estimated
 * error (|fine - extrapolated|), both relative to max |response| */
static int compare(const ldpmp_mesh *M, const ldpmp_material *mat, int force,
                   double value, long n, double g, int p, double rtol,
                   double *err, double *ref_err, double *growth,
                   ldpmp_ts_structure_stats *st) {
  long ns = n + n / 25;
  double *c = calloc((size_t)ns + 1, sizeof(double));
  double *f = calloc((size_t)(2 * ns) + 1, sizeof(double));
  double *s = calloc((size_t)ns + 1, sizeof(double));
  int rc = run_grid(M, mat, force, value, n, g, c);
  if (!rc) {
    rc = run_grid(M, mat, force, value, 2 * n, sqrt(g), f);
  }
  if (!rc) {
    rc = run_structure(M, mat, force, value, n, g, rtol, s, st);
    if (rc) {
      printf("# structure: %s\n", ldpmp_error_message());
    }
  }
  if (!rc) {
    double scale = 0.0, e = 0.0, re = 0.0, q = (double)(1 << p);
    for (long i = 1; i <= ns; i++) {
      /* the fine grid halves every step of the coarse one (nested) */
      double fine = f[2 * i];
      double ref = (q * fine - c[i]) / (q - 1.0);
      scale = fmax(scale, fabs(ref));
      e = fmax(e, fabs(s[i] - ref));
      re = fmax(re, fabs(fine - ref));
    }
    *err = e / scale;
    *ref_err = re / scale;
    *growth = s[ns] / s[n / 25];
  }
  free(c);
  free(f);
  free(s);
  return rc;
}

int main(void) {
  tap_plan(12);
  ldpmp_mesh *M = test_box_mesh(0.006, 0.006, 0.0072, 2.5e-3, 5);
  if (!tap_ok(M != NULL, "mesh")) {
    return tap_done();
  }
  printf("# mesh: %zu nodes, %zu facets\n", M->node_count, M->facet_count);
  /* 1. closed form, two tolerances */
  long st5 = 0, st8 = 0;
  double e5 = test_closed(M, 1e-5, &st5);
  double e8 = test_closed(M, 1e-8, &st8);
  tap_ok(e5 >= 0.0 && e5 <= 10.0 * 1e-5,
         "closed form, one free DOF, rtol 1e-5: max error over 64 output "
         "times %.3g of the displacement (tolerance 10 rtol), %ld steps",
         e5, st5);
  tap_ok(e8 >= 0.0 && e8 <= 10.0 * 1e-8 && e8 < 0.01 * e5,
         "closed form, rtol 1e-8: error %.3g (tolerance 10 rtol, and below "
         "1/100 of the rtol 1e-5 error), %ld steps", e8, st8);

  ldpmp_material lin;
  test_chain_material(&lin, 0.3);
  double err, rerr, growth;
  ldpmp_ts_structure_stats st;
  /* 2. linear creep under force: 2nd-order grid reference */
  int rc = compare(M, &lin, 1, 300.0, 50, 1.25, 2, 1e-6, &err, &rerr,
                   &growth, &st);
  tap_ok(rc == 0 && err <= 10.0 * 1e-6 + rerr && growth > 1.5,
         "linear chain, creep under 300 N: structure (rtol 1e-6, %ld steps, "
         "%ld RHS) vs extrapolated grid (50/100 steps): max error %.3g "
         "(reference error %.2g, tolerance 10 rtol + that); displacement "
         "grows x%.3f", st.steps, st.rhs_evals, err, rerr, growth);
  tap_ok(rc == 0 && st.factorizations == 1 && st.reinits == 1 &&
             st.newton_factorizations >= 1 &&
             st.newton_factorizations < st.steps &&
             st.newton_solves >= st.steps / 2 &&
             st.newton_solves <= st.nonlin_iters && st.lin_iters == 0,
         "one factorisation of the glassy stiffness for the whole run (%ld), "
         "one re-initialisation at the end of the ramp (%ld); direct Newton: "
         "%ld factorisations of the Newton matrix over %ld steps, at most one "
         "solve per Newton iteration (%ld of %ld; CVODE skips the solve of "
         "a residual already below its tolerance), no Krylov iteration "
         "(%ld)",
         st.factorizations, st.reinits, st.newton_factorizations, st.steps,
         st.newton_solves, st.nonlin_iters, st.lin_iters);
  /* 2b. the same with Newton-Krylov (SPGMR, facet-local preconditioner) */
  g_krylov = 1;
  rc = compare(M, &lin, 1, 300.0, 50, 1.25, 2, 1e-6, &err, &rerr, &growth,
               &st);
  g_krylov = 0;
  tap_ok(rc == 0 && err <= 10.0 * 1e-6 + rerr && st.lin_iters > 0,
         "Newton-Krylov (krylov = 1): max error %.3g against the same "
         "extrapolated grid (tolerance 10 rtol + %.2g), %ld steps, %ld "
         "Krylov iterations", err, rerr, st.steps, st.lin_iters);
  /* 2c. the tangent assembly of given facet tangents (the direct Newton
     matrix's) is the lattice evaluation's: the glassy tangent of the facet
     law at dt = 0 on the virgin lattice against E_V, E_D written out */
  {
    ldpmp_lattice_options lo;
    ldpmp_lattice_options_defaults(&lo);
    lo.threads = 1;
    ldpmp_lattice *lat = NULL;
    int rl = ldpmp_lattice_create(M, &lin, &lo, &lat);
    size_t n = 0;
    const int *cp = NULL, *ri = NULL;
    double worst = -1.0, kmax = 0.0;
    if (rl == 0) {
      ldpmp_lattice_pattern(lat, &n, &cp, &ri);
      size_t nnz = (size_t)cp[n], nf = M->facet_count;
      double *u = calloc(n + 1, sizeof(double));
      double *f = calloc(n + 1, sizeof(double));
      double *k1 = calloc(nnz + 1, sizeof(double));
      double *k2 = calloc(nnz + 1, sizeof(double));
      double *T = calloc(16 * nf + 1, sizeof(double));
      for (size_t k = 0; k < nf; k++) {
        double *t = T + 16 * k;
        t[0] = lin.E_V;
        for (int r = 1; r < 4; r++) {
          t[4 * r + r] = lin.E_D;
        }
        t[4] = -lin.E_D; /* sigma_ND = E_D (eps_N - eps_V) */
      }
      rl = ldpmp_lattice_evaluate(lat, u, 0.0, LDPMP_LATTICE_TANGENT_LAW, f,
                                  k1, NULL);
      ldpmp_lattice_assemble_tangent(lat, T, k2);
      worst = 0.0;
      for (size_t q = 0; q < nnz; q++) {
        kmax = fmax(kmax, fabs(k1[q]));
        worst = fmax(worst, fabs(k1[q] - k2[q]));
      }
      free(u);
      free(f);
      free(k1);
      free(k2);
      free(T);
    }
    ldpmp_lattice_destroy(&lat);
    tap_ok(rl == 0 && worst >= 0.0 && worst <= 1e-12 * kmax && kmax > 0.0,
           "ldpmp_lattice_assemble_tangent of the glassy facet tangent "
           "equals the lattice evaluation's tangent at dt = 0: max "
           "difference %.3g of %.3g", worst, kmax);
  }
  /* 3. Eyring chain: the grid scheme is first order */
  ldpmp_material ey = lin;
  ey.finalized = 0;
  ey.sigma_D0 = 2.0e6;
  const char *bad;
  ldpmp_material_finalize(&ey, &bad);
  rc = compare(M, &ey, 1, 900.0, 100, 1.12, 1, 1e-6, &err, &rerr,
               &growth, &st);
  tap_ok(rc == 0 && err <= 10.0 * 1e-6 + rerr && growth > 1.5,
         "Eyring chain (sigma_D0 2 MPa), creep under 900 N: structure (rtol "
         "1e-6, %ld steps) vs extrapolated grid (100/200, first order): max "
         "error %.3g (reference error %.2g); displacement grows x%.3f",
         st.steps, err, rerr, growth);
  /* a control: the linear chain's structure run at the same force must
     differ from the Eyring one by much more than the error bound above
     (the shift matters here) */
  {
    long n = 100;
    double *c = calloc((size_t)n + n / 25 + 1, sizeof(double));
    double *s = calloc((size_t)n + n / 25 + 1, sizeof(double));
    int r1 = run_structure(M, &ey, 1, 900.0, n, 1.12, 1e-5, c, NULL);
    int r2 = run_structure(M, &lin, 1, 900.0, n, 1.12, 1e-5, s, NULL);
    double d = 0.0, sc = 0.0;
    for (long i = 1; i <= n + n / 25; i++) {
      d = fmax(d, fabs(c[i] - s[i]));
      sc = fmax(sc, fabs(c[i]));
    }
    tap_ok(r1 == 0 && r2 == 0 && d > 10.0 * (10.0 * 1e-6 + rerr) * sc,
           "control: at 900 N the Eyring and linear responses differ by "
           "%.3g, so the comparison above can fail", d / sc);
    free(c);
    free(s);
  }
  /* 4. relaxation under a held displacement: the reaction */
  rc = compare(M, &lin, 0, 2.0e-5, 50, 1.25, 2, 1e-6, &err, &rerr, &growth,
               &st);
  tap_ok(rc == 0 && err <= 10.0 * 1e-6 + rerr && growth < 0.8,
         "linear chain, relaxation at 20 um: reaction vs extrapolated grid: "
         "max error %.3g (reference error %.2g); force relaxes to x%.3f",
         err, rerr, growth);
  /* 5. out of range: fracture with f_t below the creep stress */
  {
    ldpmp_material fr = lin;
    fr.finalized = 0;
    fr.fracture = 1;
    fr.f_t = 1.0e6;
    fr.f_s = 2.0e6;
    ldpmp_material_finalize(&fr, &bad);
    double *s = calloc(200, sizeof(double));
    ldpmp_ts_structure_stats dummy;
    rc = run_structure(M, &fr, 1, 900.0, 60, 1.2, 1e-6, s, &dummy);
    const char *msg = ldpmp_error_message();
    tap_ok(rc == LDPMP_EFAILED && strstr(msg, "facet") != NULL &&
               strstr(msg, "boundary") != NULL,
           "fracture boundary reached: the run stops (rc %d: %.160s)", rc,
           msg);
    free(s);
  }
  /* 6. Eyring on study 12's cube: step counts follow the tolerance */
  {
    ldpmp_mesh *V = vs_mesh();
    ldpmp_material vm;
    vs_material(&vm, 1);
    vs_result r3, r4;
    memset(&r3, 0, sizeof r3);
    memset(&r4, 0, sizeof r4);
    int c3 = V ? vs_run_structure(V, &vm, 1e-3, &r3) : 1;
    int c4 = V ? vs_run_structure(V, &vm, 1e-4, &r4) : 1;
    tap_ok(c3 == 0 && c4 == 0 && r3.conv_fails <= 2 && r4.conv_fails <= 2 &&
               r3.steps < r4.steps,
           "Eyring chain, study 12's cube: rtol 1e-3 %ld steps, %ld Newton "
           "convergence failures; rtol 1e-4 %ld steps, %ld failures (at "
           "most 2 each, fewer steps at the looser tolerance)",
           r3.steps, r3.conv_fails, r4.steps, r4.conv_fails);
    ldpmp_mesh_destroy(&V);
  }
  ldpmp_mesh_destroy(&M);
  return tap_done();
}
