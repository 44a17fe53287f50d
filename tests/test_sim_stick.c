/* The stick phases of stick = setvalued (sim_stick.c) and the switches between stick and slip
 * (sim_modes.c, sim_roots.c), against closed forms and independent computations, with the
 * exact and the table law:
 *
 * (a) a block on a plane: the gear made a rigid body whose contact centre moves with x, y,
 *     held by its springs' preload while the spot's capacity falls (a falling load ramp). It
 *     sticks until the force reaches the boundary of W, |F| = N / sqrt(cos^2 th / f1^2 +
 *     sin^2 th / f2^2) (f N on a circle), slips along the closed-form direction
 *     -(cos th / f1, sin th / f2), slides as m r'' + c r = -N (f1 v1, f2 v2) / |v| (integrated
 *     here by RK4), sticks again where its speed falls to eps with the spring force inside W,
 *     and slips again when a load input shrinks W below the held force (the restart's settle);
 * (b) a pure torque: it sticks until |M| reaches the spin limit (3 pi / 16) f N a (Hertz
 *     circle) or (2/3) f N a (uniform circle), then spins as J_z gamma'' + c_gamma gamma =
 *     -k f N(t) a sgn(gamma') with x, y at rest, and where the spin stops sticks or (outside
 *     W) reverses, as an event-driven reference has it;
 * (c) while stuck the reported wrench (F_x, F_y, M_z) is the springs' force and
 *     shimmy_friction_limit puts it inside W with the closed-form gauge;
 * (d) the stick wrench solver (sim_stick_accelerations) on random RG-1 states against the
 *     saddle-point system [M -J^T; J 0] built here from docs/model.md §3 and solved by LAPACK;
 * (e) the velocity projection (sim_change_slip): the slip exactly the target, by the change of
 *     least kinetic energy (the same saddle-point system, and M-orthogonal to the null space);
 * (f) a rolling wheel under a constant load (the inner bound of W answers the root calls deep
 *     inside it): stuck it oscillates with the rolling inertia, breaks where the friction it
 *     needs reaches f N, slides, sticks and breaks again, every phase in closed form. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lapacke.h>

#include "check.h"
#include "gear_internal.h"
#include "random.h"
#include "shimmy.h"
#include "sim_internal.h"

#define PI 3.14159265358979323846
#define STICK_DRIFT SIM_STICK_DRIFT_RATE /* 1/s: sim_stick.c pulls a drift back at this rate */

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

/* ============================================================================ the block */

/* The block: alpha = 0, t_v = 0, e = 0 put the contact centre under W (v_c = (x', y') but for
 * rolling) and make the spin gamma' with J_gamma = J_z0; J_x0 = 0 and a long lever leave
 * M_yy = m. The rolling x = R beta carries m + J_y0 / R^2 = 1e19 kg: while stuck the block
 * creeps by (1/2) x0 c R^2 t^2 / J_y0 ~ 1e-16 x0, and a slip's force moves R beta' by
 * R^2 F / J_y0 t ~ 1e-16 m/s. V / R = beta' = 1e-6 rad/s keeps the gyroscopic products
 * (J_y0 / l) beta' gamma' etc. at 1e-6 N per unit rate. No damping, no rolling resistance. */
#define BLOCK_M 150.0
#define BLOCK_C 8.5e5      /* c_x = c_y, N/m */
#define BLOCK_JZ 20.0      /* J_z0 = J_gamma, kg m^2 */
#define BLOCK_CG 1.8e5     /* c_gamma, N m/rad */
#define BLOCK_R 1e-8       /* rolling radius, m */
#define BLOCK_V 1e-14      /* speed, m/s */
#define BLOCK_JY 1e3       /* J_y0, kg m^2 */
#define BLOCK_L 1e3        /* lever_l, m */

typedef struct {
    const char *name;
    const char *pressure; /* "hertz", "uniform" */
    double a, b, f1, f2;
    const char *method;   /* "exact", "table" */
} spot_case;

typedef struct {
    double N0, N1, T; /* the ramp: N falls from N0 to N1 over T, then stays */
    double t_end;
} ramp;

static double ramp_N(const ramp *r, double t)
{
    return t >= r->T ? r->N1 : r->N0 + (t / r->T) * (r->N1 - r->N0);
}

static int block_config(const spot_case *sc, const ramp *r, shimmy_config *cfg)
{
    char text[2048];
    snprintf(text, sizeof text,
             "[gear]\nmass = %.17g\nJ_x0 = 0\nJ_y0 = %.17g\nJ_z0 = %.17g\nJ_x0z0 = 0\n"
             "lever_l = %.17g\nalpha_deg = 0\nt_v = 0\ntrail_e = 0\nradius = %.17g\n"
             "c_x = %.17g\nc_y = %.17g\nc_gamma = %.17g\nk_dx = 0\nk_dy = 0\nk_dgamma = 0\n"
             "[contact]\nsemi_axis_a = %.17g\nsemi_axis_b = %.17g\npressure = %s\n"
             "f1 = %.17g\nf2 = %.17g\nrolling_h = 0\nnormal_load = %.17g\nmethod = %s\n"
             "stick = setvalued\nload = ramp\nload_initial = %.17g\nload_rise_time = %.17g\n"
             "[run]\nspeed = %.17g\nt_end = %.17g\nrtol = 1e-10\natol = 1e-12\n",
             BLOCK_M, BLOCK_JY, BLOCK_JZ, BLOCK_L, BLOCK_R, BLOCK_C, BLOCK_C, BLOCK_CG, sc->a,
             sc->b, sc->pressure, sc->f1, sc->f2, r->N1, sc->method, r->N0, r->T, BLOCK_V,
             r->t_end);
    shimmy_error err = {0};
    int rc = shimmy_config_load_string(text, "block.ini",
                                       SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,
                                       cfg, &err);
    CHECK(rc == SHIMMY_OK, "%s: the block's configuration (a falling ramp): %s", sc->name,
          err.message);
    return rc;
}

static double output(shimmy_sim *sim, const char *name)
{
    double v = NAN;
    shimmy_error err = {0};
    CHECK(shimmy_sim_output(sim, name, &v, &err) == SHIMMY_OK, "%s: %s", name, err.message);
    return v;
}

/* Slip (v1, v2, omega) of a block state, from docs/model.md §3.6 with t_c = e = 0. */
static void block_slip(const double *s, double v[3])
{
    const double vcx = BLOCK_V + s[NQ + X] - BLOCK_R * s[NQ + B], vcy = s[NQ + Y];
    const double c = cos(s[G]), sn = sin(s[G]);
    v[0] = c * vcx + sn * vcy;
    v[1] = -sn * vcx + c * vcy;
    v[2] = s[NQ + G];
}

/* The pure-sliding law of docs/model.md §2.5: F = -N (f1 v1, f2 v2) / |v|. */
static void sliding_force(const spot_case *sc, double N, double vx, double vy, double F[2])
{
    const double u = hypot(vx, vy);
    F[0] = -N * sc->f1 * vx / u;
    F[1] = -N * sc->f2 * vy / u;
}

/* RK4 of the sliding block m r'' + c r = F(r'), from (x, y, vx, vy) at t to t_to, with steps
 * at most h_max and at most 1/20 of the time m |v| / (f N) in which the direction of the
 * velocity relaxes (stiff at small speeds), landing on the ramp's corner. Stops early where
 * the speed falls to v_stop (then *stopped = 1 and t is that time, linearly interpolated). */
static void block_rk4(const spot_case *sc, const ramp *r, double *t, double st[4], double t_to,
                      double v_stop, int *stopped)
{
    const double f_max = fmax(sc->f1, sc->f2), h_max = 2e-6;
    *stopped = 0;
    while (*t < t_to) {
        double speed = hypot(st[2], st[3]);
        double h = fmin(h_max, 0.05 * BLOCK_M * speed / (f_max * ramp_N(r, *t)));
        if (*t < r->T && *t + h > r->T)
            h = r->T - *t;
        if (*t + h > t_to)
            h = t_to - *t;
        double k[4][4], y[4];
        for (int stage = 0; stage < 4; stage++) {
            const double c = stage == 0 ? 0.0 : (stage == 3 ? 1.0 : 0.5);
            for (int i = 0; i < 4; i++)
                y[i] = st[i] + (stage ? c * h * k[stage - 1][i] : 0.0);
            double F[2];
            /* the ramp's value inside the step: steps never straddle its corner */
            const double ts = *t + c * h;
            const double N = *t < r->T ? r->N0 + (fmin(ts, r->T) / r->T) * (r->N1 - r->N0)
                                       : r->N1;
            sliding_force(sc, N, y[2], y[3], F);
            k[stage][0] = y[2];
            k[stage][1] = y[3];
            k[stage][2] = (F[0] - BLOCK_C * y[0]) / BLOCK_M;
            k[stage][3] = (F[1] - BLOCK_C * y[1]) / BLOCK_M;
        }
        double next[4];
        for (int i = 0; i < 4; i++)
            next[i] = st[i] + h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        const double s1 = hypot(next[2], next[3]);
        if (s1 <= v_stop && speed > v_stop) { /* linear in t near the stop */
            const double f = (speed - v_stop) / (speed - s1);
            for (int i = 0; i < 4; i++)
                st[i] += f * (next[i] - st[i]);
            *t += f * h;
            *stopped = 1;
            return;
        }
        memcpy(st, next, sizeof next);
        *t += h;
    }
}

/* One step (or an advance to t when advance is set); a failure is a failed check and stops
 * the caller's loop (a failed simulation refuses every later call). */
static int sim_go(shimmy_sim *sim, double t, int advance, const char *name)
{
    shimmy_error err = {0};
    const int rc = advance ? shimmy_sim_advance(sim, t, NULL, &err)
                           : shimmy_sim_step(sim, t, &err);
    CHECK(rc == SHIMMY_OK, "%s: %s at t = %.9g: %s", name, advance ? "advance" : "step",
          shimmy_sim_time(sim), err.message);
    return rc == SHIMMY_OK;
}

static shimmy_sim *make_sim(const shimmy_config *cfg, shimmy_model **model)
{
    shimmy_error err = {0};
    shimmy_sim *sim = NULL;
    CHECK(shimmy_model_make(cfg, model, &err) == SHIMMY_OK, "model: %s", err.message);
    CHECK(*model && shimmy_sim_make(*model, &sim, &err) == SHIMMY_OK, "sim: %s", err.message);
    return sim;
}

/* The largest relative error of the case's law against the pure-sliding closed form over the
 * directions th of the force (the table law interpolates on the sphere): what the closed-form
 * boundary and slide may be off by. */
static double sliding_law_error(const shimmy_friction *law, const shimmy_spot *spot,
                                const spot_case *sc)
{
    double worst = 0.0;
    for (int i = 0; i <= 360; i++) {
        const double ph = 2.0 * PI * i / 360.0, u1 = cos(ph), u2 = sin(ph);
        shimmy_contact_load l;
        shimmy_friction_eval(law, spot, u1, u2, 0.0, &l);
        double F[2];
        sliding_force(sc, spot->N, u1, u2, F);
        worst = fmax(worst, hypot(l.F1 - F[0], l.F2 - F[1]) / hypot(F[0], F[1]));
        worst = fmax(worst, fabs(l.Mz) / (spot->N * spot->a * fmax(sc->f1, sc->f2)));
    }
    return worst;
}

typedef struct {
    double t_star, rho, stuck_drift, wrench, seed, dir, slide, restick, held, stick_time;
    double settle_seed, settle_slide;
} block_errors;

/* The slip (v1, v2) direction the closed form gives for a force at angle th on the wheel:
 * F = -N (f1 u1, f2 u2) parallel to (cos th, sin th), so u ~ -(cos th / f1, sin th / f2). */
static void slip_direction(const spot_case *sc, double th, double u[2])
{
    u[0] = -cos(th) / sc->f1;
    u[1] = -sin(th) / sc->f2;
    const double n = hypot(u[0], u[1]);
    u[0] /= n;
    u[1] /= n;
}

/* Advance the simulation and the RK4 reference side by side from t0 in steps of 1 ms while
 * both slide (at most n_max steps); the largest |(x, y)| difference of the samples. */
static double compare_slide(shimmy_sim *sim, const spot_case *sc, const ramp *r, double *t,
                            double y[4], double t0, int n_max, double tol_x, double *dir3,
                            int *stopped)
{
    double worst = 0.0, s[SHIMMY_NSTATE];
    *stopped = 0;
    for (int k = 1; k <= n_max; k++) {
        const double tk = t0 + 1e-3 * k;
        double yk[4], tt = *t;
        memcpy(yk, y, sizeof yk);
        block_rk4(sc, r, &tt, yk, tk, sim->sd.slip_eps, stopped);
        if (*stopped)
            return worst;
        *t = tt;
        memcpy(y, yk, sizeof yk);
        if (!sim_go(sim, tk, 1, sc->name))
            return worst;
        shimmy_sim_state(sim, s);
        const double dx = fmax(fabs(s[X] - y[0]), fabs(s[Y] - y[1]));
        worst = fmax(worst, dx);
        CHECK(dx <= tol_x && !shimmy_sim_sticks(sim),
              "%s: sliding at t = %.9g: (x, y) = (%.12g, %.12g), RK4 (%.12g, %.12g) (tol %.3g)",
              sc->name, tk, s[X], s[Y], y[0], y[1], tol_x);
        if (k == 3 && dir3) { /* the direction of the velocity a little after the start */
            const double vs = hypot(s[NQ + X], s[NQ + Y]), vr = hypot(y[2], y[3]);
            *dir3 = hypot(s[NQ + X] / vs - y[2] / vr, s[NQ + Y] / vs - y[3] / vr);
        }
    }
    return worst;
}

/* (a) and (c): the block pushed at angle th by the preload of its springs. */
static void block_force_case(const spot_case *sc, double th, block_errors *worst)
{
    const ramp r = {12000.0, 6000.0, 0.1, 0.2};
    shimmy_config cfg;
    if (block_config(sc, &r, &cfg))
        return;
    shimmy_error err = {0};
    shimmy_friction *law = NULL;
    CHECK(shimmy_simulate_friction(&cfg, &law, &err) == SHIMMY_OK, "law: %s", err.message);
    if (!law)
        return;
    /* the closed forms: the boundary in direction th, the slip direction, t* */
    const double ct = cos(th), st = sin(th);
    const double fth = 1.0 / sqrt(ct * ct / (sc->f1 * sc->f1) + st * st / (sc->f2 * sc->f2));
    const double Nstar = 9000.0, F0 = fth * Nstar; /* |F| = fth N at the boundary */
    const double x0 = F0 * ct / BLOCK_C, y0 = F0 * st / BLOCK_C, scale = F0 / BLOCK_C;
    const double t_star = r.T * (r.N0 - Nstar) / (r.N0 - r.N1);
    double u[2];
    slip_direction(sc, th, u);
    /* the law's own error against the closed form: the boundary and the slide are off by it */
    shimmy_spot spot;
    shimmy_spot_at(&cfg.contact, t_star, &spot);
    spot.delta = 0.0;
    const double e_law = sliding_law_error(law, &spot, sc);
    /* tolerances: t* moves by e N / |N'| with the law's error e (the root itself, CVODE's
     * 100 u (t + h) and the inverse map's 1e-13 in rho, is below 1e-13 s); the slide by
     * ~2 e f N / c, a few e of the scale, on top of the integrator's ~1e2 rtol */
    const double Ndot = (r.N0 - r.N1) / r.T, tol_t = 4.0 * e_law * Nstar / Ndot + 1e-12;
    const double tol_x = (1e-7 + 40.0 * e_law) * scale;

    shimmy_model *model = NULL;
    shimmy_sim *sim = make_sim(&cfg, &model);
    if (!sim) {
        shimmy_friction_delete(law);
        shimmy_model_delete(model);
        return;
    }
    const double state[SHIMMY_NSTATE] = {x0, y0, 0.0, 0.0, 0.0, 0.0, 0.0, BLOCK_V / BLOCK_R};
    CHECK(shimmy_sim_reset_state(sim, 0.0, state, &err) == SHIMMY_OK, "reset: %s",
          err.message);
    const double eps = sim->sd.slip_eps;
    CHECK(shimmy_sim_sticks(sim) == 1 && shimmy_sim_stick_phases(sim) == 1,
          "%s: a state at rest with the wrench inside W starts stuck (sticks %d, phases %ld)",
          sc->name, shimmy_sim_sticks(sim), shimmy_sim_stick_phases(sim));
    /* stuck: step to the switch, checking the state, the wrench and its gauge at each step */
    double s[SHIMMY_NSTATE];
    int steps = 0;
    while (shimmy_sim_sticks(sim) && shimmy_sim_time(sim) < r.t_end && steps < 100000) {
        const double t = shimmy_sim_time(sim);
        shimmy_sim_state(sim, s);
        const double drift = fmax(fabs(s[X] - x0), fabs(s[Y] - y0)) / scale;
        worst->stuck_drift = fmax(worst->stuck_drift, fmax(drift, fabs(s[G])));
        CHECK(drift <= 1e-15 && fabs(s[G]) <= 1e-15, "%s: stuck at t = %.9g but moved: x - x0 "
              "= %.3g, y - y0 = %.3g, gamma = %.3g", sc->name, t, s[X] - x0, s[Y] - y0, s[G]);
        const double Fx = output(sim, "F_x"), Fy = output(sim, "F_y"), Mz = output(sim, "M_z");
        const double dw = fmax(fabs(Fx - BLOCK_C * x0), fabs(Fy - BLOCK_C * y0));
        worst->wrench = fmax(worst->wrench, fmax(dw, fabs(Mz) / sc->a) / F0);
        CHECK(dw <= 1e-12 * F0 && fabs(Mz) <= 1e-12 * F0 * sc->a,
              "%s: the stuck wrench at t = %.9g is (%.17g, %.17g, %.3g), the preload (%.17g, "
              "%.17g, 0)", sc->name, t, Fx, Fy, Mz, BLOCK_C * x0, BLOCK_C * y0);
        shimmy_spot sp;
        shimmy_spot_at(&cfg.contact, t, &sp);
        shimmy_limit lim;
        CHECK(shimmy_friction_limit(law, &sp, Fx, Fy, Mz, &lim, &err) == SHIMMY_OK,
              "limit: %s", err.message);
        const double rho = F0 / (fth * ramp_N(&r, t));
        worst->rho = fmax(worst->rho, fabs(lim.rho - rho) / rho);
        CHECK(lim.rho < 1.0 && fabs(lim.rho - rho) <= 4.0 * e_law + 1e-12,
              "%s: stuck at t = %.9g with rho = %.17g, the closed form %.17g", sc->name, t,
              lim.rho, rho);
        if (!sim_go(sim, r.t_end, 0, sc->name))
            break;
        steps++;
    }
    const double t_sw = shimmy_sim_time(sim);
    worst->t_star = fmax(worst->t_star, fabs(t_sw - t_star));
    CHECK(!shimmy_sim_sticks(sim) && fabs(t_sw - t_star) <= tol_t,
          "%s: slip starts at t = %.17g, the closed form t* = %.17g (diff %.3g, tol %.3g)",
          sc->name, t_sw, t_star, t_sw - t_star, tol_t);
    /* just after the switch: a slip of 2 eps in the closed-form direction */
    shimmy_sim_state(sim, s);
    double v[3];
    block_slip(s, v);
    const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + sc->a * sc->a * v[2] * v[2]);
    const double ddir = hypot(v[0] / speed - u[0], v[1] / speed - u[1]);
    worst->seed = fmax(worst->seed, ddir);
    CHECK(fabs(speed - 2.0 * eps) <= 1e-9 * eps && ddir <= 4.0 * e_law + 1e-9 &&
              fabs(sc->a * v[2]) <= 1e-9 * eps,
          "%s: the seed slip (%.6g, %.6g, a %.3g) m/s, the closed form 2 eps (%.9f, %.9f, 0) "
          "with eps %.3g", sc->name, v[0], v[1], sc->a * v[2], u[0], u[1], eps);
    /* the slide against RK4 of the closed-form law from the same seed, then the stop */
    double t = t_star, y[4] = {x0, y0, 2.0 * eps * u[0], 2.0 * eps * u[1]}, dir3 = NAN;
    int stopped = 0;
    const double slide = compare_slide(sim, sc, &r, &t, y, t_star, 400, tol_x, &dir3, &stopped);
    worst->slide = fmax(worst->slide, slide / scale);
    worst->dir = fmax(worst->dir, dir3);
    CHECK(dir3 <= 1e-6 + 40.0 * e_law, "%s: the velocity's direction at t* + 3 ms is off RK4's "
          "by %.3g", sc->name, dir3);
    block_rk4(sc, &r, &t, y, r.t_end, eps, &stopped);
    CHECK(stopped, "%s: RK4: the slide ends before t_end", sc->name);
    /* it sticks again there if the spring force is inside W at N1 (ellipse f1 N1, f2 N1) */
    const double g1 = hypot(BLOCK_C * y[0] / (sc->f1 * r.N1), BLOCK_C * y[1] / (sc->f2 * r.N1));
    CHECK(g1 < 1.0, "%s: the case is built to stick again (gauge %.3g)", sc->name, g1);
    const double t_stop = t, tol_stop = 1e-8 + 40.0 * e_law * (t_stop - t_star);
    for (int n = 0; shimmy_sim_time(sim) < r.t_end && !shimmy_sim_sticks(sim); n++)
        if (n == 100000 || !sim_go(sim, r.t_end, 0, sc->name)) { /* not 1e5 steps */
            CHECK(n < 100000, "%s: 1e5 steps and not stuck again at t = %.9g", sc->name,
                  shimmy_sim_time(sim));
            break;
        }
    const double t_re = shimmy_sim_time(sim);
    worst->restick = fmax(worst->restick, fabs(t_re - t_stop));
    CHECK(shimmy_sim_sticks(sim) && shimmy_sim_stick_phases(sim) == 2 &&
              fabs(t_re - t_stop) <= tol_stop,
          "%s: sticks again at t = %.12g (phases %ld), RK4's stop at %.12g (tol %.3g)",
          sc->name, t_re, shimmy_sim_stick_phases(sim), t_stop, tol_stop);
    if (!shimmy_sim_sticks(sim)) { /* failed already: the rest would only repeat it */
        shimmy_sim_delete(sim);
        shimmy_model_delete(model);
        shimmy_friction_delete(law);
        return;
    }
    sim_go(sim, r.t_end, 1, sc->name);
    shimmy_sim_state(sim, s);
    const double dh = fmax(fabs(s[X] - y[0]), fabs(s[Y] - y[1]));
    worst->held = fmax(worst->held, dh / scale);
    CHECK(shimmy_sim_sticks(sim) && shimmy_sim_stick_phases(sim) == 2 && dh <= tol_x,
          "%s: held at RK4's stop: (%.12g, %.12g) against (%.12g, %.12g)", sc->name, s[X], s[Y],
          y[0], y[1]);
    const double st_want = t_sw + (r.t_end - t_re), st_got = shimmy_sim_stick_time(sim);
    worst->stick_time = fmax(worst->stick_time, fabs(st_got - st_want));
    CHECK(fabs(st_got - st_want) <= 1e-12, "%s: stick time %.17g, the phases' %.17g", sc->name,
          st_got, st_want);

    /* An input breaks the stick: the load set to N_in shrinks W below the held force (gauge
     * 1.5); at the restart the slip starts along the closed-form ray of the held force and
     * slides as RK4 has it at N_in. */
    const double xh = s[X], yh = s[Y], th_h = atan2(yh, xh), N_in = g1 * r.N1 / 1.5;
    CHECK(shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, N_in, &err) == SHIMMY_OK,
          "load input: %s", err.message);
    CHECK(integrator_ready(sim, 1, &err) == SHIMMY_OK, "restart: %s", err.message);
    double uh[2];
    slip_direction(sc, th_h, uh);
    shimmy_sim_state(sim, s);
    block_slip(s, v);
    const double sp_h = sqrt(v[0] * v[0] + v[1] * v[1] + sc->a * sc->a * v[2] * v[2]);
    const double dseed = hypot(v[0] / sp_h - uh[0], v[1] / sp_h - uh[1]);
    worst->settle_seed = fmax(worst->settle_seed, dseed);
    CHECK(!shimmy_sim_sticks(sim) && fabs(sp_h - 2.0 * eps) <= 1e-9 * eps &&
              dseed <= 4.0 * e_law + 1e-9 && s[X] == xh && s[Y] == yh,
          "%s: the stick broken by an input: sticks %d, seed (%.6g, %.6g) m/s, the closed "
          "form 2 eps (%.9f, %.9f)", sc->name, shimmy_sim_sticks(sim), v[0], v[1], uh[0],
          uh[1]);
    const ramp rin = {N_in, N_in, 1e-9, 1.0};
    double tin = shimmy_sim_time(sim), yin[4] = {xh, yh, 2.0 * eps * uh[0], 2.0 * eps * uh[1]};
    const double t_in = tin;
    const double settle = compare_slide(sim, sc, &rin, &tin, yin, t_in, 30, tol_x, NULL,
                                        &stopped);
    worst->settle_slide = fmax(worst->settle_slide, settle / scale);
    const double st_in = t_sw + (t_in - t_re);
    CHECK(!stopped && fabs(shimmy_sim_stick_time(sim) - st_in) <= 1e-12 &&
              shimmy_sim_stick_phases(sim) == 2,
          "%s: after the input: stick time %.17g, the phases' %.17g, %ld phases", sc->name,
          shimmy_sim_stick_time(sim), st_in, shimmy_sim_stick_phases(sim));
    printf("  (a) %-22s th %6.1f deg: t* %.15f (sim - closed %.2g s), law error %.2g, slide "
           "%.2g, stop at %.9f (sim - RK4 %.2g s), after the input %.2g (of %.3g m)\n",
           sc->name, th * 180.0 / PI, t_sw, t_sw - t_star, e_law, slide / scale, t_re,
           t_re - t_stop, settle / scale, scale);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
    shimmy_friction_delete(law);
}

/* The blocks' spots: the circles (their pure-torque limit is in closed form) first. */
static const spot_case block_cases[] = {
    {"hertz circle, exact", "hertz", 0.08, 0.08, 0.6, 0.6, "exact"},
    {"hertz circle, table", "hertz", 0.08, 0.08, 0.6, 0.6, "table"},
    {"uniform circle, exact", "uniform", 0.08, 0.08, 0.6, 0.6, "exact"},
    {"uniform circle, table", "uniform", 0.08, 0.08, 0.6, 0.6, "table"},
    {"hertz ellipse, exact", "hertz", 0.08, 0.05, 0.7, 0.4, "exact"},
    {"hertz ellipse, table", "hertz", 0.08, 0.05, 0.7, 0.4, "table"},
};
enum { BLOCK_CIRCLES = 4, BLOCK_CASES = (int)(sizeof block_cases / sizeof block_cases[0]) };

static void test_block_force(void)
{
    const spot_case *cases = block_cases;
    block_errors worst = {0};
    for (size_t i = 0; i < (size_t)BLOCK_CASES; i++)
        for (int k = 0; k < 2; k++) /* a quadrant's force and one of another quadrant */
            block_force_case(&cases[i], (k ? -125.0 : 35.0) * PI / 180.0, &worst);
    printf("(a) block pushed by a force: worst |t_switch - t*| %.3g s, |rho - closed| %.3g, "
           "stuck drift %.3g, wrench %.3g, seed direction %.3g, at 3 ms %.3g, slide %.3g, "
           "re-stick %.3g s, held %.3g, stick time %.3g s; stick broken by an input: seed "
           "%.3g, slide %.3g\n",
           worst.t_star, worst.rho, worst.stuck_drift, worst.wrench, worst.seed, worst.dir,
           worst.slide, worst.restick, worst.held, worst.stick_time, worst.settle_seed,
           worst.settle_slide);
}

/* The spinning block as the closed form has it: stuck while c_g |gamma| < k f N(t) a (the
 * crossing found from the ramp's inverse), spinning by RK4 of J_z gamma'' + c_g gamma =
 * -k f N(t) a sgn(gamma') from a seed a |gamma'| = 2 eps opposing the torque's wrench, until
 * a |gamma'| falls to eps; there it sticks if c_g |gamma| < k f N a, else reverses. */
enum { EV_BREAK = 1, EV_STICK = 2, EV_REVERSE = 3, EV_MAX = 16 };

static const char *ev_name(int kind)
{
    return kind == EV_BREAK ? "slip" : kind == EV_STICK ? "stick" : "reverse";
}

/* Append " name" (and " time" when t is finite) to the text of a switch sequence, bounded. */
static void seq_append(char *seq, size_t size, int kind, double t)
{
    const size_t n = strlen(seq);
    if (isfinite(t))
        snprintf(seq + n, size - n, " %s %.6f", ev_name(kind), t);
    else
        snprintf(seq + n, size - n, " %s", ev_name(kind));
}

typedef struct {
    const ramp *r;
    double kfa, a, eps;
    double t, g, gd, sigma;
    int stuck, n_ev, ev_kind[EV_MAX];
    double ev_t[EV_MAX];
} spin_ref;

static void spin_ref_event(spin_ref *p, int kind)
{
    if (p->n_ev < EV_MAX) {
        p->ev_t[p->n_ev] = p->t;
        p->ev_kind[p->n_ev] = kind;
    }
    p->n_ev++;
}

/* The first time from t on at which the falling ramp is at or below N (INFINITY: never). */
static double ramp_time_of(const ramp *r, double t, double N)
{
    if (ramp_N(r, t) <= N)
        return t;
    if (N < r->N1)
        return INFINITY;
    return r->T * (r->N0 - N) / (r->N0 - r->N1);
}

static void spin_ref_slip(spin_ref *p, int kind)
{
    p->stuck = 0;
    p->sigma = p->g > 0 ? -1.0 : 1.0; /* the slip opposes the wrench c_g gamma */
    p->gd = p->sigma * 2.0 * p->eps / p->a;
    spin_ref_event(p, kind);
}

static void spin_ref_advance(spin_ref *p, double t_to)
{
    const ramp *r = p->r;
    while (p->t < t_to) {
        if (p->stuck) {
            const double tb = ramp_time_of(r, p->t, BLOCK_CG * fabs(p->g) / p->kfa);
            if (tb > t_to) {
                p->t = t_to;
                return;
            }
            p->t = tb;
            spin_ref_slip(p, EV_BREAK);
            continue;
        }
        double h = 2e-6;
        if (p->t < r->T && p->t + h > r->T)
            h = r->T - p->t;
        if (p->t + h > t_to)
            h = t_to - p->t;
        const double st[2] = {p->g, p->gd};
        double k[4][2], y[2];
        for (int stage = 0; stage < 4; stage++) {
            const double c = stage == 0 ? 0.0 : (stage == 3 ? 1.0 : 0.5);
            for (int i = 0; i < 2; i++)
                y[i] = st[i] + (stage ? c * h * k[stage - 1][i] : 0.0);
            const double ts = p->t + c * h; /* steps never straddle the ramp's corner */
            const double N = p->t < r->T ? r->N0 + (fmin(ts, r->T) / r->T) * (r->N1 - r->N0)
                                         : r->N1;
            k[stage][0] = y[1];
            k[stage][1] = (-BLOCK_CG * y[0] - p->kfa * N * p->sigma) / BLOCK_JZ;
        }
        double next[2];
        for (int i = 0; i < 2; i++)
            next[i] = st[i] + h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        const double w0 = p->a * p->sigma * st[1], w1 = p->a * p->sigma * next[1];
        if (w1 <= p->eps && w0 > p->eps) { /* the slip ends: linear in t there */
            const double f = (w0 - p->eps) / (w0 - w1);
            p->g = st[0] + f * (next[0] - st[0]);
            p->gd = st[1] + f * (next[1] - st[1]);
            p->t += f * h;
            if (BLOCK_CG * fabs(p->g) < p->kfa * ramp_N(r, p->t)) {
                p->stuck = 1;
                p->gd = 0.0;
                spin_ref_event(p, EV_STICK);
            } else {
                spin_ref_slip(p, EV_REVERSE);
            }
            continue;
        }
        p->g = next[0];
        p->gd = next[1];
        p->t += h;
    }
}

typedef struct {
    double t_star, rho, stuck_drift, wrench, seed, spin, rest, events;
} spin_errors;

/* (b) and (c): the block twisted by the preload of its torsion spring, on a circle, its
 * capacity falling by the ramp r from N0 through N* (where the torque reaches W) to N1. */
static void block_torque_case(const spot_case *sc, const ramp *r, double Nstar, double sign,
                              int events_want, spin_errors *worst)
{
    shimmy_config cfg;
    if (block_config(sc, r, &cfg))
        return;
    shimmy_error err = {0};
    shimmy_friction *law = NULL;
    CHECK(shimmy_simulate_friction(&cfg, &law, &err) == SHIMMY_OK, "law: %s", err.message);
    if (!law)
        return;
    /* the closed forms: the pure-spin limit k f N a, t*, the spin's sign */
    const double kappa = strcmp(sc->pressure, "hertz") == 0 ? 3.0 * PI / 16.0 : 2.0 / 3.0;
    const double kfa = kappa * sc->f1 * sc->a, M0 = kfa * Nstar;
    const double g0 = sign * M0 / BLOCK_CG;
    const double t_star = r->T * (r->N0 - Nstar) / (r->N0 - r->N1);
    /* the law's own error at pure spin (the table's is its interpolation's) */
    shimmy_spot spot;
    shimmy_spot_at(&cfg.contact, t_star, &spot);
    spot.delta = 0.0;
    shimmy_contact_load l;
    shimmy_friction_eval(law, &spot, 0.0, 0.0, 1.0, &l);
    const double e_law = fmax(fabs(fabs(l.Mz) - M0) / M0, hypot(l.F1, l.F2) / (sc->f1 * Nstar));

    shimmy_model *model = NULL;
    shimmy_sim *sim = make_sim(&cfg, &model);
    if (!sim) {
        shimmy_friction_delete(law);
        shimmy_model_delete(model);
        return;
    }
    const double state[SHIMMY_NSTATE] = {0.0, 0.0, g0, 0.0, 0.0, 0.0, 0.0, BLOCK_V / BLOCK_R};
    CHECK(shimmy_sim_reset_state(sim, 0.0, state, &err) == SHIMMY_OK, "reset: %s",
          err.message);
    const double eps = sim->sd.slip_eps;
    CHECK(shimmy_sim_sticks(sim) == 1 && shimmy_sim_stick_phases(sim) == 1,
          "%s: a state at rest with the torque inside W starts stuck (sticks %d, phases %ld)",
          sc->name, shimmy_sim_sticks(sim), shimmy_sim_stick_phases(sim));
    spin_ref ref = {.r = r, .kfa = kfa, .a = sc->a, .eps = eps, .g = g0, .stuck = 1};
    /* step through the run: the state against the reference at every step, the switches */
    const double tol_g = (1e-7 + 40.0 * e_law) * fabs(g0);
    const double Ndot = (r->N0 - r->N1) / r->T, tol_t = 4.0 * e_law * Nstar / Ndot + 1e-12;
    double s[SHIMMY_NSTATE], prev[SHIMMY_NSTATE], hold[3] = {0.0, 0.0, g0}, ev_t[EV_MAX];
    int ev_kind[EV_MAX], n_ev = 0, stuck = 1, steps = 0;
    shimmy_sim_state(sim, prev);
    while (shimmy_sim_time(sim) < r->t_end && steps++ < 200000) {
        if (!sim_go(sim, r->t_end, 0, sc->name))
            break;
        const double t = shimmy_sim_time(sim);
        const int now = shimmy_sim_sticks(sim);
        shimmy_sim_state(sim, s);
        double v[3];
        block_slip(s, v);
        int kind = 0;
        if (stuck && !now)
            kind = EV_BREAK;
        else if (!stuck && now)
            kind = EV_STICK;
        else if (!now && s[NQ + G] * prev[NQ + G] < 0.0)
            kind = EV_REVERSE;
        if (kind && n_ev < EV_MAX) {
            ev_t[n_ev] = t;
            ev_kind[n_ev] = kind;
        }
        n_ev += kind != 0;
        if (kind == EV_BREAK || kind == EV_REVERSE) { /* the seed: a omega = 2 eps along -M */
            const double want = -(s[G] > 0 ? 1.0 : -1.0) * 2.0 * eps;
            worst->seed = fmax(worst->seed, fmax(fabs(sc->a * v[2] - want), hypot(v[0], v[1])));
            CHECK(fabs(sc->a * v[2] - want) <= 1e-9 * eps && hypot(v[0], v[1]) <= 1e-9 * eps,
                  "%s: the seed at t = %.9g: slip (%.3g, %.3g, a %.9g) m/s, the closed form "
                  "(0, 0, %.9g)", sc->name, t, v[0], v[1], sc->a * v[2], want);
        }
        if (kind == EV_STICK) /* held from here on where the slip ended */
            memcpy(hold, s, sizeof hold);
        spin_ref_advance(&ref, t);
        worst->spin = fmax(worst->spin, fabs(s[G] - ref.g) / fabs(g0));
        CHECK(fabs(s[G] - ref.g) <= tol_g, "%s: at t = %.9g gamma = %.12g, the reference "
              "%.12g (tol %.3g)", sc->name, t, s[G], ref.g, tol_g);
        if (now) { /* (c): held, the wrench the preload, inside W with the closed-form gauge */
            const double drift = fmax(hypot(s[X] - hold[X], s[Y] - hold[Y]) / sc->a,
                                      fabs(s[G] - hold[G]));
            worst->stuck_drift = fmax(worst->stuck_drift, drift / fabs(g0));
            CHECK(drift <= 1e-15 * fabs(g0), "%s: stuck at t = %.9g but moved: x - x_hold = "
                  "%.3g, y - y_hold = %.3g, gamma - gamma_hold = %.3g", sc->name, t,
                  s[X] - hold[X], s[Y] - hold[Y], s[G] - hold[G]);
            const double Fx = output(sim, "F_x"), Fy = output(sim, "F_y");
            const double Mz = output(sim, "M_z");
            const double dw = fmax(hypot(Fx - BLOCK_C * hold[X], Fy - BLOCK_C * hold[Y]) * sc->a,
                                   fabs(Mz - BLOCK_CG * hold[G]));
            worst->wrench = fmax(worst->wrench, dw / M0);
            CHECK(dw <= 1e-12 * M0, "%s: the stuck wrench at t = %.9g is (%.3g, %.3g, %.17g), "
                  "the springs' (%.3g, %.3g, %.17g)", sc->name, t, Fx, Fy, Mz,
                  BLOCK_C * hold[X], BLOCK_C * hold[Y], BLOCK_CG * hold[G]);
            shimmy_spot sp;
            shimmy_spot_at(&cfg.contact, t, &sp);
            /* the spot frame is turned by psi = gamma: the force turns back (it is ~0) */
            const double c = cos(s[G]), sn = sin(s[G]);
            shimmy_limit lim;
            CHECK(shimmy_friction_limit(law, &sp, c * Fx + sn * Fy, -sn * Fx + c * Fy, Mz, &lim,
                                        &err) == SHIMMY_OK,
                  "limit: %s", err.message);
            const double rho = BLOCK_CG * fabs(hold[G]) / (kfa * ramp_N(r, t));
            worst->rho = fmax(worst->rho, fabs(lim.rho - rho) / rho);
            CHECK(lim.rho < 1.0 && fabs(lim.rho - rho) <= 4.0 * e_law + 1e-12,
                  "%s: stuck at t = %.9g with rho = %.17g, the closed form %.17g", sc->name, t,
                  lim.rho, rho);
        } else { /* spinning against the preload, the centre at rest */
            const double vt = hypot(v[0], v[1]);
            worst->rest = fmax(worst->rest, fmax(vt, hypot(s[X], s[Y]) / sc->a));
            CHECK(vt <= 1e-9 * sc->a * fabs(v[2]) + 1e-12 && hypot(s[X], s[Y]) <= 1e-12 * sc->a,
                  "%s: spinning at t = %.9g: slip (%.3g, %.3g, a %.3g), centre (%.3g, %.3g)",
                  sc->name, t, v[0], v[1], sc->a * v[2], s[X], s[Y]);
            if (!kind && !ref.stuck && fabs(t - ref.ev_t[ref.n_ev - 1]) > 1e-6)
                CHECK(v[2] * ref.gd > 0.0, "%s: at t = %.9g the spin %.3g rad/s, the "
                      "reference's %.3g", sc->name, t, v[2], ref.gd);
        }
        stuck = now;
        memcpy(prev, s, sizeof s);
    }
    CHECK(shimmy_sim_time(sim) == r->t_end, "%s: the run stopped at t = %.9g", sc->name,
          shimmy_sim_time(sim));
    spin_ref_advance(&ref, r->t_end);
    /* the switches: the first at t*, all as the reference has them */
    CHECK(n_ev == ref.n_ev && n_ev == events_want && n_ev <= EV_MAX,
          "%s: %d switches, the reference %d, the case is built for %d", sc->name, n_ev,
          ref.n_ev, events_want);
    char seq[EV_MAX * 20] = "";
    for (int i = 0; i < n_ev && i < ref.n_ev && i < EV_MAX; i++) {
        const double tol = i == 0 ? tol_t : 1e-8 + 40.0 * e_law * (ref.ev_t[i] - t_star);
        const double want = i == 0 ? t_star : ref.ev_t[i];
        if (i == 0)
            worst->t_star = fmax(worst->t_star, fabs(ev_t[0] - t_star));
        else
            worst->events = fmax(worst->events, fabs(ev_t[i] - want));
        CHECK(ev_kind[i] == ref.ev_kind[i] && fabs(ev_t[i] - want) <= tol,
              "%s: switch %d of kind %d at t = %.17g, the closed form's of kind %d at %.17g "
              "(diff %.3g, tol %.3g)", sc->name, i, ev_kind[i], ev_t[i], ref.ev_kind[i], want,
              ev_t[i] - want, tol);
        seq_append(seq, sizeof seq, ev_kind[i], NAN);
    }
    /* the stick phases and their time, from the switches: stuck from 0 and from each stick
     * to the next slip or the end */
    double st_want = 0.0, from = 0.0;
    long phases_want = 1;
    int in_stick = 1;
    for (int i = 0; i < n_ev && i < EV_MAX; i++) {
        if (ev_kind[i] == EV_BREAK && in_stick) {
            st_want += ev_t[i] - from;
            in_stick = 0;
        } else if (ev_kind[i] == EV_STICK) {
            from = ev_t[i];
            in_stick = 1;
            phases_want++;
        }
    }
    if (in_stick)
        st_want += shimmy_sim_time(sim) - from;
    CHECK(shimmy_sim_stick_phases(sim) == phases_want &&
              fabs(shimmy_sim_stick_time(sim) - st_want) <= 1e-12,
          "%s: %ld stick phases for %.17g s, the switches' %ld for %.17g s", sc->name,
          shimmy_sim_stick_phases(sim), shimmy_sim_stick_time(sim), phases_want, st_want);
    printf("  (b) %-22s gamma0 %+.3e:%s; t* %.15f (sim - closed %.2g s), law error %.2g\n",
           sc->name, g0, seq, n_ev ? ev_t[0] : NAN, n_ev ? ev_t[0] - t_star : NAN, e_law);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
    shimmy_friction_delete(law);
}

static void test_block_torque(void)
{
    const spot_case *cases = block_cases; /* the circles */
    /* slow: the ramp ends within a period of the torsion (2 pi sqrt(J_z / c_g) = 66 ms) after
     * t*, so the spin never turns before N is constant; it stops inside W. Fast: N falls to
     * 2000 N, the spin overshoots out of W and reverses, then sticks. */
    const ramp slow = {12000.0, 6000.0, 0.1, 0.2}, fast = {12000.0, 2000.0, 0.02, 0.25};
    spin_errors worst = {0};
    for (size_t i = 0; i < (size_t)BLOCK_CIRCLES; i++) {
        block_torque_case(&cases[i], &slow, 9000.0, i % 2 ? -1.0 : 1.0, 2, &worst);
        block_torque_case(&cases[i], &fast, 9000.0, i % 2 ? 1.0 : -1.0, 3, &worst);
    }
    printf("(b) block twisted by a torque: worst |t_switch - t*| %.3g s, |rho - closed| %.3g, "
           "stuck drift %.3g, wrench %.3g, seed %.3g m/s, spin %.3g, rest %.3g, later "
           "switches %.3g s\n",
           worst.t_star, worst.rho, worst.stuck_drift, worst.wrench, worst.seed, worst.spin,
           worst.rest, worst.events);
}

/* ============================================================== the constraint's algebra */

/* The stick rows as docs/model.md §3.6 has them, from the configuration: with
 * v_cx = V + x' - t_c gamma' - R beta', v_cy = y' + e gamma', (v1, v2) the same turned by
 * -psi (psi = gamma cos alpha) and omega = gamma' cos alpha. */
typedef struct {
    double ca, tc, e, R, V, cyb, sgb;
} rows_model;

static rows_model rows_of(const shimmy_config *cfg)
{
    const shimmy_gear *g = &cfg->gear;
    return (rows_model){cos(g->alpha), g->tv * cos(g->alpha), g->e, g->R, cfg->run.V,
                        g->Jy0 / g->l, 0.5 * g->Jy0 * sin(2.0 * g->alpha)};
}

static void rows_at(const rows_model *m, const double *q, const double *qd, double J[3][NQ],
                    double v[3])
{
    const double c = cos(q[G] * m->ca), sn = sin(q[G] * m->ca);
    const double ex[NQ] = {1.0, 0.0, -m->tc, -m->R}, ey[NQ] = {0.0, 1.0, m->e, 0.0};
    for (int j = 0; j < NQ; j++) {
        J[0][j] = c * ex[j] + sn * ey[j];
        J[1][j] = -sn * ex[j] + c * ey[j];
        J[2][j] = j == G ? m->ca : 0.0;
    }
    const double vcx = m->V + qd[X] - m->tc * qd[G] - m->R * qd[B];
    const double vcy = qd[Y] + m->e * qd[G];
    v[0] = c * vcx + sn * vcy;
    v[1] = -sn * vcx + c * vcy;
    v[2] = m->ca * qd[G];
}

/* Solve [M -J^T; J 0] [a; l] = [top; bottom] with LAPACK (LU with partial pivoting). */
static int saddle_solve(const double M[NQ * NQ], double J[3][NQ], const double top[NQ],
                        const double bottom[3], double a[NQ], double l[3])
{
    double A[7 * 7] = {0}, b[7];
    lapack_int ipiv[7];
    for (int i = 0; i < NQ; i++) {
        for (int j = 0; j < NQ; j++)
            A[i * 7 + j] = M[i * NQ + j];
        for (int k = 0; k < 3; k++) {
            A[i * 7 + NQ + k] = -J[k][i];
            A[(NQ + k) * 7 + i] = J[k][i];
        }
        b[i] = top[i];
    }
    for (int k = 0; k < 3; k++)
        b[NQ + k] = bottom[k];
    int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, 7, 1, A, 7, ipiv, b, 1);
    memcpy(a, b, NQ * sizeof *a);
    memcpy(l, b + NQ, 3 * sizeof *l);
    return info;
}

/* A random state of the gear: small displacements, rates, the wheel near rolling; zero_slip
 * sets gamma' = y' = 0 and x' = R beta' - V so that v1 = v2 = omega = 0 exactly. */
static void random_state(unsigned long long *rng, const rows_model *m, int zero_slip,
                         double s[SHIMMY_NSTATE])
{
    s[X] = 0.02 * random_normal(rng);
    s[Y] = 0.02 * random_normal(rng);
    s[G] = 0.1 * random_normal(rng);
    s[B] = 10.0 * random_normal(rng);
    s[NQ + X] = random_normal(rng);
    s[NQ + Y] = random_normal(rng);
    s[NQ + G] = 5.0 * random_normal(rng);
    s[NQ + B] = m->V / m->R * (1.0 + 0.1 * random_normal(rng));
    if (zero_slip) {
        s[NQ + G] = s[NQ + Y] = 0.0;
        s[NQ + X] = m->R * s[NQ + B] - m->V;
    }
}

/* The RG-1 gear with stick = setvalued (examples/rg1.ini). */
static int rg1_setvalued(shimmy_config *cfg, gear_model *g)
{
    shimmy_error err = {0};
    int rc = shimmy_config_rg1(cfg, &err);
    if (!rc)
        rc = shimmy_config_set(cfg, "contact.stick=setvalued", &err);
    if (!rc)
        rc = gear_model_init(g, &cfg->gear, &err);
    CHECK(rc == SHIMMY_OK, "RG-1 setvalued: %s", err.message);
    return rc;
}


/* (d): the stuck gear's accelerations and wrench against the saddle-point system
 * M a - J^T l = -h - D q' - K q + (0, 0, 0, M_y), J a = -Jdot q' - k v (the rows' rate with
 * psi' = omega and R' = Rdot: (omega v2 - cos psi R' beta', -omega v1 + sin psi R' beta', 0)). */
static void test_stick_accelerations(void)
{
    shimmy_config cfg;
    gear_model g;
    if (rg1_setvalued(&cfg, &g))
        return;
    const rows_model m = rows_of(&cfg);
    const shimmy_gear *gp = &cfg.gear;
    unsigned long long rng = 0x5eed5713c4ULL;
    double worst_a = 0.0, worst_l = 0.0, worst_v = 0.0;
    for (int n = 0; n < 400; n++) {
        const int zero_slip = n % 2 == 0;
        double s[SHIMMY_NSTATE];
        random_state(&rng, &m, zero_slip, s);
        const double *q = s, *qd = s + NQ;
        const double Rdot = n % 4 == 1 ? 0.0 : 0.05 * random_normal(&rng);
        const double N_in = 1e4 * (1.0 + random_uniform(&rng)), My = -50.0 * random_uniform(&rng);
        shimmy_contact_load sl = {.N = N_in, .My = My};
        gear_kinematics k;
        gear_contact_kinematics(&g, m.V, q, qd, &k);
        double qdd[NQ];
        CHECK(sim_stick_accelerations(&g, &k, s, Rdot, &sl, qdd) == 0, "state %d: singular", n);
        /* the same from docs/model.md §3 */
        double M[NQ * NQ], J[3][NQ], v[3];
        gear_mass(&g, q, M);
        rows_at(&m, q, qd, J, v);
        worst_v = fmax(worst_v, zero_slip ? fmax(fabs(v[0]), fmax(fabs(v[1]), fabs(v[2]))) : 0);
        const double h[NQ] = {0.0, -m.cyb * qd[G] * qd[B], m.cyb * qd[Y] * qd[B],
                              -m.cyb * qd[G] * qd[Y] + m.sgb * qd[G] * qd[G]};
        const double top[NQ] = {-h[X] - gp->kdx * qd[X] - gp->cx * q[X],
                                -h[Y] - gp->kdy * qd[Y] - gp->cy * q[Y],
                                -h[G] - gp->kdg * qd[G] - gp->cg * q[G], -h[B] + sl.My};
        const double c = cos(q[G] * m.ca), sn = sin(q[G] * m.ca);
        const double bottom[3] = {-(v[2] * v[1] - c * Rdot * qd[B]) - STICK_DRIFT * v[0],
                                  -(-v[2] * v[0] + sn * Rdot * qd[B]) - STICK_DRIFT * v[1],
                                  -STICK_DRIFT * v[2]};
        double a[NQ], l[3];
        CHECK(saddle_solve(M, J, top, bottom, a, l) == 0, "LAPACK: state %d", n);
        double sa = 0.0, da = 0.0;
        for (int i = 0; i < NQ; i++) {
            sa = fmax(sa, fabs(a[i]));
            da = fmax(da, fabs(qdd[i] - a[i]));
        }
        const double got[3] = {sl.F1, sl.F2, sl.Mz};
        double sw = 0.0, dl = 0.0;
        for (int i = 0; i < 3; i++) { /* the torque counted at the spot's size */
            const double w = i == 2 ? 1.0 / cfg.contact.spot.a : 1.0;
            sw = fmax(sw, fabs(l[i]) * w);
            dl = fmax(dl, fabs(got[i] - l[i]) * w);
        }
        worst_a = fmax(worst_a, da / sa);
        worst_l = fmax(worst_l, dl / sw);
        CHECK(da <= 1e-10 * sa && dl <= 1e-10 * sw,
              "state %d (%s slip): qdd (%.9g, %.9g, %.9g, %.9g), the saddle point's (%.9g, "
              "%.9g, %.9g, %.9g); wrench (%.9g, %.9g, %.9g), its (%.9g, %.9g, %.9g)",
              n, zero_slip ? "zero" : "some", qdd[0], qdd[1], qdd[2], qdd[3], a[0], a[1], a[2],
              a[3], got[0], got[1], got[2], l[0], l[1], l[2]);
        CHECK(sl.N == N_in && sl.My == My, "state %d: N and M_y are the caller's: %.17g, %.17g",
              n, sl.N, sl.My);
    }
    printf("(d) stick accelerations on 400 random RG-1 states: worst relative error qdd %.3g, "
           "wrench %.3g (slip of the zero-slip states %.3g m/s)\n",
           worst_a, worst_l, worst_v);
}

/* (e): the velocity projection sets the slip to the target by the change of least kinetic
 * energy: min 1/2 d^T M d with J (q' + d) + v_V = target, i.e. [M -J^T; J 0] [d; mu] =
 * [0; target - v]; and d is M-orthogonal to every change z that keeps the slip (J z = 0). */
static void test_change_slip(void)
{
    shimmy_config cfg;
    gear_model g;
    if (rg1_setvalued(&cfg, &g))
        return;
    const rows_model m = rows_of(&cfg);
    unsigned long long rng = 0xc4a9e5119ULL;
    double worst_d = 0.0, worst_v = 0.0, worst_orth = 0.0;
    for (int n = 0; n < 400; n++) {
        double s[SHIMMY_NSTATE];
        random_state(&rng, &m, n % 3 == 0, s);
        double *q = s, *qd = s + NQ, target[3];
        for (int i = 0; i < 3; i++) /* n % 5 == 0: to rest, the stick's own projection */
            target[i] = n % 5 == 0 ? 0.0 : 0.01 * random_normal(&rng) / (i == 2 ? 0.08 : 1.0);
        gear_kinematics k;
        gear_contact_kinematics(&g, m.V, q, qd, &k);
        double before[NQ];
        memcpy(before, qd, sizeof before);
        CHECK(sim_change_slip(&g, &k, q[G], qd, target) == 0, "state %d: singular", n);
        double M[NQ * NQ], J[3][NQ], v0[3], v1[3], d[NQ], mu[3];
        gear_mass(&g, q, M);
        rows_at(&m, q, before, J, v0);
        const double zero[NQ] = {0.0, 0.0, 0.0, 0.0};
        const double dv[3] = {target[0] - v0[0], target[1] - v0[1], target[2] - v0[2]};
        CHECK(saddle_solve(M, J, zero, dv, d, mu) == 0, "LAPACK: state %d", n);
        double sd = 0.0, dd = 0.0;
        for (int i = 0; i < NQ; i++) {
            sd = fmax(sd, fabs(d[i]));
            dd = fmax(dd, fabs(qd[i] - before[i] - d[i]));
        }
        worst_d = fmax(worst_d, dd / sd);
        /* the slip after, from the rows of docs/model.md: exactly the target (v1 holds
         * V - R beta' ~ 1e-14 m/s of cancellation) */
        rows_at(&m, q, qd, J, v1);
        double ev = 0.0;
        for (int i = 0; i < 3; i++)
            ev = fmax(ev, fabs(v1[i] - target[i]) * (i == 2 ? 0.08 : 1.0));
        worst_v = fmax(worst_v, ev);
        /* a change z with J z = 0: z = w + c with c from the saddle point of -J w */
        double w[NQ], cz[NQ], nu[3], Jw[3] = {0};
        for (int i = 0; i < NQ; i++)
            w[i] = random_normal(&rng) * (i == B ? 10.0 : 1.0);
        for (int r = 0; r < 3; r++)
            for (int i = 0; i < NQ; i++)
                Jw[r] -= J[r][i] * w[i];
        CHECK(saddle_solve(M, J, zero, Jw, cz, nu) == 0, "LAPACK: state %d", n);
        double z[NQ], zMd = 0.0, zMz = 0.0, dMd = 0.0;
        for (int i = 0; i < NQ; i++)
            z[i] = w[i] + cz[i];
        for (int i = 0; i < NQ; i++)
            for (int j = 0; j < NQ; j++) {
                const double dj = qd[j] - before[j];
                zMd += z[i] * M[i * NQ + j] * dj;
                zMz += z[i] * M[i * NQ + j] * z[j];
                dMd += (qd[i] - before[i]) * M[i * NQ + j] * dj;
            }
        /* at rest already (target 0): no change at all */
        const double orth = dMd > 0.0 ? fabs(zMd) / sqrt(zMz * dMd) : 0.0;
        worst_orth = fmax(worst_orth, orth);
        CHECK(sd > 0.0 ? dd <= 1e-10 * sd && ev <= 1e-12 && orth <= 1e-10
                       : dd <= 1e-12 && ev <= 1e-12,
              "state %d: the change (%.9g, %.9g, %.9g, %.9g), the saddle point's (%.9g, %.9g, "
              "%.9g, %.9g); slip after off the target by %.3g m/s; cos(z, d)_M = %.3g",
              n, qd[0] - before[0], qd[1] - before[1], qd[2] - before[2], qd[3] - before[3],
              d[0], d[1], d[2], d[3], ev, orth);
    }
    printf("(e) slip projection on 400 random RG-1 states: worst relative error of the change "
           "%.3g, slip after off the target %.3g m/s, M-cosine to the null space %.3g\n",
           worst_d, worst_v, worst_orth);
}

/* ====================================================================== a rolling wheel */

/* The block again, but rolling for real (R = 0.45 m, J_y0 = 12 kg m^2) at V = 10 m/s under a
 * constant load, so that the bound of W answers the root calls deep inside it. Stuck, x and
 * R beta' move together: (m + J_y0 / R^2) x'' + c x = 0, and the friction that holds the spot
 * is F = k_r c x, k_r = J_y0 / (J_y0 + m R^2). From x = 0, x' = v0 it breaks where
 * k_r c |x| = f N; it slides with m x'' + c x = -s f N, J_y0 beta'' = s R f N (s = sgn v1),
 * until |v1| falls to eps. Every phase is closed-form, and so are the least-energy impulses
 * of the switches: a change dv of v1 = V + x' - R beta' moves x' by k_r dv and R beta' by
 * -(1 - k_r) dv. */
#define WHEEL_R 0.45
#define WHEEL_JY 12.0
#define WHEEL_V 10.0
#define WHEEL_N 8000.0

enum { W_STUCK = 0, W_SLIP = 1 };

typedef struct {
    double f, eps, kr, Om, Om0; /* friction, slip_eps, k_r, stuck and sliding frequencies */
    int mode;
    double sigma;              /* sgn v1 while sliding */
    double t0, x0, xd0, bd0;   /* the phase's start */
    double t_next;             /* its end */
    int n_ev, ev_kind[EV_MAX];
    double ev_t[EV_MAX];
} wheel_ref;

static void wheel_at(const wheel_ref *w, double t, double *x, double *xd, double *bd)
{
    const double tau = t - w->t0;
    if (w->mode == W_STUCK) {
        *x = w->x0 * cos(w->Om * tau) + w->xd0 / w->Om * sin(w->Om * tau);
        *xd = -w->x0 * w->Om * sin(w->Om * tau) + w->xd0 * cos(w->Om * tau);
        /* v1 = 0: R beta' = V + x' (the phase starts at zero slip) */
        *bd = w->bd0 + (*xd - w->xd0) / WHEEL_R;
        return;
    }
    const double fN = w->f * WHEEL_N, xc = -w->sigma * fN / BLOCK_C;
    *x = xc + (w->x0 - xc) * cos(w->Om0 * tau) + w->xd0 / w->Om0 * sin(w->Om0 * tau);
    *xd = -(w->x0 - xc) * w->Om0 * sin(w->Om0 * tau) + w->xd0 * cos(w->Om0 * tau);
    *bd = w->bd0 + w->sigma * WHEEL_R * fN * tau / WHEEL_JY;
}

/* What ends the phase, positive until then: stuck, f N - |F|; sliding, |v1| - eps. */
static double wheel_gap(const wheel_ref *w, double t)
{
    double x, xd, bd;
    wheel_at(w, t, &x, &xd, &bd);
    if (w->mode == W_STUCK)
        return w->f * WHEEL_N - w->kr * BLOCK_C * fabs(x);
    return w->sigma * (WHEEL_V + xd - WHEEL_R * bd) - w->eps;
}

/* The phase's end: the first sign change of the gap on a 10 us grid, bisected to round-off. */
static void wheel_next(wheel_ref *w)
{
    double a = w->t0, b = a;
    while (b < w->t0 + 1.0) {
        b = a + 1e-5;
        if (wheel_gap(w, b) <= 0.0)
            break;
        a = b;
    }
    for (int i = 0; i < 200 && b - a > 0.0; i++) {
        const double mid = 0.5 * (a + b);
        if (mid <= a || mid >= b)
            break;
        if (wheel_gap(w, mid) > 0.0)
            a = mid;
        else
            b = mid;
    }
    w->t_next = b;
}

/* Start a phase at t from (x, x', beta') with the slip moved by dv (the switch's impulse). */
static void wheel_start(wheel_ref *w, int mode, double t, double x, double xd, double bd,
                        double dv, int kind)
{
    w->mode = mode;
    w->t0 = t;
    w->x0 = x;
    w->xd0 = xd + w->kr * dv;
    w->bd0 = bd - (1.0 - w->kr) * dv / WHEEL_R;
    if (kind) {
        if (w->n_ev < EV_MAX) {
            w->ev_t[w->n_ev] = t;
            w->ev_kind[w->n_ev] = kind;
        }
        w->n_ev++;
    }
    wheel_next(w);
}

static void wheel_advance(wheel_ref *w, double t_to)
{
    while (w->t_next <= t_to) {
        const double t = w->t_next;
        double x, xd, bd;
        wheel_at(w, t, &x, &xd, &bd);
        const double v1 = WHEEL_V + xd - WHEEL_R * bd, fN = w->f * WHEEL_N;
        /* the wrench that would hold it: k_r (c x - m k v1), k = 100 1/s the stick's pull on
         * a drift of the slip (sim_stick.c) */
        const double F = w->kr * (BLOCK_C * x - BLOCK_M * STICK_DRIFT * v1);
        if (w->mode == W_STUCK || fabs(F) >= fN) { /* slip along the ray: against F */
            w->sigma = F > 0 ? -1.0 : 1.0;
            wheel_start(w, W_SLIP, t, x, xd, bd, 2.0 * w->eps * w->sigma - v1,
                        w->mode == W_STUCK ? EV_BREAK : EV_REVERSE);
        } else {
            wheel_start(w, W_STUCK, t, x, xd, bd, -v1, EV_STICK);
        }
    }
}

static void wheel_case(const spot_case *sc, double *worst_x, double *worst_t, int *n_checked)
{
    const double t_end = 0.07;
    char text[2048];
    snprintf(text, sizeof text,
             "[gear]\nmass = %.17g\nJ_x0 = 0\nJ_y0 = %.17g\nJ_z0 = %.17g\nJ_x0z0 = 0\n"
             "lever_l = %.17g\nalpha_deg = 0\nt_v = 0\ntrail_e = 0\nradius = %.17g\n"
             "c_x = %.17g\nc_y = %.17g\nc_gamma = %.17g\nk_dx = 0\nk_dy = 0\nk_dgamma = 0\n"
             "[contact]\nsemi_axis_a = %.17g\nsemi_axis_b = %.17g\npressure = %s\n"
             "f1 = %.17g\nf2 = %.17g\nrolling_h = 0\nnormal_load = %.17g\nmethod = %s\n"
             "stick = setvalued\n"
             "[run]\nspeed = %.17g\nt_end = %.17g\nrtol = 1e-10\natol = 1e-12\n",
             BLOCK_M, WHEEL_JY, BLOCK_JZ, BLOCK_L, WHEEL_R, BLOCK_C, BLOCK_C, BLOCK_CG, sc->a,
             sc->b, sc->pressure, sc->f1, sc->f2, WHEEL_N, sc->method, WHEEL_V, t_end);
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_load_string(text, "wheel.ini",
                                    SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,
                                    &cfg, &err) == SHIMMY_OK,
          "%s: the wheel's configuration: %s", sc->name, err.message);
    shimmy_friction *law = NULL;
    CHECK(shimmy_simulate_friction(&cfg, &law, &err) == SHIMMY_OK, "law: %s", err.message);
    shimmy_model *model = NULL;
    shimmy_sim *sim = law ? make_sim(&cfg, &model) : NULL;
    if (!sim) {
        shimmy_friction_delete(law);
        shimmy_model_delete(model);
        return;
    }
    shimmy_spot spot;
    shimmy_spot_at(&cfg.contact, 0.0, &spot);
    const double e_law = sliding_law_error(law, &spot, sc);
    wheel_ref w = {.f = sc->f1, .eps = sim->sd.slip_eps};
    w.kr = WHEEL_JY / (WHEEL_JY + BLOCK_M * WHEEL_R * WHEEL_R);
    w.Om = sqrt(BLOCK_C / (BLOCK_M + WHEEL_JY / (WHEEL_R * WHEEL_R)));
    w.Om0 = sqrt(BLOCK_C / BLOCK_M);
    /* from x = 0 at x' = v0: the break at Om t* = 1 rad, where k_r c A sin 1 = f N */
    const double A = sc->f1 * WHEEL_N / (w.kr * BLOCK_C * sin(1.0)), v0 = A * w.Om;
    const double state[SHIMMY_NSTATE] = {0, 0, 0, 0, v0, 0, 0, (WHEEL_V + v0) / WHEEL_R};
    CHECK(shimmy_sim_reset_state(sim, 0.0, state, &err) == SHIMMY_OK, "reset: %s",
          err.message);
    CHECK(sim->sd.bound_emin > 0.0, "%s: a constant spot has the inner bound of W", sc->name);
    wheel_start(&w, W_STUCK, 0.0, 0.0, v0, state[NQ + B], 0.0, 0);
    CHECK(fabs(w.t_next - 1.0 / w.Om) <= 1e-12, "%s: the reference breaks at %.17g, the closed "
          "form 1 / Om = %.17g", sc->name, w.t_next, 1.0 / w.Om);
    const double tol_x = (1e-7 + 40.0 * e_law) * A;
    double s[SHIMMY_NSTATE], ev_t[EV_MAX];
    int ev_kind[EV_MAX], n_ev = 0, stuck = shimmy_sim_sticks(sim), steps = 0;
    CHECK(stuck, "%s: rolling at zero slip with the force inside W starts stuck", sc->name);
    while (shimmy_sim_time(sim) < t_end && steps++ < 200000) {
        double prev[SHIMMY_NSTATE];
        shimmy_sim_state(sim, prev);
        if (!sim_go(sim, t_end, 0, sc->name))
            break;
        const double t = shimmy_sim_time(sim);
        const int now = shimmy_sim_sticks(sim);
        shimmy_sim_state(sim, s);
        double v[3];
        block_slip(s, v); /* t_c = e = 0 as for the block, but V and R of the wheel: */
        v[0] = WHEEL_V + s[NQ + X] - WHEEL_R * s[NQ + B];
        const double v0p = WHEEL_V + prev[NQ + X] - WHEEL_R * prev[NQ + B];
        int kind = 0;
        if (stuck && !now)
            kind = EV_BREAK;
        else if (!stuck && now)
            kind = EV_STICK;
        else if (!now && v[0] * v0p < 0.0)
            kind = EV_REVERSE;
        if (kind && n_ev < EV_MAX) {
            ev_t[n_ev] = t;
            ev_kind[n_ev] = kind;
        }
        n_ev += kind != 0;
        if (kind) { /* the slip the switch sets: 2 eps against the wrench, or 0 */
            const double F = w.kr * BLOCK_C * s[X], want = kind == EV_STICK ? 0.0
                                                        : -(F > 0 ? 1.0 : -1.0) * 2.0 * w.eps;
            /* v1 = V + x' - R beta' holds the round-off of its terms (~1e-15 m/s) */
            const double ulp = 64.0 * 2.2e-16 * (WHEEL_V + fabs(s[NQ + X]));
            CHECK(fabs(v[0] - want) <= 1e-9 * w.eps + ulp && fabs(v[1]) <= 1e-9 * w.eps &&
                      fabs(v[2]) <= 1e-9 * w.eps / sc->a,
                  "%s: switch %d at t = %.9g: slip (%.6g, %.3g, %.3g), the closed form (%.6g, "
                  "0, 0)", sc->name, kind, t, v[0], v[1], v[2], want);
        }
        wheel_advance(&w, t);
        double x, xd, bd;
        wheel_at(&w, t, &x, &xd, &bd);
        const double dx = fmax(fabs(s[X] - x), fabs(s[NQ + X] - xd) / w.Om0);
        *worst_x = fmax(*worst_x, dx / A);
        CHECK(dx <= tol_x && fabs(s[Y]) <= 1e-15 * A && fabs(s[G]) <= 1e-15,
              "%s: at t = %.9g (x, x') = (%.12g, %.12g), the closed form (%.12g, %.12g) (tol "
              "%.3g); y %.3g, gamma %.3g", sc->name, t, s[X], s[NQ + X], x, xd, tol_x, s[Y],
              s[G]);
        if (now) { /* (c): the wrench is the closed form's k_r c x, inside W */
            const double Fx = output(sim, "F_x"), F = w.kr * BLOCK_C * s[X];
            CHECK(fabs(Fx - F) <= 1e-12 * sc->f1 * WHEEL_N && fabs(Fx) < sc->f1 * WHEEL_N,
                  "%s: stuck at t = %.9g: F_x = %.12g, k_r c x = %.12g", sc->name, t, Fx, F);
        }
        stuck = now;
        (*n_checked)++;
    }
    CHECK(shimmy_sim_time(sim) == t_end, "%s: the run stopped at t = %.9g", sc->name,
          shimmy_sim_time(sim));
    wheel_advance(&w, t_end);
    CHECK(n_ev == w.n_ev && n_ev >= 3, "%s: %d switches, the closed form %d (at least 3: slip, "
          "stick, slip)", sc->name, n_ev, w.n_ev);
    char seq[EV_MAX * 20] = "";
    for (int i = 0; i < n_ev && i < w.n_ev && i < EV_MAX; i++) {
        /* a break moves by the error of rho over rho' = k_r c |x'| / (f N) ~ 40 1/s (the
         * position's ~1e-8 relative: ~1e-10 s; the law's e_law), a slip's end by the
         * velocity's error over |v1'| ~ 1e2 m/s^2 */
        const double dt = fabs(ev_t[i] - w.ev_t[i]);
        const double tol = 1e-8 + 40.0 * e_law * 1e-2;
        *worst_t = fmax(*worst_t, dt);
        CHECK(ev_kind[i] == w.ev_kind[i] && dt <= tol,
              "%s: switch %d of kind %d at t = %.17g, the closed form's of kind %d at %.17g "
              "(diff %.3g, tol %.3g)", sc->name, i, ev_kind[i], ev_t[i], w.ev_kind[i],
              w.ev_t[i], ev_t[i] - w.ev_t[i], tol);
        seq_append(seq, sizeof seq, ev_kind[i], ev_t[i]);
    }
    printf("  (f) %-22s:%s; t* - 1/Om = %.2g s, law error %.2g\n", sc->name, seq,
           n_ev ? ev_t[0] - 1.0 / w.Om : NAN, e_law);
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
    shimmy_friction_delete(law);
}

static void test_rolling_wheel(void)
{
    const spot_case *cases[] = {&block_cases[0], &block_cases[BLOCK_CASES - 1]};
    double worst_x = 0.0, worst_t = 0.0;
    int n = 0;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        wheel_case(cases[i], &worst_x, &worst_t, &n);
    printf("(f) rolling wheel, constant load: %d steps against the closed form, worst |x - x_cf| "
           "%.3g of the amplitude, switch times %.3g s\n", n, worst_x, worst_t);
}

int main(void)
{
    const clock_t c0 = clock();
    test_block_force();
    test_block_torque();
    test_rolling_wheel();
    test_stick_accelerations();
    test_change_slip();
    printf("%.2f s\n", (double)(clock() - c0) / CLOCKS_PER_SEC);
    return check_report("test_sim_stick");
}
