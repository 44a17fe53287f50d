/* The long direct simulation of a field (src/field_settle.c) on the Hopf normal form, whose
 * cycles are known in closed form: in polar coordinates r' = mu r + a r^3 + b r^5,
 * theta' = omega, so a cycle is a circle of radius r* with mu + a r*^2 + b r*^4 = 0, period
 * 2 pi / omega, and x and y swing by r* either side of 0.
 *  - supercritical (a = -1, b = 0, mu > 0): the stable cycle r* = sqrt(mu), from outside and
 *    from inside, measured on either component;
 *  - subcritical (a = 1, b = -1, mu < 0): the outer, stable cycle r*^2 = (1 + sqrt(1 + 4 mu))/2
 *    from outside; from inside the unstable inner cycle the motion decays;
 *  - supercritical below the Hopf point (mu < 0), and the equilibrium itself: decay;
 *  - the options' defaults and their errors. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

static shimmy_field *normal_form(double mu, double cubic, double quintic)
{
    char text[256];
    snprintf(text, sizeof text, "[normal_form]\nmu = %.17g\nomega = 2\ncubic = %.17g\n"
             "quintic = %.17g\n", mu, cubic, quintic);
    shimmy_config cfg;
    shimmy_error err;
    int rc = shimmy_config_load_string(text, "nf", SHIMMY_NEED_NORMAL_FORM, &cfg, &err);
    CHECK(rc == 0, "load the normal form: %s", err.message);
    if (rc)
        return NULL;
    shimmy_field *field = NULL;
    rc = shimmy_field_make(&cfg, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", NULL, &field, &err);
    CHECK(rc == 0, "make the normal form's field: %s", err.message);
    return rc ? NULL : field;
}

/* Settle from radius r0 (at an angle, so that neither state starts at 0) at mu. */
static int settle(shimmy_field *field, double mu, double r0, double t_settle, int component,
                  shimmy_settled *out)
{
    shimmy_settle_options opt;
    shimmy_settle_options_default(&opt);
    opt.t_settle = t_settle;
    opt.component = component;
    double par[2] = {mu, 0}, u0[2] = {r0 * cos(0.3), r0 * sin(0.3)};
    shimmy_error err;
    int rc = shimmy_field_settle(field, par, u0, &opt, out, &err);
    CHECK(rc == 0, "settle at mu = %g from r = %g: %s", mu, r0, err.message);
    return rc;
}

/* A settled cycle of radius r_star and period pi: amplitudes, extrema, period, drift. */
static void check_cycle(const shimmy_settled *s, double r_star, double t_settle, const char *what)
{
    double e_amp = fmax(fabs(s->amplitude[0] - r_star), fabs(s->amplitude[1] - r_star)) / r_star;
    double e_period = fabs(s->period - M_PI) / M_PI;
    printf("%s: amplitude error %.3g, period error %.3g (relative), drift %.3g\n", what, e_amp,
           e_period, s->drift);
    CHECK(s->periodic == 1, "%s: periodic %d (drift %g)", what, s->periodic, s->drift);
    CHECK(s->drift < 1e-6, "%s: drift %g", what, s->drift);
    CHECK_NEAR(s->period, M_PI, 1e-8 * M_PI, what);
    for (int i = 0; i < 2; i++) {
        CHECK_NEAR(s->amplitude[i], r_star, 1e-8 * r_star, what);
        CHECK_NEAR(s->maximum[i], r_star, 1e-8 * r_star, what);
        CHECK_NEAR(s->minimum[i], -r_star, 1e-8 * r_star, what);
    }
    CHECK(s->t_end > t_settle, "%s: t_end %g", what, s->t_end);
    CHECK_NEAR(hypot(s->u_end[0], s->u_end[1]), r_star, 1e-7 * r_star, what);
    for (int i = 2; i < SHIMMY_FIELD_MAX; i++)
        CHECK(isnan(s->amplitude[i]) && isnan(s->minimum[i]) && isnan(s->u_end[i]),
              "%s: entry %d beyond n not NaN", what, i);
}

static void test_supercritical(void)
{
    shimmy_field *field = normal_form(0.25, -1, 0);
    if (!field)
        return;
    shimmy_settled s;
    /* the cycle attracts at rate 2 mu = 0.5/s: 50 s take a start 0.1 off it to ~1e-12 */
    if (!settle(field, 0.25, 0.6, 50, 0, &s))
        check_cycle(&s, 0.5, 50, "supercritical from outside");
    if (!settle(field, 0.25, 0.6, 50, 1, &s))
        check_cycle(&s, 0.5, 50, "supercritical, crossings of y");
    /* from near the unstable focus: growth at mu = 0.25/s first (~9 s to the cycle) */
    if (!settle(field, 0.25, 0.05, 50, 0, &s))
        check_cycle(&s, 0.5, 50, "supercritical from inside");
    /* below the Hopf point the focus is stable: the motion decays */
    if (!settle(field, -0.5, 0.5, 30, 0, &s)) {
        printf("supercritical, mu = -0.5: periodic %d, amplitude %.3g, drift %.3g\n", s.periodic,
               s.amplitude[0], s.drift);
        CHECK(s.periodic == 0, "mu = -0.5: periodic %d (drift %g)", s.periodic, s.drift);
        CHECK(s.amplitude[0] < 1e-6 && s.amplitude[1] < 1e-6, "mu = -0.5: amplitudes %g %g",
              s.amplitude[0], s.amplitude[1]);
    }
    /* at the equilibrium itself nothing moves: no extremum, no crossing */
    shimmy_settle_options opt;
    shimmy_settle_options_default(&opt);
    opt.t_settle = 5;
    double par[2] = {0.25, 0}, u0[2] = {0, 0};
    shimmy_error err;
    int rc = shimmy_field_settle(field, par, u0, &opt, &s, &err);
    CHECK(rc == 0, "settle at the equilibrium: %s", err.message);
    if (!rc) {
        CHECK(s.periodic == 0 && isnan(s.period) && isnan(s.drift),
              "equilibrium: periodic %d, period %g, drift %g", s.periodic, s.period, s.drift);
        CHECK(s.amplitude[0] == 0 && s.amplitude[1] == 0, "equilibrium: amplitudes %g %g",
              s.amplitude[0], s.amplitude[1]);
        CHECK(s.u_end[0] == 0 && s.u_end[1] == 0 && s.t_end >= 5, "equilibrium: end %g %g at %g",
              s.u_end[0], s.u_end[1], s.t_end);
    }
    shimmy_field_delete(field);
}

static void test_subcritical(void)
{
    const double mu = -0.1;
    shimmy_field *field = normal_form(mu, 1, -1);
    if (!field)
        return;
    shimmy_settled s;
    /* the outer cycle attracts at rate 2 (4 r*^4 - 2 r*^2) ~ 2.75/s */
    double r_outer = sqrt((1 + sqrt(1 + 4 * mu)) / 2), r_inner = sqrt((1 - sqrt(1 + 4 * mu)) / 2);
    if (!settle(field, mu, 1.2, 30, 0, &s))
        check_cycle(&s, r_outer, 30, "subcritical, outer cycle");
    /* inside the unstable inner cycle (r ~ 0.336) the focus attracts, at -mu = 0.1/s near it */
    CHECK(0.2 < r_inner, "the start is inside the inner cycle %g", r_inner);
    if (!settle(field, mu, 0.2, 200, 0, &s)) {
        printf("subcritical from inside: periodic %d, amplitude %.3g, drift %.3g\n", s.periodic,
               s.amplitude[0], s.drift);
        CHECK(s.periodic == 0, "subcritical inside: periodic %d (drift %g)", s.periodic, s.drift);
        CHECK(s.amplitude[0] < 1e-6, "subcritical inside: amplitude %g", s.amplitude[0]);
    }
    shimmy_field_delete(field);
}

static void expect_einval(shimmy_field *field, const shimmy_settle_options *opt, const double *u0,
                          const char *what)
{
    double par[2] = {0.25, 0};
    shimmy_settled s;
    shimmy_error err;
    err.message[0] = 0;
    int rc = shimmy_field_settle(field, par, u0, opt, &s, &err);
    CHECK(rc == SHIMMY_EINVAL, "%s: rc %d (%s)", what, rc, err.message);
    CHECK(err.message[0] != 0, "%s: no message", what);
    CHECK(isnan(s.period) && s.periodic == 0, "%s: out not cleared", what);
}

static void test_options(void)
{
    shimmy_settle_options opt;
    shimmy_settle_options_default(&opt);
    CHECK(opt.t_settle == 60 && opt.cycles == 4 && opt.rtol == 1e-10 && opt.atol == 1e-12 &&
          opt.component == 0, "defaults: %g %d %g %g %d", opt.t_settle, opt.cycles, opt.rtol,
          opt.atol, opt.component);
    shimmy_field *field = normal_form(0.25, -1, 0);
    if (!field)
        return;
    double u0[2] = {0.5, 0}, bad[2] = {0.5, NAN};
    shimmy_settle_options o = opt;
    o.cycles = 1;
    expect_einval(field, &o, u0, "cycles = 1");
    o = opt;
    o.t_settle = 0;
    expect_einval(field, &o, u0, "t_settle = 0");
    o.t_settle = INFINITY;
    expect_einval(field, &o, u0, "t_settle = inf");
    o = opt;
    o.component = 5;
    expect_einval(field, &o, u0, "component = 5");
    o.component = -1;
    expect_einval(field, &o, u0, "component = -1");
    o = opt;
    o.rtol = 0;
    expect_einval(field, &o, u0, "rtol = 0");
    o = opt;
    o.atol = -1;
    expect_einval(field, &o, u0, "atol = -1");
    expect_einval(field, &opt, bad, "u0 with a NaN");
    shimmy_field_delete(field);
}

int main(void)
{
    test_options();
    test_supercritical();
    test_subcritical();
    return check_report("test_field_settle");
}
