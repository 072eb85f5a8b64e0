/* ldpmp CLI: reading of loading.indirect (input_indirect.c). */
#ifndef LDPMP_CLI_INPUT_INDIRECT_H
#define LDPMP_CLI_INPUT_INDIRECT_H

#include "cli/input_run.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Keys of loading.indirect.arc. */
extern const ldpmp_key ldpmp_schema_indirect_arc[];

/** Read loading.indirect into cfg->indirect_opt (cfg->loading read
 *  before); input errors through ldpmp_input_error. */
int ldpmp_cli_read_indirect(const ldpmp_input *in, ldpmp_run_config *cfg);

#ifdef __cplusplus
}
#endif
#endif
