/* ldpmp core: progress reporter (bar on a terminal, sparse lines otherwise),
 * with a heartbeat thread that speaks up when one unit of work (a step of a
 * run) keeps the caller busy for long. */
#define _POSIX_C_SOURCE 200809L
#include <pthread.h>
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
  /* heartbeat: the last note and the time of the last update */
  pthread_t thread;
  pthread_mutex_t lock;
  pthread_cond_t wake;
  int thread_started, stopping;
  double last_update;
  double done;
  char note[256];
};

#define HEARTBEAT_S 5.0 /* quiet time after which the heartbeat speaks */

static double wall_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void *heartbeat(void *arg) {
  ldpmp_progress *p = arg;
  pthread_mutex_lock(&p->lock);
  while (!p->stopping) {
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    ts.tv_sec += 1;
    pthread_cond_timedwait(&p->wake, &p->lock, &ts);
    if (p->stopping) {
      break;
    }
    double now = wall_seconds();
    if (now - p->last_update >= HEARTBEAT_S &&
        now - p->last_time >= HEARTBEAT_S) {
      double busy = now - p->last_update;
      if (p->tty) {
        fprintf(stderr, "\r%s: still working, %.0f s since %g of %g (%s)\033[K",
                p->label, busy, p->done, p->total, p->note);
      } else {
        fprintf(stderr, "ldpmp: %s: still working, %.0f s since %g of %g "
                        "(%s)\n",
                p->label, busy, p->done, p->total, p->note);
      }
      fflush(stderr);
      p->last_time = now;
    }
  }
  pthread_mutex_unlock(&p->lock);
  return NULL;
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
  p->last_update = p->start_time;
  snprintf(p->note, sizeof p->note, "starting");
  if (p->active) {
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->wake, NULL);
    p->thread_started = pthread_create(&p->thread, NULL, heartbeat, p) == 0;
  }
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
  pthread_mutex_lock(&p->lock);
  double now = wall_seconds();
  p->last_update = now;
  p->done = done;
  snprintf(p->note, sizeof p->note, "%s", note ? note : "");
  /* time left, extrapolated from the fraction done so far */
  char eta[48];
  double left = fraction > 0 ? (now - p->start_time) * (1 - fraction) /
                                   fraction
                             : -1.0;
  if (left < 0) {
    snprintf(eta, sizeof eta, "time left unknown");
  } else if (left < 90) {
    snprintf(eta, sizeof eta, "about %.0f s left", left);
  } else if (left < 5400) {
    snprintf(eta, sizeof eta, "about %.0f min left", left / 60);
  } else {
    snprintf(eta, sizeof eta, "about %.1f h left", left / 3600);
  }
  if (p->tty) {
    if (now - p->last_time < 0.1 && fraction < 1.0) {
      goto out;
    }
    int width = 30;
    int filled = (int)(fraction * width + 0.5);
    char bar[64];
    for (int i = 0; i < width; i++) {
      bar[i] = i < filled ? '#' : '.';
    }
    bar[width] = '\0';
    fprintf(stderr, "\r%s [%s] %5.1f%% %s, %s\033[K", p->label, bar,
            100.0 * fraction, note ? note : "", eta);
    fflush(stderr);
  } else {
    /* a line at least every few seconds of wall time (and at the end), so
       logs and pipes show a slow step's progress without flooding */
    if (now - p->last_time < 5.0 && fraction < 1.0 &&
        p->last_fraction > 0.0) {
      goto out;
    }
    fprintf(stderr, "ldpmp: %s %5.1f%% (%.1f s) %s, %s\n", p->label,
            100.0 * fraction, now - p->start_time, note ? note : "", eta);
    p->last_fraction = fraction > 0 ? fraction : 1e-300;
  }
  p->last_time = now;
out:
  pthread_mutex_unlock(&p->lock);
}

void ldpmp_progress_destroy(ldpmp_progress **pp) {
  if (!pp || !*pp) {
    return;
  }
  ldpmp_progress *p = *pp;
  if (p->active) {
    pthread_mutex_lock(&p->lock);
    p->stopping = 1;
    pthread_cond_signal(&p->wake);
    pthread_mutex_unlock(&p->lock);
    if (p->thread_started) {
      pthread_join(p->thread, NULL);
    }
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->wake);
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
