/* The structure integrator's vectors and linear solvers behind one
 * operation table (part of the CVODE adapter, ts_structure_cvode.c), chosen
 * by solver.backend:
 * - serial (ts_structure_nvector.c): serial N_Vectors with compiled
 *   kernels, SuiteSparse factorisations;
 * - petsc (ts_structure_petsc.c, built with PETSc): N_Vectors over PETSc
 *   Vecs (SUNDIALS' nvecpetsc), KSP/PC solvers with the solver.petsc
 *   options.
 * The model (ts_structure_model.c) sees plain arrays only: the state
 * vector's entries of this rank between vector_data and vector_release. */
#ifndef LDPMP_SOLVER_TS_STRUCTURE_BACKEND_H
#define LDPMP_SOLVER_TS_STRUCTURE_BACKEND_H

#include <stddef.h>

#include <sundials/sundials_nvector.h>

#include "ldpmp/linsolve.h"

struct ldpmp_ts_structure;

/* every operation gets the backend's content (NULL for the serial one) */
typedef struct ts_structure_backend_ops {
  const char *name;
  /* the content for integrator @p ts (optional: NULL keeps no content);
     LDPMP_SUCCESS or an ldpmp error */
  int (*create)(const struct ldpmp_ts_structure *ts, void **content);
  void (*destroy)(void *content);
  /* a state vector of @p n entries over all ranks, zero; NULL if out of
     memory */
  N_Vector (*vector_create)(void *content, size_t n, SUNContext ctx);
  /* all @p n entries of @p v, read and write, until vector_release (which
     keeps what was written) */
  sunrealtype *(*vector_data)(void *content, N_Vector v);
  void (*vector_release)(void *content, N_Vector v, sunrealtype *data);
  /* the linear solver of a matrix on the reduced displacements: the glassy
     stiffness (@p spd 1) or the Newton matrix (0); SuiteSparse library
     @p kind on the serial backend */
  int (*linsolve_create)(void *content, const struct ldpmp_ts_structure *ts,
                         ldpmp_linsolve_kind kind, int spd,
                         ldpmp_linsolve **out);
} ts_structure_backend_ops;

/* ts_structure_nvector.c */
const ts_structure_backend_ops *ts_structure_backend_serial(void);
/* ts_structure_petsc.c; NULL when ldpmp is built without PETSc */
const ts_structure_backend_ops *ts_structure_backend_petsc(void);

#endif
