/* What every benchmark needs: a monotonic clock and the median of repeated timings. */
#ifndef SHIMMY_BENCH_UTIL_H
#define SHIMMY_BENCH_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cjson/cJSON.h>

#include "shimmy.h"

/* Wall-clock seconds (monotonic). */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of t[0..n-1] (t is sorted in place). */
static inline double bench_median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, bench_cmp_double);
    return t[n / 2];
}

static inline double bench_json_num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* Run the SciPy peer of bench/peer/ (bench_dir: this directory) at cfg's tolerances, delta,
 * t_end and output step; its summary values into *ps and its wall time, rhs and Jacobian
 * counts into peer[3]. Non-zero (with a note on stdout) if it did not run. */
static inline int bench_run_peer(const char *bench_dir, const shimmy_config *cfg,
                                 shimmy_summary *ps, double peer[3])
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd,
             "/usr/bin/python3 '%s/peer/touchdown_peer.py' --rtol %.17g --atol %.17g "
             "--set delta=%.17g --set t_end=%.17g --set output_step=%.17g",
             bench_dir, cfg->run.rtol, cfg->run.atol, cfg->contact.spot.delta, cfg->run.t_end,
             cfg->run.output_step);
    FILE *p = popen(cmd, "r");
    char buf[8192] = "";
    size_t got = p ? fread(buf, 1, sizeof buf - 1, p) : 0;
    buf[got] = '\0';
    int rc = p ? pclose(p) : -1;
    cJSON *o = rc == 0 ? cJSON_Parse(buf) : NULL;
    if (!o) {
        printf("\npeer: did not run (%s)\n", cmd);
        return 1;
    }
    memset(ps, 0, sizeof *ps);
    ps->spinup_time = bench_json_num(o, "spinup_time");
    ps->max_abs_nx_g = bench_json_num(o, "max_abs_nx_g");
    ps->max_abs_nx_after_spinup_g = bench_json_num(o, "max_abs_nx_after_spinup_g");
    ps->max_abs_ny_g = bench_json_num(o, "max_abs_ny_g");
    ps->max_abs_ny_after_spinup_g = bench_json_num(o, "max_abs_ny_after_spinup_g");
    ps->max_abs_x = bench_json_num(o, "max_abs_x");
    ps->max_abs_y = bench_json_num(o, "max_abs_y");
    ps->max_abs_gamma = bench_json_num(o, "max_abs_gamma");
    peer[0] = bench_json_num(o, "wall_seconds");
    peer[1] = bench_json_num(o, "rhs_evaluations");
    peer[2] = bench_json_num(o, "jacobian_evaluations");
    cJSON_Delete(o);
    return 0;
}

/* Seconds for n touchdowns of base with f1 spread over 0.5..0.7, in parallel on every thread
 * (OpenMP), sharing the prepared law fr; *bad gets the failures. */
static inline double bench_throughput(const shimmy_config *base, const shimmy_friction *fr,
                                      int n, int *bad)
{
    double t0 = bench_now();
    int failed = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic) reduction(+ : failed)
#endif
    for (int i = 0; i < n; i++) {
        shimmy_config c = *base;
        c.contact.spot.f1 = 0.5 + 0.2 * i / n;
        shimmy_summary si;
        failed += shimmy_simulate_prepared(&c, fr, NULL, &si, NULL) != 0;
    }
    *bad = failed;
    return bench_now() - t0;
}

/* The directory of a source file's path (for bench_run_peer: __FILE__). */
static inline void bench_dir_of(const char *file, char *dir, size_t size)
{
    snprintf(dir, size, "%s", file);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        snprintf(dir, size, ".");
}

#endif
