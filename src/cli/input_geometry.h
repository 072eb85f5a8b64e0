/* Input schema and reader of the `specimen` and `particles` groups, shared
 * by `ldpmp mesh` and `ldpmp run`. SI units (m). */
#ifndef LDPMP_CLI_INPUT_GEOMETRY_H
#define LDPMP_CLI_INPUT_GEOMETRY_H

#include "ldpmp/geometry.h"
#include "ldpmp/input.h"

/** Children of the top-level `specimen` group. */
extern const ldpmp_key ldpmp_schema_specimen[];
/** Children of the top-level `particles` group. */
extern const ldpmp_key ldpmp_schema_particles[];

/**
 * Fill @p spec and @p opt from the `specimen` and `particles` groups of a
 * validated input and check them (ldpmp_geometry_validate). Errors are
 * reported as "FILE:LINE: KEY.PATH: ..." with LDPMP_EINPUT, before any work.
 */
int ldpmp_cli_read_geometry(const ldpmp_input *in, ldpmp_specimen *spec,
                            ldpmp_particles_options *opt);

#endif
