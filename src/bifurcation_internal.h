/* Internal: running AUTO-07p and reading what it writes (docs/bifurcation.md). */
#ifndef SHIMMY_BIFURCATION_INTERNAL_H
#define SHIMMY_BIFURCATION_INTERNAL_H

#include "shimmy.h"

/* One run of AUTO: the constants of fort.2 that differ between runs. */
typedef struct {
    int ndim, ips, irs, isw, nicp, icp[3];
    double ds, rl0, rl1;    /* step (its sign: the direction) and p1's bounds */
    double p2_lo, p2_hi;    /* the curves: p2's bounds (UZSTOP); NaN: none */
    double max_period;      /* cycles: UZSTOP on PAR(11); NaN: none */
    int along_p1;           /* a branch along p1: the options' points "at" (UZR) */
} auto_run;

/* A point of fort.7 with its solution from fort.8 (if stored) and fort.9's multipliers. */
typedef struct {
    int pt, type, label, stable;
    double par[2], norm, period;
    int has_solution;
    double mean[SHIMMY_FIELD_MAX], amplitude[SHIMMY_FIELD_MAX], u[SHIMMY_FIELD_MAX];
    double mult_re[SHIMMY_FIELD_MAX], mult_im[SHIMMY_FIELD_MAX];
} auto_point;

typedef struct {
    size_t n, cap;
    auto_point *p;
    int exit_status;        /* the program's (0: ended normally) */
    char log_tail[200];     /* the last line the program wrote to its log */
} auto_result;

/* ---- bifurcation.c ---- */

/* AUTO's constants of o within their ranges (those shimmy_bif_options_set takes). */
int bif_options_check(const shimmy_bif_options *o, shimmy_error *err);

/* ---- bifurcation_auto.c ---- */

/* A private directory for one analysis under $TMPDIR (or /tmp): path gets it. */
int auto_make_dir(char *path, size_t size, shimmy_error *err);

/* Remove a directory made by auto_make_dir and everything in it. */
void auto_remove_dir(const char *path);

/* Write dir/fort.2 for run r with opt's constants. */
int auto_write_constants(const char *dir, const auto_run *r, const shimmy_bif_options *opt,
                         shimmy_error *err);

/* Run the AUTO program in dir (stdout and stderr into dir/auto.log), stopping it after
 * timeout s; then read dir/fort.7, fort.8, fort.9 into *res (free with auto_result_free). */
int auto_execute(const char *program, const char *dir, int ndim, double timeout,
                 auto_result *res, shimmy_error *err);

void auto_result_free(auto_result *res);

/* Copy file from onto to (fort.8 of one run as fort.3 of the next). */
int auto_copy_file(const char *from, const char *to, shimmy_error *err);

/* ---- bifurcation_orbit.c ---- */

/* The mean and the exact extrema of each state of a collocation solution: ntpl rows of
 * (t, u_0..u_{n-1}) on ntst intervals of ncol + 1 points each (AUTO's fort.8 mesh). */
void orbit_measure(const double *rows, int ntpl, int n, int ntst, int ncol, double *mean,
                   double *amplitude);

#endif
