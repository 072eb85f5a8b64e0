/**
 * @file driver.c
 * @brief The run driver: global steps through the time-stepping scheme's
 *        operation table, output cadence, checkpoints, observers.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "driver/driver_impl.h"
#include "io/atomic.h"

void ldpmp_driver_options_defaults(ldpmp_driver_options *o) {
  memset(o, 0, sizeof *o);
}

int ldpmp_driver_create(const ldpmp_driver_options *opt, ldpmp_driver **out) {
  *out = NULL;
  if (!opt || !opt->solver) {
    return LDPMP_ERROR(LDPMP_EINVAL, "driver: no solver given");
  }
  ldpmp_driver *d = calloc(1, sizeof *d);
  if (!d) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "driver: out of memory");
  }
  d->solver = opt->solver;
  d->output_every = opt->output_every;
  d->checkpoint_every = opt->checkpoint_every;
  d->checkpoint_step = -1;
  int rc = LDPMP_SUCCESS;
  if (opt->checkpoint_path) {
    d->checkpoint_path = strdup(opt->checkpoint_path);
    if (!d->checkpoint_path) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "driver: out of memory");
      goto fail;
    }
    /* temporaries of killed runs (checkpoint, frames) */
    ldpmp_atomic_remove_stale_dir(d->checkpoint_path);
  }
  if (opt->identity) {
    d->identity = strdup(opt->identity);
    if (!d->identity) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "driver: out of memory");
      goto fail;
    }
  }
  if (opt->scheme.ops) {
    d->scheme = opt->scheme;
  } else {
    rc = ldpmp_scheme_grid_create(ldpmp_solver_loading(d->solver),
                                  ldpmp_solver_get_options(d->solver)->max_cuts,
                                  &d->scheme);
    if (rc) {
      goto fail;
    }
  }
  const ldpmp_scheme_ops *ops = d->scheme.ops;
  if (!ops->finished || !ops->begin_step ||
      (!ops->advance && (!ops->propose || !ops->judge))) {
    rc = LDPMP_ERROR(LDPMP_EINVAL,
                     "driver: scheme %s lacks a required operation",
                     ops->name ? ops->name : "?");
    goto fail;
  }
  d->extra_count = ops->column_count ? ops->column_count(d->scheme.content) : 0;
  if (d->extra_count > 0) {
    d->extra_name = calloc(d->extra_count, sizeof *d->extra_name);
    d->extra_value = calloc(d->extra_count, sizeof *d->extra_value);
    if (!d->extra_name || !d->extra_value) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "driver: out of memory");
      goto fail;
    }
    for (size_t i = 0; i < d->extra_count; i++) {
      d->extra_name[i] = ops->column_name(d->scheme.content, i);
    }
  }
  *out = d;
  return LDPMP_SUCCESS;
fail:
  ldpmp_driver_destroy(&d);
  return rc;
}

void ldpmp_driver_destroy(ldpmp_driver **pd) {
  if (!pd || !*pd) {
    return;
  }
  ldpmp_driver *d = *pd;
  if (d->scheme.ops && d->scheme.ops->destroy) {
    d->scheme.ops->destroy(d->scheme.content);
  }
  free(d->checkpoint_path);
  free(d->identity);
  free(d->extra_name);
  free(d->extra_value);
  free(d);
  *pd = NULL;
}

void ldpmp_driver_set_callbacks(ldpmp_driver *d,
                                const ldpmp_driver_callbacks *cb) {
  if (cb) {
    d->cb = *cb;
  } else {
    memset(&d->cb, 0, sizeof d->cb);
  }
}

long ldpmp_driver_current_step(const ldpmp_driver *d) { return d->step; }
double ldpmp_driver_time(const ldpmp_driver *d) {
  return ldpmp_solver_time(d->solver);
}
long ldpmp_driver_step_count(const ldpmp_driver *d) {
  return d->scheme.ops->step_count
             ? d->scheme.ops->step_count(d->scheme.content)
             : -1;
}
double ldpmp_driver_fraction(const ldpmp_driver *d) {
  const ldpmp_scheme_ops *ops = d->scheme.ops;
  if (ops->fraction) {
    return ops->fraction(d->scheme.content, d->step,
                         ldpmp_solver_time(d->solver));
  }
  long n = ldpmp_driver_step_count(d);
  return n > 0 ? (double)d->step / (double)n : -1.0;
}
int ldpmp_driver_finished(const ldpmp_driver *d) {
  return d->scheme.ops->finished(d->scheme.content, d->step,
                                 ldpmp_solver_time(d->solver));
}
ldpmp_solver *ldpmp_driver_solver(const ldpmp_driver *d) { return d->solver; }
size_t ldpmp_driver_extra_columns(const ldpmp_driver *d,
                                  const char *const **names) {
  if (names) {
    *names = d->extra_name;
  }
  return d->extra_count;
}

/* substeps of one global step: propose, solve, judge, accept */
static int substeps(ldpmp_driver *d, long step, double T0, double T1,
                    ldpmp_scheme_step_info *inf) {
  const ldpmp_scheme_ops *ops = d->scheme.ops;
  void *sc = d->scheme.content;
  ldpmp_solver_stats acc;
  memset(&acc, 0, sizeof acc);
  double t = T0;
  while (t < T1) {
    double t1;
    int rc = ops->propose(sc, t, T1, &t1);
    if (rc) {
      return rc;
    }
    d->iter.t0 = t;
    d->iter.t1 = t1;
    d->iter.cuts = inf->cuts;
    int status = ldpmp_solver_solve(d->solver, t, t1, &acc);
    ldpmp_scheme_trial tr = {.step = step,
                             .t_begin = T0,
                             .t_end = T1,
                             .t0 = t,
                             .t1 = t1,
                             .status = status,
                             .stats = &acc,
                             .rejected = inf->cuts};
    ldpmp_scheme_verdict verdict = LDPMP_SCHEME_REJECT;
    if ((rc = ops->judge(sc, d->solver, &tr, &verdict)) != 0) {
      return rc;
    }
    if (verdict == LDPMP_SCHEME_ACCEPT) {
      if (status != LDPMP_SUCCESS) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "scheme %s accepted a failed solve at t = %g s",
                           ops->name, t1);
      }
      ldpmp_solver_accept(d->solver, t1);
      t = t1;
    } else {
      inf->cuts++;
    }
  }
  inf->iterations = acc.iterations;
  inf->factorizations = acc.factorizations;
  inf->residual = acc.residual;
  inf->lattice = acc.lattice;
  return LDPMP_SUCCESS;
}

int ldpmp_driver_step(ldpmp_driver *d, ldpmp_scheme_step_info *info) {
  const ldpmp_scheme_ops *ops = d->scheme.ops;
  void *sc = d->scheme.content;
  if (ldpmp_driver_finished(d)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "driver: loading history finished");
  }
  ldpmp_scheme_step_info inf;
  memset(&inf, 0, sizeof inf);
  long step = d->step + 1;
  double T0 = ldpmp_solver_time(d->solver), T1;
  int rc = ops->begin_step(sc, step, T0, &T1);
  if (rc) {
    return rc;
  }
  memset(&d->iter, 0, sizeof d->iter);
  d->iter.step = step;
  d->iter.t_begin = d->iter.t0 = T0;
  d->iter.t_end = d->iter.t1 = T1;
  rc = ops->advance ? ops->advance(sc, d->solver, T0, T1, &inf)
                    : substeps(d, step, T0, T1, &inf);
  if (rc) {
    return rc;
  }
  d->step = step;
  inf.step = step;
  inf.time = T1;
  inf.external_work = ldpmp_solver_external_work(d->solver);
  ldpmp_lattice_energies(ldpmp_solver_lattice(d->solver), &inf.internal_work,
                         &inf.dissipated);
  if (ops->column_values && d->extra_count > 0) {
    ops->column_values(sc, d->extra_value);
  }
  if (info) {
    *info = inf;
  }
  return LDPMP_SUCCESS;
}

static int is_output_step(const ldpmp_driver *d, long step) {
  if (step == 0 || ldpmp_driver_finished(d)) {
    return 1;
  }
  return d->output_every > 0 && step % d->output_every == 0;
}

int ldpmp_driver_is_output_step(const ldpmp_driver *d, long step) {
  long last = ldpmp_driver_step_count(d);
  if (step == 0 || (last >= 0 && step == last)) {
    return 1;
  }
  return d->output_every > 0 && step % d->output_every == 0;
}

/* the solver's Newton monitor while run() observes: progress within a step */
static void on_newton(void *user, int iteration, double residual) {
  ldpmp_driver *d = user;
  d->iter.iteration = iteration;
  d->iter.residual = residual;
  d->iter.step_iterations++;
  d->cb.iteration(d->cb.user, d, &d->iter);
}

/* the frame observer, after the committed state of every rank's facets
   was gathered on rank 0 (a distributed run; collective) */
static int frame(ldpmp_driver *d, long step, double time) {
  int rc = ldpmp_lattice_gather_state(ldpmp_solver_lattice(d->solver));
  return rc ? rc : d->cb.frame(d->cb.user, d, step, time);
}

/* the loop shared by run and run_to_time */
static int run_loop(ldpmp_driver *d, long stop_after, double t_stop) {
  int rc = LDPMP_SUCCESS;
  if (!d->started) {
    d->started = 1;
    if (!d->restarted && d->step == 0 && d->cb.frame &&
        (rc = frame(d, 0, ldpmp_driver_time(d))) != 0) {
      return rc;
    }
  }
  while (!ldpmp_driver_finished(d) && ldpmp_driver_time(d) < t_stop) {
    ldpmp_scheme_step_info info;
    if ((rc = ldpmp_driver_step(d, &info)) != 0) {
      goto fail;
    }
    ldpmp_driver_row row = {.info = &info,
                            .extra_count = d->extra_count,
                            .extra_name = d->extra_name,
                            .extra_value = d->extra_value};
    if (d->cb.row && (rc = d->cb.row(d->cb.user, d, &row)) != 0) {
      return rc; /* output failed: write nothing more */
    }
    int interrupted = d->cb.stop && d->cb.stop(d->cb.user);
    int stop = interrupted || (stop_after >= 0 && info.step >= stop_after);
    if ((is_output_step(d, info.step) || stop) && d->cb.frame &&
        (rc = frame(d, info.step, info.time)) != 0) {
      return rc;
    }
    if (d->checkpoint_path &&
        ((d->checkpoint_every > 0 && info.step % d->checkpoint_every == 0) ||
         stop)) {
      if ((rc = ldpmp_driver_checkpoint_write(d, d->checkpoint_path)) != 0) {
        return rc;
      }
      d->checkpoint_step = info.step;
    }
    if (d->cb.progress) {
      d->cb.progress(d->cb.user, d, &info);
    }
    if (stop) {
      if (interrupted) {
        return LDPMP_ERROR(LDPMP_EINTERRUPTED,
                           "interrupted at step %ld (t = %g s); results and "
                           "checkpoint written",
                           info.step, info.time);
      }
      return LDPMP_SUCCESS;
    }
  }
  return LDPMP_SUCCESS;
fail:;
  /* a step failed: keep the last converged state on disk, and the error
   * that stopped us (or the one that kept it from disk) */
  char msg[2048];
  snprintf(msg, sizeof msg, "%s", ldpmp_error_message());
  int st = ldpmp_error_status();
  if (d->cb.frame &&
      frame(d, d->step, ldpmp_driver_time(d)) != 0) {
    char why[1024];
    snprintf(why, sizeof why, "%s", ldpmp_error_message());
    ldpmp_error_raise(st ? st : rc, __FILE__, __LINE__,
                      "%s; the last converged state could not be written: %s",
                      msg, why);
    return rc;
  }
  if (d->checkpoint_path) {
    if (ldpmp_driver_checkpoint_write(d, d->checkpoint_path) != 0) {
      char why[1024];
      snprintf(why, sizeof why, "%s", ldpmp_error_message());
      ldpmp_error_raise(st ? st : rc, __FILE__, __LINE__, "%s; %s", msg, why);
      return rc;
    }
    d->checkpoint_step = d->step;
  }
  ldpmp_error_raise(st ? st : rc, __FILE__, __LINE__, "%s", msg);
  return rc;
}

long ldpmp_driver_checkpoint_step(const ldpmp_driver *d) {
  return d->checkpoint_step;
}

static int run(ldpmp_driver *d, long stop_after, double t_stop) {
  if (d->cb.iteration) {
    ldpmp_solver_set_monitor(d->solver, on_newton, d);
  }
  int rc = run_loop(d, stop_after, t_stop);
  if (d->cb.iteration) {
    ldpmp_solver_set_monitor(d->solver, NULL, NULL);
  }
  return rc;
}

int ldpmp_driver_run(ldpmp_driver *d, long stop_after) {
  return run(d, stop_after, HUGE_VAL);
}

int ldpmp_driver_run_to_time(ldpmp_driver *d, double time) {
  return run(d, -1, time);
}
