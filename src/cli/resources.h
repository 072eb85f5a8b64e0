/* ldpmp CLI: resources before work. The size of the mesostructure and the
 * memory of the command are estimated from the input before anything is
 * generated, printed with -v, and a command that would need more memory
 * than the limit (default: the machine's available memory; ldpmp
 * --max-memory SIZE) is refused with exit 2, naming what to change. */
#ifndef LDPMP_CLI_RESOURCES_H
#define LDPMP_CLI_RESOURCES_H

#include "ldpmp/geometry.h"
#include "ldpmp/input.h"

/** Parse "--max-memory" text: bytes with an optional K, M, G or T suffix
 *  (powers of 1024), or "none" for no limit. 0 on success, -1 if bad. */
int ldpmp_cli_set_max_memory(const char *text);

/** What the command builds on the mesostructure. */
typedef enum {
  LDPMP_CLI_MESH_ONLY = 0, /**< ldpmp mesh: the mesostructure */
  LDPMP_CLI_LATTICE = 1    /**< ldpmp run: lattice, solver, factor */
} ldpmp_cli_workload;

/**
 * Estimate, check against the memory limit, then generate. Refusals and a
 * volume fraction the placement cannot reach are LDPMP_EINPUT with
 * "FILE:LINE: particles.KEY: ..." (exit 2).
 */
int ldpmp_cli_generate(const ldpmp_input *in, const ldpmp_specimen *spec,
                       const ldpmp_particles_options *opt,
                       ldpmp_cli_workload workload, ldpmp_mesh **mesh,
                       ldpmp_geometry_stats *stats);

#endif
