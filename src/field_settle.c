/* A long direct simulation of a smooth field (shimmy_field_settle): CVODE (BDF, dense, the
 * field's analytic Jacobian) from u0 over t_settle, then a measurement of the motion it
 * settled on by CVODE's root finding.
 *
 * The measurement runs in two stretches. First the level of the crossings: the mean of the
 * component is not known, so its extrema over a few swings (roots of its rate) give the
 * midway level c. Then the cycles: upward crossings of u_c = c (g_0) mark where each cycle
 * starts, and the roots of every rate f_i (g_1+i) are the exact extrema of u_i, located by
 * CVODE's root finder to its precision rather than read off samples. A window of t_settle
 * without a crossing ends the measurement: the motion decayed or does not oscillate. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "shimmy.h"
#include "sundials_check.h"

#define SETTLE_MAX_STEPS 10000000L /* steps within one CVode call */
#define SETTLE_PROBE_EXTREMA 6     /* extrema of u_c (3 swings) that set the crossing level */
#define SETTLE_PERIODIC_DRIFT 1e-6 /* below it the last two cycles repeat */
#define SETTLE_FLAT 1e-12          /* a swing below this times (1 + |c|) has decayed */

enum { NMAX = SHIMMY_FIELD_MAX };

/* Least and greatest value of each state over a stretch. */
typedef struct {
    double lo[NMAX], hi[NMAX];
} span;

/* The cycles measured so far: the current one's extrema, the last two closed ones. */
typedef struct {
    int started, count; /* a crossing seen; cycles closed */
    double t_start;     /* the current cycle's first crossing */
    span cur, last, prev;
    double period_last, period_prev;
} tally;

typedef struct {
    shimmy_field *field;
    const double *par;
    int n, comp;
    int crossing;   /* 0: g_0 held at 1 while the level is probed; 1: g_0 = u_c - level */
    double level;
    int failed;     /* a field call inside CVODE failed: the first such message is in e */
    double t_fail;
    shimmy_error e;
    char cv_msg[256]; /* CVODE's last error message */
    double J[NMAX * NMAX], du[NMAX];
    SUNContext ctx;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *mem;
} settle_run;

void shimmy_settle_options_default(shimmy_settle_options *opt)
{
    opt->t_settle = 60;
    opt->cycles = 4;
    opt->rtol = 1e-10;
    opt->atol = 1e-12;
    opt->component = 0;
}

/* ============================================================================ callbacks */

/* Keep CVODE's error messages for ours instead of its printing them. */
static void capture(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)module;
    (void)function;
    settle_run *r = user;
    if (code < 0 && msg)
        snprintf(r->cv_msg, sizeof r->cv_msg, "%s", msg);
}

/* A failed field call stops CVODE (unrecoverable); the first failure's message is kept. */
static int field_failed(settle_run *r, double t)
{
    if (!r->failed) {
        r->failed = 1;
        r->t_fail = t;
    }
    return -1;
}

static int settle_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    settle_run *r = user;
    shimmy_error e;
    if (shimmy_field_rates(r->field, N_VGetArrayPointer(y), r->par, N_VGetArrayPointer(ydot),
                           &e)) {
        if (!r->failed)
            r->e = e;
        return field_failed(r, t);
    }
    return 0;
}

static int settle_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void *user,
                      N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    settle_run *r = user;
    shimmy_error e;
    if (shimmy_field_jacobian(r->field, N_VGetArrayPointer(y), r->par, r->J, &e)) {
        if (!r->failed)
            r->e = e;
        return field_failed(r, t);
    }
    for (int i = 0; i < r->n; i++)
        for (int j = 0; j < r->n; j++)
            SM_ELEMENT_D(Jac, i, j) = r->J[i * r->n + j];
    return 0;
}

/* g_0: the upward crossings of the level; g_1+i = f_i(u), zero at each extremum of u_i. */
static int settle_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user)
{
    settle_run *r = user;
    const double *u = N_VGetArrayPointer(y);
    shimmy_error e;
    if (shimmy_field_rates(r->field, u, r->par, r->du, &e)) {
        if (!r->failed)
            r->e = e;
        return field_failed(r, t);
    }
    g[0] = r->crossing ? u[r->comp] - r->level : 1.0;
    for (int i = 0; i < r->n; i++)
        g[1 + i] = r->du[i];
    return 0;
}

/* ============================================================================ integrator */

/* A SUNDIALS call's flag as our error, saying which call failed and where. */
static int cv_check(const settle_run *r, int flag, const char *call, double t, shimmy_error *err)
{
    if (flag >= 0)
        return SHIMMY_OK;
    return shimmy_error_set(err, SHIMMY_ESOLVER, "settle: %s failed at t = %.9g s (flag %d)%s%s",
                            call, t, flag, r->cv_msg[0] ? ": " : "", r->cv_msg);
}

static void run_free(settle_run *r)
{
    if (r->mem)
        CVodeFree(&r->mem);
    if (r->LS)
        SUNLinSolFree(r->LS);
    if (r->A)
        SUNMatDestroy(r->A);
    if (r->y)
        N_VDestroy(r->y);
    if (r->ctx)
        SUNContext_Free(&r->ctx);
}

/* A context of the call's own and an integrator at t = 0, u0; no root functions yet. */
static int run_create(settle_run *r, const double *u0, const shimmy_settle_options *opt,
                      shimmy_error *err)
{
    if (SUNContext_Create(NULL, &r->ctx) != 0) {
        r->ctx = NULL;
        return shimmy_error_set(err, SHIMMY_ENOMEM, "settle: SUNContext_Create failed");
    }
    r->y = N_VNew_Serial(r->n, r->ctx);
    r->A = SUNDenseMatrix(r->n, r->n, r->ctx);
    r->mem = CVodeCreate(CV_BDF, r->ctx);
    if (r->y && r->A)
        r->LS = SUNLinSol_Dense(r->y, r->A, r->ctx);
    if (!r->y || !r->A || !r->mem || !r->LS)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "settle: out of memory creating CVODE");
    memcpy(N_VGetArrayPointer(r->y), u0, (size_t)r->n * sizeof *u0);
    int rc = cv_check(r, CVodeSetErrHandlerFn(r->mem, capture, r), "CVodeSetErrHandlerFn", 0,
                      err);
    if (!rc)
        rc = cv_check(r, CVodeInit(r->mem, settle_rhs, 0.0, r->y), "CVodeInit", 0, err);
    if (!rc)
        rc = cv_check(r, CVodeSStolerances(r->mem, opt->rtol, opt->atol), "CVodeSStolerances",
                      0, err);
    if (!rc)
        rc = cv_check(r, CVodeSetUserData(r->mem, r), "CVodeSetUserData", 0, err);
    if (!rc)
        rc = cv_check(r, CVodeSetLinearSolver(r->mem, r->LS, r->A), "CVodeSetLinearSolver", 0,
                      err);
    if (!rc)
        rc = cv_check(r, CVodeSetJacFn(r->mem, settle_jac), "CVodeSetJacFn", 0, err);
    if (!rc)
        rc = cv_check(r, CVodeSetMaxNumSteps(r->mem, SETTLE_MAX_STEPS), "CVodeSetMaxNumSteps", 0,
                      err);
    return rc;
}

/* The root functions, set where the settling ended: g_0 only counts upward crossings. CVODE
 * reads its root functions' first values on its first step only, so it starts afresh there
 * (from the state at t itself: the stop time was a step's end). */
static int roots_start(settle_run *r, double t, shimmy_error *err)
{
    int dir[1 + NMAX] = {1};
    int rc = cv_check(r, CVodeReInit(r->mem, t, r->y), "CVodeReInit", t, err);
    if (!rc)
        rc = cv_check(r, CVodeRootInit(r->mem, 1 + r->n, settle_roots), "CVodeRootInit", t, err);
    if (!rc)
        rc = cv_check(r, CVodeSetRootDirection(r->mem, dir), "CVodeSetRootDirection", t, err);
    return rc;
}

/* One CVode call to tout, as its stop time; *root (if not NULL) tells whether it stopped at a
 * root, and roots[] which functions had one. SUNDIALS 6.4 keeps a stop time once reached (a
 * later call would return there at once): each call sets its own. */
static int advance(settle_run *r, double tout, const char *what, double *t, int *root,
                   int *roots, shimmy_error *err)
{
    double t0 = *t, tn = *t;
    int flag = cv_check(r, CVodeGetCurrentTime(r->mem, &tn), "CVodeGetCurrentTime", *t, err);
    if (!flag && tout > tn)
        flag = cv_check(r, CVodeSetStopTime(r->mem, tout), "CVodeSetStopTime", *t, err);
    if (flag)
        return flag;
    flag = CVode(r->mem, tout, r->y, t, CV_NORMAL);
    if (flag < 0) {
        tn = t0;
        CVodeGetCurrentTime(r->mem, &tn);
        if (r->failed)
            return shimmy_error_set(err, SHIMMY_ESOLVER,
                                    "settle: the field failed at t = %.9g s while %s: %s",
                                    r->t_fail, what, r->e.message);
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "settle: CVode failed at t = %.9g s while %s (flag %d)%s%s", tn,
                                what, flag, r->cv_msg[0] ? ": " : "", r->cv_msg);
    }
    if (root)
        *root = flag == CV_ROOT_RETURN;
    if (flag == CV_ROOT_RETURN)
        return cv_check(r, CVodeGetRootInfo(r->mem, roots), "CVodeGetRootInfo", *t, err);
    return SHIMMY_OK;
}

/* ============================================================================ measurement */

static void span_reset(span *s, const double *u, int n)
{
    for (int i = 0; i < n; i++)
        s->lo[i] = s->hi[i] = u[i];
}

/* Every point of the orbit counts: at a root of f_i, u_i is the extremum itself. */
static void span_add(span *s, const double *u, int n)
{
    for (int i = 0; i < n; i++) {
        s->lo[i] = fmin(s->lo[i], u[i]);
        s->hi[i] = fmax(s->hi[i], u[i]);
    }
}

/* The level of the crossings, midway between the extrema of u_c over a few swings after the
 * settling; w gets every state's extrema over that stretch, *swing u_c's (-1: fewer than two
 * extrema within t_settle). */
static int probe_level(settle_run *r, const shimmy_settle_options *opt, double *t, span *w,
                       double *swing, shimmy_error *err)
{
    const double *u = N_VGetArrayPointer(r->y);
    double lo = INFINITY, hi = -INFINITY, deadline = *t + opt->t_settle;
    int seen = 0, root = 1, roots[1 + NMAX];
    span_reset(w, u, r->n);
    while (seen < SETTLE_PROBE_EXTREMA && root) {
        int rc = advance(r, deadline, "probing the level of the crossings", t, &root, roots, err);
        if (rc)
            return rc;
        span_add(w, u, r->n);
        if (root && roots[1 + r->comp]) {
            seen++;
            lo = fmin(lo, u[r->comp]);
            hi = fmax(hi, u[r->comp]);
        }
    }
    r->level = seen >= 2 ? 0.5 * (lo + hi) : u[r->comp];
    *swing = seen >= 2 ? hi - lo : -1;
    return SHIMMY_OK;
}

/* An upward crossing at t: it closes the current cycle (if one was open) and opens the next. */
static void tally_crossing(tally *k, double t, const double *u, int n)
{
    if (k->started) {
        k->prev = k->last;
        k->last = k->cur;
        k->period_prev = k->period_last;
        k->period_last = t - k->t_start;
        k->count++;
    }
    k->started = 1;
    k->t_start = t;
    span_reset(&k->cur, u, n);
}

/* Cycles until opt->cycles are closed; *flat = 1 when a window of t_settle passed without a
 * crossing (k->cur then spans that window). */
static int measure_cycles(settle_run *r, const shimmy_settle_options *opt, double *t, tally *k,
                          int *flat, shimmy_error *err)
{
    const double *u = N_VGetArrayPointer(r->y);
    int root = 0, roots[1 + NMAX];
    double t_event = *t;
    memset(k, 0, sizeof *k);
    span_reset(&k->cur, u, r->n);
    r->crossing = 1;
    *flat = 0;
    while (k->count < opt->cycles) {
        int rc = advance(r, t_event + opt->t_settle, "measuring the cycles", t, &root, roots,
                         err);
        if (rc)
            return rc;
        span_add(&k->cur, u, r->n);
        if (!root) {
            *flat = 1;
            return SHIMMY_OK;
        }
        if (roots[0]) {
            t_event = *t;
            tally_crossing(k, *t, u, r->n);
        }
    }
    return SHIMMY_OK;
}

/* ============================================================================ output */

static void settled_clear(shimmy_settled *out)
{
    out->periodic = 0;
    out->period = out->drift = out->t_end = NAN;
    for (int i = 0; i < NMAX; i++)
        out->minimum[i] = out->maximum[i] = out->amplitude[i] = out->u_end[i] = NAN;
}

/* Extrema and amplitudes of s, the end point; not periodic until shown to be. */
static void output_span(shimmy_settled *out, const span *s, const settle_run *r, double t)
{
    const double *u = N_VGetArrayPointer(r->y);
    settled_clear(out);
    for (int i = 0; i < r->n; i++) {
        out->minimum[i] = s->lo[i];
        out->maximum[i] = s->hi[i];
        out->amplitude[i] = 0.5 * (s->hi[i] - s->lo[i]);
        out->u_end[i] = u[i];
    }
    out->t_end = t;
}

/* The last cycle, with the drift from the one before it. */
static void output_cycles(shimmy_settled *out, const tally *k, const settle_run *r, double t)
{
    output_span(out, &k->last, r, t);
    out->period = k->period_last;
    double scale = 0;
    for (int i = 0; i < r->n; i++)
        scale = fmax(scale, out->amplitude[i]);
    double drift = fabs(k->period_last - k->period_prev) / k->period_last;
    for (int i = 0; i < r->n; i++) {
        double a_prev = 0.5 * (k->prev.hi[i] - k->prev.lo[i]), a = out->amplitude[i];
        /* a state that hardly moves is measured against the largest swing, not its own */
        double ref = fmax(fabs(a), fmax(SETTLE_FLAT * scale, 1e-300));
        drift = fmax(drift, fabs(a - a_prev) / ref);
    }
    out->drift = drift;
    double swing = k->last.hi[r->comp] - k->last.lo[r->comp];
    out->periodic = drift < SETTLE_PERIODIC_DRIFT && swing >= SETTLE_FLAT * (1 + fabs(r->level));
}

/* ============================================================================ settle */

static int settle_check(shimmy_field *field, const double *par, const double *u0,
                        const shimmy_settle_options *opt, shimmy_settled *out, shimmy_error *err)
{
    if (!field || !par || !u0 || !out)
        return shimmy_error_set(err, SHIMMY_EINVAL, "settle: field, par, u0 and out are needed");
    int n = shimmy_field_dimension(field);
    if (!(opt->t_settle > 0 && isfinite(opt->t_settle)))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "settle: t_settle must be a finite time > 0 s (got %g)",
                                opt->t_settle);
    if (opt->cycles < 2)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "settle: cycles must be at least 2, for the drift (got %d)",
                                opt->cycles);
    if (!(opt->rtol > 0 && opt->rtol < 1))
        return shimmy_error_set(err, SHIMMY_EINVAL, "settle: rtol must be in (0, 1) (got %g)",
                                opt->rtol);
    if (!(opt->atol > 0 && isfinite(opt->atol)))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "settle: atol must be a finite number > 0 (got %g)", opt->atol);
    if (opt->component < 0 || opt->component >= n)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "settle: component must be a state index in 0..%d (got %d)",
                                n - 1, opt->component);
    for (int i = 0; i < n; i++)
        if (!isfinite(u0[i])) {
            const char *name = shimmy_field_state_name(field, i);
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "settle: u0[%d] (%s) must be finite (got %g)", i,
                                    name ? name : "?", u0[i]);
        }
    /* par outside its key's range, or laws that do not hold at u0: the field's own message */
    double du[NMAX];
    return shimmy_field_rates(field, u0, par, du, err);
}

int shimmy_field_settle(shimmy_field *field, const double par[2], const double *u0,
                        const shimmy_settle_options *opt, shimmy_settled *out, shimmy_error *err)
{
    shimmy_settle_options defaults;
    if (!opt) {
        shimmy_settle_options_default(&defaults);
        opt = &defaults;
    }
    if (out)
        settled_clear(out);
    int rc = settle_check(field, par, u0, opt, out, err);
    if (rc)
        return rc;
    settle_run r;
    memset(&r, 0, sizeof r);
    r.field = field;
    r.par = par;
    r.n = shimmy_field_dimension(field);
    r.comp = opt->component;
    double t = 0, swing = -1;
    span w;
    tally k;
    int flat = 0;
    rc = run_create(&r, u0, opt, err);
    if (!rc)
        rc = advance(&r, opt->t_settle, "settling", &t, NULL, NULL, err);
    if (!rc)
        rc = roots_start(&r, t, err);
    if (!rc)
        rc = probe_level(&r, opt, &t, &w, &swing, err);
    int moving = !rc && swing >= SETTLE_FLAT * (1 + fabs(r.level));
    if (!rc && !moving)
        output_span(out, &w, &r, t); /* decayed, or no swing within t_settle */
    if (moving)
        rc = measure_cycles(&r, opt, &t, &k, &flat, err);
    if (moving && !rc && flat)
        output_span(out, &k.cur, &r, t); /* stopped oscillating: the last window's extrema */
    else if (moving && !rc)
        output_cycles(out, &k, &r, t);
    run_free(&r);
    if (rc)
        settled_clear(out);
    return rc;
}
