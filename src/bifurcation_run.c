/* The analysis's runs of AUTO, one after the other, and the result they make. */
#define _GNU_SOURCE /* realpath */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "bifurcation_internal.h"

typedef struct {
    const shimmy_bif_options *opt;
    const char *program, *config_path;
    const char *const *sets;
    int nsets;
    shimmy_field *field;
    int n;
    double p2;               /* p2's value on the branches along p1 (NaN without p2) */
    double origin[2], span[2]; /* AUTO's parameters s: p = origin + span s */
    double range;            /* |stop - start| of p1 */
    char dir[4096];          /* the analysis's private directory */
    shimmy_bifurcation *res;
    size_t point_cap, branch_cap;
    int runs, total;
} analysis;

static int write_problem(const analysis *a, const char *dir, shimmy_error *err)
{
    char path[4400], real[PATH_MAX] = "";
    /* the program runs elsewhere: the configuration by its absolute path ("": RG-1) */
    if (a->config_path && !realpath(a->config_path, real))
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", a->config_path, strerror(errno));
    snprintf(path, sizeof path, "%s/problem.ini", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", path, strerror(errno));
    fprintf(f, "config = %s\n", real);
    for (int i = 0; i < a->nsets; i++)
        fprintf(f, "set = %s\n", a->sets[i]);
    fprintf(f, "model = %s\nparam1 = %s\nparam2 = %s\nstart1 = %.17g\nstart2 = %.17g\n",
            shimmy_field_model_name(a->res->model), a->res->param[0], a->res->param[1],
            a->opt->start[0], isnan(a->p2) ? 0.0 : a->p2);
    fprintf(f, "origin1 = %.17g\nspan1 = %.17g\norigin2 = %.17g\nspan2 = %.17g\n", a->origin[0],
            a->span[0], a->origin[1], a->span[1]);
    if (fclose(f) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", path, strerror(errno));
    return SHIMMY_OK;
}

static shimmy_bif_point *add_point(analysis *a)
{
    shimmy_bifurcation *res = a->res;
    if (res->npoints == a->point_cap) {
        size_t c = a->point_cap ? 2 * a->point_cap : 256;
        shimmy_bif_point *p = realloc(res->points, c * sizeof *p);
        if (!p)
            return NULL;
        res->points = p;
        a->point_cap = c;
    }
    shimmy_bif_point *q = &res->points[res->npoints++];
    memset(q, 0, sizeof *q);
    return q;
}

static shimmy_bif_branch *add_branch(analysis *a)
{
    shimmy_bifurcation *res = a->res;
    if (res->nbranches == a->branch_cap) {
        size_t c = a->branch_cap ? 2 * a->branch_cap : 16;
        shimmy_bif_branch *b = realloc(res->branches, c * sizeof *b);
        if (!b)
            return NULL;
        res->branches = b;
        a->branch_cap = c;
    }
    shimmy_bif_branch *b = &res->branches[res->nbranches++];
    memset(b, 0, sizeof *b);
    return b;
}

/* The period of the pair of eigenvalues nearest the imaginary axis (a Hopf point's). */
static double hopf_period(const double *re, const double *im, int n)
{
    int best = -1;
    for (int i = 0; i < n; i++)
        if (im[i] > 0 && (best < 0 || fabs(re[i]) < fabs(re[best])))
            best = i;
    return best < 0 ? NAN : 2 * M_PI / im[best];
}

/* A point of AUTO's into the result: equilibria get their eigenvalues here. */
static int take_point(analysis *a, int kind, int branch, const auto_point *q, shimmy_error *err)
{
    shimmy_bif_point *p = add_point(a);
    if (!p)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    const int n = a->n;
    p->branch = branch;
    p->label = q->label;
    p->type = q->type == 4 ? SHIMMY_POINT_REGULAR : q->type;
    p->stable = kind <= SHIMMY_BRANCH_CYCLES ? q->stable : -1;
    p->par[0] = a->origin[0] + a->span[0] * q->par[0];
    p->par[1] = kind <= SHIMMY_BRANCH_CYCLES ? a->p2 : a->origin[1] + a->span[1] * q->par[1];
    p->norm = q->norm;
    p->period = kind == SHIMMY_BRANCH_CYCLES ? q->period : NAN;
    for (int i = 0; i < SHIMMY_FIELD_MAX; i++) {
        p->state[i] = i < n && q->has_solution ? q->mean[i] : NAN;
        p->amplitude[i] = i < n && kind == SHIMMY_BRANCH_CYCLES ? q->amplitude[i] : 0;
        p->multiplier_re[i] = i < n && kind == SHIMMY_BRANCH_CYCLES ? q->mult_re[i] : NAN;
        p->multiplier_im[i] = i < n && kind == SHIMMY_BRANCH_CYCLES ? q->mult_im[i] : NAN;
    }
    if (q->has_solution && kind != SHIMMY_BRANCH_CYCLES) {
        double par[2] = {p->par[0], isnan(p->par[1]) ? 0 : p->par[1]};
        int rc = shimmy_field_eigen(a->field, q->u, par, p->multiplier_re, p->multiplier_im, err);
        if (rc)
            return rc;
        if (p->type == SHIMMY_POINT_HB || kind == SHIMMY_BRANCH_HOPF)
            p->period = hopf_period(p->multiplier_re, p->multiplier_im, n);
    }
    return SHIMMY_OK;
}

/* Why a branch stopped, from its last point and the program's exit. */
static void branch_end(const analysis *a, const auto_run *r, const auto_result *ar,
                       shimmy_bif_branch *b)
{
    const shimmy_bifurcation *res = a->res;
    b->ended = 0;
    if (ar->n == 0) {
        snprintf(b->message, sizeof b->message, "AUTO computed no point (exit status %d): "
                 "%.180s", ar->exit_status, ar->log_tail[0] ? ar->log_tail : "no message");
        return;
    }
    const auto_point *last = &ar->p[ar->n - 1];
    double p1 = last->par[0], lo = fmin(r->rl0, r->rl1), hi = fmax(r->rl0, r->rl1);
    double s = p1, tol = 1e-9 * (hi - lo);
    if (last->type == SHIMMY_POINT_MX)
        snprintf(b->message, sizeof b->message, "no convergence at %s = %.9g (AUTO's MX)",
                 res->param[0], p1);
    else if (ar->exit_status != 0)
        snprintf(b->message, sizeof b->message, "AUTO stopped at %s = %.9g (exit status %d): "
                 "%.120s", res->param[0], p1, ar->exit_status, ar->log_tail);
    else if (last->type == SHIMMY_POINT_UZ || s < lo + tol || s > hi - tol)
        b->ended = 1; /* a bound of p1, p2 or the period */
    else if ((int)ar->n >= a->opt->nmx)
        snprintf(b->message, sizeof b->message, "stopped after NMX = %d steps at %s = %.9g: "
                 "raise NMX or DSMAX", a->opt->nmx, res->param[0], p1);
    else
        b->ended = 1; /* AUTO's own end: the branch closed or returned to its start */
}

/* A cycle branch that shrinks back to zero amplitude has reached another Hopf point; AUTO
 * would go on through it, along the same orbits again (amplitude "negative"): end it at the
 * smallest orbit it passed there, a local minimum below 5 % of the largest. */
static double relative_amplitude(int n, const auto_point *q, const double *scale)
{
    double a = 0;
    for (int i = 0; i < n; i++)
        if (scale[i] > 0)
            a = fmax(a, fabs(q->amplitude[i]) / scale[i]);
    return a;
}

static void end_at_hopf(int n, auto_result *ar)
{
    double scale[SHIMMY_FIELD_MAX] = {0}, grown = 0;
    for (size_t k = 0; k < ar->n; k++)
        for (int i = 0; i < n; i++)
            scale[i] = fmax(scale[i], fabs(ar->p[k].amplitude[i]));
    for (size_t k = 1; k + 1 < ar->n; k++) {
        double a = relative_amplitude(n, &ar->p[k], scale);
        if (grown > 0.1 && a < 0.05 && a < relative_amplitude(n, &ar->p[k - 1], scale) &&
            (a < 1e-6 || a <= relative_amplitude(n, &ar->p[k + 1], scale))) {
            ar->n = k + 1;
            ar->p[k].type = SHIMMY_POINT_EP;
            return;
        }
        grown = fmax(grown, a);
    }
}

/* Unstable eigenvalues of a steady state (from its own eigenvalues, not AUTO's). */
static int unstable_count(const shimmy_bif_point *p, int n)
{
    int k = 0;
    for (int i = 0; i < n; i++)
        k += p->multiplier_re[i] > 0;
    return k;
}

/* A pair of eigenvalues that crosses between two steady states with no HB in between: AUTO
 * stepped onto the point (its test function vanished there) and did not label it. Said in the
 * branch's message, not left silent. */
static void missed_hopf(const analysis *a, shimmy_bif_branch *b)
{
    const shimmy_bif_point *p = a->res->points + b->first;
    for (size_t k = 1; k < b->count; k++) {
        int hb = p[k].type == SHIMMY_POINT_HB || p[k - 1].type == SHIMMY_POINT_HB;
        int d = abs(unstable_count(&p[k], a->n) - unstable_count(&p[k - 1], a->n));
        if (!hb && d == 2 && !b->message[0]) {
            snprintf(b->message, sizeof b->message, "a pair of eigenvalues crosses the "
                     "imaginary axis between %s = %.9g and %.9g without a Hopf point from AUTO "
                     "(a step landed on it): give another range or DS", a->res->param[0],
                     p[k - 1].par[0], p[k].par[0]);
            b->ended = 0;
        }
    }
}

/* One run of AUTO in a->dir/name, restarted from the fort.8 of run `from` if given. */
static int run_branch(analysis *a, const char *name, const char *from, const auto_run *r,
                      int kind, int from_point, shimmy_error *err)
{
    char dir[4200], path[4300], src[4300];
    snprintf(dir, sizeof dir, "%s/%s", a->dir, name);
    if (mkdir(dir, 0700) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: %s", dir, strerror(errno));
    int rc = write_problem(a, dir, err);
    if (!rc && from) {
        snprintf(src, sizeof src, "%s/%s/fort.8", a->dir, from);
        snprintf(path, sizeof path, "%s/fort.3", dir);
        rc = auto_copy_file(src, path, err);
    }
    if (!rc)
        rc = auto_write_constants(dir, r, a->opt, err);
    auto_result ar;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!rc)
        rc = auto_execute(a->program, dir, a->n, a->opt->timeout, &ar, err);
    if (rc)
        return rc;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    a->res->auto_seconds += (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    shimmy_bif_branch *b = add_branch(a);
    if (!b) {
        auto_result_free(&ar);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    }
    b->kind = kind;
    b->from_point = from_point;
    b->first = a->res->npoints;
    int index = (int)a->res->nbranches - 1;
    if (kind == SHIMMY_BRANCH_CYCLES)
        end_at_hopf(a->n, &ar);
    for (size_t i = 0; !rc && i < ar.n; i++)
        rc = take_point(a, kind, index, &ar.p[i], err);
    b = &a->res->branches[index];
    b->count = a->res->npoints - b->first;
    branch_end(a, r, &ar, b);
    if (kind == SHIMMY_BRANCH_EQUILIBRIA)
        missed_hopf(a, b);
    auto_result_free(&ar);
    a->runs++;
    if (!rc && a->opt->progress && a->opt->progress(a->opt->progress_user, a->runs, a->total))
        rc = shimmy_error_set(err, SHIMMY_EINTERRUPTED, "bifurcation analysis interrupted");
    return rc;
}

static int check_options(const shimmy_bif_options *o, shimmy_error *err)
{
    if (!o->param[0][0])
        return shimmy_error_set(err, SHIMMY_EINVAL, "no parameter: expected --param "
                                "SECTION.KEY=START:STOP");
    if (!isfinite(o->start[0]) || !isfinite(o->stop[0]) || o->start[0] == o->stop[0])
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s from %g to %g: expected two different "
                                "finite ends", o->param[0], o->start[0], o->stop[0]);
    if (o->param[1][0] && !(isfinite(o->start[1]) && isfinite(o->stop[1]) &&
                            o->start[1] < o->stop[1]))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s bounds %g..%g: expected LO < HI, both "
                                "finite", o->param[1], o->start[1], o->stop[1]);
    if (o->nat < 0 || o->nat > 8)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%d points of p1: expected at most 8",
                                o->nat);
    for (int i = 0; i < o->nat; i++)
        if (!isfinite(o->at[i]))
            return shimmy_error_set(err, SHIMMY_EINVAL, "point %d of p1 %g: expected a finite "
                                    "value", i, o->at[i]);
    int rc = bif_options_check(o, err);
    if (rc)
        return rc;
    if (!(o->timeout > 0) || !(o->max_period > 0) || o->max_hopf < 0)
        return shimmy_error_set(err, SHIMMY_EINVAL, "timeout %g s, max_period %g s, max_hopf %d: "
                                "expected positive limits", o->timeout, o->max_period,
                                o->max_hopf);
    return SHIMMY_OK;
}

/* The configuration and its field, checked at the start of p1 before AUTO is run. */
static int prepare(analysis *a, shimmy_error *err)
{
    const shimmy_bif_options *o = a->opt;
    shimmy_bifurcation *res = a->res;
    shimmy_config cfg;
    int rc = a->config_path ? shimmy_config_load(a->config_path, 0, &cfg, err)
                            : shimmy_config_rg1(&cfg, err);
    if (!rc && a->nsets)
        rc = shimmy_config_set_all(&cfg, a->sets, a->nsets, err);
    res->model = o->model;
    if (!rc && o->model < 0)
        rc = shimmy_field_model_infer(&cfg, &res->model, err);
    if (!rc)
        rc = shimmy_field_make(&cfg, res->model, o->param[0], o->param[1][0] ? o->param[1] : NULL,
                               &a->field, err);
    if (rc)
        return rc;
    a->n = res->n = shimmy_field_dimension(a->field);
    for (int i = 0; i < a->n; i++)
        snprintf(res->state_names[i], sizeof res->state_names[i], "%s",
                 shimmy_field_state_name(a->field, i));
    snprintf(res->param[0], sizeof res->param[0], "%s", o->param[0]);
    snprintf(res->param[1], sizeof res->param[1], "%s", o->param[1]);
    for (int k = 0; k < 2; k++)
        res->range[k][0] = o->start[k], res->range[k][1] = o->stop[k];
    double par[2], u[SHIMMY_FIELD_MAX];
    shimmy_field_parameters(a->field, par);
    a->p2 = o->param[1][0] ? par[1] : NAN;
    if (o->param[1][0] && !(par[1] >= o->start[1] && par[1] <= o->stop[1]))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s = %g in the configuration: expected it "
                                "within its bounds %g..%g (the curves start there)", o->param[1],
                                par[1], o->start[1], o->stop[1]);
    par[0] = o->start[0];
    shimmy_error inner = {0};
    rc = shimmy_field_equilibrium(a->field, par, u, &inner);
    if (rc)
        return shimmy_error_set(err, rc, "at the start %s = %g: %s", o->param[0], o->start[0],
                                inner.message);
    return SHIMMY_OK;
}

/* The runs that start from the special points of the equilibria (branch 0). */
static int run_from_points(analysis *a, shimmy_error *err)
{
    const shimmy_bif_options *o = a->opt;
    int hopf = 0, rc = SHIMMY_OK;
    size_t neq = a->res->branches[0].count;
    for (size_t i = 0; !rc && i < neq; i++) {
        const shimmy_bif_point p = a->res->points[i];
        int hb = p.type == SHIMMY_POINT_HB, lp = p.type == SHIMMY_POINT_LP;
        if (!(hb || lp) || (hb && hopf >= o->max_hopf))
            continue;
        hopf += hb;
        char name[64];
        if (hb && o->cycles) {
            auto_run r = {a->n, 2, p.label, 1, 2, {1, 11, 0}, o->ds * a->range, o->start[0],
                          o->stop[0], NAN, NAN, o->max_period, 1};
            snprintf(name, sizeof name, "cycles_%zu", i);
            rc = run_branch(a, name, "eq", &r, SHIMMY_BRANCH_CYCLES, (int)i, err);
        }
        for (int dir = 0; !rc && o->param[1][0] && dir < 2; dir++) {
            auto_run r = {a->n, 1, p.label, 2, 2, {1, 2, 0}, (dir ? -1 : 1) * o->ds * a->range,
                          o->start[0], o->stop[0], 0, a->range, NAN, 0};
            snprintf(name, sizeof name, "%s_%zu_%d", hb ? "hopf" : "fold", i, dir);
            rc = run_branch(a, name, "eq", &r, hb ? SHIMMY_BRANCH_HOPF : SHIMMY_BRANCH_FOLD,
                            (int)i, err);
        }
    }
    return rc;
}

/* The steady state's stability over the plane of p1 and p2, for the two-parameter figure. */
static int stability_grid(analysis *a, shimmy_error *err)
{
    const shimmy_bif_options *o = a->opt;
    shimmy_bifurcation *res = a->res;
    const int n1 = 81, n2 = 61;
    res->grid_p1 = malloc(n1 * sizeof(double));
    res->grid_p2 = malloc(n2 * sizeof(double));
    res->grid_max_real = malloc((size_t)(n1 * n2) * sizeof(double));
    if (!res->grid_p1 || !res->grid_p2 || !res->grid_max_real)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    res->grid_n1 = n1, res->grid_n2 = n2;
    for (int i = 0; i < n1; i++)
        res->grid_p1[i] = o->start[0] + (o->stop[0] - o->start[0]) * i / (n1 - 1);
    for (int j = 0; j < n2; j++)
        res->grid_p2[j] = o->start[1] + (o->stop[1] - o->start[1]) * j / (n2 - 1);
    for (int i = 0; i < n1; i++)
        for (int j = 0; j < n2; j++) {
            double par[2] = {res->grid_p1[i], res->grid_p2[j]}, u[SHIMMY_FIELD_MAX];
            double re[SHIMMY_FIELD_MAX], im[SHIMMY_FIELD_MAX];
            shimmy_error e;
            int ok = shimmy_field_equilibrium(a->field, par, u, &e) == SHIMMY_OK &&
                     shimmy_field_eigen(a->field, u, par, re, im, &e) == SHIMMY_OK;
            res->grid_max_real[i * n2 + j] = ok ? re[0] : NAN;
        }
    return SHIMMY_OK;
}

int shimmy_bifurcation_run(const char *config_path, const char *const *sets, int nsets,
                           const shimmy_bif_options *opt, shimmy_bifurcation *out,
                           shimmy_error *err)
{
    memset(out, 0, sizeof *out);
    analysis a = {.opt = opt, .config_path = config_path, .sets = sets, .nsets = nsets,
                  .res = out};
    int rc = check_options(opt, err);
    if (!rc && (nsets < 0 || nsets > 256)) /* what problem.ini carries to the AUTO program */
        rc = shimmy_error_set(err, SHIMMY_EINVAL, "%d overrides: expected at most 256", nsets);
    char program[PATH_MAX];
    if (!rc && (a.program = shimmy_auto_program()) && realpath(a.program, program))
        a.program = program; /* it runs in another directory */
    if (!rc && !a.program)
        rc = shimmy_error_set(err, SHIMMY_EIO, "shimmy-auto (AUTO-07p's program with shimmy's "
                              "equations) not found: build it with shimmy, or give its path in "
                              "SHIMMY_AUTO_PROGRAM");
    if (!rc)
        rc = prepare(&a, err);
    if (!rc)
        rc = auto_make_dir(a.dir, sizeof a.dir, err);
    if (!rc) {
        /* p1 as it is; p2 scaled to p1's range, so that AUTO's steps weigh both alike */
        a.range = fabs(opt->stop[0] - opt->start[0]);
        a.origin[0] = 0, a.span[0] = 1;
        a.origin[1] = opt->param[1][0] ? opt->start[1] : 0;
        a.span[1] = opt->param[1][0] ? (opt->stop[1] - opt->start[1]) / a.range : 1;
        auto_run r = {a.n, 1, 0, 1, 1, {1, 0, 0},
                      (opt->stop[0] > opt->start[0] ? 1 : -1) * opt->ds * a.range, opt->start[0],
                      opt->stop[0], NAN, NAN, NAN, 1};
        a.total = 1;
        rc = run_branch(&a, "eq", NULL, &r, SHIMMY_BRANCH_EQUILIBRIA, -1, err);
    }
    if (!rc) {
        int special = 0;
        for (size_t i = 0; i < out->npoints; i++)
            special += out->points[i].type == SHIMMY_POINT_HB ||
                       out->points[i].type == SHIMMY_POINT_LP;
        a.total = 1 + special * ((opt->cycles ? 1 : 0) + (opt->param[1][0] ? 2 : 0));
        rc = run_from_points(&a, err);
    }
    if (!rc && opt->param[1][0])
        rc = stability_grid(&a, err);
    const char *keep = getenv("SHIMMY_AUTO_KEEP");
    if (a.dir[0] && !(keep && *keep && strcmp(keep, "0") != 0))
        auto_remove_dir(a.dir);
    shimmy_field_delete(a.field);
    if (rc)
        shimmy_bifurcation_free(out);
    return rc;
}
