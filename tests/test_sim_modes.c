/* The switches between stick and slip of stick = setvalued (sim_modes.c) on RG-1: the energy
 * balance closes across every switch and friction never does positive work; while stuck the
 * slip stays 0 and the wrench inside W; spin-up ends where w reaches 0; the regularised law
 * approaches the set-valued trajectory as delta -> 0; save/restore replays it to the bit;
 * chattering stops the run with an error (fault injected); every refusal. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"
#include "sim_internal.h"

static shimmy_config rg1(double t_end, const char *stick)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == SHIMMY_OK, "RG-1: %s", err.message);
    char set[64];
    snprintf(set, sizeof set, "contact.stick=%s", stick);
    CHECK(shimmy_config_set(&cfg, set, &err) == SHIMMY_OK, "%s: %s", set, err.message);
    cfg.run.t_end = t_end;
    return cfg;
}

static shimmy_sim *make_sim(const shimmy_config *cfg, shimmy_model **model)
{
    shimmy_error err = {0};
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(cfg, model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(*model && shimmy_sim_make(*model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    return sim;
}

static double output(shimmy_sim *sim, const char *name)
{
    double v = NAN;
    shimmy_error err = {0};
    CHECK(shimmy_sim_output(sim, name, &v, &err) == SHIMMY_OK, "%s: %s", name, err.message);
    return v;
}

/* Step through RG-1 with single steps: at every step the energy balance, friction's account,
 * and in stick phases the constraint and W; at every switch the residual goes on unbroken. */
static void test_steps_across_switches(void)
{
    shimmy_config cfg = rg1(1.3, "setvalued");
    shimmy_model *model = NULL;
    shimmy_sim *sim = make_sim(&cfg, &model);
    shimmy_error err = {0};
    double scale = 0, worst_resid = 0, worst_jump = 0, worst_drop = 0, worst_slip = 0;
    double worst_rho = 0, prev_resid = 0, prev_fric = 0, w_at_spinup = NAN;
    int switches = 0, stuck_steps = 0, was = shimmy_sim_sticks(sim), spun = 0;
    long phases = 0;
    while (shimmy_sim_time(sim) < cfg.run.t_end) {
        if (shimmy_sim_step(sim, cfg.run.t_end, &err) != SHIMMY_OK) {
            CHECK(0, "step at t = %g: %s", shimmy_sim_time(sim), err.message);
            break;
        }
        const double resid = output(sim, "energy_residual");
        const double fric = output(sim, "friction_dissipation");
        scale = fmax(scale, output(sim, "work_aircraft"));
        worst_resid = fmax(worst_resid, fabs(resid));
        worst_drop = fmax(worst_drop, prev_fric - fric); /* friction heat never falls */
        const int now = shimmy_sim_sticks(sim);
        if (now != was) {
            switches++;
            worst_jump = fmax(worst_jump, fabs(resid - prev_resid));
        }
        if (!spun && !isnan(shimmy_sim_spinup_time(sim))) {
            spun = 1;
            w_at_spinup = output(sim, "w");
        }
        if (now) {
            stuck_steps++;
            const double *s = sim->now.s;
            worst_slip = fmax(worst_slip, sim_slip_speed(&sim->sd, sim->now.t, s));
            double w[3], rho, u[3];
            CHECK(sim_stick_limit(&sim->sd, sim->now.t, s, w, &rho, u) == 0,
                  "the ray of a stuck wrench at t = %g", sim->now.t);
            worst_rho = fmax(worst_rho, rho);
        }
        was = now;
        prev_resid = resid;
        prev_fric = fric;
    }
    phases = shimmy_sim_stick_phases(sim);
    printf("RG-1 setvalued to 1.3 s: %d switches, %ld stick phases, %d stuck steps; residual "
           "%.3g J of %.3g J, its largest jump at a switch %.3g J; slip while stuck %.3g m/s; "
           "largest rho while stuck %.12f; w at spin-up %.3g m/s\n",
           switches, phases, stuck_steps, worst_resid, scale, worst_jump, worst_slip, worst_rho,
           w_at_spinup);
    CHECK(switches >= 8 && phases >= 4, "RG-1 sticks and slips after spin-up (%d switches)",
          switches);
    CHECK(worst_resid <= 1e-6 * scale, "energy residual %.3g J of %.3g J", worst_resid, scale);
    CHECK(worst_jump <= 1e-7 * scale, "a switch moved the residual by %.3g J", worst_jump);
    CHECK(worst_drop <= 1e-9 * scale, "friction heat fell by %.3g J in a step", worst_drop);
    /* the constraint holds far below what the integrator resolves in a velocity (atol) */
    CHECK(worst_slip <= 1e-3 * cfg.run.atol, "slip while stuck %.3g m/s", worst_slip);
    CHECK(worst_rho < 1.0, "a stuck wrench outside W: rho %.17g", worst_rho);
    CHECK(spun && fabs(w_at_spinup) <= 2.0 * sim->sd.slip_eps,
          "spin-up ends where w reaches 0: w = %.3g m/s", w_at_spinup);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* The regularised law's trajectory approaches the set-valued one as delta -> 0 (exact law):
 * the gap in x, y, gamma over the first stick-slip phases shrinks at each halving. */
static void test_regularised_converges(void)
{
    const double t_end = 0.9;
    shimmy_config sv = rg1(t_end, "setvalued");
    sv.contact.method = SHIMMY_FRICTION_EXACT;
    sv.run.rtol = 1e-9;
    sv.run.atol = 1e-11;
    shimmy_timeseries ref = {0}, reg = {0};
    shimmy_sim_options opt = {.series = &ref};
    shimmy_summary sum;
    shimmy_error err = {0};
    CHECK(shimmy_simulate(&sv, &opt, &sum, &err) == SHIMMY_OK, "setvalued: %s", err.message);
    double gap[3] = {0};
    const double delta[3] = {1e-4, 5e-5, 2.5e-5};
    for (int k = 0; k < 3; k++) {
        shimmy_config c = rg1(t_end, "regularised");
        c.contact.method = SHIMMY_FRICTION_EXACT;
        c.contact.spot.delta = delta[k];
        c.run.rtol = 1e-9;
        c.run.atol = 1e-11;
        opt.series = &reg;
        CHECK(shimmy_simulate(&c, &opt, &sum, &err) == SHIMMY_OK, "delta %g: %s", delta[k],
              err.message);
        CHECK(reg.rows == ref.rows, "rows %zu against %zu", reg.rows, ref.rows);
        const int cols[3] = {SHIMMY_COL_X, SHIMMY_COL_Y, SHIMMY_COL_GAMMA};
        for (int j = 0; j < 3 && reg.rows == ref.rows; j++) {
            double top = 0, diff = 0;
            for (size_t i = 0; i < ref.rows; i++) {
                const double a = ref.data[i * (size_t)ref.columns + (size_t)cols[j]];
                const double b = reg.data[i * (size_t)reg.columns + (size_t)cols[j]];
                top = fmax(top, fabs(a));
                diff = fmax(diff, fabs(a - b));
            }
            gap[k] = fmax(gap[k], diff / top);
        }
        shimmy_timeseries_free(&reg);
    }
    printf("regularised against setvalued, largest gap in x, y, gamma / their peaks: %.3g, "
           "%.3g, %.3g at delta = 1e-4, 5e-5, 2.5e-5 (rate %.2f, %.2f per halving)\n",
           gap[0], gap[1], gap[2], log2(gap[0] / gap[1]), log2(gap[1] / gap[2]));
    CHECK(gap[0] < 1e-2 && gap[1] < gap[0] && gap[2] < gap[1], "the gap shrinks: %.3g %.3g %.3g",
          gap[0], gap[1], gap[2]);
    CHECK(log2(gap[0] / gap[2]) >= 1.0, "at least first order over two halvings: %.3g",
          log2(gap[0] / gap[2]) / 2);
    shimmy_timeseries_free(&ref);
}

/* A saved state restores to the bit in a stick phase and in a slip phase, and goes on. */
static void test_save_restore(void)
{
    shimmy_config cfg = rg1(1.2, "setvalued");
    shimmy_model *model = NULL;
    shimmy_sim *a = make_sim(&cfg, &model), *b = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_sim_make(model, &b, &err) == SHIMMY_OK, "sim b: %s", err.message);
    int seen[2] = {0, 0};
    for (double t = 0.705; t < 1.15 && !(seen[0] && seen[1]); t += 0.0031) {
        if (t < shimmy_sim_time(a))
            continue;
        CHECK(shimmy_sim_advance(a, t, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
        const int mode = shimmy_sim_sticks(a);
        if (seen[mode])
            continue;
        seen[mode] = 1;
        size_t n = shimmy_sim_state_size(a), written = 0;
        void *buf = malloc(n);
        CHECK(shimmy_sim_save(a, buf, n, &written, &err) == SHIMMY_OK, "save: %s", err.message);
        CHECK(shimmy_sim_restore(b, buf, written, &err) == SHIMMY_OK, "restore: %s",
              err.message);
        CHECK(shimmy_sim_sticks(b) == mode, "restored mode %d", shimmy_sim_sticks(b));
        CHECK(shimmy_sim_advance(a, t + 0.05, NULL, &err) == SHIMMY_OK &&
                  shimmy_sim_advance(b, t + 0.05, NULL, &err) == SHIMMY_OK,
              "advance: %s", err.message);
        double sa[SHIMMY_NSTATE], sb[SHIMMY_NSTATE];
        shimmy_sim_state(a, sa);
        shimmy_sim_state(b, sb);
        CHECK(memcmp(sa, sb, sizeof sa) == 0 &&
                  shimmy_sim_stick_phases(a) == shimmy_sim_stick_phases(b) &&
                  shimmy_sim_stick_time(a) == shimmy_sim_stick_time(b),
              "restored in mode %d and advanced: not the same to the bit", mode);
        free(buf);
    }
    CHECK(seen[0] && seen[1], "saved in both modes (%d, %d)", seen[0], seen[1]);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
}

/* Fault injected: switches that keep coming within SIM_CHATTER_GAP stop the run with an error
 * naming the chattering, never an endless loop. */
static void test_chattering_reported(void)
{
    shimmy_config cfg = rg1(1.0, "setvalued");
    shimmy_model *model = NULL;
    shimmy_sim *sim = make_sim(&cfg, &model);
    shimmy_error err = {0};
    CHECK(shimmy_sim_advance(sim, 0.70, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
    /* as if the last switches had all come within the gap: the next one is one too many */
    sim->now.rapid = SIM_CHATTER_MAX - 1;
    sim->now.t_switch = INFINITY;
    int rc = shimmy_sim_advance(sim, 0.75, NULL, &err);
    CHECK(rc == SHIMMY_ESOLVER && strstr(err.message, "chattering") != NULL,
          "chattering: status %d, message '%s'", rc, err.message);
    CHECK(shimmy_sim_advance(sim, 0.8, NULL, &err) == SHIMMY_ESOLVER, "a failed run refuses");
    CHECK(shimmy_sim_reset(sim, &err) == SHIMMY_OK, "reset after chattering: %s", err.message);
    CHECK(shimmy_sim_advance(sim, 1.0, NULL, &err) == SHIMMY_OK, "advance after reset: %s",
          err.message);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* The view of an outside integrator and the FMU need the smooth law: refused, with reasons. */
static void test_refusals(void)
{
    shimmy_config cfg = rg1(1.0, "setvalued");
    shimmy_model *model = NULL;
    shimmy_sim *sim = make_sim(&cfg, &model);
    shimmy_error err = {0};
    double x[NSIM_MAX], g[3];
    shimmy_sim_ode_state(sim, x);
    CHECK(shimmy_sim_set_view(sim, 0.0, x, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "setvalued"),
          "set_view: %s", err.message);
    CHECK(shimmy_sim_rates(sim, x, &err) == SHIMMY_EINVAL, "rates refused");
    CHECK(shimmy_sim_event_indicators(sim, g, &err) == SHIMMY_EINVAL, "indicators refused");
    CHECK(shimmy_sim_event_update(sim, NULL, &err) == SHIMMY_EINVAL, "event update refused");
    CHECK(shimmy_fmu_export(&cfg, NULL, "/nonexistent/x.fmu", &err) == SHIMMY_EINVAL &&
              strstr(err.message, "stick = setvalued"),
          "fmu export: %s", err.message);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);

    shimmy_config c;
    CHECK(shimmy_config_rg1(&c, &err) == SHIMMY_OK, "RG-1: %s", err.message);
    CHECK(shimmy_config_set(&c, "contact.stick=sticky", &err) != SHIMMY_OK &&
              strstr(err.message, "stick") && strstr(err.message, "setvalued"),
          "an unknown treatment: %s", err.message);
    CHECK(shimmy_config_set(&c, "run.spinup_slip=-1", &err) != SHIMMY_OK &&
              strstr(err.message, "spinup_slip"),
          "a negative spin-up slip: %s", err.message);
    const char *no_delta = "[contact]\nsemi_axis_a = 0.08\nsemi_axis_b = 0.06\npressure = hertz\n"
                           "f1 = 0.6\nf2 = 0.5\nrolling_h = 5\nnormal_load = 1e4\n";
    CHECK(shimmy_config_load_string(no_delta, "t.ini", SHIMMY_NEED_CONTACT, &c, &err) ==
                  SHIMMY_ECONFIG &&
              strstr(err.message, "regularisation") && strstr(err.message, "t.ini"),
          "regularised without delta: %s", err.message);
    char text[512];
    snprintf(text, sizeof text, "%sstick = setvalued\n", no_delta);
    CHECK(shimmy_config_load_string(text, "t.ini", SHIMMY_NEED_CONTACT, &c, &err) == SHIMMY_OK,
          "setvalued needs no delta: %s", err.message);
    CHECK(c.contact.stick == SHIMMY_STICK_SETVALUED && c.contact.spot.delta == 0.0,
          "setvalued read back");
}

int main(void)
{
    test_steps_across_switches();
    test_regularised_converges();
    test_save_restore();
    test_chattering_reported();
    test_refusals();
    return check_report("test_sim_modes");
}
