/* ldpmp CLI: plot scripts. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "config.h"
#include "ldpmp/core.h"
#include "cli/plot.h"

const char *ldpmp_cli_script_path(const char *script) {
  static char path[4096];
  const char *dirs[3];
  dirs[0] = getenv("LDPMP_SCRIPTDIR");
  dirs[1] = LDPMP_SRCDIR "/scripts";
  dirs[2] = LDPMP_PKGDATADIR;
  for (int i = 0; i < 3; i++) {
    if (!dirs[i] || !dirs[i][0]) {
      continue;
    }
    snprintf(path, sizeof path, "%s/%s", dirs[i], script);
    if (access(path, R_OK) == 0) {
      return path;
    }
  }
  return NULL;
}

int ldpmp_cli_plot(const char *script, const char *const args[]) {
  const char *python = getenv("PYTHON_VTK");
  if (!python || !python[0]) {
    python = LDPMP_PYTHON;
  }
  if (!python[0]) {
    ldpmp_log_warn("no Python with matplotlib was found at configure time; "
                   "skipping plot %s (apt-get install python3-matplotlib)",
                   script);
    return 1;
  }
  const char *path = ldpmp_cli_script_path(script);
  if (!path) {
    ldpmp_log_warn("plot script %s not found; skipping plot", script);
    return 1;
  }
  size_t n = 0;
  while (args && args[n]) {
    n++;
  }
  char **argv = calloc(n + 3, sizeof *argv);
  if (!argv) {
    return 1;
  }
  argv[0] = (char *)(uintptr_t)python;
  argv[1] = (char *)(uintptr_t)path;
  for (size_t i = 0; i < n; i++) {
    argv[i + 2] = (char *)(uintptr_t)args[i];
  }
  fflush(NULL);
  pid_t pid = fork();
  if (pid < 0) {
    free(argv);
    ldpmp_log_warn("cannot start %s; skipping plot", python);
    return 1;
  }
  if (pid == 0) {
    execv(python, argv);
    _exit(127);
  }
  free(argv);
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    ldpmp_log_warn("plot script %s failed; no plot written", script);
    return 1;
  }
  return 0;
}
