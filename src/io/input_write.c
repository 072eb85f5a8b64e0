/*
 * ldpmp io: writing a validated input back in libconfig syntax, every
 * declared key with its value or default (round trips, a run's record of
 * its settings). Uses the getters only.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "input_impl.h"

/* ----------------------------------------------------------- round trip */

static void write_string(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') {
      fputc('\\', f);
      fputc(*s, f);
    } else if (*s == '\n') {
      fputs("\\n", f);
    } else if (*s == '\t') {
      fputs("\\t", f);
    } else if ((unsigned char)*s < 0x20) {
      fprintf(f, "\\x%02x", (unsigned char)*s);
    } else {
      fputc(*s, f);
    }
  }
  fputc('"', f);
}

static void write_real(FILE *f, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.17g", v);
  /* keep it a float for libconfig */
  if (!strpbrk(buf, ".eEn")) {
    strcat(buf, ".0");
  }
  fputs(buf, f);
}

static void write_group(const ldpmp_input *in, FILE *f, const ldpmp_key *table,
                        const char *prefix, int indent);

static void write_key(const ldpmp_input *in, FILE *f, const ldpmp_key *k,
                      const char *path, int indent) {
  switch (k->type) {
  case LDPMP_KEY_REAL:
    if (!ldpmp_input_has(in, path) && !k->def) {
      return;
    }
    fprintf(f, "%*s%s = ", indent, "", k->name);
    write_real(f, ldpmp_input_real(in, path));
    fputs(";\n", f);
    return;
  case LDPMP_KEY_INT:
    if (!ldpmp_input_has(in, path) && !k->def) {
      return;
    }
    fprintf(f, "%*s%s = %ld;\n", indent, "", k->name,
            ldpmp_input_int(in, path));
    return;
  case LDPMP_KEY_BOOL:
    if (!ldpmp_input_has(in, path) && !k->def) {
      return;
    }
    fprintf(f, "%*s%s = %s;\n", indent, "", k->name,
            ldpmp_input_bool(in, path) ? "true" : "false");
    return;
  case LDPMP_KEY_STRING:
  case LDPMP_KEY_ENUM: {
    const char *v = ldpmp_input_string(in, path);
    if (!v) {
      return;
    }
    fprintf(f, "%*s%s = ", indent, "", k->name);
    write_string(f, v);
    fputs(";\n", f);
    return;
  }
  case LDPMP_KEY_GROUP:
    fprintf(f, "%*s%s = {\n", indent, "", k->name);
    write_group(in, f, k->children, path, indent + 2);
    fprintf(f, "%*s};\n", indent, "");
    return;
  case LDPMP_KEY_LIST: {
    size_t n = ldpmp_input_count(in, path);
    if (!ldpmp_input_has(in, path)) {
      return;
    }
    fprintf(f, "%*s%s = (\n", indent, "", k->name);
    for (size_t i = 0; i < n; i++) {
      char epath[640];
      snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
      fprintf(f, "%*s{\n", indent + 2, "");
      write_group(in, f, k->children, epath, indent + 4);
      fprintf(f, "%*s}%s\n", indent + 2, "", i + 1 < n ? "," : "");
    }
    fprintf(f, "%*s);\n", indent, "");
    return;
  }
  case LDPMP_KEY_REAL_ARRAY: {
    if (!ldpmp_input_has(in, path)) {
      return;
    }
    size_t n = ldpmp_input_count(in, path);
    fprintf(f, "%*s%s = [", indent, "", k->name);
    for (size_t i = 0; i < n; i++) {
      char epath[640];
      snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
      fputs(i ? ", " : " ", f);
      write_real(f, ldpmp_input_real(in, epath));
    }
    fputs(" ];\n", f);
    return;
  }
  default:
    return;
  }
}

static void write_group(const ldpmp_input *in, FILE *f, const ldpmp_key *table,
                        const char *prefix, int indent) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, k->name);
    write_key(in, f, k, path, indent);
  }
}

int ldpmp_input_write(const ldpmp_input *in, const char *path) {
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s: %s", tmp, strerror(errno));
  }
  fprintf(f, "# written by ldpmp %s from %s (defaults filled in)\n",
          ldpmp_version(), ldpmp_input_filename(in));
  write_group(in, f, ldpmp_input_schema(in), "", 0);
  int bad = ferror(f);
  if (fclose(f) != 0 || bad) {
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "cannot write %s", tmp);
  }
  if (rename(tmp, path) != 0) {
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "cannot rename %s to %s: %s", tmp, path,
                       strerror(errno));
  }
  return LDPMP_SUCCESS;
}

/* ------------------------------------------------------------ flat form */

/* path with list indices written "[]" (for matching exclusions) */
static void generic_path(char *out, size_t size, const char *path) {
  size_t o = 0;
  for (const char *p = path; *p && o + 3 < size; p++) {
    out[o++] = *p;
    if (*p == '[') {
      while (p[1] && p[1] != ']') {
        p++;
      }
    }
  }
  out[o] = '\0';
}

static int path_listed(const char *path, const char *const *list) {
  char g[640];
  generic_path(g, sizeof g, path);
  for (; list && *list; list++) {
    size_t n = strlen(*list);
    if (strncmp(g, *list, n) == 0 && (g[n] == '\0' || g[n] == '.')) {
      return 1;
    }
  }
  return 0;
}

static void write_flat(const ldpmp_input *in, FILE *f, const ldpmp_key *table,
                       const char *prefix, const char *const *include,
                       const char *const *exclude) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, k->name);
    if (path_listed(path, exclude)) {
      continue;
    }
    if (!prefix[0] && !path_listed(path, include)) {
      continue;
    }
    switch (k->type) {
    case LDPMP_KEY_GROUP:
      write_flat(in, f, k->children, path, include, exclude);
      break;
    case LDPMP_KEY_LIST: {
      size_t n = ldpmp_input_count(in, path);
      for (size_t i = 0; i < n; i++) {
        char epath[640];
        snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
        write_flat(in, f, k->children, epath, include, exclude);
      }
      break;
    }
    case LDPMP_KEY_REAL_ARRAY: {
      size_t n = ldpmp_input_count(in, path);
      fprintf(f, "%s = [", path);
      for (size_t i = 0; i < n; i++) {
        char epath[640];
        snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
        fputs(i ? ", " : " ", f);
        write_real(f, ldpmp_input_real(in, epath));
      }
      fputs(" ];\n", f);
      break;
    }
    case LDPMP_KEY_REAL:
      if (ldpmp_input_has(in, path) || k->def) {
        fprintf(f, "%s = ", path);
        write_real(f, ldpmp_input_real(in, path));
        fputs(";\n", f);
      }
      break;
    case LDPMP_KEY_INT:
      if (ldpmp_input_has(in, path) || k->def) {
        fprintf(f, "%s = %ld;\n", path, ldpmp_input_int(in, path));
      }
      break;
    case LDPMP_KEY_BOOL:
      if (ldpmp_input_has(in, path) || k->def) {
        fprintf(f, "%s = %s;\n", path,
                ldpmp_input_bool(in, path) ? "true" : "false");
      }
      break;
    case LDPMP_KEY_STRING:
    case LDPMP_KEY_ENUM: {
      const char *v = ldpmp_input_string(in, path);
      if (v) {
        fprintf(f, "%s = ", path);
        write_string(f, v);
        fputs(";\n", f);
      }
      break;
    }
    default:
      break;
    }
  }
}

int ldpmp_input_write_flat(const ldpmp_input *in, FILE *f,
                           const char *const *include,
                           const char *const *exclude) {
  write_flat(in, f, ldpmp_input_schema(in), "", include, exclude);
  return ferror(f) ? LDPMP_ERROR(LDPMP_EIO, "input: cannot write the flat "
                                            "form")
                   : LDPMP_SUCCESS;
}
