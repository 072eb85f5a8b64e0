/* ldpmp CLI: an input enum key mapped to a library value by the name
 * chosen, not by its position in the schema's choices (reordering or
 * extending the choices cannot change the mapping). */
#ifndef LDPMP_CLI_INPUT_ENUM_H
#define LDPMP_CLI_INPUT_ENUM_H

#include <string.h>

#include "ldpmp/input.h"

typedef struct {
  const char *name;
  int value;
} ldpmp_cli_enum;

/* value of the choice made at @p path in @p map (terminated by a NULL
 * name); the schema has already rejected unknown choices, so a name absent
 * from the map is a programming error: the map's terminator value. */
static inline int ldpmp_cli_enum_value(const ldpmp_input *in, const char *path,
                                       const ldpmp_cli_enum *map) {
  const char *v = ldpmp_input_string(in, path);
  for (; map->name; map++) {
    if (v && strcmp(v, map->name) == 0) {
      return map->value;
    }
  }
  return map->value;
}

#endif
