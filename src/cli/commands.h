/* ldpmp CLI: one function per subcommand, in src/cli/cmd_<name>.c.
 * Each returns the process exit code: 0 success, 1 run failed (numerics,
 * I/O), 2 bad usage or bad input. argv[0] is the subcommand name. */
#ifndef LDPMP_CLI_COMMANDS_H
#define LDPMP_CLI_COMMANDS_H

enum { LDPMP_EXIT_OK = 0, LDPMP_EXIT_FAILED = 1, LDPMP_EXIT_USAGE = 2 };

int ldpmp_cmd_mesh(int argc, char **argv);
int ldpmp_cmd_facet(int argc, char **argv);
int ldpmp_cmd_run(int argc, char **argv);
int ldpmp_cmd_verify(int argc, char **argv);

/** Map a library status to an exit code (EINPUT -> 2, others -> 1). */
int ldpmp_cli_exit_code(int status);
/** Print the last library error as "ldpmp: error: <message>". */
void ldpmp_cli_report_error(void);
/** Handle the options every subcommand shares (-q, -v). Returns 1 if
 *  argv[i] was one of them. */
int ldpmp_cli_common_option(const char *arg);

#endif
