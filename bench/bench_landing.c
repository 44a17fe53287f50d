/* A landing touchdown (RG-1L, N(t) from the strut and tyre) against an RG-1 touchdown with a
 * given N, side by side in one run (the goal: at most twice the cost). Both output every
 * 0.5 ms; a finer grid costs its samples (about 0.55 us each).
 *
 * usage: bench_landing [REPEATS]   (default 9; the median wall time is reported) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_util.h"
#include "shimmy.h"

/* Median wall time of `reps` runs of cfg (with the time series when series is set). */
static int time_runs(const shimmy_config *cfg, int reps, int series, shimmy_summary *s,
                     double *median)
{
    double t[64];
    shimmy_error err;
    shimmy_model *model = NULL;
    shimmy_timeseries ts = {0};
    shimmy_sim_options opt = {.series = series ? &ts : NULL};
    if (shimmy_model_make(cfg, &model, &err)) {
        fprintf(stderr, "bench: %s\n", err.message);
        return 1;
    }
    for (int i = 0; i < reps && i < 64; i++) {
        double t0 = bench_now();
        if (shimmy_simulate_model(model, &opt, s, &err)) {
            fprintf(stderr, "bench: %s\n", err.message);
            shimmy_model_delete(model);
            return 1;
        }
        t[i] = bench_now() - t0;
    }
    shimmy_timeseries_free(&ts);
    shimmy_model_delete(model);
    *median = bench_median(t, reps < 64 ? reps : 64);
    return 0;
}

static int load(const char *path, const char *set, shimmy_config *cfg)
{
    shimmy_error err;
    int rc = path ? shimmy_config_load(path, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR |
                                                 SHIMMY_NEED_RUN, cfg, &err)
                  : shimmy_config_rg1(cfg, &err);
    if (!rc && set)
        rc = shimmy_config_set(cfg, set, &err);
    if (rc)
        fprintf(stderr, "bench: %s\n", err.message);
    return rc;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 9;
    if (reps < 1)
        reps = 1;
    const char *src = getenv("SHIMMY_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/examples/rg1_landing.ini", src ? src : ".");
    struct {
        const char *name, *file, *set;
    } cases[] = {
        {"RG-1, given N (examples/rg1.ini)", NULL, NULL},
        {"RG-1L landing (examples/rg1_landing.ini)", path, NULL},
        {"RG-1L landing, output_step 1e-4", path, "run.output_step=1e-4"},
    };
    double base[2] = {0, 0};
    printf("2 s touchdowns, median of %d runs, one thread; ratio to RG-1 in the same mode\n",
           reps);
    printf("%-40s %12s %12s %9s %6s %8s\n", "case", "summary, s", "+series, s", "ratio",
           "steps", "rhs");
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        shimmy_config cfg;
        shimmy_summary s;
        double t_sum, t_ser;
        if (load(cases[i].file, cases[i].set, &cfg) || time_runs(&cfg, reps, 0, &s, &t_sum) ||
            time_runs(&cfg, reps, 1, &s, &t_ser))
            return 1;
        if (i == 0) {
            base[0] = t_sum;
            base[1] = t_ser;
        }
        printf("%-40s %12.4f %12.4f %4.2f/%-4.2f %6ld %8ld\n", cases[i].name, t_sum, t_ser,
               t_sum / base[0], t_ser / base[1], s.steps, s.rhs_evaluations);
    }
    return 0;
}
