/* The steppable simulation (simulation.c): the driver's results rebuilt from the public calls
 * to the last digit, save/restore bit-exact (into the same and another simulation, across
 * input changes and single steps), inputs equivalent to the configuration they stand for,
 * reset to a state, outputs by name, and every refusal. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

#include "check.h"
#include "shimmy.h"

static shimmy_config rg1(double t_end)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == SHIMMY_OK, "RG-1: %s", err.message);
    cfg.run.t_end = t_end;
    return cfg;
}

typedef struct {
    double *rows;
    size_t n, cap;
} rows;

static int keep_row(void *user, shimmy_sim *sim)
{
    rows *r = user;
    if (r->n == r->cap) {
        r->cap = r->cap ? 2 * r->cap : 256;
        r->rows = realloc(r->rows, r->cap * SHIMMY_NCOL * sizeof *r->rows);
    }
    shimmy_error err;
    return shimmy_sim_outputs(sim, r->rows + r->n++ * (size_t)shimmy_sim_column_count(sim), &err);
}

/* shimmy_simulate's time series is the sampled advance of a simulation, to the bit. */
static void test_driver_from_public_calls(void)
{
    shimmy_config cfg = rg1(1.0);
    shimmy_timeseries ts = {0};
    shimmy_sim_options opt = {.series = &ts};
    shimmy_summary sum;
    shimmy_error err = {0};
    CHECK(shimmy_simulate(&cfg, &opt, &sum, &err) == SHIMMY_OK, "simulate: %s", err.message);
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    rows r = {0};
    keep_row(&r, sim);
    shimmy_sampling smp = {cfg.run.output_step, keep_row, &r};
    CHECK(shimmy_sim_advance(sim, cfg.run.t_end, &smp, &err) == SHIMMY_OK, "advance: %s",
          err.message);
    CHECK(r.n == ts.rows, "%zu rows, the driver %zu", r.n, ts.rows);
    CHECK(ts.columns == SHIMMY_NCOL_GEAR && shimmy_sim_column_count(sim) == ts.columns,
          "a given-load run's columns: %d", ts.columns);
    CHECK(r.n == ts.rows &&
              memcmp(r.rows, ts.data, r.n * (size_t)ts.columns * sizeof(double)) == 0,
          "every row identical to the driver's");
    CHECK(shimmy_sim_spinup_time(sim) == sum.spinup_time, "spin-up %.17g vs %.17g",
          shimmy_sim_spinup_time(sim), sum.spinup_time);
    shimmy_sim_counters c;
    shimmy_sim_get_counters(sim, &c);
    CHECK(c.steps == sum.steps && c.rhs_evaluations == sum.rhs_evaluations &&
              c.friction_evaluations == sum.friction_evaluations,
          "counters as the summary's");
    CHECK(shimmy_sim_time(sim) == cfg.run.t_end, "stops exactly at t_stop");
    free(r.rows);
    shimmy_timeseries_free(&ts);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* Everything a continuation can observe: time, state, outputs, spin-up, counters. */
static int same_sim(shimmy_sim *a, shimmy_sim *b)
{
    double sa[SHIMMY_NSTATE_LANDING] = {0}, sb[SHIMMY_NSTATE_LANDING] = {0};
    double ra[SHIMMY_NCOL] = {0}, rb[SHIMMY_NCOL] = {0};
    shimmy_error err;
    shimmy_sim_state(a, sa);
    shimmy_sim_state(b, sb);
    shimmy_sim_counters ca, cb;
    shimmy_sim_get_counters(a, &ca);
    shimmy_sim_get_counters(b, &cb);
    int ok = shimmy_sim_time(a) == shimmy_sim_time(b) && memcmp(sa, sb, sizeof sa) == 0 &&
             shimmy_sim_outputs(a, ra, &err) == 0 && shimmy_sim_outputs(b, rb, &err) == 0 &&
             memcmp(ra, rb, sizeof ra) == 0 && ca.steps == cb.steps &&
             ca.rhs_evaluations == cb.rhs_evaluations;
    double ta = shimmy_sim_spinup_time(a), tb = shimmy_sim_spinup_time(b);
    return ok && (ta == tb || (isnan(ta) && isnan(tb)));
}

static void *save(shimmy_sim *sim, size_t *size)
{
    shimmy_error err = {0};
    *size = shimmy_sim_state_size(sim);
    void *buf = malloc(*size);
    size_t written = 0;
    CHECK(shimmy_sim_save(sim, buf, *size, &written, &err) == SHIMMY_OK && written == *size,
          "save: %s", err.message);
    return buf;
}

/* A scripted drive: sampled advances, an input change, single steps. */
static void drive(shimmy_sim *sim, double t0, double t1, int with_input)
{
    shimmy_error err = {0};
    rows r = {0};
    shimmy_sampling smp = {1e-3, keep_row, &r};
    double mid = 0.5 * (t0 + t1);
    CHECK(shimmy_sim_advance(sim, mid, &smp, &err) == SHIMMY_OK, "advance: %s", err.message);
    if (with_input)
        CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, 12000.0, &err) == SHIMMY_OK,
              "load input: %s", err.message);
    for (int i = 0; i < 5; i++)
        CHECK(shimmy_sim_step(sim, t1, &err) == SHIMMY_OK, "step: %s", err.message);
    CHECK(shimmy_sim_advance(sim, t1, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
    free(r.rows);
}

static void test_save_restore(void)
{
    shimmy_config cfg = rg1(1.2);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL, *c = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(model, &a, &err) == 0 && shimmy_sim_make(model, &b, &err) == 0 &&
              shimmy_sim_make(model, &c, &err) == 0,
          "sims");
    /* a and c run the same script; a saves midway (saving must not disturb it) */
    for (int with_input = 0; with_input < 2; with_input++) {
        shimmy_sim_reset(a, &err);
        shimmy_sim_reset(c, &err);
        drive(a, 0.0, 0.4, with_input);
        drive(c, 0.0, 0.4, with_input);
        size_t size;
        void *buf = save(a, &size);
        drive(a, 0.4, 1.0, with_input);
        drive(c, 0.4, 1.0, with_input);
        CHECK(same_sim(a, c), "saving does not disturb the run (input %d)", with_input);
        /* restore into another simulation, which had gone elsewhere */
        shimmy_sim_reset(b, &err);
        drive(b, 0.0, 0.1, 1);
        CHECK(shimmy_sim_restore(b, buf, size, &err) == SHIMMY_OK, "restore: %s", err.message);
        drive(b, 0.4, 1.0, with_input);
        CHECK(same_sim(a, b), "restored and continued = straight through, bit for bit (input %d)",
              with_input);
        CHECK(!isnan(shimmy_sim_spinup_time(b)) && shimmy_sim_spinup_time(b) > 0.4,
              "spin-up found after the restore (%g)", shimmy_sim_spinup_time(b));
        /* and into the saving simulation itself */
        CHECK(shimmy_sim_restore(a, buf, size, &err) == SHIMMY_OK, "restore a: %s", err.message);
        drive(a, 0.4, 1.0, with_input);
        CHECK(same_sim(a, c), "restored into itself (input %d)", with_input);
        /* refusals leave the simulation as it was */
        double before[SHIMMY_NSTATE], after[SHIMMY_NSTATE];
        shimmy_sim_state(b, before);
        CHECK(shimmy_sim_restore(b, buf, size - 1, &err) == SHIMMY_EINVAL, "truncated refused");
        ((char *)buf)[0] ^= 1;
        CHECK(shimmy_sim_restore(b, buf, size, &err) == SHIMMY_EINVAL, "bad magic refused");
        ((char *)buf)[0] ^= 1;
        CHECK(shimmy_sim_save(b, buf, 8, NULL, &err) == SHIMMY_EINVAL, "small buffer refused");
        shimmy_sim_state(b, after);
        CHECK(memcmp(before, after, sizeof before) == 0, "refusals change nothing");
        free(buf);
    }
    /* a state of another configuration is refused */
    shimmy_config other = cfg;
    other.contact.spot.f1 = 0.7;
    shimmy_model *m2 = NULL;
    shimmy_sim *d = NULL;
    CHECK(shimmy_model_make(&other, &m2, &err) == 0 && shimmy_sim_make(m2, &d, &err) == 0, "d");
    size_t size;
    void *buf = save(a, &size);
    CHECK(shimmy_sim_restore(d, buf, size, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "another configuration"),
          "other model refused: %s", err.message);
    free(buf);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_sim_delete(c);
    shimmy_sim_delete(d);
    shimmy_model_delete(model);
    shimmy_model_delete(m2);
}

/* Spin-up time of a simulation driven to t_end with inputs set at t = 0. */
static double spinup_with_inputs(const shimmy_config *cfg, double V, double N)
{
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    double t = NAN;
    if (shimmy_model_make(cfg, &model, &err) || shimmy_sim_make(model, &sim, &err)) {
        CHECK(0, "make: %s", err.message);
    } else {
        if (V > 0)
            CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_SPEED, V, &err) == 0, "V: %s",
                  err.message);
        if (N >= 0)
            CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, N, &err) == 0, "N: %s",
                  err.message);
        CHECK(shimmy_sim_advance(sim, cfg->run.t_end, NULL, &err) == 0, "advance: %s",
              err.message);
        t = shimmy_sim_spinup_time(sim);
    }
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
    return t;
}

/* An input set at touchdown is the configuration it stands for, to the bit. */
static void test_inputs(void)
{
    shimmy_config cfg = rg1(1.0), heavy = cfg, slow = cfg;
    heavy.contact.spot.N = 15000;
    slow.run.V = 50;
    double t_heavy = spinup_with_inputs(&heavy, -1, -1);
    double t_slow = spinup_with_inputs(&slow, -1, -1);
    CHECK(spinup_with_inputs(&cfg, -1, 15000) == t_heavy, "N input = normal_load 15 kN (%.17g)",
          t_heavy);
    CHECK(spinup_with_inputs(&cfg, 50, -1) == t_slow, "V input = speed 50 m/s (%.17g)", t_slow);
    CHECK(t_heavy < spinup_with_inputs(&cfg, -1, -1), "a heavier load spins up sooner");

    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0 && shimmy_sim_make(model, &sim, &err) == 0,
          "sim");
    const double bad[][2] = {{SHIMMY_INPUT_SPEED, 0},        {SHIMMY_INPUT_SPEED, -3},
                             {SHIMMY_INPUT_SPEED, NAN},      {SHIMMY_INPUT_SPEED, INFINITY},
                             {SHIMMY_INPUT_NORMAL_LOAD, -1}, {SHIMMY_INPUT_NORMAL_LOAD, INFINITY},
                             {7, 1}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
        CHECK(shimmy_sim_set_input(sim, (shimmy_input)bad[i][0], bad[i][1], &err) ==
                  SHIMMY_EINVAL,
              "input %g = %g refused", bad[i][0], bad[i][1]);
    CHECK(shimmy_sim_input(sim, SHIMMY_INPUT_SPEED) == 70, "speed read back");
    CHECK(shimmy_sim_input(sim, SHIMMY_INPUT_NORMAL_LOAD) == 10000, "load law read back");
    CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, 3000, &err) == 0, "N 3 kN");
    CHECK(shimmy_sim_input(sim, SHIMMY_INPUT_NORMAL_LOAD) == 3000, "input read back");
    double N;
    CHECK(shimmy_sim_output(sim, "N", &N, &err) == 0 && N == 3000, "the spot carries it");
    CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, NAN, &err) == 0, "back to law");
    CHECK(shimmy_sim_output(sim, "N", &N, &err) == 0 && N == 10000, "the law again");
    CHECK(shimmy_sim_advance(sim, -1, NULL, &err) == SHIMMY_EINVAL, "backwards refused");
    CHECK(shimmy_sim_advance(sim, NAN, NULL, &err) == SHIMMY_EINVAL, "NaN refused");
    shimmy_sampling zero = {0, NULL, NULL};
    CHECK(shimmy_sim_advance(sim, 1, &zero, &err) == SHIMMY_EINVAL, "sampling step 0 refused");
    zero.step = 1e-300;
    CHECK(shimmy_sim_advance(sim, 1, &zero, &err) == SHIMMY_EINVAL, "10^300 samples refused");
    CHECK(shimmy_sim_output(sim, "n_q", &N, &err) == SHIMMY_EINVAL && strstr(err.message, "n_q"),
          "unknown output: %s", err.message);
    double row[SHIMMY_NCOL], ny;
    CHECK(shimmy_sim_outputs(sim, row, &err) == 0 && shimmy_sim_output(sim, "n_y", &ny, &err) == 0 &&
              ny == row[SHIMMY_COL_NY],
          "output by name = its column");
    CHECK(shimmy_column_index("energy_residual") == SHIMMY_COL_ENERGY_RESIDUAL, "column index");
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* Reset to a rolling state: spun up at once, stays rolling; steps never pass their limit. */
static void test_reset_state_and_steps(void)
{
    shimmy_config cfg = rg1(0.2);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0 && shimmy_sim_make(model, &sim, &err) == 0,
          "sim");
    double s[SHIMMY_NSTATE] = {0, 1e-3, 0, 0, 0, 0, 0, cfg.run.V / cfg.gear.R}, back[SHIMMY_NSTATE];
    CHECK(shimmy_sim_reset_state(sim, 2.0, s, &err) == 0, "reset state: %s", err.message);
    shimmy_sim_state(sim, back);
    CHECK(memcmp(s, back, sizeof s) == 0 && shimmy_sim_time(sim) == 2.0, "state read back");
    CHECK(shimmy_sim_spinup_time(sim) == 2.0, "rolling from the start: spun up at once");
    double t = 2.0;
    int n = 0;
    while (t < 2.05 && n < 100000) {
        CHECK(shimmy_sim_step(sim, 2.05, &err) == 0, "step: %s", err.message);
        double t1 = shimmy_sim_time(sim);
        CHECK(t1 > t && t1 <= 2.05, "step from %.17g to %.17g", t, t1);
        t = t1;
        n++;
    }
    shimmy_sim_counters c;
    shimmy_sim_get_counters(sim, &c);
    CHECK(c.steps == n, "one internal step a call (%ld, %d)", c.steps, n);
    double w;
    CHECK(shimmy_sim_output(sim, "w", &w, &err) == 0 && fabs(w) < 0.1, "still rolling (w %g)", w);
    s[2] = NAN;
    CHECK(shimmy_sim_reset_state(sim, 0, s, &err) == SHIMMY_EINVAL, "NaN state refused");
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* One model, simulations on two threads: each owns its state, the results are the serial ones. */
static void test_threads(void)
{
    shimmy_config cfg = rg1(0.8);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0, "model");
    double serial = NAN, par[4];
    shimmy_sim *sim = NULL;
    if (shimmy_sim_make(model, &sim, &err) == 0 && shimmy_sim_advance(sim, 0.8, NULL, &err) == 0)
        serial = shimmy_sim_spinup_time(sim);
    shimmy_sim_delete(sim);
#pragma omp parallel for num_threads(2)
    for (int i = 0; i < 4; i++) {
        shimmy_sim *s = NULL;
        shimmy_error e;
        par[i] = NAN;
        if (shimmy_sim_make(model, &s, &e) == 0 && shimmy_sim_advance(s, 0.8, NULL, &e) == 0)
            par[i] = shimmy_sim_spinup_time(s);
        shimmy_sim_delete(s);
    }
    for (int i = 0; i < 4; i++)
        CHECK(par[i] == serial, "thread run %d: %.17g vs %.17g", i, par[i], serial);
    shimmy_model_delete(model);
}

static int stop_after_01(void *user, shimmy_sim *sim)
{
    (void)user;
    return shimmy_sim_time(sim) >= 0.1;
}

static int progress_stop(void *user, double t, double t_end)
{
    (void)t_end;
    return t >= *(const double *)user;
}

/* A sample that stops an advance: SHIMMY_EINTERRUPTED at that sample, and the simulation goes
 * on from there (afresh) to where a straight run goes, within the tolerances. */
static void test_interrupt(void)
{
    shimmy_config cfg = rg1(0.3);
    shimmy_error err = {0};
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL;
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0 && shimmy_sim_make(model, &a, &err) == 0 &&
              shimmy_sim_make(model, &b, &err) == 0,
          "sims");
    shimmy_sampling smp = {1e-3, stop_after_01, NULL};
    CHECK(shimmy_sim_advance(a, 0.3, &smp, &err) == SHIMMY_EINTERRUPTED, "stopped");
    CHECK(fabs(shimmy_sim_time(a) - 0.1) < 1e-12, "at the sample that asked (%.17g)",
          shimmy_sim_time(a));
    CHECK(shimmy_sim_advance(a, 0.3, NULL, &err) == 0, "goes on: %s", err.message);
    CHECK(shimmy_sim_advance(b, 0.3, NULL, &err) == 0, "straight: %s", err.message);
    double sa[SHIMMY_NSTATE], sb[SHIMMY_NSTATE];
    shimmy_sim_state(a, sa);
    shimmy_sim_state(b, sb);
    CHECK(fabs(sa[1] - sb[1]) < 1e-6 && fabs(sa[7] - sb[7]) < 1e-3 * fabs(sb[7]),
          "same motion after the stop (y %g vs %g)", sa[1], sb[1]);
    /* the driver's progress callback stops a run with a message that says when */
    double when = 0.05;
    shimmy_sim_options opt = {.progress = progress_stop, .progress_user = &when};
    shimmy_summary sum;
    CHECK(shimmy_simulate(&cfg, &opt, &sum, &err) == SHIMMY_EINTERRUPTED &&
              strstr(err.message, "run stopped at t = 0.05"),
          "progress stop: %s", err.message);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
}

int main(void)
{
    test_interrupt();
    test_driver_from_public_calls();
    test_save_restore();
    test_inputs();
    test_reset_state_and_steps();
    test_threads();
    return check_report("test_simulation");
}
