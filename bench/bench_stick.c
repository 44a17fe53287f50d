/* The two treatments of sticking side by side in one run (docs/touchdown.md, "Sticking"):
 *  1. one RG-1 touchdown: run time, steps and evaluations, and the trajectory's distance to a
 *     tight set-valued reference, for the regularised law (today's default) and setvalued;
 *  2. accuracy: the summary of setvalued against the delta -> 0 limit of the regularised exact
 *     law (extrapolated from delta = 1e-4, 5e-5, 2.5e-5 at tight tolerances) for RG-1 and the
 *     h and f1 variations of docs/touchdown.md, spin-up counted at w = 1e-3 V for both;
 *  3. many touchdowns on all cores, one shared law;
 *  4. the SciPy peer of bench/peer/ (the same gear equations, the regularised ellipsoid law).
 *
 * usage: bench_stick [REPEATS [PARTS]]   (REPEATS default 5, the median wall time is
 * reported; PARTS the parts to run, default 1234) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "bench_util.h"
#include "sim_internal.h"

static const char *const fields[] = {"spinup_time", "max_abs_nx_g", "max_abs_nx_after_spinup_g",
                                     "max_abs_ny_g", "t_max_ny", "max_abs_x", "max_abs_y",
                                     "max_abs_gamma"};
enum { NFIELDS = 8 };

static void field_values(const shimmy_summary *s, double v[NFIELDS])
{
    const double x[NFIELDS] = {s->spinup_time, s->max_abs_nx_g, s->max_abs_nx_after_spinup_g,
                               s->max_abs_ny_g, s->t_max_ny, s->max_abs_x, s->max_abs_y,
                               s->max_abs_gamma};
    memcpy(v, x, sizeof x);
}

static void fail(const shimmy_error *err)
{
    fprintf(stderr, "bench_stick: %s\n", err->message);
    exit(1);
}

/* One touchdown of cfg (summary, and the time series if ts): median wall time of reps. */
static double run(const shimmy_config *cfg, int reps, shimmy_summary *s, shimmy_timeseries *ts)
{
    shimmy_error err;
    shimmy_model *model = NULL;
    if (shimmy_model_make(cfg, &model, &err))
        fail(&err);
    double t[64];
    for (int i = 0; i < reps && i < 64; i++) {
        shimmy_timeseries_free(ts);
        shimmy_sim_options opt = {.series = ts};
        double t0 = bench_now();
        if (touchdown_run(model, ts ? &opt : NULL, 0, s, &err))
            fail(&err);
        t[i] = bench_now() - t0;
    }
    shimmy_model_delete(model);
    return bench_median(t, reps < 64 ? reps : 64);
}

/* Largest distance of x, y, gamma from the reference's, each over its peak. */
static double trajectory_gap(const shimmy_timeseries *a, const shimmy_timeseries *ref)
{
    if (a->rows != ref->rows)
        return NAN;
    const int cols[3] = {SHIMMY_COL_X, SHIMMY_COL_Y, SHIMMY_COL_GAMMA};
    double gap = 0;
    for (int j = 0; j < 3; j++) {
        double top = 0, d = 0;
        for (size_t i = 0; i < a->rows; i++) {
            double x = ref->data[i * (size_t)ref->columns + (size_t)cols[j]];
            double y = a->data[i * (size_t)a->columns + (size_t)cols[j]];
            top = fmax(top, fabs(x));
            d = fmax(d, fabs(x - y));
        }
        gap = fmax(gap, d / top);
    }
    return gap;
}

static shimmy_config with(const shimmy_config *base, const char *a, const char *b)
{
    shimmy_config c = *base;
    shimmy_error err;
    if ((a && shimmy_config_set(&c, a, &err)) || (b && shimmy_config_set(&c, b, &err)))
        fail(&err);
    return c;
}

static void part_one(const shimmy_config *cfg, int reps, double *reg_ms, double *sv_ms)
{
    shimmy_timeseries ref = {0}, ts = {0};
    shimmy_summary s;
    shimmy_config tight = with(cfg, "contact.stick=setvalued", "contact.method=exact");
    tight.run.rtol = 1e-10;
    tight.run.atol = 1e-12;
    run(&tight, 1, &s, &ref);
    printf("1. One RG-1 touchdown (summary and its 0.5 ms time series), rtol %g; gap: largest "
           "|x, y, gamma - reference| / peak, reference setvalued exact at rtol 1e-10, atol "
           "1e-12 (%ld steps)\n\n",
           cfg->run.rtol, s.steps);
    printf("%-34s %8s %8s %8s %7s %9s %8s %8s %9s\n", "treatment", "run ms", "steps", "rhs",
           "jac", "friction", "steps/", "time/", "gap");
    const struct {
        const char *name, *a, *b;
        double atol;
    } rows[] = {
        {"regularised table (0.2 default)", NULL, NULL, 0},
        {"regularised exact", "contact.method=exact", NULL, 0},
        {"setvalued table", "contact.stick=setvalued", NULL, 0},
        {"setvalued table, atol 1e-7", "contact.stick=setvalued", NULL, 1e-7},
        {"setvalued table, atol 1e-6", "contact.stick=setvalued", NULL, 1e-6},
        {"setvalued exact", "contact.stick=setvalued", "contact.method=exact", 0},
        {"setvalued ellipsoid", "contact.stick=setvalued", "contact.method=ellipsoid", 0},
    };
    double base_ms = 0;
    long base_steps = 0;
    for (size_t r = 0; r < sizeof rows / sizeof rows[0]; r++) {
        shimmy_config c = with(cfg, rows[r].a, rows[r].b);
        if (rows[r].atol > 0)
            c.run.atol = rows[r].atol;
        double ms = 1e3 * run(&c, reps, &s, &ts);
        if (r == 0) {
            base_ms = ms;
            base_steps = s.steps;
            *reg_ms = ms;
        }
        if (r == 2)
            *sv_ms = ms;
        printf("%-34s %8.2f %8ld %8ld %7ld %9ld %8.2f %8.2f %9.2e\n", rows[r].name, ms, s.steps,
               s.rhs_evaluations, s.jacobian_evaluations, s.friction_evaluations,
               (double)base_steps / (double)s.steps, base_ms / ms, trajectory_gap(&ts, &ref));
    }
    printf("(steps/, time/: the 0.2 default's over the row's: how many times fewer, faster)\n");
    shimmy_timeseries_free(&ts);
    shimmy_timeseries_free(&ref);
}

/* Worst relative difference of a's fields from the limit's (t_max_ny relative to the run). */
static double worst(const double a[NFIELDS], const double lim[NFIELDS], int *which)
{
    double w = 0;
    *which = 0;
    for (int k = 0; k < NFIELDS; k++) {
        double r = fabs(a[k] - lim[k]) / fmax(fabs(lim[k]), 1e-300);
        if (r > w) {
            w = r;
            *which = k;
        }
    }
    return w;
}

/* The delta -> 0 limit of each field by Richardson extrapolation at the observed rate (the
 * finest value where the three do not converge monotonically). */
static void extrapolate(double v[3][NFIELDS], double lim[NFIELDS])
{
    for (int k = 0; k < NFIELDS; k++) {
        double d1 = v[0][k] - v[1][k], d2 = v[1][k] - v[2][k];
        double q = d2 != 0 ? d1 / d2 : 0;
        lim[k] = q > 1.05 ? v[2][k] - d2 / (q - 1.0) : v[2][k];
    }
}

static void part_two(const shimmy_config *cfg)
{
    printf("\n2. Against the delta -> 0 limit of the regularised exact law (delta = 1e-4, 5e-5, "
           "2.5e-5 at rtol 1e-9, atol 1e-11, extrapolated per field), spin-up at w = 1e-3 V for "
           "both: worst relative difference over %d summary fields\n\n",
           NFIELDS);
    printf("%-12s %26s %26s %26s\n", "case", "setvalued exact, tight", "setvalued exact",
           "setvalued table");
    const char *cases[] = {NULL,
                           "contact.rolling_h=0", "contact.rolling_h=2.5",
                           "contact.rolling_h=7.5", "contact.rolling_h=10",
                           "contact.rolling_h=12", "contact.f1=0.4",
                           "contact.f1=0.5", "contact.f1=0.7",
                           "contact.f1=0.8"};
    double worst_rg1 = 0, worst_var = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        shimmy_config base = with(cfg, cases[c], "run.spinup_slip=0.07");
        double v[3][NFIELDS], lim[NFIELDS], a[NFIELDS];
        shimmy_summary s;
        const double delta[3] = {1e-4, 5e-5, 2.5e-5};
        for (int k = 0; k < 3; k++) {
            shimmy_config r = with(&base, "contact.method=exact", NULL);
            r.contact.spot.delta = delta[k];
            r.run.rtol = 1e-9;
            r.run.atol = 1e-11;
            run(&r, 1, &s, NULL);
            field_values(&s, v[k]);
        }
        extrapolate(v, lim);
        printf("%-12s", cases[c] ? strchr(cases[c], '.') + 1 : "RG-1");
        for (int m = 0; m < 3; m++) {
            shimmy_config sv = with(&base, "contact.stick=setvalued",
                                    m < 2 ? "contact.method=exact" : NULL);
            if (m == 0) {
                sv.run.rtol = 1e-9;
                sv.run.atol = 1e-11;
            }
            run(&sv, 1, &s, NULL);
            field_values(&s, a);
            int which;
            double w = worst(a, lim, &which);
            printf(" %11.2e %-14s", w, fields[which] + (strncmp(fields[which], "max_abs_", 8)
                                                            ? 0 : 8));
            if (m == 1)
                *(c == 0 ? &worst_rg1 : &worst_var) =
                    fmax(*(c == 0 ? &worst_rg1 : &worst_var), w);
        }
        printf("\n");
    }
    printf("setvalued exact at the run's tolerances: RG-1 within %.2e of the limit (goal 1e-4), "
           "the variations within %.2e (goal 1e-3)\n",
           worst_rg1, worst_var);
}

static void part_three(const shimmy_config *cfg)
{
    int n = 200 * omp_get_max_threads();
    printf("\n3. %d touchdowns (f1 0.5..0.7) on %d threads, one shared law, summary only\n\n", n,
           omp_get_max_threads());
    double per_min[2];
    for (int m = 0; m < 2; m++) {
        shimmy_config base = with(cfg, m ? "contact.stick=setvalued" : NULL, NULL);
        shimmy_friction *fr = NULL;
        shimmy_error err;
        if (shimmy_simulate_friction(&base, &fr, &err))
            fail(&err);
        int bad = 0;
        double dt = bench_throughput(&base, fr, n, &bad);
        per_min[m] = 60.0 * n / dt;
        printf("%-12s %.2f s: %.2f ms each, %.0f per minute%s\n", m ? "setvalued" : "regularised",
               dt, 1e3 * dt / n, per_min[m], bad ? " (FAILURES)" : "");
        shimmy_friction_delete(fr);
    }
    printf("setvalued: %.2f times the regularised law's throughput; 10^5 would take %.0f s "
           "(goal 60)\n",
           per_min[1] / per_min[0], 60.0 * 1e5 / per_min[1]);
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1 || reps > 64)
        reps = 5;
    shimmy_config cfg;
    shimmy_error err;
    if (shimmy_config_rg1(&cfg, &err))
        fail(&err);
    const char *parts = argc > 2 ? argv[2] : "1234";
    double reg_ms = 0, sv_ms = 0;
    if (strchr(parts, '1') || strchr(parts, '4'))
        part_one(&cfg, reps, &reg_ms, &sv_ms);
    if (strchr(parts, '2'))
        part_two(&cfg);
    if (strchr(parts, '3'))
        part_three(&cfg);
    if (!strchr(parts, '4'))
        return 0;
    char dir[1024];
    bench_dir_of(__FILE__, dir, sizeof dir);
    shimmy_summary ps;
    double peer[3];
    if (bench_run_peer(dir, &cfg, &ps, peer))
        return 0;
    printf("\n4. SciPy peer (solve_ivp BDF, the same gear equations, the regularised ellipsoid "
           "law, same rtol/atol): %.3f s; C regularised table %.0f times faster, C setvalued "
           "table %.0f times faster\n",
           peer[0], 1e3 * peer[0] / reg_ms, 1e3 * peer[0] / sv_ms);
    return 0;
}
