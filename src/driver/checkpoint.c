/**
 * @file checkpoint.c
 * @brief Restart checkpoints of a run: the driver's step, the solver's and
 *        the lattice's committed state (through their state functions) and
 *        the scheme's state in one binary file (native endianness, same
 *        build), written to a temporary name and renamed (atomic).
 *
 * Layout (format 3):
 *
 *     0   magic "LDPMPCK3"
 *     8   uint32 format version (3), uint32 byte-order mark 0x01020304
 *     16  uint64 payload bytes (everything from offset 32 on)
 *     24  uint64 checksum of the payload (FNV-1a, 64 bit)
 *     32  payload:
 *         uint64 DOFs, extended DOFs, facets, sizeof(ldpmp_facet_state),
 *                lattice state bytes, solver state bytes, scheme bytes
 *         uint64 digest of the mesostructure (nodes, radii, tetrahedra)
 *         uint64 digest of the loading up to the checkpoint's step (step
 *                times and every channel's kind and value at them)
 *         int64  step
 *         uint64 identity bytes, then the identity text: the caller's
 *                "key = value;" lines of what defines the state (ldpmp run:
 *                specimen, particles, material, boundary, solver, loading
 *                channels; not the output settings)
 *         solver state (ldpmp_solver_state_save: time, external work,
 *         regularisation, largest force scale, active linear solver, v, g,
 *         u), lattice state, scheme state
 *
 * A restart checks, in this order, and names the first failure: the magic
 * and version, the byte order, the length (a short file is "truncated"),
 * the checksum (any altered byte: "corrupted"), the identity lines (the
 * first key whose value differs, with both values), the mesostructure
 * digest, the sizes, the loading digest and the step.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "driver/driver_impl.h"
#include "io/atomic.h"

#define CHECKPOINT_VERSION 3u
#define BYTE_ORDER_MARK 0x01020304u
#define HEADER_BYTES 32u
#define SIZE_FIELDS 7

static const char magic[8] = {'L', 'D', 'P', 'M', 'P', 'C', 'K', '3'};

/* FNV-1a, 64 bit: detects altered, shifted or zeroed bytes */
static uint64_t fnv1a(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}
#define FNV_START 0xcbf29ce484222325ull

static uint64_t mesh_digest(const ldpmp_mesh *M) {
  uint64_t h = FNV_START;
  uint64_t n[2] = {M->node_count, M->tet_count};
  h = fnv1a(h, n, sizeof n);
  h = fnv1a(h, M->node_x, 3 * M->node_count * sizeof(double));
  h = fnv1a(h, M->node_radius, M->node_count * sizeof(double));
  h = fnv1a(h, M->tet_nodes, 4 * M->tet_count * sizeof(size_t));
  return h;
}

/* the loading as it acts up to step @p step: the step times and each
 * channel's kind and prescribed value at them */
static uint64_t loading_digest(const ldpmp_loading *ld, long step) {
  uint64_t h = FNV_START;
  uint64_t nch = ld->channel_count;
  h = fnv1a(h, &nch, sizeof nch);
  for (size_t c = 0; c < ld->channel_count; c++) {
    int32_t kind = ld->channel_force[c];
    h = fnv1a(h, &kind, sizeof kind);
  }
  for (long k = 0; k <= step; k++) {
    double t = ldpmp_loading_time(ld, k);
    h = fnv1a(h, &t, sizeof t);
    for (size_t c = 0; c < ld->channel_count; c++) {
      double v = ldpmp_loading_value(ld, c, t);
      h = fnv1a(h, &v, sizeof v);
    }
  }
  return h;
}

static size_t scheme_bytes(const ldpmp_driver *d) {
  return d->scheme.ops->state_bytes
             ? d->scheme.ops->state_bytes(d->scheme.content)
             : 0;
}

/* growing byte buffer */
typedef struct {
  unsigned char *p;
  size_t len, cap;
  int failed;
} bytes;

static void put(bytes *b, const void *data, size_t n) {
  if (b->failed) {
    return;
  }
  if (b->len + n > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n) {
      cap *= 2;
    }
    unsigned char *q = realloc(b->p, cap);
    if (!q) {
      b->failed = 1;
      return;
    }
    b->p = q;
    b->cap = cap;
  }
  memcpy(b->p + b->len, data, n);
  b->len += n;
}

static unsigned char *reserve(bytes *b, size_t n) {
  size_t at = b->len;
  put(b, "", 0);
  if (b->failed) {
    return NULL;
  }
  unsigned char *zero = calloc(1, n ? n : 1);
  if (!zero) {
    b->failed = 1;
    return NULL;
  }
  put(b, zero, n);
  free(zero);
  return b->failed ? NULL : b->p + at;
}

int ldpmp_driver_checkpoint_write(const ldpmp_driver *d, const char *path) {
  const ldpmp_solver *s = d->solver;
  ldpmp_lattice *lat = ldpmp_solver_lattice(s);
  const ldpmp_mesh *M = ldpmp_lattice_mesh(lat);
  /* a distributed run: every facet's state on rank 0, which writes it (the
     other ranks' checkpoints go to their scratch folders) */
  LDPMP_CHECK(ldpmp_lattice_gather_state(lat));
  char tmp[4096];
  LDPMP_CHECK(ldpmp_atomic_temp_name(path, tmp, sizeof tmp));
  size_t ndof, next;
  ldpmp_solver_sizes(s, &ndof, &next);
  size_t ss = ldpmp_solver_state_bytes(s);
  size_t sb = ldpmp_lattice_state_bytes(lat);
  size_t cb = scheme_bytes(d);
  const char *id = d->identity ? d->identity : "";
  uint64_t idn = strlen(id);

  bytes b = {0};
  unsigned char header[HEADER_BYTES];
  put(&b, header, sizeof header); /* filled in below */
  uint64_t sizes[SIZE_FIELDS] = {ndof, next, M->facet_count,
                                 sizeof(ldpmp_facet_state), sb, ss, cb};
  uint64_t digests[2] = {mesh_digest(M),
                         loading_digest(ldpmp_solver_loading(s), d->step)};
  int64_t step = d->step;
  put(&b, sizes, sizeof sizes);
  put(&b, digests, sizeof digests);
  put(&b, &step, sizeof step);
  put(&b, &idn, sizeof idn);
  put(&b, id, idn);
  unsigned char *state = reserve(&b, ss + sb + cb);
  if (b.failed || !state) {
    free(b.p);
    return LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
  }
  ldpmp_solver_state_save(s, state);
  ldpmp_lattice_state_save(lat, state + ss);
  if (cb > 0) {
    d->scheme.ops->state_save(d->scheme.content, state + ss + sb);
  }
  uint32_t version[2] = {CHECKPOINT_VERSION, BYTE_ORDER_MARK};
  uint64_t payload = b.len - HEADER_BYTES;
  uint64_t sum = fnv1a(FNV_START, b.p + HEADER_BYTES, payload);
  memcpy(b.p, magic, 8);
  memcpy(b.p + 8, version, sizeof version);
  memcpy(b.p + 16, &payload, 8);
  memcpy(b.p + 24, &sum, 8);

  FILE *f = fopen(tmp, "wb");
  if (!f) {
    int e = errno;
    free(b.p);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write checkpoint %s: %s", tmp,
                       strerror(e));
  }
  int e = 0;
  if (fwrite(b.p, 1, b.len, f) != b.len || fflush(f) != 0) {
    e = errno;
  }
  if (fclose(f) != 0 && !e) {
    e = errno;
  }
  free(b.p);
  if (e || rename(tmp, path) != 0) {
    if (!e) {
      e = errno;
    }
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO,
                       "cannot write checkpoint %s: %s (the previous "
                       "checkpoint, if any, is kept)",
                       path, strerror(e ? e : EIO));
  }
  return LDPMP_SUCCESS;
}

/* next "key = value;" line of text at *p: key and value spans */
static int next_line(const char **p, const char **key, size_t *klen,
                     const char **val, size_t *vlen) {
  while (**p == '\n') {
    (*p)++;
  }
  if (!**p) {
    return 0;
  }
  const char *line = *p, *end = strchr(line, '\n');
  if (!end) {
    end = line + strlen(line);
  }
  const char *eq = strstr(line, " = ");
  if (!eq || eq > end) {
    eq = end;
  }
  *key = line;
  *klen = (size_t)(eq - line);
  *val = eq < end ? eq + 3 : end;
  *vlen = (size_t)(end - *val);
  if (*vlen > 0 && (*val)[*vlen - 1] == ';') {
    (*vlen)--;
  }
  *p = end;
  return 1;
}

/* value of @p key in @p text, NULL if absent */
static const char *find_key(const char *text, const char *key, size_t klen,
                            size_t *vlen) {
  const char *p = text, *k, *v;
  size_t kl;
  while (next_line(&p, &k, &kl, &v, vlen)) {
    if (kl == klen && strncmp(k, key, klen) == 0) {
      return v;
    }
  }
  return NULL;
}

/* LDPMP_EINPUT naming the first key whose value differs, or 0 */
static int compare_identity(const char *path, const char *old,
                            const char *now) {
  const char *passes[2][2] = {{old, now}, {now, old}};
  for (int pass = 0; pass < 2; pass++) {
    const char *p = passes[pass][0], *k, *v;
    size_t kl, vl;
    while (next_line(&p, &k, &kl, &v, &vl)) {
      size_t ol = 0;
      const char *o = find_key(passes[pass][1], k, kl, &ol);
      if (o && ol == vl && strncmp(o, v, vl) == 0) {
        continue;
      }
      const char *ck = pass == 0 ? v : o, *ik = pass == 0 ? o : v;
      size_t ckl = pass == 0 ? vl : ol, ikl = pass == 0 ? ol : vl;
      return LDPMP_ERROR(
          LDPMP_EINPUT,
          "checkpoint %s was written for another input: %.*s is %.*s in the "
          "checkpoint but %.*s in the input; restart only with the input "
          "that wrote it (output settings may change), or start the run "
          "again",
          path, (int)kl, k, ck ? (int)ckl : 8, ck ? ck : "not given",
          ik ? (int)ikl : 8, ik ? ik : "not given");
    }
  }
  return LDPMP_SUCCESS;
}

int ldpmp_driver_restart(ldpmp_driver *d, const char *path) {
  ldpmp_solver *s = d->solver;
  ldpmp_lattice *lat = ldpmp_solver_lattice(s);
  const ldpmp_mesh *M = ldpmp_lattice_mesh(lat);
  FILE *f = fopen(path, "rb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot open checkpoint %s: %s", path,
                       strerror(errno));
  }
  struct stat st;
  unsigned char header[HEADER_BYTES];
  unsigned char *buf = NULL;
  int rc = LDPMP_SUCCESS;
  size_t got = fread(header, 1, sizeof header, f);
  if (got < 8 || (memcmp(header, magic, 7) != 0)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT, "%s is not an ldpmp checkpoint", path);
    goto done;
  }
  if (header[7] != magic[7]) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s has format %c, this ldpmp reads format "
                     "%c (it carries no checksum or input record to check): "
                     "start the run again",
                     path, header[7], magic[7]);
    goto done;
  }
  if (got < sizeof header || fstat(fileno(f), &st) != 0) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is truncated: %zu bytes, shorter than its "
                     "%u-byte header",
                     path, got, HEADER_BYTES);
    goto done;
  }
  uint32_t version[2];
  uint64_t payload, sum;
  memcpy(version, header + 8, sizeof version);
  memcpy(&payload, header + 16, 8);
  memcpy(&sum, header + 24, 8);
  if (version[1] != BYTE_ORDER_MARK) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s was written on a machine of another byte "
                     "order",
                     path);
    goto done;
  }
  if (version[0] != CHECKPOINT_VERSION) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s has format version %u, this ldpmp reads "
                     "version %u",
                     path, version[0], CHECKPOINT_VERSION);
    goto done;
  }
  uint64_t have = (uint64_t)st.st_size - HEADER_BYTES;
  if (have < payload) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is truncated: %llu bytes of %llu (the "
                     "write was cut short or the file was cut)",
                     path, (unsigned long long)st.st_size,
                     (unsigned long long)(payload + HEADER_BYTES));
    goto done;
  }
  if (have > payload) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is corrupted: %llu bytes after its end",
                     path, (unsigned long long)(have - payload));
    goto done;
  }
  buf = malloc(payload ? payload : 1);
  if (!buf) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
    goto done;
  }
  if (fread(buf, 1, payload, f) != payload) {
    rc = LDPMP_ERROR(LDPMP_EIO, "cannot read checkpoint %s: %s", path,
                     strerror(errno));
    goto done;
  }
  if (fnv1a(FNV_START, buf, payload) != sum) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is corrupted: its checksum does not match "
                     "its contents (altered after it was written)",
                     path);
    goto done;
  }
  /* the payload is as written; now: is it this run's? */
  const size_t fixed = SIZE_FIELDS * 8 + 2 * 8 + 8 + 8;
  uint64_t sizes[SIZE_FIELDS], digests[2], idn;
  int64_t step;
  if (payload < fixed) {
    rc = LDPMP_ERROR(LDPMP_EINPUT, "checkpoint %s is corrupted: too short",
                     path);
    goto done;
  }
  memcpy(sizes, buf, sizeof sizes);
  memcpy(digests, buf + sizeof sizes, sizeof digests);
  memcpy(&step, buf + sizeof sizes + sizeof digests, sizeof step);
  memcpy(&idn, buf + fixed - 8, 8);
  if (idn > payload - fixed) {
    rc = LDPMP_ERROR(LDPMP_EINPUT, "checkpoint %s is corrupted", path);
    goto done;
  }
  char *old_id = malloc(idn + 1);
  if (!old_id) {
    rc = LDPMP_ERROR(LDPMP_ENOMEM, "checkpoint: out of memory");
    goto done;
  }
  memcpy(old_id, buf + fixed, idn);
  old_id[idn] = '\0';
  rc = compare_identity(path, old_id, d->identity ? d->identity : "");
  free(old_id);
  if (rc != LDPMP_SUCCESS) {
    goto done;
  }
  if (digests[0] != mesh_digest(M)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s was written for another mesostructure "
                     "(the input's specimen and particles are the same: "
                     "another ldpmp build or platform?)",
                     path);
    goto done;
  }
  size_t ndof, next;
  ldpmp_solver_sizes(s, &ndof, &next);
  size_t ss = ldpmp_solver_state_bytes(s);
  size_t sb = ldpmp_lattice_state_bytes(lat);
  size_t cb = scheme_bytes(d);
  if (sizes[0] != ndof || sizes[1] != next || sizes[2] != M->facet_count ||
      sizes[3] != sizeof(ldpmp_facet_state) || sizes[4] != sb ||
      sizes[5] != ss || sizes[6] != cb ||
      payload != fixed + idn + ss + sb + cb) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s does not match this run (DOFs %llu vs "
                     "%zu, facets %llu vs %zu, state bytes): same input file "
                     "and build?",
                     path, (unsigned long long)sizes[0], ndof,
                     (unsigned long long)sizes[2], M->facet_count);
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
  if (digests[1] != loading_digest(ldpmp_solver_loading(s), (long)step)) {
    rc = LDPMP_ERROR(LDPMP_EINPUT,
                     "checkpoint %s is at step %lld, but the input's loading "
                     "up to that step differs from the one that wrote it "
                     "(loading.segments or channel values before t = %g s); "
                     "only the loading after the restart point may change",
                     path, (long long)step,
                     ldpmp_loading_time(ldpmp_solver_loading(s), (long)step));
    goto done;
  }
  const unsigned char *state = buf + fixed + idn;
  if (cb > 0 && (rc = d->scheme.ops->state_load(d->scheme.content,
                                                state + ss + sb)) != 0) {
    goto done;
  }
  ldpmp_solver_state_load(s, state);
  ldpmp_lattice_state_load(lat, state + ss);
  d->step = (long)step;
  d->checkpoint_step = (long)step;
  d->restarted = 1;
done:
  free(buf);
  fclose(f);
  return rc;
}
