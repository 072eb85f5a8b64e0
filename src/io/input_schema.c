/*
 * ldpmp io: schema helpers of the input reader: numeric ranges, the closest
 * valid key name for "did you mean", and the key listing behind
 * `--help-input` and docs/input.md.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_impl.h"

const char *ldpmp_input_type_name(ldpmp_key_type t) {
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

const char *ldpmp_input_closest_key(const ldpmp_key *table, const char *name) {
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

int ldpmp_input_range_parse(const char *text, ldpmp_input_range *r) {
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

int ldpmp_input_range_contains(const ldpmp_input_range *r, double v) {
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

void ldpmp_input_join_path(char *out, size_t size, const char *prefix,
                           const char *name) {
  if (prefix[0]) {
    snprintf(out, size, "%s.%s", prefix, name);
  } else {
    snprintf(out, size, "%s", name);
  }
}

/* ------------------------------------------------------ schema printing */

static void print_keys(FILE *f, const ldpmp_key *table, const char *prefix,
                       int markdown, int depth) {
  for (const ldpmp_key *k = table; k && k->name; k++) {
    char path[512];
    ldpmp_input_join_path(path, sizeof path, prefix, k->name);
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
