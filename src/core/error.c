/* ldpmp core: status codes and per-thread error record. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "ldpmp/core.h"

#if defined(__STDC_NO_THREADS__) && !defined(__GNUC__)
#define LDPMP_THREAD_LOCAL
#elif defined(__GNUC__)
#define LDPMP_THREAD_LOCAL __thread
#else
#define LDPMP_THREAD_LOCAL _Thread_local
#endif

static LDPMP_THREAD_LOCAL char error_message[2048];
static LDPMP_THREAD_LOCAL char error_location[256];
static LDPMP_THREAD_LOCAL int error_status;

const char *ldpmp_strerror(int status) {
  switch (status) {
  case LDPMP_SUCCESS:
    return "success";
  case LDPMP_EINVAL:
    return "invalid argument";
  case LDPMP_ENOMEM:
    return "out of memory";
  case LDPMP_EIO:
    return "input/output error";
  case LDPMP_EINPUT:
    return "bad input";
  case LDPMP_ENUMERIC:
    return "numerical failure";
  case LDPMP_ESINGULAR:
    return "singular system";
  case LDPMP_ECONVERGE:
    return "no convergence";
  case LDPMP_EUNSUPPORTED:
    return "not supported";
  case LDPMP_EINTERRUPTED:
    return "interrupted";
  case LDPMP_EFAILED:
    return "failed";
  default:
    return "unknown status";
  }
}

int ldpmp_error_raise(int status, const char *file, int line, const char *fmt,
                      ...) {
  /* formatted apart first: an argument may be ldpmp_error_message()
     itself (a cause wrapped in its context) */
  char msg[sizeof error_message];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  memcpy(error_message, msg, sizeof error_message);
  snprintf(error_location, sizeof error_location, "%s:%d",
           file ? file : "?", line);
  error_status = status;
  return status;
}

const char *ldpmp_error_message(void) { return error_message; }
const char *ldpmp_error_location(void) { return error_location; }
int ldpmp_error_status(void) { return error_status; }

void ldpmp_error_clear(void) {
  error_message[0] = '\0';
  error_location[0] = '\0';
  error_status = LDPMP_SUCCESS;
}
