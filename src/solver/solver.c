/**
 * @file solver.c
 * @brief The solver object: reduction of the extended DOFs to the free
 *        unknowns (dependencies, reduced pattern, scatter from the lattice
 *        pattern), life cycle, accessors and checkpoint state. The Newton
 *        iteration is in newton.c. SI units.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/solver_impl.h"

static int create_linsolve(ldpmp_solver *s);
static int distribute(ldpmp_solver *s);

void ldpmp_solver_options_defaults(ldpmp_solver_options *o) {
  o->linear = LDPMP_LINSOLVE_AUTO;
  o->backend = LDPMP_LINSOLVE_BACKEND_SUITESPARSE;
  ldpmp_linsolve_petsc_options_defaults(&o->petsc);
  o->newton = LDPMP_SOLVER_NEWTON_FULL;
  o->rtol_force = 1e-6;
  o->atol_force = 0.0;
  o->max_iterations = 30;
  o->max_cuts = 8;
  o->line_search = 1;
  o->tangent = LDPMP_LATTICE_TANGENT_DIFFERENCED;
}

void ldpmp_solver_destroy(ldpmp_solver **ps) {
  if (!ps || !*ps) {
    return;
  }
  ldpmp_solver *s = *ps;
  free(s->tie_ptr);
  free(s->tie_ext);
  free(s->tie_coef);
  free(s->reduced_index);
  free(s->reduced_ext);
  free(s->reduced_colptr);
  free(s->reduced_rowind);
  free(s->scatter_full);
  free(s->scatter_reduced);
  free(s->scatter_coef);
  free(s->reduced_diag);
  free(s->reduced_transpose);
  ldpmp_linsolve_destroy(&s->ls);
  free(s->u);
  free(s->f);
  free(s->k_full);
  free(s->k_reduced);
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
  size_t nd = s->dof_count;
  s->tie_ptr = malloc((nd + 1) * sizeof(size_t));
  s->tie_ext = malloc(3 * nd * sizeof(size_t) + 1);
  s->tie_coef = malloc(3 * nd * sizeof(double) + 1);
  if (!s->tie_ptr || !s->tie_ext || !s->tie_coef) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  size_t q = 0;
  for (size_t d = 0; d < nd; d++) {
    s->tie_ptr[d] = q;
    int p = bc->slave_of[d];
    if (p < 0) {
      s->tie_ext[q] = d;
      s->tie_coef[q] = 1.0;
      q++;
      continue;
    }
    const solver_platen *P = &bc->platen[p];
    size_t base = ldpmp_bc_platen_dof(bc, p, 0);
    int c = (int)(d % 6);
    if (c >= 3) {
      s->tie_ext[q] = base + (size_t)c;
      s->tie_coef[q] = 1.0;
      q++;
      continue;
    }
    /* u_c = u_m,c + (theta x r)_c, r = x_s - x_m:
       (theta x r)_c = theta_{c+1} r_{c+2} - theta_{c+2} r_{c+1} */
    double r[3];
    ldpmp_vec3_sub(M->node_x + 3 * (d / 6), P->x, r);
    int c1 = (c + 1) % 3, c2 = (c + 2) % 3;
    s->tie_ext[q] = base + (size_t)c;
    s->tie_coef[q++] = 1.0;
    s->tie_ext[q] = base + 3 + (size_t)c1;
    s->tie_coef[q++] = r[c2];
    s->tie_ext[q] = base + 3 + (size_t)c2;
    s->tie_coef[q++] = -r[c1];
  }
  s->tie_ptr[nd] = q;
  /* reduced numbering; check master DOFs have dependents if free */
  size_t *dependents = calloc(s->ext_count, sizeof(size_t));
  if (!dependents) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  for (size_t p = 0; p < q; p++) {
    dependents[s->tie_ext[p]]++;
  }
  s->reduced_index = malloc(s->ext_count * sizeof(long));
  s->reduced_ext = malloc(s->ext_count * sizeof(long));
  if (!s->reduced_index || !s->reduced_ext) {
    free(dependents);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  s->reduced_count = 0;
  for (size_t e = 0; e < s->ext_count; e++) {
    int k = bc->kind[e];
    if (k == LDPMP_BC_DOF_FREE || k == LDPMP_BC_DOF_FORCE) {
      if (!dependents[e]) {
        size_t p = (e - nd) / 6;
        int c = (int)((e - nd) % 6);
        free(dependents);
        return LDPMP_ERROR(LDPMP_ESINGULAR,
                           "platen %zu: component %s is free or loaded but no "
                           "node is tied to it (frictionless contact ties the "
                           "normal translation only)",
                           p, solver_component_name[c]);
      }
      s->reduced_index[e] = (long)s->reduced_count;
      s->reduced_ext[s->reduced_count++] = (long)e;
    } else {
      s->reduced_index[e] = -1;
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
    for (size_t a = s->tie_ptr[col]; a < s->tie_ptr[col + 1]; a++) {
      nc += s->reduced_index[s->tie_ext[a]] >= 0;
    }
    if (!nc) {
      continue;
    }
    for (int p = cp[col]; p < cp[col + 1]; p++) {
      size_t row = (size_t)ri[p];
      size_t nr = 0;
      for (size_t a = s->tie_ptr[row]; a < s->tie_ptr[row + 1]; a++) {
        nr += s->reduced_index[s->tie_ext[a]] >= 0;
      }
      cnt += nr * nc;
    }
  }
  uint64_t *key = malloc((cnt + s->reduced_count + 1) * sizeof(uint64_t));
  s->scatter_full = malloc((cnt + 1) * sizeof(size_t));
  s->scatter_reduced = malloc((cnt + 1) * sizeof(size_t));
  s->scatter_coef = malloc((cnt + 1) * sizeof(double));
  if (!key || !s->scatter_full || !s->scatter_reduced || !s->scatter_coef) {
    free(key);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory (%zu scatter)",
                       cnt);
  }
  size_t m = 0;
  uint64_t NR = (uint64_t)s->reduced_count;
  for (size_t col = 0; col < n; col++) {
    for (int p = cp[col]; p < cp[col + 1]; p++) {
      size_t row = (size_t)ri[p];
      for (size_t a = s->tie_ptr[col]; a < s->tie_ptr[col + 1]; a++) {
        long rc = s->reduced_index[s->tie_ext[a]];
        if (rc < 0) {
          continue;
        }
        for (size_t b = s->tie_ptr[row]; b < s->tie_ptr[row + 1]; b++) {
          long rr = s->reduced_index[s->tie_ext[b]];
          if (rr < 0) {
            continue;
          }
          s->scatter_full[m] = (size_t)p;
          s->scatter_coef[m] = s->tie_coef[a] * s->tie_coef[b];
          key[m] = (uint64_t)rc * NR + (uint64_t)rr;
          m++;
        }
      }
    }
  }
  s->scatter_count = m;
  /* unique sorted keys (+ diagonal) -> CSC */
  uint64_t *uk = malloc((m + s->reduced_count + 1) * sizeof(uint64_t));
  if (!uk) {
    free(key);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  memcpy(uk, key, m * sizeof(uint64_t));
  for (size_t r = 0; r < s->reduced_count; r++) {
    uk[m + r] = (uint64_t)r * NR + (uint64_t)r;
  }
  size_t tot = m + s->reduced_count;
  qsort(uk, tot, sizeof(uint64_t), cmp_u64);
  size_t u = 0;
  for (size_t q = 0; q < tot; q++) {
    if (u == 0 || uk[q] != uk[u - 1]) {
      uk[u++] = uk[q];
    }
  }
  s->reduced_nnz = u;
  s->reduced_colptr = calloc(s->reduced_count + 1, sizeof(int));
  s->reduced_rowind = malloc((u + 1) * sizeof(int));
  s->reduced_diag = malloc((s->reduced_count + 1) * sizeof(int));
  if (!s->reduced_colptr || !s->reduced_rowind || !s->reduced_diag || u > 2147483647u) {
    free(key);
    free(uk);
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory (reduced CSC)");
  }
  for (size_t q = 0; q < u; q++) {
    size_t col = (size_t)(uk[q] / NR);
    s->reduced_rowind[q] = (int)(uk[q] % NR);
    s->reduced_colptr[col + 1]++;
    if ((size_t)s->reduced_rowind[q] == col) {
      s->reduced_diag[col] = (int)q;
    }
  }
  for (size_t c = 0; c < s->reduced_count; c++) {
    s->reduced_colptr[c + 1] += s->reduced_colptr[c];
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
    s->scatter_reduced[q] = lo;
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
  s->dof_count = ldpmp_lattice_dof_count(lat);
  s->ext_count = ldpmp_bc_ext_count(bc);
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
  s->u = calloc(s->dof_count + 1, sizeof(double));
  s->f = calloc(s->dof_count + 1, sizeof(double));
  s->k_full = calloc(nnz + 1, sizeof(double));
  s->k_reduced = calloc(s->reduced_nnz + 1, sizeof(double));
  s->R = calloc(s->reduced_count + 1, sizeof(double));
  s->du = calloc(s->reduced_count + 1, sizeof(double));
  s->v = calloc(s->ext_count + 1, sizeof(double));
  s->v_trial = calloc(s->ext_count + 1, sizeof(double));
  s->v_best = calloc(s->ext_count + 1, sizeof(double));
  s->g = calloc(s->ext_count + 1, sizeof(double));
  s->g_trial = calloc(s->ext_count + 1, sizeof(double));
  if (!s->u || !s->f || !s->k_full || !s->k_reduced || !s->R || !s->du || !s->v ||
      !s->v_trial || !s->v_best || !s->g || !s->g_trial) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
    goto fail;
  }
  if ((rc = create_linsolve(s)) != 0 || (rc = distribute(s)) != 0) {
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
                 "matrix %zu nonzeros, linear solver %s, Newton %s, facet "
                 "tangent %s",
                 M->node_count, M->facet_count, s->reduced_count, s->reduced_nnz,
                 s->opt.backend == LDPMP_LINSOLVE_BACKEND_PETSC ? "petsc (KSP/PC, block size 6)"
                 : s->opt.linear != LDPMP_LINSOLVE_AUTO ? ldpmp_linsolve_name(s->opt.linear)
                 : ldpmp_linsolve_auto_choice(s->reduced_count, 0) == LDPMP_LINSOLVE_KLU
                     ? "auto (cholmod while the tangent is SPD, then klu)"
                     : "auto (cholmod while the tangent is SPD, then umfpack)",
                 s->opt.newton == LDPMP_SOLVER_NEWTON_FULL       ? "full"
                 : s->opt.newton == LDPMP_SOLVER_NEWTON_MODIFIED ? "modified"
                                                          : "initial",
                 s->opt.tangent == LDPMP_LATTICE_TANGENT_LAW ? "material (secant)"
                 : s->opt.tangent == LDPMP_LATTICE_TANGENT_SYMMETRISED
                     ? "symmetrised (consistent, (K + K^T)/2)"
                     : "numerical (consistent)");
  *out = s;
  return LDPMP_SUCCESS;
fail:
  ldpmp_solver_destroy(&s);
  return rc;
}

void ldpmp_solver_set_monitor(ldpmp_solver *s, ldpmp_solver_monitor fn,
                              void *user) {
  s->monitor = fn;
  s->monitor_user = user;
}

/* The linear solver for the reduced pattern; the block layout (6 DOF per
   node, then per platen master, at their positions) is for the block-aware
   PETSc backend (rigid-body modes of the near-null space). */
int ldpmp_solver_linsolve_create_(const ldpmp_solver *s,
                                  ldpmp_linsolve_kind kind,
                                  const ldpmp_linsolve_petsc_options *petsc,
                                  ldpmp_linsolve **out) {
  ldpmp_linsolve_config cfg;
  ldpmp_linsolve_config_defaults(&cfg);
  cfg.backend = s->opt.backend;
  cfg.kind = kind;
  cfg.n = s->reduced_count;
  cfg.colptr = s->reduced_colptr;
  cfg.rowind = s->reduced_rowind;
  cfg.backend_options = petsc ? petsc : &s->opt.petsc;
  if (s->opt.backend == LDPMP_LINSOLVE_BACKEND_SUITESPARSE ||
      s->ext_count % 6 != 0) {
    return ldpmp_linsolve_create_from(NULL, &cfg, out);
  }
  const ldpmp_mesh *M = ldpmp_lattice_mesh(s->lat);
  size_t nb = s->ext_count / 6;
  double *xyz = malloc((3 * nb + 1) * sizeof(double));
  if (!xyz) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "solver: out of memory");
  }
  memcpy(xyz, M->node_x, 3 * M->node_count * sizeof(double));
  for (size_t p = 0; M->node_count + p < nb && p < s->bc->platen_count; p++) {
    memcpy(xyz + 3 * (M->node_count + p), s->bc->platen[p].x,
           3 * sizeof(double));
  }
  cfg.block_count = nb;
  cfg.block_dof = s->reduced_ext;
  cfg.block_xyz = xyz;
  int rc = ldpmp_linsolve_create_from(NULL, &cfg, out);
  free(xyz);
  return rc;
}

static int create_linsolve(ldpmp_solver *s) {
  return ldpmp_solver_linsolve_create_(s, s->opt.linear, NULL, &s->ls);
}

/* More than one rank: the lattice's elements follow the linear solver's
   node owners (docs/parallel.md); one rank: nothing to do. */
static int distribute(ldpmp_solver *s) {
  const ldpmp_comm *comm = ldpmp_comm_world();
  if (ldpmp_comm_size(comm) == 1) {
    return LDPMP_SUCCESS;
  }
  const int *owner = ldpmp_linsolve_block_owner(s->ls);
  if (!owner) {
    return LDPMP_ERROR(LDPMP_EUNSUPPORTED, "solver: the %s linear solver "
                       "runs on one process, not on %d MPI ranks (use "
                       "solver.backend = \"petsc\")",
                       ldpmp_linsolve_backend_name(s->opt.backend),
                       ldpmp_comm_size(comm));
  }
  s->comm = comm;
  return ldpmp_lattice_distribute(s->lat, comm, owner);
}

void ldpmp_solver_set_environment(ldpmp_solver *s,
                                  const ldpmp_environment *env) {
  s->env = env;
}
const ldpmp_environment *ldpmp_solver_environment(const ldpmp_solver *s) {
  return s->env;
}

int ldpmp_solver_apply_environment(ldpmp_solver *s, double t0, double t1) {
  double g, sD0;
  int rc;
  if (s->env == NULL) {
    return LDPMP_SUCCESS;
  }
  rc = ldpmp_environment_step(s->env, t0, t1, &g, &sD0);
  return rc ? rc : ldpmp_lattice_set_environment(s->lat, g, sD0);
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
    *dofs = s->dof_count;
  }
  if (ext_dofs) {
    *ext_dofs = s->ext_count;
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
void ldpmp_solver_set_scaled_shift(ldpmp_solver *s, int on) {
  s->shift_scaled = on != 0;
  s->have_factor = 0;
}

void ldpmp_solver_reduced_size(const ldpmp_solver *s, size_t *n,
                               size_t *nnz) {
  if (n) {
    *n = s->reduced_count;
  }
  if (nnz) {
    *nnz = s->reduced_nnz;
  }
}

/* Checkpoint state, packed: time, external work, regularisation, largest
   force scale (doubles), the active linear solver (int32), then v, g (ext_count
   doubles each) and u (dof_count doubles). */
size_t ldpmp_solver_state_bytes(const ldpmp_solver *s) {
  return 4 * sizeof(double) + sizeof(int32_t) +
         (2 * s->ext_count + s->dof_count) * sizeof(double);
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
  memcpy(p, s->v, s->ext_count * sizeof(double));
  p += s->ext_count * sizeof(double);
  memcpy(p, s->g, s->ext_count * sizeof(double));
  p += s->ext_count * sizeof(double);
  memcpy(p, s->u, s->dof_count * sizeof(double));
}

void ldpmp_solver_state_load(ldpmp_solver *s, const void *buf) {
  const unsigned char *p = buf;
  double head[4];
  int32_t active;
  memcpy(head, p, sizeof head);
  p += sizeof head;
  memcpy(&active, p, sizeof active);
  p += sizeof active;
  memcpy(s->v, p, s->ext_count * sizeof(double));
  p += s->ext_count * sizeof(double);
  memcpy(s->g, p, s->ext_count * sizeof(double));
  p += s->ext_count * sizeof(double);
  memcpy(s->u, p, s->dof_count * sizeof(double));
  s->time = head[0];
  s->external_work = head[1];
  s->regularisation = head[2];
  s->force_scale_max = head[3];
  s->have_factor = 0;
  ldpmp_linsolve_set_active(s->ls, (ldpmp_linsolve_kind)active);
}
