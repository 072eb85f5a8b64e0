/**
 * @file solver.c
 * @brief Boundary conditions (supports, rigid platens), loading grid,
 *        reduction to the free DOFs, Newton with line search, held tangents
 *        and step cutting. SI units.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver_impl.h"

/* ================================================================ bc */

int ldpmp_bc_create(const ldpmp_mesh *mesh, ldpmp_bc **out) {
  *out = NULL;
  ldpmp_bc *bc = calloc(1, sizeof *bc);
  if (!bc) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "bc: out of memory");
  }
  bc->mesh = mesh;
  bc->node_count = mesh->node_count;
  size_t nd = 6 * mesh->node_count;
  bc->ext_cap = nd + 6 * 16;
  bc->kind = calloc(bc->ext_cap, sizeof(int));
  bc->channel = malloc(bc->ext_cap * sizeof(int));
  bc->scale = calloc(bc->ext_cap, sizeof(double));
  bc->slave_of = malloc(nd * sizeof(int));
  if (!bc->kind || !bc->channel || !bc->scale || !bc->slave_of) {
    ldpmp_bc_destroy(&bc);
    return LDPMP_ERROR(LDPMP_ENOMEM, "bc: out of memory");
  }
  for (size_t e = 0; e < bc->ext_cap; e++) {
    bc->channel[e] = -1;
  }
  for (size_t d = 0; d < nd; d++) {
    bc->slave_of[d] = -1;
  }
  *out = bc;
  return LDPMP_SUCCESS;
}

void ldpmp_bc_destroy(ldpmp_bc **pbc) {
  if (!pbc || !*pbc) {
    return;
  }
  ldpmp_bc *bc = *pbc;
  for (size_t p = 0; p < bc->platen_count; p++) {
    free(bc->platen[p].nodes);
  }
  free(bc->platen);
  free(bc->kind);
  free(bc->channel);
  free(bc->scale);
  free(bc->slave_of);
  free(bc);
  *pbc = NULL;
}

static const char *const comp_name[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

int ldpmp_bc_fix(ldpmp_bc *bc, const size_t *nodes, size_t count,
                 unsigned comp_mask) {
  for (size_t q = 0; q < count; q++) {
    size_t a = nodes[q];
    if (a >= bc->node_count) {
      return LDPMP_ERROR(LDPMP_EINVAL, "bc: node %zu out of range", a);
    }
    for (int c = 0; c < 6; c++) {
      if (!(comp_mask & (1u << c))) {
        continue;
      }
      size_t d = 6 * a + (size_t)c;
      if (bc->slave_of[d] >= 0) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "bc: %s of node %zu is both supported and tied to "
                           "platen %d",
                           comp_name[c], a, bc->slave_of[d]);
      }
      bc->kind[d] = LDPMP_DOF_PRESCRIBED;
      bc->channel[d] = -1;
      bc->scale[d] = 0.0;
    }
  }
  return LDPMP_SUCCESS;
}

int ldpmp_bc_add_platen(ldpmp_bc *bc, const size_t *nodes, size_t count,
                        ldpmp_contact contact, int normal_axis, int *platen) {
  if (count == 0) {
    return LDPMP_ERROR(LDPMP_EINVAL, "bc: a platen needs at least one node");
  }
  if (normal_axis < 0 || normal_axis > 2) {
    return LDPMP_ERROR(LDPMP_EINVAL, "bc: platen normal axis %d", normal_axis);
  }
  if (bc->platen_count == 16) {
    return LDPMP_ERROR(LDPMP_EINVAL, "bc: at most 16 platens");
  }
  if (bc->platen_count == bc->platen_cap) {
    size_t cap = bc->platen_cap ? 2 * bc->platen_cap : 4;
    ldpmp_platen *np = realloc(bc->platen, cap * sizeof *np);
    if (!np) {
      return LDPMP_ERROR(LDPMP_ENOMEM, "bc: out of memory");
    }
    bc->platen = np;
    bc->platen_cap = cap;
  }
  int p = (int)bc->platen_count;
  ldpmp_platen *P = &bc->platen[p];
  memset(P, 0, sizeof *P);
  P->nodes = malloc(count * sizeof(size_t));
  if (!P->nodes) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "bc: out of memory");
  }
  memcpy(P->nodes, nodes, count * sizeof(size_t));
  P->count = count;
  P->contact = contact;
  P->normal_axis = normal_axis;
  for (size_t q = 0; q < count; q++) {
    size_t a = nodes[q];
    if (a >= bc->node_count) {
      return LDPMP_ERROR(LDPMP_EINVAL, "bc: node %zu out of range", a);
    }
    for (int c = 0; c < 3; c++) {
      P->x[c] += bc->mesh->node_x[3 * a + c] / (double)count;
    }
    for (int c = 0; c < 6; c++) {
      int tied = (contact == LDPMP_CONTACT_BONDED) || c == normal_axis;
      if (!tied) {
        continue;
      }
      size_t d = 6 * a + (size_t)c;
      if (bc->kind[d] == LDPMP_DOF_PRESCRIBED) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "bc: %s of node %zu is both supported and tied to "
                           "platen %d",
                           comp_name[c], a, p);
      }
      if (bc->slave_of[d] >= 0) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "bc: %s of node %zu is tied to platens %d and %d",
                           comp_name[c], a, bc->slave_of[d], p);
      }
      bc->slave_of[d] = p;
      bc->kind[d] = LDPMP_DOF_SLAVE;
    }
  }
  size_t base = 6 * bc->node_count + 6 * (size_t)p;
  for (int c = 0; c < 6; c++) {
    bc->kind[base + (size_t)c] = LDPMP_DOF_PRESCRIBED;
    bc->channel[base + (size_t)c] = -1;
    bc->scale[base + (size_t)c] = 0.0;
  }
  bc->platen_count++;
  *platen = p;
  return LDPMP_SUCCESS;
}

size_t ldpmp_bc_platen_dof(const ldpmp_bc *bc, int platen, int c) {
  return 6 * bc->node_count + 6 * (size_t)platen + (size_t)c;
}

size_t ldpmp_bc_ext_count(const ldpmp_bc *bc) {
  return 6 * bc->node_count + 6 * bc->platen_count;
}

int ldpmp_bc_set(ldpmp_bc *bc, size_t e, ldpmp_dof_kind kind, int channel,
                 double scale) {
  if (e >= ldpmp_bc_ext_count(bc)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "bc: extended DOF %zu out of range", e);
  }
  if (e < 6 * bc->node_count && bc->kind[e] == LDPMP_DOF_SLAVE) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "bc: DOF %zu is tied to a platen; load the platen", e);
  }
  bc->kind[e] = (int)kind;
  bc->channel[e] = channel;
  bc->scale[e] = scale;
  return LDPMP_SUCCESS;
}

/* mode m (0..5) value at an extended DOF; rotations scaled by 1/Lc */
static double rigid_mode_value(const ldpmp_bc *bc, const double x0[3],
                               double Lc, int m, size_t e) {
  const double *x;
  int c;
  if (e < 6 * bc->node_count) {
    x = bc->mesh->node_x + 3 * (e / 6);
    c = (int)(e % 6);
  } else {
    size_t p = (e - 6 * bc->node_count) / 6;
    x = bc->platen[p].x;
    c = (int)((e - 6 * bc->node_count) % 6);
  }
  if (m < 3) {
    return c == m ? 1.0 : 0.0;
  }
  int ax = m - 3;
  if (c >= 3) {
    return (c - 3 == ax) ? 1.0 / Lc : 0.0;
  }
  double w[3] = {0, 0, 0}, r[3], u[3];
  w[ax] = 1.0 / Lc;
  ldpmp_vec3_sub(x, x0, r);
  ldpmp_vec3_cross(w, r, u);
  return u[c];
}

/* symmetric 6x6 Jacobi eigen-decomposition (A destroyed, V columns) */
static void jacobi6(double A[36], double V[36], double ev[6]) {
  for (int i = 0; i < 36; i++) {
    V[i] = (i % 7 == 0) ? 1.0 : 0.0;
  }
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = 0.0;
    for (int p = 0; p < 6; p++) {
      for (int q = p + 1; q < 6; q++) {
        off += A[6 * p + q] * A[6 * p + q];
      }
    }
    if (off < 1e-30) {
      break;
    }
    for (int p = 0; p < 6; p++) {
      for (int q = p + 1; q < 6; q++) {
        double apq = A[6 * p + q];
        if (fabs(apq) < 1e-300) {
          continue;
        }
        double theta = (A[6 * q + q] - A[6 * p + p]) / (2.0 * apq);
        double t = (theta >= 0 ? 1.0 : -1.0) /
                   (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 6; k++) {
          double akp = A[6 * k + p], akq = A[6 * k + q];
          A[6 * k + p] = c * akp - s * akq;
          A[6 * k + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 6; k++) {
          double apk = A[6 * p + k], aqk = A[6 * q + k];
          A[6 * p + k] = c * apk - s * aqk;
          A[6 * q + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 6; k++) {
          double vkp = V[6 * k + p], vkq = V[6 * k + q];
          V[6 * k + p] = c * vkp - s * vkq;
          V[6 * k + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < 6; i++) {
    ev[i] = A[7 * i];
  }
}

int ldpmp_bc_free_rigid_modes(const ldpmp_bc *bc, char *buf, size_t size) {
  const ldpmp_mesh *M = bc->mesh;
  double x0[3] = {0, 0, 0}, lo[3] = {INFINITY, INFINITY, INFINITY},
         hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t a = 0; a < M->node_count; a++) {
    for (int c = 0; c < 3; c++) {
      double xc = M->node_x[3 * a + c];
      x0[c] += xc / (double)M->node_count;
      lo[c] = fmin(lo[c], xc);
      hi[c] = fmax(hi[c], xc);
    }
  }
  double Lc = fmax(fmax(hi[0] - lo[0], hi[1] - lo[1]), hi[2] - lo[2]);
  if (!(Lc > 0)) {
    Lc = 1.0;
  }
  /* master DOFs that no node depends on do not constrain anything */
  size_t np = bc->platen_count;
  int dependents[16 * 6];
  memset(dependents, 0, sizeof dependents);
  for (size_t p = 0; p < np; p++) {
    const ldpmp_platen *P = &bc->platen[p];
    for (int c = 0; c < 6; c++) {
      int tied = (P->contact == LDPMP_CONTACT_BONDED) || c == P->normal_axis;
      if (!tied) {
        continue;
      }
      dependents[6 * p + (size_t)c] += (int)P->count;
      if (c < 3) { /* theta x r terms */
        dependents[6 * p + 3 + (size_t)((c + 1) % 3)] += (int)P->count;
        dependents[6 * p + 3 + (size_t)((c + 2) % 3)] += (int)P->count;
      }
    }
  }
  double A[36];
  memset(A, 0, sizeof A);
  size_t ne = ldpmp_bc_ext_count(bc);
  for (size_t e = 0; e < ne; e++) {
    if (bc->kind[e] != LDPMP_DOF_PRESCRIBED) {
      continue;
    }
    if (e >= 6 * bc->node_count && !dependents[e - 6 * bc->node_count]) {
      continue;
    }
    double r[6];
    for (int m = 0; m < 6; m++) {
      r[m] = rigid_mode_value(bc, x0, Lc, m, e);
    }
    for (int i = 0; i < 6; i++) {
      for (int j = 0; j < 6; j++) {
        A[6 * i + j] += r[i] * r[j];
      }
    }
  }
  double V[36], ev[6];
  jacobi6(A, V, ev);
  int nfree = 0;
  size_t used = 0;
  if (size) {
    buf[0] = '\0';
  }
  static const char *const names[6] = {"translation x", "translation y",
                                       "translation z", "rotation about x",
                                       "rotation about y", "rotation about z"};
  for (int i = 0; i < 6; i++) {
    if (ev[i] > 1e-9) {
      continue;
    }
    nfree++;
    char part[256];
    size_t pl = 0;
    part[0] = '\0';
    for (int m = 0; m < 6; m++) {
      double vm = V[6 * m + i];
      if (fabs(vm) > 0.05) {
        pl += (size_t)snprintf(part + pl, sizeof part - pl, "%s%.2f %s",
                               pl ? " + " : "", vm, names[m]);
        if (pl >= sizeof part) {
          break;
        }
      }
    }
    if (used < size) {
      used += (size_t)snprintf(buf + used, size - used, "%s[%s]",
                               nfree > 1 ? "; " : "", part);
    }
  }
  if (nfree && used < size) {
    snprintf(buf + used, size - used,
             " (rotations about the node centroid %.4g, %.4g, %.4g m)", x0[0],
             x0[1], x0[2]);
  }
  return nfree;
}

/* ============================================================ loading */

long ldpmp_loading_step_count(const ldpmp_loading *ld) {
  long n = 0;
  for (size_t s = 0; s < ld->segment_count; s++) {
    n += ld->segment[s].steps;
  }
  return n;
}

double ldpmp_loading_time(const ldpmp_loading *ld, long step) {
  double t = 0.0;
  long k = 0;
  for (size_t s = 0; s < ld->segment_count; s++) {
    const ldpmp_segment *S = &ld->segment[s];
    double g = S->growth > 0 ? S->growth : 1.0;
    double dt0 = (fabs(g - 1.0) < 1e-12)
                     ? S->duration / (double)S->steps
                     : S->duration * (g - 1.0) / (pow(g, (double)S->steps) - 1.0);
    if (step - k <= S->steps) {
      long i = step - k;
      if (i == S->steps) {
        return t + S->duration;
      }
      double part = (fabs(g - 1.0) < 1e-12)
                        ? dt0 * (double)i
                        : dt0 * (pow(g, (double)i) - 1.0) / (g - 1.0);
      return t + part;
    }
    k += S->steps;
    t += S->duration;
  }
  return t;
}

double ldpmp_loading_value(const ldpmp_loading *ld, size_t ch, double t) {
  double t0 = 0.0, v0 = 0.0;
  for (size_t s = 0; s < ld->segment_count; s++) {
    double t1 = t0 + ld->segment[s].duration;
    double v1 = ld->channel_value[ch][s];
    if (t <= t1 || s + 1 == ld->segment_count) {
      if (t >= t1) {
        return v1;
      }
      double a = (t - t0) / (t1 - t0);
      return v0 + a * (v1 - v0);
    }
    t0 = t1;
    v0 = v1;
  }
  return v0;
}

/* ============================================================ solver */

void ldpmp_solver_options_defaults(ldpmp_solver_options *o) {
  o->linear = LDPMP_LINEAR_AUTO;
  o->newton = LDPMP_NEWTON_FULL;
  o->rtol_force = 1e-6;
  o->atol_force = 0.0;
  o->max_iterations = 30;
  o->max_cuts = 8;
  o->line_search = 1;
}

void ldpmp_solver_destroy(ldpmp_solver **ps) {
  if (!ps || !*ps) {
    return;
  }
  ldpmp_solver *s = *ps;
  free(s->dep_ptr);
  free(s->dep_ext);
  free(s->dep_coef);
  free(s->red_index);
  free(s->red_ext);
  free(s->rcolptr);
  free(s->rrowind);
  free(s->sc_full);
  free(s->sc_red);
  free(s->sc_coef);
  free(s->rdiag);
  ldpmp_linsolve_destroy(&s->ls);
  free(s->u);
  free(s->f);
  free(s->kfull);
  free(s->kred);
  free(s->R);
  free(s->du);
  free(s->v);
  free(s->v_trial);
  free(s->v_best);
  free(s->g);
  free(s->g_trial);
  free(s);
  *ps = NULL;
}

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

static int build_dependencies(ldpmp_solver *s) {
  const ldpmp_bc *bc = s->bc;
  const ldpmp_mesh *M = bc->mesh;
  size_t nd = s->ndof;
  s->dep_ptr = malloc((nd + 1) * sizeof(size_t));
  s->dep_ext = malloc(3 * nd * sizeof(size_t) + 1);
  s->dep_coef = malloc(3 * nd * sizeof(double) + 1);
  if (!s->dep_ptr || !s->dep_ext || !s->dep_coef) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  size_t q = 0;
  for (size_t d = 0; d < nd; d++) {
    s->dep_ptr[d] = q;
    int p = bc->slave_of[d];
    if (p < 0) {
      s->dep_ext[q] = d;
      s->dep_coef[q] = 1.0;
      q++;
      continue;
    }
    const ldpmp_platen *P = &bc->platen[p];
    size_t base = ldpmp_bc_platen_dof(bc, p, 0);
    int c = (int)(d % 6);
    if (c >= 3) {
      s->dep_ext[q] = base + (size_t)c;
      s->dep_coef[q] = 1.0;
      q++;
      continue;
    }
    /* u_c = u_m,c + (theta x r)_c, r = x_s - x_m:
       (theta x r)_c = theta_{c+1} r_{c+2} - theta_{c+2} r_{c+1} */
    double r[3];
    ldpmp_vec3_sub(M->node_x + 3 * (d / 6), P->x, r);
    int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
    s->dep_ext[q] = base + (size_t)c;
    s->dep_coef[q++] = 1.0;
    s->dep_ext[q] = base + 3 + (size_t)c1;
    s->dep_coef[q++] = r[c2];
    s->dep_ext[q] = base + 3 + (size_t)c2;
    s->dep_coef[q++] = -r[c1];
  }
  s->dep_ptr[nd] = q;
  /* reduced numbering; check master DOFs have dependents if free */
  size_t *dependents = calloc(s->next, sizeof(size_t));
  if (!dependents) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  for (size_t p = 0; p < q; p++) {
    dependents[s->dep_ext[p]]++;
  }
  s->red_index = malloc(s->next * sizeof(long));
  s->red_ext = malloc(s->next * sizeof(long));
  if (!s->red_index || !s->red_ext) {
    free(dependents);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  s->nred = 0;
  for (size_t e = 0; e < s->next; e++) {
    int k = bc->kind[e];
    if (k == LDPMP_DOF_FREE || k == LDPMP_DOF_FORCE) {
      if (!dependents[e]) {
        size_t p = (e - nd) / 6;
        int c = (int)((e - nd) % 6);
        free(dependents);
        return LDPMP_ERROR(LDPMP_ESINGULAR,
                           "platen %zu: component %s is free or loaded but no "
                           "node is tied to it (frictionless contact ties the "
                           "normal translation only)",
                           p, comp_name[c]);
      }
      s->red_index[e] = (long)s->nred;
      s->red_ext[s->nred++] = (long)e;
    } else {
      s->red_index[e] = -1;
    }
  }
  free(dependents);
  return LDPMP_SUCCESS;
}

static int build_reduced_pattern(ldpmp_solver *s) {
  size_t n;
  const int *cp, *ri;
  ldpmp_lattice_pattern(s->lat, &n, &cp, &ri);
  size_t nnz = (size_t)cp[n];
  /* count scatter entries */
  size_t cnt = 0;
  for (size_t col = 0; col < n; col++) {
    size_t nc = 0;
    for (size_t a = s->dep_ptr[col]; a < s->dep_ptr[col + 1]; a++) {
      nc += s->red_index[s->dep_ext[a]] >= 0;
    }
    if (!nc) {
      continue;
    }
    for (int p = cp[col]; p < cp[col + 1]; p++) {
      size_t row = (size_t)ri[p];
      size_t nr = 0;
      for (size_t a = s->dep_ptr[row]; a < s->dep_ptr[row + 1]; a++) {
        nr += s->red_index[s->dep_ext[a]] >= 0;
      }
      cnt += nr * nc;
    }
  }
  uint64_t *key = malloc((cnt + s->nred + 1) * sizeof(uint64_t));
  s->sc_full = malloc((cnt + 1) * sizeof(size_t));
  s->sc_red = malloc((cnt + 1) * sizeof(size_t));
  s->sc_coef = malloc((cnt + 1) * sizeof(double));
  if (!key || !s->sc_full || !s->sc_red || !s->sc_coef) {
    free(key);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory (%zu scatter)",
                       cnt);
  }
  size_t m = 0;
  uint64_t NR = (uint64_t)s->nred;
  for (size_t col = 0; col < n; col++) {
    for (int p = cp[col]; p < cp[col + 1]; p++) {
      size_t row = (size_t)ri[p];
      for (size_t a = s->dep_ptr[col]; a < s->dep_ptr[col + 1]; a++) {
        long rc = s->red_index[s->dep_ext[a]];
        if (rc < 0) {
          continue;
        }
        for (size_t b = s->dep_ptr[row]; b < s->dep_ptr[row + 1]; b++) {
          long rr = s->red_index[s->dep_ext[b]];
          if (rr < 0) {
            continue;
          }
          s->sc_full[m] = (size_t)p;
          s->sc_coef[m] = s->dep_coef[a] * s->dep_coef[b];
          key[m] = (uint64_t)rc * NR + (uint64_t)rr;
          m++;
        }
      }
    }
  }
  s->nscatter = m;
  /* unique sorted keys (+ diagonal) -> CSC */
  uint64_t *uk = malloc((m + s->nred + 1) * sizeof(uint64_t));
  if (!uk) {
    free(key);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  memcpy(uk, key, m * sizeof(uint64_t));
  for (size_t r = 0; r < s->nred; r++) {
    uk[m + r] = (uint64_t)r * NR + (uint64_t)r;
  }
  size_t tot = m + s->nred;
  qsort(uk, tot, sizeof(uint64_t), cmp_u64);
  size_t u = 0;
  for (size_t q = 0; q < tot; q++) {
    if (u == 0 || uk[q] != uk[u - 1]) {
      uk[u++] = uk[q];
    }
  }
  s->rnnz = u;
  s->rcolptr = calloc(s->nred + 1, sizeof(int));
  s->rrowind = malloc((u + 1) * sizeof(int));
  s->rdiag = malloc((s->nred + 1) * sizeof(int));
  if (!s->rcolptr || !s->rrowind || !s->rdiag || u > 2147483647u) {
    free(key);
    free(uk);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory (reduced CSC)");
  }
  for (size_t q = 0; q < u; q++) {
    size_t col = (size_t)(uk[q] / NR);
    s->rrowind[q] = (int)(uk[q] % NR);
    s->rcolptr[col + 1]++;
    if ((size_t)s->rrowind[q] == col) {
      s->rdiag[col] = (int)q;
    }
  }
  for (size_t c = 0; c < s->nred; c++) {
    s->rcolptr[c + 1] += s->rcolptr[c];
  }
  /* map keys to positions by binary search in the unique list */
  for (size_t q = 0; q < m; q++) {
    size_t lo = 0, hi = u;
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (uk[mid] < key[q]) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    s->sc_red[q] = lo;
  }
  free(key);
  free(uk);
  (void)nnz;
  return LDPMP_SUCCESS;
}

int ldpmp_solver_create(ldpmp_lattice *lat, const ldpmp_bc *bc,
                        const ldpmp_loading *ld,
                        const ldpmp_solver_options *opt, ldpmp_solver **out) {
  int rc;
  *out = NULL;
  char modes[1024];
  int nfree = ldpmp_bc_free_rigid_modes(bc, modes, sizeof modes);
  if (nfree > 0) {
    return LDPMP_ERROR(LDPMP_ESINGULAR,
                       "the supports leave %d rigid-body mode%s unconstrained: "
                       "%s; add supports or platens that block %s",
                       nfree, nfree > 1 ? "s" : "", modes,
                       nfree > 1 ? "them" : "it");
  }
  ldpmp_solver *s = calloc(1, sizeof *s);
  if (!s) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  s->lat = lat;
  s->bc = bc;
  s->ld = ld;
  if (opt) {
    s->opt = *opt;
  } else {
    ldpmp_solver_options_defaults(&s->opt);
  }
  s->ndof = ldpmp_lattice_dof_count(lat);
  s->next = ldpmp_bc_ext_count(bc);
  if ((rc = build_dependencies(s)) != 0 ||
      (rc = build_reduced_pattern(s)) != 0) {
    goto fail;
  }
  size_t nnz;
  {
    size_t n;
    const int *cp;
    ldpmp_lattice_pattern(lat, &n, &cp, NULL);
    nnz = (size_t)cp[n];
  }
  s->u = calloc(s->ndof + 1, sizeof(double));
  s->f = calloc(s->ndof + 1, sizeof(double));
  s->kfull = calloc(nnz + 1, sizeof(double));
  s->kred = calloc(s->rnnz + 1, sizeof(double));
  s->R = calloc(s->nred + 1, sizeof(double));
  s->du = calloc(s->nred + 1, sizeof(double));
  s->v = calloc(s->next + 1, sizeof(double));
  s->v_trial = calloc(s->next + 1, sizeof(double));
  s->v_best = calloc(s->next + 1, sizeof(double));
  s->g = calloc(s->next + 1, sizeof(double));
  s->g_trial = calloc(s->next + 1, sizeof(double));
  if (!s->u || !s->f || !s->kfull || !s->kred || !s->R || !s->du || !s->v ||
      !s->v_trial || !s->v_best || !s->g || !s->g_trial) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
    goto fail;
  }
  rc = ldpmp_linsolve_create(s->opt.linear, s->nred, s->rcolptr, s->rrowind,
                             &s->ls);
  if (rc) {
    goto fail;
  }
  /* force floor: 1e-10 E lmean^2 unless given */
  const ldpmp_mesh *M = ldpmp_lattice_mesh(lat);
  double lmean = 0.0;
  for (size_t k = 0; k < M->facet_count; k++) {
    lmean += M->facet_length[k] / (double)M->facet_count;
  }
  s->force_floor = s->opt.atol_force > 0
                       ? s->opt.atol_force
                       : 1e-10 * ldpmp_lattice_material(lat)->E * lmean * lmean;
  ldpmp_log_info("solver: %zu nodes, %zu facets, %zu unknowns, reduced "
                 "matrix %zu nonzeros, linear solver %s, Newton %s",
                 M->node_count, M->facet_count, s->nred, s->rnnz,
                 s->opt.linear != LDPMP_LINEAR_AUTO ? ldpmp_linear_name(s->opt.linear)
                 : s->nred < 20000 ? "auto (cholmod while the tangent is SPD, then klu)"
                                   : "auto (cholmod while the tangent is SPD, then umfpack)",
                 s->opt.newton == LDPMP_NEWTON_FULL       ? "full"
                 : s->opt.newton == LDPMP_NEWTON_MODIFIED ? "modified"
                                                          : "initial");
  *out = s;
  return LDPMP_SUCCESS;
fail:
  ldpmp_solver_destroy(&s);
  return rc;
}

double ldpmp_solver_time(const ldpmp_solver *s) { return s->time; }
double ldpmp_solver_external_work(const ldpmp_solver *s) {
  return s->external_work;
}
const double *ldpmp_solver_trial_values(const ldpmp_solver *s) {
  return s->v_trial;
}
ldpmp_lattice *ldpmp_solver_lattice(const ldpmp_solver *s) { return s->lat; }
const ldpmp_loading *ldpmp_solver_loading(const ldpmp_solver *s) {
  return s->ld;
}
const ldpmp_solver_options *ldpmp_solver_get_options(const ldpmp_solver *s) {
  return &s->opt;
}
void ldpmp_solver_sizes(const ldpmp_solver *s, size_t *dofs,
                        size_t *ext_dofs) {
  if (dofs) {
    *dofs = s->ndof;
  }
  if (ext_dofs) {
    *ext_dofs = s->next;
  }
}
const double *ldpmp_solver_ext_values(const ldpmp_solver *s) { return s->v; }
const double *ldpmp_solver_ext_forces(const ldpmp_solver *s) { return s->g; }
const double *ldpmp_solver_displacement(const ldpmp_solver *s) {
  return s->u;
}
void ldpmp_solver_linear_stats(const ldpmp_solver *s,
                               ldpmp_linsolve_stats *st) {
  ldpmp_linsolve_get_stats(s->ls, st);
}
void ldpmp_solver_reduced_size(const ldpmp_solver *s, size_t *n,
                               size_t *nnz) {
  if (n) {
    *n = s->nred;
  }
  if (nnz) {
    *nnz = s->rnnz;
  }
}

/* u = T v */
static void expand(const ldpmp_solver *s, const double *v, double *u) {
  for (size_t d = 0; d < s->ndof; d++) {
    double x = 0.0;
    for (size_t a = s->dep_ptr[d]; a < s->dep_ptr[d + 1]; a++) {
      x += s->dep_coef[a] * v[s->dep_ext[a]];
    }
    u[d] = x;
  }
}

/* g = T^T f */
static void contract(const ldpmp_solver *s, const double *f, double *g) {
  memset(g, 0, s->next * sizeof(double));
  for (size_t d = 0; d < s->ndof; d++) {
    for (size_t a = s->dep_ptr[d]; a < s->dep_ptr[d + 1]; a++) {
      g[s->dep_ext[a]] += s->dep_coef[a] * f[d];
    }
  }
}

static void set_prescribed(const ldpmp_solver *s, double t, double *v,
                           double *fext_scale_time) {
  (void)fext_scale_time;
  for (size_t e = 0; e < s->next; e++) {
    if (s->bc->kind[e] == LDPMP_DOF_PRESCRIBED) {
      int ch = s->bc->channel[e];
      v[e] = ch >= 0 ? s->bc->scale[e] *
                           ldpmp_loading_value(s->ld, (size_t)ch, t)
                     : 0.0;
    }
  }
}

static double external_force(const ldpmp_solver *s, size_t e, double t) {
  if (s->bc->kind[e] != LDPMP_DOF_FORCE || s->bc->channel[e] < 0) {
    return 0.0;
  }
  return s->bc->scale[e] *
         ldpmp_loading_value(s->ld, (size_t)s->bc->channel[e], t);
}

/* evaluate at v_trial: f, g_trial, R; returns |R| and the force scale */
static int eval_residual(ldpmp_solver *s, double t1, double dt, int want_k,
                         double *rnorm, double *fscale,
                         ldpmp_lattice_stats *acc) {
  ldpmp_lattice_stats ls;
  expand(s, s->v_trial, s->u);
  int rc = ldpmp_lattice_evaluate(s->lat, s->u, dt, s->f,
                                  want_k ? s->kfull : NULL, &ls);
  if (acc) {
    acc->facet.advances += ls.facet.advances;
    acc->facet.steps += ls.facet.steps;
    acc->facet.rhs_evals += ls.facet.rhs_evals;
    acc->facet.jac_evals += ls.facet.jac_evals;
    acc->facet.failures += ls.facet.failures;
    acc->facet.damage_solves += ls.facet.damage_solves;
    acc->facet_seconds += ls.facet_seconds;
    acc->assembly_seconds += ls.assembly_seconds;
  }
  if (rc) {
    return rc;
  }
  contract(s, s->f, s->g_trial);
  double r2 = 0.0, f2 = 0.0;
  for (size_t r = 0; r < s->nred; r++) {
    size_t e = (size_t)s->red_ext[r];
    double fe = external_force(s, e, t1);
    s->R[r] = fe - s->g_trial[e];
    r2 += s->R[r] * s->R[r];
    f2 += fe * fe;
  }
  for (size_t e = 0; e < s->next; e++) {
    if (s->bc->kind[e] == LDPMP_DOF_PRESCRIBED) {
      f2 += s->g_trial[e] * s->g_trial[e];
    }
  }
  *rnorm = sqrt(r2);
  *fscale = sqrt(f2);
  if (!isfinite(*rnorm)) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "non-finite residual");
  }
  return LDPMP_SUCCESS;
}

static int factorize(ldpmp_solver *s) {
  memset(s->kred, 0, s->rnnz * sizeof(double));
  for (size_t q = 0; q < s->nscatter; q++) {
    s->kred[s->sc_red[q]] += s->sc_coef[q] * s->kfull[s->sc_full[q]];
  }
  if (s->regularisation == 0.0) {
    double dm = 0.0;
    for (size_t r = 0; r < s->nred; r++) {
      dm += fabs(s->kred[s->rdiag[r]]) / (double)s->nred;
    }
    /* tiny diagonal shift (tangent only): keeps fully separated fragments
       from making the matrix singular; the residual is unchanged */
    s->regularisation = 1e-10 * dm;
  }
  for (size_t r = 0; r < s->nred; r++) {
    s->kred[s->rdiag[r]] += s->regularisation;
  }
  int rc = ldpmp_linsolve_factor(s->ls, s->kred);
  if (rc == LDPMP_SUCCESS) {
    s->have_factor = 1;
  }
  return rc;
}

/* Newton on the interval (t0, t1) from the committed state. */
static int solve_interval_(ldpmp_solver *s, double t0, double t1,
                           int *iterations, int *factorizations,
                           double *res_out, ldpmp_lattice_stats *acc);

int ldpmp_solver_solve(ldpmp_solver *s, double t0, double t1,
                       ldpmp_solve_stats *st) {
  int numerical = ldpmp_lattice_set_numerical_tangent(s->lat, 1);
  ldpmp_lattice_set_numerical_tangent(s->lat, numerical);
  int rc = solve_interval_(s, t0, t1, &st->iterations, &st->factorizations,
                           &st->residual, &st->lattice);
  ldpmp_lattice_set_numerical_tangent(s->lat, numerical);
  return rc;
}

static int solve_interval_(ldpmp_solver *s, double t0, double t1,
                           int *iterations, int *factorizations,
                           double *res_out, ldpmp_lattice_stats *acc) {
  double dt = t1 - t0;
  memcpy(s->v_trial, s->v, s->next * sizeof(double));
  set_prescribed(s, t1, s->v_trial, NULL);
  int full = s->opt.newton == LDPMP_NEWTON_FULL;
  int need_k = full || s->opt.newton == LDPMP_NEWTON_MODIFIED ||
               !s->have_factor;
  double rn, fs;
  int rc = eval_residual(s, t1, dt, need_k, &rn, &fs, acc);
  if (rc) {
    return rc;
  }
  double prev_rn = rn;
  double energy = INFINITY, energy0 = 0.0;
  int numerical = ldpmp_lattice_set_numerical_tangent(s->lat, 1);
  ldpmp_lattice_set_numerical_tangent(s->lat, numerical);
  for (int it = 0; it < s->opt.max_iterations; it++) {
    if (numerical && it == s->opt.max_iterations / 2) {
      /* the consistent (differenced) tangent stalls at kinks of the facet
         law (onset, unloading): finish with the secant tangent */
      ldpmp_lattice_set_numerical_tangent(s->lat, 0);
      need_k = 1;
      rc = eval_residual(s, t1, dt, 1, &rn, &fs, acc);
      if (rc) {
        ldpmp_lattice_set_numerical_tangent(s->lat, numerical);
        return rc;
      }
      ldpmp_log_debug("t = %g s: switching to the secant tangent after %d "
                      "iterations", t1, it);
    }
    double tol = s->opt.rtol_force * fmax(fs, s->force_scale_max) +
                 s->force_floor;
    if (it > 0 && rn <= tol) {
      /* residual criterion only: an increment norm is useless once
         fragments are loose (their increments are arbitrary and carry no
         force); the energy norm |du . R| is logged for diagnosis */
      ldpmp_log_debug("t = %g s: converged in %d iterations, |R| = %.3e N, "
                      "|du.R| = %.3e of %.3e", t1, it, rn, energy, energy0);
      *res_out = rn;
      *iterations += it;
      s->force_scale_trial = fs;
      return LDPMP_SUCCESS;
    }
    if (it == 0 && rn <= 1e-3 * (s->opt.rtol_force *
                                     fmax(fs, s->force_scale_max) +
                                 s->force_floor)) {
      *res_out = rn;
      s->force_scale_trial = fs;
      return LDPMP_SUCCESS;
    }
    /* factor if this iteration's tangent is wanted */
    int refactor = full || (it == 0 && s->opt.newton == LDPMP_NEWTON_MODIFIED) ||
                   !s->have_factor ||
                   (s->opt.newton == LDPMP_NEWTON_INITIAL && it > 0 &&
                    rn > 0.7 * prev_rn && need_k);
    if (refactor) {
      rc = factorize(s);
      (*factorizations)++;
      if (rc) {
        return rc;
      }
    }
    rc = ldpmp_linsolve_solve(s->ls, s->R, s->du);
    if (rc) {
      return rc;
    }
    energy = 0.0;
    for (size_t r = 0; r < s->nred; r++) {
      energy += s->du[r] * s->R[r];
    }
    energy = fabs(energy);
    if (it == 0 || energy0 == 0.0) {
      energy0 = energy;
    }
    /* line search on |R| */
    memcpy(s->v_best, s->v_trial, s->next * sizeof(double));
    double alpha = 1.0, r0 = rn;
    prev_rn = rn;
    int next_k = full || s->opt.newton == LDPMP_NEWTON_INITIAL;
    for (int ls = 0; ls < (s->opt.line_search ? 5 : 1); ls++) {
      for (size_t r = 0; r < s->nred; r++) {
        size_t e = (size_t)s->red_ext[r];
        s->v_trial[e] = s->v_best[e] + alpha * s->du[r];
      }
      rc = eval_residual(s, t1, dt, next_k, &rn, &fs, acc);
      if (rc == LDPMP_SUCCESS && rn <= (1.0 - 1e-4 * alpha) * r0) {
        break;
      }
      if (rc && rc != LDPMP_ENUMERIC) {
        return rc;
      }
      if (ls == (s->opt.line_search ? 4 : 0)) {
        if (rc) {
          return rc;
        }
        break; /* accept the last (smallest) step */
      }
      alpha *= 0.5;
    }
    need_k = next_k;
    if (s->opt.newton == LDPMP_NEWTON_INITIAL) {
      need_k = 1;
    }
    if (alpha < 1.0) {
      for (size_t r = 0; r < s->nred; r++) {
        s->du[r] *= alpha;
      }
    }
  }
  *iterations += s->opt.max_iterations;
  return LDPMP_ERROR(LDPMP_ECONVERGE,
                     "Newton did not converge in %d iterations on t = %g .. "
                     "%g s (|R| = %.3e N, tolerance %.3e N)",
                     s->opt.max_iterations, t0, t1, rn,
                     s->opt.rtol_force * fmax(fs, s->force_scale_max) +
                         s->force_floor);
}

void ldpmp_solver_accept(ldpmp_solver *s, double t1) {
  /* external work: trapezoid of generalised forces times increments */
  double dw = 0.0;
  for (size_t e = 0; e < s->next; e++) {
    int k = s->bc->kind[e];
    if (k == LDPMP_DOF_SLAVE) {
      continue;
    }
    dw += 0.5 * (s->g[e] + s->g_trial[e]) * (s->v_trial[e] - s->v[e]);
  }
  s->external_work += dw;
  s->force_scale_max = fmax(s->force_scale_max, s->force_scale_trial);
  memcpy(s->v, s->v_trial, s->next * sizeof(double));
  memcpy(s->g, s->g_trial, s->next * sizeof(double));
  ldpmp_lattice_commit(s->lat, s->u);
  s->time = t1;
}

/* Checkpoint state, packed: time, external work, regularisation, largest
   force scale (doubles), the active linear solver (int32), then v, g (next
   doubles each) and u (ndof doubles). */
size_t ldpmp_solver_state_bytes(const ldpmp_solver *s) {
  return 4 * sizeof(double) + sizeof(int32_t) +
         (2 * s->next + s->ndof) * sizeof(double);
}

void ldpmp_solver_state_save(const ldpmp_solver *s, void *buf) {
  unsigned char *p = buf;
  ldpmp_linsolve_stats st;
  ldpmp_linsolve_get_stats(s->ls, &st);
  int32_t active = (int32_t)st.active;
  const double head[4] = {s->time, s->external_work, s->regularisation,
                          s->force_scale_max};
  memcpy(p, head, sizeof head);
  p += sizeof head;
  memcpy(p, &active, sizeof active);
  p += sizeof active;
  memcpy(p, s->v, s->next * sizeof(double));
  p += s->next * sizeof(double);
  memcpy(p, s->g, s->next * sizeof(double));
  p += s->next * sizeof(double);
  memcpy(p, s->u, s->ndof * sizeof(double));
}

void ldpmp_solver_state_load(ldpmp_solver *s, const void *buf) {
  const unsigned char *p = buf;
  double head[4];
  int32_t active;
  memcpy(head, p, sizeof head);
  p += sizeof head;
  memcpy(&active, p, sizeof active);
  p += sizeof active;
  memcpy(s->v, p, s->next * sizeof(double));
  p += s->next * sizeof(double);
  memcpy(s->g, p, s->next * sizeof(double));
  p += s->next * sizeof(double);
  memcpy(s->u, p, s->ndof * sizeof(double));
  s->time = head[0];
  s->external_work = head[1];
  s->regularisation = head[2];
  s->force_scale_max = head[3];
  s->have_factor = 0;
  ldpmp_linsolve_set_active(s->ls, (ldpmp_linear_kind)active);
}
