/* Continuation with AUTO-07p (src/bifurcation*.c, docs/bifurcation.md), checked against closed
 * forms (the Hopf normal form), the eigenvalues of shimmy stability and of the fields, long
 * direct simulations (CVODE), AUTO's own mesh refinement, and the failures it must report. */
#define _GNU_SOURCE
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bifurcation_internal.h"
#include "check.h"
#include "shimmy.h"

static const char *source_dir(void)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    return d ? d : ".";
}

static void example(char *path, size_t size, const char *name)
{
    snprintf(path, size, "%s/examples/%s", source_dir(), name);
}

/* A configuration text in a temporary file (the analysis takes a path). */
static void write_config(char *path, size_t size, const char *text)
{
    snprintf(path, size, "/tmp/shimmy-test-bif-XXXXXX");
    int fd = mkstemp(path);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    CHECK(f != NULL, "temporary config");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static int run(const char *config, const char *const *sets, int nsets, shimmy_bif_options *o,
               shimmy_bifurcation *r)
{
    shimmy_error err = {0};
    int rc = shimmy_bifurcation_run(config, sets, nsets, o, r, &err);
    CHECK(rc == SHIMMY_OK, "analysis of %s over %s: %s", config ? config : "RG-1", o->param[0],
          err.message);
    return rc;
}

static void options(shimmy_bif_options *o, int model, const char *p1, double a, double b)
{
    shimmy_bif_options_default(o);
    o->model = model;
    snprintf(o->param[0], sizeof o->param[0], "%s", p1);
    o->start[0] = a;
    o->stop[0] = b;
}

/* The points of a kind and type (type 99: any), up to max; their count. */
static int find(const shimmy_bifurcation *r, int kind, int type, const shimmy_bif_point **out,
                int max)
{
    int k = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        const shimmy_bif_point *p = &r->points[i];
        if (r->branches[p->branch].kind == kind && (type == 99 || p->type == type) && k < max)
            out[k++] = p;
    }
    return k;
}

/* ---------------------------------------------------------------------------------------- */
/* The collocation polynomials: the mean and extrema of a known orbit                      */

static void test_orbit_measure(void)
{
    /* u0 = 0.3 + 0.7 cos(2 pi t), u1 = sin(2 pi t)^3 on 7 intervals of 4 + 1 points: the
     * extrema fall inside intervals, away from the stored points */
    enum { NTST = 7, NCOL = 4, NTPL = NTST * NCOL + 1 };
    double rows[NTPL * 3], mean[2], amp[2];
    for (int j = 0; j < NTPL; j++) {
        double t = (double)j / (NTPL - 1), s = sin(2 * M_PI * t);
        rows[3 * j] = t;
        rows[3 * j + 1] = 0.3 + 0.7 * cos(2 * M_PI * (t - 0.05));
        rows[3 * j + 2] = s * s * s;
    }
    orbit_measure(rows, NTPL, 2, NTST, NCOL, mean, amp);
    /* the polynomials interpolate to O(h^5): 1/7 of the period is coarse, so 1e-3 */
    CHECK_NEAR(mean[0], 0.3, 1e-3, "mean of the cosine");
    CHECK_NEAR(amp[0], 0.7, 1e-3, "amplitude of the cosine");
    CHECK_NEAR(mean[1], 0.0, 1e-3, "mean of sin^3");
    CHECK_NEAR(amp[1], 1.0, 1e-3, "amplitude of sin^3");
    /* the stored points alone miss the peak by more */
    double best = -1;
    for (int j = 0; j < NTPL; j++)
        best = fmax(best, rows[3 * j + 1]);
    CHECK(fabs(amp[0] - 0.7) < fabs((best - (0.3 - 0.7)) / 2 - 0.7),
          "the polynomial's extreme beats the stored points' (%.3g)", best);
    /* a mesh that is not AUTO's: NaN, not a guess */
    orbit_measure(rows, NTPL - 1, 2, NTST, NCOL, mean, amp);
    CHECK(isnan(mean[0]) && isnan(amp[1]), "a wrong mesh gives NaN");
}

/* ---------------------------------------------------------------------------------------- */
/* The Hopf normal form: r' = mu r + a r^3 + b r^5, theta' = omega                          */

static void test_supercritical(void)
{
    char path[64];
    write_config(path, sizeof path, "[normal_form]\nmu = -1\nomega = 2\n");
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", -1, 1);
    const double at[4] = {0.01, 0.04, 0.25, 0.64};
    o.nat = 4;
    memcpy(o.at, at, sizeof at);
    shimmy_bifurcation r;
    if (run(path, NULL, 0, &o, &r))
        return;
    const shimmy_bif_point *p[16];
    int nh = find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_HB, p, 16);
    CHECK(nh == 1, "%d Hopf points", nh);
    if (nh == 1) {
        CHECK(fabs(p[0]->par[0]) < 1e-9, "Hopf at mu = %.3g", p[0]->par[0]);
        CHECK_NEAR(p[0]->period, M_PI, 1e-9, "period at the Hopf point: 2 pi / omega");
    }
    int nu = find(&r, SHIMMY_BRANCH_CYCLES, SHIMMY_POINT_UZ, p, 16);
    CHECK(nu == 4, "%d cycle points at the asked mu", nu);
    for (int k = 0; k < nu; k++) {
        double mu = p[k]->par[0], rad = sqrt(mu);
        CHECK(fabs(mu - at[k]) < 1e-7, "UZ at %.17g", mu); /* located to EPSS */
        /* the square-root law and the period, to 1e-5 */
        CHECK(fabs(p[k]->amplitude[0] - rad) < 1e-5 * rad, "amplitude of x at mu %g: %.9g vs "
              "sqrt(mu) %.9g", mu, p[k]->amplitude[0], rad);
        CHECK(fabs(p[k]->amplitude[1] - rad) < 1e-5 * rad, "amplitude of y at mu %g", mu);
        CHECK(fabs(p[k]->period - M_PI) < 1e-5 * M_PI, "period at mu %g: %.9g", mu,
              p[k]->period);
        CHECK(p[k]->stable == 1, "the cycle at mu %g is stable", mu);
        /* Floquet: one multiplier 1, the other exp(-2 mu T) (r' linearised: -2 mu) */
        double m0 = p[k]->multiplier_re[0], m1 = p[k]->multiplier_re[1];
        double want = exp(-2 * mu * M_PI), got = fabs(m0 - 1) < fabs(m1 - 1) ? m1 : m0;
        CHECK(fabs(fmax(m0, m1) - 1) < 1e-4 || fabs(want - 1) < 1e-4, "trivial multiplier");
        CHECK(fabs(got - want) < 2e-4 + 1e-4 * want, "multiplier %.6g vs exp(-2 mu T) %.6g", got,
              want);
    }
    /* the steady state: stable below mu = 0, unstable above, eigenvalues mu +- i omega */
    const shimmy_bif_point *e[512];
    int ne = find(&r, SHIMMY_BRANCH_EQUILIBRIA, 99, e, 512), wrong = 0;
    for (int k = 0; k < ne; k++) {
        double mu = e[k]->par[0];
        if (fabs(mu) > 1e-6 && e[k]->stable != (mu < 0))
            wrong++;
        if (fabs(e[k]->multiplier_re[0] - mu) > 1e-9 || fabs(fabs(e[k]->multiplier_im[0]) - 2) >
                                                             1e-9)
            wrong++;
    }
    CHECK(ne > 10 && wrong == 0, "%d of %d steady states with a wrong stability or eigenvalue",
          wrong, ne);
    shimmy_bifurcation_free(&r);
    remove(path);
}

static void test_subcritical(void)
{
    char path[64];
    write_config(path, sizeof path, "[normal_form]\nmu = -0.5\ncubic = 1\nquintic = -1\n");
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", -0.5, 0.45);
    o.nat = 2;
    o.at[0] = -0.1, o.at[1] = 0.1;
    shimmy_bifurcation r;
    if (run(path, NULL, 0, &o, &r))
        return;
    const shimmy_bif_point *p[16];
    /* the fold of cycles at mu = -1/4, r^2 = 1/2 */
    int nl = find(&r, SHIMMY_BRANCH_CYCLES, SHIMMY_POINT_LPC, p, 16);
    CHECK(nl == 1, "%d folds of cycles", nl);
    if (nl == 1) {
        CHECK(fabs(p[0]->par[0] + 0.25) < 1e-6, "fold at mu = %.9g, closed form -1/4",
              p[0]->par[0]);
        /* AUTO locates the fold in mu, flat along the branch there: the located point's
         * amplitude converges as the square root of EPSS */
        CHECK(fabs(p[0]->amplitude[0] - sqrt(0.5)) < 1e-5, "fold amplitude %.9g vs sqrt(1/2)",
              p[0]->amplitude[0]);
    }
    /* mu = -0.1: the inner (unstable) and outer (stable) cycles; mu = 0.1: the outer only */
    int nu = find(&r, SHIMMY_BRANCH_CYCLES, SHIMMY_POINT_UZ, p, 16), seen = 0;
    for (int k = 0; k < nu; k++) {
        double mu = p[k]->par[0], a = p[k]->amplitude[0];
        double outer = sqrt((1 + sqrt(1 + 4 * mu)) / 2), inner = sqrt((1 - sqrt(1 + 4 * mu)) / 2);
        int is_outer = fabs(a - outer) < 1e-5 * outer, is_inner = mu < 0 &&
                                                               fabs(a - inner) < 1e-5 * inner;
        CHECK(is_outer || is_inner, "cycle at mu %g of amplitude %.9g: closed forms %.9g, %.9g",
              mu, a, outer, inner);
        CHECK(p[k]->stable == is_outer, "cycle at mu %g, amplitude %.6g: stable %d", mu, a,
              p[k]->stable);
        seen |= (is_outer ? 1 : 2) << (mu > 0 ? 2 : 0);
    }
    CHECK((seen & 7) == 7, "the inner and outer cycles at -0.1 and the outer at 0.1 (%d)", seen);
    shimmy_bifurcation_free(&r);

    /* the unstable cycle, confirmed by simulations that leave it: outward to the stable one,
     * inward to rest */
    shimmy_config cfg;
    shimmy_error err;
    shimmy_field *f = NULL;
    if (shimmy_config_load(path, 0, &cfg, &err) ||
        shimmy_field_make(&cfg, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", NULL, &f, &err)) {
        CHECK(0, "field: %s", err.message);
        remove(path);
        return;
    }
    double mu = -0.1, inner = sqrt((1 - sqrt(1 + 4 * mu)) / 2);
    double outer = sqrt((1 + sqrt(1 + 4 * mu)) / 2), par[2] = {mu, 0};
    shimmy_settle_options so;
    shimmy_settle_options_default(&so);
    so.t_settle = 200;
    shimmy_settled s;
    double out[2] = {inner * 1.001, 0}, in[2] = {inner * 0.999, 0};
    CHECK(shimmy_field_settle(f, par, out, &so, &s, &err) == SHIMMY_OK && s.periodic &&
              fabs(s.amplitude[0] - outer) < 1e-6, "just outside the unstable cycle: on to "
              "%.9g (outer %.9g)", s.amplitude[0], outer);
    CHECK(shimmy_field_settle(f, par, in, &so, &s, &err) == SHIMMY_OK && !s.periodic &&
              s.amplitude[0] < 1e-6, "just inside it: to rest (%.3g)", s.amplitude[0]);
    shimmy_field_delete(f);
    remove(path);
}

/* ---------------------------------------------------------------------------------------- */
/* Hopf points against shimmy stability's critical speeds (eigenvalues of A(V))             */

static void test_hopf_against_stability(const char *name, const char *const *sets, int nsets,
                                        double v0, double v1)
{
    char path[1024];
    example(path, sizeof path, name);
    shimmy_config cfg;
    shimmy_error err;
    shimmy_stability st;
    if (shimmy_config_load(path, 0, &cfg, &err) ||
        (nsets && shimmy_config_set_all(&cfg, sets, nsets, &err)) ||
        shimmy_stability_analyse(&cfg, v0, v1, 300, &st, &err)) {
        CHECK(0, "%s: %s", name, err.message);
        return;
    }
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_CLASSICAL, "run.speed", v0, v1);
    o.cycles = 0;
    shimmy_bifurcation r;
    if (run(path, sets, nsets, &o, &r)) {
        shimmy_stability_free(&st);
        return;
    }
    const shimmy_bif_point *p[16];
    int nh = find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_HB, p, 16), nc = 0;
    for (int k = 0; k < st.ncritical; k++)
        nc += st.critical[k].frequency_hz > 0; /* a real root crossing is no Hopf point */
    CHECK(nh == nc && nh > 0, "%s: %d Hopf points, %d oscillating crossings", name, nh, nc);
    for (int k = 0, j = 0; k < st.ncritical && j < nh; k++) {
        const shimmy_critical *c = &st.critical[k];
        if (!(c->frequency_hz > 0))
            continue;
        double V = p[j]->par[0];
        CHECK(fabs(V - c->speed) < 1e-6 * c->speed, "%s: Hopf at %.12g m/s, critical speed "
              "%.12g (relative %.2g)", name, V, c->speed, fabs(V - c->speed) / c->speed);
        CHECK(fabs(1 / p[j]->period - c->frequency_hz) < 1e-6 * c->frequency_hz,
              "%s: frequency %.9g Hz vs %.9g", name, 1 / p[j]->period, c->frequency_hz);
        j++;
    }
    shimmy_bifurcation_free(&r);
    shimmy_stability_free(&st);
}

/* Nose gear: Hopf points against a bisection of the largest real part of the eigenvalues. */
static void test_nosegear_hopf(void)
{
    char path[1024];
    example(path, sizeof path, "nosegear.ini");
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100);
    o.cycles = 0;
    shimmy_bifurcation r;
    if (run(path, NULL, 0, &o, &r))
        return;
    const shimmy_bif_point *p[16];
    int nh = find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_HB, p, 16);
    CHECK(nh == 2, "nose gear: %d Hopf points", nh);
    shimmy_config cfg;
    shimmy_error err;
    shimmy_field *f = NULL;
    if (shimmy_config_load(path, 0, &cfg, &err) ||
        shimmy_field_make(&cfg, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", NULL, &f, &err)) {
        CHECK(0, "%s", err.message);
        shimmy_bifurcation_free(&r);
        return;
    }
    for (int k = 0; k < nh; k++) {
        double lo = p[k]->par[0] - 0.5, hi = p[k]->par[0] + 0.5, u[5] = {0}, re[5], im[5];
        double par[2] = {lo, 0};
        shimmy_field_eigen(f, u, par, re, im, &err);
        double slo = re[0];
        for (int it = 0; it < 80; it++) {
            par[0] = (lo + hi) / 2;
            shimmy_field_eigen(f, u, par, re, im, &err);
            if ((re[0] > 0) == (slo > 0))
                lo = par[0];
            else
                hi = par[0];
        }
        double V = (lo + hi) / 2;
        CHECK(fabs(p[k]->par[0] - V) < 1e-6 * V, "nose gear: Hopf at %.12g vs eigenvalues "
              "%.12g", p[k]->par[0], V);
    }
    shimmy_field_delete(f);
    shimmy_bifurcation_free(&r);
}

/* ---------------------------------------------------------------------------------------- */
/* Stable cycles against long direct simulations; convergence in AUTO's mesh               */

/* The cycle of branch kind at p1 = at: the UZ point on the first cycle branch. */
static int cycle_at(const char *config, int model, const char *p1, double a, double b,
                    double at, int ntst, int ncol, const char *const *sets, int nsets,
                    shimmy_bif_point *out)
{
    shimmy_bif_options o;
    options(&o, model, p1, a, b);
    o.nat = 1, o.at[0] = at, o.ntst = ntst, o.ncol = ncol, o.max_hopf = 1;
    shimmy_bifurcation r;
    if (run(config, sets, nsets, &o, &r))
        return -1;
    const shimmy_bif_point *p[8];
    int n = find(&r, SHIMMY_BRANCH_CYCLES, SHIMMY_POINT_UZ, p, 8);
    if (n > 0)
        *out = *p[0];
    shimmy_bifurcation_free(&r);
    CHECK(n >= 1, "%s: a cycle at %g", config, at);
    return n >= 1 ? 0 : -1;
}

static void against_simulation(const char *what, const char *config, int model, const char *p1,
                               double a, double b, double at, const char *const *sets, int nsets,
                               double t_settle)
{
    shimmy_bif_point c;
    if (cycle_at(config, model, p1, a, b, at, 40, 4, sets, nsets, &c))
        return;
    CHECK(c.stable == 1, "%s: the cycle at %g is stable", what, at);
    shimmy_config cfg;
    shimmy_error err;
    shimmy_field *f = NULL;
    if (shimmy_config_load(config, 0, &cfg, &err) ||
        (nsets && shimmy_config_set_all(&cfg, sets, nsets, &err)) ||
        shimmy_field_make(&cfg, model, p1, NULL, &f, &err)) {
        CHECK(0, "%s: %s", what, err.message);
        return;
    }
    int n = shimmy_field_dimension(f);
    double par[2] = {at, 0}, u0[SHIMMY_FIELD_MAX];
    for (int i = 0; i < n; i++) /* from the orbit's mean, pushed off in the first state */
        u0[i] = c.state[i] + (i == 0 ? 0.5 * c.amplitude[0] : 0);
    shimmy_settle_options so;
    shimmy_settle_options_default(&so);
    so.t_settle = t_settle;
    shimmy_settled s;
    int rc = shimmy_field_settle(f, par, u0, &so, &s, &err);
    CHECK(rc == SHIMMY_OK && s.periodic, "%s: the simulation settles on a cycle: %s (drift %.2g)",
          what, rc ? err.message : "", s.drift);
    if (rc == SHIMMY_OK) {
        CHECK(fabs(s.period - c.period) < 1e-4 * c.period, "%s: period %.9g, AUTO %.9g", what,
              s.period, c.period);
        for (int i = 0; i < n; i++)
            CHECK(fabs(s.amplitude[i] - c.amplitude[i]) < 1e-4 * c.amplitude[i],
                  "%s: amplitude of state %d: simulated %.9g, AUTO %.9g (relative %.2g)", what,
                  i, s.amplitude[i], c.amplitude[i],
                  fabs(s.amplitude[i] - c.amplitude[i]) / c.amplitude[i]);
    }
    shimmy_field_delete(f);
}

static void test_mesh_convergence(void)
{
    char path[1024];
    example(path, sizeof path, "nosegear.ini");
    const int ntst[4] = {10, 20, 40, 80};
    double amp[4] = {0}, per[4] = {0};
    for (int k = 0; k < 4; k++) {
        shimmy_bif_point c;
        if (cycle_at(path, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100, 30, ntst[k], 4,
                     NULL, 0, &c))
            return;
        amp[k] = c.amplitude[0];
        per[k] = c.period;
    }
    double d1 = fabs(amp[1] - amp[0]), d2 = fabs(amp[2] - amp[1]), d3 = fabs(amp[3] - amp[2]);
    CHECK(d2 < d1 && d3 < d2 + 1e-12 * amp[3], "NTST 10..80: amplitude changes %.3g, %.3g, %.3g "
          "fall", d1, d2, d3);
    CHECK(d3 < 1e-7 * amp[3], "NTST 40 to 80: amplitude within %.2g", d3 / amp[3]);
    CHECK(fabs(per[3] - per[2]) < 1e-8 * per[3], "NTST 40 to 80: period within %.2g",
          fabs(per[3] - per[2]) / per[3]);
    /* and in the collocation degree */
    shimmy_bif_point c3, c5;
    if (cycle_at(path, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100, 30, 40, 3, NULL, 0,
                 &c3) ||
        cycle_at(path, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100, 30, 40, 5, NULL, 0,
                 &c5))
        return;
    CHECK(fabs(c5.amplitude[0] - amp[3]) <= fabs(c3.amplitude[0] - amp[3]) + 1e-12,
          "NCOL 5 closer to the fine mesh than NCOL 3 (%.3g vs %.3g)",
          fabs(c5.amplitude[0] - amp[3]), fabs(c3.amplitude[0] - amp[3]));
}

/* ---------------------------------------------------------------------------------------- */
/* The friction gear: steady rolling along the speed                                        */

static void test_friction(void)
{
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_FRICTION, "run.speed", 20, 100);
    o.nat = 1, o.at[0] = 70;
    shimmy_bifurcation r;
    if (run(NULL, NULL, 0, &o, &r))
        return;
    const shimmy_bif_point *p[8];
    CHECK(find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_HB, p, 8) == 0, "RG-1 rolls without a "
          "Hopf point over 20..100 m/s");
    CHECK(r.nbranches == 1 && r.branches[0].ended, "one branch, to its end");
    const shimmy_bif_point *e[1024];
    int ne = find(&r, SHIMMY_BRANCH_EQUILIBRIA, 99, e, 1024), unstable = 0;
    for (int k = 0; k < ne; k++)
        unstable += e[k]->stable != 1;
    CHECK(ne > 5 && unstable == 0, "%d of %d steady states unstable", unstable, ne);
    /* the steady state AUTO continued to 70 m/s is the one Newton finds there */
    shimmy_config cfg;
    shimmy_error err;
    shimmy_field *f = NULL;
    int n = find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_UZ, p, 8);
    CHECK(n == 1, "a point at 70 m/s");
    if (n == 1 && shimmy_config_rg1(&cfg, &err) == SHIMMY_OK &&
        shimmy_field_make(&cfg, SHIMMY_FIELD_FRICTION, "run.speed", NULL, &f, &err) == SHIMMY_OK) {
        double par[2] = {70, 0}, u[7];
        CHECK(shimmy_field_equilibrium(f, par, u, &err) == SHIMMY_OK, "%s", err.message);
        for (int i = 0; i < 7; i++)
            CHECK(fabs(u[i] - p[0]->state[i]) < 1e-7 * (1 + fabs(u[i])),
                  "state %s: Newton %.12g, AUTO %.12g", r.state_names[i], u[i], p[0]->state[i]);
        CHECK_NEAR(p[0]->state[6], 70 / cfg.gear.R, 1e-3 * 70 / cfg.gear.R, "rolling: V / R");
    }
    shimmy_field_delete(f);
    shimmy_bifurcation_free(&r);
}

/* ---------------------------------------------------------------------------------------- */
/* Failures: reported with the value reached, never silent                                 */

static void test_failures(void)
{
    char path[1024];
    example(path, sizeof path, "nosegear.ini");
    shimmy_bif_options o;
    shimmy_bifurcation r;
    shimmy_error err = {0};
    /* a branch that runs out of steps says so, with where it stopped */
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100);
    o.nmx = 5, o.cycles = 0;
    if (run(path, NULL, 0, &o, &r) == SHIMMY_OK) {
        const shimmy_bif_branch *b = &r.branches[0];
        CHECK(!b->ended && strstr(b->message, "NMX = 5") && strstr(b->message, "nosegear.speed"),
              "early stop: '%s'", b->message);
        shimmy_bifurcation_free(&r);
    }
    /* a step that lands on the Hopf point: AUTO labels nothing, the branch says so */
    char nf[64];
    write_config(nf, sizeof nf, "[normal_form]\nmu = -0.5\n");
    options(&o, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", -0.5, 0.5);
    o.nat = 2, o.at[0] = -0.1, o.at[1] = 0.1, o.cycles = 0;
    if (run(nf, NULL, 0, &o, &r) == SHIMMY_OK) {
        const shimmy_bif_point *p[4];
        const shimmy_bif_branch *b = &r.branches[0];
        if (find(&r, SHIMMY_BRANCH_EQUILIBRIA, SHIMMY_POINT_HB, p, 4) == 0)
            CHECK(!b->ended && strstr(b->message, "without a Hopf point"), "unlabelled "
                  "crossing said: '%s'", b->message);
        else
            CHECK(b->ended && !b->message[0], "a labelled Hopf point and no message");
        shimmy_bifurcation_free(&r);
    }
    remove(nf);
    /* no program, no time, bad options: errors with messages, the result empty */
    setenv("SHIMMY_AUTO_PROGRAM", "/nonexistent/shimmy-auto", 1);
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100);
    int rc = shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err);
    CHECK(rc != SHIMMY_OK && err.message[0] && r.npoints == 0, "no program: %d '%s'", rc,
          err.message);
    unsetenv("SHIMMY_AUTO_PROGRAM");
    o.timeout = 1e-3;
    rc = shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err);
    CHECK(rc == SHIMMY_EINTERRUPTED && strstr(err.message, "time limit"), "timeout: %d '%s'", rc,
          err.message);
    const char *bad[][2] = {{"nosegear.nothing", "nothing"}, {"gear.c_x", "does not depend"},
                            {"", "no parameter"}};
    for (int k = 0; k < 3; k++) {
        options(&o, SHIMMY_FIELD_NOSEGEAR, bad[k][0], 1, 2);
        rc = shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err);
        CHECK(rc == SHIMMY_EINVAL && strstr(err.message, bad[k][1]), "%s: %d '%s'", bad[k][0],
              rc, err.message);
    }
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 3, 3);
    CHECK(shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err) == SHIMMY_EINVAL, "empty range");
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 1, 50);
    snprintf(o.param[1], sizeof o.param[1], "nosegear.vertical_load");
    o.start[1] = 1e3, o.stop[1] = 2e3; /* the file's 60 kN is outside */
    rc = shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err);
    CHECK(rc == SHIMMY_EINVAL && strstr(err.message, "within its bounds"), "p2 outside: '%s'",
          err.message);
    options(&o, -1, "run.speed", 1, 50);
    rc = shimmy_bifurcation_run(NULL, NULL, 0, &o, &r, &err);
    CHECK(rc == SHIMMY_EINVAL && strstr(err.message, "--model"), "RG-1 is ambiguous: '%s'",
          err.message);
    /* constants set in the struct directly are held to the same ranges */
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 1, 50);
    o.ntst = 1;
    rc = shimmy_bifurcation_run(path, NULL, 0, &o, &r, &err);
    CHECK(rc == SHIMMY_EINVAL && strstr(err.message, "NTST"), "NTST = 1 in the struct: '%s'",
          err.message);
    /* AUTO's constants: their names and ranges */
    shimmy_bif_options_default(&o);
    CHECK(shimmy_bif_options_set(&o, "NTST=60", &err) == SHIMMY_OK && o.ntst == 60, "NTST");
    CHECK(shimmy_bif_options_set(&o, "DSMAX=0.1", &err) == SHIMMY_OK && o.dsmax == 0.1, "DSMAX");
    const char *refused[] = {"NTST=1", "NTST=2.5", "NCOL=9", "DS=0", "DS=2", "EPSL=-1", "FOO=1",
                             "NTST", "=3", "NMX=x"};
    for (int k = 0; k < 10; k++)
        CHECK(shimmy_bif_options_set(&o, refused[k], &err) == SHIMMY_EINVAL && err.message[0],
              "%s refused", refused[k]);
}

/* Two analyses at once (threads): each runs AUTO in its own directory, the results agree. */
typedef struct {
    const char *path;
    shimmy_bifurcation r;
    int rc;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    shimmy_bif_options o;
    options(&o, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5, 100);
    shimmy_error err;
    j->rc = shimmy_bifurcation_run(j->path, NULL, 0, &o, &j->r, &err);
    return NULL;
}

static void test_parallel(void)
{
    char path[1024];
    example(path, sizeof path, "nosegear.ini");
    job jobs[2] = {{path, {0}, -1}, {path, {0}, -1}};
    pthread_t t[2];
    for (int k = 0; k < 2; k++)
        pthread_create(&t[k], NULL, run_job, &jobs[k]);
    for (int k = 0; k < 2; k++)
        pthread_join(t[k], NULL);
    CHECK(jobs[0].rc == SHIMMY_OK && jobs[1].rc == SHIMMY_OK, "both ran");
    if (jobs[0].rc == SHIMMY_OK && jobs[1].rc == SHIMMY_OK) {
        int same = jobs[0].r.npoints == jobs[1].r.npoints;
        for (size_t i = 0; same && i < jobs[0].r.npoints; i++)
            same = !memcmp(jobs[0].r.points[i].par, jobs[1].r.points[i].par, sizeof(double) * 2) &&
                   !memcmp(jobs[0].r.points[i].amplitude, jobs[1].r.points[i].amplitude,
                           sizeof(double) * SHIMMY_FIELD_MAX);
        CHECK(same, "the two analyses agree to the bit");
    }
    for (int k = 0; k < 2; k++)
        shimmy_bifurcation_free(&jobs[k].r);
}

int main(void)
{
    test_orbit_measure();
    test_supercritical();
    test_subcritical();
    test_hopf_against_stability("somieski.ini", NULL, 0, 1, 100);
    const char *keldysh[] = {"tyre.model=keldysh", "tyre.twist_coefficient=30"};
    test_hopf_against_stability("somieski.ini", keldysh, 2, 1, 100);
    test_nosegear_hopf();
    char nose[1024], som[1024];
    example(nose, sizeof nose, "nosegear.ini");
    example(som, sizeof som, "somieski.ini");
    against_simulation("nose gear at 30 m/s", nose, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", 0.5,
                       100, 30, NULL, 0, 120);
    const char *sat[] = {"tyre.side_force_limit=44000"};
    against_simulation("Somieski saturated at 50 m/s", som, SHIMMY_FIELD_CLASSICAL, "run.speed", 1,
                       100, 50, sat, 1, 20);
    test_mesh_convergence();
    test_friction();
    test_failures();
    test_parallel();
    return check_report("test_bifurcation");
}
