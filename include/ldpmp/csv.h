/**
 * @file csv.h
 * @brief CSV result files: a header line, then one row of numbers per step,
 *        written to the file as each row is complete, so a killed run keeps
 *        every finished step.
 *
 * A row is written whole or not at all: when the disk is full (or another
 * write error occurs) the file is cut back to its last complete row and the
 * error (LDPMP_EIO) names that row by its first column ("step = 9"). An
 * atomic CSV (ldpmp_csv_open_atomic) is written to PATH.tmp.<pid> and only
 * replaces PATH on ldpmp_csv_commit(); closing it uncommitted discards it,
 * and temporaries left by killed processes are removed on the next open.
 */
#ifndef LDPMP_CSV_H
#define LDPMP_CSV_H

#include <stddef.h>
#include "ldpmp/core.h"

LDPMP_BEGIN_DECLS

typedef struct ldpmp_csv ldpmp_csv;

/** Create (truncate) @p path and write the header of @p ncol columns. */
int ldpmp_csv_open(const char *path, const char *const *columns, size_t ncol,
                   ldpmp_csv **out);
/** Same; with @p atomic nonzero the rows go to PATH.tmp.<pid>, and @p path
 *  is replaced only by ldpmp_csv_commit(). */
int ldpmp_csv_open_atomic(const char *path, const char *const *columns,
                          size_t ncol, int atomic, ldpmp_csv **out);
/** Open @p path for appending rows (restart); the header is not rewritten,
 *  an incomplete last line is cut off. */
int ldpmp_csv_append(const char *path, size_t ncol, ldpmp_csv **out);
/** Write one row of ncol values (%.17g), whole or not at all. */
int ldpmp_csv_row(ldpmp_csv *c, const double *values);
/** Complete data rows in the file (for an appended file: with the old). */
size_t ldpmp_csv_rows(const ldpmp_csv *c);
/** Close and move the file to @p name (NULL: the path given at open); the
 *  only way an atomic CSV reaches its final name. Closes *c in every case. */
int ldpmp_csv_commit(ldpmp_csv **c, const char *name);
/** Close; an atomic CSV not committed is removed. NULL-safe; sets *c to
 *  NULL. */
void ldpmp_csv_close(ldpmp_csv **c);

LDPMP_END_DECLS
#endif /* LDPMP_CSV_H */
