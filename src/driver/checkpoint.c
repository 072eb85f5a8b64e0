/**
 * @file checkpoint.c
 * @brief Restart checkpoints of a run: the driver's step, the solver's and
 *        the lattice's committed state (through their state functions) and
 *        the scheme's state in one binary file (native endianness, same
 *        build), written to a temporary name and renamed (atomic).
 *
 * Layout: magic "LDPMPCK2", uint64 sizes (DOFs, extended DOFs, facets,
 * sizeof(ldpmp_facet_state), lattice state bytes), a geometry fingerprint
 * (sum of node coordinates), the step (int64), the solver state
 * (ldpmp_solver_state_save: time, external work, regularisation, largest
 * force scale, active linear solver, then v, g, u), the lattice state and,
 * if the scheme has one, the scheme state.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "driver/driver_impl.h"

static const char magic[8] = {'L', 'D', 'P', 'M', 'P', 'C', 'K', '2'};

static double fingerprint(const ldpmp_mesh *M) {
  double f = 0.0;
  for (size_t a = 0; a < 3 * M->node_count; a++) {
    f += M->node_x[a] * (double)(a % 7 + 1);
  }
  return f;
}

static size_t scheme_bytes(const ldpmp_driver *d) {
  return d->scheme.ops->state_bytes
             ? d->scheme.ops->state_bytes(d->scheme.content)
             : 0;
}

int ldpmp_driver_checkpoint_write(const ldpmp_driver *d, const char *path) {
  const ldpmp_solver *s = d->solver;
  const ldpmp_lattice *lat = ldpmp_solver_lattice(s);
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  FILE *f = fopen(tmp, "wb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot write checkpoint %s", tmp);
  }
  size_t ndof, next;
  ldpmp_solver_sizes(s, &ndof, &next);
  size_t ss = ldpmp_solver_state_bytes(s);
  size_t sb = ldpmp_lattice_state_bytes(lat);
  size_t cb = scheme_bytes(d);
  unsigned char *buf = malloc(ss + sb + cb + 1);
  if (!buf) {
    fclose(f);
    remove(tmp);
    return LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
  }
  ldpmp_solver_state_save(s, buf);
  ldpmp_lattice_state_save(lat, buf + ss);
  if (cb > 0) {
    d->scheme.ops->state_save(d->scheme.content, buf + ss + sb);
  }
  uint64_t hdr[5] = {ndof, next, ldpmp_lattice_mesh(lat)->facet_count,
                     sizeof(ldpmp_facet_state), sb};
  double fp = fingerprint(ldpmp_lattice_mesh(lat));
  int64_t step = d->step;
  size_t total = ss + sb + cb;
  int ok = fwrite(magic, 1, 8, f) == 8 && fwrite(hdr, sizeof hdr, 1, f) == 1 &&
           fwrite(&fp, sizeof fp, 1, f) == 1 &&
           fwrite(&step, sizeof step, 1, f) == 1 &&
           fwrite(buf, 1, total, f) == total;
  free(buf);
  if (fclose(f) != 0) {
    ok = 0;
  }
  if (!ok || rename(tmp, path) != 0) {
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write checkpoint %s", path);
  }
  return LDPMP_SUCCESS;
}

int ldpmp_driver_restart(ldpmp_driver *d, const char *path) {
  ldpmp_solver *s = d->solver;
  ldpmp_lattice *lat = ldpmp_solver_lattice(s);
  const ldpmp_mesh *M = ldpmp_lattice_mesh(lat);
  FILE *f = fopen(path, "rb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot open checkpoint %s", path);
  }
  char mg[8];
  uint64_t hdr[5];
  double fp;
  int64_t step;
  size_t ndof, next;
  ldpmp_solver_sizes(s, &ndof, &next);
  size_t ss = ldpmp_solver_state_bytes(s);
  size_t sb = ldpmp_lattice_state_bytes(lat);
  size_t cb = scheme_bytes(d);
  size_t total = ss + sb + cb;
  int rc = LDPMP_SUCCESS;
  unsigned char *buf = NULL;
  if (fread(mg, 1, 8, f) != 8 || memcmp(mg, magic, 8) != 0 ||
      fread(hdr, sizeof hdr, 1, f) != 1) {
    rc = LDPMP_ERROR(LDPMP_EIO, "%s is not an ldpmp checkpoint", path);
    goto done;
  }
  if (hdr[0] != ndof || hdr[1] != next || hdr[2] != M->facet_count ||
      hdr[3] != sizeof(ldpmp_facet_state) || hdr[4] != sb) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s does not match this run (DOFs %llu vs "
                     "%zu, facets %llu vs %zu): same input file and build?",
                     path, (unsigned long long)hdr[0], ndof,
                     (unsigned long long)hdr[2], M->facet_count);
    goto done;
  }
  if (fread(&fp, sizeof fp, 1, f) != 1 || fp != fingerprint(M)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s was written for another mesostructure "
                     "(seed or specimen changed?)",
                     path);
    goto done;
  }
  buf = malloc(total + 1);
  if (!buf) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
    goto done;
  }
  if (fread(&step, sizeof step, 1, f) != 1 ||
      fread(buf, 1, total, f) != total) {
    rc = LDPMP_ERROR(LDPMP_EIO, "checkpoint %s is truncated", path);
    goto done;
  }
  long nsteps = ldpmp_driver_step_count(d);
  if (step < 0 || (nsteps >= 0 && step > nsteps)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is at step %lld but the loading has %ld "
                     "steps",
                     path, (long long)step, nsteps);
    goto done;
  }
  if (cb > 0 &&
      (rc = d->scheme.ops->state_load(d->scheme.content, buf + ss + sb)) != 0) {
    goto done;
  }
  ldpmp_solver_state_load(s, buf);
  ldpmp_lattice_state_load(lat, buf + ss);
  d->step = (long)step;
  d->restarted = 1;
done:
  free(buf);
  fclose(f);
  return rc;
}
