/*
 * ldpmp io: validated input files. The only file that includes libconfig.
 *
 * The file's text is read and prepared by input_text.c (one-piece read,
 * integer literals made exact), parsed by libconfig from memory, then walked together with the schema:
 * every member must be declared (else: unknown key, with the closest valid
 * name suggested), have the declared type, lie in the declared range or
 * enumeration, and every required key must be present. Messages read
 * "FILE:LINE: KEY.PATH: what was expected".
 */
#define _POSIX_C_SOURCE 200809L
#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "input_impl.h"

struct ldpmp_input {
  config_t cfg;
  char *filename;
  const ldpmp_key *schema;
};

/* ------------------------------------------------------------ path walking */

#define PATH_MAX_SEGMENTS 32

typedef struct {
  const char *name; /* NULL for an index segment */
  size_t name_len;
  long index;
} path_segment;

static int split_path(const char *path, path_segment *seg, int *count) {
  int n = 0;
  const char *p = path;
  while (*p) {
    if (n == PATH_MAX_SEGMENTS) {
      return -1;
    }
    const char *end = strchr(p, '.');
    size_t len = end ? (size_t)(end - p) : strlen(p);
    if (len >= 2 && p[0] == '[' && p[len - 1] == ']') {
      seg[n].name = NULL;
      seg[n].name_len = 0;
      seg[n].index = strtol(p + 1, NULL, 10);
    } else {
      seg[n].name = p;
      seg[n].name_len = len;
      seg[n].index = -1;
    }
    n++;
    p += len;
    if (*p == '.') {
      p++;
    }
  }
  *count = n;
  return 0;
}

static const ldpmp_key *schema_find_n(const ldpmp_key *table, const char *name,
                                      size_t len) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    if (strlen(k->name) == len && strncmp(k->name, name, len) == 0) {
      return k;
    }
  }
  return NULL;
}

/* Resolve path: the schema key (NULL if undeclared), the setting (NULL if
 * absent) and the source line of the deepest existing setting. For an index
 * segment into a LIST the key stays the LIST key (its element is a group of
 * the LIST's children); into a REAL_ARRAY it stays the array key. */
static const ldpmp_key *resolve(const ldpmp_input *in, const char *path,
                                config_setting_t **setting_out, int *line_out) {
  path_segment seg[PATH_MAX_SEGMENTS];
  int count = 0;
  if (split_path(path, seg, &count) != 0) {
    return NULL;
  }
  const ldpmp_key *table = in->schema;
  const ldpmp_key *key = NULL;
  config_setting_t *s = config_root_setting(&in->cfg);
  int line = 1;
  int in_element = 0; /* the previous segment selected a LIST element */
  for (int i = 0; i < count; i++) {
    if (seg[i].name) {
      if (key && !in_element && key->type != LDPMP_KEY_GROUP) {
        return NULL;
      }
      key = schema_find_n(table, seg[i].name, seg[i].name_len);
      if (!key) {
        return NULL;
      }
      if (s) {
        char name[128];
        size_t len = seg[i].name_len < sizeof name - 1 ? seg[i].name_len
                                                       : sizeof name - 1;
        memcpy(name, seg[i].name, len);
        name[len] = '\0';
        s = config_setting_get_member(s, name);
        if (s && config_setting_source_line(s) > 0) {
          line = config_setting_source_line(s);
        }
      }
      table = key->children;
      in_element = 0;
    } else {
      if (!key || (key->type != LDPMP_KEY_LIST &&
                   key->type != LDPMP_KEY_REAL_ARRAY) || in_element) {
        return NULL;
      }
      if (s) {
        s = seg[i].index >= 0 && seg[i].index < config_setting_length(s)
                ? config_setting_get_elem(s, (unsigned int)seg[i].index)
                : NULL;
        if (s && config_setting_source_line(s) > 0) {
          line = config_setting_source_line(s);
        }
      }
      table = key->children;
      in_element = key->type == LDPMP_KEY_LIST;
    }
  }
  if (setting_out) {
    *setting_out = s;
  }
  if (line_out) {
    *line_out = line;
  }
  return key;
}

/* -------------------------------------------------------------- messages */

static int input_error_at(const ldpmp_input *in, int line, const char *path,
                          const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int input_error_at(const ldpmp_input *in, int line, const char *path,
                          const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return LDPMP_ERROR(LDPMP_EINPUT, "%s:%d: %s: %s", in->filename,
                     line > 0 ? line : 1, path, msg);
}

int ldpmp_input_error(const ldpmp_input *in, const char *path, const char *fmt,
                      ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return input_error_at(in, ldpmp_input_line(in, path), path, "%s", msg);
}


static const char *setting_type_name(int t) {
  switch (t) {
  case CONFIG_TYPE_INT:
  case CONFIG_TYPE_INT64:
    return "an integer";
  case CONFIG_TYPE_FLOAT:
    return "a number";
  case CONFIG_TYPE_STRING:
    return "a string";
  case CONFIG_TYPE_BOOL:
    return "a boolean";
  case CONFIG_TYPE_GROUP:
    return "a group";
  case CONFIG_TYPE_ARRAY:
    return "an array";
  case CONFIG_TYPE_LIST:
    return "a list";
  default:
    return "something else";
  }
}


static int is_number_setting(const config_setting_t *s) {
  int t = config_setting_type(s);
  return t == CONFIG_TYPE_INT || t == CONFIG_TYPE_INT64 ||
         t == CONFIG_TYPE_FLOAT;
}

static double setting_number(const config_setting_t *s) {
  int t = config_setting_type(s);
  if (t == CONFIG_TYPE_FLOAT) {
    return config_setting_get_float(s);
  }
  if (t == CONFIG_TYPE_INT64) {
    return (double)config_setting_get_int64(s);
  }
  return (double)config_setting_get_int(s);
}

static int check_number(const ldpmp_input *in, const ldpmp_key *key,
                        const config_setting_t *s, const char *path) {
  int line = config_setting_source_line(s);
  int t = config_setting_type(s);
  if (!is_number_setting(s)) {
    return input_error_at(in, line, path, "expected %s, got %s",
                          key->type == LDPMP_KEY_INT ? "an integer"
                                                     : "a number",
                          setting_type_name(t));
  }
  if (key->type == LDPMP_KEY_INT && t == CONFIG_TYPE_FLOAT) {
    double f = config_setting_get_float(s);
    if (isfinite(f) && f == floor(f) && fabs(f) >= 0x1p63) {
      /* an integer literal past 64 bits arrives here as a real */
      return input_error_at(in, line, path,
                            "integer %.17g too large (at most %lld in "
                            "magnitude%s%s)",
                            f, LLONG_MAX, key->range ? "; range " : "",
                            key->range ? key->range : "");
    }
    return input_error_at(in, line, path, "expected an integer, got %.17g",
                          f);
  }
  if (key->type == LDPMP_KEY_INT) {
    long long iv = t == CONFIG_TYPE_INT64 ? config_setting_get_int64(s)
                                          : config_setting_get_int(s);
    if (iv < LONG_MIN || iv > LONG_MAX) {
      return input_error_at(in, line, path,
                            "integer %lld too large for this platform's long",
                            iv);
    }
    if (key->range) {
      ldpmp_input_range r;
      if (ldpmp_input_range_parse(key->range, &r) != 0) {
        return LDPMP_ERROR(LDPMP_EINVAL, "schema: bad range '%s' for %s",
                           key->range, path);
      }
      /* long double holds every 64-bit integer exactly: 2^63-1 is not
       * rounded into a range that ends below it */
      long double x = (long double)iv;
      int below = r.lo_open ? !(x > r.lo) : !(x >= r.lo);
      int above = r.hi_open ? !(x < r.hi) : !(x <= r.hi);
      if (below || above) {
        return input_error_at(in, line, path, "value %lld out of range %s%s%s",
                              iv, key->range, key->unit ? " " : "",
                              key->unit ? key->unit : "");
      }
    }
    return LDPMP_SUCCESS;
  }
  double v = setting_number(s);
  if (!isfinite(v)) {
    return input_error_at(in, line, path, "expected a finite number");
  }
  if (key->range) {
    ldpmp_input_range r;
    if (ldpmp_input_range_parse(key->range, &r) != 0) {
      return LDPMP_ERROR(LDPMP_EINVAL, "schema: bad range '%s' for %s",
                         key->range, path);
    }
    if (!ldpmp_input_range_contains(&r, v)) {
      return input_error_at(in, line, path,
                            "value %.6g out of range %s%s%s", v, key->range,
                            key->unit ? " " : "", key->unit ? key->unit : "");
    }
  }
  return LDPMP_SUCCESS;
}

static int check_choice(const ldpmp_input *in, const ldpmp_key *key,
                        const char *value, int line, const char *path) {
  const char *c = key->choices ? key->choices : "";
  size_t vlen = strlen(value);
  while (*c) {
    const char *bar = strchr(c, '|');
    size_t len = bar ? (size_t)(bar - c) : strlen(c);
    if (len == vlen && strncmp(c, value, len) == 0) {
      return LDPMP_SUCCESS;
    }
    c += len;
    if (*c == '|') {
      c++;
    }
  }
  return input_error_at(in, line, path, "'%s' is not one of %s", value,
                        key->choices ? key->choices : "(none)");
}

/* ------------------------------------------------------------ validation */

static int validate_group(const ldpmp_input *in, const config_setting_t *group,
                          const ldpmp_key *table, const char *prefix);


/* A required key inside an absent group is missing as well. */
static int check_required_absent(const ldpmp_input *in, const ldpmp_key *table,
                                 const char *prefix, int line) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, k->name);
    if (k->required) {
      return input_error_at(in, line, path, "missing required key (%s%s%s)",
                            ldpmp_input_type_name(k->type), k->unit ? ", " : "",
                            k->unit ? k->unit : "");
    }
    if (k->type == LDPMP_KEY_GROUP) {
      LDPMP_CHECK(check_required_absent(in, k->children, path, line));
    }
  }
  return LDPMP_SUCCESS;
}

static int validate_value(const ldpmp_input *in, const ldpmp_key *key,
                          const config_setting_t *s, const char *path) {
  int line = config_setting_source_line(s);
  int t = config_setting_type(s);
  switch (key->type) {
  case LDPMP_KEY_REAL:
  case LDPMP_KEY_INT:
    return check_number(in, key, s, path);
  case LDPMP_KEY_BOOL:
    if (t != CONFIG_TYPE_BOOL) {
      return input_error_at(in, line, path, "expected true or false, got %s",
                            setting_type_name(t));
    }
    return LDPMP_SUCCESS;
  case LDPMP_KEY_STRING:
  case LDPMP_KEY_ENUM:
    if (t != CONFIG_TYPE_STRING) {
      if (key->type == LDPMP_KEY_ENUM) {
        return input_error_at(in, line, path,
                              "expected a string, one of %s; got %s",
                              key->choices, setting_type_name(t));
      }
      return input_error_at(in, line, path, "expected a string, got %s",
                            setting_type_name(t));
    }
    if (key->type == LDPMP_KEY_ENUM) {
      return check_choice(in, key, config_setting_get_string(s), line, path);
    }
    return LDPMP_SUCCESS;
  case LDPMP_KEY_GROUP:
    if (t != CONFIG_TYPE_GROUP) {
      return input_error_at(in, line, path, "expected a group { ... }, got %s",
                            setting_type_name(t));
    }
    return validate_group(in, s, key->children, path);
  case LDPMP_KEY_LIST: {
    if (t != CONFIG_TYPE_LIST) {
      return input_error_at(in, line, path,
                            "expected a list of groups ( { ... }, ... ), got %s",
                            setting_type_name(t));
    }
    size_t n = (size_t)config_setting_length(s);
    if (n < key->min_count || (key->max_count && n > key->max_count)) {
      if (key->max_count) {
        return input_error_at(in, line, path,
                              "expected %zu to %zu elements, got %zu",
                              key->min_count, key->max_count, n);
      }
      return input_error_at(in, line, path,
                            "expected at least %zu elements, got %zu",
                            key->min_count, n);
    }
    for (size_t i = 0; i < n; i++) {
      const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
      char epath[640];
      snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
      if (config_setting_type(e) != CONFIG_TYPE_GROUP) {
        return input_error_at(in, config_setting_source_line(e), epath,
                              "expected a group { ... }, got %s",
                              setting_type_name(config_setting_type(e)));
      }
      LDPMP_CHECK(validate_group(in, e, key->children, epath));
    }
    return LDPMP_SUCCESS;
  }
  case LDPMP_KEY_REAL_ARRAY: {
    if (t != CONFIG_TYPE_ARRAY && t != CONFIG_TYPE_LIST) {
      return input_error_at(in, line, path,
                            "expected an array of numbers [ ... ], got %s",
                            setting_type_name(t));
    }
    size_t n = (size_t)config_setting_length(s);
    if (n < key->min_count || (key->max_count && n > key->max_count)) {
      return input_error_at(in, line, path,
                            "expected %zu to %zu numbers, got %zu",
                            key->min_count, key->max_count, n);
    }
    ldpmp_key element = *key;
    element.type = LDPMP_KEY_REAL;
    for (size_t i = 0; i < n; i++) {
      const config_setting_t *e = config_setting_get_elem(s, (unsigned)i);
      char epath[640];
      snprintf(epath, sizeof epath, "%s.[%zu]", path, i);
      LDPMP_CHECK(check_number(in, &element, e, epath));
    }
    return LDPMP_SUCCESS;
  }
  default:
    return LDPMP_ERROR(LDPMP_EINVAL, "schema: bad type for %s", path);
  }
}

static int validate_group(const ldpmp_input *in, const config_setting_t *group,
                          const ldpmp_key *table, const char *prefix) {
  int n = config_setting_length(group);
  for (int i = 0; i < n; i++) {
    const config_setting_t *s = config_setting_get_elem(group, (unsigned)i);
    const char *name = config_setting_name(s);
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, name ? name : "?");
    const ldpmp_key *key = name ? schema_find_n(table, name, strlen(name))
                                : NULL;
    if (!key) {
      const char *hint = name ? ldpmp_input_closest_key(table, name) : NULL;
      if (hint) {
        char hpath[512];
        ldpmp_input_join_path(hpath, sizeof hpath, prefix, hint);
        return input_error_at(in, config_setting_source_line(s), path,
                              "unknown key; did you mean '%s'?", hpath);
      }
      return input_error_at(in, config_setting_source_line(s), path,
                            "unknown key%s%s%s", prefix[0] ? " in '" : "",
                            prefix, prefix[0] ? "'" : "");
    }
    LDPMP_CHECK(validate_value(in, key, s, path));
  }
  int line = config_setting_source_line(group);
  for (const ldpmp_key *k = table; k && k->name; k++) {
    if (config_setting_get_member(group, k->name)) {
      continue;
    }
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, k->name);
    if (k->required) {
      return input_error_at(in, line, path, "missing required key (%s%s%s)",
                            ldpmp_input_type_name(k->type), k->unit ? ", " : "",
                            k->unit ? k->unit : "");
    }
    if (k->type == LDPMP_KEY_GROUP) {
      LDPMP_CHECK(check_required_absent(in, k->children, path, line));
    }
  }
  return LDPMP_SUCCESS;
}

/* --------------------------------------------------------------- open */

static int finish_open(ldpmp_input *in, int ok, ldpmp_input **out) {
  if (!ok) {
    const char *text = config_error_text(&in->cfg);
    int line = config_error_line(&in->cfg);
    const char *hint =
        text && strstr(text, "mismatched element type")
            ? " (all numbers in an array must be of one kind: write 1.0, "
              "not 1, next to reals)"
            : "";
    int rc = LDPMP_ERROR(LDPMP_EINPUT, "%s:%d: syntax error: %s%s",
                         in->filename, line > 0 ? line : 1, text ? text : "?",
                         hint);
    ldpmp_input_destroy(&in);
    return rc;
  }
  int rc = validate_group(in, config_root_setting(&in->cfg), in->schema, "");
  if (rc != LDPMP_SUCCESS) {
    ldpmp_input_destroy(&in);
    return rc;
  }
  *out = in;
  return LDPMP_SUCCESS;
}

static int input_new(const char *name, const ldpmp_key *schema,
                     ldpmp_input **out) {
  ldpmp_input *in = calloc(1, sizeof *in);
  if (!in) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "input: out of memory");
  }
  in->filename = strdup(name ? name : "(input)");
  if (!in->filename) {
    free(in);
    return LDPMP_ERROR(LDPMP_ENOMEM, "input: out of memory");
  }
  in->schema = schema;
  config_init(&in->cfg);
  config_set_options(&in->cfg, 0); /* no silent int->float conversion */
  *out = in;
  return LDPMP_SUCCESS;
}

/* Parse @p text (len bytes) from memory, after ldpmp_input_text_prepare;
 * frees nothing of the caller's. */
static int parse_text(const char *name, const char *text, size_t len,
                      const ldpmp_key *schema, ldpmp_input **out) {
  char *prepared = NULL;
  LDPMP_CHECK(ldpmp_input_text_prepare(name, text, len, &prepared));
  ldpmp_input *in = NULL;
  int rc = input_new(name, schema, &in);
  if (rc != LDPMP_SUCCESS) {
    free(prepared);
    return rc;
  }
  int ok = config_read_string(&in->cfg, prepared) == CONFIG_TRUE;
  free(prepared);
  return finish_open(in, ok, out);
}

int ldpmp_input_open(const char *path, const ldpmp_key *schema,
                     ldpmp_input **out) {
  *out = NULL;
  char *text = NULL;
  size_t len = 0;
  LDPMP_CHECK(ldpmp_input_text_read(path, &text, &len));
  int rc = parse_text(path, text, len, schema, out);
  free(text);
  return rc;
}

int ldpmp_input_parse_string(const char *text, const char *name,
                             const ldpmp_key *schema, ldpmp_input **out) {
  *out = NULL;
  return parse_text(name ? name : "(input)", text, strlen(text), schema, out);
}

void ldpmp_input_destroy(ldpmp_input **in) {
  if (!in || !*in) {
    return;
  }
  config_destroy(&(*in)->cfg);
  free((*in)->filename);
  free(*in);
  *in = NULL;
}

/* -------------------------------------------------------------- getters */

int ldpmp_input_has(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  return resolve(in, path, &s, NULL) && s != NULL;
}

int ldpmp_input_line(const ldpmp_input *in, const char *path) {
  int line = 1;
  resolve(in, path, NULL, &line);
  return line;
}

const char *ldpmp_input_filename(const ldpmp_input *in) {
  return in->filename;
}

const ldpmp_key *ldpmp_input_schema(const ldpmp_input *in) {
  return in->schema;
}

static const ldpmp_key *lookup(const ldpmp_input *in, const char *path,
                               config_setting_t **s) {
  const ldpmp_key *key = resolve(in, path, s, NULL);
  assert(key != NULL && "ldpmp_input: path not declared in the schema");
  return key;
}

double ldpmp_input_real(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  if (!key) {
    return NAN;
  }
  if (s && is_number_setting(s)) {
    return setting_number(s);
  }
  return key->def ? strtod(key->def, NULL) : NAN;
}

long ldpmp_input_int(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  if (!key) {
    return 0;
  }
  if (s && is_number_setting(s)) {
    return config_setting_type(s) == CONFIG_TYPE_INT64
               ? (long)config_setting_get_int64(s)
               : (long)setting_number(s);
  }
  return key->def ? strtol(key->def, NULL, 10) : 0;
}

int ldpmp_input_bool(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  if (!key) {
    return 0;
  }
  if (s && config_setting_type(s) == CONFIG_TYPE_BOOL) {
    return config_setting_get_bool(s);
  }
  return key->def && (strcmp(key->def, "true") == 0 ||
                      strcmp(key->def, "1") == 0);
}

const char *ldpmp_input_string(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  if (!key) {
    return NULL;
  }
  if (s && config_setting_type(s) == CONFIG_TYPE_STRING) {
    return config_setting_get_string(s);
  }
  return key->def;
}

int ldpmp_input_enum(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  const char *value = ldpmp_input_string(in, path);
  if (!key || !value || !key->choices) {
    return -1;
  }
  int index = 0;
  const char *c = key->choices;
  size_t vlen = strlen(value);
  while (*c) {
    const char *bar = strchr(c, '|');
    size_t len = bar ? (size_t)(bar - c) : strlen(c);
    if (len == vlen && strncmp(c, value, len) == 0) {
      return index;
    }
    index++;
    c += len;
    if (*c == '|') {
      c++;
    }
  }
  return -1;
}

size_t ldpmp_input_count(const ldpmp_input *in, const char *path) {
  config_setting_t *s = NULL;
  const ldpmp_key *key = lookup(in, path, &s);
  if (!key || !s) {
    return 0;
  }
  int t = config_setting_type(s);
  if (t == CONFIG_TYPE_LIST || t == CONFIG_TYPE_ARRAY ||
      t == CONFIG_TYPE_GROUP) {
    return (size_t)config_setting_length(s);
  }
  return 0;
}

