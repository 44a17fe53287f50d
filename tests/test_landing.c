/* The landing impact (src/landing.c and its use by the simulation): closed forms, energy,
 * equilibrium, Appendix D, convergence, bounce and bottoming, the force laws, bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "landing_internal.h"
#include "shimmy.h"
#include "sim_internal.h"

enum { NQ = SHIMMY_NQ };

static const char *source_dir(void)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    return d ? d : ".";
}

/* RG-1L (examples/rg1_landing.ini) with overrides. */
static shimmy_config rg1l(int n, const char *const *sets)
{
    char path[4096];
    shimmy_config cfg;
    shimmy_error err = {0};
    snprintf(path, sizeof path, "%s/examples/rg1_landing.ini", source_dir());
    int rc = shimmy_config_load(path, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,
                                &cfg, &err);
    if (rc == SHIMMY_OK && n)
        rc = shimmy_config_set_all(&cfg, sets, n, &err);
    if (rc != SHIMMY_OK) {
        fprintf(stderr, "RG-1L: %s\n", err.message);
        exit(1);
    }
    return cfg;
}

/* Locked strut, linear undamped tyre, lift = weight: delta = (v/Omega) sin(Omega t). */
static void test_locked_closed_form(void)
{
    const char *sets[] = {"strut.locked=yes", "tyre_vertical.damping=0", "run.t_end=0.4",
                          "run.rtol=1e-10", "run.atol=1e-12"};
    shimmy_config cfg = rg1l(5, sets);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(model && shimmy_sim_make(model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    if (!sim)
        return;
    double M = cfg.landing.landing_mass + cfg.gear.m, k = cfg.tyre_vertical.stiffness;
    double v = cfg.landing.landing_sink_speed, W = sqrt(k / M);
    CHECK(shimmy_sim_state_count(sim) == SHIMMY_NSTATE_LANDING, "12 states");
    CHECK(shimmy_sim_column_count(sim) == SHIMMY_NCOL, "every column");
    double worst = 0;
    for (int i = 1; i <= 40; i++) {
        double t = 0.005 * i, row[SHIMMY_NCOL];
        CHECK(shimmy_sim_advance(sim, t, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
        shimmy_sim_outputs(sim, row, &err);
        double delta = v / W * sin(W * t), N = delta > 0 ? k * delta : 0.0;
        worst = fmax(worst, fabs(row[SHIMMY_COL_N] - N) / (v * sqrt(k * M)));
        CHECK(row[SHIMMY_COL_STROKE] == 0.0 && row[SHIMMY_COL_STROKE_DOT] == 0.0,
              "the locked strut does not move");
        CHECK_NEAR(row[SHIMMY_COL_DELTA_DOT], delta > 0 || t < M_PI / W ? v * cos(W * t) : -v,
                   1e-6 * v, "delta_dot");
    }
    printf("locked strut: N against the closed form within %.3g of its peak\n", worst);
    CHECK(worst < 1e-6, "N(t) = k (v/Omega) sin(Omega t): %.3g", worst);
    shimmy_sim_delete(sim);

    shimmy_summary sum;
    CHECK(shimmy_simulate(&cfg, NULL, &sum, &err) == SHIMMY_OK, "simulate: %s", err.message);
    CHECK_NEAR(sum.max_N, v * sqrt(k * M), 1e-6 * v * sqrt(k * M), "peak N = v sqrt(k M)");
    CHECK_NEAR(sum.t_max_N, M_PI / (2 * W), 1e-4 * M_PI / W, "peak at pi / (2 Omega)");
    CHECK_NEAR(sum.t_liftoff, M_PI / W, 1e-7 * M_PI / W, "lift-off at pi / Omega (a root)");
    CHECK(sum.liftoffs == 1 && sum.bottomings == 0, "one lift-off, no bottoming");
    CHECK(sum.max_stroke == 0.0, "no stroke");
    shimmy_model_delete(model);
}

/* Energy balance of the whole system at every output time, and its convergence in rtol. */
static void test_energy_and_convergence(void)
{
    double err_at[3], drag[3], back[3], Nmax[3];
    const char *rtols[3] = {"run.rtol=1e-6", "run.rtol=1e-8", "run.rtol=1e-10"};
    for (int i = 0; i < 3; i++) {
        const char *sets[] = {rtols[i], "run.atol=1e-12", "run.t_end=0.6"};
        shimmy_config cfg = rg1l(3, sets);
        shimmy_timeseries ts = {0};
        shimmy_sim_options opt = {.series = &ts};
        shimmy_summary sum;
        shimmy_error err = {0};
        CHECK(shimmy_simulate(&cfg, &opt, &sum, &err) == SHIMMY_OK, "simulate: %s", err.message);
        CHECK(ts.columns == SHIMMY_NCOL, "landing columns");
        double worst = 0, scale = 0;
        for (size_t r = 0; r < ts.rows; r++) {
            const double *row = ts.data + r * SHIMMY_NCOL;
            worst = fmax(worst, fabs(row[SHIMMY_COL_ENERGY_RESIDUAL]));
            scale = fmax(scale, row[SHIMMY_COL_STRUT_DISSIPATION] + row[SHIMMY_COL_TYRE_DISSIPATION] +
                                    row[SHIMMY_COL_FRICTION_DISSIPATION]);
            CHECK(row[SHIMMY_COL_STRUT_DISSIPATION] >= -1e-9 * scale &&
                      row[SHIMMY_COL_TYRE_DISSIPATION] >= -1e-9 * scale,
                  "dissipation never negative (row %zu)", r);
        }
        err_at[i] = worst / scale;
        drag[i] = sum.spinup_drag;
        back[i] = sum.springback_drag;
        Nmax[i] = sum.max_N;
        printf("rtol %s: energy residual %.3g of the energy dissipated, %ld steps\n", rtols[i] + 9,
               err_at[i], sum.steps);
        CHECK(isfinite(sum.strut_efficiency) && sum.strut_efficiency > 0.5 &&
                  sum.strut_efficiency < 1.0,
              "efficiency %g", sum.strut_efficiency);
        shimmy_timeseries_free(&ts);
    }
    CHECK(err_at[0] < 1e-4 && err_at[1] < 1e-6 && err_at[2] < 1e-8,
          "energy balance to solver tolerance: %.3g %.3g %.3g", err_at[0], err_at[1], err_at[2]);
    double d1 = fabs(drag[1] - drag[2]) / drag[2], b1 = fabs(back[1] - back[2]) / back[2];
    double n1 = fabs(Nmax[1] - Nmax[2]) / Nmax[2], d0 = fabs(drag[0] - drag[2]) / drag[2];
    printf("convergence: spin-up drag %.3g, spring-back %.3g, peak N %.3g (rtol 1e-8 vs 1e-10)\n",
           d1, b1, n1);
    CHECK(d1 < 1e-6 && b1 < 1e-5 && n1 < 1e-7 && d1 <= d0 + 1e-12, "loads converge in rtol");
}

/* No lift and no sink speed: the aircraft settles on the strut where F_air = m_s g (the
 * orifices narrowed so that the oil's quadratic damping settles it in 30 s). */
static void test_static_equilibrium(void)
{
    const char *sets[] = {"landing.lift_ratio=0", "landing.landing_sink_speed=0",
                          "strut.orifice_area=1e-4", "strut.recoil_orifice_area=1e-4",
                          "run.speed=5", "run.t_end=30", "run.output_step=0.01"};
    shimmy_config cfg = rg1l(7, sets);
    shimmy_timeseries ts = {0};
    shimmy_sim_options opt = {.series = &ts};
    shimmy_summary sum;
    shimmy_error err = {0};
    CHECK(shimmy_simulate(&cfg, &opt, &sum, &err) == SHIMMY_OK, "simulate: %s", err.message);
    landing_model m;
    CHECK(landing_model_init(&m, &cfg, &err) == SHIMMY_OK, "landing model");
    /* F_air(s*) = m_s g solved by bisection, independently of the run */
    double lo = 0, hi = m.smax, msg = m.ms * LANDING_G;
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        *(landing_air_force(&m, mid) < msg ? &lo : &hi) = mid;
    }
    double s_star = 0.5 * (lo + hi), delta_star = m.M * LANDING_G / m.kt, worst = 0;
    for (size_t r = ts.rows - 200; r < ts.rows; r++) { /* the last 2 s */
        const double *row = ts.data + r * SHIMMY_NCOL;
        worst = fmax(worst, fabs(row[SHIMMY_COL_STROKE] - s_star) / s_star);
        CHECK_NEAR(row[SHIMMY_COL_DELTA], delta_star, 2e-3 * delta_star, "tyre at M g / k_t");
        CHECK_NEAR(row[SHIMMY_COL_AIR_FORCE], msg, 3e-3 * msg, "F_air = m_s g");
    }
    printf("static equilibrium: stroke within %.3g of s* = %.6g m\n", worst, s_star);
    CHECK(worst < 2e-3, "stroke settles at s* (%.3g)", worst);
    shimmy_timeseries_free(&ts);
}

/* Part 23 Appendix D: a rigid gear under a linear load ramp, h = 0. */
static void test_appendix_d(void)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == SHIMMY_OK, "rg1");
    const char *sets[] = {"gear.c_x=1e10", "gear.c_y=1e10", "gear.c_gamma=1e10",
                          "contact.rolling_h=0", "contact.method=exact", "contact.load=ramp",
                          "contact.load_initial=0", "contact.load_rise_time=0.1",
                          "contact.normal_load=2e5", "run.rtol=1e-9", "run.atol=1e-12"};
    CHECK(shimmy_config_set_all(&cfg, sets, 11, &err) == SHIMMY_OK, "sets: %s", err.message);
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(model && shimmy_sim_make(model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    if (!sim)
        return;
    while (isnan(shimmy_sim_spinup_time(sim)) && shimmy_sim_time(sim) < 0.2)
        CHECK(shimmy_sim_step(sim, 0.2, &err) == SHIMMY_OK, "step: %s", err.message);
    double J = cfg.gear.Jy0, R = cfg.gear.R, f = cfg.contact.spot.f1, F = 2e5, ts = 0.1;
    /* spin-up counts from w = max(delta, 1e-3 V): the wheel then turns at (V - w) / R */
    double Vw = cfg.run.V - sim_spinup_slip(&cfg);
    double t_su = sqrt(2 * J * Vw * ts / (f * R * R * F)), F_H = sqrt(2 * J * Vw * f * F / ts) / R;
    double row[SHIMMY_NCOL];
    shimmy_sim_outputs(sim, row, &err);
    printf("Appendix D: spin-up %.9g s (closed form %.9g), drag %.6g N (%.6g)\n",
           shimmy_sim_spinup_time(sim), t_su, -row[SHIMMY_COL_FX], F_H);
    CHECK_NEAR(shimmy_sim_spinup_time(sim), t_su, 1e-6 * t_su, "spin-up time t_su");
    CHECK_NEAR(-row[SHIMMY_COL_FX], F_H, 1e-5 * F_H, "friction drag F_H,max at t_su");
    CHECK_NEAR(-row[SHIMMY_COL_AXLE_DRAG], F_H, 1e-4 * F_H, "axle drag of the rigid gear");
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* A hard landing bottoms the strut; RG-1L bounces: both accounted, neither a failure. */
static void test_bottoming_and_bounce(void)
{
    shimmy_summary sum;
    shimmy_error err = {0};
    shimmy_config cfg = rg1l(0, NULL);
    CHECK(shimmy_simulate(&cfg, NULL, &sum, &err) == SHIMMY_OK, "RG-1L: %s", err.message);
    CHECK(sum.liftoffs >= 1 && sum.t_liftoff > sum.t_max_stroke && sum.bottomings == 0,
          "RG-1L bounces after its largest stroke (%ld at %g s)", sum.liftoffs, sum.t_liftoff);
    CHECK(sum.spinup_time < sum.t_liftoff && sum.t_spinup_drag < sum.spinup_time &&
              sum.t_springback > sum.spinup_time,
          "spin-up in the first compression, spring-back after it");
    CHECK(sum.drag_ratio > 0.25, "drag above 25 %% of the vertical load: %g", sum.drag_ratio);
    const char *hard[] = {"landing.landing_sink_speed=6"};
    cfg = rg1l(1, hard);
    CHECK(shimmy_simulate(&cfg, NULL, &sum, &err) == SHIMMY_OK, "6 m/s: %s", err.message);
    CHECK(sum.bottomings >= 1 && sum.max_stroke > cfg.strut.stroke_max,
          "6 m/s bottoms the strut (%ld, stroke %g m)", sum.bottomings, sum.max_stroke);
    CHECK(isfinite(sum.energy_error) && sum.energy_error < 1e-3, "energy %g", sum.energy_error);
    /* a tyre crushed to its rim: the solver's failure, with the vertical state, not a NaN */
    const char *crush[] = {"landing.landing_sink_speed=20", "landing.landing_mass=1e6"};
    cfg = rg1l(2, crush);
    CHECK(shimmy_simulate(&cfg, NULL, &sum, &err) == SHIMMY_ESOLVER &&
              strstr(err.message, "tyre deflection"),
          "crushed: %s", err.message);
}

/* A two-pair force table of slope k_t is the linear tyre, to the bit. */
static void test_tyre_table_and_laws(void)
{
    const char *lin[] = {"run.t_end=0.3"};
    const char *tab[] = {"run.t_end=0.3", "tyre_vertical.force_table=0:0, 1:1.6e6",
                         "tyre_vertical.damping_ratio=0.02"};
    shimmy_config a = rg1l(1, lin), b = rg1l(3, tab);
    shimmy_summary sa, sb;
    shimmy_error err = {0};
    CHECK(isnan(b.tyre_vertical.stiffness) && b.tyre_vertical.force_table.n == 2, "table set");
    CHECK(shimmy_simulate(&a, NULL, &sa, &err) == 0 && shimmy_simulate(&b, NULL, &sb, &err) == 0,
          "runs: %s", err.message);
    CHECK(sa.max_N == sb.max_N && sa.spinup_time == sb.spinup_time && sa.steps == sb.steps,
          "the same run: %.17g %.17g", sa.max_N, sb.max_N);
    /* energies are the integrals of their forces (Simpson) */
    const char *curved[] = {"tyre_vertical.force_table=0:0, 0.02:2e4, 0.05:9e4, 0.1:3e5"};
    shimmy_config c = rg1l(1, curved);
    landing_model m;
    CHECK(landing_model_init(&m, &c, &err) == SHIMMY_OK, "model");
    for (int n = 0; n < 2; n++) {
        if (n)
            m.n = 1.0; /* the isothermal branch */
        double e = 0, s1 = 0.35, et = 0, d1 = 0.13;
        int K = 2600; /* the table's nodes on the grid: Simpson exact on each segment */
        for (int i = 0; i < K; i++) {
            double x0 = s1 * i / K, x1 = s1 * (i + 1) / K;
            e += (x1 - x0) / 6 * (landing_air_force(&m, x0) +
                                  4 * landing_air_force(&m, 0.5 * (x0 + x1)) +
                                  landing_air_force(&m, x1));
            double y0 = d1 * i / K, y1 = d1 * (i + 1) / K;
            et += (y1 - y0) / 6 * (landing_tyre_force(&m, y0) +
                                   4 * landing_tyre_force(&m, 0.5 * (y0 + y1)) +
                                   landing_tyre_force(&m, y1));
        }
        CHECK_NEAR(landing_air_energy(&m, s1), e, 1e-9 * e, "air energy");
        CHECK_NEAR(landing_tyre_energy(&m, d1), et, 1e-9 * et, "tyre energy past the table");
    }
    CHECK_NEAR(landing_tyre_force(&m, 0.13), 3e5 + 0.03 * (3e5 - 9e4) / 0.05, 1e-6,
               "the last slope goes on");
    CHECK(landing_tyre_force(&m, -0.01) == 0.0, "no force off the runway");
}

/* A one-pair metering pin is the fixed orifice, to the bit; a pin that closes with stroke
 * stiffens the end of the stroke; bearing friction heats the strut and keeps the balance. */
static void test_pin_and_bearings(void)
{
    const char *fixed[] = {"run.t_end=0.4"};
    const char *pin1[] = {"run.t_end=0.4", "strut.orifice_table=0:7.9e-4"};
    const char *pin[] = {"run.t_end=0.4", "strut.orifice_table=0:7.9e-4, 0.2:7.9e-4, 0.4:3e-4"};
    const char *bear[] = {"run.t_end=0.4", "strut.bearing_friction=0.1", "strut.bearing_lever=0.3",
                          "strut.bearing_spacing=0.4", "run.rtol=1e-8", "run.atol=1e-12"};
    shimmy_summary a, b, c, d;
    shimmy_error err = {0};
    shimmy_config ca = rg1l(1, fixed), cb = rg1l(2, pin1), cc = rg1l(2, pin), cd = rg1l(6, bear);
    CHECK(isnan(cb.strut.orifice_area) && cb.strut.orifice_table.n == 1, "pin set");
    CHECK(shimmy_simulate(&ca, NULL, &a, &err) == 0 && shimmy_simulate(&cb, NULL, &b, &err) == 0 &&
              shimmy_simulate(&cc, NULL, &c, &err) == 0 && shimmy_simulate(&cd, NULL, &d, &err) == 0,
          "runs: %s", err.message);
    CHECK(a.max_stroke == b.max_stroke && a.steps == b.steps, "a constant pin is the orifice");
    CHECK(c.max_stroke < a.max_stroke - 1e-3 && c.max_strut_force >= a.max_strut_force,
          "a pin closing past 0.2 m stops the stroke sooner: %g < %g m (peak force %g, %g N, "
          "reached before 0.2 m)",
          c.max_stroke, a.max_stroke, c.max_strut_force, a.max_strut_force);
    CHECK(d.max_stroke < a.max_stroke && d.energy_error < 1e-6,
          "bearing friction: stroke %g < %g, energy %g", d.max_stroke, a.max_stroke,
          d.energy_error);
}

/* The Jacobian's vertical columns against central differences of the right-hand side. */
static void test_landing_jacobian(void)
{
    const char *sets[] = {"contact.method=exact", "strut.bearing_friction=0.1",
                          "strut.bearing_lever=0.3", "strut.bearing_spacing=0.4"};
    shimmy_config cfg = rg1l(4, sets);
    shimmy_error err = {0};
    shimmy_friction *fr = NULL;
    CHECK(shimmy_simulate_friction(&cfg, &fr, &err) == 0, "friction: %s", err.message);
    sim_data sd;
    CHECK(fr && sim_setup(&sd, &cfg, fr, &err) == 0, "setup: %s", err.message);
    if (!fr)
        return;
    double s[NSIM_MAX] = {0.002, 0.001, 0.01, 0, 0.1, 0.05, 0.3, 0};
    s[NQ + SHIMMY_BETA] = (cfg.run.V - 3.0) / 0.42;
    s[SIM_DELTA] = 0.04; /* in contact, mid-stroke, compressing */
    s[SIM_STROKE] = 0.12;
    s[SIM_DELTA_DOT] = 1.5;
    s[SIM_STROKE_DOT] = 2.0;
    double J[NSIM_MAX][NSIM_MAX];
    CHECK(sim_jacobian_dense(&sd, 0.05, s, J) == 0, "jacobian");
    int cols[4] = {SIM_DELTA, SIM_STROKE, SIM_DELTA_DOT, SIM_STROKE_DOT};
    int rows[6] = {NQ, NQ + 1, NQ + 2, NQ + 3, SIM_DELTA_DOT, SIM_STROKE_DOT};
    for (int c = 0; c < 4; c++) {
        int j = cols[c];
        double sp[NSIM_MAX], sm[NSIM_MAX], h = 1e-6 * (fabs(s[j]) + 1e-2);
        memcpy(sp, s, sizeof sp);
        memcpy(sm, s, sizeof sm);
        sp[j] += h;
        sm[j] -= h;
        sim_loads lp, lm;
        double fp[NQ], fm[NQ];
        sim_eval(&sd, 0.05, sp, &lp, fp);
        sim_eval(&sd, 0.05, sm, &lm, fm);
        double dp[6] = {fp[0], fp[1], fp[2], fp[3], lp.v.dd_acc, lp.v.ds_acc};
        double dm[6] = {fm[0], fm[1], fm[2], fm[3], lm.v.dd_acc, lm.v.ds_acc};
        for (int r = 0; r < 6; r++) {
            double fd = (dp[r] - dm[r]) / (2 * h), an = J[rows[r]][j];
            double scale = 1e-4 * (fabs(fd) + fabs(an)) + 1e-6;
            CHECK(fabs(fd - an) <= scale, "d row %d / d col %d: %g vs differences %g", rows[r], j,
                  an, fd);
        }
    }
    CHECK(J[SIM_DELTA][SIM_DELTA_DOT] == 1 && J[SIM_STROKE][SIM_STROKE_DOT] == 1, "positions");
    shimmy_friction_delete(fr);
}

/* Save and restore replay the roots of lift-off and the counters to the bit. */
static void test_save_restore(void)
{
    shimmy_config cfg = rg1l(0, NULL);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0, "model: %s", err.message);
    CHECK(model && shimmy_sim_make(model, &a, &err) == 0 && shimmy_sim_make(model, &b, &err) == 0,
          "sims");
    if (!b)
        return;
    shimmy_sim_advance(a, 0.3, NULL, &err);
    size_t size = shimmy_sim_state_size(a), written = 0;
    void *buf = malloc(size);
    CHECK(shimmy_sim_save(a, buf, size, &written, &err) == 0, "save: %s", err.message);
    shimmy_sim_advance(a, 0.7, NULL, &err);
    CHECK(shimmy_sim_restore(b, buf, size, &err) == 0, "restore: %s", err.message);
    shimmy_sim_advance(b, 0.7, NULL, &err);
    double sa[SHIMMY_NSTATE_LANDING], sb[SHIMMY_NSTATE_LANDING];
    shimmy_sim_state(a, sa);
    shimmy_sim_state(b, sb);
    CHECK(memcmp(sa, sb, sizeof sa) == 0, "restored and continued = straight through");
    CHECK(sa[SHIMMY_DELTA] < 0, "the wheel is off the runway at 0.7 s (%g m)", sa[SHIMMY_DELTA]);
    double N;
    CHECK(shimmy_sim_set_input(a, SHIMMY_INPUT_NORMAL_LOAD, 1e4, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "tyre"),
          "a landing refuses a load input: %s", err.message);
    CHECK(shimmy_sim_output(a, "stroke", &N, &err) == 0 && N == sa[SHIMMY_STROKE], "stroke");
    CHECK(shimmy_sim_input(a, SHIMMY_INPUT_NORMAL_LOAD) == 0.0, "no load in the air");
    /* reset to a given state: 12 values */
    double st[SHIMMY_NSTATE_LANDING] = {0, 0, 0, 0, 0, 0, 0, cfg.run.V / 0.4, 0.05, 0.2, 0, 0};
    CHECK(shimmy_sim_reset_state(a, 0.0, st, &err) == 0, "reset_state: %s", err.message);
    shimmy_sim_state(a, sa);
    CHECK(memcmp(sa, st, sizeof st) == 0, "state as given");
    free(buf);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
    /* a given-load model has no landing columns */
    CHECK(shimmy_config_rg1(&cfg, &err) == 0 && shimmy_model_make(&cfg, &model, &err) == 0 &&
              shimmy_sim_make(model, &a, &err) == 0,
          "rg1 sim");
    CHECK(shimmy_sim_output(a, "stroke", &N, &err) == SHIMMY_EINVAL && strstr(err.message, "landing"),
          "stroke of a given load refused: %s", err.message);
    shimmy_sim_delete(a);
    shimmy_model_delete(model);
}

/* Bad configurations: each a clear error naming the file, section or key. */
static void test_bad_input(void)
{
    char path[4096], *text = NULL;
    snprintf(path, sizeof path, "%s/examples/rg1_landing.ini", source_dir());
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL, "open %s", path);
    if (!f)
        return;
    text = calloc(1, 1 << 16);
    size_t n = fread(text, 1, (1 << 16) - 1, f);
    fclose(f);
    text[n] = '\0';
    struct {
        const char *from, *to, *expect;
    } cases[] = {
        {"[strut]", "[strut_x]", "unknown section"},
        {"\nload = landing", "\nload = constant\nnormal_load = 1e4", "is not 'landing'"},
        {"orifice_area = 7.9e-4", "orifice_area = 7.9e-4\norifice_table = 0:1e-3, 0.4:5e-4",
         "both given"},
        {"orifice_area = 7.9e-4", "", "orifice_table"},
        {"stiffness = 1.6e6", "force_table = 0.01:1e4, 0.1:2e5", "0:0"},
        {"stiffness = 1.6e6", "force_table = 0:0, 0.05:1e5, 0.1:9e4", "rise"},
        {"air_volume = 0.012", "air_volume = 0.007", "air left at full stroke"},
        {"takeoff_mass = 9200", "", NULL},
        {"damping_ratio = 0.02", "damping_ratio = 0.02\ndamping = 600", "both given"},
        {"air_pressure = 2.0e6", "air_pressure = 9e4", "atmospheric"},
        {"polytropic_exponent = 1.1", "polytropic_exponent = 2", "polytropic_exponent"},
        {"discharge_coefficient = 0.7", "bearing_lever = 0.3\ndischarge_coefficient = 0.7",
         "bearing_friction"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        char *p = strstr(text, cases[i].from);
        CHECK(p != NULL, "case %zu: '%s' in the file", i, cases[i].from);
        if (!p)
            continue;
        char *edited = malloc(n + strlen(cases[i].to) + 1);
        size_t head = (size_t)(p - text);
        memcpy(edited, text, head);
        strcpy(edited + head, cases[i].to);
        strcat(edited, p + strlen(cases[i].from));
        shimmy_config cfg;
        shimmy_error err = {0};
        int rc = shimmy_config_load_string(edited, "landing.ini", SHIMMY_NEED_CONTACT, &cfg, &err);
        if (!cases[i].expect) {
            CHECK(rc == SHIMMY_OK, "case %zu accepted: %s", i, err.message);
            CHECK(shimmy_config_set(&cfg, "landing.weight=takeoff", &err) == SHIMMY_ECONFIG &&
                      strstr(err.message, "takeoff_mass"),
                  "take-off weight without its mass: %s", err.message);
        }
        else
            CHECK(rc == SHIMMY_ECONFIG && strstr(err.message, cases[i].expect) &&
                      strstr(err.message, "landing.ini"),
                  "case %zu: '%s' in: %s", i, cases[i].expect, err.message);
        free(edited);
    }
    /* the landing sections are refused without load = landing, and needed with it */
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == 0, "rg1");
    CHECK(shimmy_config_set(&cfg, "contact.load=landing", &err) == SHIMMY_ECONFIG &&
              strstr(err.message, "missing section [landing]"),
          "load = landing without its sections: %s", err.message);
    cfg = rg1l(0, NULL);
    CHECK(cfg.contact.spot.N == (8000 + 150) * 9.80665, "nominal load: the static load %g",
          cfg.contact.spot.N);
    CHECK(shimmy_config_set(&cfg, "landing.weight=takeoff", &err) == SHIMMY_OK &&
              shimmy_landing_sprung_mass(&cfg) == 9200 && shimmy_landing_sink_speed(&cfg) == 1.83,
          "the take-off condition: %s", err.message);
    free(text);
}

int main(void)
{
    test_locked_closed_form();
    test_energy_and_convergence();
    test_static_equilibrium();
    test_appendix_d();
    test_bottoming_and_bounce();
    test_tyre_table_and_laws();
    test_pin_and_bearings();
    test_landing_jacobian();
    test_save_restore();
    test_bad_input();
    return check_report("test_landing");
}
