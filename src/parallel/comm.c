/**
 * @file comm.c
 * @brief The serial communicator (one rank) and the ldpmp_comm_* calls
 *        that dispatch through a communicator's operation table; the
 *        agreement of a status across ranks (with the failing rank's
 *        message) is built on the table's first_failure and broadcast.
 */
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "ldpmp/parallel.h"
#include "parallel/comm_impl.h"

static int serial_rank(const void *c) {
  (void)c;
  return 0;
}
static int serial_size(const void *c) {
  (void)c;
  return 1;
}
static int serial_sum(void *c, double *x, size_t n) {
  (void)c;
  (void)x;
  (void)n;
  return LDPMP_SUCCESS;
}
static int serial_broadcast(void *c, void *buf, size_t bytes, int root) {
  (void)c;
  (void)buf;
  (void)bytes;
  (void)root;
  return LDPMP_SUCCESS;
}
static int serial_gather(void *c, const void *send, size_t bytes, void *recv,
                         const size_t *counts, int root) {
  (void)c;
  (void)counts;
  (void)root;
  if (bytes > 0 && recv != send) {
    memmove(recv, send, bytes);
  }
  return LDPMP_SUCCESS;
}
static int serial_first_failure(void *c, int status, int *agreed) {
  (void)c;
  *agreed = status;
  return status ? 0 : -1;
}
static void serial_abort(void *c, int code) {
  (void)c;
  exit(code);
}

static const ldpmp_comm_ops serial_ops = {
    .name = "serial",
    .rank = serial_rank,
    .size = serial_size,
    .sum = serial_sum,
    .broadcast = serial_broadcast,
    .gather = serial_gather,
    .first_failure = serial_first_failure,
    .abort = serial_abort,
};

static ldpmp_comm world = {NULL, &serial_ops};

void ldpmp_comm_set_world_(const ldpmp_comm *c) { world = *c; }

const ldpmp_comm *ldpmp_comm_world(void) { return &world; }

#ifndef LDPMP_HAVE_PETSC
/* a build without MPI: one rank; started by a launcher on more, refuse */
int ldpmp_comm_start(void) {
  const char *n = getenv("OMPI_COMM_WORLD_SIZE");
  if (!n) {
    n = getenv("PMI_SIZE");
  }
  if (n && atoi(n) > 1) {
    return LDPMP_ERROR(LDPMP_EUNSUPPORTED,
                       "started on %s MPI ranks, but this ldpmp was built "
                       "without MPI (configure --with-petsc)", n);
  }
  return LDPMP_SUCCESS;
}
#endif

int ldpmp_comm_rank(const ldpmp_comm *c) { return c->ops->rank(c->content); }
int ldpmp_comm_size(const ldpmp_comm *c) { return c->ops->size(c->content); }
int ldpmp_comm_sum(const ldpmp_comm *c, double *x, size_t n) {
  return c->ops->sum(c->content, x, n);
}
int ldpmp_comm_broadcast(const ldpmp_comm *c, void *buf, size_t bytes,
                         int root) {
  return c->ops->broadcast(c->content, buf, bytes, root);
}

static double gathered; /* bytes received as the root of a gather */

int ldpmp_comm_gather(const ldpmp_comm *c, const void *send, size_t bytes,
                      void *recv, const size_t *counts, int root) {
  int size = c->ops->size(c->content), rank = c->ops->rank(c->content);
  for (int r = 0; rank == root && r < size; r++) {
    gathered += r == root ? 0.0 : (double)counts[r];
  }
  return c->ops->gather(c->content, send, bytes, recv, counts, root);
}

double ldpmp_comm_gathered_bytes(const ldpmp_comm *c) {
  return c->ops->size(c->content) > 1 ? gathered : 0.0;
}

int ldpmp_comm_agree(const ldpmp_comm *c, int status) {
  if (c->ops->size(c->content) == 1) {
    return status;
  }
  int agreed = LDPMP_SUCCESS;
  int who = c->ops->first_failure(c->content, status, &agreed);
  if (who < 0) {
    return LDPMP_SUCCESS;
  }
  /* the failing rank's message, on every rank */
  char msg[2048];
  memset(msg, 0, sizeof msg);
  if (c->ops->rank(c->content) == who) {
    strncpy(msg, ldpmp_error_message(), sizeof msg - 1);
  }
  int rc = c->ops->broadcast(c->content, msg, sizeof msg, who);
  if (rc) {
    return rc;
  }
  if (c->ops->rank(c->content) != who) {
    ldpmp_error_raise(agreed, __FILE__, __LINE__, "rank %d: %s", who, msg);
  }
  return agreed;
}

double ldpmp_comm_bytes(const ldpmp_comm *c) {
  return c->ops->bytes ? c->ops->bytes(c->content) : 0.0;
}

void ldpmp_comm_abort(const ldpmp_comm *c, int code) {
  c->ops->abort(c->content, code);
}
