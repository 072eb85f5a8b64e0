/**
 * @file linsolve_petsc_dist.c
 * @brief The distributed layout of the PETSc adapter (more than one rank on
 *        PETSC_COMM_WORLD): the nodes split among the ranks by PT-Scotch
 *        (PETSc's MatPartitioning) or recursive coordinate bisection and
 *        renumbered so that each rank owns a contiguous block of rows; the
 *        MPIAIJ matrix (block size 6) preallocated from the replicated
 *        pattern, the scatter of the solution to every rank; each rank's
 *        part of the tangent added into the matrix. Part of the PETSc
 *        adapter (linsolve_petsc.c), split from it by responsibility.
 */
#include "config.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "solver/linsolve_petsc_impl.h"
#include "solver/partition.h"
/* ---------------------------------------------------- distributed layout */

/* node owners by PT-Scotch (PETSc's MatPartitioning on the node graph),
   computed by rank 0 alone on the whole graph and broadcast: the parallel
   graph algorithms give a different partition from run to run, one
   process the same one (so a run, and its restart, are repeatable) */
static int scotch_on_rank0(size_t nb, const int *gp, const int *ga,
                           int parts, int *owner) {
  PetscInt *ia, *ja;
  PetscInt nz = gp[nb];
  PCHK(PetscMalloc1(nb + 1, &ia));
  PCHK(PetscMalloc1(nz + 1, &ja));
  for (size_t b = 0; b <= nb; b++) {
    ia[b] = gp[b];
  }
  for (PetscInt q = 0; q < nz; q++) {
    ja[q] = ga[q];
  }
  Mat adj;
  MatPartitioning part;
  IS is;
  PCHK(MatCreateMPIAdj(PETSC_COMM_SELF, (PetscInt)nb, (PetscInt)nb, ia, ja,
                       NULL, &adj));
  PCHK(MatPartitioningCreate(PETSC_COMM_SELF, &part));
  PCHK(MatPartitioningSetAdjacency(part, adj));
  PCHK(MatPartitioningSetNParts(part, parts));
  PCHK(MatPartitioningSetType(part, MATPARTITIONINGPTSCOTCH));
  PCHK(MatPartitioningSetFromOptions(part));
  PCHK(MatPartitioningApply(part, &is));
  const PetscInt *w;
  PCHK(ISGetIndices(is, &w));
  for (size_t b = 0; b < nb; b++) {
    owner[b] = (int)w[b];
  }
  PCHK(ISRestoreIndices(is, &w));
  ISDestroy(&is);
  MatPartitioningDestroy(&part);
  MatDestroy(&adj);
  return LDPMP_SUCCESS;
}

static int partition_ptscotch(petsc_solver *s, size_t nb, const int *gp,
                              const int *ga, int *owner) {
  int rc = s->rank == 0 ? scotch_on_rank0(nb, gp, ga, s->size, owner)
                        : LDPMP_SUCCESS;
  char msg[512] = "";
  if (rc) {
    snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
  }
  MPI_Bcast(&rc, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  MPI_Bcast(msg, sizeof msg, MPI_CHAR, 0, PETSC_COMM_WORLD);
  if (rc) {
    return LDPMP_ERROR(rc, "partition (PT-Scotch): %s", msg);
  }
  MPI_Bcast(owner, (int)nb, MPI_INT, 0, PETSC_COMM_WORLD);
  return LDPMP_SUCCESS;
}

/* the owner of every block (PT-Scotch or recursive coordinate bisection,
   both edge cuts logged), then the blocks renumbered rank by rank */
int petsc_dist_layout(petsc_solver *s, const ldpmp_linsolve_config *cfg) {
  size_t nb = cfg->block_count;
  int *gp = NULL, *ga = NULL, *rcb = malloc((nb + 1) * sizeof(int));
  PetscInt *perm = malloc((nb + 1) * sizeof(PetscInt));
  s->owner = malloc((nb + 1) * sizeof(int));
  if (!rcb || !perm || !s->owner) {
    free(rcb);
    free(perm);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  int rc = ldpmp_partition_graph(nb, cfg->n, cfg->colptr, cfg->rowind,
                                 cfg->block_dof, &gp, &ga);
  rc = rc ? rc : ldpmp_partition_rcb(nb, cfg->block_xyz, s->size, rcb);
  int scotch = strcmp(s->opt.partition, "ptscotch") == 0;
  if (!rc && scotch) {
    rc = partition_ptscotch(s, nb, gp, ga, s->owner);
  } else if (!rc) {
    memcpy(s->owner, rcb, nb * sizeof(int));
  }
  if (!rc) {
    size_t edges = 0, cut_r = ldpmp_partition_cut(nb, gp, ga, rcb, &edges);
    size_t cut = ldpmp_partition_cut(nb, gp, ga, s->owner, NULL);
    ldpmp_log_info("linear solver (petsc): %zu nodes and platens on %d ranks "
                   "by %s, "
                   "edge cut %zu of %zu node-graph edges (%.2f %%; "
                   "recursive coordinate bisection: %zu)",
                   nb, (int)s->size, scotch ? "PT-Scotch" : "coordinate "
                   "bisection", cut, edges,
                   edges ? 100.0 * (double)cut / (double)edges : 0.0, cut_r);
  }
  free(gp);
  free(ga);
  free(rcb);
  if (rc) {
    free(perm);
    return rc;
  }
  /* rank by rank, blocks in their original order */
  PetscInt next = 0;
  for (int r = 0; r < s->size; r++) {
    if (r == s->rank) {
      s->rstart = 6 * next;
    }
    for (size_t b = 0; b < nb; b++) {
      if (s->owner[b] == r) {
        perm[b] = next++;
      }
    }
    if (r == s->rank) {
      s->rend = 6 * next;
    }
  }
  for (size_t i = 0; i < s->n; i++) {
    long d = cfg->block_dof[i];
    s->full_of[i] = 6 * (long)perm[d / 6] + d % 6;
  }
  free(perm);
  return LDPMP_SUCCESS;
}

/* the MPIAIJ matrix preallocated from the full (replicated) pattern, the
   decoupled rows of this rank, the scatter of the solution to all ranks */
int petsc_dist_matrix(petsc_solver *s, const PetscInt *pi,
                              const PetscInt *pj) {
  PetscInt nl = s->rend - s->rstart;
  PetscInt *dn = calloc((size_t)nl + 1, sizeof(PetscInt));
  PetscInt *on = calloc((size_t)nl + 1, sizeof(PetscInt));
  s->row_fixed = calloc((size_t)nl + 1, 1);
  s->fixed_rows = malloc(((size_t)nl + 1) * sizeof(PetscInt));
  s->colrows = malloc((s->n + 1) * sizeof(PetscInt));
  s->colvals = malloc((s->n + 1) * sizeof(double));
  if (!dn || !on || !s->row_fixed || !s->fixed_rows || !s->colrows ||
      !s->colvals) {
    free(dn);
    free(on);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  for (PetscInt r = s->rstart; r < s->rend; r++) {
    for (PetscInt q = pi[r]; q < pi[r + 1]; q++) {
      int in = pj[q] >= s->rstart && pj[q] < s->rend;
      dn[r - s->rstart] += in;
      on[r - s->rstart] += !in;
    }
    s->row_fixed[r - s->rstart] = 1;
  }
  for (size_t i = 0; i < s->n; i++) {
    long r = s->full_of[i];
    if (r >= s->rstart && r < s->rend) {
      s->row_fixed[r - s->rstart] = 0;
    }
  }
  s->fixed_local = 0;
  for (PetscInt r = 0; r < nl; r++) {
    if (s->row_fixed[r]) {
      s->fixed_rows[s->fixed_local++] = s->rstart + r;
    }
  }
  PetscErrorCode e = MatCreate(PETSC_COMM_WORLD, &s->A);
  e = e ? e : MatSetSizes(s->A, nl, nl, (PetscInt)s->N, (PetscInt)s->N);
  e = e ? e : MatSetBlockSize(s->A, 6);
  e = e ? e : MatSetType(s->A, MATMPIAIJ);
  /* this rank's rows of the replicated CSR: the pattern itself (the
     matrix comes out assembled, zero, with every entry of the pattern) */
  PetscInt *ii = malloc(((size_t)nl + 1) * sizeof(PetscInt));
  if (!ii) {
    free(dn);
    free(on);
    return LDPMP_ERROR(LDPMP_ENOMEM, "linsolve (petsc): out of memory");
  }
  for (PetscInt r = 0; r <= nl; r++) {
    ii[r] = pi[s->rstart + r] - pi[s->rstart];
  }
  e = e ? e : MatMPIAIJSetPreallocation(s->A, 0, dn, 0, on);
  e = e ? e : MatMPIAIJSetPreallocationCSR(s->A, ii, pj + pi[s->rstart],
                                           NULL);
  free(ii);
  e = e ? e : MatSetOption(s->A, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE);
  free(dn);
  free(on);
  e = e ? e : MatCreateVecs(s->A, &s->x, &s->b);
  e = e ? e : VecScatterCreateToAll(s->x, &s->toall, &s->xall);
  e = e ? e : KSPCreate(PETSC_COMM_WORLD, &s->ksp);
  if (e) {
    return LDPMP_ERROR(LDPMP_ENUMERIC, "linsolve (petsc): distributed matrix "
                       "of %zu rows not created (PETSc error %d)", s->N,
                       (int)e);
  }
  return LDPMP_SUCCESS;
}

/* every rank adds its part of the tangent, column by column (entries of
   other ranks' rows travel through PETSc's stash); the decoupled rows get
   the mean diagonal of the assembled matrix */
int petsc_dist_assemble(petsc_solver *s, const double *values) {
  PCHK(MatZeroEntries(s->A)); /* keeps the pattern */
  for (size_t j = 0; j < s->n; j++) {
    PetscInt col = (PetscInt)s->full_of[j], m = 0;
    for (int p = s->colptr[j]; p < s->colptr[j + 1]; p++) {
      if (values[p] != 0.0) {
        s->colrows[m] = (PetscInt)s->full_of[s->rowind[p]];
        s->colvals[m++] = values[p];
      }
    }
    if (m > 0) {
      PCHK(MatSetValues(s->A, m, s->colrows, 1, &col, s->colvals,
                        ADD_VALUES));
    }
  }
  PCHK(MatAssemblyBegin(s->A, MAT_FINAL_ASSEMBLY));
  PCHK(MatAssemblyEnd(s->A, MAT_FINAL_ASSEMBLY));
  PCHK(MatGetDiagonal(s->A, s->x));
  const PetscScalar *d;
  double local = 0.0, dm = 0.0;
  PCHK(VecGetArrayRead(s->x, &d));
  for (PetscInt r = 0; r < s->rend - s->rstart; r++) {
    local += s->row_fixed[r] ? 0.0 : fabs(d[r]);
  }
  PCHK(VecRestoreArrayRead(s->x, &d));
  MPI_Allreduce(&local, &dm, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  dm /= (double)s->n;
  if (!(dm > 0.0)) {
    dm = 1.0;
  }
  for (size_t f = 0; f < s->fixed_local; f++) {
    PCHK(MatSetValue(s->A, s->fixed_rows[f], s->fixed_rows[f], dm,
                     ADD_VALUES));
  }
  PCHK(MatAssemblyBegin(s->A, MAT_FINAL_ASSEMBLY));
  PCHK(MatAssemblyEnd(s->A, MAT_FINAL_ASSEMBLY));
  return LDPMP_SUCCESS;
}


/* ------------------------------------------------ preconditioner reuse */

int petsc_reuse_defaults(void) {
  PetscBool set = PETSC_FALSE;
  PCHK(PetscOptionsHasName(NULL, NULL, "-pc_gamg_reuse_interpolation",
                           &set));
  if (!set) {
    PCHK(PetscOptionsSetValue(NULL, "-pc_gamg_reuse_interpolation",
                              "false"));
  }
  return LDPMP_SUCCESS;
}

/* 64-bit digest of the value bits, position-dependent (FNV-1a per word) */
static uint64_t values_digest(const double *v, size_t n) {
  uint64_t h = 1469598103934665603ULL;
  for (size_t p = 0; p < n; p++) {
    uint64_t w;
    memcpy(&w, v + p, sizeof w);
    h = (h ^ w) * 1099511628211ULL;
    h ^= h >> 29;
  }
  return h;
}

int petsc_same_tangent(petsc_solver *s, const double *values) {
  uint64_t h = values_digest(values, s->nnz);
  int same = s->have_digest && h == (uint64_t)s->tangent_digest;
  if (s->dist) {
    int all = same;
    MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
    same = all;
  }
  s->tangent_digest = (unsigned long long)h;
  s->have_digest = 1;
  return same;
}
