/**
 * @file lattice_eval.c
 * @brief Trial evaluation of the lattice: strains (kinematics), facet
 *        updates in parallel with the requested tangent (the facet law's,
 *        or forward differences on damaged facets), failure collection,
 *        and the serial virtual-work assembly of forces and tangent.
 *        SI units.
 */
#define _POSIX_C_SOURCE 200809L
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "lattice/lattice_impl.h"

static double now_seconds(void) {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
}

static void stats_add(ldpmp_facet_stats *a, const ldpmp_facet_stats *b) {
  a->advances += b->advances;
  a->steps += b->steps;
  a->rhs_evals += b->rhs_evals;
  a->jac_evals += b->jac_evals;
  a->failures += b->failures;
  a->damage_solves += b->damage_solves;
}

/* strains of the facets of element e from u */
static void element_strains(const ldpmp_lattice *L, size_t e, const double *u,
                            double *eps) {
  const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
  size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
  double ev = 0.0;
  if (L->vd) {
    const double *bv = L->elem_bv + 6 * L->elem_node_ptr[e];
    for (size_t a = 0; a < ns; a++) {
      const double *ua = u + 6 * nodes[a];
      for (int d = 0; d < 6; d++) {
        ev += bv[6 * a + d] * ua[d];
      }
    }
    if (L->elem_voff) {
      ev -= (1.0 - L->relax_p) * L->elem_voff[e];
    }
  }
  for (size_t p = L->elem_facet_ptr[e]; p < L->elem_facet_ptr[e + 1]; p++) {
    size_t k = L->elem_facets[p];
    const double *B = L->B + 36 * k;
    const double *ui = u + 6 * nodes[L->facet_li[k]];
    const double *uj = u + 6 * nodes[L->facet_lj[k]];
    double *ek = eps + 4 * k;
    ek[0] = ev;
    for (int r = 0; r < 3; r++) {
      double s = 0.0;
      for (int d = 0; d < 6; d++) {
        s += B[12 * r + d] * ui[d] + B[12 * r + 6 + d] * uj[d];
      }
      ek[1 + r] = s;
    }
  }
}

int ldpmp_lattice_strains(const ldpmp_lattice *lat, const double *u,
                          double *eps) {
  for (size_t e = 0; e < lat->elem_count; e++) {
    element_strains(lat, e, u, eps);
  }
  return LDPMP_SUCCESS;
}

/* Generalised stress s and tangent C = ds/deps for facet k (see header). */
static void facet_generalised(const ldpmp_lattice *L, const double *tan,
                              size_t k, const double *sig, double s[4],
                              double C[16]) {
  static const double zero[4] = {0.0, 0.0, 0.0, 0.0};
  const double *sg = sig ? sig + 4 * k : zero;
  if (L->vd) {
    s[0] = sg[0] - sg[1];
    s[1] = sg[1];
    s[2] = sg[2];
    s[3] = sg[3];
    if (C) {
      const double *T = tan + 16 * k;
      for (int b = 0; b < 4; b++) {
        C[b] = T[b] - T[4 + b];
        C[4 + b] = T[4 + b];
        C[8 + b] = T[8 + b];
        C[12 + b] = T[12 + b];
      }
    }
  } else {
    s[0] = 0.0;
    s[1] = sg[0] + sg[1];
    s[2] = sg[2];
    s[3] = sg[3];
    if (C) {
      const double *T = tan + 16 * k;
      for (int b = 0; b < 4; b++) {
        C[b] = 0.0;
        C[4 + b] = (b == 0) ? 0.0 : T[b] + T[4 + b];
        C[8 + b] = (b == 0) ? 0.0 : T[8 + b];
        C[12 + b] = (b == 0) ? 0.0 : T[12 + b];
      }
    }
  }
}

typedef struct {
  size_t facet;
  int status;
  char message[512];
} facet_failure;

/* forward differences of the facet law on facet k (damaged): overwrite its
   tangent tan_new by (sigma(eps + h e_b) - sigma(eps)) / h */
static int facet_tangent_differenced(ldpmp_lattice *L,
                                     ldpmp_facet_integrator *w, size_t k,
                                     double dt, ldpmp_facet_stats *st) {
  const ldpmp_mesh *M = L->mesh;
  const double *en = L->eps_new + 4 * k;
  double emax = 0.0;
  for (int b = 0; b < 4; b++) {
    emax = fmax(emax, fabs(en[b]));
  }
  double h = 1e-7 * fmax(emax, 1e-6);
  double ep[4], sp[4];
  ldpmp_facet_state tmp;
  double *T = L->tan_new + 16 * k;
  const double *s0 = L->sig_new + 4 * k;
  int rc = LDPMP_SUCCESS;
  for (int b = 0; b < 4 && rc == LDPMP_SUCCESS; b++) {
    memcpy(ep, en, sizeof ep);
    ep[b] += h;
    rc = ldpmp_facet_advance(w, M->facet_length[k], L->eps_old + 4 * k, ep,
                             dt, &L->st_old[k], &tmp, sp, NULL, st);
    for (int a = 0; a < 4; a++) {
      T[4 * a + b] = (sp[a] - s0[a]) / h;
    }
  }
  return rc;
}

/* every facet advanced from its committed state to eps_new, in parallel
   (deterministic per facet); the first failing facet (lowest index) is
   recorded in *fail. With LDPMP_LATTICE_TANGENT_DIFFERENCED (or _SYMMETRISED, which
   the solver symmetrises after the reduction) the damaged facets are
   differenced whether or not the caller assembles a tangent (the facet
   statistics count those advances). */
static void facet_updates(ldpmp_lattice *L, double dt,
                          ldpmp_lattice_tangent_kind tangent, facet_failure *fail) {
  const ldpmp_mesh *M = L->mesh;
  long nf = (long)L->facet_count;
  for (int t = 0; t < L->threads; t++) {
    memset(&L->thread_stats[t], 0, sizeof L->thread_stats[t]);
  }
#ifdef _OPENMP
#pragma omp parallel num_threads(L->threads)
#endif
  {
    int tid = 0;
#ifdef _OPENMP
    tid = omp_get_thread_num();
#endif
    ldpmp_facet_integrator *const *wt = L->work + (size_t)tid * L->mat_count;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (long kk = 0; kk < nf; kk++) {
      size_t k = (size_t)kk;
      if (L->facet_owner && L->facet_owner[k] != L->rank) {
        continue; /* another rank's facet */
      }
      size_t m = lattice_facet_mat(L, k);
      ldpmp_facet_integrator *w = wt[m];
      int rc = ldpmp_facet_advance(
          w, M->facet_length[k], L->eps_old + 4 * k, L->eps_new + 4 * k, dt,
          &L->st_old[k], &L->st_new[k], L->sig_new + 4 * k,
          L->tan_new + 16 * k, &L->thread_stats[tid]);
      if (rc == LDPMP_SUCCESS && tangent != LDPMP_LATTICE_TANGENT_LAW &&
          ldpmp_facet_damage(L->mats + m, &L->st_new[k]) > 0.0) {
        rc = facet_tangent_differenced(L, w, k, dt, &L->thread_stats[tid]);
      }
      int bad = (rc != LDPMP_SUCCESS);
      for (int q = 0; q < 4 && !bad; q++) {
        bad = !isfinite(L->sig_new[4 * k + q]);
      }
      if (bad) {
#ifdef _OPENMP
#pragma omp critical(ldpmp_lattice_fail)
#endif
        {
          if (k < fail->facet) {
            fail->facet = k;
            fail->status = rc ? rc : LDPMP_ENUMERIC;
            snprintf(fail->message, sizeof fail->message, "%s",
                     rc ? ldpmp_error_message() : "non-finite stress");
          }
        }
      }
    }
  }
}

/* the error of the first failing facet, naming it, its nodes and strains */
static int facet_failure_error(const ldpmp_lattice *L,
                               const facet_failure *fail, double dt) {
  const ldpmp_mesh *M = L->mesh;
  const double *e = L->eps_new + 4 * fail->facet;
  return LDPMP_ERROR(
      fail->status,
      "facet %zu (nodes %zu-%zu): %s [eps_V=%.6g eps_N=%.6g eps_M=%.6g "
      "eps_L=%.6g, dt=%g s]",
      fail->facet, M->facet_nodes[2 * fail->facet],
      M->facet_nodes[2 * fail->facet + 1], fail->message, e[0], e[1], e[2],
      e[3], dt);
}

/* serial virtual-work assembly in fixed element order: f_int from the
   facet stresses sig (4 per facet) and, if kvalues is not NULL, the tangent
   values in the CSC pattern (from tan_new) */
/* f_int of facet stresses sig and, if kvalues, the tangent of the facet
 * tangents tan (16 per facet, row = stress component) */
static void assemble(ldpmp_lattice *L, const double *sig, const double *tan,
                     double *f_int, double *kvalues) {
  if (f_int) {
    memset(f_int, 0, L->dof_count * sizeof(double));
  }
  if (kvalues) {
    memset(kvalues, 0, L->nnz * sizeof(double));
  }
  size_t ndmax = 6 * L->max_stencil;
  double *Kl = L->scratch;
  double *fl = Kl + ndmax * ndmax;
  double *H = fl + ndmax;  /* sum_k w C[0][x] B_x (nd) */
  double *H2 = H + ndmax;  /* sum_k w C[x][0] B_x (nd) */
  for (size_t e = 0; e < L->elem_count; e++) {
    if (L->elem_mine && !L->elem_mine[e]) {
      continue; /* assembled by its rank */
    }
    const size_t *nodes = L->elem_nodes + L->elem_node_ptr[e];
    size_t ns = L->elem_node_ptr[e + 1] - L->elem_node_ptr[e];
    size_t nd = 6 * ns;
    memset(fl, 0, nd * sizeof(double));
    if (kvalues) {
      memset(Kl, 0, nd * nd * sizeof(double));
      memset(H, 0, 2 * ndmax * sizeof(double));
    }
    const double *bv = L->vd ? L->elem_bv + 6 * L->elem_node_ptr[e] : NULL;
    double s0sum = 0.0, c00sum = 0.0;
    /* K = sum_k w B_k^T C_k B_k with B_k = [bv; B3_k] and bv shared by the
       element's facets: the bv-bv, bv-B3 and B3-B3 parts are accumulated
       separately (B3_k lives on the 12 DOFs of nodes i, j) */
    for (size_t p = L->elem_facet_ptr[e]; p < L->elem_facet_ptr[e + 1];
         p++) {
      size_t k = L->elem_facets[p];
      double s[4], C[16];
      facet_generalised(L, tan, k, sig, s, kvalues ? C : NULL);
      double w = L->gamma_l[k];
      const double *B = L->B + 36 * k;
      size_t idx[12];
      for (int d = 0; d < 6; d++) {
        idx[d] = 6 * (size_t)L->facet_li[k] + (size_t)d;
        idx[6 + d] = 6 * (size_t)L->facet_lj[k] + (size_t)d;
      }
      s0sum += w * s[0];
      for (int q = 0; q < 12; q++) {
        fl[idx[q]] += w * (s[1] * B[q] + s[2] * B[12 + q] + s[3] * B[24 + q]);
      }
      if (!kvalues) {
        continue;
      }
      c00sum += w * C[0];
      /* CB3 = w Cxx B3 (3 x 12), h = w C0x B3, h2 = w Cx0 B3 */
      double CB3[36];
      for (int a = 0; a < 3; a++) {
        double c1 = w * C[4 * (a + 1) + 1], c2 = w * C[4 * (a + 1) + 2],
               c3 = w * C[4 * (a + 1) + 3];
        for (int q = 0; q < 12; q++) {
          CB3[12 * a + q] = c1 * B[q] + c2 * B[12 + q] + c3 * B[24 + q];
        }
      }
      if (bv) {
        double a1 = w * C[1], a2 = w * C[2], a3 = w * C[3];
        double b1 = w * C[4], b2 = w * C[8], b3 = w * C[12];
        for (int q = 0; q < 12; q++) {
          H[idx[q]] += a1 * B[q] + a2 * B[12 + q] + a3 * B[24 + q];
          H2[idx[q]] += b1 * B[q] + b2 * B[12 + q] + b3 * B[24 + q];
        }
      }
      /* Kl[col q][row r] += sum_a B3[a][r] CB3[a][q] */
      for (int q = 0; q < 12; q++) {
        double *kc = Kl + idx[q] * nd;
        double c0 = CB3[q], c1 = CB3[12 + q], c2 = CB3[24 + q];
        for (int r = 0; r < 12; r++) {
          kc[idx[r]] += B[r] * c0 + B[12 + r] * c1 + B[24 + r] * c2;
        }
      }
    }
    if (bv) {
      for (size_t q = 0; q < nd; q++) {
        fl[q] += s0sum * bv[q];
      }
      if (kvalues) {
        for (size_t q = 0; q < nd; q++) {
          double *kc = Kl + q * nd;
          double cq = c00sum * bv[q] + H[q];
          double bq = bv[q];
          if (cq == 0.0 && bq == 0.0) {
            continue;
          }
          for (size_t r = 0; r < nd; r++) {
            kc[r] += bv[r] * cq + H2[r] * bq;
          }
        }
      }
    }
    /* scatter */
    for (size_t a = 0; a < ns && f_int; a++) {
      double *fa = f_int + 6 * nodes[a];
      for (int d = 0; d < 6; d++) {
        fa[d] += fl[6 * a + (size_t)d];
      }
    }
    if (!kvalues) {
      continue;
    }
    for (size_t b = 0; b < ns; b++) {
      size_t nb = nodes[b];
      int deg = L->adj_ptr[nb + 1] - L->adj_ptr[nb];
      for (size_t a = 0; a < ns; a++) {
        int idx = L->elem_pair
                      ? L->elem_pair[L->elem_pair_ptr[e] + b * ns + a]
                      : find_sorted(L->adj + L->adj_ptr[nb], deg,
                                    (int)nodes[a]);
        for (int c = 0; c < 6; c++) {
          size_t col = 6 * nb + (size_t)c;
          double *dst = kvalues + L->colptr[col] + 6 * idx;
          const double *src = Kl + (6 * b + (size_t)c) * nd + 6 * a;
          for (int r = 0; r < 6; r++) {
            dst[r] += src[r];
          }
        }
      }
    }
  }
}

int ldpmp_lattice_evaluate(ldpmp_lattice *L, const double *u, double dt,
                           ldpmp_lattice_tangent_kind tangent, double *f_int,
                           double *kvalues, ldpmp_lattice_stats *stats) {
  double t0 = now_seconds();
  /* share of the pending eps_V drops (crack exclusion) this step applies */
  L->dt_eval = dt;
  L->relax_p = (L->dt_ref > 0.0 && dt < L->dt_ref) ? dt / L->dt_ref : 1.0;
  /* 1. strains (pure kinematics) */
  ldpmp_lattice_strains(L, u, L->eps_new);
  /* 2. facet updates */
  facet_failure fail = {(size_t)-1, 0, ""};
  facet_updates(L, dt, tangent, &fail);
  double t1 = now_seconds();
  if (stats) {
    memset(stats, 0, sizeof *stats);
    for (int t = 0; t < L->threads; t++) {
      stats_add(&stats->facet, &L->thread_stats[t]);
    }
    stats->facet_seconds = t1 - t0;
  }
  /* 3. failures (on any rank: every rank returns the first one) */
  int rc = fail.status ? facet_failure_error(L, &fail, dt) : LDPMP_SUCCESS;
  if (L->comm) {
    rc = lattice_dist_agree(L, rc);
  }
  if (rc) {
    return rc;
  }
  /* 4. assembly (distributed: the forces summed over ranks, the tangent
     values of this rank's elements) */
  assemble(L, L->sig_new, L->tan_new, f_int, kvalues);
  if (L->comm && (rc = lattice_dist_sum(L, f_int, stats)) != 0) {
    return rc;
  }
  if (stats) {
    stats->assembly_seconds = now_seconds() - t1;
  }
  return LDPMP_SUCCESS;
}

void ldpmp_lattice_assemble_forces(ldpmp_lattice *lat, const double *sigma,
                                   double *f) {
  assemble(lat, sigma, NULL, f, NULL);
}

void ldpmp_lattice_assemble_tangent(ldpmp_lattice *lat, const double *tangent,
                                    double *kvalues) {
  assemble(lat, NULL, tangent, NULL, kvalues);
}

void ldpmp_lattice_set_committed(ldpmp_lattice *L, const double *u,
                                 const ldpmp_facet_state *states) {
  size_t nf = L->facet_count;
  memcpy(L->st_old, states, nf * sizeof(ldpmp_facet_state));
  memcpy(L->st_new, states, nf * sizeof(ldpmp_facet_state));
  ldpmp_lattice_strains(L, u, L->eps_old);
  memcpy(L->eps_new, L->eps_old, 4 * nf * sizeof(double));
  for (size_t k = 0; k < nf; k++) {
    memcpy(L->sig_old + 4 * k, states[k].sigma, 4 * sizeof(double));
  }
  memcpy(L->sig_new, L->sig_old, 4 * nf * sizeof(double));
  memcpy(L->u_old, u, L->dof_count * sizeof(double));
  L->gathered = 1; /* the same state on every rank */
}
