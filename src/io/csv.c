/* ldpmp io: CSV result files.
 *
 * Each row is formatted in memory and written with one write() per row;
 * when a write fails or is short (a full disk, a file size limit), the file
 * is cut back to the end of its last complete row, so a reader never finds
 * a torn line, and the message names that row. An atomic CSV is written to
 * PATH.tmp.<pid> and renamed into place by ldpmp_csv_commit(). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ldpmp/csv.h"
#include "atomic.h"

struct ldpmp_csv {
  int fd;
  size_t ncol;
  off_t good_bytes;     /* end of the last complete line */
  size_t rows;          /* complete data rows in the file */
  double last_first;    /* first value of the last complete row */
  int have_last;        /* last_first is known */
  char first_name[64];  /* name of the first column */
  char path[4096];      /* the file written (the temporary if atomic) */
  char final_path[4096]; /* atomic: the name it gets on commit; else "" */
};

static int csv_create(const char *path, int flags, size_t ncol, int atomic,
                      ldpmp_csv **out) {
  ldpmp_csv *c = calloc(1, sizeof *c);
  if (!c) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "csv: out of memory");
  }
  c->fd = -1;
  c->ncol = ncol;
  if (atomic) {
    ldpmp_atomic_remove_stale(path, NULL);
    snprintf(c->final_path, sizeof c->final_path, "%s", path);
    if (ldpmp_atomic_temp_name(path, c->path, sizeof c->path) != 0) {
      free(c);
      return LDPMP_EINVAL;
    }
  } else {
    snprintf(c->path, sizeof c->path, "%s", path);
  }
  c->fd = open(c->path, flags, 0666);
  if (c->fd < 0) {
    int err = errno;
    free(c);
    return LDPMP_ERROR(LDPMP_EIO, "cannot open %s for writing: %s", path,
                       strerror(err));
  }
  *out = c;
  return LDPMP_SUCCESS;
}

/* Write n bytes as one unit: on failure cut the file back to the last
 * complete line and raise LDPMP_EIO naming it. */
static int write_unit(ldpmp_csv *c, const char *text, size_t n) {
  size_t done = 0;
  while (done < n) {
    ssize_t w = write(c->fd, text + done, n - done);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      int err = w < 0 ? errno : ENOSPC;
      int cut = ftruncate(c->fd, c->good_bytes) == 0 &&
                lseek(c->fd, c->good_bytes, SEEK_SET) == c->good_bytes;
      const char *name = c->final_path[0] ? c->final_path : c->path;
      if (!cut) {
        return LDPMP_ERROR(LDPMP_EIO,
                           "cannot write %s: %s; its last line may be "
                           "incomplete",
                           name, strerror(err));
      }
      if (c->have_last) {
        return LDPMP_ERROR(LDPMP_EIO,
                           "cannot write %s: %s; it ends at its last "
                           "complete row, %s = %.17g",
                           name, strerror(err), c->first_name, c->last_first);
      }
      return LDPMP_ERROR(LDPMP_EIO,
                         "cannot write %s: %s; it holds %s rows", name,
                         strerror(err), c->rows ? "only complete" : "no");
    }
    done += (size_t)w;
  }
  c->good_bytes += (off_t)n;
  return LDPMP_SUCCESS;
}

int ldpmp_csv_open(const char *path, const char *const *columns, size_t ncol,
                   ldpmp_csv **out) {
  return ldpmp_csv_open_atomic(path, columns, ncol, 0, out);
}

int ldpmp_csv_open_atomic(const char *path, const char *const *columns,
                          size_t ncol, int atomic, ldpmp_csv **out) {
  *out = NULL;
  ldpmp_csv *c = NULL;
  LDPMP_CHECK(csv_create(path, O_WRONLY | O_CREAT | O_TRUNC, ncol, atomic, &c));
  snprintf(c->first_name, sizeof c->first_name, "%s",
           ncol ? columns[0] : "");
  size_t len = 1;
  for (size_t i = 0; i < ncol; i++) {
    len += strlen(columns[i]) + 1;
  }
  char *header = malloc(len);
  if (!header) {
    ldpmp_csv_close(&c);
    return LDPMP_ERROR(LDPMP_ENOMEM, "csv: out of memory");
  }
  size_t at = 0;
  for (size_t i = 0; i < ncol; i++) {
    at += (size_t)sprintf(header + at, "%s%s", i ? "," : "", columns[i]);
  }
  header[at++] = '\n';
  int rc = write_unit(c, header, at);
  free(header);
  if (rc != LDPMP_SUCCESS) {
    ldpmp_csv_close(&c);
    return rc;
  }
  *out = c;
  return LDPMP_SUCCESS;
}

int ldpmp_csv_append(const char *path, size_t ncol, ldpmp_csv **out) {
  *out = NULL;
  ldpmp_csv *c = NULL;
  LDPMP_CHECK(csv_create(path, O_RDWR | O_APPEND, ncol, 0, &c));
  /* the header's first name and the last complete row, for messages; a
   * torn last line (no newline) is cut off */
  FILE *f = fopen(path, "r");
  if (f) {
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    off_t at = 0;
    int first = 1;
    while ((n = getline(&line, &cap, f)) > 0) {
      if (line[n - 1] != '\n') {
        break;
      }
      at += n;
      if (first) {
        size_t k = strcspn(line, ",\n");
        snprintf(c->first_name, sizeof c->first_name, "%.*s", (int)k, line);
        first = 0;
      } else {
        c->rows++;
        c->last_first = strtod(line, NULL);
        c->have_last = 1;
      }
    }
    free(line);
    fclose(f);
    c->good_bytes = at;
    if (ftruncate(c->fd, at) != 0) {
      int err = errno;
      ldpmp_csv_close(&c);
      return LDPMP_ERROR(LDPMP_EIO, "cannot write %s: %s", path,
                         strerror(err));
    }
  }
  *out = c;
  return LDPMP_SUCCESS;
}

int ldpmp_csv_row(ldpmp_csv *c, const double *values) {
  char stack[2048];
  size_t cap = c->ncol * 26 + 2; /* %.17g: at most 24 characters */
  char *text = cap <= sizeof stack ? stack : malloc(cap);
  if (!text) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "csv: out of memory");
  }
  size_t at = 0;
  for (size_t i = 0; i < c->ncol; i++) {
    at += (size_t)snprintf(text + at, cap - at, "%s%.17g", i ? "," : "",
                           values[i]);
  }
  text[at++] = '\n';
  int rc = write_unit(c, text, at);
  if (text != stack) {
    free(text);
  }
  if (rc == LDPMP_SUCCESS) {
    c->rows++;
    c->last_first = c->ncol ? values[0] : 0.0;
    c->have_last = 1;
  }
  return rc;
}

size_t ldpmp_csv_rows(const ldpmp_csv *c) { return c->rows; }

int ldpmp_csv_commit(ldpmp_csv **c, const char *name) {
  if (!c || !*c) {
    return LDPMP_ERROR(LDPMP_EINVAL, "csv: nothing to commit");
  }
  ldpmp_csv *x = *c;
  const char *dest = name ? name : x->final_path[0] ? x->final_path : NULL;
  int rc = LDPMP_SUCCESS;
  if (fsync(x->fd) != 0 && errno != EINVAL) {
    rc = LDPMP_ERROR(LDPMP_EIO, "cannot write %s: %s", x->path,
                     strerror(errno));
  }
  if (close(x->fd) != 0 && rc == LDPMP_SUCCESS) {
    rc = LDPMP_ERROR(LDPMP_EIO, "cannot write %s: %s", x->path,
                     strerror(errno));
  }
  x->fd = -1;
  if (rc == LDPMP_SUCCESS && dest && strcmp(dest, x->path) != 0 &&
      rename(x->path, dest) != 0) {
    rc = LDPMP_ERROR(LDPMP_EIO, "cannot rename %s to %s: %s", x->path, dest,
                     strerror(errno));
  }
  if (rc != LDPMP_SUCCESS && x->final_path[0]) {
    remove(x->path);
  }
  x->final_path[0] = '\0'; /* nothing left to discard */
  ldpmp_csv_close(c);
  return rc;
}

void ldpmp_csv_close(ldpmp_csv **c) {
  if (!c || !*c) {
    return;
  }
  if ((*c)->fd >= 0) {
    close((*c)->fd);
  }
  if ((*c)->final_path[0]) {
    remove((*c)->path); /* an atomic CSV never committed */
  }
  free(*c);
  *c = NULL;
}
