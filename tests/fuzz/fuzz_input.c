/* ldpmp fuzz harness for the input reader (libFuzzer entry point).
 * Build with clang -fsanitize=fuzzer,address (see .ci/run); the same entry
 * point is replayed over the corpus by tests/fuzz/replay.c in make check. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ldpmp/input.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const ldpmp_key chain_keys[] = {
    {.name = "E", .type = LDPMP_KEY_REAL, .unit = "Pa", .required = 1,
     .range = "(0, inf)"},
    {.name = "theta", .type = LDPMP_KEY_REAL, .unit = "s", .def = "1",
     .range = "(0, inf)"},
    {0}};
static const ldpmp_key material_keys[] = {
    {.name = "E", .type = LDPMP_KEY_REAL, .unit = "Pa", .required = 1,
     .range = "(0, inf)"},
    {.name = "nu", .type = LDPMP_KEY_REAL, .def = "0.35", .range = "(-1, 0.5)"},
    {.name = "chain", .type = LDPMP_KEY_LIST, .children = chain_keys,
     .max_count = 16},
    {.name = "law", .type = LDPMP_KEY_ENUM, .choices = "linear|exponential",
     .def = "exponential"},
    {0}};
static const ldpmp_key fuzz_schema[] = {
    {.name = "material", .type = LDPMP_KEY_GROUP, .children = material_keys},
    {.name = "steps", .type = LDPMP_KEY_INT, .def = "10", .range = "[1, 1000]"},
    {.name = "name", .type = LDPMP_KEY_STRING, .def = "x"},
    {.name = "flag", .type = LDPMP_KEY_BOOL, .def = "false"},
    {.name = "table", .type = LDPMP_KEY_REAL_ARRAY, .range = "[0, 1]",
     .max_count = 64},
    {0}};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) {
    return 0;
  }
  memcpy(text, data, size);
  text[size] = '\0';
  ldpmp_input *in = NULL;
  if (ldpmp_input_parse_string(text, "fuzz.cfg", fuzz_schema, &in) ==
      LDPMP_SUCCESS) {
    /* exercise the getters on a valid input */
    (void)ldpmp_input_real(in, "material.E");
    (void)ldpmp_input_enum(in, "material.law");
    size_t n = ldpmp_input_count(in, "material.chain");
    for (size_t i = 0; i < n; i++) {
      char path[64];
      snprintf(path, sizeof path, "material.chain.[%zu].theta", i);
      (void)ldpmp_input_real(in, path);
    }
    (void)ldpmp_input_string(in, "name");
    ldpmp_input_destroy(&in);
  }
  free(text);
  return 0;
}
