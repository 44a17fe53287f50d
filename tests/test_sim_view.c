/* What a simulation shows (sim_view.c) and the samples of simulation.c's sample_at: samples
 * taken one call at a time are the sampled advance to the bit, save/restore across samples,
 * and the equations for an outside integrator (the rates against the integrator's own
 * trajectory, the event indicators and the update at an event). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

static const char *source_dir(void)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    return d ? d : ".";
}

static shimmy_config config(const char *name, double t_end)
{
    char path[4096];
    shimmy_config cfg;
    shimmy_error err = {0};
    snprintf(path, sizeof path, "%s/examples/%s", source_dir(), name);
    if (shimmy_config_load(path, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN, &cfg,
                           &err) != SHIMMY_OK) {
        fprintf(stderr, "%s: %s\n", name, err.message);
        exit(1);
    }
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
    return shimmy_sim_outputs(sim, r->rows + r->n++ * SHIMMY_NCOL, &err);
}

static void make(const shimmy_config *cfg, shimmy_model **model, shimmy_sim **sim)
{
    shimmy_error err = {0};
    CHECK(shimmy_model_make(cfg, model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(*model, sim, &err) == SHIMMY_OK, "sim: %s", err.message);
}

/* Samples one call at a time, with the advance's bound, are its samples to the bit; and a
 * save among them restores into another simulation that goes on to the same bits. */
static void check_samples(const char *name, double t_end, double h)
{
    shimmy_config cfg = config(name, t_end);
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL;
    shimmy_error err = {0};
    make(&cfg, &model, &a);
    CHECK(shimmy_sim_make(model, &b, &err) == SHIMMY_OK, "sim: %s", err.message);
    rows r = {0};
    keep_row(&r, a); /* row k is the sample at k h */
    shimmy_sampling smp = {h, keep_row, &r};
    CHECK(shimmy_sim_advance(a, t_end, &smp, &err) == SHIMMY_OK, "advance: %s", err.message);
    shimmy_sim_counters ca, cb;
    shimmy_sim_get_counters(a, &ca);
    CHECK(shimmy_sim_reset(a, &err) == SHIMMY_OK, "reset: %s", err.message);
    long n = (long)ceil(t_end / h - 1e-9), bad = 0, bad_restored = 0;
    void *buf = NULL;
    size_t size = 0;
    for (long k = 1; k <= n; k++) {
        double t = k < n ? (double)k * h : t_end, row[SHIMMY_NCOL] = {0};
        CHECK(shimmy_sim_sample_at(a, t, t_end, &err) == SHIMMY_OK, "sample: %s", err.message);
        shimmy_sim_outputs(a, row, &err);
        bad += (size_t)k >= r.n || memcmp(row, r.rows + k * SHIMMY_NCOL,
                                          (size_t)shimmy_sim_column_count(a) * sizeof *row) != 0;
        if (k == n / 3) {
            size = shimmy_sim_state_size(a);
            buf = malloc(size);
            CHECK(shimmy_sim_save(a, buf, size, NULL, &err) == SHIMMY_OK, "save: %s",
                  err.message);
        }
    }
    shimmy_sim_get_counters(a, &cb);
    CHECK(bad == 0, "%s: %ld of %ld samples differ from the sampled advance", name, bad, n);
    CHECK(ca.steps == cb.steps && ca.rhs_evaluations == cb.rhs_evaluations,
          "%s: %ld steps, %ld rhs; the advance %ld, %ld", name, cb.steps, cb.rhs_evaluations,
          ca.steps, ca.rhs_evaluations);
    CHECK(shimmy_sim_restore(b, buf, size, &err) == SHIMMY_OK, "restore: %s", err.message);
    for (long k = n / 3 + 1; k <= n; k++) {
        double t = k < n ? (double)k * h : t_end, row[SHIMMY_NCOL] = {0};
        CHECK(shimmy_sim_sample_at(b, t, t_end, &err) == SHIMMY_OK, "sample: %s", err.message);
        shimmy_sim_outputs(b, row, &err);
        bad_restored += memcmp(row, r.rows + k * SHIMMY_NCOL,
                               (size_t)shimmy_sim_column_count(b) * sizeof *row) != 0;
    }
    CHECK(bad_restored == 0, "%s: %ld samples after a restore differ", name, bad_restored);
    /* an advance after samples goes on from the sample */
    CHECK(shimmy_sim_sample_at(b, 0.5 * t_end, t_end, &err) == SHIMMY_EINVAL,
          "a sample before now is refused");
    free(buf);
    free(r.rows);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
}

/* Samples after an advance go on with its integrator: an advance to 0.1 s, then samples to
 * 0.3 s, equal an advance to 0.1 s then a sampled advance to 0.3 s, to the bit. */
static void test_samples_after_advance(void)
{
    shimmy_config cfg = config("rg1.ini", 0.3);
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL;
    shimmy_error err = {0};
    make(&cfg, &model, &a);
    CHECK(shimmy_sim_make(model, &b, &err) == SHIMMY_OK, "sim: %s", err.message);
    rows r = {0};
    shimmy_sampling smp = {1e-3, keep_row, &r};
    CHECK(shimmy_sim_advance(a, 0.1, NULL, &err) == 0 && shimmy_sim_advance(a, 0.3, &smp, &err) == 0,
          "advances: %s", err.message);
    CHECK(shimmy_sim_advance(b, 0.1, NULL, &err) == 0, "advance: %s", err.message);
    long bad = 0;
    for (long k = 101; k <= 300; k++) {
        double row[SHIMMY_NCOL] = {0};
        shimmy_sim_sample_at(b, k < 300 ? (double)k * 1e-3 : 0.3, 0.3, &err);
        shimmy_sim_outputs(b, row, &err);
        bad += (size_t)(k - 101) >= r.n ||
               memcmp(row, r.rows + (k - 101) * SHIMMY_NCOL, SHIMMY_NCOL_GEAR * sizeof *row) != 0;
    }
    shimmy_sim_counters ca, cb;
    shimmy_sim_get_counters(a, &ca);
    shimmy_sim_get_counters(b, &cb);
    CHECK(bad == 0 && ca.steps == cb.steps,
          "samples after an advance: %ld of 200 differ, %ld steps against %ld", bad, cb.steps,
          ca.steps);
    free(r.rows);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
}

static void test_samples(void)
{
    check_samples("rg1.ini", 1.0, 1e-3);
    check_samples("rg1_landing.ini", 0.3, 1e-3);
}

/* Classical RK4 of the view's rates over [t0, t1] in n steps. */
static int rk4(shimmy_sim *sim, double t0, double t1, long n, double *x)
{
    int m = shimmy_sim_ode_count(sim);
    double k[4][32], xt[32], h = (t1 - t0) / (double)n;
    static const double c[4] = {0.0, 0.5, 0.5, 1.0}, w[4] = {1.0, 2.0, 2.0, 1.0};
    shimmy_error err;
    for (long i = 0; i < n; i++) {
        double t = t0 + (double)i * h;
        for (int s = 0; s < 4; s++) {
            for (int j = 0; j < m; j++)
                xt[j] = x[j] + (s ? c[s] * h * k[s - 1][j] : 0.0);
            if (shimmy_sim_set_view(sim, t + c[s] * h, xt, &err) ||
                shimmy_sim_rates(sim, k[s], &err))
                return 1;
        }
        for (int j = 0; j < m; j++)
            x[j] += h / 6.0 * (w[0] * k[0][j] + w[1] * k[1][j] + w[2] * k[2][j] + w[3] * k[3][j]);
    }
    return shimmy_sim_set_view(sim, t1, x, &err);
}

/* The view's rates integrated by RK4 at 2e-7 s follow CVODE's trajectory (rtol 1e-10) to the
 * accuracy of either; the position rates are the velocities. */
static void check_rates(const char *name, double t1, double tol)
{
    shimmy_config cfg = config(name, t1);
    cfg.run.rtol = 1e-10;
    cfg.run.atol = 1e-12;
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    shimmy_error err = {0};
    make(&cfg, &model, &sim);
    int m = shimmy_sim_ode_count(sim);
    CHECK(m == (cfg.contact.load == SHIMMY_LOAD_LANDING ? 17 : 11), "%s: %d states", name, m);
    CHECK(strcmp(shimmy_sim_ode_name(sim, 7), "beta_dot") == 0 && !shimmy_sim_ode_name(sim, m),
          "names");
    double x[32], xdot[32], ref[32];
    shimmy_sim_ode_state(sim, x);
    CHECK(shimmy_sim_rates(sim, xdot, &err) == SHIMMY_OK, "rates: %s", err.message);
    CHECK(xdot[0] == x[4] && xdot[3] == x[7], "position rates are the velocities");
    CHECK(rk4(sim, 0.0, t1, (long)(t1 / 2e-7), x) == 0, "rk4");
    shimmy_sim *ref_sim = NULL;
    CHECK(shimmy_sim_make(model, &ref_sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    CHECK(shimmy_sim_advance(ref_sim, t1, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
    shimmy_sim_ode_state(ref_sim, ref);
    double worst = 0.0;
    for (int j = 0; j < 8; j++) /* x .. beta_dot, against each one's scale */
        worst = fmax(worst, fabs(x[j] - ref[j]) / (fabs(ref[j]) + (j == 3 || j == 7 ? 1.0 : 1e-3)));
    printf("%s: RK4 of the rates against CVODE at t = %g s: %.3g\n", name, t1, worst);
    CHECK(worst < tol, "%s: RK4 of the rates off CVODE by %.3g", name, worst);
    /* an advance from the view starts afresh there */
    CHECK(shimmy_sim_advance(sim, 2 * t1, NULL, &err) == SHIMMY_OK && shimmy_sim_time(sim) == 2 * t1,
          "advance after a view: %s", err.message);
    shimmy_sim_delete(ref_sim);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

static void test_rates(void)
{
    check_rates("rg1.ini", 0.02, 1e-6);
    check_rates("rg1_landing.ini", 0.02, 1e-6);
}

/* Indicators fall through 0 where the integrator's roots are; the update takes the spin-up
 * and the lift-off there, once. */
static void test_events(void)
{
    shimmy_config cfg = config("rg1_landing.ini", 0.6);
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL, *ref = NULL;
    shimmy_error err = {0};
    make(&cfg, &model, &sim);
    CHECK(shimmy_sim_make(model, &ref, &err) == SHIMMY_OK, "sim: %s", err.message);
    CHECK(shimmy_sim_advance(ref, 0.6, NULL, &err) == SHIMMY_OK, "advance: %s", err.message);
    double t_su = shimmy_sim_spinup_time(ref);
    CHECK(shimmy_sim_event_count(sim) == 3, "three indicators");
    int none = -1;
    CHECK(shimmy_sim_event_update(sim, &none, &err) == SHIMMY_OK && none == 0 &&
              shimmy_sim_liftoffs(sim) == 0,
          "touchdown is no event (the tyre just touching, moving down): changed %d", none);
    double g0[3], g1[3];
    int changed = -1;
    /* just before and just after the spin-up root, by samples of the same run */
    CHECK(shimmy_sim_sample_at(sim, t_su - 1e-6, 0.6, &err) == SHIMMY_OK, "sample: %s", err.message);
    shimmy_sim_event_indicators(sim, g0, &err);
    CHECK(shimmy_sim_sample_at(sim, t_su + 1e-6, 0.6, &err) == SHIMMY_OK, "sample: %s", err.message);
    shimmy_sim_event_indicators(sim, g1, &err);
    CHECK(g0[0] > 0 && g1[0] <= 0, "the spin-up indicator falls through 0 at the root: %g, %g",
          g0[0], g1[0]);
    CHECK(g1[1] > 0, "the tyre is on the runway at spin-up: delta %g", g1[1]);
    /* a view past the root, not yet updated: the update takes it */
    double x[32];
    shimmy_sim *me = NULL;
    CHECK(shimmy_sim_make(model, &me, &err) == SHIMMY_OK, "sim: %s", err.message);
    shimmy_sim_ode_state(sim, x);
    shimmy_sim_set_view(me, shimmy_sim_time(sim), x, &err);
    CHECK(isnan(shimmy_sim_spinup_time(me)), "not spun up before the update");
    CHECK(shimmy_sim_event_update(me, &changed, &err) == SHIMMY_OK && changed == 1 &&
              shimmy_sim_spinup_time(me) == shimmy_sim_time(sim),
          "the update takes the spin-up: changed %d", changed);
    CHECK(shimmy_sim_event_update(me, &changed, &err) == SHIMMY_OK && changed == 0,
          "once: changed %d", changed);
    /* the lift-off: a view in the air after one in contact counts one */
    CHECK(shimmy_sim_sample_at(sim, 0.6, 0.6, &err) == SHIMMY_OK, "sample: %s", err.message);
    shimmy_sim_event_indicators(sim, g1, &err);
    shimmy_sim_ode_state(sim, x);
    shimmy_sim_set_view(me, 0.6, x, &err);
    shimmy_sim_event_update(me, &changed, &err);
    CHECK(g1[1] < 0 && shimmy_sim_liftoffs(me) == 1 && shimmy_sim_liftoffs(sim) == 1,
          "lift-off counted once by the update and by the roots: %ld, %ld (delta %g)",
          shimmy_sim_liftoffs(me), shimmy_sim_liftoffs(sim), g1[1]);
    /* bad views */
    x[2] = NAN;
    CHECK(shimmy_sim_set_view(me, 0.1, x, &err) == SHIMMY_EINVAL && strstr(err.message, "gamma"),
          "a NaN in the view is refused, by name: %s", err.message);
    shimmy_sim_delete(me);
    shimmy_sim_delete(ref);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

int main(void)
{
    test_samples();
    test_samples_after_advance();
    test_rates();
    test_events();
    return check_report("test_sim_view");
}
