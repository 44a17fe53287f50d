/* Touchdown simulation against closed forms and invariants (issue 3 "Tests"):
 * stiff-gear spin-up time, the touchdown jump of n_x, free vibration at the eigenfrequencies of
 * the linear model, mirror symmetry, energy balance, convergence in tolerance and
 * regularisation, the Jacobian against difference quotients, failures reported. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "check.h"
#include "sim_internal.h"

#define G_STD 9.80665

static shimmy_config base(void)
{
    shimmy_config cfg;
    shimmy_error err;
    int st = shimmy_config_rg1(&cfg, &err);
    CHECK(st == SHIMMY_OK, "RG-1: %s", err.message);
    return cfg;
}

static int run(const shimmy_config *cfg, shimmy_timeseries *ts, shimmy_summary *sum)
{
    shimmy_sim_options opt = {0};
    shimmy_error err = {0};
    opt.series = ts;
    int st = shimmy_simulate(cfg, &opt, sum, &err);
    CHECK(st == SHIMMY_OK, "simulate: %s", err.message);
    return st;
}

static double col(const shimmy_timeseries *ts, size_t r, int c)
{
    return ts->data[r * (size_t)ts->columns + c];
}

/* Spin-up of a rigid gear: J_y0 dbetad/dt = R f1 N(t) R + M_y(N(t)) until the slip
 * V - R betad falls to the spin-up threshold w_end of the run. */
static double spinup_closed_form(const shimmy_config *cfg)
{
    const shimmy_contact_config *c = &cfg->contact;
    shimmy_spot sp; /* f1, a from the tables at the final load (constant in these tests) */
    shimmy_spot_at(c, 1e9, &sp);
    double J = cfg->gear.Jy0, R = cfg->gear.R, p = c->spot.exponent;
    double V = cfg->run.V - sim_spinup_slip(cfg);
    double k = sp.f1 * R - sp.h * sp.a * sp.a / (2 * (p + 2)); /* per newton of load */
    double target = J * V / R / k; /* = integral of N dt */
    if (c->load == SHIMMY_LOAD_CONSTANT)
        return target / c->spot.N;
    double N0 = c->load_initial, N1 = c->spot.N, tr = c->load_rise_time;
    double ramp = 0.5 * (N0 + N1) * tr;
    if (target <= ramp) /* N0 t + (N1 - N0) t^2 / (2 tr) = target */
        return (-N0 + sqrt(N0 * N0 + 2 * (N1 - N0) / tr * target)) / ((N1 - N0) / tr);
    return tr + (target - ramp) / N1;
}

static void test_rg1(void)
{
    shimmy_config cfg = base();
    shimmy_timeseries ts = {0};
    shimmy_summary s;
    if (run(&cfg, &ts, &s))
        return;
    double f1N = cfg.contact.spot.f1 * cfg.contact.spot.N;
    /* at touchdown the friction -f1 N acts on the wheel alone: n_x(0) = -f1 N / (m g) */
    CHECK_NEAR(col(&ts, 0, SHIMMY_COL_NX), -f1N / (cfg.gear.m * G_STD), 1e-9, "n_x at t = 0");
    CHECK_NEAR(col(&ts, 0, SHIMMY_COL_W), cfg.run.V, 0, "slip w(0) = V");
    CHECK(s.max_abs_nx_g >= f1N / (cfg.gear.m * G_STD) * (1 - 1e-9), "max |n_x| %g", s.max_abs_nx_g);
    /* spin-up near the rigid-gear value (0.708 s); deflection during it about -f1 N / c_x */
    double t_rigid = spinup_closed_form(&cfg);
    CHECK(fabs(s.spinup_time - t_rigid) < 5e-3 * t_rigid, "spin-up %g vs rigid %g", s.spinup_time,
          t_rigid);
    double sum = 0;
    size_t n = 0;
    for (size_t r = 0; r < ts.rows; r++) {
        double t = col(&ts, r, SHIMMY_COL_T);
        if (t >= 0.2 && t < 0.6) {
            sum += col(&ts, r, SHIMMY_COL_X);
            n++;
        }
    }
    double xbar = sum / (double)n;
    CHECK(fabs(xbar + f1N / cfg.gear.cx) < 0.03 * f1N / cfg.gear.cx, "mean x %g vs %g", xbar,
          -f1N / cfg.gear.cx);
    /* after spin-up the wheel rolls: w is of order delta, and F_x balances the rolling torque */
    size_t last = ts.rows - 1;
    CHECK(fabs(col(&ts, last, SHIMMY_COL_W)) < 10 * cfg.contact.spot.delta, "w(t_end) = %g",
          col(&ts, last, SHIMMY_COL_W));
    double My = col(&ts, last, SHIMMY_COL_MY);
    CHECK_NEAR(My, -cfg.contact.spot.h * cfg.contact.spot.N * pow(cfg.contact.spot.a, 2) / 5.0,
               1e-9 * fabs(My), "M_y Hertz");
    /* energy: the integrated balance holds to the tolerance, at every row */
    CHECK(s.energy_error < 1e-5, "energy error %g", s.energy_error);
    double emax = 0, escale = 0;
    for (size_t r = 0; r < ts.rows; r++) {
        double T = col(&ts, r, SHIMMY_COL_KINETIC), U = col(&ts, r, SHIMMY_COL_POTENTIAL);
        double W = col(&ts, r, SHIMMY_COL_WORK_AIRCRAFT), Df = col(&ts, r, SHIMMY_COL_FRICTION_DISSIPATION);
        double Dd = col(&ts, r, SHIMMY_COL_DAMPING_DISSIPATION);
        emax = fmax(emax, fabs(T + U - W + Df + Dd));
        escale = fmax(escale, W);
        CHECK(Df >= -1e-6 * escale && Dd >= -1e-9, "dissipations never negative (row %zu)", r);
    }
    CHECK(emax < 1e-5 * escale, "energy balance %g of %g", emax, escale);
    /* the spun-up wheel holds about J (V/R)^2 / 2: the aircraft paid it and as much in friction */
    double Ek = 0.5 * cfg.gear.Jy0 * pow(cfg.run.V / cfg.gear.R, 2);
    CHECK(fabs(col(&ts, last, SHIMMY_COL_KINETIC) - Ek) < 0.01 * Ek, "kinetic %g vs %g",
          col(&ts, last, SHIMMY_COL_KINETIC), Ek);
    shimmy_timeseries_free(&ts);
}

static void test_stiff_gear(void)
{
    double scale = 1e3;
    shimmy_config cfg = base();
    cfg.gear.cx *= scale;
    cfg.gear.cy *= scale;
    cfg.gear.cg *= scale;
    cfg.gear.kdx *= sqrt(scale);
    cfg.gear.kdy *= sqrt(scale);
    cfg.gear.kdg *= sqrt(scale);
    cfg.run.t_end = 0.75;
    shimmy_summary s;
    if (run(&cfg, NULL, &s))
        return;
    double t = spinup_closed_form(&cfg);
    CHECK(fabs(s.spinup_time - t) < 1e-4 * t, "stiff gear spin-up %.9g vs %.9g", s.spinup_time, t);

    /* a rising load: N from 2 kN to 10 kN over 0.3 s */
    cfg.contact.load = SHIMMY_LOAD_RAMP;
    cfg.contact.load_initial = 2000;
    cfg.contact.load_rise_time = 0.3;
    cfg.run.t_end = 1.0;
    if (run(&cfg, NULL, &s))
        return;
    t = spinup_closed_form(&cfg);
    CHECK(fabs(s.spinup_time - t) < 1e-4 * t, "ramp spin-up %.9g vs %.9g", s.spinup_time, t);

    /* f1(N) and a(N) tables as users measure them: f1(10 kN) = 0.8, a(10 kN) = 0.07 m */
    cfg.contact.load = SHIMMY_LOAD_CONSTANT;
    shimmy_table f1t = {2, {5000, 15000}, {0.7, 0.9}}, at = {2, {5000, 15000}, {0.06, 0.08}};
    cfg.contact.f1_of_N = f1t;
    cfg.contact.a_of_N = at;
    if (run(&cfg, NULL, &s))
        return;
    t = spinup_closed_form(&cfg);
    CHECK(fabs(s.spinup_time - t) < 1e-4 * t, "table spin-up %.9g vs %.9g", s.spinup_time, t);
    CHECK(t < 0.6, "the table's f1 = 0.8 was used (%g)", t);
}

/* Without friction (N = 0) and damping the gear vibrates in the modes of (M0, K). */
static void test_free_vibration(void)
{
    shimmy_config cfg = base();
    cfg.contact.spot.N = 0;
    cfg.gear.kdx = cfg.gear.kdy = cfg.gear.kdg = 0;
    cfg.run.t_end = 0.3;
    cfg.run.output_step = 1e-3;
    cfg.run.rtol = 1e-10;
    cfg.run.atol = 1e-14;
    /* M0 and K of (x, y, gamma), written from docs/model.md here */
    const shimmy_gear *g = &cfg.gear;
    double ca = cos(g->alpha), sa = sin(g->alpha), tc = g->tv * ca;
    double M[9] = {g->m, 0, -g->m * tc,
                   0, g->m + g->Jx0 / (g->l * g->l * ca * ca), (g->Jx0z0 - g->Jx0 * sa / ca) / g->l,
                   -g->m * tc, (g->Jx0z0 - g->Jx0 * sa / ca) / g->l,
                   g->m * tc * tc + g->Jx0 * sa * sa + g->Jz0 * ca * ca - 2 * g->Jx0z0 * sa * ca};
    double K[9] = {g->cx, 0, 0, 0, g->cy, 0, 0, 0, g->cg}, w2[3];
    int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', 3, K, 3, M, 3, w2);
    CHECK(info == 0, "dsygv %d", info);
    for (int mode = 0; mode < 3; mode++) {
        double phi[3] = {K[0 * 3 + mode], K[1 * 3 + mode], K[2 * 3 + mode]};
        double amp = 1e-4 / fmax(fabs(phi[0]), fmax(fabs(phi[1]), fabs(phi[2])));
        cfg.run.x0 = amp * phi[0];
        cfg.run.y0 = amp * phi[1];
        cfg.run.gamma0 = amp * phi[2];
        shimmy_timeseries ts = {0};
        shimmy_summary s;
        if (run(&cfg, &ts, &s))
            return;
        CHECK(isnan(s.spinup_time), "no spin-up without friction");
        double om = sqrt(w2[mode]), err = 0;
        for (size_t r = 0; r < ts.rows; r++) {
            double t = col(&ts, r, SHIMMY_COL_T), c = cos(om * t);
            err = fmax(err, fabs(col(&ts, r, SHIMMY_COL_X) - cfg.run.x0 * c));
            err = fmax(err, fabs(col(&ts, r, SHIMMY_COL_Y) - cfg.run.y0 * c));
            err = fmax(err, fabs(col(&ts, r, SHIMMY_COL_GAMMA) - cfg.run.gamma0 * c));
        }
        /* amplitude 1e-4: gyroscopic terms are of second order, 1e-8 */
        CHECK(err < 1e-4 * 1e-3, "mode %d (%.3f Hz): max deviation %g", mode, om / (2 * M_PI), err);
        CHECK(s.energy_error < 1e-6, "free vibration conserves T' + U: %g", s.energy_error);
        shimmy_timeseries_free(&ts);
    }
}

static void test_mirror(void)
{
    shimmy_config a = base(), b;
    a.run.t_end = 1.0;
    a.run.y0 = 2e-3;
    a.run.gamma0 = 0.01;
    a.run.ydot0 = -0.05;
    b = a;
    b.gear.tv = -a.gear.tv;
    b.run.y0 = -a.run.y0;
    b.run.gamma0 = -a.run.gamma0;
    b.run.ydot0 = -a.run.ydot0;
    shimmy_timeseries ta = {0}, tb = {0};
    shimmy_summary sa, sb;
    if (run(&a, &ta, &sa) || run(&b, &tb, &sb))
        return;
    CHECK(ta.rows == tb.rows, "rows");
    double ey = 0, ex = 0, eg = 0;
    for (size_t r = 0; r < ta.rows && r < tb.rows; r++) {
        ex = fmax(ex, fabs(col(&ta, r, SHIMMY_COL_X) - col(&tb, r, SHIMMY_COL_X)));
        ey = fmax(ey, fabs(col(&ta, r, SHIMMY_COL_Y) + col(&tb, r, SHIMMY_COL_Y)));
        eg = fmax(eg, fabs(col(&ta, r, SHIMMY_COL_GAMMA) + col(&tb, r, SHIMMY_COL_GAMMA)));
    }
    CHECK(ey < 1e-3 * sa.max_abs_y, "y mirrored: %g of %g", ey, sa.max_abs_y);
    CHECK(eg < 1e-3 * sa.max_abs_gamma, "gamma mirrored: %g of %g", eg, sa.max_abs_gamma);
    CHECK(ex < 1e-3 * sa.max_abs_x, "x unchanged: %g of %g", ex, sa.max_abs_x);
    CHECK_NEAR(sa.spinup_time, sb.spinup_time, 1e-6, "spin-up unchanged by the mirror");
    shimmy_timeseries_free(&ta);
    shimmy_timeseries_free(&tb);
}

static void test_convergence(void)
{
    /* tolerance: the summary settles */
    shimmy_config cfg = base();
    cfg.run.t_end = 1.0;
    shimmy_summary s[3];
    double rtol[3] = {1e-6, 1e-8, 1e-10};
    for (int i = 0; i < 3; i++) {
        cfg.run.rtol = rtol[i];
        cfg.run.atol = rtol[i] * 1e-2;
        if (run(&cfg, NULL, &s[i]))
            return;
    }
    CHECK(fabs(s[1].spinup_time - s[2].spinup_time) < 1e-6, "spin-up vs rtol: %.9g %.9g",
          s[1].spinup_time, s[2].spinup_time);
    CHECK(fabs(s[1].max_abs_nx_after_spinup_g - s[2].max_abs_nx_after_spinup_g)
              < 1e-3 * s[2].max_abs_nx_after_spinup_g,
          "n_x after spin-up vs rtol: %.9g %.9g", s[1].max_abs_nx_after_spinup_g,
          s[2].max_abs_nx_after_spinup_g);
    CHECK(fabs(s[0].max_abs_ny_g - s[2].max_abs_ny_g) < 1e-2 * s[2].max_abs_ny_g,
          "n_y vs rtol: %.9g %.9g", s[0].max_abs_ny_g, s[2].max_abs_ny_g);
    CHECK(s[2].energy_error < s[0].energy_error, "energy error falls with rtol: %g %g",
          s[0].energy_error, s[2].energy_error);

    /* regularisation: halving delta, the lateral grip peak n_y moves less and less; n_x after
     * spin-up and the spin-up time (its threshold 1e-3 V is far above delta) settle */
    cfg = base();
    cfg.run.t_end = 0.9;
    cfg.contact.method = SHIMMY_FRICTION_EXACT; /* the law itself, free of table error */
    double t[4], nx[4], ny[4], d0 = 4e-4;
    for (int i = 0; i < 4; i++) {
        cfg.contact.spot.delta = d0 / pow(2, i);
        shimmy_summary si;
        if (run(&cfg, NULL, &si))
            return;
        t[i] = si.spinup_time;
        nx[i] = si.max_abs_nx_after_spinup_g;
        ny[i] = si.max_abs_ny_g;
    }
    double d1 = fabs(ny[1] - ny[0]), d2 = fabs(ny[2] - ny[1]), d3 = fabs(ny[3] - ny[2]);
    CHECK(d3 < d2 && d2 < d1, "n_y converges in delta: steps %g %g %g", d1, d2, d3);
    CHECK(d3 < 1e-3 * ny[3], "n_y settled to 1e-3: %g", d3 / ny[3]);
    CHECK(fabs(nx[3] - nx[2]) < 1e-3 * nx[3], "n_x after spin-up settled in delta: %g %g", nx[2],
          nx[3]);
    CHECK(fabs(t[3] - t[0]) < 1e-5 * t[3], "spin-up time independent of delta: %.9g %.9g", t[0],
          t[3]);
}

/* the analytic Jacobian against central differences of the right-hand side */
static void test_jacobian(void)
{
    shimmy_config cfg = base();
    shimmy_error err;
    shimmy_friction *fr = NULL;
    cfg.contact.method = SHIMMY_FRICTION_EXACT;
    CHECK(shimmy_simulate_friction(&cfg, &fr, &err) == 0, "friction: %s", err.message);
    if (!fr)
        return;
    sim_data sd;
    CHECK(sim_setup(&sd, &cfg, fr, &err) == 0, "setup");
    srand(7);
    double worst = 0;
    for (int trial = 0; trial < 60; trial++) {
        double s[NSIM_MAX] = {0};
        double u = (double)rand() / RAND_MAX;
        s[0] = 0.01 * (u - 0.5);
        s[1] = 0.004 * ((double)rand() / RAND_MAX - 0.5);
        s[2] = 0.04 * ((double)rand() / RAND_MAX - 0.5);
        s[4] = 0.5 * ((double)rand() / RAND_MAX - 0.5);
        s[5] = 0.2 * ((double)rand() / RAND_MAX - 0.5);
        s[6] = 2.0 * ((double)rand() / RAND_MAX - 0.5);
        /* half of them sliding fast, half near rolling (slip of a few delta) */
        double w = trial % 2 ? 30.0 * (double)rand() / RAND_MAX : 0.01 * ((double)rand() / RAND_MAX - 0.5);
        if (trial % 2 == 0) {
            s[4] *= 1e-2;
            s[5] *= 1e-2;
            s[6] *= 1e-2;
        }
        s[7] = (cfg.run.V + s[4] - sd.gear.tc * s[6] - w) / sd.gear.R;
        double J[NSIM_MAX][NSIM_MAX];
        CHECK(sim_jacobian_dense(&sd, 0.1, s, J) == 0, "jacobian");
        for (int j = 0; j < 8; j++) {
            double sp[NSIM_MAX], sm[NSIM_MAX], fp[4], fm[4], h;
            memcpy(sp, s, sizeof sp);
            memcpy(sm, s, sizeof sm);
            h = (j >= 4 ? 1e-8 : 1e-6) * (fabs(s[j]) + (j >= 4 ? 1e-2 : 1e-4));
            sp[j] += h;
            sm[j] -= h;
            sim_loads l;
            sim_eval(&sd, 0.1, sp, &l, fp);
            sim_eval(&sd, 0.1, sm, &l, fm);
            for (int i = 0; i < 4; i++) {
                double fd = (fp[i] - fm[i]) / (2 * h);
                double rowmax = 0;
                for (int jj = 0; jj < 8; jj++)
                    rowmax = fmax(rowmax, fabs(J[4 + i][jj]));
                double scale = 1e-3 * (fabs(fd) + fabs(J[4 + i][j])) + 1e-4 * rowmax;
                double e = fabs(fd - J[4 + i][j]) / scale;
                worst = fmax(worst, e);
                CHECK(e < 1, "dqdd_%d/ds_%d (trial %d, w %g): analytic %g, differences %g", i, j,
                      trial, w, J[4 + i][j], fd);
            }
        }
    }
    printf("jacobian: worst scaled difference %.3g\n", worst);
    shimmy_friction_delete(fr);
}

static void test_beat_detector(void)
{
    size_t n = 4000;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
    for (size_t i = 0; i < n; i++) {
        t[i] = 1e-3 * (double)i;
        /* two close frequencies, 10 and 11.4 Hz: beat period 1/1.4 = 0.714 s */
        y[i] = sin(2 * M_PI * 10 * t[i]) + 0.6 * sin(2 * M_PI * 11.4 * t[i] + 0.3) + 0.001;
        z[i] = exp(-t[i]) * sin(2 * M_PI * 10 * t[i]);
    }
    double p = sim_beat_period(t, y, n);
    CHECK(fabs(p - 1 / 1.4) < 0.05 * (1 / 1.4), "beat period %g vs %g", p, 1 / 1.4);
    CHECK(isnan(sim_beat_period(t, z, n)), "a decaying sine has no beat");
    free(t);
    free(y);
    free(z);
}

static void test_failures(void)
{
    shimmy_config cfg = base();
    shimmy_summary s;
    shimmy_error err = {0};
    cfg.run.gamma0 = 40; /* far outside the linear model: M(q) not positive definite */
    int st = shimmy_simulate(&cfg, NULL, &s, &err);
    CHECK(st == SHIMMY_ESOLVER, "solver failure reported (%d)", st);
    CHECK(strstr(err.message, "t = ") && strstr(err.message, "gamma = 40"), "message: %s",
          err.message);
    cfg = base();
    cfg.run.output_step = 0;
    CHECK(shimmy_simulate(&cfg, NULL, &s, &err) == SHIMMY_EINVAL, "output_step 0 rejected");
    /* more rows than a run buffers: the file and the keys that set their number named */
    cfg = base();
    cfg.run.output_step = 1e-7;
    CHECK(shimmy_simulate(&cfg, NULL, &s, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "RG-1 (examples/rg1.ini): [run] t_end = ") &&
              strstr(err.message, "output_step = 1e-07 s") &&
              strstr(err.message, "expected at most 1e+07 (raise run.output_step or lower "
                                  "run.t_end)"),
          "too many rows: %s", err.message);
    cfg = base();
    shimmy_friction *fr = NULL;
    cfg.contact.method = SHIMMY_FRICTION_PADE;
    CHECK(shimmy_simulate_friction(&cfg, &fr, &err) == 0, "pade: %s", err.message);
    cfg.contact.method = SHIMMY_FRICTION_EXACT;
    CHECK(shimmy_simulate_prepared(&cfg, fr, NULL, &s, &err) == SHIMMY_EINVAL,
          "a law of another method is refused");
    shimmy_friction_delete(fr);
}

/* runs share nothing: two threads give the serial answer bit for bit */
static void test_threads(void)
{
    shimmy_config cfg[2] = {base(), base()};
    cfg[0].run.t_end = cfg[1].run.t_end = 0.8;
    cfg[1].contact.spot.f1 = 0.7;
    shimmy_summary ser[2], par[2];
    shimmy_friction *fr = NULL;
    shimmy_error err;
    CHECK(shimmy_simulate_friction(&cfg[0], &fr, &err) == 0, "friction");
    for (int i = 0; i < 2; i++)
        shimmy_simulate_prepared(&cfg[i], fr, NULL, &ser[i], NULL);
    int bad = 0;
#pragma omp parallel for num_threads(2) reduction(+ : bad)
    for (int i = 0; i < 2; i++)
        bad += shimmy_simulate_prepared(&cfg[i], fr, NULL, &par[i], NULL) != 0;
    CHECK(bad == 0, "parallel runs");
    for (int i = 0; i < 2; i++) {
        CHECK(ser[i].spinup_time == par[i].spinup_time && ser[i].max_abs_y == par[i].max_abs_y
                  && ser[i].steps == par[i].steps,
              "thread %d: same answer", i);
    }
    CHECK(par[1].spinup_time < par[0].spinup_time, "larger f1 spins up sooner");
    shimmy_friction_delete(fr);
}

int main(void)
{
    test_beat_detector();
    test_rg1();
    test_stiff_gear();
    test_free_vibration();
    test_mirror();
    test_jacobian();
    test_convergence();
    test_failures();
    test_threads();
    return check_report("test_simulate");
}
