/* ldpmp core: version. */
#include "config.h"
#include "ldpmp/core.h"

const char *ldpmp_version(void) { return PACKAGE_VERSION; }
