/* ldpmp run on several MPI ranks (mpiexec -n P ldpmp run FILE): the
 * communicator started before the command, what the other ranks write,
 * and how a failure ends all ranks. docs/parallel.md. */
#ifndef LDPMP_CLI_RUN_PARALLEL_H
#define LDPMP_CLI_RUN_PARALLEL_H

/** Before `ldpmp run`: start the communicator; on ranks other than 0
 *  point the output at a private scratch folder (rank 0 alone writes the
 *  run's files, from the state gathered there), silence stdout and the
 *  log below errors. May replace *argv. Returns -1 to go on, or an exit
 *  code (options not available on several ranks: 2). */
int ldpmp_cli_parallel_begin(int *argc, char ***argv);

/** 1 if this process writes the run's files (rank 0, or one process). */
int ldpmp_cli_parallel_writer(void);

/** --restart on several ranks: @p path (this rank's checkpoint path, n
 *  bytes) becomes rank 0's on every rank, so that all ranks continue from
 *  the checkpoint rank 0 wrote (one file system). No-op on one process. */
int ldpmp_cli_parallel_restart_path(char *path, size_t n);

/** After the command, with its exit code: a failure on several ranks ends
 *  every rank at once (no rank is left waiting); the scratch folder is
 *  removed. Returns the exit code. */
int ldpmp_cli_parallel_end(int code);

#endif
