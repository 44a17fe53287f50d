/* One touchdown: the gear of gear.c with contact loads of the friction engine, integrated by
 * CVODE (BDF, dense direct solver, Jacobian below), spin-up end by root finding. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "gear_internal.h"
#include "sim_kernels.h"

#define G_STD 9.80665
#define SIM_MAX_ROWS 1e7

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };
/* State: q, qd, then three energies accumulated by integrating their power. */
enum { E_AIRCRAFT = 8, E_FRICTION = 9, E_DAMPING = 10, NSTATE = NSIM_STATE };

int sim_setup(sim_data *sd, const shimmy_config *cfg, const shimmy_friction *friction,
              shimmy_error *err)
{
    const shimmy_contact_config *c = &cfg->contact;
    memset(sd, 0, sizeof *sd);
    int status = gear_model_init(&sd->gear, &cfg->gear, err);
    if (status)
        return status;
    sd->contact = c;
    sd->V = cfg->run.V;
    sd->friction = friction;
    sd->spot_varies = c->load != SHIMMY_LOAD_CONSTANT || c->a_of_N.n > 0 || c->b_of_N.n > 0
                      || c->f1_of_N.n > 0 || c->f2_of_N.n > 0;
    shimmy_spot_at(c, 0.0, &sd->spot);
    return SHIMMY_OK;
}

/* Loads, generalised forces and accelerations at (t, q, qd). */
int sim_eval(sim_data *sd, double t, const double *s, gear_kinematics *k, gear_load *load,
             double qdd[NQ])
{
    const double *q = s, *qd = s + NQ;
    shimmy_contact_load sl;
    double Q[NQ];
    if (sd->spot_varies)
        shimmy_spot_at(sd->contact, t, &sd->spot);
    gear_contact_kinematics(&sd->gear, sd->V, q, qd, k);
    shimmy_friction_eval(sd->friction, &sd->spot, k->v1, k->v2, k->omega, &sl);
    sd->n_friction++;
    sd->last_t = t;
    memcpy(sd->last_s, s, sizeof sd->last_s);
    sd->last_spot_load = sl;
    sd->last_valid = 1;
    gear_load_from_spot(k, &sl, load);
    gear_generalized_forces(&sd->gear, load, Q);
    return gear_accelerations(&sd->gear, q, qd, Q, qdd);
}

/* Energy rates: work of the aircraft on the gear (-V Fx), friction dissipation (minus the
 * power of all contact loads in the runway frame, rolling resistance included), damping. */
void sim_energy_rates(const sim_data *sd, const double *s, const gear_kinematics *k,
                      const gear_load *load, double rate[3])
{
    const double *qd = s + NQ;
    rate[0] = -sd->V * load->Fx;
    rate[1] = -(load->Fx * k->vcx + load->Fy * k->vcy + load->Mz * k->omega + load->My * qd[B]);
    rate[2] = gear_damping_power(&sd->gear, qd);
}

/* CVODE integrates u = betad - V/R in place of betad: after spin-up u is small and its error
 * is held by atol, where an error of rtol betad would be of the order of delta in the slip. */
static void to_physical(const sim_data *sd, const double *cv, double *s)
{
    memcpy(s, cv, NSTATE * sizeof *s);
    s[NQ + B] += sd->spin_shift;
}

static int sim_rhs(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_data *sd = user;
    double s[NSTATE];
    to_physical(sd, N_VGetArrayPointer(y), s);
    double *f = N_VGetArrayPointer(ydot);
    gear_kinematics k;
    gear_load load;
    for (int i = 0; i < NQ; i++)
        f[i] = s[NQ + i];
    if (sim_eval(sd, t, s, &k, &load, f + NQ) != 0)
        return 1; /* recoverable: CVODE retries with a smaller step */
    sim_energy_rates(sd, s, &k, &load, f + 2 * NQ);
    return 0;
}

/* Derivative of the spot-frame resultants (F1, F2, Mz) in (v1, v2, omega), by forward
 * differences of the friction law: 3 evaluations instead of CVODE's 11 rhs evaluations. */
static void friction_jacobian(sim_data *sd, const gear_kinematics *k,
                              const shimmy_contact_load *l0, double JL[3][3])
{
    const shimmy_spot *spot = &sd->spot;
    double u = sqrt(k->v1 * k->v1 + k->v2 * k->v2 + spot->a * spot->a * k->omega * k->omega);
    double base[3] = {k->v1, k->v2, k->omega}, f0[3] = {l0->F1, l0->F2, l0->Mz};
    for (int j = 0; j < 3; j++) {
        double v[3] = {base[0], base[1], base[2]};
        double step = 1e-7 * (u + spot->delta + 1e-6);
        if (j == 2)
            step /= spot->a;
        v[j] += step;
        shimmy_contact_load l;
        shimmy_friction_eval(sd->friction, spot, v[0], v[1], v[2], &l);
        sd->n_friction++;
        double f1[3] = {l.F1, l.F2, l.Mz};
        for (int i = 0; i < 3; i++)
            JL[i][j] = (f1[i] - f0[i]) / step;
    }
}

int sim_jacobian_dense(sim_data *sd, double t, const double *s, double J[NSIM_STATE][NSIM_STATE])
{
    const gear_model *g = &sd->gear;
    const double *q = s, *qd = s + NQ;
    gear_kinematics k;
    gear_load load;
    double qdd[NQ];
    for (int i = 0; i < NSIM_STATE; i++)
        for (int j = 0; j < NSIM_STATE; j++)
            J[i][j] = 0.0;
    for (int i = 0; i < NQ; i++)
        J[i][NQ + i] = 1.0;

    /* reuse the rhs just computed at this point (CVODE evaluates f(t, y) before the Jacobian) */
    shimmy_contact_load sl;
    if (sd->last_valid && sd->last_t == t && memcmp(sd->last_s, s, sizeof sd->last_s) == 0) {
        if (sd->spot_varies)
            shimmy_spot_at(sd->contact, t, &sd->spot);
        gear_contact_kinematics(g, sd->V, q, qd, &k);
        sl = sd->last_spot_load;
        gear_load_from_spot(&k, &sl, &load);
        double Q[NQ];
        gear_generalized_forces(g, &load, Q);
        if (gear_accelerations(g, q, qd, Q, qdd) != 0)
            return 1;
    } else {
        if (sim_eval(sd, t, s, &k, &load, qdd) != 0)
            return 1;
        sl = sd->last_spot_load;
    }
    double JL[3][3];
    friction_jacobian(sd, &k, &sl, JL);

    double c = k.cos_psi, sn = k.sin_psi;
    /* d(v1, v2, omega)/d s_j and dpsi/d s_j for the columns that matter */
    int cols[5] = {G, NQ + X, NQ + Y, NQ + G, NQ + B};
    for (int n = 0; n < 5; n++) {
        int j = cols[n];
        double dvcx = 0, dvcy = 0, dom = 0, dpsi = 0;
        if (j == G)
            dpsi = g->cos_a;
        else if (j == NQ + X)
            dvcx = 1;
        else if (j == NQ + Y)
            dvcy = 1;
        else if (j == NQ + G) {
            dvcx = -g->tc;
            dvcy = g->e;
            dom = g->cos_a;
        } else
            dvcx = -g->R;
        double dv1 = c * dvcx + sn * dvcy + k.v2 * dpsi;
        double dv2 = -sn * dvcx + c * dvcy - k.v1 * dpsi;
        double dF1 = JL[0][0] * dv1 + JL[0][1] * dv2 + JL[0][2] * dom;
        double dF2 = JL[1][0] * dv1 + JL[1][1] * dv2 + JL[1][2] * dom;
        double dMz = JL[2][0] * dv1 + JL[2][1] * dv2 + JL[2][2] * dom;
        double dFx = c * dF1 - sn * dF2 - load.Fy * dpsi;
        double dFy = sn * dF1 + c * dF2 + load.Fx * dpsi;
        double col[NQ];
        col[X] = dFx;
        col[Y] = dFy;
        col[G] = -g->tc * dFx + g->e * dFy + g->cos_a * dMz;
        col[B] = -g->R * dFx;
        J[NQ + X][j] = col[X];
        J[NQ + Y][j] = col[Y];
        J[NQ + G][j] = col[G];
        J[NQ + B][j] = col[B];
    }
    /* stiffness, damping, velocity products h, and dM/dgamma qdd */
    J[NQ + X][X] -= g->cx;
    J[NQ + Y][Y] -= g->cy;
    J[NQ + G][G] -= g->cg;
    J[NQ + X][NQ + X] -= g->kdx;
    J[NQ + Y][NQ + Y] -= g->kdy;
    J[NQ + G][NQ + G] -= g->kdg;
    double yd = qd[Y], gd = qd[G], bd = qd[B];
    J[NQ + Y][NQ + G] += g->cyb * bd;
    J[NQ + Y][NQ + B] += g->cyb * gd;
    J[NQ + G][NQ + Y] -= g->cyb * bd;
    J[NQ + G][NQ + B] -= g->cyb * yd;
    J[NQ + B][NQ + G] -= -g->cyb * yd + 2.0 * g->sgb * gd;
    J[NQ + B][NQ + Y] -= -g->cyb * gd;
    J[NQ + Y][G] -= -g->cyb * qdd[B];
    J[NQ + B][G] -= -g->cyb * qdd[Y] + g->sgb * qdd[G];
    J[NQ + G][G] -= g->sgb * qdd[B];
    /* rows of qdd = M^-1 (d r / d s) */
    for (int j = 0; j < 2 * NQ; j++) {
        double col[NQ] = {J[NQ + X][j], J[NQ + Y][j], J[NQ + G][j], J[NQ + B][j]};
        if (gear_solve_mass(g, q[G], col) != 0)
            return 1;
        for (int i = 0; i < NQ; i++)
            J[NQ + i][j] = col[i];
    }
    /* energy rows are left zero: they feed nothing back, so Newton converges on them in one
     * step whatever their rows are (a modified Newton, exact on the gear rows). */
    return 0;
}

static int sim_jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *user, N_Vector t1,
                   N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    sim_data *sd = user;
    double J[NSIM_STATE][NSIM_STATE];
    sd->n_jac++;
    double s[NSTATE];
    to_physical(sd, N_VGetArrayPointer(y), s);
    if (sim_jacobian_dense(sd, t, s, J) != 0)
        return 1;
    for (int i = 0; i < NSIM_STATE; i++)
        for (int j = 0; j < NSIM_STATE; j++)
            SM_ELEMENT_D(Jm, i, j) = J[i][j];
    return 0;
}

double sim_spinup_slip(const shimmy_config *cfg)
{
    return fmax(cfg->contact.spot.delta, SIM_SPINUP_SLIP_RATIO * cfg->run.V);
}

/* Root: the slip w falls to sim_spinup_slip. While the spot still slides in spin or sideways,
 * w hovers at mm/s for tens of ms after the wheel has in effect spun up (docs/model.md). */
static int sim_root(realtype t, N_Vector y, realtype *gout, void *user)
{
    (void)t;
    sim_data *sd = user;
    double s[NSTATE];
    to_physical(sd, N_VGetArrayPointer(y), s);
    gout[0] = gear_slip(&sd->gear, sd->V, s + NQ) - sd->delta_root;
    return 0;
}

static void sim_silent(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)user;
}

/* ---- peaks: running maxima of |value| refined by a parabola through three samples ---- */

typedef struct {
    double t[3], v[3];
    int n;
    double max_abs, t_max;
} peak_tracker;

static void peak_init(peak_tracker *p)
{
    p->n = 0;
    p->max_abs = 0.0;
    p->t_max = NAN;
}

static void peak_add(peak_tracker *p, double t, double v)
{
    p->t[0] = p->t[1];
    p->v[0] = p->v[1];
    p->t[1] = p->t[2];
    p->v[1] = p->v[2];
    p->t[2] = t;
    p->v[2] = v;
    if (p->n < 3)
        p->n++;
    if (fabs(v) > p->max_abs || isnan(p->t_max)) {
        p->max_abs = fabs(v);
        p->t_max = t;
    }
    if (p->n < 3)
        return;
    double a = fabs(p->v[0]), b = fabs(p->v[1]), c = fabs(p->v[2]);
    int same = (p->v[0] > 0) == (p->v[1] > 0) && (p->v[1] > 0) == (p->v[2] > 0);
    double h = p->t[2] - p->t[1];
    if (same && b >= a && b >= c && fabs((p->t[1] - p->t[0]) - h) <= 1e-9 * h) {
        double curv = a - 2.0 * b + c;
        if (curv < 0.0) {
            double off = 0.5 * (a - c) / curv; /* vertex offset in steps, from the middle */
            if (fabs(off) <= 0.5) {
                double peak = b - 0.25 * (a - c) * off;
                if (peak > p->max_abs) {
                    p->max_abs = peak;
                    p->t_max = p->t[1] + off * h;
                }
            }
        }
    }
}

/* Turning points of v with hysteresis thr (a zig-zag): indices into idx, the first sample
 * excluded (it is no turn). Returns their number. */
static size_t zigzag(const double *v, size_t n, double thr, size_t *idx)
{
    int dir = 0;
    size_t imax = 0, imin = 0, ext = 0, nturn = 0;
    for (size_t i = 1; i < n; i++) {
        size_t turn = (size_t)-1;
        if (dir == 0) {
            if (v[i] > v[imax])
                imax = i;
            if (v[i] < v[imin])
                imin = i;
            if (v[imax] - v[i] > thr) {
                turn = imax;
                dir = -1;
                ext = i;
            } else if (v[i] - v[imin] > thr) {
                turn = imin;
                dir = 1;
                ext = i;
            }
        } else if (dir == 1) {
            if (v[i] > v[ext])
                ext = i;
            else if (v[ext] - v[i] > thr) {
                turn = ext;
                dir = -1;
                ext = i;
            }
        } else {
            if (v[i] < v[ext])
                ext = i;
            else if (v[i] - v[ext] > thr) {
                turn = ext;
                dir = 1;
                ext = i;
            }
        }
        if (turn != (size_t)-1 && turn > 0)
            idx[nturn++] = turn;
    }
    return nturn;
}

/* Smallest and largest of v[0..n-1], n >= 1. */
static void value_range(const double *v, size_t n, double *lo, double *hi)
{
    *lo = *hi = v[0];
    for (size_t i = 1; i < n; i++) {
        *lo = fmin(*lo, v[i]);
        *hi = fmax(*hi, v[i]);
    }
}

/* Slow envelope period of y: the swings of y larger than 5 % of its range give half-cycle
 * amplitudes; the turning points of that envelope, with a hysteresis of a quarter of its
 * range, give the period as twice their mean spacing. NaN with fewer than two turns or an
 * envelope that varies by less than 20 %. */
double sim_beat_period(const double *t, const double *y, size_t n)
{
    if (n < 5)
        return NAN;
    double lo, hi;
    value_range(y, n, &lo, &hi);
    if (!(hi > lo))
        return NAN;
    size_t *ext = malloc(n * sizeof *ext), *turn = malloc(n * sizeof *turn);
    double *at = malloc(n * sizeof *at), *av = malloc(n * sizeof *av);
    double period = NAN;
    if (!ext || !turn || !at || !av)
        goto out;
    size_t ne = zigzag(y, n, 0.05 * (hi - lo), ext), na = 0;
    for (size_t k = 1; k < ne; k++) {
        at[na] = t[ext[k]];
        av[na] = 0.5 * fabs(y[ext[k]] - y[ext[k - 1]]);
        na++;
    }
    if (na < 5)
        goto out;
    double alo, ahi;
    value_range(av, na, &alo, &ahi);
    if (!(ahi - alo > 0.2 * ahi))
        goto out;
    size_t nt = zigzag(av, na, 0.25 * (ahi - alo), turn);
    if (nt >= 2)
        period = 2.0 * (at[turn[nt - 1]] - at[turn[0]]) / (double)(nt - 1);
out:
    free(ext);
    free(turn);
    free(at);
    free(av);
    return period;
}

/* ---- the run ---- */

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Range of the aspect b/a over the loads a run can see (extremes sit at table nodes). */
static void aspect_range(const shimmy_contact_config *c, double *lo, double *hi)
{
    double loads[4 * SHIMMY_TABLE_MAX + 4];
    int n = 0;
    double nmin = c->spot.N, nmax = c->spot.N;
    if (c->load == SHIMMY_LOAD_RAMP) {
        nmin = fmin(c->load_initial, c->spot.N);
        nmax = fmax(c->load_initial, c->spot.N);
    } else if (c->load == SHIMMY_LOAD_TABLE && c->load_table.n > 0) {
        nmin = nmax = c->load_table.y[0];
        for (int i = 1; i < c->load_table.n; i++) {
            nmin = fmin(nmin, c->load_table.y[i]);
            nmax = fmax(nmax, c->load_table.y[i]);
        }
    }
    loads[n++] = nmin;
    loads[n++] = nmax;
    const shimmy_table *tabs[2] = {&c->a_of_N, &c->b_of_N};
    for (int k = 0; k < 2; k++)
        for (int i = 0; i < tabs[k]->n; i++)
            if (tabs[k]->x[i] > nmin && tabs[k]->x[i] < nmax)
                loads[n++] = tabs[k]->x[i];
    *lo = INFINITY;
    *hi = 0.0;
    for (int i = 0; i < n; i++) {
        double a = c->a_of_N.n ? shimmy_table_eval(&c->a_of_N, loads[i]) : c->spot.a;
        double b = c->b_of_N.n ? shimmy_table_eval(&c->b_of_N, loads[i]) : c->spot.b;
        double r = b / a;
        *lo = fmin(*lo, r);
        *hi = fmax(*hi, r);
    }
}

int shimmy_simulate_friction(const shimmy_config *cfg, shimmy_friction **out, shimmy_error *err)
{
    shimmy_spot spot;
    double lo, hi;
    shimmy_spot_at(&cfg->contact, 0.0, &spot);
    aspect_range(&cfg->contact, &lo, &hi);
    return shimmy_friction_make(cfg->contact.method, &spot, lo, hi, out, err);
}

static int store_row(shimmy_timeseries *ts, const double *row, shimmy_error *err)
{
    if (ts->rows == ts->capacity) {
        size_t cap = ts->capacity ? 2 * ts->capacity : 1024;
        double *d = realloc(ts->data, cap * SHIMMY_NCOL * sizeof *d);
        if (!d)
            return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory storing the time series");
        ts->data = d;
        ts->capacity = cap;
    }
    memcpy(ts->data + ts->rows * SHIMMY_NCOL, row, SHIMMY_NCOL * sizeof *row);
    ts->rows++;
    return SHIMMY_OK;
}

static int solver_failure(void *mem, int flag, const sim_data *sd, double t, const double *s,
                          shimmy_error *err)
{
    char *name = CVodeGetReturnFlagName(flag);
    int st = shimmy_error_set(
        err, SHIMMY_ESOLVER,
        "CVODE failed at t = %.9g s: %s (%d); state x = %.6g m, y = %.6g m, gamma = %.6g rad, "
        "xdot = %.6g m/s, ydot = %.6g m/s, gammadot = %.6g rad/s, betadot = %.6g rad/s, "
        "slip w = %.6g m/s",
        t, name ? name : "?", flag, s[X], s[Y], s[G], s[NQ + X], s[NQ + Y], s[NQ + G], s[NQ + B],
        gear_slip(&sd->gear, sd->V, s + NQ));
    free(name);
    (void)mem;
    return st;
}

int shimmy_simulate(const shimmy_config *cfg, const shimmy_sim_options *options,
                    shimmy_summary *summary, shimmy_error *err)
{
    return sim_run(cfg, NULL, options, 0, summary, err);
}

int shimmy_simulate_prepared(const shimmy_config *cfg, const shimmy_friction *friction,
                             const shimmy_sim_options *options, shimmy_summary *summary,
                             shimmy_error *err)
{
    if (!friction)
        return shimmy_error_set(err, SHIMMY_EINVAL, "simulate: no prepared friction law");
    if (shimmy_friction_get_method(friction) != cfg->contact.method)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "simulate: the prepared friction law is '%s', the run asks '%s'",
                                shimmy_friction_method_name(shimmy_friction_get_method(friction)),
                                shimmy_friction_method_name(cfg->contact.method));
    return sim_run(cfg, friction, options, 0, summary, err);
}

int sim_run(const shimmy_config *cfg, const shimmy_friction *friction,
            const shimmy_sim_options *options, int dq_jacobian, shimmy_summary *summary,
            shimmy_error *err)
{
    double wall0 = now_seconds();
    static const shimmy_sim_options no_options;
    const shimmy_sim_options *opt = options ? options : &no_options;
    const shimmy_run *run = &cfg->run;
    shimmy_summary sum;
    int status = SHIMMY_OK;

    if (!(run->t_end > 0) || !(run->output_step > 0) || !(run->rtol > 0) || !(run->atol > 0)
        || !(run->V > 0) || !(run->max_step >= 0))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "[run]: need speed > 0, t_end > 0, output_step > 0, rtol > 0, "
                                "atol > 0, max_step >= 0 (got %g, %g, %g, %g, %g, %g)",
                                run->V, run->t_end, run->output_step, run->rtol, run->atol,
                                run->max_step);
    /* rows are buffered: bound their number before converting it to size_t */
    if (!(run->t_end / run->output_step <= SIM_MAX_ROWS))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "[run]: t_end / output_step = %g output rows: expected at most %g "
                                "(raise output_step)",
                                run->t_end / run->output_step, (double)SIM_MAX_ROWS);

    sim_data sd;
    status = sim_setup(&sd, cfg, friction, err);
    if (status)
        return status;
    shimmy_friction *own = NULL;
    if (!sd.friction) {
        status = shimmy_simulate_friction(cfg, &own, err);
        if (status)
            return status;
        sd.friction = own;
    }
    sd.delta_root = sim_spinup_slip(cfg);
    sd.spin_shift = run->V / cfg->gear.R;
    if (opt->series)
        opt->series->rows = 0; /* the rows of this run only; capacity is reused */

    size_t nout = (size_t)ceil(run->t_end / run->output_step - 1e-9);
    double *ybuf = malloc((nout + 2) * sizeof *ybuf), *tbuf = malloc((nout + 2) * sizeof *tbuf);
    SUNContext ctx = NULL;
    void *mem = NULL;
    N_Vector y = NULL, abstol = NULL;
    SUNMatrix A = NULL;
    SUNLinearSolver LS = NULL;
    if (!ybuf || !tbuf) {
        status = shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
        goto done;
    }
    if (SUNContext_Create(NULL, &ctx) != 0) {
        status = shimmy_error_set(err, SHIMMY_ENOMEM, "SUNContext_Create failed");
        goto done;
    }
    y = N_VNew_Serial(NSTATE, ctx);
    abstol = N_VNew_Serial(NSTATE, ctx);
    mem = CVodeCreate(CV_BDF, ctx);
    A = SUNDenseMatrix(NSTATE, NSTATE, ctx);
    if (A)
        LS = sim_kernels_dense_solver(A, ctx);
    if (!y || !abstol || !mem || !A || !LS) {
        status = shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory creating CVODE");
        goto done;
    }
    /* the library's kernels are unoptimised: ours, of the same arithmetic (sim_kernels.h) */
    sim_kernels_vector(y);
    sim_kernels_vector(abstol);
    sim_kernels_matrix(A);
    double *cv = N_VGetArrayPointer(y), s[NSTATE]; /* CVODE's state, the physical one */
    memset(s, 0, sizeof s);
    s[X] = run->x0;
    s[Y] = run->y0;
    s[G] = run->gamma0;
    s[NQ + X] = run->xdot0;
    s[NQ + Y] = run->ydot0;
    s[NQ + G] = run->gammadot0;
    memcpy(cv, s, sizeof s);
    cv[NQ + B] -= sd.spin_shift;
    /* energies: their absolute tolerance at rtol times the energy of the spun-up wheel */
    double e_ref = 0.5 * cfg->gear.Jy0 * pow(run->V / cfg->gear.R, 2) + 1.0;
    double *at = N_VGetArrayPointer(abstol);
    for (int i = 0; i < NSTATE; i++)
        at[i] = i < 2 * NQ ? run->atol : run->rtol * e_ref;

    int flag = CVodeInit(mem, sim_rhs, 0.0, y);
    if (!flag)
        flag = CVodeSVtolerances(mem, run->rtol, abstol);
    if (!flag)
        flag = CVodeSetUserData(mem, &sd);
    if (!flag)
        flag = CVodeSetErrHandlerFn(mem, sim_silent, NULL);
    if (!flag)
        flag = CVodeSetLinearSolver(mem, LS, A);
    if (!flag && !dq_jacobian)
        flag = CVodeSetJacFn(mem, sim_jac);
    if (!flag)
        flag = CVodeSetMaxNumSteps(mem, 1000000);
    if (!flag && run->max_step > 0)
        flag = CVodeSetMaxStep(mem, run->max_step);
    if (!flag)
        flag = CVodeSetStopTime(mem, run->t_end);
    int rootdir = -1;
    if (!flag)
        flag = CVodeRootInit(mem, 1, sim_root);
    if (!flag)
        flag = CVodeSetRootDirection(mem, &rootdir);
    if (!flag)
        flag = CVodeSetNoInactiveRootWarn(mem);
    if (flag) {
        status = solver_failure(mem, flag, &sd, 0.0, s, err);
        goto done;
    }

    sum.spinup_time = NAN;
    peak_tracker pk_nx, pk_ny, pk_nx_after, pk_ny_after, pk_x, pk_y, pk_g;
    peak_init(&pk_nx);
    peak_init(&pk_ny);
    peak_init(&pk_nx_after);
    peak_init(&pk_ny_after);
    peak_init(&pk_x);
    peak_init(&pk_y);
    peak_init(&pk_g);
    double e0 = gear_kinetic(&sd.gear, s, s + NQ) + gear_potential(&sd.gear, s);
    double e_scale = fabs(e0), e_resid = 0.0;
    size_t nbuf = 0;
    double t = 0.0, next_progress = 0.0;
    int spun_up = 0;

    for (size_t kout = 0; kout <= nout;) {
        double tout = kout == nout ? run->t_end : (double)kout * run->output_step;
        if (kout > 0) {
            flag = CVode(mem, tout, y, &t, CV_NORMAL);
            to_physical(&sd, cv, s);
            if (flag < 0) {
                status = solver_failure(mem, flag, &sd, t, s, err);
                goto done;
            }
            if (flag == CV_ROOT_RETURN) {
                sum.spinup_time = t;
                spun_up = 1;
                CVodeRootInit(mem, 0, NULL);
                continue;
            }
        }
        /* one sample: loads and accelerations at the state reached */
        gear_kinematics k;
        gear_load load;
        double qdd[NQ];
        if (sim_eval(&sd, t, s, &k, &load, qdd) != 0) {
            if (kout == 0) { /* let CVODE meet it too, and report it in its words */
                double t1 = 0.0;
                flag = CVode(mem, fmin(run->output_step, run->t_end), y, &t1, CV_NORMAL);
                to_physical(&sd, cv, s);
                if (flag < 0) {
                    status = solver_failure(mem, flag, &sd, t1, s, err);
                    goto done;
                }
            }
            status = shimmy_error_set(err, SHIMMY_ESOLVER,
                                      "the mass matrix lost positive definiteness at t = %.9g s "
                                      "(gamma = %.6g rad): the motion left the linear model",
                                      t, s[G]);
            goto done;
        }
        double nx = (qdd[X] - sd.gear.tc * qdd[G]) / G_STD, ny = qdd[Y] / G_STD;
        double T = gear_kinetic(&sd.gear, s, s + NQ), U = gear_potential(&sd.gear, s);
        double resid = T + U - s[E_AIRCRAFT] + s[E_FRICTION] + s[E_DAMPING] - e0;
        e_scale = fmax(e_scale, fmax(T + U, fmax(fabs(s[E_AIRCRAFT]), s[E_FRICTION])));
        e_resid = fmax(e_resid, fabs(resid));
        peak_add(&pk_nx, t, nx);
        peak_add(&pk_ny, t, ny);
        peak_add(&pk_x, t, s[X]);
        peak_add(&pk_y, t, s[Y]);
        peak_add(&pk_g, t, s[G]);
        if (spun_up) {
            peak_add(&pk_nx_after, t, nx);
            peak_add(&pk_ny_after, t, ny);
        }
        tbuf[nbuf] = t;
        ybuf[nbuf] = s[Y];
        nbuf++;
        if (opt->series) {
            double row[SHIMMY_NCOL];
            row[SHIMMY_COL_T] = t;
            row[SHIMMY_COL_X] = s[X];
            row[SHIMMY_COL_Y] = s[Y];
            row[SHIMMY_COL_GAMMA] = s[G];
            row[SHIMMY_COL_BETA_DOT] = s[NQ + B];
            row[SHIMMY_COL_W] = k.vcx;
            row[SHIMMY_COL_NX] = nx;
            row[SHIMMY_COL_NY] = ny;
            row[SHIMMY_COL_FX] = load.Fx;
            row[SHIMMY_COL_FY] = load.Fy;
            row[SHIMMY_COL_MZ] = load.Mz;
            row[SHIMMY_COL_N] = load.N;
            row[SHIMMY_COL_MY] = load.My;
            row[SHIMMY_COL_XDOT] = s[NQ + X];
            row[SHIMMY_COL_YDOT] = s[NQ + Y];
            row[SHIMMY_COL_GAMMA_DOT] = s[NQ + G];
            row[SHIMMY_COL_KINETIC] = T;
            row[SHIMMY_COL_POTENTIAL] = U;
            row[SHIMMY_COL_WORK_AIRCRAFT] = s[E_AIRCRAFT];
            row[SHIMMY_COL_FRICTION_DISSIPATION] = s[E_FRICTION];
            row[SHIMMY_COL_DAMPING_DISSIPATION] = s[E_DAMPING];
            row[SHIMMY_COL_ENERGY_RESIDUAL] = resid;
            status = store_row(opt->series, row, err);
            if (status)
                goto done;
        }
        if (opt->progress && t >= next_progress) {
            next_progress = t + 0.01 * run->t_end;
            if (opt->progress(opt->progress_user, t, run->t_end)) {
                status = shimmy_error_set(err, SHIMMY_EINTERRUPTED, "run stopped at t = %.6g s", t);
                goto done;
            }
        }
        kout++;
    }

    sum.max_abs_nx_g = pk_nx.max_abs;
    sum.t_max_nx = pk_nx.t_max;
    sum.max_abs_ny_g = pk_ny.max_abs;
    sum.t_max_ny = pk_ny.t_max;
    sum.max_abs_nx_after_spinup_g = spun_up ? pk_nx_after.max_abs : NAN;
    sum.max_abs_ny_after_spinup_g = spun_up ? pk_ny_after.max_abs : NAN;
    sum.max_abs_x = pk_x.max_abs;
    sum.max_abs_y = pk_y.max_abs;
    sum.max_abs_gamma = pk_g.max_abs;
    sum.beat_period_y = sim_beat_period(tbuf, ybuf, nbuf); /* the whole run, as fig. 2 */
    sum.energy_error = e_scale > 0 ? e_resid / e_scale : 0.0;
    long nst = 0, nfe = 0, nfels = 0, nje = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumLinRhsEvals(mem, &nfels);
    CVodeGetNumJacEvals(mem, &nje);
    sum.steps = nst;
    sum.rhs_evaluations = nfe + nfels;
    sum.jacobian_evaluations = nje;
    sum.friction_evaluations = sd.n_friction;
    sum.wall_seconds = now_seconds() - wall0;
    if (summary)
        *summary = sum;

done:
    free(ybuf);
    free(tbuf);
    if (LS)
        SUNLinSolFree(LS);
    if (A)
        SUNMatDestroy(A);
    if (mem)
        CVodeFree(&mem);
    if (y)
        N_VDestroy(y);
    if (abstol)
        N_VDestroy(abstol);
    if (ctx)
        SUNContext_Free(&ctx);
    shimmy_friction_delete(own);
    return status;
}
