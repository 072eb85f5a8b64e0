/* ldpmp CLI: schema and reader of the `environment` group of `ldpmp run`
 * (temperature history and its shift law, humidity shift history). */
#ifndef LDPMP_CLI_INPUT_ENVIRONMENT_H
#define LDPMP_CLI_INPUT_ENVIRONMENT_H

#include "ldpmp/input.h"
#include "ldpmp/shift.h"

extern const ldpmp_key ldpmp_schema_environment[];

/** Read `environment` (absent: the material's constant temperature, no
 *  shift) for the finalized material @p m; every error as FILE:LINE:
 *  environment.KEY: ... */
int ldpmp_cli_read_environment(const ldpmp_input *in,
                               const ldpmp_material *m, ldpmp_environment *e);

#endif
