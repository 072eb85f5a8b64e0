/*
 * ldpmp io (internal): files written under a temporary name and renamed
 * into place, so a reader never sees a half-written file and a killed run
 * leaves the previous complete file. The temporary of PATH is
 * PATH.tmp.<pid>; temporaries of processes that no longer run are stale
 * and removed when the file is next written.
 */
#ifndef LDPMP_IO_ATOMIC_H
#define LDPMP_IO_ATOMIC_H

#include <stddef.h>

/** "PATH.tmp.<pid of this process>" into out; LDPMP_EINVAL if too long. */
int ldpmp_atomic_temp_name(const char *path, char *out, size_t size);

/** Remove PATH.tmp.<pid> files left by processes that no longer run (a
 *  kill during a write). *removed (may be NULL) counts them. Errors other
 *  than an unreadable folder are ignored (a stale file is only clutter). */
int ldpmp_atomic_remove_stale(const char *path, size_t *removed);

/** The same for every file in the folder of @p path (a run's output
 *  folder: its checkpoint, frames and series). */
int ldpmp_atomic_remove_stale_dir(const char *path);

#endif /* LDPMP_IO_ATOMIC_H */
