/* ldpmp core: progress reporter (bar on a terminal, sparse lines otherwise). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ldpmp/core.h"

struct ldpmp_progress {
  char label[64];
  double total;
  double last_fraction; /* last reported fraction (plain mode) */
  double last_time;     /* wall time of last print (s) */
  double start_time;
  int tty;
  int active;
};

static double wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int ldpmp_progress_create(const char *label, double total,
                          ldpmp_progress **out) {
  ldpmp_progress *p = calloc(1, sizeof *p);
  if (!p) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "progress: out of memory");
  }
  snprintf(p->label, sizeof p->label, "%s", label ? label : "");
  p->total = total > 0 ? total : 1.0;
  p->tty = isatty(fileno(stderr));
  p->active = ldpmp_log_get_level() >= LDPMP_LOG_INFO;
  p->start_time = wall_seconds();
  p->last_time = p->start_time;
  p->last_fraction = 0.0;
  *out = p;
  return LDPMP_SUCCESS;
}

void ldpmp_progress_update(ldpmp_progress *p, double done, const char *note) {
  if (!p || !p->active) {
    return;
  }
  double fraction = done / p->total;
  if (fraction < 0) {
    fraction = 0;
  }
  if (fraction > 1) {
    fraction = 1;
  }
  double now = wall_seconds();
  if (p->tty) {
    if (now - p->last_time < 0.1 && fraction < 1.0) {
      return;
    }
    int width = 30;
    int filled = (int)(fraction * width + 0.5);
    char bar[64];
    for (int i = 0; i < width; i++) {
      bar[i] = i < filled ? '#' : '.';
    }
    bar[width] = '\0';
    fprintf(stderr, "\r%s [%s] %5.1f%% %s\033[K", p->label, bar,
            100.0 * fraction, note ? note : "");
    fflush(stderr);
  } else {
    if (fraction - p->last_fraction < 0.1 && now - p->last_time < 30.0) {
      return;
    }
    if (now - p->last_time < 2.0 && fraction < 1.0) {
      return;
    }
    fprintf(stderr, "ldpmp: %s %5.1f%% (%.1f s) %s\n", p->label,
            100.0 * fraction, now - p->start_time, note ? note : "");
    p->last_fraction = fraction;
  }
  p->last_time = now;
}

void ldpmp_progress_destroy(ldpmp_progress **pp) {
  if (!pp || !*pp) {
    return;
  }
  ldpmp_progress *p = *pp;
  if (p->active) {
    double elapsed = wall_seconds() - p->start_time;
    if (p->tty) {
      fprintf(stderr, "\r%s done in %.1f s\033[K\n", p->label, elapsed);
    } else {
      fprintf(stderr, "ldpmp: %s done in %.1f s\n", p->label, elapsed);
    }
  }
  free(p);
  *pp = NULL;
}
