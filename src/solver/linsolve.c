/**
 * @file linsolve.c
 * @brief The linear-solver object: content pointer + operation table, the
 *        dispatch of every ldpmp_linsolve_* call, and the names. Includes
 *        no third-party header (the adapters do).
 */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>

#include "ldpmp/linsolve.h"
#include "solver/blas_threads.h"

#ifndef LDPMP_HAVE_PETSC
/* built without PETSc: the backend is absent (selecting it is an input
   error, src/cli/input_run.c) */
const ldpmp_linsolve_ops *ldpmp_linsolve_petsc_ops(void) { return NULL; }
#endif

const char *ldpmp_linsolve_name(ldpmp_linsolve_kind kind) {
  switch (kind) {
  case LDPMP_LINSOLVE_AUTO:
    return "auto";
  case LDPMP_LINSOLVE_KLU:
    return "klu";
  case LDPMP_LINSOLVE_CHOLMOD:
    return "cholmod";
  case LDPMP_LINSOLVE_UMFPACK:
    return "umfpack";
  case LDPMP_LINSOLVE_PETSC:
    return "petsc";
  }
  return "?";
}

const char *ldpmp_linsolve_backend_name(ldpmp_linsolve_backend backend) {
  switch (backend) {
  case LDPMP_LINSOLVE_BACKEND_SUITESPARSE:
    return "suitesparse";
  case LDPMP_LINSOLVE_BACKEND_PETSC:
    return "petsc";
  }
  return "?";
}

void ldpmp_linsolve_config_defaults(ldpmp_linsolve_config *cfg) {
  *cfg = (ldpmp_linsolve_config){0};
  cfg->backend = LDPMP_LINSOLVE_BACKEND_SUITESPARSE;
  cfg->kind = LDPMP_LINSOLVE_AUTO;
}

void ldpmp_linsolve_petsc_options_defaults(ldpmp_linsolve_petsc_options *o) {
  *o = (ldpmp_linsolve_petsc_options){0};
  snprintf(o->ksp, sizeof o->ksp, "auto");
  snprintf(o->pc, sizeof o->pc, "auto");
  o->rtol = 1e-8;
  o->atol = 0.0;
  o->max_iterations = 2000;
  snprintf(o->partition, sizeof o->partition, "rcb");
}

void ldpmp_linsolve_rigid_body_modes(size_t nb, const double *xyz,
                                     double *modes) {
  double c[3] = {0, 0, 0};
  for (size_t b = 0; b < nb; b++) {
    for (int k = 0; k < 3; k++) {
      c[k] += xyz[3 * b + k] / (double)nb;
    }
  }
  for (size_t q = 0; q < 36 * nb; q++) {
    modes[q] = 0.0;
  }
  for (size_t b = 0; b < nb; b++) {
    const double d[3] = {xyz[3 * b] - c[0], xyz[3 * b + 1] - c[1],
                         xyz[3 * b + 2] - c[2]};
    for (int m = 0; m < 6; m++) {
      double *u = modes + (size_t)m * 6 * nb + 6 * b;
      if (m < 3) {
        u[m] = 1.0;
        continue;
      }
      /* rotation about axis a: u = e_a x d, i.e. u_p = -d_q, u_q = d_p for
         the cyclic (a, p, q) */
      int a = m - 3, p = (a + 1) % 3, q = (a + 2) % 3;
      u[p] = -d[q];
      u[q] = d[p];
      u[3 + a] = 1.0;
    }
  }
}

int ldpmp_linsolve_create_from(const ldpmp_linsolve_ops *ops,
                               const ldpmp_linsolve_config *cfg,
                               ldpmp_linsolve **out) {
  *out = NULL;
  if (!ops) {
    ops = cfg->backend == LDPMP_LINSOLVE_BACKEND_PETSC
              ? ldpmp_linsolve_petsc_ops()
              : ldpmp_linsolve_suitesparse_ops();
  }
  if (!ops) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "linear solver backend '%s' is not built into this "
                       "ldpmp (configure found no %s)",
                       ldpmp_linsolve_backend_name(cfg->backend),
                       ldpmp_linsolve_backend_name(cfg->backend));
  }
  ldpmp_linsolve *s = calloc(1, sizeof *s);
  if (!s) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve: out of memory");
  }
  s->ops = ops;
  /* the BLAS under the factorisations on a fixed thread count: results
     independent of OMP_NUM_THREADS (src/solver/blas_threads.c) */
  ldpmp_blas_fix_threads_();
  int rc = ops->create(cfg, &s->content);
  if (rc) {
    free(s);
    return rc;
  }
  *out = s;
  return LDPMP_SUCCESS;
}

int ldpmp_linsolve_create(ldpmp_linsolve_kind kind, size_t n,
                          const int *colptr, const int *rowind,
                          ldpmp_linsolve **out) {
  ldpmp_linsolve_config cfg;
  ldpmp_linsolve_config_defaults(&cfg);
  cfg.kind = kind;
  cfg.n = n;
  cfg.colptr = colptr;
  cfg.rowind = rowind;
  return ldpmp_linsolve_create_from(ldpmp_linsolve_suitesparse_ops(), &cfg,
                                    out);
}

int ldpmp_linsolve_factor(ldpmp_linsolve *s, const double *values) {
  return s->ops->factor(s->content, values);
}

int ldpmp_linsolve_factor_pc(ldpmp_linsolve *s, const double *values,
                             const double *pc_values) {
  if (!pc_values || !s->ops->factor_pc) {
    return s->ops->factor(s->content, values);
  }
  return s->ops->factor_pc(s->content, values, pc_values);
}

int ldpmp_linsolve_solve(ldpmp_linsolve *s, const double *b, double *x) {
  return s->ops->solve(s->content, b, x);
}

void ldpmp_linsolve_get_stats(const ldpmp_linsolve *s,
                              ldpmp_linsolve_stats *st) {
  s->ops->get_stats(s->content, st);
}

const int *ldpmp_linsolve_block_owner(const ldpmp_linsolve *s) {
  return s->ops->block_owner ? s->ops->block_owner(s->content) : NULL;
}

void ldpmp_linsolve_set_active(ldpmp_linsolve *s, ldpmp_linsolve_kind kind) {
  if (s->ops->set_active) {
    s->ops->set_active(s->content, kind);
  }
}

void ldpmp_linsolve_destroy(ldpmp_linsolve **ps) {
  if (!ps || !*ps) {
    return;
  }
  ldpmp_linsolve *s = *ps;
  if (s->content) {
    s->ops->destroy(s->content);
  }
  free(s);
  *ps = NULL;
}
