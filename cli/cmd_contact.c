/* shimmy contact: friction resultants of the configured spot, row by row or as the classic
 * curves against a omega / u for every method. */
#include <stdio.h>

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"
#include "shimmy.h"

#define CMD "contact"

static const char usage[] =
    "usage: shimmy contact CONFIG [--method exact|table|pade|ellipsoid] [--set S.K=V]...\n"
    "       shimmy contact CONFIG --curves DIR [--set S.K=V]...\n"
    "\n"
    "Reads CSV on stdin with header v1,v2,omega (contact-centre velocity in the spot frame,\n"
    "m/s, and spin, rad/s) and writes v1,v2,omega,F1,F2,Mz,N,My on stdout: the resultants\n"
    "on the wheel (N, N m) for the [contact] section of CONFIG at its nominal load, with its\n"
    "regularisation. The method defaults to [contact] method.\n"
    "\n"
    "--curves DIR writes DIR/curves.csv, DIR/curves.png and DIR/curves_error.png: F1/(f1 N),\n"
    "F2/(f2 N) and Mz/(f N a), f = (f1+f2)/2, against a omega/u for sliding along the\n"
    "heading, for every method (no regularisation), and each fast method's error.\n"
    "\n"
    "  --set S.K=V     override a key of CONFIG (repeatable; checked together)\n";

static int run_rows(const shimmy_spot *spot, shimmy_friction_method method)
{
    shimmy_error err = {0};
    shimmy_friction *fr = NULL;
    shimmy_kinematics k;
    const double aspect = spot->b / spot->a;
    if (shimmy_friction_make(method, spot, aspect, aspect, &fr, &err) != SHIMMY_OK)
        return cli_fail(CMD, &err);
    /* the whole of stdin first: a bad row fails before anything is written */
    int rc = shimmy_kinematics_read(stdin, "stdin", &k, &err);
    if (!rc)
        rc = shimmy_write_resultants_csv(stdout, fr, spot, &k, &err);
    shimmy_kinematics_free(&k);
    shimmy_friction_delete(fr);
    return rc ? cli_fail(CMD, &err) : 0;
}

int cmd_contact(int argc, char **argv)
{
    const char *config = NULL, *method_name = NULL, *curves = NULL;
    cli_list sets = {.n = 0};
    const cli_option options[] = {
        {"--method", CLI_VALUE, "exact|table|pade|ellipsoid", &method_name, 0, 0},
        {"--curves", CLI_VALUE, "DIR", &curves, 0, 0},
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {CMD, usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    if (!config)
        return cli_usage_error(CMD, "CONFIG missing (for example examples/rg1.ini)");
    if (curves && method_name)
        return cli_usage_error(CMD, "--curves draws every method; drop --method");
    if (curves && (rc = cli_check_plot_dir(CMD, "--curves", curves, NULL)))
        return rc;
    shimmy_config cfg;
    shimmy_error err = {0};
    /* a configuration that cannot be read or is wrong is bad input either way: exit 2 */
    if (cli_load_config(config, SHIMMY_NEED_CONTACT, sets.item, sets.n, &cfg, &err) != SHIMMY_OK) {
        cli_fail(CMD, &err);
        return 2;
    }
    shimmy_friction_method method = cfg.contact.method;
    if (method_name && shimmy_friction_method_parse(method_name, &method) != SHIMMY_OK)
        return cli_usage_error(CMD, "--method '%s': expected exact, table, pade or ellipsoid",
                               method_name);
    /* the spot at the nominal load: a, b, f1, f2 may come from their tables against load */
    shimmy_contact_config nominal = cfg.contact;
    nominal.load = SHIMMY_LOAD_CONSTANT;
    shimmy_spot spot;
    shimmy_spot_at(&nominal, 0.0, &spot);
    cli_out_dir dir = {.kept = 0}; /* made here to know what to remove if left empty */
    if (curves && (cli_out_dir_make(&dir, curves, &err) ||
                   shimmy_write_contact_curves(curves, &spot, &err)))
        return cli_fail_in(CMD, &err, &dir);
    if (curves)
        return 0;
    return run_rows(&spot, method);
}
