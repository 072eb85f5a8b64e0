/**
 * @file lattice_dist.c
 * @brief The lattice of a distributed run: each rank owns the elements
 *        (tetrahedra, or cells) whose first node it owns and alone
 *        advances, commits and assembles their facets; the state of the
 *        other ranks' facets is not kept current on this rank (no exchange
 *        at the commit). Forces, facet statistics, energies and the energy
 *        released by crack exclusion are summed over the ranks in rank
 *        order; the committed state of every facet is gathered on rank 0
 *        only when it is written (frames, checkpoints). SI units.
 */
#include "lattice/lattice_impl.h"

/* bytes of one facet's committed record (state, strains, stresses) and of
   one element's (crack exclusion: offset, row change, stress sum, weights,
   committed weights, released energy) */
static size_t facet_record(void) {
  return sizeof(ldpmp_facet_state) + 8 * sizeof(double);
}
static size_t elem_record(const ldpmp_lattice *L) {
  if (!L->exclude_crack || !L->elem_voff) {
    return 0;
  }
  return (50 + (L->elem_rel ? 1 : 0)) * sizeof(double);
}

int ldpmp_lattice_distribute(ldpmp_lattice *L, const ldpmp_comm *comm,
                             const int *node_owner) {
  int ranks = ldpmp_comm_size(comm);
  if (ranks <= 1) {
    return LDPMP_SUCCESS;
  }
  free(L->elem_mine);
  free(L->elem_owner);
  free(L->facet_owner);
  free(L->sync_buf);
  free(L->rank_bytes);
  L->sync_buf = NULL;
  L->elem_mine = calloc(L->elem_count + 1, 1);
  L->elem_owner = malloc((L->elem_count + 1) * sizeof(int));
  L->facet_owner = malloc((L->facet_count + 1) * sizeof(int));
  L->rank_bytes = calloc((size_t)ranks, sizeof(size_t));
  if (!L->elem_mine || !L->elem_owner || !L->facet_owner || !L->rank_bytes) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory");
  }
  L->comm = comm;
  L->gathered = 1; /* the state every rank starts from */
  L->rank = ldpmp_comm_rank(comm);
  L->ranks = ranks;
  size_t frec = facet_record(), erec = elem_record(L);
  for (size_t e = 0; e < L->elem_count; e++) {
    int r = node_owner[L->elem_nodes[L->elem_node_ptr[e]]];
    if (r < 0 || r >= ranks) {
      return LDPMP_ERROR(LDPMP_EINVAL, "lattice: node %zu on rank %d of %d",
                         L->elem_nodes[L->elem_node_ptr[e]], r, ranks);
    }
    L->elem_mine[e] = (unsigned char)(r == L->rank);
    L->elem_owner[e] = r;
    L->rank_bytes[r] += erec;
    for (size_t p = L->elem_facet_ptr[e]; p < L->elem_facet_ptr[e + 1]; p++) {
      L->facet_owner[L->elem_facets[p]] = r;
      L->rank_bytes[r] += frec;
    }
  }
  return LDPMP_SUCCESS;
}

int ldpmp_lattice_facet_is_local(const ldpmp_lattice *lat, size_t facet) {
  return !lat->facet_owner || lat->facet_owner[facet] == lat->rank;
}

/* the records of rank r's facets (facet order), then of its elements
   (element order): packed from the lattice (pack) or into it */
static void records(ldpmp_lattice *L, int r, char *buf, int pack) {
  size_t frec = facet_record(), erec = elem_record(L);
  const size_t ss = sizeof(ldpmp_facet_state), d4 = 4 * sizeof(double);
  char *p = buf;
  for (size_t k = 0; k < L->facet_count; k++) {
    if (L->facet_owner[k] != r) {
      continue;
    }
    void *f[3] = {&L->st_old[k], L->eps_old + 4 * k, L->sig_old + 4 * k};
    size_t n[3] = {ss, d4, d4};
    for (int q = 0, off = 0; q < 3; off += (int)n[q], q++) {
      if (pack) {
        memcpy(p + off, f[q], n[q]);
      } else {
        memcpy(f[q], p + off, n[q]);
      }
    }
    p += frec;
  }
  for (size_t e = 0; erec > 0 && e < L->elem_count; e++) {
    if (L->elem_owner[e] != r) {
      continue;
    }
    void *f[6] = {L->elem_voff + e, L->elem_dbv + 24 * e, L->elem_hs + e,
                  L->facet_vw + 12 * e, L->facet_wst + 12 * e,
                  L->elem_rel ? L->elem_rel + e : NULL};
    size_t n[6] = {8, 24 * 8, 8, 12 * 8, 12 * 8, L->elem_rel ? 8 : 0};
    for (int q = 0, off = 0; q < 6; off += (int)n[q], q++) {
      if (n[q] == 0) {
        continue;
      }
      if (pack) {
        memcpy(p + off, f[q], n[q]);
      } else {
        memcpy(f[q], p + off, n[q]);
      }
    }
    p += erec;
  }
}

int ldpmp_lattice_gather_state(ldpmp_lattice *L) {
  if (!L->comm || L->gathered) {
    return LDPMP_SUCCESS;
  }
  size_t total = 0, mine = L->rank_bytes[L->rank];
  for (int r = 0; r < L->ranks; r++) {
    total += L->rank_bytes[r];
  }
  /* the root receives every rank's records, the others send their own
     (freed after the gather: frames and checkpoints are rare) */
  L->sync_buf = malloc((L->rank == 0 ? total : mine) + 1);
  int rc = L->sync_buf ? LDPMP_SUCCESS
                       : LDPMP_ERROR(LDPMP_ENOMEM, "lattice: out of memory "
                                     "for the state gathered on rank 0");
  if ((rc = ldpmp_comm_agree(L->comm, rc)) != LDPMP_SUCCESS) {
    free(L->sync_buf);
    L->sync_buf = NULL;
    return rc;
  }
  /* rank 0's own records are current in place (its part of the receive
     buffer is not read) */
  if (L->rank != 0) {
    records(L, L->rank, L->sync_buf, 1);
  }
  rc = ldpmp_comm_gather(L->comm, L->sync_buf, mine, L->sync_buf,
                         L->rank_bytes, 0);
  if (!rc && L->rank == 0) {
    size_t off = L->rank_bytes[0];
    for (int r = 1; r < L->ranks; r++) {
      records(L, r, L->sync_buf + off, 0);
      off += L->rank_bytes[r];
    }
  }
  free(L->sync_buf);
  L->sync_buf = NULL;
  L->gathered = rc == LDPMP_SUCCESS;
  return rc;
}

int lattice_dist_sum(ldpmp_lattice *L, double *f_int,
                     ldpmp_lattice_stats *stats) {
  int rc = ldpmp_comm_sum(L->comm, f_int, L->dof_count);
  if (rc || !stats) {
    return rc;
  }
  /* counters summed (the step controls of every rank see the same
     numbers); the times stay this rank's own */
  ldpmp_facet_stats *s = &stats->facet;
  double c[6] = {(double)s->advances, (double)s->steps, (double)s->rhs_evals,
                 (double)s->jac_evals, (double)s->failures,
                 (double)s->damage_solves};
  if ((rc = ldpmp_comm_sum(L->comm, c, 6)) != 0) {
    return rc;
  }
  s->advances = (long)c[0];
  s->steps = (long)c[1];
  s->rhs_evals = (long)c[2];
  s->jac_evals = (long)c[3];
  s->failures = (long)c[4];
  s->damage_solves = (long)c[5];
  return LDPMP_SUCCESS;
}

int lattice_dist_agree(const ldpmp_lattice *L, int status) {
  return ldpmp_comm_agree(L->comm, status);
}

/* x[0..n) summed over the ranks in rank order (every rank the same bits);
   a failed exchange leaves the ranks inconsistent: the run ends */
void lattice_dist_reduce(const ldpmp_lattice *L, double *x, size_t n) {
  if (L->comm && ldpmp_comm_sum(L->comm, x, n) != LDPMP_SUCCESS) {
    ldpmp_log_error("%s", ldpmp_error_message());
    ldpmp_comm_abort(L->comm, 1);
  }
}
