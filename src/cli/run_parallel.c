/* ldpmp run on several MPI ranks: communicator start, the other ranks'
 * scratch output, options refused on several ranks, failures ending all
 * ranks (docs/parallel.md). */
#define _XOPEN_SOURCE 700
#include <ftw.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ldpmp/core.h"
#include "ldpmp/parallel.h"
#include "cli/commands.h"
#include "cli/run_parallel.h"

static char scratch[4096];
static char **new_argv;

static int remove_entry(const char *path, const struct stat *sb, int flag,
                        struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(path);
}

static void remove_scratch(void) {
  if (scratch[0]) {
    nftw(scratch, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    scratch[0] = '\0';
  }
  free(new_argv);
  new_argv = NULL;
}

int ldpmp_cli_parallel_begin(int *argc, char ***argv) {
  if (ldpmp_comm_start() != LDPMP_SUCCESS) {
    ldpmp_cli_report_error();
    return LDPMP_EXIT_USAGE;
  }
  const ldpmp_comm *w = ldpmp_comm_world();
  int size = ldpmp_comm_size(w), rank = ldpmp_comm_rank(w);
  if (size == 1) {
    return -1;
  }
  for (int i = 1; i < *argc; i++) {
    const char *a = (*argv)[i];
    if (strcmp(a, "--error-estimate") == 0) {
      if (rank == 0) {
        ldpmp_log_error("%s: not available on %d MPI ranks yet (run it on "
                        "one process)", a, size);
      }
      return LDPMP_EXIT_USAGE;
    }
    if (strcmp(a, "--") == 0) {
      break;
    }
  }
  if (rank == 0) {
    ldpmp_log_info("running on %d MPI ranks (mesostructure replicated; "
                   "facet states, facet pass, assembly and linear solve "
                   "distributed; output gathered by rank 0)", size);
    return -1;
  }
  char prefix[64];
  snprintf(prefix, sizeof prefix, "ldpmp[rank %d]", rank);
  ldpmp_log_set_prefix(prefix);
  ldpmp_log_set_level(LDPMP_LOG_QUIET);
  if (!freopen("/dev/null", "w", stdout)) {
    ldpmp_log_error("cannot silence standard output");
    return LDPMP_EXIT_FAILED;
  }
  const char *tmp = getenv("TMPDIR");
  snprintf(scratch, sizeof scratch, "%s/ldpmp-rank%d-XXXXXX",
           tmp && tmp[0] ? tmp : "/tmp", rank);
  if (!mkdtemp(scratch)) {
    scratch[0] = '\0';
    ldpmp_log_error("cannot create a scratch folder in %s",
                    tmp && tmp[0] ? tmp : "/tmp");
    return LDPMP_EXIT_FAILED;
  }
  atexit(remove_scratch);
  /* the same command with its output in the scratch folder (the last -o
     wins), quiet and without plots; before a "--" if there is one */
  new_argv = malloc(((size_t)*argc + 6) * sizeof(char *));
  if (!new_argv) {
    return LDPMP_EXIT_FAILED;
  }
  int n = 0, i = 0;
  for (; i < *argc && strcmp((*argv)[i], "--") != 0; i++) {
    new_argv[n++] = (*argv)[i];
  }
  static char opt_o[] = "-o", opt_q[] = "-q", opt_np[] = "--no-plot";
  new_argv[n++] = opt_o;
  new_argv[n++] = scratch;
  new_argv[n++] = opt_q;
  new_argv[n++] = opt_np;
  for (; i < *argc; i++) {
    new_argv[n++] = (*argv)[i];
  }
  new_argv[n] = NULL;
  *argc = n;
  *argv = new_argv;
  return -1;
}

int ldpmp_cli_parallel_writer(void) {
  return ldpmp_comm_rank(ldpmp_comm_world()) == 0;
}

int ldpmp_cli_parallel_restart_path(char *path, size_t n) {
  const ldpmp_comm *w = ldpmp_comm_world();
  if (ldpmp_comm_size(w) == 1 || n == 0) {
    return LDPMP_SUCCESS;
  }
  path[n - 1] = '\0';
  return ldpmp_comm_broadcast(w, path, n, 0);
}

int ldpmp_cli_parallel_end(int code) {
  const ldpmp_comm *w = ldpmp_comm_world();
  if (code == LDPMP_EXIT_OK && ldpmp_comm_size(w) > 1) {
    ldpmp_log_info("communication between the ranks: %.6g bytes through "
                   "ldpmp's own exchanges (forces, energies, statuses and "
                   "%.6g bytes of facet states gathered on rank 0 for frames "
                   "and checkpoints; PETSc's own messages not counted)",
                   ldpmp_comm_bytes(w), ldpmp_comm_gathered_bytes(w));
  }
  if (code != LDPMP_EXIT_OK && ldpmp_comm_size(w) > 1) {
    remove_scratch();
    ldpmp_comm_abort(w, code);
  }
  return code;
}
