/* ldpmp tests: a tiny TAP producer (header only).
 *   tap_plan(n); tap_ok(cond, "name %d", i);
 *   tap_close(got, want, rel, abs, "name"): |got-want| <= abs + rel*|want|
 *   return tap_done();
 */
#ifndef LDPMP_TAP_H
#define LDPMP_TAP_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int tap_count_ = 0;
static int tap_failed_ = 0;
static int tap_planned_ = -1;

static inline void tap_plan(int n) {
  tap_planned_ = n;
  printf("1..%d\n", n);
  fflush(stdout);
}

static inline void tap_vreport_(int ok, const char *fmt, va_list ap) {
  tap_count_++;
  if (!ok) {
    tap_failed_++;
  }
  printf("%s %d - ", ok ? "ok" : "not ok", tap_count_);
  vprintf(fmt, ap);
  printf("\n");
  fflush(stdout);
}

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static inline int tap_ok(int ok, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  tap_vreport_(ok, fmt, ap);
  va_end(ap);
  return ok;
}

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static inline int tap_close(double got, double want, double rel, double abs_tol,
                            const char *fmt, ...) {
  int ok = isfinite(got) && fabs(got - want) <= abs_tol + rel * fabs(want);
  va_list ap;
  va_start(ap, fmt);
  tap_vreport_(ok, fmt, ap);
  va_end(ap);
  if (!ok) {
    printf("#   got  %.17g\n#   want %.17g (rel %.3g, abs %.3g; rel err %.3g)\n",
           got, want, rel, abs_tol,
           want != 0 ? fabs(got - want) / fabs(want) : fabs(got - want));
  }
  return ok;
}

/** Diagnostic line (ignored by TAP consumers). */
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static inline void tap_diag(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  printf("# ");
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  fflush(stdout);
}

static inline int tap_done(void) {
  if (tap_planned_ < 0) {
    printf("1..%d\n", tap_count_);
  } else if (tap_planned_ != tap_count_) {
    printf("# planned %d tests but ran %d\n", tap_planned_, tap_count_);
    return 1;
  }
  return tap_failed_ ? 1 : 0;
}

#endif
