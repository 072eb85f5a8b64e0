/* ldpmp tests: core (status, errors, vec3, rng, csv). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <sys/resource.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* the umbrella header must compile on its own, with every public header */
#include "ldpmp/ldpmp.h"
#include "tap.h"

/* A write failure in the middle of a row (here: the file size limit, which
 * fails a write the way a full disk does, after a short write) leaves the
 * CSV at its last complete row, and the message names that row. */
static void test_csv_write_failure(void) {
  char path[] = "/tmp/ldpmp_test_csv_full_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  const char *cols[] = {"step", "time", "force_N"};
  ldpmp_csv *csv = NULL;
  int rc = ldpmp_csv_open(path, cols, 3, &csv);
  struct rlimit old, lim;
  getrlimit(RLIMIT_FSIZE, &old);
  lim = old;
  lim.rlim_cur = 1000; /* bytes; rows are ~60 bytes */
  void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &lim);
  long step = 0;
  while (rc == LDPMP_SUCCESS && step < 1000) {
    step++;
    double row[3] = {(double)step, 0.1 * (double)step, -1234.56789012345 * step};
    rc = ldpmp_csv_row(csv, row);
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);
  char msg[512];
  snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
  size_t rows = csv ? ldpmp_csv_rows(csv) : 0;
  ldpmp_csv_close(&csv);
  FILE *f = fopen(path, "r");
  char line[256];
  long lines = 0, last_step = -1;
  int torn = 0;
  while (fgets(line, sizeof line, f)) {
    size_t n = strlen(line);
    torn |= n == 0 || line[n - 1] != '\n';
    if (lines++ > 0) {
      last_step = strtol(line, NULL, 10);
    }
  }
  fclose(f);
  remove(path);
  char want[64];
  snprintf(want, sizeof want, "last complete row, step = %ld", last_step);
  tap_ok(rc == LDPMP_EIO && !torn && last_step == step - 1 &&
             (size_t)(lines - 1) == rows,
         "csv: a failed write leaves only complete rows (%ld rows, last step "
         "%ld, failed at %ld)",
         lines - 1, last_step, step);
  tap_ok(strstr(msg, want) != NULL && strstr(msg, "File too large"),
         "csv: the message names the cause and the last complete row (%s)",
         msg);
}

static int raise_then_check(void) {
  LDPMP_CHECK(LDPMP_ERROR(LDPMP_ENUMERIC, "facet %d: NaN", 42));
  return LDPMP_SUCCESS;
}

int main(void) {
  tap_plan(21);
  /* errors */
  ldpmp_error_clear();
  tap_ok(ldpmp_error_status() == LDPMP_SUCCESS && !ldpmp_error_message()[0],
         "error record starts clear");
  int rc = raise_then_check();
  tap_ok(rc == LDPMP_ENUMERIC, "LDPMP_CHECK propagates the status");
  tap_ok(strcmp(ldpmp_error_message(), "facet 42: NaN") == 0,
         "message is formatted");
  tap_ok(strstr(ldpmp_error_location(), "test_core.c:") != NULL,
         "location names the raising file");
  tap_ok(strcmp(ldpmp_strerror(LDPMP_ESINGULAR), "singular system") == 0 &&
             strcmp(ldpmp_strerror(12345), "unknown status") == 0,
         "strerror names codes");

  /* vec3: non-trivial inputs */
  double a[3] = {2.385, -0.71, 1.93}, b[3] = {-0.44, 3.1, 0.27}, c[3];
  ldpmp_vec3_cross(a, b, c);
  tap_close(ldpmp_vec3_dot(a, c), 0.0, 0, 1e-14, "cross product is orthogonal to a");
  tap_close(ldpmp_vec3_dot(b, c), 0.0, 0, 1e-14, "cross product is orthogonal to b");
  /* |a x b|^2 = |a|^2|b|^2 - (a.b)^2 (Lagrange identity) */
  double ab = ldpmp_vec3_dot(a, b);
  tap_close(ldpmp_vec3_dot(c, c),
            ldpmp_vec3_dot(a, a) * ldpmp_vec3_dot(b, b) - ab * ab, 1e-14, 0,
            "Lagrange identity");
  double n[3] = {0.3, -0.8, 0.52}, m[3], l[3], nl[3];
  ldpmp_vec3_normalize(n);
  ldpmp_vec3_frame(n, m, l);
  tap_close(ldpmp_vec3_norm(m), 1.0, 1e-15, 0, "frame: |m| = 1");
  tap_close(ldpmp_vec3_norm(l), 1.0, 1e-15, 0, "frame: |l| = 1");
  tap_ok(fabs(ldpmp_vec3_dot(n, m)) < 1e-15 && fabs(ldpmp_vec3_dot(n, l)) < 1e-15 &&
             fabs(ldpmp_vec3_dot(m, l)) < 1e-15,
         "frame is orthogonal");
  ldpmp_vec3_cross(m, l, nl);
  tap_close(ldpmp_vec3_dot(nl, n), 1.0, 1e-15, 0, "frame is right-handed (m x l = n)");
  double mat[9] = {2, -1, 0, -1, 2, -1, 0, -1, 2};
  tap_close(ldpmp_mat3_det(mat), 4.0, 1e-15, 0, "det of the 1D Laplacian 3x3 is 4");

  /* rng: determinism and range */
  ldpmp_rng *r1 = NULL, *r2 = NULL, *r3 = NULL;
  ldpmp_rng_create(12345, &r1);
  ldpmp_rng_create(12345, &r2);
  ldpmp_rng_create(54321, &r3);
  int same = 1, differ = 0, inrange = 1;
  double mean = 0;
  for (int i = 0; i < 10000; i++) {
    double x1 = ldpmp_rng_uniform(r1), x2 = ldpmp_rng_uniform(r2);
    double x3 = ldpmp_rng_range(r3, -2.0, 3.0);
    same &= x1 == x2;
    differ |= x1 != x3;
    inrange &= x3 >= -2.0 && x3 < 3.0;
    mean += x1 / 10000;
  }
  tap_ok(same, "same seed gives the same sequence");
  tap_ok(differ, "different seeds differ");
  tap_ok(inrange, "range draws stay in [lo, hi)");
  /* mean of 1e4 uniforms: sd = sqrt(1/12/1e4) = 0.0029; 5 sd */
  tap_close(mean, 0.5, 0, 0.0145, "uniform mean within 5 standard errors");
  ldpmp_rng_destroy(&r1);
  ldpmp_rng_destroy(&r2);
  ldpmp_rng_destroy(&r3);
  tap_ok(r1 == NULL, "destroy sets the handle to NULL");

  /* csv */
  char path[] = "/tmp/ldpmp_test_core_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  const char *cols[] = {"t", "sig_N"};
  ldpmp_csv *csv = NULL;
  ldpmp_csv_open(path, cols, 2, &csv);
  double row[2] = {0.125, -3.5e7};
  ldpmp_csv_row(csv, row);
  ldpmp_csv_close(&csv);
  FILE *f = fopen(path, "r");
  char buf[256] = "";
  size_t got = fread(buf, 1, sizeof buf - 1, f);
  buf[got] = '\0';
  fclose(f);
  remove(path);
  tap_ok(strcmp(buf, "t,sig_N\n0.125,-35000000\n") == 0, "csv header and row");
  test_csv_write_failure();
  return tap_done();
}
