/**
 * @file checkpoint.c
 * @brief Restart checkpoints of a lattice run: the complete solver and
 *        lattice state in one binary file (native endianness, same build),
 *        written to a temporary name and renamed (atomic).
 *
 * Layout: magic "LDPMPCK2", uint64 sizes (DOFs, extended DOFs, facets,
 * sizeof(ldpmp_facet_state), lattice state bytes), a geometry fingerprint
 * (sum of node coordinates), step, time, external work, regularisation,
 * largest force scale, active linear solver, then v, g, u and the lattice state.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "solver/solver_impl.h"

static const char magic[8] = {'L', 'D', 'P', 'M', 'P', 'C', 'K', '2'};

static double fingerprint(const ldpmp_solver *s) {
  const ldpmp_mesh *M = ldpmp_lattice_mesh(s->lat);
  double f = 0.0;
  for (size_t a = 0; a < 3 * M->node_count; a++) {
    f += M->node_x[a] * (double)(a % 7 + 1);
  }
  return f;
}

int ldpmp_checkpoint_write(const ldpmp_solver *s, const char *path) {
  char tmp[4096];
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  FILE *f = fopen(tmp, "wb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot write checkpoint %s", tmp);
  }
  size_t sb = ldpmp_lattice_state_bytes(s->lat);
  void *buf = malloc(sb ? sb : 1);
  if (!buf) {
    fclose(f);
    remove(tmp);
    return LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
  }
  ldpmp_lattice_state_save(s->lat, buf);
  uint64_t hdr[5] = {s->ndof, s->next, ldpmp_lattice_mesh(s->lat)->facet_count,
                     sizeof(ldpmp_facet_state), sb};
  double fp = fingerprint(s);
  int64_t step = s->step;
  ldpmp_linsolve_stats st;
  ldpmp_linsolve_get_stats(s->ls, &st);
  int32_t active = (int32_t)st.active;
  int ok = fwrite(magic, 1, 8, f) == 8 && fwrite(hdr, sizeof hdr, 1, f) == 1 &&
           fwrite(&fp, sizeof fp, 1, f) == 1 &&
           fwrite(&step, sizeof step, 1, f) == 1 &&
           fwrite(&s->time, sizeof s->time, 1, f) == 1 &&
           fwrite(&s->external_work, sizeof(double), 1, f) == 1 &&
           fwrite(&s->regularisation, sizeof(double), 1, f) == 1 &&
           fwrite(&s->force_scale_max, sizeof(double), 1, f) == 1 &&
           fwrite(&active, sizeof active, 1, f) == 1 &&
           fwrite(s->v, sizeof(double), s->next, f) == s->next &&
           fwrite(s->g, sizeof(double), s->next, f) == s->next &&
           fwrite(s->u, sizeof(double), s->ndof, f) == s->ndof &&
           fwrite(buf, 1, sb, f) == sb;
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

int ldpmp_checkpoint_read(ldpmp_solver *s, const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot open checkpoint %s", path);
  }
  char mg[8];
  uint64_t hdr[5];
  double fp, t, w, reg, fsm;
  int64_t step;
  int32_t active;
  size_t sb = ldpmp_lattice_state_bytes(s->lat);
  int rc = LDPMP_SUCCESS;
  void *buf = NULL;
  if (fread(mg, 1, 8, f) != 8 || memcmp(mg, magic, 8) != 0 ||
      fread(hdr, sizeof hdr, 1, f) != 1) {
    rc = LDPMP_ERROR(LDPMP_EIO, "%s is not an ldpmp checkpoint", path);
    goto done;
  }
  if (hdr[0] != s->ndof || hdr[1] != s->next ||
      hdr[2] != ldpmp_lattice_mesh(s->lat)->facet_count ||
      hdr[3] != sizeof(ldpmp_facet_state) || hdr[4] != sb) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s does not match this run (DOFs %llu vs "
                     "%zu, facets %llu vs %zu): same input file and build?",
                     path, (unsigned long long)hdr[0], s->ndof,
                     (unsigned long long)hdr[2],
                     ldpmp_lattice_mesh(s->lat)->facet_count);
    goto done;
  }
  if (fread(&fp, sizeof fp, 1, f) != 1 || fp != fingerprint(s)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s was written for another mesostructure "
                     "(seed or specimen changed?)",
                     path);
    goto done;
  }
  buf = malloc(sb ? sb : 1);
  if (!buf) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
    goto done;
  }
  if (fread(&step, sizeof step, 1, f) != 1 || fread(&t, sizeof t, 1, f) != 1 ||
      fread(&w, sizeof w, 1, f) != 1 || fread(&reg, sizeof reg, 1, f) != 1 ||
      fread(&fsm, sizeof fsm, 1, f) != 1 ||
      fread(&active, sizeof active, 1, f) != 1 ||
      fread(s->v, sizeof(double), s->next, f) != s->next ||
      fread(s->g, sizeof(double), s->next, f) != s->next ||
      fread(s->u, sizeof(double), s->ndof, f) != s->ndof ||
      fread(buf, 1, sb, f) != sb) {
    rc = LDPMP_ERROR(LDPMP_EIO, "checkpoint %s is truncated", path);
    goto done;
  }
  if (step < 0 || step > s->step_count) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is at step %lld but the loading has %ld "
                     "steps",
                     path, (long long)step, s->step_count);
    goto done;
  }
  ldpmp_lattice_state_load(s->lat, buf);
  s->step = (long)step;
  s->time = t;
  s->external_work = w;
  s->regularisation = reg;
  s->force_scale_max = fsm;
  s->have_factor = 0;
  ldpmp_linsolve_set_active(s->ls, (ldpmp_linear_kind)active);
done:
  free(buf);
  fclose(f);
  return rc;
}
