/* One RG-1 touchdown with each friction method, the Jacobian choices, throughput on all cores,
 * and, in the same run, the plain SciPy peer of bench/peer/ at the same tolerances.
 *
 * usage: bench_touchdown [REPEATS]   (default 5; the median wall time is reported) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "bench_util.h"
#include "sim_internal.h"

/* median wall time of `reps` summary-only runs */
static int time_runs(const shimmy_config *cfg, const shimmy_friction *fr, int dq, int reps,
                     shimmy_summary *s, double *median)
{
    double t[64];
    shimmy_error err;
    shimmy_model *model = NULL;
    if (shimmy_model_make_with_friction(cfg, fr, &model, &err)) {
        fprintf(stderr, "bench: %s\n", err.message);
        return 1;
    }
    for (int i = 0; i < reps && i < 64; i++) {
        double t0 = bench_now();
        if (touchdown_run(model, NULL, dq, s, &err)) {
            fprintf(stderr, "bench: %s\n", err.message);
            shimmy_model_delete(model);
            return 1;
        }
        t[i] = bench_now() - t0;
    }
    shimmy_model_delete(model);
    *median = bench_median(t, reps);
    return 0;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fmax(fabs(b), 1e-300);
}

/* largest relative difference over the summary values users read */
static double worst_rel(const shimmy_summary *a, const shimmy_summary *b, const char **which)
{
    const char *names[] = {"spinup_time", "max_abs_nx_g", "max_abs_nx_after_spinup_g",
                           "max_abs_ny_g", "max_abs_ny_after_spinup_g", "max_abs_x",
                           "max_abs_y", "max_abs_gamma"};
    double va[] = {a->spinup_time, a->max_abs_nx_g, a->max_abs_nx_after_spinup_g, a->max_abs_ny_g,
                   a->max_abs_ny_after_spinup_g, a->max_abs_x, a->max_abs_y, a->max_abs_gamma};
    double vb[] = {b->spinup_time, b->max_abs_nx_g, b->max_abs_nx_after_spinup_g, b->max_abs_ny_g,
                   b->max_abs_ny_after_spinup_g, b->max_abs_x, b->max_abs_y, b->max_abs_gamma};
    double w = 0;
    *which = names[0];
    for (int i = 0; i < 8; i++) {
        double r = rel(va[i], vb[i]);
        if (r > w) {
            w = r;
            *which = names[i];
        }
    }
    return w;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1 || reps > 64)
        reps = 5;
    shimmy_config cfg;
    shimmy_error err;
    if (shimmy_config_rg1(&cfg, &err)) {
        fprintf(stderr, "bench: %s\n", err.message);
        return 1;
    }
    printf("RG-1 touchdown, t_end = %g s, rtol = %g, atol = %g, delta = %g m/s, default method %s;"
           " median of %d runs, summary only\n\n",
           cfg.run.t_end, cfg.run.rtol, cfg.run.atol, cfg.contact.spot.delta,
           shimmy_friction_method_name(cfg.contact.method), reps);

    shimmy_summary res[4];
    double wall[4];
    printf("%-10s %10s %9s %8s %8s %9s %9s  %s\n", "method", "prepare s", "run ms", "steps",
           "rhs", "jac", "friction", "worst rel. diff. to exact");
    for (int m = 0; m < 4; m++) {
        shimmy_config c = cfg;
        c.contact.method = (shimmy_friction_method)m;
        shimmy_friction *fr = NULL;
        double t0 = bench_now();
        if (shimmy_simulate_friction(&c, &fr, &err)) {
            fprintf(stderr, "bench: %s\n", err.message);
            return 1;
        }
        double prep = bench_now() - t0;
        if (time_runs(&c, fr, 0, reps, &res[m], &wall[m]))
            return 1;
        shimmy_friction_delete(fr);
        const char *which = "";
        double w = m == 0 ? 0 : worst_rel(&res[m], &res[0], &which);
        printf("%-10s %10.3f %9.2f %8ld %8ld %9ld %9ld  %.2e %s\n",
               shimmy_friction_method_name((shimmy_friction_method)m), prep, 1e3 * wall[m],
               res[m].steps, res[m].rhs_evaluations, res[m].jacobian_evaluations,
               res[m].friction_evaluations, w, which);
    }

    /* our Jacobian against CVODE's difference quotients, default method */
    {
        shimmy_friction *fr = NULL;
        shimmy_simulate_friction(&cfg, &fr, &err);
        shimmy_summary s;
        double wq;
        if (time_runs(&cfg, fr, 1, reps, &s, &wq))
            return 1;
        const char *which = "";
        double wdq = worst_rel(&s, &res[cfg.contact.method], &which);
        printf("\nJacobian (%s): ours %.2f ms (%ld rhs + %ld friction evaluations), CVODE "
               "difference quotients %.2f ms (%ld rhs, %ld friction); they differ by %.1e (%s)\n",
               shimmy_friction_method_name(cfg.contact.method), 1e3 * wall[cfg.contact.method],
               res[cfg.contact.method].rhs_evaluations,
               res[cfg.contact.method].friction_evaluations, 1e3 * wq, s.rhs_evaluations,
               s.friction_evaluations, wdq, which);

        /* throughput: many touchdowns on every core, one shared law */
        int n = 100 * omp_get_max_threads(), bad = 0;
        double dt = bench_throughput(&cfg, fr, n, &bad);
        printf("throughput: %d touchdowns (f1 0.5..0.7) on %d threads in %.2f s: %.1f ms each, "
               "%.0f per minute%s\n",
               n, omp_get_max_threads(), dt, 1e3 * dt / n, 60.0 * n / dt, bad ? " (FAILURES)" : "");
        shimmy_friction_delete(fr);
    }

    /* the SciPy peer: same equations, ellipsoid law, same tolerances */
    char dir[1024];
    bench_dir_of(__FILE__, dir, sizeof dir);
    shimmy_summary ps;
    double peer[3];
    if (bench_run_peer(dir, &cfg, &ps, peer))
        return 0;
    double pw = peer[0];
    const char *which = "", *which2 = "";
    int me = SHIMMY_FRICTION_ELLIPSOID, md = cfg.contact.method;
    double wpe = worst_rel(&res[me], &ps, &which), wde = worst_rel(&res[md], &res[0], &which2);
    printf("\nSciPy peer (solve_ivp BDF, ellipsoid law, same rtol/atol): %.3f s, %g rhs, %g "
           "Jacobians\n",
           pw, peer[1], peer[2]);
    printf("  vs C ellipsoid: worst rel. diff. %.2e (%s); C is %.0f times faster\n",
           wpe, which, pw / wall[me]);
    printf("  C default (%s) is %.0f times faster than the peer; it differs from C exact by %.2e "
           "(%s)\n",
           shimmy_friction_method_name((shimmy_friction_method)md), pw / wall[md], wde, which2);
    return 0;
}
