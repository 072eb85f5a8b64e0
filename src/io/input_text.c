/*
 * ldpmp io: the text of an input file, before libconfig sees it.
 *
 * - The file is read in one piece (libconfig's own FILE reader rescans a
 *   long token at every 8 KiB refill, which is quadratic in the length of a
 *   line: 100 s for a 16 MB line); parsing from memory is linear.
 * - What is not a regular text file is refused with the reason (a
 *   directory, a file past LDPMP_INPUT_MAX_BYTES, a NUL byte).
 * - `@include` is refused: an input file is self-contained, so the run's
 *   record of its settings and the checkpoint's digest cover all of it.
 * - Integer literals are rewritten so that libconfig 1.5 reads the value
 *   that was written: it stores a literal without the L suffix in an int,
 *   truncating 5000000000 to 705032704, and saturates an L literal past
 *   64 bits. A literal that does not fit 32 bits gets the L suffix, one that
 *   does not fit 64 bits becomes a real literal (exact digits, rounded once
 *   by strtod), which an integer key then rejects as too large. No newline
 *   is added or removed, so line numbers are unchanged.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "input_impl.h"

/* A growing output buffer (doubling: linear total cost). */
typedef struct {
  char *data;
  size_t len, cap;
} text_buffer;

static int buffer_put(text_buffer *b, const char *s, size_t n) {
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + n + 1) {
      cap *= 2;
    }
    char *grown = realloc(b->data, cap);
    if (!grown) {
      return LDPMP_ERROR(LDPMP_ENOMEM, "input: out of memory");
    }
    b->data = grown;
    b->cap = cap;
  }
  memcpy(b->data + b->len, s, n);
  b->len += n;
  b->data[b->len] = '\0';
  return LDPMP_SUCCESS;
}

int ldpmp_input_text_read(const char *path, char **text_out,
                          size_t *len_out) {
  *text_out = NULL;
  *len_out = 0;
  int fd = open(path, O_RDONLY);
  if (fd < 0) {
    return LDPMP_ERROR(LDPMP_EIO, "%s: cannot open input file: %s", path,
                       strerror(errno));
  }
  struct stat st;
  if (fstat(fd, &st) != 0) {
    int e = errno;
    close(fd);
    return LDPMP_ERROR(LDPMP_EIO, "%s: cannot read input file: %s", path,
                       strerror(e));
  }
  if (S_ISDIR(st.st_mode)) {
    close(fd);
    return LDPMP_ERROR(LDPMP_EINPUT,
                       "%s:1: is a directory, not an input file (give the "
                       ".cfg file inside it)",
                       path);
  }
  if (S_ISREG(st.st_mode) && (uintmax_t)st.st_size > LDPMP_INPUT_MAX_BYTES) {
    close(fd);
    return LDPMP_ERROR(LDPMP_EINPUT,
                       "%s:1: input file of %jd bytes is larger than the "
                       "limit of %d MiB for an input file",
                       path, (intmax_t)st.st_size,
                       (int)(LDPMP_INPUT_MAX_BYTES >> 20));
  }
  text_buffer b = {0};
  char chunk[65536];
  for (;;) {
    ssize_t n = read(fd, chunk, sizeof chunk);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      int e = errno;
      close(fd);
      free(b.data);
      return LDPMP_ERROR(LDPMP_EIO, "%s: cannot read input file: %s", path,
                         strerror(e));
    }
    if (n == 0) {
      break;
    }
    if (b.len + (size_t)n > LDPMP_INPUT_MAX_BYTES) { /* a pipe, a device */
      close(fd);
      free(b.data);
      return LDPMP_ERROR(LDPMP_EINPUT,
                         "%s:1: input is larger than the limit of %d MiB "
                         "for an input file",
                         path, (int)(LDPMP_INPUT_MAX_BYTES >> 20));
    }
    int rc = buffer_put(&b, chunk, (size_t)n);
    if (rc != LDPMP_SUCCESS) {
      close(fd);
      free(b.data);
      return rc;
    }
  }
  close(fd);
  if (!b.data && buffer_put(&b, "", 0) != LDPMP_SUCCESS) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "input: out of memory");
  }
  *text_out = b.data;
  *len_out = b.len;
  return LDPMP_SUCCESS;
}

/* ------------------------------------------------------- literal rewrite */

static int is_name_start(int c) { return isalpha(c) || c == '*'; }

static int is_name_char(int c) {
  return isalnum(c) || c == '_' || c == '-' || c == '*';
}

/* Value of the hexadecimal digits [p, end): *overflow set past 64 bits;
 * *approx the value as a double (for the rewrite to a real literal). */
static uint64_t hex_value(const char *p, const char *end, int *overflow,
                          double *approx) {
  uint64_t v = 0;
  double d = 0.0;
  *overflow = 0;
  for (; p < end; p++) {
    int digit = isdigit((unsigned char)*p) ? *p - '0'
                                           : tolower((unsigned char)*p) - 'a' + 10;
    if (v > (UINT64_MAX >> 4)) {
      *overflow = 1;
    }
    v = (v << 4) | (uint64_t)digit;
    d = d * 16.0 + digit;
  }
  *approx = d;
  return v;
}

/* Magnitude of the decimal digits [p, end) as a uint64; *overflow set when
 * it has more than 19 significant digits (it may still exceed INT64 then). */
static uint64_t decimal_value(const char *p, const char *end, int *overflow) {
  while (p < end - 1 && *p == '0') {
    p++;
  }
  *overflow = end - p > 19;
  if (*overflow) {
    return UINT64_MAX;
  }
  uint64_t v = 0;
  for (; p < end; p++) {
    v = v * 10 + (uint64_t)(*p - '0');
  }
  return v;
}

int ldpmp_input_text_prepare(const char *name, const char *text, size_t len,
                             char **out) {
  *out = NULL;
  text_buffer b = {0};
  const char *p = text, *end = text + len;
  const char *copied = text; /* start of the text not yet copied */
  int line = 1;
  int rc = LDPMP_SUCCESS;
#define FLUSH_TO(q)                                                          \
  do {                                                                       \
    if ((rc = buffer_put(&b, copied, (size_t)((q) - copied))) != 0) {        \
      goto fail;                                                             \
    }                                                                        \
    copied = (q);                                                            \
  } while (0)
  while (p < end) {
    unsigned char c = (unsigned char)*p;
    if (c == '\0') {
      rc = LDPMP_ERROR(LDPMP_EINPUT,
                       "%s:%d: binary data (a NUL byte) in the input file; "
                       "expected libconfig text",
                       name, line);
      goto fail;
    }
    if (c == '\n') {
      line++;
      p++;
    } else if (c == '#' || (c == '/' && p + 1 < end && p[1] == '/')) {
      while (p < end && *p != '\n' && *p != '\0') {
        p++;
      }
    } else if (c == '/' && p + 1 < end && p[1] == '*') {
      p += 2;
      while (p < end && !(*p == '*' && p + 1 < end && p[1] == '/')) {
        if (*p == '\0') {
          break; /* reported at the top of the loop */
        }
        line += *p == '\n';
        p++;
      }
      p = p < end && *p == '*' ? p + 2 : p;
    } else if (c == '"') {
      p++;
      while (p < end && *p != '"' && *p != '\0') {
        if (*p == '\\' && p + 1 < end && p[1] != '\0') {
          p++;
        }
        line += *p == '\n';
        p++;
      }
      p += p < end && *p == '"';
    } else if (c == '@') {
      if ((size_t)(end - p) >= 8 && strncmp(p, "@include", 8) == 0) {
        rc = LDPMP_ERROR(LDPMP_EINPUT,
                         "%s:%d: @include: not supported; an ldpmp input "
                         "file is self-contained (copy the included keys "
                         "into it)",
                         name, line);
        goto fail;
      }
      p++;
    } else if (is_name_start(c)) {
      while (p < end && is_name_char((unsigned char)*p)) {
        p++;
      }
    } else if (isdigit(c) || ((c == '-' || c == '+') && p + 1 < end &&
                              isdigit((unsigned char)p[1]))) {
      const char *start = p;
      int negative = c == '-';
      const char *digits = isdigit(c) ? p : p + 1;
      int hex = digits == p && digits + 2 < end && digits[0] == '0' &&
                (digits[1] == 'x' || digits[1] == 'X') &&
                isxdigit((unsigned char)digits[2]);
      const char *q = hex ? digits + 2 : digits;
      while (q < end && (hex ? isxdigit((unsigned char)*q)
                             : isdigit((unsigned char)*q))) {
        q++;
      }
      const char *digits_end = q;
      if (!hex && q < end && (*q == '.' || *q == 'e' || *q == 'E')) {
        /* a real literal: libconfig reads it with strtod, exactly */
        q++;
        while (q < end && (isdigit((unsigned char)*q) || *q == '.' ||
                           *q == 'e' || *q == 'E' ||
                           ((*q == '-' || *q == '+') &&
                            (q[-1] == 'e' || q[-1] == 'E')))) {
          q++;
        }
        p = q;
        continue;
      }
      int suffix = 0;
      while (q < end && *q == 'L' && suffix < 2) {
        q++;
        suffix++;
      }
      if (q < end && is_name_char((unsigned char)*q)) {
        p = q; /* not a number libconfig knows: its syntax error */
        while (p < end && is_name_char((unsigned char)*p)) {
          p++;
        }
        continue;
      }
      int overflow = 0;
      double approx = 0.0;
      uint64_t mag = hex ? hex_value(digits + 2, digits_end, &overflow, &approx)
                         : decimal_value(digits, digits_end, &overflow);
      uint64_t max64 = negative ? (uint64_t)INT64_MAX + 1 : (uint64_t)INT64_MAX;
      uint64_t max32 = negative ? (uint64_t)INT32_MAX + 1 : (uint64_t)INT32_MAX;
      int fits64 = !overflow && mag <= max64;
      int fits32 = fits64 && mag <= max32;
      if (fits64 && (suffix || fits32)) {
        p = q; /* read exactly as written */
        continue;
      }
      FLUSH_TO(start);
      if (fits64) {
        FLUSH_TO(q);
        rc = buffer_put(&b, "L", 1);
      } else if (!hex) {
        FLUSH_TO(digits_end);
        rc = buffer_put(&b, ".0", 2);
      } else {
        char real[64];
        snprintf(real, sizeof real, "%.17e", approx);
        rc = buffer_put(&b, real, strlen(real));
      }
      if (rc != LDPMP_SUCCESS) {
        goto fail;
      }
      copied = q;
      p = q;
    } else {
      p++;
    }
  }
  FLUSH_TO(end);
#undef FLUSH_TO
  *out = b.data;
  return LDPMP_SUCCESS;
fail:
  free(b.data);
  return rc;
}
