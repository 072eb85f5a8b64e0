/**
 * @file input.h
 * @brief Validated input files (libconfig syntax) through one schema layer.
 *
 * A schema is a static table of ldpmp_key entries (terminated by an entry
 * whose name is NULL). ldpmp_input_open() parses a file and validates it
 * against the schema before anything runs: syntax errors, unknown keys (with
 * the closest valid name suggested), wrong types, values out of range,
 * unknown enumeration values and missing required keys are all reported as
 * LDPMP_EINPUT with a message of the form
 *
 *     FILE:LINE: KEY.PATH: what was expected
 *
 * Key paths are dotted, list elements are written `[i]` (0-based), e.g.
 * `material.leonov.chain.[2].theta`.
 *
 * After a successful open, getters return the value or the schema default;
 * they never fail for keys the schema declares (asking for an undeclared
 * path is a programming error and aborts via assert in debug builds and
 * returns NaN / 0 / NULL otherwise). Cross-field checks (e.g. f_s >= 2 mu0
 * f_t) are done by the caller and reported with ldpmp_input_error(), which
 * formats the same FILE:LINE: KEY.PATH: prefix.
 *
 * The schema is also the documentation: ldpmp_input_print_schema() lists
 * every key with type, unit, default, range and description.
 */
#ifndef LDPMP_INPUT_H
#define LDPMP_INPUT_H

#include <stdio.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

typedef enum {
  LDPMP_KEY_END = 0,   /**< (unused marker) */
  LDPMP_KEY_REAL,      /**< floating point; integers are accepted */
  LDPMP_KEY_INT,       /**< integer */
  LDPMP_KEY_BOOL,      /**< true / false */
  LDPMP_KEY_STRING,    /**< free text (file names, labels) */
  LDPMP_KEY_ENUM,      /**< one of the '|'-separated choices */
  LDPMP_KEY_GROUP,     /**< { ... } with the keys in children */
  LDPMP_KEY_LIST,      /**< ( {...}, {...} ): each element a group of children */
  LDPMP_KEY_REAL_ARRAY /**< [ 1.0, 2.0, ... ] of numbers, range per element */
} ldpmp_key_type;

/** One key of a schema. Use designated initialisers; unset fields are 0. */
typedef struct ldpmp_key {
  const char *name;     /**< key name; NULL terminates the table */
  ldpmp_key_type type;  /**< value type */
  const char *unit;     /**< SI unit ("Pa", "m", "s", "1", ...) or NULL */
  const char *doc;      /**< one-line description */
  int required;         /**< nonzero: must be present */
  const char *def;      /**< default as text ("3e9", "cvode", "true"), or NULL */
  const char *range;    /**< REAL/INT/REAL_ARRAY: "(0, 0.5)", "[0, inf)",
                             "(-1, 0.5)"; NULL = unrestricted */
  const char *choices;  /**< ENUM: "explicit|cvode" */
  const struct ldpmp_key *children; /**< GROUP and LIST: element keys */
  size_t min_count;     /**< LIST / REAL_ARRAY: minimum number of elements */
  size_t max_count;     /**< LIST / REAL_ARRAY: maximum (0 = no limit) */
} ldpmp_key;

/** A parsed, validated input file (opaque). */
typedef struct ldpmp_input ldpmp_input;

/**
 * Read and validate @p path against @p schema.
 * @return LDPMP_SUCCESS, LDPMP_EIO (cannot read) or LDPMP_EINPUT; the error
 *         message (ldpmp_error_message) holds "FILE:LINE: KEY: ...".
 */
int ldpmp_input_open(const char *path, const ldpmp_key *schema,
                     ldpmp_input **out);
/** Same, from text in memory; @p name is used in messages. */
int ldpmp_input_parse_string(const char *text, const char *name,
                             const ldpmp_key *schema, ldpmp_input **out);
/** Free; NULL-safe, sets *in to NULL. */
void ldpmp_input_destroy(ldpmp_input **in);

/** Nonzero if the key is present in the file (defaults do not count). */
int ldpmp_input_has(const ldpmp_input *in, const char *path);
/** REAL (or INT) value or default; NaN if absent without default. */
double ldpmp_input_real(const ldpmp_input *in, const char *path);
/** INT value or default; 0 if absent without default. */
long ldpmp_input_int(const ldpmp_input *in, const char *path);
/** BOOL value or default (0 if none). */
int ldpmp_input_bool(const ldpmp_input *in, const char *path);
/** STRING or ENUM text or default; NULL if absent without default.
 *  The pointer lives as long as @p in. */
const char *ldpmp_input_string(const ldpmp_input *in, const char *path);
/** ENUM: index of the value among the schema's choices (0-based), or of the
 *  default; -1 if absent without default. */
int ldpmp_input_enum(const ldpmp_input *in, const char *path);
/** Number of elements of a LIST or REAL_ARRAY (0 if absent). */
size_t ldpmp_input_count(const ldpmp_input *in, const char *path);
/** Line of the key in the file (of its parent group if absent; 0 if none). */
int ldpmp_input_line(const ldpmp_input *in, const char *path);
/** File name given at open. */
const char *ldpmp_input_filename(const ldpmp_input *in);

/**
 * Raise LDPMP_EINPUT with message "FILE:LINE: PATH: <formatted>" and return
 * LDPMP_EINPUT. For checks the schema cannot express (cross-field, physics).
 */
int ldpmp_input_error(const ldpmp_input *in, const char *path,
                      const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/** Print the schema as a readable key list (markdown=0) or markdown table
 *  sections (markdown=1); @p prefix is prepended to key paths (may be ""). */
void ldpmp_input_print_schema(FILE *f, const ldpmp_key *schema,
                              const char *prefix, int markdown);

/** Make every later ldpmp_input_print_schema() call print markdown
 *  (used by `ldpmp --markdown <command> --help-input` to generate
 *  docs/input.md). */
void ldpmp_input_set_schema_markdown(int markdown);

/** Write the validated input back (all declared keys, defaults filled) in
 *  libconfig syntax; for round trips and for recording a run's settings. */
int ldpmp_input_write(const ldpmp_input *in, const char *path);

/** Write the values (defaults filled in) as one line per key,
 *  "key.path = value;", for the top-level keys named in @p include
 *  (NULL-terminated) except the paths in @p exclude, where list elements
 *  are written "[]" ("loading.channels.[].values"). Used to record what
 *  defines a run's state in its checkpoint. */
int ldpmp_input_write_flat(const ldpmp_input *in, FILE *f,
                           const char *const *include,
                           const char *const *exclude);

LDPMP_END_DECLS
#endif /* LDPMP_INPUT_H */
