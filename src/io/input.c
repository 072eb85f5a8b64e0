/*
 * ldpmp io: validated input files. The only file that includes libconfig.
 *
 * The file is parsed by libconfig, then walked together with the schema:
 * every member must be declared (else: unknown key, with the closest valid
 * name suggested), have the declared type, lie in the declared range or
 * enumeration, and every required key must be present. Messages read
 * "FILE:LINE: KEY.PATH: what was expected".
 */
#define _POSIX_C_SOURCE 200809L
#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libconfig.h>

#include "ldpmp/input.h"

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

static const char *type_name(ldpmp_key_type t) {
  switch (t) {
  case LDPMP_KEY_REAL:
    return "a number";
  case LDPMP_KEY_INT:
    return "an integer";
  case LDPMP_KEY_BOOL:
    return "true or false";
  case LDPMP_KEY_STRING:
    return "a string";
  case LDPMP_KEY_ENUM:
    return "a string";
  case LDPMP_KEY_GROUP:
    return "a group { ... }";
  case LDPMP_KEY_LIST:
    return "a list of groups ( { ... }, ... )";
  case LDPMP_KEY_REAL_ARRAY:
    return "an array of numbers [ ... ]";
  default:
    return "?";
  }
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

/* Levenshtein distance of two short strings. */
static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 63 || lb > 63) {
    return 64;
  }
  size_t row[64];
  for (size_t j = 0; j <= lb; j++) {
    row[j] = j;
  }
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t cost = tolower((unsigned char)a[i - 1]) ==
                            tolower((unsigned char)b[j - 1])
                        ? 0
                        : 1;
      size_t best = diag + cost;
      if (row[j] + 1 < best) {
        best = row[j] + 1;
      }
      if (row[j - 1] + 1 < best) {
        best = row[j - 1] + 1;
      }
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

static const char *closest_key(const ldpmp_key *table, const char *name) {
  const char *best = NULL;
  size_t best_d = (size_t)-1;
  for (const ldpmp_key *k = table; k && k->name; k++) {
    size_t d = edit_distance(name, k->name);
    if (d < best_d) {
      best_d = d;
      best = k->name;
    }
  }
  size_t len = strlen(name);
  size_t limit = len <= 3 ? 1 : len <= 6 ? 2 : 3;
  return best_d <= limit ? best : NULL;
}

/* ------------------------------------------------------------- ranges */

typedef struct {
  double lo, hi;
  int lo_open, hi_open;
} range_spec;

static int parse_range(const char *text, range_spec *r) {
  const char *p = text;
  while (isspace((unsigned char)*p)) {
    p++;
  }
  if (*p != '(' && *p != '[') {
    return -1;
  }
  r->lo_open = *p == '(';
  char *end;
  r->lo = strtod(p + 1, &end);
  if (end == p + 1) {
    return -1;
  }
  p = end;
  while (isspace((unsigned char)*p) || *p == ',') {
    p++;
  }
  r->hi = strtod(p, &end);
  if (end == p) {
    return -1;
  }
  p = end;
  while (isspace((unsigned char)*p)) {
    p++;
  }
  if (*p != ')' && *p != ']') {
    return -1;
  }
  r->hi_open = *p == ')';
  return 0;
}

static int in_range(const range_spec *r, double v) {
  if (isnan(v)) {
    return 0;
  }
  if (r->lo_open ? !(v > r->lo) : !(v >= r->lo)) {
    return 0;
  }
  if (r->hi_open ? !(v < r->hi) : !(v <= r->hi)) {
    return 0;
  }
  return 1;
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
  if (!is_number_setting(s)) {
    return input_error_at(in, line, path, "expected %s, got %s",
                          key->type == LDPMP_KEY_INT ? "an integer"
                                                     : "a number",
                          setting_type_name(config_setting_type(s)));
  }
  if (key->type == LDPMP_KEY_INT &&
      config_setting_type(s) == CONFIG_TYPE_FLOAT) {
    return input_error_at(in, line, path, "expected an integer, got %.17g",
                          config_setting_get_float(s));
  }
  double v = setting_number(s);
  if (!isfinite(v)) {
    return input_error_at(in, line, path, "expected a finite number");
  }
  if (key->range) {
    range_spec r;
    if (parse_range(key->range, &r) != 0) {
      return LDPMP_ERROR(LDPMP_EINVAL, "schema: bad range '%s' for %s",
                         key->range, path);
    }
    if (!in_range(&r, v)) {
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

static void join_path(char *out, size_t size, const char *prefix,
                      const char *name) {
  if (prefix[0]) {
    snprintf(out, size, "%s.%s", prefix, name);
  } else {
    snprintf(out, size, "%s", name);
  }
}

/* A required key inside an absent group is missing as well. */
static int check_required_absent(const ldpmp_input *in, const ldpmp_key *table,
                                 const char *prefix, int line) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    join_path(path, sizeof path, prefix, k->name);
    if (k->required) {
      return input_error_at(in, line, path, "missing required key (%s%s%s)",
                            type_name(k->type), k->unit ? ", " : "",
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
    join_path(path, sizeof path, prefix, name ? name : "?");
    const ldpmp_key *key = name ? schema_find_n(table, name, strlen(name))
                                : NULL;
    if (!key) {
      const char *hint = name ? closest_key(table, name) : NULL;
      if (hint) {
        char hpath[512];
        join_path(hpath, sizeof hpath, prefix, hint);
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
    join_path(path, sizeof path, prefix, k->name);
    if (k->required) {
      return input_error_at(in, line, path, "missing required key (%s%s%s)",
                            type_name(k->type), k->unit ? ", " : "",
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
    int rc;
    if (config_error_type(&in->cfg) == CONFIG_ERR_FILE_IO) {
      rc = LDPMP_ERROR(LDPMP_EIO, "%s: cannot read file: %s", in->filename,
                       strerror(errno));
    } else {
      const char *hint =
          text && strstr(text, "mismatched element type")
              ? " (all numbers in an array must be of one kind: write 1.0, "
                "not 1, next to reals)"
              : "";
      rc = LDPMP_ERROR(LDPMP_EINPUT, "%s:%d: syntax error: %s%s",
                       in->filename, line, text ? text : "?", hint);
    }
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

int ldpmp_input_open(const char *path, const ldpmp_key *schema,
                     ldpmp_input **out) {
  *out = NULL;
  FILE *f = fopen(path, "r");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "%s: cannot open input file: %s", path,
                       strerror(errno));
  }
  ldpmp_input *in = NULL;
  int rc = input_new(path, schema, &in);
  if (rc != LDPMP_SUCCESS) {
    fclose(f);
    return rc;
  }
  int ok = config_read(&in->cfg, f) == CONFIG_TRUE;
  fclose(f);
  return finish_open(in, ok, out);
}

int ldpmp_input_parse_string(const char *text, const char *name,
                             const ldpmp_key *schema, ldpmp_input **out) {
  *out = NULL;
  ldpmp_input *in = NULL;
  LDPMP_CHECK(input_new(name, schema, &in));
  int ok = config_read_string(&in->cfg, text) == CONFIG_TRUE;
  return finish_open(in, ok, out);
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

/* ------------------------------------------------------ schema printing */

static void print_keys(FILE *f, const ldpmp_key *table, const char *prefix,
                       int markdown, int depth) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    join_path(path, sizeof path, prefix, k->name);
    if (k->type == LDPMP_KEY_LIST) {
      char epath[520];
      snprintf(epath, sizeof epath, "%s.[i]", path);
      if (markdown) {
        fprintf(f, "| `%s` | list of groups%s | | %s | | %s |\n", path,
                k->required ? ", required" : "", "", k->doc ? k->doc : "");
      } else {
        fprintf(f, "  %-40s list%s  %s\n", path,
                k->required ? " (required)" : "", k->doc ? k->doc : "");
      }
      print_keys(f, k->children, epath, markdown, depth + 1);
      continue;
    }
    if (k->type == LDPMP_KEY_GROUP) {
      if (markdown) {
        fprintf(f, "| `%s` | group%s | | | | %s |\n", path,
                k->required ? ", required" : "", k->doc ? k->doc : "");
      } else {
        fprintf(f, "  %-40s group%s  %s\n", path,
                k->required ? " (required)" : "", k->doc ? k->doc : "");
      }
      print_keys(f, k->children, path, markdown, depth + 1);
      continue;
    }
    const char *tname = k->type == LDPMP_KEY_REAL    ? "real"
                        : k->type == LDPMP_KEY_INT   ? "integer"
                        : k->type == LDPMP_KEY_BOOL  ? "bool"
                        : k->type == LDPMP_KEY_ENUM  ? "enum"
                        : k->type == LDPMP_KEY_STRING ? "string"
                                                      : "real array";
    char range[256] = "";
    if (k->type == LDPMP_KEY_ENUM && k->choices) {
      snprintf(range, sizeof range, "%s", k->choices);
      if (markdown) { /* '|' would split a markdown table cell */
        for (char *c = range; *c; c++) {
          if (*c == '|') {
            *c = '/';
          }
        }
      }
    } else if (k->range) {
      snprintf(range, sizeof range, "%s", k->range);
    }
    if (markdown) {
      fprintf(f, "| `%s` | %s%s | %s | %s | %s | %s |\n", path, tname,
              k->required ? ", required" : "", k->unit ? k->unit : "",
              k->def ? k->def : "", range, k->doc ? k->doc : "");
    } else {
      fprintf(f, "  %-40s %-8s %-6s", path, tname, k->unit ? k->unit : "");
      if (k->required) {
        fprintf(f, " required");
      } else if (k->def) {
        fprintf(f, " default %s", k->def);
      }
      if (range[0]) {
        fprintf(f, " in %s", range);
      }
      fprintf(f, "\n  %-40s   %s\n", "", k->doc ? k->doc : "");
    }
  }
}

static int schema_markdown_override = 0;

void ldpmp_input_set_schema_markdown(int markdown) {
  schema_markdown_override = markdown;
}

void ldpmp_input_print_schema(FILE *f, const ldpmp_key *schema,
                              const char *prefix, int markdown) {
  markdown = markdown || schema_markdown_override;
  if (markdown) {
    fprintf(f, "| key | type | unit | default | range / choices | meaning |\n"
               "|---|---|---|---|---|---|\n");
  }
  print_keys(f, schema, prefix ? prefix : "", markdown, 0);
}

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
      config_setting_t *s = NULL;
      resolve(in, epath, &s, NULL);
      write_real(f, s ? setting_number(s) : NAN);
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
    join_path(path, sizeof path, prefix, k->name);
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
          ldpmp_version(), in->filename);
  write_group(in, f, in->schema, "", 0);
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
