/**
 * @file linsolve.h
 * @brief Sparse linear solvers (KLU, CHOLMOD, UMFPACK) behind one interface.
 *
 * Units: SI (m, rad, N, N m, s).
 */
#ifndef LDPMP_LINSOLVE_H
#define LDPMP_LINSOLVE_H

#include <stddef.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

/* ------------------------------------------------------- linear solvers */

typedef enum {
  LDPMP_LINEAR_AUTO = 0, /**< CHOLMOD while the matrix is symmetric positive
                              definite; otherwise KLU (n < 20000) or
                              UMFPACK; the choice is logged */
  LDPMP_LINEAR_KLU = 1,
  LDPMP_LINEAR_CHOLMOD = 2,
  LDPMP_LINEAR_UMFPACK = 3
} ldpmp_linear_kind;

const char *ldpmp_linear_name(ldpmp_linear_kind kind);

typedef struct {
  long analyses;        /**< symbolic analyses (once per pattern) */
  long factorizations;  /**< numeric (re)factorisations */
  long solves;
  double analyze_seconds, factor_seconds, solve_seconds;
  double factor_nnz;    /**< nonzeros of the factor(s) of the last factor */
  ldpmp_linear_kind active; /**< the library in use */
} ldpmp_linsolve_stats;

typedef struct ldpmp_linsolve ldpmp_linsolve;

/**
 * Linear solver for the square CSC pattern (n, colptr, rowind) (sorted row
 * indices, symmetric pattern, arrays must outlive the solver). The symbolic
 * analysis is done at the first factorisation and never again.
 */
int ldpmp_linsolve_create(ldpmp_linear_kind kind, size_t n, const int *colptr,
                          const int *rowind, ldpmp_linsolve **out);
/** Numeric factorisation of @p values (nnz, in the pattern). Returns
 *  LDPMP_ESINGULAR for a singular (or, for CHOLMOD alone, indefinite)
 *  matrix. */
int ldpmp_linsolve_factor(ldpmp_linsolve *s, const double *values);
/** Solve A x = b with the last factorisation (x may alias b). */
int ldpmp_linsolve_solve(ldpmp_linsolve *s, const double *b, double *x);
void ldpmp_linsolve_get_stats(const ldpmp_linsolve *s,
                              ldpmp_linsolve_stats *st);
void ldpmp_linsolve_destroy(ldpmp_linsolve **s);
/** AUTO only: continue with library @p kind (restart: the choice made
 *  before the checkpoint). No-op for an explicitly chosen library. */
void ldpmp_linsolve_set_active(ldpmp_linsolve *s, ldpmp_linear_kind kind);

LDPMP_END_DECLS
#endif /* LDPMP_LINSOLVE_H */
