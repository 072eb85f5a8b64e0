/*
 * ldpmp io: internals shared by the input reader's files (not installed).
 *
 *   input.c         libconfig adapter: parse, validate against the schema,
 *                   getters (the only file that includes libconfig.h)
 *   input_text.c    the file's text before parsing: one-piece read, size and
 *                   type checks, integer literals rewritten to be read exactly
 *   input_schema.c  schema helpers: ranges, key-name hints, --help-input
 *   input_write.c   writing a validated input back (round trip)
 */
#ifndef LDPMP_IO_INPUT_IMPL_H
#define LDPMP_IO_INPUT_IMPL_H

#include <stddef.h>

#include "ldpmp/input.h"

/** Largest input file read (bytes); larger ones are refused up front. */
#define LDPMP_INPUT_MAX_BYTES ((size_t)64 << 20)

/** Read the whole file @p path (NUL-terminated copy in *text_out, its length
 *  in *len_out; caller frees). LDPMP_EIO when it cannot be opened or read,
 *  LDPMP_EINPUT ("PATH:1: ...") for a directory or a file past
 *  LDPMP_INPUT_MAX_BYTES. */
int ldpmp_input_text_read(const char *path, char **text_out, size_t *len_out);

/** Check @p text (@p len bytes) and return in *out (caller frees) the text
 *  libconfig is given: integer literals past 32 bits carry the L suffix,
 *  those past 64 bits are written as real literals. LDPMP_EINPUT
 *  ("NAME:LINE: ...") for a NUL byte or an @include. Line numbers are kept. */
int ldpmp_input_text_prepare(const char *name, const char *text, size_t len,
                             char **out);

/** The schema @p in was validated against. */
const ldpmp_key *ldpmp_input_schema(const ldpmp_input *in);

/** A numeric range "(lo, hi]" etc. as parsed from ldpmp_key.range. */
typedef struct {
  double lo, hi;
  int lo_open, hi_open;
} ldpmp_input_range;

/** Parse @p text; 0 on success, -1 if malformed. */
int ldpmp_input_range_parse(const char *text, ldpmp_input_range *r);
/** Nonzero if @p v lies in @p r (NaN never does). */
int ldpmp_input_range_contains(const ldpmp_input_range *r, double v);
/** "a number", "an integer", ... for messages. */
const char *ldpmp_input_type_name(ldpmp_key_type t);
/** The declared key of @p table closest to @p name (edit distance), or NULL
 *  when none is close enough to be a likely typo. */
const char *ldpmp_input_closest_key(const ldpmp_key *table, const char *name);
/** "prefix.name" (or "name" when prefix is empty) into out. */
void ldpmp_input_join_path(char *out, size_t size, const char *prefix,
                           const char *name);

#endif /* LDPMP_IO_INPUT_IMPL_H */
