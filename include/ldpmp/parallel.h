/**
 * @file parallel.h
 * @brief The communicator of a distributed run, behind one operation table.
 *
 * A run started as `mpiexec -n P ldpmp run FILE` has P ranks. Every rank
 * holds the whole mesostructure and the boundary conditions (replicated);
 * each rank advances, commits and assembles only the facets of the
 * tetrahedra it owns (their state is current on that rank alone, gathered
 * on rank 0 for output and checkpoints), and the PETSc backend solves the
 * distributed linear system (docs/parallel.md). An ldpmp_comm {content, ops} binds the
 * operations this needs: src/parallel/comm.c is the serial communicator
 * (one rank, every operation a no-op), src/parallel/comm_mpi.c the MPI
 * adapter (the only file that calls MPI directly).
 *
 * Every operation is collective: all ranks call it in the same order.
 */
#ifndef LDPMP_PARALLEL_H
#define LDPMP_PARALLEL_H

#include <stddef.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

/** Operation table of a communicator. */
typedef struct ldpmp_comm_ops {
  const char *name;
  int (*rank)(const void *content);
  int (*size)(const void *content);
  /** x[0..n) <- the sum over ranks of x, added in rank order on rank 0
   *  and broadcast, so that every rank holds the same bits whatever the
   *  MPI library's reduction algorithm. */
  int (*sum)(void *content, double *x, size_t n);
  /** buf[0..bytes) of rank @p root to every rank. */
  int (*broadcast)(void *content, void *buf, size_t bytes, int root);
  /** send[0..bytes) of every rank to rank @p root, stored there in rank
   *  order in recv (counts[r] bytes from rank r; recv and counts are read
   *  on the root only; on the root, send may be its own place in recv). */
  int (*gather)(void *content, const void *send, size_t bytes, void *recv,
                const size_t *counts, int root);
  /** The lowest rank whose @p status is not LDPMP_SUCCESS (-1: none) and,
   *  in *agreed, its status (LDPMP_SUCCESS: none), on every rank. */
  int (*first_failure)(void *content, int status, int *agreed);
  /** End every rank at once with exit status @p code (no return). */
  void (*abort)(void *content, int code);
  /** optional: bytes moved between ranks by the calls above so far (sent
   *  plus received over all ranks; 0 on one rank) */
  double (*bytes)(const void *content);
} ldpmp_comm_ops;

/** A communicator: adapter content bound by its operation table. */
typedef struct ldpmp_comm {
  void *content;
  const ldpmp_comm_ops *ops;
} ldpmp_comm;

/**
 * Start the communicator of this process: when it was launched by an MPI
 * launcher (mpiexec, detected by the launcher's environment), MPI is
 * initialised (and finalised at exit); otherwise, and in a build without
 * MPI, the serial communicator. A build without MPI launched on more than
 * one rank returns LDPMP_EUNSUPPORTED. Idempotent.
 */
int ldpmp_comm_start(void);

/** The communicator of all ranks (the serial one before ldpmp_comm_start
 *  or without an MPI launcher). Never NULL. */
const ldpmp_comm *ldpmp_comm_world(void);

/** Convenience: rank and size of @p c. */
int ldpmp_comm_rank(const ldpmp_comm *c);
int ldpmp_comm_size(const ldpmp_comm *c);
int ldpmp_comm_sum(const ldpmp_comm *c, double *x, size_t n);
int ldpmp_comm_broadcast(const ldpmp_comm *c, void *buf, size_t bytes,
                         int root);
/** send[0..bytes) of every rank to @p root, in rank order in recv
 *  (counts[r] bytes from rank r, read on the root only; one rank: a copy). */
int ldpmp_comm_gather(const ldpmp_comm *c, const void *send, size_t bytes,
                      void *recv, const size_t *counts, int root);
/** The agreed status of a step that may have failed on some ranks: the
 *  status of the lowest failing rank (LDPMP_SUCCESS if none), whose error
 *  message is copied to every rank (ldpmp_error_message), so that all
 *  ranks take the same branch and report the same cause. */
int ldpmp_comm_agree(const ldpmp_comm *c, int status);
/** Bytes moved between ranks by @p c's operations so far (0: one rank or
 *  not counted). PETSc's own messages (matrix-vector products, the
 *  assembly stash) are not included. */
double ldpmp_comm_bytes(const ldpmp_comm *c);
/** Of ldpmp_comm_bytes: the bytes gathered onto this rank as the root of
 *  ldpmp_comm_gather (the state written by rank 0: frames, checkpoints). */
double ldpmp_comm_gathered_bytes(const ldpmp_comm *c);
/** End all ranks with exit status @p code (serial: exit). */
void ldpmp_comm_abort(const ldpmp_comm *c, int code);

LDPMP_END_DECLS
#endif /* LDPMP_PARALLEL_H */
