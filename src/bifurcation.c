/* Bifurcation analysis by continuation with AUTO-07p (docs/bifurcation.md): the equilibria
 * along p1, the cycles from each Hopf point, the Hopf and fold points in (p1, p2). Each run of
 * AUTO is a run of shimmy-auto in its own directory under the analysis's private one. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "bifurcation_internal.h"
#include "io_internal.h"

#ifndef SHIMMY_AUTO_PROGRAM_INSTALL
#define SHIMMY_AUTO_PROGRAM_INSTALL ""
#endif
#ifndef SHIMMY_AUTO_PROGRAM_FROM_BIN /* from an installed program's directory */
#define SHIMMY_AUTO_PROGRAM_FROM_BIN "../lib/shimmy/shimmy-auto"
#endif

static const char auto_anchor = 0; /* an object of this library, to find where it lies */

const char *shimmy_auto_program(void)
{
    static _Thread_local char found[PATH_MAX];
    /* an install's LIBDIR/shimmy/, a build tree's top, or a program's ../LIBDIR/shimmy/; made
     * absolute: the program runs in another directory */
    const char *rel[3] = {"shimmy/shimmy-auto", "shimmy-auto", SHIMMY_AUTO_PROGRAM_FROM_BIN};
    return io_companion(&auto_anchor, "SHIMMY_AUTO_PROGRAM", rel, SHIMMY_AUTO_PROGRAM_INSTALL,
                        X_OK, 1, found, sizeof found);
}

static const char *const kind_names[] = {"equilibria", "cycles", "hopf_curve", "fold_curve"};

const char *shimmy_branch_kind_name(int kind)
{
    return kind >= 1 && kind <= 4 ? kind_names[kind - 1] : NULL;
}

const char *shimmy_point_type_name(int type)
{
    static const struct {
        int code;
        const char *name;
    } names[] = {{0, ""},     {4, ""},     {1, "BP"},   {2, "LP"},   {3, "HB"},   {-4, "UZ"},
                 {5, "LP"},   {6, "BP"},   {7, "PD"},   {8, "TR"},   {9, "EP"},   {-9, "MX"},
                 {-21, "BT"}, {-31, "BT"}, {-22, "CP"}, {-32, "GH"}, {-13, "ZH"}, {-23, "ZH"},
                 {-33, "ZH"}, {-55, "R1"}, {-76, "R2"}, {-86, "R2"}, {-87, "R3"}, {-88, "R4"}};
    for (size_t i = 0; i < sizeof names / sizeof *names; i++)
        if (names[i].code == type)
            return names[i].name;
    return "??";
}

void shimmy_bif_options_default(shimmy_bif_options *o)
{
    memset(o, 0, sizeof *o);
    o->model = -1;
    o->cycles = 1;
    o->max_hopf = 4;
    o->ntst = 40, o->ncol = 4, o->nmx = 400, o->itmx = 15, o->itnw = 7, o->nwtn = 3, o->iad = 3;
    o->ds = 1e-3, o->dsmin = 1e-7, o->dsmax = 5e-2;
    o->epsl = 1e-9, o->epsu = 1e-9, o->epss = 1e-7;
    o->max_period = 1e3;
    o->timeout = 600;
}

int shimmy_bif_options_set(shimmy_bif_options *o, const char *assignment, shimmy_error *err)
{
    static const char *const ints[] = {"NTST", "NCOL", "NMX", "ITMX", "ITNW", "NWTN", "IAD"};
    static const char *const reals[] = {"DS", "DSMIN", "DSMAX", "EPSL", "EPSU", "EPSS"};
    int *ip[] = {&o->ntst, &o->ncol, &o->nmx, &o->itmx, &o->itnw, &o->nwtn, &o->iad};
    double *rp[] = {&o->ds, &o->dsmin, &o->dsmax, &o->epsl, &o->epsu, &o->epss};
    static const int lo[] = {2, 2, 2, 1, 1, 1, 0}, hi[] = {10000, 7, 1000000, 100, 100, 100, 10};
    const char *eq = strchr(assignment, '=');
    char name[16], *end;
    size_t len = eq ? (size_t)(eq - assignment) : 0;
    if (!eq || len == 0 || len >= sizeof name)
        return shimmy_error_set(err, SHIMMY_EINVAL, "AUTO constant '%s': expected NAME=VALUE",
                                assignment);
    memcpy(name, assignment, len);
    name[len] = 0;
    double v = strtod(eq + 1, &end);
    int number = end != eq + 1 && *end == 0 && isfinite(v);
    for (int i = 0; i < 7; i++)
        if (strcmp(name, ints[i]) == 0) {
            if (!number || v != floor(v) || v < lo[i] || v > hi[i])
                return shimmy_error_set(err, SHIMMY_EINVAL, "AUTO constant %s = '%s': expected "
                                        "a whole number in %d..%d", name, eq + 1, lo[i], hi[i]);
            *ip[i] = (int)v;
            return SHIMMY_OK;
        }
    for (int i = 0; i < 6; i++)
        if (strcmp(name, reals[i]) == 0) {
            if (!number || !(v > 0) || (i < 3 && v > 1))
                return shimmy_error_set(err, SHIMMY_EINVAL, "AUTO constant %s = '%s': expected "
                                        "a number > 0%s", name, eq + 1,
                                        i < 3 ? " and <= 1 (a fraction of p1's range)" : "");
            *rp[i] = v;
            return SHIMMY_OK;
        }
    return shimmy_error_set(err, SHIMMY_EINVAL, "AUTO constant '%s': expected one of NTST, NCOL, "
                            "NMX, ITMX, ITNW, NWTN, IAD, DS, DSMIN, DSMAX, EPSL, EPSU, EPSS",
                            name);
}

int bif_options_check(const shimmy_bif_options *o, shimmy_error *err)
{
    /* each constant as its text through the setter: one place holds the ranges */
    const char *names[] = {"NTST", "NCOL", "NMX", "ITMX", "ITNW", "NWTN", "IAD",
                           "DS", "DSMIN", "DSMAX", "EPSL", "EPSU", "EPSS"};
    const double values[] = {o->ntst, o->ncol, o->nmx, o->itmx, o->itnw, o->nwtn, o->iad,
                             o->ds, o->dsmin, o->dsmax, o->epsl, o->epsu, o->epss};
    shimmy_bif_options scratch = *o;
    for (int i = 0; i < 13; i++) {
        char text[64];
        snprintf(text, sizeof text, "%s=%.17g", names[i], values[i]);
        int rc = shimmy_bif_options_set(&scratch, text, err);
        if (rc)
            return rc;
    }
    return SHIMMY_OK;
}

void shimmy_bifurcation_free(shimmy_bifurcation *res)
{
    free(res->points);
    free(res->branches);
    free(res->grid_p1);
    free(res->grid_p2);
    free(res->grid_max_real);
    memset(res, 0, sizeof *res);
}
