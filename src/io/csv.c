/* ldpmp io: CSV result files. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/csv.h"

struct ldpmp_csv {
  FILE *f;
  size_t ncol;
  char path[1024];
};

static int csv_create(const char *path, const char *mode, size_t ncol,
                      ldpmp_csv **out) {
  ldpmp_csv *c = calloc(1, sizeof *c);
  if (!c) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "csv: out of memory");
  }
  c->f = fopen(path, mode);
  if (!c->f) {
    int err = errno;
    free(c);
    return LDPMP_ERROR(LDPMP_EIO, "cannot open %s for writing: %s", path,
                       strerror(err));
  }
  c->ncol = ncol;
  snprintf(c->path, sizeof c->path, "%s", path);
  *out = c;
  return LDPMP_SUCCESS;
}

int ldpmp_csv_open(const char *path, const char *const *columns, size_t ncol,
                   ldpmp_csv **out) {
  ldpmp_csv *c = NULL;
  LDPMP_CHECK(csv_create(path, "w", ncol, &c));
  for (size_t i = 0; i < ncol; i++) {
    fprintf(c->f, "%s%s", i ? "," : "", columns[i]);
  }
  fputc('\n', c->f);
  if (fflush(c->f) != 0) {
    ldpmp_csv_close(&c);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s", path);
  }
  *out = c;
  return LDPMP_SUCCESS;
}

int ldpmp_csv_append(const char *path, size_t ncol, ldpmp_csv **out) {
  return csv_create(path, "a", ncol, out);
}

int ldpmp_csv_row(ldpmp_csv *c, const double *values) {
  for (size_t i = 0; i < c->ncol; i++) {
    fprintf(c->f, "%s%.17g", i ? "," : "", values[i]);
  }
  fputc('\n', c->f);
  if (fflush(c->f) != 0 || ferror(c->f)) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s", c->path);
  }
  return LDPMP_SUCCESS;
}

void ldpmp_csv_close(ldpmp_csv **c) {
  if (!c || !*c) {
    return;
  }
  if ((*c)->f) {
    fclose((*c)->f);
  }
  free(*c);
  *c = NULL;
}
