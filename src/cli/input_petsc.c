/* Input schema and reader of solver.backend and solver.petsc (the PETSc
 * linear-solver backend; SI units). */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "ldpmp/parallel.h"
#include "cli/input_enum.h"
#include "cli/input_petsc.h"

const ldpmp_key ldpmp_schema_solver_petsc[] = {
    {.name = "ksp", .type = LDPMP_KEY_ENUM,
     .choices = "auto|cg|gmres|minres|bcgs|preonly", .def = "auto",
     .doc = "Krylov method; auto: CG while the tangent is symmetric positive "
            "definite, GMRES once CG breaks down on an indefinite (softening) "
            "tangent, GMRES with pc = mumps"},
    {.name = "pc", .type = LDPMP_KEY_ENUM,
     .choices = "auto|gamg|gamg-spd|hypre|mumps|jacobi|none", .def = "auto",
     .doc = "preconditioner; auto: the measured choice per problem class "
            "(docs/formulation.md, \"Benchmark of the PETSc backend\"): "
            "GAMG with CG while the tangent is symmetric positive "
            "definite (elastic), MUMPS LU with GMRES once CG or the "
            "preconditioner fails on it (softening; needs ksp = auto); "
            "gamg = PETSc's smoothed-aggregation AMG with the six "
            "rigid-body modes of the particles as near-null space; "
            "gamg-spd (with ksp = auto, one process) = GAMG with CG while "
            "the tangent is SPD, then GMRES on the softening tangent "
            "preconditioned by the GAMG of the last tangent CG converged "
            "on (no factorisation), MUMPS LU once that fails in 200 "
            "iterations (not the default: it did not converge on the "
            "benchmark's softening tangents); hypre = "
            "BoomerAMG; mumps = MUMPS LU (direct); jacobi; none"},
    {.name = "rtol", .type = LDPMP_KEY_REAL, .def = "1e-8",
     .range = "(0, 0.1]",
     .doc = "relative residual reduction of each linear solve (Newton's "
            "residual check is on the true nonlinear residual: rtol bounds "
            "how far each Newton step is from the exact one)"},
    {.name = "atol", .type = LDPMP_KEY_REAL, .unit = "N", .def = "0",
     .range = "[0, inf)", .doc = "absolute residual of each linear solve"},
    {.name = "max_iterations", .type = LDPMP_KEY_INT, .def = "2000",
     .range = "[1, 100000]",
     .doc = "Krylov iterations per solve; a solve that does not converge "
            "fails the Newton step, which is cut (solver.max_cuts) and then "
            "stops the run"},
    {.name = "partition", .type = LDPMP_KEY_ENUM, .choices = "rcb|ptscotch",
     .def = "rcb",
     .doc = "on more than one MPI rank: how the nodes are split among the "
            "ranks: rcb = recursive coordinate bisection of the node "
            "positions (the same split every run); ptscotch = PT-Scotch "
            "graph partitioning of the node graph through PETSc's "
            "MatPartitioning (a smaller edge cut, but a different split from "
            "run to run, so results differ in the last digits between runs)"},
    {.name = "options", .type = LDPMP_KEY_STRING, .def = "",
     .doc = "PETSc options passed through (e.g. \"-ksp_type gmres "
            "-pc_gamg_threshold 0.02\"), applied after the keys above and "
            "overridden by the environment variable PETSC_OPTIONS"},
    {.name = NULL}};

/* a PETSc options string: options start with '-' and are followed by at
   most one value each */
static int options_ok(const char *s) {
  int expect_option = 1, after_option = 0;
  while (*s) {
    while (isspace((unsigned char)*s)) {
      s++;
    }
    if (!*s) {
      break;
    }
    int is_option = *s == '-' && !isdigit((unsigned char)s[1]) && s[1] != '.';
    if (!is_option && (expect_option || !after_option)) {
      return 0;
    }
    after_option = is_option;
    expect_option = 0;
    while (*s && !isspace((unsigned char)*s)) {
      s++;
    }
  }
  return 1;
}

int ldpmp_cli_read_solver_backend(const ldpmp_input *in,
                                  ldpmp_solver_options *so) {
  static const ldpmp_cli_enum backend[] = {
      {"suitesparse", LDPMP_LINSOLVE_BACKEND_SUITESPARSE},
      {"petsc", LDPMP_LINSOLVE_BACKEND_PETSC},
      {NULL, LDPMP_LINSOLVE_BACKEND_SUITESPARSE}};
  so->backend = (ldpmp_linsolve_backend)ldpmp_cli_enum_value(
      in, "solver.backend", backend);
  ldpmp_linsolve_petsc_options_defaults(&so->petsc);
  int ranks = ldpmp_comm_size(ldpmp_comm_world());
  if (ranks > 1) {
    /* what is not distributed yet is refused, never run wrong */
    if (so->backend != LDPMP_LINSOLVE_BACKEND_PETSC) {
      return ldpmp_input_error(in, "solver.backend", "expected \"petsc\" "
                               "on %d MPI ranks (SuiteSparse runs on one "
                               "process)", ranks);
    }
    const char *ti = ldpmp_input_string(in, "solver.time_integration");
    if (strcmp(ti, "grid") != 0 && strcmp(ti, "structure") != 0) {
      return ldpmp_input_error(in, "solver.time_integration",
                               "expected \"grid\" or \"structure\" on %d "
                               "MPI ranks (the "
                               "\"%s\" scheme is not distributed yet: run "
                               "it on one process)", ranks, ti);
    }
    if (ldpmp_input_has(in, "loading.indirect")) {
      return ldpmp_input_error(in, "loading.indirect",
                               "expected no indirect control on %d MPI ranks "
                               "(not distributed yet: run it on one process)",
                               ranks);
    }
  }
  if (so->backend != LDPMP_LINSOLVE_BACKEND_PETSC) {
    if (ldpmp_input_has(in, "solver.petsc")) {
      return ldpmp_input_error(in, "solver.petsc",
                               "expected only with solver.backend = "
                               "\"petsc\"");
    }
    return LDPMP_SUCCESS;
  }
  if (!ldpmp_linsolve_petsc_ops()) {
    return ldpmp_input_error(in, "solver.backend",
                             "expected \"suitesparse\": this ldpmp was built "
                             "without PETSc (configure found no PETSc; "
                             "install petsc-dev and rebuild)");
  }
  if (ldpmp_input_has(in, "solver.linear") &&
      strcmp(ldpmp_input_string(in, "solver.linear"), "auto") != 0) {
    return ldpmp_input_error(in, "solver.linear",
                             "expected no SuiteSparse library with "
                             "solver.backend = \"petsc\" (choose "
                             "solver.petsc.pc)");
  }
  ldpmp_linsolve_petsc_options *o = &so->petsc;
  snprintf(o->ksp, sizeof o->ksp, "%s",
           ldpmp_input_string(in, "solver.petsc.ksp"));
  snprintf(o->pc, sizeof o->pc, "%s",
           ldpmp_input_string(in, "solver.petsc.pc"));
  o->rtol = ldpmp_input_real(in, "solver.petsc.rtol");
  o->atol = ldpmp_input_real(in, "solver.petsc.atol");
  o->max_iterations = (int)ldpmp_input_int(in, "solver.petsc.max_iterations");
  snprintf(o->partition, sizeof o->partition, "%s",
           ldpmp_input_string(in, "solver.petsc.partition"));
  const char *opts = ldpmp_input_string(in, "solver.petsc.options");
  if (strlen(opts) >= sizeof o->options || !options_ok(opts)) {
    return ldpmp_input_error(in, "solver.petsc.options",
                             "expected PETSc options \"-name [value] ...\" "
                             "(< %zu characters)", sizeof o->options);
  }
  snprintf(o->options, sizeof o->options, "%s", opts);
  return LDPMP_SUCCESS;
}
