/**
 * @file comm_mpi.c
 * @brief The MPI adapter of ldpmp_comm (the only file that calls MPI
 *        directly; PETSc runs on the same MPI_COMM_WORLD): start under an
 *        MPI launcher, sums in a fixed rank order, broadcasts, the lowest
 *        failing rank, abort. MPI is finalised at exit, after PETSc.
 */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "config.h"
#include "ldpmp/parallel.h"
#include "parallel/comm_impl.h"

typedef struct {
  MPI_Comm comm;
  int rank, size;
  double *gather; /* size * capacity doubles on rank 0 */
  size_t capacity;
  double bytes; /* moved between ranks (all ranks' sends and receives) */
} mpi_comm;

static mpi_comm world_mpi;
static int mpi_started; /* 1: ldpmp called MPI_Init */

static int m_rank(const void *c) { return ((const mpi_comm *)c)->rank; }
static int m_size(const void *c) { return ((const mpi_comm *)c)->size; }

#define MCHK(call, what)                                                     \
  do {                                                                       \
    if ((call) != MPI_SUCCESS) {                                             \
      return LDPMP_ERROR(LDPMP_EFAILED, "MPI: %s failed", what);             \
    }                                                                        \
  } while (0)

/* rank 0 gathers every rank's x and adds them in rank order, then
   broadcasts: the same bits on every rank for a given P */
static int m_sum(void *content, double *x, size_t n) {
  mpi_comm *c = content;
  const size_t chunk = (size_t)INT_MAX / 2;
  for (size_t off = 0; off < n; off += chunk) {
    size_t m = n - off < chunk ? n - off : chunk;
    if (c->rank == 0 && m > c->capacity) {
      free(c->gather);
      c->gather = malloc((size_t)c->size * m * sizeof(double));
      c->capacity = c->gather ? m : 0;
    }
    int ok = c->rank != 0 || c->gather != NULL;
    MCHK(MPI_Bcast(&ok, 1, MPI_INT, 0, c->comm), "MPI_Bcast");
    if (!ok) {
      return LDPMP_ERROR(LDPMP_ENOMEM, "MPI sum: out of memory on rank 0");
    }
    MCHK(MPI_Gather(x + off, (int)m, MPI_DOUBLE, c->gather, (int)m,
                    MPI_DOUBLE, 0, c->comm),
         "MPI_Gather");
    if (c->rank == 0) {
      for (size_t i = 0; i < m; i++) {
        double s = c->gather[i];
        for (int r = 1; r < c->size; r++) {
          s += c->gather[(size_t)r * m + i];
        }
        x[off + i] = s;
      }
    }
    MCHK(MPI_Bcast(x + off, (int)m, MPI_DOUBLE, 0, c->comm), "MPI_Bcast");
    /* P - 1 ranks send m doubles and receive m back */
    c->bytes += 2.0 * (double)(c->size - 1) * (double)m * sizeof(double);
  }
  return LDPMP_SUCCESS;
}

static int m_broadcast(void *content, void *buf, size_t bytes, int root) {
  mpi_comm *c = content;
  const size_t chunk = (size_t)INT_MAX / 2;
  for (size_t off = 0; off < bytes; off += chunk) {
    size_t m = bytes - off < chunk ? bytes - off : chunk;
    MCHK(MPI_Bcast((char *)buf + off, (int)m, MPI_BYTE, root, c->comm),
         "MPI_Bcast");
    c->bytes += (double)(c->size - 1) * (double)m;
  }
  return LDPMP_SUCCESS;
}

/* every rank's bytes to the root, in rank order (MPI_Gatherv: counts and
   displacements are ints, so a rank's part must stay under 2 GiB) */
static int m_gather(void *content, const void *send, size_t bytes,
                    void *recv, const size_t *counts, int root) {
  mpi_comm *c = content;
  int *cnt = NULL, *dsp = NULL, ok = bytes <= (size_t)INT_MAX;
  if (c->rank == root) {
    cnt = malloc(2 * (size_t)c->size * sizeof(int));
    dsp = cnt ? cnt + c->size : NULL;
    size_t off = 0;
    for (int r = 0; cnt && r < c->size; r++) {
      ok = ok && counts[r] <= (size_t)INT_MAX && off <= (size_t)INT_MAX;
      cnt[r] = (int)counts[r];
      dsp[r] = (int)off;
      off += counts[r];
    }
    ok = ok && cnt != NULL;
  }
  int all = 0;
  if (MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, c->comm) != MPI_SUCCESS) {
    free(cnt);
    return LDPMP_ERROR(LDPMP_EFAILED, "MPI: MPI_Allreduce failed");
  }
  if (!all) {
    free(cnt);
    return LDPMP_ERROR(LDPMP_ENOMEM, "MPI gather: out of memory or more "
                       "than 2 GiB from one rank");
  }
  /* the root's part already in its place of recv: MPI_IN_PLACE (MPI
     forbids aliased send and receive buffers) */
  const void *sb = send;
  if (c->rank == root && (const char *)send == (char *)recv + dsp[root]) {
    sb = MPI_IN_PLACE;
  }
  int e = MPI_Gatherv(sb, (int)bytes, MPI_BYTE, recv, cnt, dsp, MPI_BYTE,
                      root, c->comm);
  free(cnt);
  if (e != MPI_SUCCESS) {
    return LDPMP_ERROR(LDPMP_EFAILED, "MPI: MPI_Gatherv failed");
  }
  /* the agreement (an int each way), and every rank but the root sends
     its part: the total is known on the root (which reports it) */
  c->bytes += 2.0 * (double)(c->size - 1) * sizeof(int);
  if (c->rank != root) {
    c->bytes += (double)bytes;
  } else {
    for (int r = 0; r < c->size; r++) {
      c->bytes += r == root ? 0.0 : (double)counts[r];
    }
  }
  return LDPMP_SUCCESS;
}

static int m_first_failure(void *content, int status, int *agreed) {
  mpi_comm *c = content;
  int *all = malloc((size_t)c->size * sizeof(int));
  if (!all) {
    /* cannot agree: end the run rather than let the ranks diverge */
    MPI_Abort(c->comm, 1);
    return 0;
  }
  if (MPI_Allgather(&status, 1, MPI_INT, all, 1, MPI_INT, c->comm) !=
      MPI_SUCCESS) {
    free(all);
    MPI_Abort(c->comm, 1);
    return 0;
  }
  c->bytes += (double)c->size * (double)(c->size - 1) * sizeof(int);
  int who = -1;
  *agreed = LDPMP_SUCCESS;
  for (int r = 0; r < c->size && who < 0; r++) {
    if (all[r] != LDPMP_SUCCESS) {
      who = r;
      *agreed = all[r];
    }
  }
  free(all);
  return who;
}

static void m_abort(void *content, int code) {
  mpi_comm *c = content;
  fflush(stdout);
  fflush(stderr);
  MPI_Abort(c->comm, code);
  exit(code);
}

static double m_bytes(const void *content) {
  return ((const mpi_comm *)content)->bytes;
}

static const ldpmp_comm_ops mpi_ops = {
    .name = "mpi",
    .rank = m_rank,
    .size = m_size,
    .sum = m_sum,
    .broadcast = m_broadcast,
    .gather = m_gather,
    .first_failure = m_first_failure,
    .abort = m_abort,
    .bytes = m_bytes,
};

static void finalize_mpi(void) {
  int done = 0;
  MPI_Finalized(&done);
  free(world_mpi.gather);
  world_mpi.gather = NULL;
  if (mpi_started && !done) {
    MPI_Finalize();
  }
  mpi_started = 0;
}

/* launched by mpiexec (OpenMPI, MPICH/Hydra or a PMIx launcher) */
static int under_launcher(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") ||
         getenv("PMIX_RANK");
}

int ldpmp_comm_start(void) {
  if (mpi_started || !under_launcher()) {
    return LDPMP_SUCCESS;
  }
  int done = 0;
  MPI_Initialized(&done);
  if (!done) {
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
      return LDPMP_ERROR(LDPMP_EFAILED, "MPI_Init failed");
    }
    mpi_started = 1;
    /* registered before PETSc's handler, so it runs after PetscFinalize */
    atexit(finalize_mpi);
  }
  world_mpi.comm = MPI_COMM_WORLD;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_mpi.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_mpi.size);
  if (world_mpi.size > 1) {
    ldpmp_comm c = {&world_mpi, &mpi_ops};
    ldpmp_comm_set_world_(&c);
  }
  return LDPMP_SUCCESS;
}
