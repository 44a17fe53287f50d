/* shimmy simulate [CONFIG] [--set SECTION.KEY=VALUE]... [--out DIR] [--no-plot]
 * One touchdown: timeseries.csv, summary.json and the two figures into DIR (default ./out). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"

static const char usage[] =
    "usage: shimmy simulate [CONFIG] [--set SECTION.KEY=VALUE]... [--out DIR] [--no-plot]\n"
    "\n"
    "Simulates one touchdown (RG-1 when no CONFIG is given) and writes into DIR\n"
    "(default ./out): timeseries.csv, summary.json, touchdown.png, accelerations.png,\n"
    "and for a landing (load = landing) loads.png and strut.png.\n"
    "\n"
    "  --set S.K=V     override a key of CONFIG (repeatable; checked together)\n"
    "  --out DIR       output directory (default ./out)\n"
    "  --no-plot       no gnuplot PNGs\n";

static int on_progress(void *user, double t, double t_end)
{
    char detail[64];
    snprintf(detail, sizeof detail, "t = %.3f of %.3f s", t, t_end);
    cli_progress_update(user, t / t_end, detail);
    return 0;
}

static void print_value(const char *name, double v, const char *unit)
{
    if (isfinite(v))
        printf("  %-28s %.6g %s\n", name, v, unit);
    else
        printf("  %-28s none\n", name);
}

int cmd_simulate(int argc, char **argv)
{
    const char *cmd = "simulate", *config = NULL, *out = "out";
    int no_plot = 0;
    cli_list sets = {.n = 0};
    const cli_option options[] = {
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {"--out", CLI_VALUE, "DIR", &out, 0, 0},
        {"--no-plot", CLI_FLAG, NULL, &no_plot, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    const int plot = !no_plot;
    if (plot && (rc = cli_check_plot_dir(cmd, "--out", out, "--no-plot")))
        return rc;

    shimmy_config cfg;
    shimmy_error err = {0};
    int need = SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN;
    /* loading and every override run shimmy_config_check */
    int status = cli_load_config(config, need, sets.item, sets.n, &cfg, &err);
    if (status)
        return cli_fail(cmd, &err);
    cli_out_dir dir = {.kept = 0}; /* made first (a bad DIR fails fast), removed if left empty */
    status = cli_out_dir_make(&dir, out, &err);
    if (status)
        return cli_fail_in(cmd, &err, &dir);

    shimmy_timeseries ts = {0};
    cli_progress progress;
    cli_progress_begin(&progress, "simulate");
    shimmy_sim_options opt = {0};
    opt.series = &ts;
    opt.progress = on_progress;
    opt.progress_user = &progress;
    shimmy_summary sum;
    status = shimmy_simulate(&cfg, &opt, &sum, &err);
    cli_progress_end(&progress);
    if (status) {
        shimmy_timeseries_free(&ts);
        return cli_fail_in(cmd, &err, &dir);
    }

    size_t len = strlen(out) + 32;
    char *csv = malloc(len), *json = malloc(len);
    if (!csv || !json) {
        free(csv);
        free(json);
        shimmy_timeseries_free(&ts);
        fprintf(stderr, "shimmy simulate: out of memory\n");
        return 1;
    }
    snprintf(csv, len, "%s/timeseries.csv", out);
    snprintf(json, len, "%s/summary.json", out);
    status = shimmy_write_timeseries_csv(csv, &ts, &err);
    shimmy_timeseries_free(&ts);
    char command[4096], title[700];
    cli_command_line(command, sizeof command, argc, argv, "shimmy");
    snprintf(title, sizeof title, "Touchdown of %s, %s friction%s", config ? config : "RG-1",
             shimmy_friction_method_name(cfg.contact.method),
             cfg.contact.stick == SHIMMY_STICK_SETVALUED ? ", set-valued sticking" : "");
    if (!status)
        status = shimmy_write_summary_json(json, &sum, &cfg, command, &err);
    const int landing = cfg.contact.load == SHIMMY_LOAD_LANDING;
    if (!status && plot)
        status = shimmy_write_touchdown_plots(out, csv, sum.spinup_time, title, &err);
    if (!status && plot && landing)
        status = shimmy_write_landing_plots(out, csv, &sum, title, &err);
    free(csv);
    free(json);
    if (status)
        return cli_fail_in(cmd, &err, &dir);

    printf("touchdown of %s (%s friction, %s sticking), written to %s/\n",
           config ? config : "RG-1", shimmy_friction_method_name(cfg.contact.method),
           shimmy_stick_name(cfg.contact.stick), out);
    print_value("spin-up time", sum.spinup_time, "s");
    print_value("max |n_x|", sum.max_abs_nx_g, "g");
    print_value("max |n_x| after spin-up", sum.max_abs_nx_after_spinup_g, "g");
    print_value("max |n_y|", sum.max_abs_ny_g, "g");
    print_value("max |n_y| after spin-up", sum.max_abs_ny_after_spinup_g, "g");
    print_value("max |y|", sum.max_abs_y, "m");
    print_value("beat period of y", sum.beat_period_y, "s");
    if (landing) {
        print_value("peak vertical load N", 1e-3 * sum.max_N, "kN");
        print_value("  at", sum.t_max_N, "s");
        print_value("spin-up drag", 1e-3 * sum.spinup_drag, "kN");
        print_value("  with N", 1e-3 * sum.N_at_spinup_drag, "kN");
        print_value("spring-back drag", 1e-3 * sum.springback_drag, "kN");
        print_value("  with N", 1e-3 * sum.N_at_springback, "kN");
        print_value("max side load", 1e-3 * sum.max_abs_Fy, "kN");
        print_value("drag / max N", sum.drag_ratio, "(25.479: at least 0.25)");
        print_value("max stroke", sum.max_stroke, "m");
        print_value("max tyre deflection", sum.max_tyre_deflection, "m");
        print_value("strut efficiency", sum.strut_efficiency, "");
        print_value("max n_z", sum.max_n_z, "g");
        if (sum.liftoffs)
            printf("  %-28s %ld, the first at %.6g s\n", "tyre lift-offs", sum.liftoffs,
                   sum.t_liftoff);
        else
            printf("  %-28s none\n", "tyre lift-offs");
        printf("  %-28s %ld\n", "strut bottomed", sum.bottomings);
    }
    if (cfg.contact.stick == SHIMMY_STICK_SETVALUED)
        printf("  %-28s %ld, %.6g s in all\n", "stick phases", sum.stick_phases, sum.stick_time);
    printf("  %-28s %ld steps, %ld rhs evaluations, %.3f s\n", "solver", sum.steps,
           sum.rhs_evaluations, sum.wall_seconds);
    return 0;
}
