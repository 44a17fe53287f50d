/* shimmy-auto: AUTO-07p's equations file for shimmy's fields. AUTO's main program (the
 * Debian package's objects) calls these functions; shimmy's analysis writes the constants
 * (fort.2), the problem (problem.ini: configuration, overrides, model, parameters, start) and
 * runs this program in its private directory (docs/bifurcation.md). */
#include <auto_f2c.h>

#include "shimmy.h"

enum { MAX_SETS = 256 };

/* What problem.ini gives. */
typedef struct {
    char config[4096], model[32], param[2][64];
    char *sets[MAX_SETS];
    int nsets, has_config;
    double start[2], origin[2], span[2];
} problem;

static shimmy_field *field;
/* AUTO continues s in 0..1 for each parameter, p = origin + span s: its steps are then
 * fractions of the ranges whatever the units (a speed in m/s, a load in N) */
static double field_s[2], field_origin[2], field_span[2] = {1, 1};
static int failures;

static int problem_key(problem *p, const char *name, const char *value)
{
    if (strcmp(name, "config") == 0) {
        snprintf(p->config, sizeof p->config, "%s", value);
        p->has_config = *value != 0;
    } else if (strcmp(name, "set") == 0) {
        if (p->nsets == MAX_SETS)
            return 0;
        p->sets[p->nsets++] = strdup(value);
    } else if (strcmp(name, "model") == 0) {
        snprintf(p->model, sizeof p->model, "%s", value);
    } else if (strcmp(name, "param1") == 0 || strcmp(name, "param2") == 0) {
        snprintf(p->param[name[5] - '1'], sizeof p->param[0], "%s", value);
    } else if (strcmp(name, "start1") == 0 || strcmp(name, "start2") == 0) {
        p->start[name[5] - '1'] = strtod(value, NULL);
    } else if (strcmp(name, "origin1") == 0 || strcmp(name, "origin2") == 0) {
        p->origin[name[6] - '1'] = strtod(value, NULL);
    } else if (strcmp(name, "span1") == 0 || strcmp(name, "span2") == 0) {
        p->span[name[4] - '1'] = strtod(value, NULL);
    } else {
        return 0;
    }
    return 1;
}

/* problem.ini: "name = value" lines, of any length (a path, a table's override). */
static int read_problem(problem *p)
{
    FILE *f = fopen("problem.ini", "r");
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    int ok = f != NULL;
    while (ok && (n = getline(&line, &cap, f)) > 0) {
        line[strcspn(line, "\n")] = 0;
        char *eq = strstr(line, " = ");
        if (!eq)
            continue;
        *eq = 0;
        ok = problem_key(p, line, eq + 3);
    }
    free(line);
    if (f)
        fclose(f);
    return ok;
}

/* The field of problem.ini, made once; the program ends with a message if it cannot be. */
static shimmy_field *the_field(void)
{
    if (field)
        return field;
    problem p;
    memset(&p, 0, sizeof p);
    shimmy_config cfg;
    shimmy_error err = {0};
    int model = 0, rc = !read_problem(&p) ? shimmy_error_set(&err, SHIMMY_EIO, "problem.ini: "
                                                             "cannot be read")
                                          : SHIMMY_OK;
    if (!rc)
        rc = p.has_config ? shimmy_config_load(p.config, 0, &cfg, &err)
                          : shimmy_config_rg1(&cfg, &err);
    if (!rc && p.nsets)
        rc = shimmy_config_set_all(&cfg, (const char *const *)p.sets, p.nsets, &err);
    if (!rc)
        rc = shimmy_field_model_parse(p.model, &model, &err);
    if (!rc)
        rc = shimmy_field_make(&cfg, model, p.param[0], p.param[1][0] ? p.param[1] : NULL,
                               &field, &err);
    for (int i = 0; i < p.nsets; i++)
        free(p.sets[i]);
    if (rc) {
        fprintf(stderr, "shimmy-auto: %s\n", err.message);
        exit(2);
    }
    for (int k = 0; k < 2; k++) {
        field_origin[k] = p.origin[k];
        field_span[k] = p.span[k] != 0 ? p.span[k] : 1;
        field_s[k] = (p.start[k] - field_origin[k]) / field_span[k];
    }
    return field;
}

static int func(integer ndim, const doublereal *u, const integer *icp, const doublereal *par,
                integer ijac, doublereal *f, doublereal *dfdu, doublereal *dfdp)
{
    shimmy_field *fl = the_field();
    shimmy_error err;
    double p2[2] = {field_origin[0] + field_span[0] * par[0],
                    field_origin[1] + field_span[1] * par[1]};
    if (shimmy_field_rates(fl, u, p2, f, &err) != SHIMMY_OK) {
        /* AUTO's Newton then fails and it halves its step: say why, a few times */
        if (failures++ < 5)
            fprintf(stderr, "shimmy-auto: %s\n", err.message);
        for (int i = 0; i < ndim; i++)
            f[i] = NAN;
    }
    return 0;
}

static int stpnt(integer ndim, doublereal t, doublereal *u, doublereal *par)
{
    shimmy_field *fl = the_field();
    shimmy_error err;
    par[0] = field_s[0];
    par[1] = field_s[1];
    double p2[2] = {field_origin[0] + field_span[0] * par[0],
                    field_origin[1] + field_span[1] * par[1]};
    if (shimmy_field_dimension(fl) != ndim ||
        shimmy_field_equilibrium(fl, p2, u, &err) != SHIMMY_OK) {
        fprintf(stderr, "shimmy-auto: %s\n", shimmy_field_dimension(fl) != ndim
                                                 ? "NDIM is not the field's dimension"
                                                 : err.message);
        exit(2);
    }
    return 0;
}

static int bcnd(integer ndim, const doublereal *par, const integer *icp, integer nbc,
                const doublereal *u0, const doublereal *u1, integer ijac, doublereal *f,
                doublereal *dbc)
{
    return 0;
}

static int icnd(integer ndim, const doublereal *par, const integer *icp, integer nint,
                const doublereal *u, const doublereal *uold, const doublereal *udot,
                const doublereal *upold, integer ijac, doublereal *fi, doublereal *dint)
{
    return 0;
}

static int fopt(integer ndim, const doublereal *u, const integer *icp, const doublereal *par,
                integer ijac, doublereal *fs, doublereal *dfdu, doublereal *dfdp)
{
    return 0;
}

static int pvls(integer ndim, const doublereal *u, doublereal *par)
{
    return 0;
}
