/* Classical shimmy stability (src/stability.c) against independent routes:
 *  - Somieski's caster: its 3-state characteristic polynomial written out by hand from the
 *    published parameters, and the Routh-Hurwitz condition a2 a1 = a0 for the critical speed;
 *  - growth and decay rates and frequencies measured in time simulations: of the linear model
 *    (own RK4, no eigen solver) and of the nonlinear gear of src/gear.c rolling on a tyre
 *    written here (small amplitude: the linearisation itself is checked);
 *  - limits: Keldysh with a stiff twist is von Schlippe at the centre; stiff c_x, c_y are the
 *    locked coordinates; a crossing pair between coarse grid points is still found;
 *  - RG-1 classically stable over 1-100 m/s; configuration errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "gear_internal.h"
#include "shimmy.h"
#include "stability_internal.h"

static const char *source_dir(void)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    return d ? d : ".";
}

static int load_somieski(shimmy_config *cfg)
{
    char path[1024];
    shimmy_error err;
    snprintf(path, sizeof path, "%s/examples/somieski.ini", source_dir());
    int rc = shimmy_config_load(path, SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, cfg, &err);
    CHECK(rc == 0, "load %s: %s", path, err.message);
    return rc;
}

static void set(shimmy_config *cfg, const char *assignment)
{
    shimmy_error err;
    int rc = shimmy_config_set(cfg, assignment, &err);
    CHECK(rc == 0, "%s: %s", assignment, err.message);
}

/* ---------------------------------------------------------------------------------------- */
/* Somieski, by hand (issue 5's published form, its own signs):
 *   I psi'' = -c psi - k psi' - kappa psi'/V + M_z - e F_y
 *   lambda' = V psi + (e - a) psi' - (V/sigma) lambda,  F_y = C_F lambda/sigma, M_z = C_M lambda/sigma
 * Laplace: (I s^2 + k' s + c)(s + V/sigma) - D (V + b s) = 0, k' = k + kappa/V,
 * D = (C_M - e C_F)/sigma, b = e - a. */
static const double S_I = 1, S_c = 1e5, S_k = 45, S_kappa = 270, S_e = 0.12, S_a = 0.1,
                    S_sigma = 0.3, S_Fz = 54985.3;

static void somieski_poly(double V, double *a2, double *a1, double *a0)
{
    double CF = 20 * S_Fz, CM = -2 * S_Fz, kp = S_k + S_kappa / V;
    double D = (CM - S_e * CF) / S_sigma, b = S_e - S_a;
    *a2 = (kp + S_I * V / S_sigma) / S_I;
    *a1 = (S_c + kp * V / S_sigma - D * b) / S_I;
    *a0 = (S_c * V / S_sigma - D * V) / S_I;
}

static double hurwitz(double V)
{
    double a2, a1, a0;
    somieski_poly(V, &a2, &a1, &a0);
    return a2 * a1 - a0; /* > 0: stable (a0, a2 > 0 here) */
}

static void test_somieski(void)
{
    shimmy_config cfg;
    if (load_somieski(&cfg))
        return;
    shimmy_error err;
    /* characteristic polynomial from the library's eigenvalues against the hand-written one */
    const double speeds[] = {2, 11, 30, 200};
    for (int k = 0; k < 4; k++) {
        shimmy_eigen ev[SHIMMY_STAB_MAX];
        int n = 0;
        int rc = shimmy_stability_eigen(&cfg, speeds[k], ev, &n, &err);
        CHECK(rc == 0 && n == 3, "eigen at %g: rc %d n %d %s", speeds[k], rc, n, err.message);
        if (n != 3)
            continue;
        /* (s - l0)(s - l1)(s - l2) = s^3 + c2 s^2 + c1 s + c0, in complex arithmetic */
        double c2 = 0, c1r = 0, c0r = 0, c0i = 0;
        for (int i = 0; i < 3; i++)
            c2 -= ev[i].re;
        for (int i = 0; i < 3; i++)
            for (int j = i + 1; j < 3; j++)
                c1r += ev[i].re * ev[j].re - ev[i].im * ev[j].im;
        double pr = ev[0].re * ev[1].re - ev[0].im * ev[1].im;
        double pi = ev[0].re * ev[1].im + ev[0].im * ev[1].re;
        c0r = -(pr * ev[2].re - pi * ev[2].im);
        c0i = -(pr * ev[2].im + pi * ev[2].re);
        double a2, a1, a0;
        somieski_poly(speeds[k], &a2, &a1, &a0);
        CHECK_NEAR(c2, a2, 1e-10 * fabs(a2), "Somieski a2");
        CHECK_NEAR(c1r, a1, 1e-10 * fabs(a1), "Somieski a1");
        CHECK_NEAR(c0r, a0, 1e-10 * fabs(a0), "Somieski a0");
        CHECK(fabs(c0i) < 1e-8 * fabs(a0), "a0 imaginary part %g", c0i);
    }
    /* the critical speed: Routh-Hurwitz a2 a1 = a0 by bisection, frequency sqrt(a1) */
    double lo = 1, hi = 300;
    CHECK(hurwitz(lo) > 0 && hurwitz(hi) < 0, "Hurwitz bracket %g %g", hurwitz(lo), hurwitz(hi));
    for (int it = 0; it < 200 && hi - lo > 1e-12; it++) {
        double mid = 0.5 * (lo + hi);
        if (hurwitz(mid) > 0)
            lo = mid;
        else
            hi = mid;
    }
    double Vc = 0.5 * (lo + hi), a2, a1, a0;
    somieski_poly(Vc, &a2, &a1, &a0);
    double fc = sqrt(a1) / (2 * M_PI);
    shimmy_stability res;
    int rc = shimmy_stability_analyse(&cfg, 1, 300, 600, &res, &err);
    CHECK(rc == 0, "analyse: %s", err.message);
    if (rc)
        return;
    CHECK(!res.stable, "Somieski must be unstable above its critical speed");
    CHECK(res.ncritical == 1, "one crossing, got %d", res.ncritical);
    if (res.ncritical >= 1) {
        CHECK_NEAR(res.critical[0].speed, Vc, 1e-6, "Somieski critical speed (Routh-Hurwitz)");
        CHECK_NEAR(res.critical[0].frequency_hz, fc, 1e-5, "Somieski crossing frequency");
        CHECK(res.critical[0].destabilising, "destabilising with speed");
        CHECK(res.critical[0].mode == SHIMMY_MODE_GAMMA, "mode %d: expected gamma",
              res.critical[0].mode);
        printf("Somieski: critical speed %.7f m/s (Routh-Hurwitz %.7f), %.5f Hz\n",
               res.critical[0].speed, Vc, res.critical[0].frequency_hz);
    }
    shimmy_stability_free(&res);

    /* a pair of crossings between three coarse grid points (k_dgamma = 240: unstable window) */
    set(&cfg, "gear.k_dgamma=240");
    shimmy_stability fine, coarse;
    rc = shimmy_stability_analyse(&cfg, 1, 300, 600, &fine, &err);
    rc |= shimmy_stability_analyse(&cfg, 1, 300, 3, &coarse, &err);
    CHECK(rc == 0, "analyse k_dgamma = 240: %s", err.message);
    if (rc)
        return;
    CHECK(fine.ncritical == 2 && coarse.ncritical == 2, "crossings fine %d coarse %d",
          fine.ncritical, coarse.ncritical);
    for (int k = 0; k < 2 && k < fine.ncritical && k < coarse.ncritical; k++) {
        CHECK_NEAR(coarse.critical[k].speed, fine.critical[k].speed, 1e-6, "coarse = fine grid");
        CHECK(fine.critical[k].destabilising == (k == 0), "direction of crossing %d", k);
        /* each is a root of the Hurwitz determinant of the hand-written polynomial with k = 240 */
    }
    CHECK(!coarse.stable && coarse.max_real_part > 0, "coarse grid: max real part %g",
          coarse.max_real_part);
    shimmy_stability_free(&fine);
    shimmy_stability_free(&coarse);
}

/* Locked coordinates are the limit of stiff ones. */
static void test_locked_limit(void)
{
    shimmy_config cfg;
    if (load_somieski(&cfg))
        return;
    shimmy_error err;
    shimmy_stability res;
    double v[3];
    const char *stiff[3][2] = {{NULL, NULL},
                               {"gear.c_x=1e8", "gear.c_y=1e8"},
                               {"gear.c_x=1e10", "gear.c_y=1e10"}};
    for (int k = 0; k < 3; k++) {
        shimmy_config c = cfg;
        if (k) {
            set(&c, "tyre.locked=none");
            set(&c, stiff[k][0]);
            set(&c, stiff[k][1]);
        }
        int rc = shimmy_stability_analyse(&c, 1, 40, 80, &res, &err);
        CHECK(rc == 0 && res.ncritical >= 1, "stiff %d: rc %d, %d crossings %s", k, rc,
              res.ncritical, err.message);
        v[k] = rc == 0 && res.ncritical >= 1 ? res.critical[0].speed : NAN;
        if (rc == 0)
            shimmy_stability_free(&res);
    }
    double d1 = fabs(v[1] - v[0]), d2 = fabs(v[2] - v[0]);
    printf("locked %.9f, c = 1e8: %.9f, c = 1e10: %.9f m/s\n", v[0], v[1], v[2]);
    /* the lateral spring in series with the tyre's (C_F/sigma = 3.7e6 N/m): error ~ 1/c */
    CHECK(d2 < 3e-3 && d2 < 0.02 * d1, "stiff -> locked: %g then %g", d1, d2);
}

/* ---------------------------------------------------------------------------------------- */
/* Rates measured in a time series: peaks of one signal, first and last in a window. */

typedef struct {
    double s[3], t[3];
    int n;
    double t_first, p_first, t_last, p_last;
    int peaks;
} peak_meter;

static void meter_add(peak_meter *m, double t, double s, double t_from)
{
    m->s[0] = m->s[1], m->s[1] = m->s[2], m->s[2] = s;
    m->t[0] = m->t[1], m->t[1] = m->t[2], m->t[2] = t;
    if (++m->n < 3 || m->t[1] < t_from)
        return;
    if (m->s[1] > m->s[0] && m->s[1] >= m->s[2] && m->s[1] > 0) {
        /* parabola through the three samples */
        double h = m->t[1] - m->t[0], den = m->s[0] - 2 * m->s[1] + m->s[2];
        double d = den != 0 ? 0.5 * (m->s[0] - m->s[2]) / den : 0;
        double tp = m->t[1] + d * h, sp = m->s[1] - 0.25 * (m->s[0] - m->s[2]) * d;
        if (m->peaks == 0) {
            m->t_first = tp;
            m->p_first = sp;
        }
        m->t_last = tp;
        m->p_last = sp;
        m->peaks++;
    }
}

static void meter_result(const peak_meter *m, double *rate, double *freq)
{
    double T = m->t_last - m->t_first;
    *rate = m->peaks >= 2 ? log(m->p_last / m->p_first) / T : NAN;
    *freq = m->peaks >= 2 ? (m->peaks - 1) / T : NAN;
}

/* Linear model z' = A z by RK4 (A from the library; no eigen solver). */
static void linear_rates(const shimmy_config *cfg, double V, int signal, double t_end,
                         double t_from, double dt, double *rate, double *freq)
{
    stab_model sm;
    shimmy_error err;
    *rate = *freq = NAN;
    if (stab_model_init(&sm, cfg, &err) != 0) {
        CHECK(0, "stab_model_init: %s", err.message);
        return;
    }
    const int n = sm.n;
    double A[SHIMMY_STAB_MAX * SHIMMY_STAB_MAX], z[SHIMMY_STAB_MAX] = {0};
    stab_matrix(&sm, V, A);
    for (int i = 0; i < n; i++)
        z[i] = 1e-3 * (1 + 0.37 * i); /* a generic start: every mode excited */
    peak_meter m = {0};
    long steps = lround(t_end / dt);
    for (long s = 0; s < steps; s++) {
        double k[4][SHIMMY_STAB_MAX], w[SHIMMY_STAB_MAX];
        for (int st = 0; st < 4; st++) {
            double c = st == 0 ? 0 : (st == 3 ? 1 : 0.5);
            for (int i = 0; i < n; i++)
                w[i] = z[i] + (st ? c * dt * k[st - 1][i] : 0);
            for (int i = 0; i < n; i++) {
                double acc = 0;
                for (int j = 0; j < n; j++)
                    acc += A[i * n + j] * w[j];
                k[st][i] = acc;
            }
        }
        for (int i = 0; i < n; i++)
            z[i] += dt / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
        meter_add(&m, (s + 1) * dt, z[signal], t_from);
    }
    meter_result(&m, rate, freq);
}

/* Least damped oscillating eigenvalue at V. */
static shimmy_eigen least_damped(const shimmy_config *cfg, double V)
{
    shimmy_eigen ev[SHIMMY_STAB_MAX], none = {NAN, NAN, NAN, NAN, -1};
    shimmy_error err;
    int n = 0;
    if (shimmy_stability_eigen(cfg, V, ev, &n, &err) != 0) {
        CHECK(0, "eigen: %s", err.message);
        return none;
    }
    for (int j = 0; j < n; j++)
        if (ev[j].im != 0)
            return ev[j];
    return none;
}

static void test_linear_time_simulation(void)
{
    shimmy_config cfg;
    shimmy_error err;
    double rate, freq;
    /* Somieski at 30 m/s: growing gamma mode; signal psi = state 0 */
    if (load_somieski(&cfg) == 0) {
        shimmy_eigen e = least_damped(&cfg, 30);
        linear_rates(&cfg, 30, 0, 0.4, 0.2, 1e-5, &rate, &freq);
        printf("Somieski 30 m/s: eigen %.6f 1/s %.5f Hz; RK4 %.6f 1/s %.5f Hz\n", e.re,
               e.frequency_hz, rate, freq);
        CHECK(e.re > 0, "unstable at 30 m/s");
        CHECK_NEAR(rate, e.re, 2e-3 * fabs(e.re), "Somieski growth rate, RK4");
        CHECK_NEAR(freq, e.frequency_hz, 1e-3 * e.frequency_hz, "Somieski frequency, RK4");
    }
    /* RG-1 at 70 m/s: decaying least damped mode; signal y = state 1 */
    if (shimmy_config_rg1(&cfg, &err) == 0) {
        shimmy_eigen e = least_damped(&cfg, 70);
        linear_rates(&cfg, 70, 1, 5.0, 3.0, 1e-4, &rate, &freq);
        printf("RG-1 70 m/s: eigen %.6f 1/s %.5f Hz; RK4 %.6f 1/s %.5f Hz\n", e.re,
               e.frequency_hz, rate, freq);
        CHECK(e.re < 0, "RG-1 decays at 70 m/s");
        CHECK_NEAR(rate, e.re, 1e-2 * fabs(e.re), "RG-1 decay rate, RK4");
        CHECK_NEAR(freq, e.frequency_hz, 2e-3 * e.frequency_hz, "RG-1 frequency, RK4");
    }
}

/* ---------------------------------------------------------------------------------------- */
/* The nonlinear gear of src/gear.c on a straight-tangent tyre written here, rolling enforced
 * by a stiff longitudinal slip force F1 = -k_w v1: small disturbances decay at the rate the
 * linearisation predicts (gyroscopic terms, rolling constraint, lever arms). */

typedef struct {
    gear_model g;
    shimmy_tyre t;
    double V, k_w, N;
    int failures; /* gear_accelerations refusals (M(q) not positive definite) */
} nl_model;

enum { NL_N = 2 * SHIMMY_NQ + 1 };

static void nl_rhs(nl_model *m, const double *z, double *dz)
{
    const double *q = z, *qd = z + SHIMMY_NQ, lambda = z[2 * SHIMMY_NQ];
    gear_kinematics k;
    gear_contact_kinematics(&m->g, m->V, q, qd, &k);
    /* geometric contact point (not the material one) in the spot frame, at the leading edge */
    double gx = m->V + qd[SHIMMY_X] - m->g.tc * qd[SHIMMY_GAMMA], gy = k.vcy;
    double v2_lead = -sin(k.psi) * gx + cos(k.psi) * gy + m->t.half_length * k.omega;
    double rolled = m->g.R * qd[SHIMMY_BETA]; /* tread speed */
    double sigma = m->t.relaxation_length;
    double lambda_dot = -v2_lead - rolled / sigma * lambda;
    shimmy_contact_load spot = {0};
    spot.F1 = -m->k_w * k.v1;
    spot.F2 = m->t.cornering_stiffness / sigma * lambda + m->t.damping * lambda_dot;
    spot.Mz = -m->t.aligning_stiffness / sigma * lambda - m->t.tread_damping * k.omega / m->V;
    spot.N = m->N;
    gear_load load;
    double Q[SHIMMY_NQ];
    gear_load_from_spot(&k, &spot, &load);
    gear_generalized_forces(&m->g, &load, Q);
    for (int i = 0; i < SHIMMY_NQ; i++)
        dz[i] = qd[i];
    if (gear_accelerations(&m->g, q, qd, Q, dz + SHIMMY_NQ) != 0)
        m->failures++;
    dz[2 * SHIMMY_NQ] = lambda_dot;
}

static void test_nonlinear_gear(void)
{
    shimmy_config cfg;
    shimmy_error err;
    if (shimmy_config_rg1(&cfg, &err) != 0) {
        CHECK(0, "rg1: %s", err.message);
        return;
    }
    const double V = 70;
    nl_model m;
    if (gear_model_init(&m.g, &cfg.gear, &err) != 0) {
        CHECK(0, "gear_model_init: %s", err.message);
        return;
    }
    m.t = cfg.tyre;
    m.V = V;
    m.k_w = 1e7;
    m.N = cfg.contact.spot.N;
    m.failures = 0;
    double z[NL_N] = {0};
    z[SHIMMY_Y] = 1e-5;
    z[SHIMMY_GAMMA] = 2e-5;
    z[SHIMMY_NQ + SHIMMY_BETA] = V / m.g.R;
    const double dt = 5e-6, t_end = 5.0, t_from = 3.0;
    peak_meter pm = {0};
    long steps = lround(t_end / dt);
    for (long s = 0; s < steps; s++) {
        double k1[NL_N], k2[NL_N], k3[NL_N], k4[NL_N], w[NL_N];
        nl_rhs(&m, z, k1);
        for (int i = 0; i < NL_N; i++)
            w[i] = z[i] + 0.5 * dt * k1[i];
        nl_rhs(&m, w, k2);
        for (int i = 0; i < NL_N; i++)
            w[i] = z[i] + 0.5 * dt * k2[i];
        nl_rhs(&m, w, k3);
        for (int i = 0; i < NL_N; i++)
            w[i] = z[i] + dt * k3[i];
        nl_rhs(&m, w, k4);
        for (int i = 0; i < NL_N; i++)
            z[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        meter_add(&pm, (s + 1) * dt, z[SHIMMY_Y], t_from);
    }
    CHECK(m.failures == 0, "gear_accelerations failed %d times", m.failures);
    double rate, freq;
    meter_result(&pm, &rate, &freq);
    shimmy_eigen e = least_damped(&cfg, V);
    printf("RG-1 nonlinear gear 70 m/s: eigen %.6f 1/s %.5f Hz; simulated %.6f 1/s %.5f Hz\n",
           e.re, e.frequency_hz, rate, freq);
    CHECK_NEAR(rate, e.re, 3e-2 * fabs(e.re), "decay rate of the nonlinear gear");
    CHECK_NEAR(freq, e.frequency_hz, 3e-3 * e.frequency_hz, "frequency of the nonlinear gear");
}

/* ---------------------------------------------------------------------------------------- */

static void test_rg1(void)
{
    shimmy_config cfg;
    shimmy_error err;
    if (shimmy_config_rg1(&cfg, &err) != 0) {
        CHECK(0, "rg1: %s", err.message);
        return;
    }
    shimmy_stability res;
    int rc = shimmy_stability_analyse(&cfg, 1, 100, 400, &res, &err);
    CHECK(rc == 0, "analyse RG-1: %s", err.message);
    if (rc)
        return;
    CHECK(res.stable, "RG-1 must be classically stable over 1-100 m/s");
    CHECK(res.ncritical == 0, "%d crossings", res.ncritical);
    CHECK(res.max_real_part < 0, "max real part %g", res.max_real_part);
    CHECK(res.nstates == 7, "states %d: (x, y, gamma) and rates, lambda", res.nstates);
    /* the named modes at low speed: every gear coordinate and the tyre lag appear */
    int seen[4] = {0};
    for (int j = 0; j < res.nstates; j++) {
        const shimmy_eigen *e = &res.eigen[j];
        if (e->mode >= 0 && e->mode < 4)
            seen[e->mode] = 1;
        CHECK_NEAR(e->frequency_hz, fabs(e->im) / (2 * M_PI), 1e-12, "frequency of an eigenvalue");
    }
    CHECK(seen[0] && seen[1] && seen[2] && seen[3], "modes named x %d y %d gamma %d tyre %d",
          seen[0], seen[1], seen[2], seen[3]);
    printf("RG-1: stable, max real part %.4f 1/s at %.2f m/s\n", res.max_real_part,
           res.speed_of_max);
    shimmy_stability_free(&res);
}

/* Keldysh with a stiff twist (beta -> infinity) is von Schlippe written at the centre. */
static void test_keldysh_limit(void)
{
    shimmy_config sch, kel;
    shimmy_error err;
    if (shimmy_config_rg1(&sch, &err) != 0)
        return;
    set(&sch, "tyre.half_length=0");
    double dev[2];
    const char *betas[2] = {"tyre.twist_coefficient=1e2", "tyre.twist_coefficient=1e4"};
    for (int b = 0; b < 2; b++) {
        kel = sch;
        set(&kel, "tyre.model=keldysh");
        set(&kel, betas[b]);
        dev[b] = 0;
        const double speeds[] = {10, 70};
        for (int s = 0; s < 2; s++) {
            shimmy_eigen es[SHIMMY_STAB_MAX], ek[SHIMMY_STAB_MAX];
            int ns = 0, nk = 0;
            int rc = shimmy_stability_eigen(&sch, speeds[s], es, &ns, &err);
            rc |= shimmy_stability_eigen(&kel, speeds[s], ek, &nk, &err);
            CHECK(rc == 0 && ns == 7 && nk == 8, "eigen: %d %d %s", ns, nk, err.message);
            if (rc || ns != 7 || nk != 8)
                return;
            /* Keldysh's extra root is the fast twist lag, last in order of real part */
            CHECK(ek[7].re < -0.5 * speeds[s] * (b ? 1e4 : 1e2), "fast twist root %g", ek[7].re);
            for (int j = 0; j < 7; j++)
                dev[b] = fmax(dev[b], hypot(es[j].re - ek[j].re, es[j].im - ek[j].im) /
                                          hypot(es[j].re, es[j].im));
        }
    }
    printf("Keldysh -> Schlippe: relative deviation %.3g (beta 1e2), %.3g (beta 1e4)\n", dev[0],
           dev[1]);
    CHECK(dev[1] < 1e-3, "Keldysh limit: %g", dev[1]);
    CHECK(dev[1] < 0.05 * dev[0], "converges as 1/beta: %g then %g", dev[0], dev[1]);
}

static void test_config_errors(void)
{
    const char *base = "[gear]\nmass = 1\nJ_x0 = 0\nJ_y0 = 1\nJ_z0 = 1\nJ_x0z0 = 0\nlever_l = 1\n"
                       "alpha_deg = 0\nt_v = 0\ntrail_e = -0.1\nradius = 0.3\nc_x = 1e6\n"
                       "c_y = 1e6\nc_gamma = 1e5\nk_dx = 0\nk_dy = 0\nk_dgamma = 10\n"
                       "[tyre]\ncornering_stiffness = 1e6\nrelaxation_length = 0.3\n"
                       "aligning_stiffness = 1e5\nhalf_length = 0.1\ndamping = 0\n";
    struct {
        const char *extra, *want;
    } cases[] = {
        {"model = keldysh\n", "twist_coefficient"},
        {"twist_coefficient = 3\n", "twist_coefficient"},
        {"locked = z\n", "locked"},
        {"tread_damping = -1\n", "tread_damping"},
        {"speed_min = 50\nspeed_max = 10\n", "speed_max"},
    };
    char text[2048];
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) {
        snprintf(text, sizeof text, "%s%s", base, cases[k].extra);
        shimmy_config cfg;
        shimmy_error err = {0};
        int rc = shimmy_config_load_string(text, "t.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE,
                                           &cfg, &err);
        CHECK(rc == SHIMMY_ECONFIG && strstr(err.message, cases[k].want),
              "case %zu: rc %d message '%s'", k, rc, err.message);
    }
    snprintf(text, sizeof text, "%s%s", base, "model = keldysh\ntwist_coefficient = 3\nlocked = xy\n");
    shimmy_config cfg;
    shimmy_error err = {0};
    int rc = shimmy_config_load_string(text, "t.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &cfg,
                                       &err);
    CHECK(rc == 0 && cfg.tyre.locked == SHIMMY_LOCK_XY && cfg.tyre.twist_coefficient == 3 &&
              cfg.tyre.tread_damping == 0,
          "keldysh config: %s", err.message);
    /* --set to keldysh without a twist: the analysis refuses it with a clear message */
    snprintf(text, sizeof text, "%s", base);
    rc = shimmy_config_load_string(text, "t.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &cfg, &err);
    CHECK(rc == 0, "base: %s", err.message);
    set(&cfg, "tyre.model=keldysh");
    shimmy_stability res;
    rc = shimmy_stability_analyse(&cfg, 1, 10, 5, &res, &err);
    CHECK(rc == SHIMMY_ECONFIG && strstr(err.message, "twist_coefficient"), "rc %d '%s'", rc,
          err.message);
    set(&cfg, "tyre.model=schlippe");
    rc = shimmy_stability_analyse(&cfg, 10, 1, 5, &res, &err);
    CHECK(rc == SHIMMY_EINVAL, "reversed range: rc %d", rc);
    shimmy_eigen ev[SHIMMY_STAB_MAX];
    int n;
    rc = shimmy_stability_eigen(&cfg, 0, ev, &n, &err);
    CHECK(rc == SHIMMY_EINVAL, "V = 0: rc %d", rc);
}

int main(void)
{
    test_somieski();
    test_locked_limit();
    test_linear_time_simulation();
    test_nonlinear_gear();
    test_rg1();
    test_keldysh_limit();
    test_config_errors();
    return check_report("test_stability");
}
