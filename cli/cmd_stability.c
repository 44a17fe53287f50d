/* shimmy stability: the classical (non-holonomic tyre) verdict over a speed range, with root
 * locus and stability map; shimmy assess: that verdict beside the friction touchdown. The
 * analyses and their files are the library's (src/stability*.c, docs/stability.md); here the
 * arguments are read and the verdicts printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"

static const char stability_usage[] =
    "usage: shimmy stability [CONFIG] [--speed START:STOP:COUNT] [--map SECTION.KEY=SPEC]\n"
    "                        [--set SECTION.KEY=VALUE]... [--out DIR] [--no-plot]\n"
    "\n"
    "The classical shimmy verdict (linear gear, non-holonomic tyre of [tyre]) of CONFIG (RG-1\n"
    "when none is given): eigenvalues, critical speeds and a root locus, written into DIR\n"
    "(default ./out): eigenvalues.csv, stability.json, root_locus.png.\n"
    "\n"
    "  --speed A:B:N   N speeds from A to B m/s (0 < A < B, N >= 2); default [tyre]\n"
    "                  speed_min:speed_max:speed_count\n"
    "  --map S.K=SPEC  the analysis for each value of a key, SPEC start:stop:count or\n"
    "                  v1,v2,... as for sweep --vary: stability_map.csv,\n"
    "                  stability_boundary.csv, stability_map.png\n"
    "  --set S.K=V     override a key of CONFIG (repeatable; checked together)\n"
    "  --out DIR       output directory (default ./out)\n"
    "  --no-plot       no gnuplot PNGs\n";

static const char assess_usage[] =
    "usage: shimmy assess [CONFIG] [--set SECTION.KEY=VALUE]...\n"
    "\n"
    "The classical verdict of CONFIG (RG-1 when none is given) over [tyre] speed_min..speed_max\n"
    "beside its friction touchdown at [run] speed; prints both, writes nothing.\n"
    "\n"
    "  --set S.K=V     override a key of CONFIG (repeatable; checked together)\n";

/* --speed START:STOP:COUNT, read by the library's value-spec parser. */
static int parse_speed(const char *cmd, const char *text, double *v0, double *v1, int *count)
{
    shimmy_values v;
    int ok = shimmy_values_parse(text, &v, NULL) == SHIMMY_OK && v.range && v.count >= 2 &&
             v.start > 0 && v.stop > v.start;
    *v0 = v.start;
    *v1 = v.stop;
    *count = v.count;
    shimmy_values_free(&v);
    if (!ok)
        return cli_usage_error(cmd,
                               "--speed '%s': expected START:STOP:COUNT with 0 < START < STOP "
                               "(m/s) and a whole COUNT >= 2",
                               text);
    return 0;
}

typedef struct {
    cli_progress bar;
    const char *key;
} map_progress;

static int on_map_progress(void *user, int done, int total)
{
    map_progress *p = user;
    cli_progress_update(&p->bar, (double)done / total, p->key);
    return 0;
}

static void print_verdict(FILE *out, const shimmy_stability *r)
{
    if (r->stable) {
        fprintf(out, "stable over %g..%g m/s (largest real part %.4g 1/s at %.4g m/s)\n",
                r->speeds[0], r->speeds[r->nspeeds - 1], r->max_real_part, r->speed_of_max);
        return;
    }
    fprintf(out, "unstable in %g..%g m/s (largest real part %.4g 1/s at %.4g m/s)\n",
            r->speeds[0], r->speeds[r->nspeeds - 1], r->max_real_part, r->speed_of_max);
    for (int k = 0; k < r->ncritical; k++)
        fprintf(out, "  critical speed %.6f m/s, %.4f Hz, %s (%s mode)\n", r->critical[k].speed,
                r->critical[k].frequency_hz,
                r->critical[k].destabilising ? "destabilising" : "stabilising",
                shimmy_mode_name(r->critical[k].mode));
}

/* The map of cfg over spec with a progress line; *map is empty without a spec. */
static int compute_map(const shimmy_config *cfg, const char *spec, double v0, double v1,
                       int count, shimmy_stability_map *map, shimmy_error *err)
{
    memset(map, 0, sizeof *map);
    if (!spec)
        return SHIMMY_OK;
    map_progress p = {.key = spec};
    cli_progress_begin(&p.bar, "stability map");
    int rc = shimmy_stability_map_compute(cfg, spec, v0, v1, count, on_map_progress, &p, map, err);
    cli_progress_end(&p.bar);
    return rc;
}

int cmd_stability(int argc, char **argv)
{
    const char *cmd = "stability", *config = NULL, *speed = NULL, *spec = NULL, *out = "out";
    int no_plot = 0;
    cli_list sets = {.n = 0};
    const cli_option options[] = {
        {"--speed", CLI_VALUE, "START:STOP:COUNT", &speed, 0, 0},
        {"--map", CLI_VALUE, "SECTION.KEY=SPEC", &spec, 0, 0},
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {"--out", CLI_VALUE, "DIR", &out, 0, 0},
        {"--no-plot", CLI_FLAG, NULL, &no_plot, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, stability_usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    if (!no_plot && (rc = cli_check_plot_dir(cmd, "--out", out, "--no-plot")))
        return rc;
    double v0 = 0, v1 = 0;
    int count = 0;
    if (speed && (rc = parse_speed(cmd, speed, &v0, &v1, &count)))
        return rc;
    shimmy_config cfg;
    shimmy_error err = {0};
    if ((rc = cli_load_config(config, SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, sets.item, sets.n,
                              &cfg, &err)) ||
        (rc = shimmy_stability_check(&cfg, &err)))
        return cli_fail(cmd, &err);
    if (!speed) {
        v0 = cfg.tyre.speed_min;
        v1 = cfg.tyre.speed_max;
        count = cfg.tyre.speed_count;
    }
    shimmy_stability res;
    if ((rc = shimmy_stability_analyse(&cfg, v0, v1, count, &res, &err)))
        return cli_fail(cmd, &err);
    shimmy_stability_map map;
    const shimmy_stability_map *m = spec ? &map : NULL;
    cli_out_dir dir = {.kept = 0};
    if (!(rc = compute_map(&cfg, spec, v0, v1, count, &map, &err)) &&
        !(rc = cli_out_dir_make(&dir, out, &err)) &&
        !(rc = shimmy_write_stability_files(out, &cfg, &res, m, &err))) {
        print_verdict(stdout, &res);
        if (!no_plot)
            rc = shimmy_write_stability_plots(out, &cfg, &res, m, &err);
    }
    shimmy_stability_free(&res);
    shimmy_stability_map_free(&map);
    return rc ? cli_fail_in(cmd, &err, &dir) : 0;
}

int cmd_assess(int argc, char **argv)
{
    const char *cmd = "assess", *config = NULL;
    cli_list sets = {.n = 0};
    const cli_option options[] = {
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, assess_usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    shimmy_config cfg;
    shimmy_error err = {0};
    if ((rc = cli_load_config(config,
                              SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN |
                                  SHIMMY_NEED_TYRE,
                              sets.item, sets.n, &cfg, &err)) ||
        (rc = shimmy_stability_check(&cfg, &err)))
        return cli_fail(cmd, &err);
    shimmy_stability res;
    if ((rc = shimmy_stability_analyse(&cfg, cfg.tyre.speed_min, cfg.tyre.speed_max,
                                       cfg.tyre.speed_count, &res, &err)))
        return cli_fail(cmd, &err);
    shimmy_eigen ev[SHIMMY_STAB_MAX];
    int nev = 0;
    if ((rc = shimmy_stability_eigen(&cfg, cfg.run.V, ev, &nev, &err))) {
        shimmy_stability_free(&res);
        return cli_fail(cmd, &err);
    }
    /* least damped oscillating mode at the touchdown speed (ev is sorted by real part) */
    int least = 0;
    while (least < nev - 1 && ev[least].im == 0)
        least++;
    printf("gear: %s, touchdown at V = %g m/s\n", cfg.source, cfg.run.V);
    printf("classical (%s tyre, no sliding): ",
           cfg.tyre.model == SHIMMY_TYRE_KELDYSH ? "Keldysh" : "von Schlippe");
    print_verdict(stdout, &res);
    printf("  at %g m/s the least damped mode is %s, %.2f Hz, damping ratio %.3f\n", cfg.run.V,
           shimmy_mode_name(ev[least].mode), ev[least].frequency_hz, ev[least].damping_ratio);
    fflush(stdout);
    shimmy_summary sum;
    double t0 = cli_now();
    if ((rc = shimmy_simulate(&cfg, NULL, &sum, &err))) {
        shimmy_stability_free(&res);
        return cli_fail(cmd, &err);
    }
    char spinup[64] = "none within t_end", after[64] = "no spin-up";
    if (isfinite(sum.spinup_time)) {
        snprintf(spinup, sizeof spinup, "%.3f s", sum.spinup_time);
        snprintf(after, sizeof after, "%.2f g after spin-up", sum.max_abs_ny_after_spinup_g);
    }
    printf("friction touchdown (%s law, %g s, %.2f s of computing): spin-up %s, "
           "max |n_y| %.2f g (%s), max |n_x| %.2f g, max |y| %.3g m\n",
           shimmy_friction_method_name(cfg.contact.method), cfg.run.t_end, cli_now() - t0,
           spinup, sum.max_abs_ny_g, after, sum.max_abs_nx_g, sum.max_abs_y);
    /* 1 g of lateral acceleration after spin-up: a vibration a pilot and the gear feel. */
    int vibrates = sum.max_abs_ny_after_spinup_g > 1.0 || sum.max_abs_ny_g > 1.0;
    if (res.stable && vibrates)
        printf("contrast: the classical theory calls this gear stable, yet dry friction at "
               "touchdown shakes it to %.2f g laterally (docs/touchdown.md)\n",
               sum.max_abs_ny_g);
    else if (res.stable)
        printf("verdicts agree: classically stable, and the friction touchdown stays below 1 g "
               "laterally\n");
    else
        printf("classical shimmy: the gear is unstable in the speed range even without "
               "sliding%s\n",
               vibrates ? "; the friction touchdown vibrates too" : "");
    shimmy_stability_free(&res);
    return 0;
}
