#define _POSIX_C_SOURCE 200809L
/* ldpmp tests: the input schema layer (every error class, getters, defaults,
 * round trip, schema listing). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ldpmp/input.h"
#include "tap.h"

static const ldpmp_key unit_keys[] = {
    {.name = "E", .type = LDPMP_KEY_REAL, .unit = "Pa", .required = 1,
     .range = "(0, inf)", .doc = "unit modulus"},
    {.name = "theta", .type = LDPMP_KEY_REAL, .unit = "s", .def = "1.5",
     .range = "(0, inf)", .doc = "relaxation time"},
    {0}};
static const ldpmp_key leonov_keys[] = {
    {.name = "chain", .type = LDPMP_KEY_LIST, .children = unit_keys,
     .min_count = 1, .max_count = 16, .doc = "Maxwell units"},
    {.name = "sigma_D0", .type = LDPMP_KEY_REAL, .unit = "Pa", .def = "2e6",
     .range = "(0, inf)"},
    {0}};
static const ldpmp_key material_keys[] = {
    {.name = "E", .type = LDPMP_KEY_REAL, .unit = "Pa", .required = 1,
     .range = "(0, inf)", .doc = "Young's modulus"},
    {.name = "nu", .type = LDPMP_KEY_REAL, .unit = "1", .def = "0.35",
     .range = "(-1, 0.5)", .doc = "Poisson's ratio"},
    {.name = "leonov", .type = LDPMP_KEY_GROUP, .children = leonov_keys},
    {.name = "friction", .type = LDPMP_KEY_ENUM,
     .choices = "exponential|linear", .def = "exponential"},
    {0}};
static const ldpmp_key solver_keys[] = {
    {.name = "steps", .type = LDPMP_KEY_INT, .def = "100", .range = "[1, 1000000]"},
    {.name = "verbose", .type = LDPMP_KEY_BOOL, .def = "false"},
    {.name = "label", .type = LDPMP_KEY_STRING, .def = "run"},
    {.name = "sieve", .type = LDPMP_KEY_REAL_ARRAY, .range = "[0, 1]",
     .min_count = 2, .max_count = 8},
    {0}};
static const ldpmp_key schema[] = {
    {.name = "material", .type = LDPMP_KEY_GROUP, .children = material_keys,
     .doc = "facet material"},
    {.name = "solver", .type = LDPMP_KEY_GROUP, .children = solver_keys},
    {0}};

static const char *good =
    "# a valid input\n"
    "material = {\n"
    "  E = 3.2e9;\n"
    "  leonov = {\n"
    "    chain = (\n"
    "      { E = 1.1e9; theta = 12.5; },\n"
    "      { E = 2.1e9; }\n"
    "    );\n"
    "  };\n"
    "  friction = \"linear\";\n"
    "};\n"
    "solver = { steps = 7; verbose = true; label = \"a \\\"quoted\\\" name\";\n"
    "  sieve = [0.0, 0.25, 1.0]; };\n";

/* Parse text expecting failure; check status, line and key path. */
static void expect_error(const char *what, const char *text, int line,
                         const char *path, const char *fragment) {
  ldpmp_input *in = NULL;
  ldpmp_error_clear();
  int rc = ldpmp_input_parse_string(text, "case.cfg", schema, &in);
  char prefix[256];
  if (path) {
    snprintf(prefix, sizeof prefix, "case.cfg:%d: %s: ", line, path);
  } else {
    snprintf(prefix, sizeof prefix, "case.cfg:%d: ", line);
  }
  const char *msg = ldpmp_error_message();
  int ok = rc == LDPMP_EINPUT && in == NULL &&
           strncmp(msg, prefix, strlen(prefix)) == 0 &&
           (!fragment || strstr(msg, fragment));
  tap_ok(ok, "%s rejected as '%s...'", what, prefix);
  if (!ok) {
    tap_diag("rc=%d message: %s", rc, msg);
  }
}


/* Real keys get the value written, whatever the size of an integer
 * literal; integer keys get it exactly or an error naming them. libconfig
 * 1.5 alone truncates a literal without suffix to 32 bits. */
static void test_integer_literals(void) {
  static const struct {
    const char *literal;
    double want; /* the decimal value, rounded once to double */
  } reals[] = {
      {"5000000000", 5e9},
      {"3000000000", 3e9},
      {"2147483648", 2147483648.0},
      {"9007199254740993", 9007199254740992.0}, /* 2^53 + 1: a tie, to even */
      {"100000000000000000000000000000", 1e29},
      {"5000000000L", 5e9},
      {"0x140000000", 5368709120.0},
      {"99999999999999999999999L", 1e23},
  };
  for (size_t i = 0; i < sizeof reals / sizeof reals[0]; i++) {
    char text[256];
    snprintf(text, sizeof text,
             "# 5000000000 in a comment\nmaterial = {\n  E = %s;\n};\n"
             "solver = { label = \"5000000000\"; };\n",
             reals[i].literal);
    ldpmp_input *in = NULL;
    int rc = ldpmp_input_parse_string(text, "int.cfg", schema, &in);
    tap_ok(rc == LDPMP_SUCCESS && ldpmp_input_real(in, "material.E") ==
                                      reals[i].want,
           "real key E = %s reads %.17g (got %.17g; %s)", reals[i].literal,
           reals[i].want, rc == LDPMP_SUCCESS ? ldpmp_input_real(in, "material.E")
                                              : NAN,
           rc == LDPMP_SUCCESS ? "ok" : ldpmp_error_message());
    if (rc == LDPMP_SUCCESS) {
      tap_ok(strcmp(ldpmp_input_string(in, "solver.label"), "5000000000") == 0,
             "a number inside a string is left as written");
    }
    ldpmp_input_destroy(&in);
  }
  /* integer keys: exact value in messages, the right key named */
  expect_error("int key past 32 bits",
               "material = { E = 1.0; };\nsolver = {\n steps = 2000000000000; };\n",
               3, "solver.steps", "value 2000000000000 out of range [1, 1000000]");
  expect_error("int key at INT64_MAX (L suffix)",
               "material = { E = 1.0; };\nsolver = {\n steps = 9223372036854775807L;\n"
               " label = \"x\"; };\n",
               3, "solver.steps", "value 9223372036854775807 out of range");
  expect_error("int key past 64 bits", "material = { E = 1.0; };\nsolver = {\n"
               " steps = 99999999999999999999; };\n",
               3, "solver.steps", "too large");
  expect_error("int key past 64 bits with L suffix",
               "material = { E = 1.0; };\nsolver = {\n steps = 9223372036854775808L; };\n",
               3, "solver.steps", "too large");
  expect_error("negative int key past 32 bits",
               "material = { E = 1.0; };\nsolver = {\n steps = -3000000000; };\n",
               3, "solver.steps", "value -3000000000 out of range");
  expect_error("hex int key past 32 bits",
               "material = { E = 1.0; };\nsolver = {\n steps = 0x100000001; };\n",
               3, "solver.steps", "value 4294967297 out of range");
  ldpmp_input *in = NULL;
  int rc = ldpmp_input_parse_string(
      "material = { E = 1.0; };\nsolver = { steps = 1000000; };\n", "int.cfg",
      schema, &in);
  tap_ok(rc == LDPMP_SUCCESS && ldpmp_input_int(in, "solver.steps") == 1000000,
         "int key at the top of its range accepted");
  ldpmp_input_destroy(&in);
}

/* What is not a libconfig text file is refused with its real cause. */
static void test_not_an_input_file(void) {
  ldpmp_input *in = NULL;
  char dir[] = "/tmp/ldpmp-test-input-XXXXXX";
  if (!mkdtemp(dir)) {
    tap_ok(0, "mkdtemp");
    return;
  }
  ldpmp_error_clear();
  int rc = ldpmp_input_open(dir, schema, &in);
  char want[300];
  snprintf(want, sizeof want, "%s:1: is a directory", dir);
  tap_ok(rc == LDPMP_EINPUT && strstr(ldpmp_error_message(), want),
         "a directory is refused as a directory (%s)", ldpmp_error_message());

  char path[128];
  snprintf(path, sizeof path, "%s/nul.cfg", dir);
  FILE *f = fopen(path, "wb");
  fwrite("material = { E = 1.0; };\n#\0garbage\n", 1, 36, f);
  fclose(f);
  rc = ldpmp_input_open(path, schema, &in);
  snprintf(want, sizeof want, "%s:2: binary data", path);
  tap_ok(rc == LDPMP_EINPUT && strstr(ldpmp_error_message(), want),
         "a NUL byte is reported as binary data (%s)", ldpmp_error_message());
  remove(path);
  rmdir(dir);

  expect_error("@include", "material = { E = 1.0; };\n@include \"/etc/passwd\"\n", 2,
               NULL, "@include: not supported");
}

/* A 16 MB line and a 16 MB key name are read in time linear in their size;
 * libconfig's FILE reader takes over 100 s on them. The alarm bounds the
 * time (it is a hang detector, not a timing). */
static void test_long_lines(void) {
  const size_t n = (size_t)16 << 20;
  char path[] = "/tmp/ldpmp-test-long-XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) {
    tap_ok(0, "mkstemp");
    return;
  }
  FILE *f = fdopen(fd, "w");
  fputs("material = { E = 1.0; };\nsolver = { label = \"", f);
  for (size_t i = 0; i < n; i++) {
    fputc('a' + (int)(i % 26), f);
  }
  fputs("\"; };\n", f);
  fputs("x", f);
  for (size_t i = 0; i < n; i++) {
    fputc('b', f);
  }
  fputs(" = 1;\n", f);
  fclose(f);
  alarm(60);
  ldpmp_input *in = NULL;
  int rc = ldpmp_input_open(path, schema, &in);
  alarm(0);
  tap_ok(rc == LDPMP_EINPUT && strstr(ldpmp_error_message(), ":3: xbbbb") &&
             strstr(ldpmp_error_message(), "unknown key"),
         "16 MB string and 16 MB key name read; the key reported at line 3");
  remove(path);
}

int main(void) {
  
  ldpmp_input *in = NULL;
  int rc = ldpmp_input_parse_string(good, "good.cfg", schema, &in);
  tap_ok(rc == LDPMP_SUCCESS, "valid input accepted (%s)", ldpmp_error_message());
  if (rc != LDPMP_SUCCESS) {
    return tap_done();
  }
  tap_close(ldpmp_input_real(in, "material.E"), 3.2e9, 0, 0, "real value");
  tap_close(ldpmp_input_real(in, "material.nu"), 0.35, 0, 0, "real default");
  tap_ok(ldpmp_input_count(in, "material.leonov.chain") == 2, "list count");
  tap_close(ldpmp_input_real(in, "material.leonov.chain.[0].theta"), 12.5, 0, 0,
            "list element value");
  tap_close(ldpmp_input_real(in, "material.leonov.chain.[1].theta"), 1.5, 0, 0,
            "list element default");
  tap_ok(ldpmp_input_enum(in, "material.friction") == 1, "enum index");
  tap_ok(ldpmp_input_int(in, "solver.steps") == 7, "int value");
  tap_ok(ldpmp_input_bool(in, "solver.verbose") == 1, "bool value");
  tap_ok(strcmp(ldpmp_input_string(in, "solver.label"), "a \"quoted\" name") == 0,
         "string value with escapes");
  tap_ok(ldpmp_input_count(in, "solver.sieve") == 3, "array count");
  tap_ok(ldpmp_input_line(in, "material.leonov.chain.[1]") == 7,
         "line of a list element");
  tap_ok(!ldpmp_input_has(in, "material.nu") && ldpmp_input_has(in, "material.E"),
         "has() tells present from defaulted");
  rc = ldpmp_input_error(in, "material.leonov.chain.[1].E", "must exceed %g", 1.0);
  tap_ok(rc == LDPMP_EINPUT &&
             strcmp(ldpmp_error_message(),
                    "good.cfg:7: material.leonov.chain.[1].E: must exceed 1") == 0,
         "cross-field error names file:line and key path (%s)", ldpmp_error_message());

  /* round trip: write, re-read, compare every declared value */
  char path[] = "/tmp/ldpmp_test_input_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  rc = ldpmp_input_write(in, path);
  ldpmp_input *again = NULL;
  int rc2 = rc ? rc : ldpmp_input_open(path, schema, &again);
  tap_ok(rc2 == LDPMP_SUCCESS, "written input re-reads (%s)", ldpmp_error_message());
  if (again) {
    int same = ldpmp_input_real(again, "material.E") == 3.2e9 &&
               ldpmp_input_real(again, "material.nu") == 0.35 &&
               ldpmp_input_count(again, "material.leonov.chain") == 2 &&
               ldpmp_input_real(again, "material.leonov.chain.[0].theta") == 12.5 &&
               ldpmp_input_real(again, "material.leonov.chain.[1].theta") == 1.5 &&
               ldpmp_input_enum(again, "material.friction") == 1 &&
               ldpmp_input_int(again, "solver.steps") == 7 &&
               ldpmp_input_bool(again, "solver.verbose") == 1 &&
               strcmp(ldpmp_input_string(again, "solver.label"), "a \"quoted\" name") == 0 &&
               ldpmp_input_count(again, "solver.sieve") == 3 &&
               ldpmp_input_real(again, "material.leonov.sigma_D0") == 2e6;
    tap_ok(same, "round trip preserves every value and fills defaults");
    ldpmp_input_destroy(&again);
  } else {
    tap_ok(0, "round trip preserves every value and fills defaults");
  }
  remove(path);
  ldpmp_input_destroy(&in);
  tap_ok(in == NULL, "destroy sets the handle to NULL");

  /* every error class: file:line and key path */
  expect_error("syntax error", "material = {\n  E = 3e9;\n  nu = ;\n};\n", 3, NULL,
               "syntax error");
  expect_error("unknown key with suggestion",
               "material = {\n  E = 3e9;\n  nuu = 0.3;\n};\n", 3, "material.nuu",
               "did you mean 'material.nu'?");
  expect_error("unknown top-level group", "materail = { E = 1.0; };\n", 1,
               "materail", "did you mean 'material'?");
  expect_error("unknown key without close match",
               "material = { E = 1.0; zzzzzzzz = 2; };\n", 1, "material.zzzzzzzz",
               "unknown key");
  expect_error("wrong type (string for real)", "material = {\n E = \"3 GPa\";\n};\n",
               2, "material.E", "expected a number, got a string");
  expect_error("wrong type (real for int)",
               "material = { E = 1.0; };\nsolver = {\n  steps = 2.5;\n};\n", 3,
               "solver.steps", "expected an integer");
  expect_error("out of range (open bound)",
               "material = {\n E = 3e9;\n nu = 0.5;\n};\n", 3, "material.nu",
               "out of range (-1, 0.5)");
  expect_error("out of range (closed bound)",
               "material = { E = 1.0; };\nsolver = { steps = 0; };\n", 2,
               "solver.steps", "out of range [1, 1000000]");
  expect_error("out of range inside a list element",
               "material = { E = 1.0;\n leonov = { chain = (\n { E = 1.0; },\n "
               "{ E = 2.0; theta = -3.0; }\n ); };\n};\n",
               4, "material.leonov.chain.[1].theta", "out of range");
  expect_error("missing required key", "material = {\n  nu = 0.3;\n};\n", 1,
               "material.E", "missing required key");
  expect_error("missing required key in a list element",
               "material = { E = 1.0;\n leonov = { chain = (\n { theta = 1.0; }\n ); };\n};\n",
               3, "material.leonov.chain.[0].E", "missing required key");
  expect_error("missing required key of an absent group", "solver = { steps = 3; };\n",
               1, "material.E", "missing required key");
  expect_error("enum value not among the choices",
               "material = { E = 1.0;\n friction = \"cubic\"; };\n", 2,
               "material.friction", "'cubic' is not one of exponential|linear");
  expect_error("list too short", "material = { E = 1.0;\n leonov = { chain = ( ); };\n};\n",
               2, "material.leonov.chain", "expected 1 to 16 elements");
  expect_error("list element not a group",
               "material = { E = 1.0; leonov = { chain = ( 1.0 ); }; };\n", 1,
               "material.leonov.chain.[0]", "expected a group");
  expect_error("array element out of range",
               "material = { E = 1.0; };\nsolver = { sieve = [0.0,\n 1.5]; };\n", 3,
               "solver.sieve.[1]", "out of range [0, 1]");
  expect_error("group given as a value", "material = 3.0;\n", 1, "material",
               "expected a group");

  test_integer_literals();
  test_not_an_input_file();
  test_long_lines();

  /* a file that does not exist */
  rc = ldpmp_input_open("/nonexistent/ldpmp.cfg", schema, &in);
  tap_ok(rc == LDPMP_EIO && strstr(ldpmp_error_message(), "/nonexistent/ldpmp.cfg"),
         "missing file reported with its name");

  /* schema listing documents every key */
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  ldpmp_input_print_schema(f, schema, "", 1);
  fclose(f);
  tap_ok(strstr(buf, "`material.leonov.chain.[i].theta` | real | s | 1.5 | (0, inf)") != NULL,
         "markdown schema lists a list element key with unit, default, range");
  free(buf);
  return tap_done();
}
