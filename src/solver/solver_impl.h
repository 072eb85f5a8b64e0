/* Private: solver internals shared by solver.c and io/checkpoint.c. */
#ifndef LDPMP_SOLVER_IMPL_H
#define LDPMP_SOLVER_IMPL_H

#include "ldpmp/solver.h"

#define LDPMP_DOF_SLAVE 3 /* internal kind of a node DOF tied to a platen */

/* "ux" .. "rz": names of the 6 DOF components in messages (bc.c) */
extern const char *const solver_component_name[6];

typedef struct {
  double x[3];        /* master position (m) */
  ldpmp_contact contact;
  int normal_axis;
  size_t *nodes;
  size_t count;
} ldpmp_platen;

struct ldpmp_bc {
  const ldpmp_mesh *mesh;
  size_t node_count;
  size_t platen_count, platen_cap;
  ldpmp_platen *platen;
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
  size_t ndof, next, nred;
  /* node DOF -> extended DOFs */
  size_t *dep_ptr, *dep_ext;
  double *dep_coef;
  long *red_index; /* per extended DOF, -1 if prescribed/slave */
  long *red_ext;   /* reduced -> extended */
  /* reduced pattern and scatter from the full pattern */
  int *rcolptr, *rrowind;
  size_t rnnz;
  size_t nscatter;
  size_t *sc_full, *sc_red;
  double *sc_coef;
  int *rdiag; /* position of each diagonal entry */
  double regularisation;
  /* largest force scale of a converged step: the residual tolerance is
   * relative to it, so that it does not shrink to nothing as a specimen
   * separates (or a load relaxes) */
  double force_scale_max, force_scale_trial;
  ldpmp_linsolve *ls;
  int have_factor;
  /* vectors */
  double *u, *f, *kfull, *kred, *R, *du;
  double *v, *v_trial, *v_best; /* extended values committed / trial */
  double *g, *g_trial;          /* generalised forces */
  double force_floor;
  double time; /* committed */
  double external_work;
  const ldpmp_environment *env; /* NULL: no environmental shift */
};

/* solver.c: u = T v, g = T^T f and the factorisation of the reduced
   tangent assembled from s->kfull (for src/solver/control_*.c) */
void ldpmp_solver_expand_(const ldpmp_solver *s, const double *v, double *u);
void ldpmp_solver_contract_(const ldpmp_solver *s, const double *f, double *g);
int ldpmp_solver_factorize_(ldpmp_solver *s);

/* Set the facet law's environmental shift factors of the interval
 * [t0, t1] on the lattice (no-op without an environment). solver.c */
int ldpmp_solver_apply_environment(ldpmp_solver *s, double t0, double t1);

#endif
