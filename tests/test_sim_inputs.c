/* Inputs of a simulation (sim_inputs.c), the attachment driven by an airframe: an attachment
 * sinking at constant speed against the model's own sprung mass made very heavy (an
 * independent path through the equations), the energy balance with the airframe's work, an
 * airframe closing the loop in the caller's code converging on the two-mass model as the
 * communication step shrinks, save/restore while driven, the hand-back, the refusals. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

#define G 9.80665

static shimmy_config rg1l(int n, const char *const *sets, double t_end)
{
    char path[4096];
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    shimmy_config cfg;
    shimmy_error err = {0};
    snprintf(path, sizeof path, "%s/examples/rg1_landing.ini", d ? d : ".");
    int rc = shimmy_config_load(path, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,
                                &cfg, &err);
    if (!rc && n)
        rc = shimmy_config_set_all(&cfg, sets, n, &err);
    if (rc) {
        fprintf(stderr, "RG-1L: %s\n", err.message);
        exit(1);
    }
    cfg.run.t_end = t_end;
    return cfg;
}

static double column(shimmy_sim *sim, int c)
{
    double row[SHIMMY_NCOL];
    shimmy_error err;
    return shimmy_sim_outputs(sim, row, &err) == SHIMMY_OK ? row[c] : NAN;
}

/* Peak tyre load and stroke of a run sampled every h to t_end; drive: the attachment sinks at
 * v_sink from touchdown on. */
static void peaks(const shimmy_config *cfg, int drive, double h, double *N, double *s,
                  double *residual, double *work)
{
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_model_make(cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    if (drive)
        CHECK(shimmy_sim_set_attachment(sim, 0.0, -shimmy_landing_sink_speed(cfg), &err) == 0,
              "attachment: %s", err.message);
    *N = *s = *residual = 0.0;
    long n = (long)llround(cfg->run.t_end / h);
    for (long k = 1; k <= n; k++) {
        double t = k < n ? (double)k * h : cfg->run.t_end;
        CHECK(shimmy_sim_sample_at(sim, t, cfg->run.t_end, &err) == SHIMMY_OK, "sample: %s",
              err.message);
        *N = fmax(*N, column(sim, SHIMMY_COL_N));
        *s = fmax(*s, column(sim, SHIMMY_COL_STROKE));
        *residual = fmax(*residual, fabs(column(sim, SHIMMY_COL_ENERGY_RESIDUAL)));
    }
    *work = column(sim, SHIMMY_COL_WORK_AIRCRAFT);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

/* An attachment sinking at v_sink is a sprung mass that nothing slows: the two-mass model's
 * peaks with sprung masses of 1e7 and 1e8 kg (lift = weight) extrapolated in 1/m_s agree
 * within 1e-6; and the energy balance holds with the airframe's work counted, as tightly as
 * the two-mass model's own. */
static void test_constant_sink(void)
{
    const char *m7[] = {"landing.landing_mass=1e7"}, *m8[] = {"landing.landing_mass=1e8"};
    shimmy_config cfg = rg1l(0, NULL, 0.08), c7 = rg1l(1, m7, 0.08), c8 = rg1l(1, m8, 0.08);
    double N1, s1, r1, w1, N7, s7, r7, w7, N8, s8, r8, w8;
    peaks(&cfg, 1, 1e-4, &N1, &s1, &r1, &w1);
    peaks(&c7, 0, 1e-4, &N7, &s7, &r7, &w7);
    peaks(&c8, 0, 1e-4, &N8, &s8, &r8, &w8);
    double N_inf = N8 + (N8 - N7) / 9.0, s_inf = s8 + (s8 - s7) / 9.0;
    printf("constant sink: peak N %.9g (sprung 1e7 kg %.9g, 1e8 %.9g, extrapolated %.9g), "
           "stroke %.6g (%.6g); energy residual %.3g of the work %.4g J (1e8 kg: %.3g)\n",
           N1, N7, N8, N_inf, s1, s_inf, r1 / w1, w1, r8 / w8);
    CHECK(fabs(N1 - N_inf) < 1e-6 * N_inf && fabs(s1 - s_inf) < 1e-6 * s_inf,
          "driven %.9g N, %.9g m; extrapolated %.9g N, %.9g m", N1, s1, N_inf, s_inf);
    CHECK(w1 > 1e4 && r1 < 1e-4 * w1 && r1 < 3.0 * r8 + 1e-9 * w1,
          "energy residual %.3g J of the work %.4g J with the airframe's work counted", r1, w1);
}

/* The caller's airframe: m_s z'' = L - m_s g + F_s, semi-implicit Euler at the communication
 * step h with the strut force at the end of each step. Peak N and stroke to 0.3 s. */
static void coupled(const shimmy_config *cfg, double h, double *N, double *s)
{
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_model_make(cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    double ms = shimmy_landing_sprung_mass(cfg);
    double lift = cfg->landing.lift_ratio * (ms + cfg->gear.m) * G;
    double z = 0.0, vz = -shimmy_landing_sink_speed(cfg);
    *N = *s = 0.0;
    long n = (long)llround(cfg->run.t_end / h);
    for (long k = 0; k < n; k++) {
        CHECK(shimmy_sim_set_attachment(sim, z, vz, &err) == SHIMMY_OK, "attachment: %s",
              err.message);
        CHECK(shimmy_sim_sample_at(sim, (double)(k + 1) * h, INFINITY, &err) == SHIMMY_OK,
              "sample: %s", err.message);
        double Fs = column(sim, SHIMMY_COL_STRUT_FORCE);
        vz += h * (lift - ms * G + Fs) / ms;
        z += h * vz;
        *N = fmax(*N, column(sim, SHIMMY_COL_N));
        *s = fmax(*s, column(sim, SHIMMY_COL_STROKE));
    }
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

static void test_coupled_airframe(void)
{
    shimmy_config cfg = rg1l(0, NULL, 0.3);
    double N0, s0, r0, w0, N[3], s[3];
    peaks(&cfg, 0, 1e-5, &N0, &s0, &r0, &w0);
    const double h[3] = {1e-3, 5e-4, 2.5e-4};
    for (int i = 0; i < 3; i++) {
        coupled(&cfg, h[i], &N[i], &s[i]);
        printf("coupled airframe, h = %g s: peak N %.6g N (%.3g), stroke %.6g m (%.3g)\n", h[i],
               N[i], N[i] / N0 - 1, s[i], s[i] / s0 - 1);
    }
    double e0 = fabs(N[0] - N0), e2 = fabs(N[2] - N0);
    CHECK(e2 < 0.005 * N0, "peak N at h = 2.5e-4 s within 0.5 %%: %.6g against %.6g", N[2], N0);
    CHECK(e2 < 0.5 * e0 && fabs(s[2] - s0) < 0.5 * fabs(s[0] - s0),
          "the coupling error shrinks with h: N %.3g -> %.3g", e0, e2);
}

/* Save while driven, restore into another simulation: the same bits on. */
static void test_save_restore_driven(void)
{
    shimmy_config cfg = rg1l(0, NULL, 0.2);
    shimmy_model *model = NULL;
    shimmy_sim *a = NULL, *b = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_model_make(&cfg, &model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(shimmy_sim_make(model, &a, &err) == 0 && shimmy_sim_make(model, &b, &err) == 0,
          "sims: %s", err.message);
    double z = 0.0, vz = -3.05;
    for (int k = 0; k < 50; k++, z += 1e-3 * vz, vz += 0.02) {
        shimmy_sim_set_attachment(a, z, vz, &err);
        shimmy_sim_sample_at(a, (k + 1) * 1e-3, INFINITY, &err);
    }
    size_t size = shimmy_sim_state_size(a);
    void *buf = malloc(size);
    CHECK(shimmy_sim_save(a, buf, size, NULL, &err) == SHIMMY_OK, "save: %s", err.message);
    CHECK(shimmy_sim_restore(b, buf, size, &err) == SHIMMY_OK, "restore: %s", err.message);
    CHECK(shimmy_sim_driven(b) == 1, "the restored simulation is driven");
    double ra[SHIMMY_NCOL], rb[SHIMMY_NCOL];
    for (int k = 50; k < 100; k++, z += 1e-3 * vz) {
        shimmy_sim_set_attachment(a, z, vz, &err);
        shimmy_sim_set_attachment(b, z, vz, &err);
        shimmy_sim_sample_at(a, (k + 1) * 1e-3, INFINITY, &err);
        shimmy_sim_sample_at(b, (k + 1) * 1e-3, INFINITY, &err);
    }
    shimmy_sim_outputs(a, ra, &err);
    shimmy_sim_outputs(b, rb, &err);
    CHECK(memcmp(ra, rb, sizeof ra) == 0, "driven on after a restore: to the bit (N %.17g, %.17g)",
          ra[SHIMMY_COL_N], rb[SHIMMY_COL_N]);
    /* the attachment read back as the state has it; then handed back */
    CHECK(fabs(shimmy_sim_input(a, SHIMMY_INPUT_ATTACHMENT_VZ) - vz) < 1e-9,
          "attachment velocity read back: %g, %g", shimmy_sim_input(a, SHIMMY_INPUT_ATTACHMENT_VZ), vz);
    CHECK(shimmy_sim_set_attachment(a, NAN, NAN, &err) == SHIMMY_OK && !shimmy_sim_driven(a) &&
              shimmy_sim_advance(a, 0.2, NULL, &err) == SHIMMY_OK,
          "handed back to the sprung mass: %s", err.message);
    free(buf);
    shimmy_sim_delete(a);
    shimmy_sim_delete(b);
    shimmy_model_delete(model);
}

static void test_refusals(void)
{
    shimmy_config cfg = rg1l(0, NULL, 0.2), rg1;
    shimmy_model *model = NULL, *m1 = NULL;
    shimmy_sim *sim = NULL, *s1 = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_model_make(&cfg, &model, &err) == 0 && shimmy_sim_make(model, &sim, &err) == 0,
          "sim: %s", err.message);
    CHECK(shimmy_sim_set_attachment(sim, 0.0, NAN, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "NaN for both"),
          "one NaN: %s", err.message);
    CHECK(shimmy_sim_set_attachment(sim, -2.0, 0.0, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "air left"),
          "a height that empties the strut: %s", err.message);
    CHECK(!shimmy_sim_driven(sim), "a refused input leaves the sprung mass free");
    CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_ATTACHMENT_Z, INFINITY, &err) == SHIMMY_EINVAL,
          "an infinite height: %s", err.message);
    CHECK(shimmy_sim_set_input(sim, (shimmy_input)9, 1.0, &err) == SHIMMY_EINVAL,
          "an unknown input: %s", err.message);
    CHECK(shimmy_config_rg1(&rg1, &err) == 0 && shimmy_model_make(&rg1, &m1, &err) == 0 &&
              shimmy_sim_make(m1, &s1, &err) == 0,
          "RG-1: %s", err.message);
    CHECK(shimmy_sim_set_attachment(s1, 0.0, -1.0, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "no strut"),
          "a given-load model has no attachment input: %s", err.message);
    CHECK(isnan(shimmy_sim_input(s1, SHIMMY_INPUT_ATTACHMENT_Z)), "nor a height");
    shimmy_sim_delete(s1);
    shimmy_model_delete(m1);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

int main(void)
{
    test_constant_sink();
    test_coupled_airframe();
    test_save_restore_driven();
    test_refusals();
    return check_report("test_sim_inputs");
}
