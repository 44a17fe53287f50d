/* shimmy bifurcation: equilibria, Hopf and fold points, limit cycles and two-parameter curves
 * by continuation with AUTO-07p. The analysis and its files are the library's
 * (src/bifurcation*.c, docs/bifurcation.md); here the arguments are read and the findings
 * printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"

static const char usage[] =
    "usage: shimmy bifurcation [CONFIG] --param SECTION.KEY=START:STOP\n"
    "                          [--param2 SECTION.KEY=LO:HI] [--model MODEL]\n"
    "                          [--auto NAME=VALUE]... [--at V1,V2,...] [--no-cycles]\n"
    "                          [--max-hopf N]\n"
    "                          [--max-period T] [--timeout S] [--set SECTION.KEY=VALUE]...\n"
    "                          [--out DIR] [--no-plot]\n"
    "\n"
    "Continuation with AUTO-07p of CONFIG (RG-1 when none is given): the steady states along\n"
    "the parameter with their stability, Hopf, fold and branch points; the limit cycles from\n"
    "each Hopf point (amplitudes, period, Floquet multipliers, folds, period doublings, torus\n"
    "bifurcations); with --param2, the Hopf and fold points continued in both parameters.\n"
    "Writes into DIR (default ./out): bifurcation.csv, bifurcation.json, bifurcation.png and,\n"
    "with --param2, bifurcation_grid.csv and bifurcation_2p.png.\n"
    "\n"
    "  --param S.K=A:B   the continuation parameter from A to B (the steady state at A starts)\n"
    "  --param2 S.K=L:H  a second parameter, between L and H, for the curves (it starts at\n"
    "                    its value in CONFIG)\n"
    "  --model M         classical, friction, nosegear or normal_form (default: the one CONFIG\n"
    "                    describes; RG-1 has both a [tyre] and a [contact]: name one)\n"
    "  --auto NAME=V     an AUTO constant: NTST, NCOL, NMX, ITMX, ITNW, NWTN, IAD, DS, DSMIN,\n"
    "                    DSMAX (the steps as fractions of the range), EPSL, EPSU, EPSS\n"
    "  --at V1,V2,...    points at these values of the parameter on every branch along it\n"
    "                    (type UZ in the files; at most 8)\n"
    "  --no-cycles       the steady states (and curves) only\n"
    "  --max-hopf N      continue the cycles and curves of at most N Hopf points (default 4)\n"
    "  --max-period T    a cycle branch stops at period T s (default 1000)\n"
    "  --timeout S       stop a run of AUTO after S s of wall time (default 600)\n"
    "  --set S.K=V       override a key of CONFIG (repeatable; checked together)\n"
    "  --out DIR         output directory (default ./out)\n"
    "  --no-plot         no gnuplot PNGs\n";

/* "section.key=A:B" into name and the two numbers. */
static int parse_range(const char *opt, const char *text, char name[64], double *a, double *b)
{
    const char *eq = strchr(text, '='), *colon = eq ? strchr(eq + 1, ':') : NULL;
    char *end1 = NULL, *end2 = NULL;
    if (eq && colon && eq - text < 64) {
        *a = strtod(eq + 1, &end1);
        *b = strtod(colon + 1, &end2);
    }
    if (!eq || !colon || eq == text || eq - text >= 64 || end1 != colon || end2 == colon + 1 ||
        *end2 || !isfinite(*a) || !isfinite(*b) || *a == *b)
        return cli_usage_error("bifurcation", "%s '%s': expected SECTION.KEY=START:STOP with two "
                               "different numbers", opt, text);
    snprintf(name, 64, "%.*s", (int)(eq - text), text);
    return 0;
}

static int parse_number(const char *opt, const char *text, double lo, double *v)
{
    char *end;
    *v = strtod(text, &end);
    if (end == text || *end || !isfinite(*v) || *v < lo)
        return cli_usage_error("bifurcation", "%s '%s': expected a number >= %g", opt, text, lo);
    return 0;
}

/* --at V1,V2,...: at most 8 finite numbers. */
static int parse_at(const char *text, shimmy_bif_options *o)
{
    const char *p = text;
    o->nat = 0;
    for (;;) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v) || o->nat == 8 || (*end && *end != ','))
            return cli_usage_error("bifurcation", "--at '%s': expected up to 8 numbers "
                                   "separated by commas", text);
        o->at[o->nat++] = v;
        if (!*end)
            return 0;
        p = end + 1;
    }
}

static int on_progress(void *user, int done, int total)
{
    char detail[64];
    snprintf(detail, sizeof detail, "AUTO run %d of %d", done, total);
    cli_progress_update(user, (double)done / (total > 0 ? total : 1), detail);
    return 0;
}

/* The special points and the branches that stopped early. */
static void print_findings(const shimmy_bifurcation *r)
{
    printf("%s model, %d states, %zu branches, %zu points (AUTO %.2f s)\n",
           shimmy_field_model_name(r->model), r->n, r->nbranches, r->npoints, r->auto_seconds);
    for (size_t k = 0; k < r->npoints; k++) {
        const shimmy_bif_point *p = &r->points[k];
        const shimmy_bif_branch *b = &r->branches[p->branch];
        const char *t = shimmy_point_type_name(p->type);
        if (!*t || !strcmp(t, "EP") || b->kind > SHIMMY_BRANCH_CYCLES)
            continue;
        printf("  %-2s on the %-10s at %s = %.9g", t, shimmy_branch_kind_name(b->kind),
               r->param[0], p->par[0]);
        if (p->period > 0)
            printf(", period %.6g s (%.5g Hz)", p->period, 1 / p->period);
        if (b->kind == SHIMMY_BRANCH_CYCLES) {
            int big = 0;
            for (int i = 1; i < r->n; i++)
                if (p->amplitude[i] > p->amplitude[big])
                    big = i;
            printf(", amplitude of %s %.6g", r->state_names[big], p->amplitude[big]);
        }
        printf("\n");
    }
    for (size_t b = 0; b < r->nbranches; b++)
        if (!r->branches[b].ended)
            fprintf(stderr, "shimmy bifurcation: branch %zu (%s) stopped early: %s\n", b,
                    shimmy_branch_kind_name(r->branches[b].kind), r->branches[b].message);
}

int cmd_bifurcation(int argc, char **argv)
{
    const char *cmd = "bifurcation", *config = NULL, *param = NULL, *param2 = NULL;
    const char *model = NULL, *out = "out", *at = NULL, *max_hopf = NULL, *max_period = NULL, *timeout = NULL;
    int no_plot = 0, no_cycles = 0;
    cli_list sets = {.n = 0}, autos = {.n = 0};
    const cli_option options[] = {
        {"--param", CLI_VALUE, "SECTION.KEY=START:STOP", &param, 0, 0},
        {"--param2", CLI_VALUE, "SECTION.KEY=LO:HI", &param2, 0, 0},
        {"--model", CLI_VALUE, "MODEL", &model, 0, 0},
        {"--auto", CLI_LIST, "NAME=VALUE", &autos, 0, 0},
        {"--at", CLI_VALUE, "V1,V2,...", &at, 0, 0},
        {"--no-cycles", CLI_FLAG, NULL, &no_cycles, 0, 0},
        {"--max-hopf", CLI_VALUE, "N", &max_hopf, 0, 0},
        {"--max-period", CLI_VALUE, "T", &max_period, 0, 0},
        {"--timeout", CLI_VALUE, "S", &timeout, 0, 0},
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {"--out", CLI_VALUE, "DIR", &out, 0, 0},
        {"--no-plot", CLI_FLAG, NULL, &no_plot, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    shimmy_bif_options o;
    shimmy_bif_options_default(&o);
    shimmy_error err = {0};
    double v = 0;
    if (!param)
        return cli_usage_error(cmd, "missing --param SECTION.KEY=START:STOP");
    if (!no_plot && (rc = cli_check_plot_dir(cmd, "--out", out, "--no-plot")))
        return rc;
    if ((rc = parse_range("--param", param, o.param[0], &o.start[0], &o.stop[0])) ||
        (param2 && (rc = parse_range("--param2", param2, o.param[1], &o.start[1], &o.stop[1]))))
        return rc;
    if (param2 && o.start[1] > o.stop[1]) {
        double t = o.start[1];
        o.start[1] = o.stop[1], o.stop[1] = t;
    }
    if (at && (rc = parse_at(at, &o)))
        return rc;
    if (max_hopf && (rc = parse_number("--max-hopf", max_hopf, 0, &v)))
        return rc;
    if (max_hopf && (v != floor(v) || v > 1000))
        return cli_usage_error(cmd, "--max-hopf '%s': expected a whole number 0..1000", max_hopf);
    o.max_hopf = max_hopf ? (int)v : o.max_hopf;
    if ((max_period && (rc = parse_number("--max-period", max_period, 1e-9, &o.max_period))) ||
        (timeout && (rc = parse_number("--timeout", timeout, 1e-3, &o.timeout))))
        return rc;
    o.cycles = !no_cycles;
    if (model && shimmy_field_model_parse(model, &o.model, &err))
        return cli_fail(cmd, &err);
    for (int i = 0; i < autos.n; i++)
        if (shimmy_bif_options_set(&o, autos.item[i], &err))
            return cli_fail(cmd, &err);
    shimmy_config cfg; /* checked here first, so that bad input says so before AUTO runs */
    if ((rc = cli_load_config(config, 0, sets.item, sets.n, &cfg, &err)))
        return cli_fail(cmd, &err);
    cli_progress bar;
    cli_progress_begin(&bar, "bifurcation");
    o.progress = on_progress;
    o.progress_user = &bar;
    shimmy_bifurcation res;
    rc = shimmy_bifurcation_run(config, sets.item, sets.n, &o, &res, &err);
    cli_progress_end(&bar);
    if (rc)
        return cli_fail(cmd, &err);
    char command[4096];
    cli_command_line(command, sizeof command, argc, argv, "shimmy");
    cli_out_dir dir = {.kept = 0};
    if (!(rc = cli_out_dir_make(&dir, out, &err)) &&
        !(rc = shimmy_write_bifurcation_files(out, &res, config, command, &err))) {
        print_findings(&res);
        if (!no_plot)
            rc = shimmy_write_bifurcation_plots(out, &res, NULL, &err);
    }
    shimmy_bifurcation_free(&res);
    return rc ? cli_fail_in(cmd, &err, &dir) : 0;
}
