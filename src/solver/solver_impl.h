/* Private: solver internals shared by bc.c, solver.c and newton.c. */
#ifndef LDPMP_SOLVER_IMPL_H
#define LDPMP_SOLVER_IMPL_H

#include "ldpmp/solver.h"
#include "ldpmp/parallel.h"

#define LDPMP_DOF_SLAVE 3 /* internal kind of a node DOF tied to a platen */

/* "ux" .. "rz": names of the 6 DOF components in messages (bc.c) */
extern const char *const solver_component_name[6];

typedef struct {
  double x[3];        /* master position (m) */
  ldpmp_bc_contact contact;
  int normal_axis;
  size_t *nodes;
  size_t count;
} solver_platen;

struct ldpmp_bc {
  const ldpmp_mesh *mesh;
  size_t node_count;
  size_t platen_count, platen_cap;
  solver_platen *platen;
  size_t ext_cap;
  int *kind;      /* per extended DOF */
  int *channel;   /* per extended DOF, -1: none */
  double *scale;  /* per extended DOF */
  int *slave_of;  /* per node DOF: platen index or -1 */
};

struct ldpmp_solver {
  ldpmp_lattice *lat;
  const ldpmp_bc *bc;
  const ldpmp_loading *ld;
  ldpmp_solver_options opt;
  size_t dof_count;     /* node DOFs (6 per node) */
  size_t ext_count;     /* extended DOFs: node DOFs, then platen masters */
  size_t reduced_count; /* unknowns: FREE and FORCE extended DOFs */
  /* ties: node DOF d = sum over a in [tie_ptr[d], tie_ptr[d+1]) of
     tie_coef[a] * extended DOF tie_ext[a] (u = T v) */
  size_t *tie_ptr, *tie_ext;
  double *tie_coef;
  long *reduced_index; /* per extended DOF: its unknown, -1 if prescribed
                          or slave */
  long *reduced_ext;   /* per unknown: its extended DOF */
  /* reduced CSC pattern (T^T K T), and the scatter that builds its values:
     k_reduced[scatter_reduced[q]] += scatter_coef[q] k_full[scatter_full[q]] */
  int *reduced_colptr, *reduced_rowind;
  size_t reduced_nnz;
  size_t scatter_count;
  size_t *scatter_full, *scatter_reduced;
  double *scatter_coef;
  int *reduced_diag; /* position of each diagonal entry */
  int *reduced_transpose; /* LDPMP_LATTICE_TANGENT_SYMMETRISED: position of the
                             transposed entry (built at the first use) */
  double regularisation;
  int shift_scaled; /* ldpmp_solver_set_scaled_shift */
  /* largest force scale of a converged step: the residual tolerance is
   * relative to it, so that it does not shrink to nothing as a specimen
   * separates (or a load relaxes) */
  double force_scale_max, force_scale_trial;
  ldpmp_linsolve *ls;
  int have_factor;
  /* vectors */
  double *u, *f;     /* node DOFs and internal forces (full) */
  double *k_full;    /* tangent values in the lattice pattern */
  double *k_reduced; /* reduced tangent values */
  double *R, *du;    /* reduced residual and Newton increment */
  double *v, *v_trial, *v_best; /* extended values committed / trial */
  double *g, *g_trial;          /* generalised forces */
  double force_floor;
  double time; /* committed */
  double external_work;
  const ldpmp_environment *env; /* NULL: no environmental shift */
  const ldpmp_comm *comm;         /* NULL: one process */
  ldpmp_solver_monitor monitor;  /* NULL: none (ldpmp_solver_set_monitor) */
  void *monitor_user;
};

/* solver.c: u = T v, g = T^T f and the factorisation of the reduced
   tangent assembled from s->k_full (for src/solver/control_*.c) */
void ldpmp_solver_expand_(const ldpmp_solver *s, const double *v, double *u);
void ldpmp_solver_contract_(const ldpmp_solver *s, const double *f, double *g);
int ldpmp_solver_factorize_(ldpmp_solver *s);
/* A linear solver for the reduced pattern on the solver's backend
   (solver.backend): SuiteSparse library @p kind, or PETSc KSP/PC with the
   solver.petsc options @p petsc (NULL: the solver's) and the nodes' block
   structure (then @p kind is not used). For the solver itself and the
   structure integrator's matrices. */
int ldpmp_solver_linsolve_create_(const ldpmp_solver *s,
                                  ldpmp_linsolve_kind kind,
                                  const ldpmp_linsolve_petsc_options *petsc,
                                  ldpmp_linsolve **out);
/* newton.c: the prescribed extended values at time t and the external
   force on extended DOF e (for src/solver/ts_structure_cvode.c) */
void ldpmp_solver_set_prescribed_(const ldpmp_solver *s, double t, double *v);
double ldpmp_solver_external_force_(const ldpmp_solver *s, size_t e,
                                    double t);

/* control_indirect.c: the bordered Newton on the load factor lambda under
   one scalar constraint G(v, lambda) = 0 (src/solver/control_*.c). The
   prescribed DOFs are lambda P, the force DOFs carry lambda Fref (the
   loading's pattern, ldpmp_solver_pattern_). After each evaluation at
   (s->v_trial, lambda) (s->g_trial and s->k_full are of it), value()
   returns G and gradient() its derivatives: w[e] = dG/dv_e over the
   extended DOFs (the FREE and FORCE ones are read) and *wl = dG/dlambda
   with the prescribed DOFs moving as lambda P. Converged when the force
   residual meets the solver's tolerance and |G| <= tol; |dG/dlambda|
   along the Newton direction below singular times its scale is
   LDPMP_ESINGULAR. */
typedef struct {
  void *content;
  /* optional: before the first evaluation (committed state in s) */
  int (*begin)(void *content, const ldpmp_solver *s, const double *P,
               const double *Fref, double lambda0);
  double (*value)(void *content, const ldpmp_solver *s, const double *P,
                  const double *Fref, double lambda);
  void (*gradient)(void *content, const ldpmp_solver *s, const double *P,
                   const double *Fref, double lambda, double *w, double *wl);
  double tol;
  double singular;
  const char *name;          /* in messages: "indirect control" */
  const char *unit;          /* of G */
  const char *singular_hint; /* why a singular constraint happens */
} ldpmp_bordered_constraint;

int ldpmp_solver_bordered_(ldpmp_solver *s, double t0, double t1,
                           ldpmp_bordered_constraint *con, double *lambda,
                           ldpmp_solver_stats *st);
/* the pattern: P (prescribed DOFs) and Fref (force DOFs) at lambda = 1 */
void ldpmp_solver_pattern_(const ldpmp_solver *s, double *P, double *Fref);
/* evaluate the lattice at s->v_trial with the solver's tangent: s->f,
   s->k_full, s->g_trial (for tests of a constraint's derivative) */
int ldpmp_solver_bordered_evaluate_(ldpmp_solver *s, double dt,
                                    ldpmp_lattice_stats *acc);

/* control_dissipation.c: the constraint's state (for its unit test) */
typedef struct {
  double tau, lambda0, R0, Fv0;
  double *u, *y; /* dof_count each */
  ldpmp_bordered_constraint *con;
} ldpmp_solver_dissipation_;
int ldpmp_solver_dissipation_init_(const ldpmp_solver *s, double tau,
                                   ldpmp_solver_dissipation_ *x,
                                   ldpmp_bordered_constraint *con);
void ldpmp_solver_dissipation_free_(ldpmp_solver_dissipation_ *x);

/* Set the facet law's environmental shift factors of the interval
 * [t0, t1] on the lattice (no-op without an environment). solver.c */
int ldpmp_solver_apply_environment(ldpmp_solver *s, double t0, double t1);

#endif
