/* What the two FMU test programs (test_fmu.c, FMI 2.0; test_fmu3.c, FMI 3.0) share: the
 * environment, the work directory and the CLI run in it, simulate's timeseries.csv and
 * summary.json, comparisons of numbers, the FMI 2.0 initialization, the CVODE workspace of
 * the Model Exchange loops. No CHECK in here (check.h counts per file): these return what the
 * tests check. */
#ifndef SHIMMY_TEST_FMU_TESTING_H
#define SHIMMY_TEST_FMU_TESTING_H

#include <stdarg.h>
#include <stddef.h>

#include <cvode/cvode.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include "fmi_import.h"

#define G_STD 9.80665

/* ---- environment, work directory, commands ------------------------------------------------ */

/* getenv(name) if set and not empty, else fallback. */
const char *fmut_env_or(const char *name, const char *fallback);
/* SHIMMY_FMU_ECHO=1: print the FMUs' log messages. */
int fmut_echo_requested(void);
/* The monotonic clock in seconds. */
double fmut_wall(void);
/* A fresh $TMPDIR/<name>.XXXXXX (/tmp without TMPDIR) into buf; 0, or -1 with the reason on
 * stderr. */
int fmut_workdir_make(char *buf, size_t size, const char *name);
/* rm -rf the work directory unless SHIMMY_FMU_KEEP is set. */
void fmut_workdir_remove(const char *workdir);
/* Runs the formatted shell command with its output in workdir/command.log, shown if it fails;
 * its exit status. */
int fmut_vshell(const char *workdir, const char *fmt, va_list ap);

/* ---- simulate's files ------------------------------------------------------------------------ */

/* A CSV file with a header line of names, numbers below. */
typedef struct {
    size_t ncols, nrows;
    char **names;
    double *v; /* nrows x ncols */
} series;

int series_read(const char *path, series *s);
void series_free(series *s);
/* The column called name, or -1. */
int series_col(const series *s, const char *name);
double series_at(const series *s, size_t r, int c);
double series_max_abs(const series *s, int c);
/* The number after "key": in summary.json (NAN if absent or null). */
double summary_num(const char *json, const char *key);

/* ---- numbers, names -------------------------------------------------------------------------- */

/* |a - b| relative to scale (or to the larger magnitude when scale <= 0); 0 when equal. */
double rel(double a, double b, double scale);
int same_bits(double a, double b);
/* How many of a[i], b[i] differ in their bits. */
size_t count_differing(const double *a, const double *b, size_t n);
int in_list(const char *const *list, size_t n, const char *name);
/* text with its first `from` replaced by `to`, malloc'd (its length in *len); NULL if text has
 * no `from`. */
char *fmut_mutate(const char *text, const char *from, const char *to, size_t *len);

/* ---- FMI 2.0 ---------------------------------------------------------------------------------- */

/* fmi2SetupExperiment (no tolerance, start 0, the stop time as given), Enter and
 * ExitInitializationMode; for ME the event iteration and EnterContinuousTimeMode. */
fmi2Status fmut_fmi2_init(const fmu_api *f, fmi2Component c, int me, fmi2Boolean stop_defined,
                          double stop);

/* ---- the CVODE workspace of the ME loops ------------------------------------------------------ */

typedef struct {
    SUNContext sun;
    N_Vector y, yk; /* the states; the interpolated states at a grid point */
    SUNMatrix A;
    SUNLinearSolver LS;
    void *mem;
} fmut_cvode;

/* BDF with a dense linear solver for nx states; 0, or -1 (fmut_cvode_free cleans up). */
int fmut_cvode_new(fmut_cvode *cv, size_t nx);
/* CVodeInit at t0 from y, tolerances, user data, the linear solver (difference-quotient
 * Jacobian), at most 10^6 steps, the stop time, root finding on nz functions (if nz > 0). */
int fmut_cvode_init(fmut_cvode *cv, CVRhsFn rhs, CVRootFn roots, size_t nz, double t0,
                    double rtol, double atol, double stop, void *user);
void fmut_cvode_free(fmut_cvode *cv);

#endif
