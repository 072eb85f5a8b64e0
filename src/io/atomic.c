/* ldpmp io: temporary names and stale temporaries of atomic writes. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "ldpmp/core.h"
#include "atomic.h"

int ldpmp_atomic_temp_name(const char *path, char *out, size_t size) {
  int n = snprintf(out, size, "%s.tmp.%ld", path, (long)getpid());
  if (n < 0 || (size_t)n >= size) {
    return LDPMP_ERROR(LDPMP_EINVAL, "path too long: %s", path);
  }
  return LDPMP_SUCCESS;
}

int ldpmp_atomic_remove_stale(const char *path, size_t *removed) {
  if (removed) {
    *removed = 0;
  }
  char dir[4096];
  const char *slash = strrchr(path, '/');
  const char *base = slash ? slash + 1 : path;
  if (slash) {
    size_t len = (size_t)(slash - path);
    if (len >= sizeof dir) {
      return LDPMP_ERROR(LDPMP_EINVAL, "path too long: %s", path);
    }
    memcpy(dir, path, len);
    dir[len] = '\0';
    if (len == 0) {
      strcpy(dir, "/");
    }
  } else {
    strcpy(dir, ".");
  }
  DIR *d = opendir(dir);
  if (!d) {
    return errno == ENOENT ? LDPMP_SUCCESS
                           : LDPMP_ERROR(LDPMP_EIO, "cannot read folder %s: %s",
                                         dir, strerror(errno));
  }
  size_t blen = strlen(base);
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    const char *name = e->d_name;
    if (strncmp(name, base, blen) != 0 || strncmp(name + blen, ".tmp.", 5)) {
      continue;
    }
    const char *digits = name + blen + 5;
    char *end = NULL;
    long pid = strtol(digits, &end, 10);
    if (end == digits || *end != '\0' || pid <= 0 || pid == (long)getpid()) {
      continue;
    }
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) {
      continue; /* that process still runs (or is not ours to probe) */
    }
    char full[8192];
    snprintf(full, sizeof full, "%s/%s", dir, name);
    if (remove(full) == 0) {
      ldpmp_log_info("removed %s, left by an interrupted run (process %ld)",
                     full, pid);
      if (removed) {
        (*removed)++;
      }
    }
  }
  closedir(d);
  return LDPMP_SUCCESS;
}

int ldpmp_atomic_remove_stale_dir(const char *path) {
  char dir[4096];
  const char *slash = strrchr(path, '/');
  if (!slash) {
    strcpy(dir, ".");
  } else {
    size_t len = (size_t)(slash - path);
    if (len >= sizeof dir) {
      return LDPMP_ERROR(LDPMP_EINVAL, "path too long: %s", path);
    }
    memcpy(dir, path, len);
    dir[len] = '\0';
    if (len == 0) {
      strcpy(dir, "/");
    }
  }
  DIR *d = opendir(dir);
  if (!d) {
    return LDPMP_SUCCESS; /* not created yet: nothing stale */
  }
  struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    const char *tmp = strstr(e->d_name, ".tmp.");
    if (!tmp || tmp == e->d_name) {
      continue;
    }
    char base[4096];
    snprintf(base, sizeof base, "%s/%.*s", dir, (int)(tmp - e->d_name),
             e->d_name);
    /* the same test as for one file: digits after .tmp., a dead process */
    const char *digits = tmp + 5;
    char *end = NULL;
    long pid = strtol(digits, &end, 10);
    if (end == digits || *end != '\0' || strstr(digits, ".tmp.")) {
      continue;
    }
    (void)pid;
    ldpmp_atomic_remove_stale(base, NULL);
  }
  closedir(d);
  return LDPMP_SUCCESS;
}
