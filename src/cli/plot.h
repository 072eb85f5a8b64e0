/* ldpmp CLI: run a plot script (matplotlib) with the configured Python. */
#ifndef LDPMP_CLI_PLOT_H
#define LDPMP_CLI_PLOT_H

/**
 * Run scripts/<script> with the Python interpreter found by configure (one
 * that imports vtk and matplotlib), passing args (NULL-terminated).
 * The script is looked up in $LDPMP_SCRIPTDIR, then the source tree's
 * scripts/ (uninstalled builds), then the installed pkgdatadir.
 * Returns 0 on success; nonzero after a warning when no suitable Python or
 * script exists or the script fails: a missing plot never fails a run.
 */
int ldpmp_cli_plot(const char *script, const char *const args[]);

/** Full path of a script (same lookup), or NULL. Static buffer. */
const char *ldpmp_cli_script_path(const char *script);

#endif
