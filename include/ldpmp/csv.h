/**
 * @file csv.h
 * @brief CSV result files: a header line, then one row of numbers per step,
 *        flushed after each row so a killed run keeps every finished step.
 */
#ifndef LDPMP_CSV_H
#define LDPMP_CSV_H

#include <stddef.h>
#include "ldpmp/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ldpmp_csv ldpmp_csv;

/** Create (truncate) @p path and write the header of @p ncol columns. */
int ldpmp_csv_open(const char *path, const char *const *columns, size_t ncol,
                   ldpmp_csv **out);
/** Open @p path for appending rows (restart); the header is not rewritten. */
int ldpmp_csv_append(const char *path, size_t ncol, ldpmp_csv **out);
/** Write one row of ncol values (%.17g) and flush. */
int ldpmp_csv_row(ldpmp_csv *c, const double *values);
/** Close; NULL-safe; sets *c to NULL. */
void ldpmp_csv_close(ldpmp_csv **c);

#ifdef __cplusplus
}
#endif
#endif /* LDPMP_CSV_H */
