/* The simulation of a touchdown: all that changes while a model (model.c) stays read-only,
 * over CVODE (BDF, the project's dense kernels, the analytic Jacobian of sim_rhs.c, the
 * spin-up root, with the landing model the roots of lift-off and bottoming). Reset, advance,
 * step, outputs, inputs; save and restore in sim_save.c.
 *
 * Save and restore: CVODE's public API can neither read nor write its whole memory (the
 * Nordsieck history, step size and order, the linear solver's saved Jacobian), so a saved
 * state is the point where the integrator last started afresh (reset or an input change)
 * and the integrator calls made since; restoring starts a fresh integrator there and replays
 * them. CVODE is deterministic, so the result is the saved simulation to the bit, which the
 * restore checks. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_internal.h"
#include "sim_kernels.h"
#include "sundials_check.h"
#include "spot_laws.h"

#define G_STD 9.80665
#define SIM_MAX_STEPS 1000000L /* steps within one CVode call */

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

/* ============================================================================ integrator */

static void silent(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code;
    (void)module;
    (void)function;
    (void)msg;
    (void)user;
}

/* Add the finished integrator's counters to those carried across restarts, then free it. */
void integrator_free(shimmy_sim *sim)
{
    long c[3];
    integrator_counters(sim, c);
    for (int i = 0; i < 3; i++)
        sim->now.done[i] += c[i];
    if (sim->mem)
        CVodeFree(&sim->mem);
    if (sim->LS)
        SUNLinSolFree(sim->LS);
    if (sim->A)
        SUNMatDestroy(sim->A);
    if (sim->y)
        N_VDestroy(sim->y);
    if (sim->abstol)
        N_VDestroy(sim->abstol);
    sim->LS = NULL;
    sim->A = NULL;
    sim->y = sim->abstol = NULL;
}

/* CVODE's options, all set afresh at every start: a restart is the same whatever came before. */
static int integrator_options(shimmy_sim *sim)
{
    const shimmy_run *run = &sim->model->cfg.run;
    void *mem = sim->mem;
    int flag = CVodeInit(mem, sim_cvode_rhs, sim->now.t, sim->y);
    if (!flag)
        flag = CVodeSVtolerances(mem, run->rtol, sim->abstol);
    if (!flag)
        flag = CVodeSetUserData(mem, &sim->sd);
    if (!flag)
        flag = CVodeSetErrHandlerFn(mem, silent, NULL);
    if (!flag)
        flag = CVodeSetLinearSolver(mem, sim->LS, sim->A);
    if (!flag && !sim->dq_jacobian)
        flag = CVodeSetJacFn(mem, sim_cvode_jac);
    if (!flag)
        flag = CVodeSetMaxNumSteps(mem, SIM_MAX_STEPS);
    if (!flag)
        flag = sim_jacobian_frequency(sim);
    if (!flag && run->max_step > 0)
        flag = CVodeSetMaxStep(mem, run->max_step);
    if (!flag)
        flag = roots_init(sim);
    return flag;
}

/* Start a fresh integrator at the simulation's state now; that point becomes the base. */
int integrator_start(shimmy_sim *sim, shimmy_error *err)
{
    const shimmy_config *cfg = &sim->model->cfg;
    integrator_free(sim);
    sim_set_inputs(&sim->sd, sim->now.V, sim->now.N_input);
    sim->sd.lm.driven = sim->now.driven;
    sim->sd.spin_shift = sim->now.V / cfg->gear.R;
    sim->sd.limit_warm = 0;
    sim_limit_bound_init(&sim->sd);
    int rc = sim->sd.setvalued ? sim_settle_mode(sim, err) : SHIMMY_OK;
    if (rc) {
        sim->failed = 1;
        return rc;
    }
    sim->sd.stick = sim->now.stick;
    sim->sd.root_spinup = !sim->now.spun_up;
    const int n = sim->sd.n;
    sim->y = N_VNew_Serial(n, sim->ctx);
    sim->abstol = N_VNew_Serial(n, sim->ctx);
    sim->mem = CVodeCreate(CV_BDF, sim->ctx);
    sim->A = SUNDenseMatrix(n, n, sim->ctx);
    if (sim->A)
        sim->LS = sim_kernels_dense_solver(sim->A, sim->ctx);
    if (!sim->y || !sim->abstol || !sim->mem || !sim->A || !sim->LS) {
        sim->failed = 1;
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory creating CVODE");
    }
    /* the library's kernels are unoptimised: ours, of the same arithmetic (sim_kernels.h) */
    sim_kernels_vector(sim->y);
    sim_kernels_vector(sim->abstol);
    sim_kernels_matrix(sim->A);
    double *cv = N_VGetArrayPointer(sim->y);
    memcpy(cv, sim->now.s, (size_t)n * sizeof *cv);
    cv[NQ + B] -= sim->sd.spin_shift;
    /* energies: their absolute tolerance at rtol times the energy of the spun-up wheel (or of
     * the sinking aircraft, if larger) */
    double e_ref = 0.5 * cfg->gear.Jy0 * pow(sim->now.V / cfg->gear.R, 2) + 1.0;
    if (sim->sd.landing)
        e_ref = fmax(e_ref, 0.5 * sim->sd.lm.M * pow(sim->sd.lm.v_sink, 2));
    double *at = N_VGetArrayPointer(sim->abstol);
    for (int i = 0; i < n; i++) {
        int energy = sim_is_energy(i);
        at[i] = energy ? cfg->run.rtol * e_ref : cfg->run.atol;
    }
    int flag = integrator_options(sim);
    if (flag) {
        sim->failed = 1;
        return sim_solver_failure(sim, flag, err);
    }
    sim->now.n_friction = sim->sd.n_friction;
    sim->now.n_jac = sim->sd.n_jac;
    sim->base = sim->now;
    sim->nops = 0;
    sim->failed = 0;
    sim->stale = 0;
    sim->bound = INFINITY;
    return SHIMMY_OK;
}

int integrator_ready(shimmy_sim *sim, int need_at_now, shimmy_error *err)
{
    double tn = sim->now.t;
    if (!sim->stale && need_at_now && sim->mem && CVodeGetCurrentTime(sim->mem, &tn) == 0 &&
        tn != sim->now.t)
        sim->stale = 1; /* past the last sample: go on from the sample */
    return sim->stale ? integrator_start(sim, err) : SHIMMY_OK;
}

/* The physical state of CVODE's vector into the simulation's view. */
static void take_state(shimmy_sim *sim, double t)
{
    sim->now.t = t;
    sim_to_physical(&sim->sd, N_VGetArrayPointer(sim->y), sim->now.s);
}

/* ============================================================================ simulation */

int shimmy_sim_make(const shimmy_model *model, shimmy_sim **out, shimmy_error *err)
{
    *out = NULL;
    shimmy_sim *sim = calloc(1, sizeof *sim);
    if (!sim)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "simulation: out of memory");
    sim->model = model;
    sim_setup_gear(&sim->sd, &model->gear, model->landing ? &model->lm : NULL, &model->cfg,
                   model->friction);
    int rc = SHIMMY_OK;
    if (SUNContext_Create(NULL, &sim->ctx) != 0)
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "SUNContext_Create failed");
    if (!rc)
        rc = shimmy_sim_reset(sim, err);
    if (rc) {
        shimmy_sim_delete(sim);
        return rc;
    }
    *out = sim;
    return SHIMMY_OK;
}

void shimmy_sim_delete(shimmy_sim *sim)
{
    if (!sim)
        return;
    integrator_free(sim);
    if (sim->ctx)
        SUNContext_Free(&sim->ctx);
    free(sim->ops);
    free(sim);
}

void sim_use_dq_jacobian(shimmy_sim *sim, int on)
{
    sim->dq_jacobian = on;
}

/* A reset: state s at time t, the model's inputs, counters and energies at zero. */
static int reset_to(shimmy_sim *sim, double t, const double *state, shimmy_error *err)
{
    const shimmy_config *cfg = &sim->model->cfg;
    integrator_free(sim);
    memset(&sim->now, 0, sizeof sim->now);
    sim->sd.n_friction = sim->sd.n_jac = 0;
    sim->now.t = t;
    memcpy(sim->now.s, state, SHIMMY_NSTATE * sizeof *state);
    if (sim->sd.landing)
        memcpy(sim->now.s + SIM_DELTA, state + SHIMMY_NSTATE,
               (SHIMMY_NSTATE_LANDING - SHIMMY_NSTATE) * sizeof *state);
    sim->now.V = cfg->run.V;
    sim->now.N_input = NAN;
    sim->now.t_spinup = NAN;
    sim->now.t_liftoff = NAN;
    sim->now.attach_z = sim->now.attach_vz = sim->now.t_attach = NAN;
    sim->now.t_stuck = NAN;
    sim->now.t_switch = -INFINITY;
    sim->sd.lm.driven = 0;
    sim_set_inputs(&sim->sd, sim->now.V, sim->now.N_input);
    if (sim->sd.landing) {
        const double *s = sim->now.s;
        sim->now.in_contact = sim_on_runway(s);
        sim->now.past_stop = s[SIM_STROKE] > sim->sd.lm.smax;
    }
    sim->now.spun_up = sim_slip(&sim->sd, sim->now.s) <= sim->sd.delta_root;
    if (sim->now.spun_up)
        sim->now.t_spinup = t;
    sim->now.e0 = sim_energy(&sim->sd, sim->now.s);
    return integrator_start(sim, err);
}

int shimmy_sim_reset(shimmy_sim *sim, shimmy_error *err)
{
    const shimmy_run *run = &sim->model->cfg.run;
    /* touchdown: the tyre just touches, both masses sink at v_s, the strut at rest */
    double s[SHIMMY_NSTATE_LANDING] = {run->x0,    run->y0,    run->gamma0,    0.0,
                                       run->xdot0, run->ydot0, run->gammadot0, 0.0,
                                       0.0,        sim->sd.lm.s0, sim->sd.lm.v_sink, 0.0};
    return reset_to(sim, 0.0, s, err);
}

int shimmy_sim_reset_state(shimmy_sim *sim, double t, const double *state, shimmy_error *err)
{
    if (!isfinite(t))
        return shimmy_error_set(err, SHIMMY_EINVAL, "reset: time %g: expected a finite time", t);
    for (int i = 0; i < shimmy_sim_state_count(sim); i++)
        if (!isfinite(state[i]))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "reset: state[%d] = %g: expected finite values", i, state[i]);
    return reset_to(sim, t, state, err);
}

int refuse_failed(const shimmy_sim *sim, shimmy_error *err)
{
    return shimmy_error_set(err, SHIMMY_ESOLVER,
                            "simulation: the integrator failed at t = %.9g s: expected a reset "
                            "or a restore first",
                            sim->now.t);
}

int log_op(shimmy_sim *sim, int kind, double t_stop, double step, long ncalls,
                  shimmy_error *err)
{
    if (sim->nops == sim->cap) {
        size_t cap = sim->cap ? 2 * sim->cap : 16;
        sim_op *ops = realloc(sim->ops, cap * sizeof *ops);
        if (!ops)
            return shimmy_error_set(err, SHIMMY_ENOMEM, "simulation: out of memory");
        sim->ops = ops;
        sim->cap = cap;
    }
    sim->ops[sim->nops++] = (sim_op){kind, 0, t_stop, step, ncalls};
    return SHIMMY_OK;
}

/* The CVode calls of an advance to t_stop, sampling at the multiples of step (0: none);
 * stops after max_calls calls when max_calls >= 0 (a replay). *ncalls gets the count. */
int advance_calls(shimmy_sim *sim, double t_stop, double step,
                         const shimmy_sampling *smp, long max_calls, long *ncalls,
                         shimmy_error *err)
{
    long k = 0, nout = 0;
    if (step > 0) {
        k = (long)floor(sim->now.t / step + 1e-9) + 1;
        nout = (long)ceil(t_stop / step - 1e-9);
        while (k < nout && (double)k * step <= sim->now.t)
            k++;
    }
    *ncalls = 0;
    int flag = CVodeSetStopTime(sim->mem, t_stop);
    if (flag)
        return sim_solver_failure(sim, flag, err);
    sim->bound = t_stop;
    for (;;) {
        if (max_calls >= 0 && *ncalls >= max_calls)
            return SHIMMY_OK;
        double tout = k < nout ? (double)k * step : t_stop, t = sim->now.t;
        flag = CVode(sim->mem, tout, sim->y, &t, CV_NORMAL);
        (*ncalls)++;
        take_state(sim, t);
        if (flag < 0)
            return sim_solver_failure(sim, flag, err);
        if (flag == CV_ROOT_RETURN) {
            int rc = sim_on_roots(sim, t, err);
            if (rc)
                return rc;
            continue;
        }
        int stop = smp && smp->sample ? smp->sample(smp->user, sim) : 0;
        if (tout == t_stop)
            return SHIMMY_OK;
        k++;
        if (stop)
            return shimmy_error_set(err, SHIMMY_EINTERRUPTED, "run stopped at t = %.6g s", t);
    }
}

int shimmy_sim_advance(shimmy_sim *sim, double t_stop, const shimmy_sampling *sampling,
                       shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    if (!(t_stop >= sim->now.t) || !isfinite(t_stop))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "advance: t_stop = %g: expected a finite time >= %.17g (now)",
                                t_stop, sim->now.t);
    double step = 0.0;
    if (sampling) {
        step = sampling->step;
        if (!(step > 0) || !isfinite(step) || !(fabs(t_stop - sim->now.t) / step < 1e12))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "advance: sampling step %g: expected a number > 0 and at "
                                    "most 10^12 samples",
                                    step);
    }
    if (t_stop == sim->now.t)
        return SHIMMY_OK;
    long ncalls = 0;
    int rc = integrator_ready(sim, 1, err);
    if (rc)
        return rc;
    rc = advance_calls(sim, t_stop, step, sampling, -1, &ncalls, err);
    if (rc == SHIMMY_EINTERRUPTED) {
        /* CVODE may be past the sample it stopped at: go on from the sample, afresh */
        shimmy_error ignore;
        int rs = integrator_start(sim, &ignore);
        return rs ? rs : rc;
    }
    if (rc) {
        sim->failed = 1;
        return rc;
    }
    return log_op(sim, OP_ADVANCE, t_stop, step, ncalls, err);
}

int step_call(shimmy_sim *sim, double t_limit, shimmy_error *err)
{
    int flag = CVodeSetStopTime(sim->mem, t_limit);
    if (flag)
        return sim_solver_failure(sim, flag, err);
    sim->bound = t_limit;
    double t = sim->now.t;
    flag = CVode(sim->mem, t_limit, sim->y, &t, CV_ONE_STEP);
    take_state(sim, t);
    if (flag < 0)
        return sim_solver_failure(sim, flag, err);
    return flag == CV_ROOT_RETURN ? sim_on_roots(sim, t, err) : SHIMMY_OK;
}

int shimmy_sim_step(shimmy_sim *sim, double t_limit, shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    if (!(t_limit >= sim->now.t) || !isfinite(t_limit))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "step: t_limit = %g: expected a finite time >= %.17g (now)",
                                t_limit, sim->now.t);
    if (t_limit == sim->now.t)
        return SHIMMY_OK;
    int rc = integrator_ready(sim, 1, err);
    if (!rc)
        rc = step_call(sim, t_limit, err);
    if (rc) {
        sim->failed = 1;
        return rc;
    }
    return log_op(sim, OP_STEP, t_limit, 0.0, 1, err);
}

/* Without a stop time CVODE steps past t freely; a bound it was given stays until a restart
 * (SUNDIALS 6.4 cannot clear one). */
int sample_calls(shimmy_sim *sim, double t, double bound, long *ncalls, shimmy_error *err)
{
    *ncalls = 0;
    if (isfinite(bound)) {
        int flag = CVodeSetStopTime(sim->mem, bound);
        if (flag)
            return sim_solver_failure(sim, flag, err);
        sim->bound = bound;
    }
    for (;;) {
        double tr = sim->now.t;
        int flag = CVode(sim->mem, t, sim->y, &tr, CV_NORMAL);
        (*ncalls)++;
        take_state(sim, tr);
        if (flag < 0)
            return sim_solver_failure(sim, flag, err);
        if (flag == CV_ROOT_RETURN) {
            int rc = sim_on_roots(sim, tr, err);
            if (rc)
                return rc;
            continue;
        }
        return SHIMMY_OK;
    }
}

int shimmy_sim_sample_at(shimmy_sim *sim, double t, double t_bound, shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    if (!(t >= sim->now.t) || !isfinite(t) || !(t_bound >= t))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "sample: t = %g, bound %g: expected a finite time >= %.17g "
                                "(now) and a bound >= it",
                                t, t_bound, sim->now.t);
    if (t == sim->now.t)
        return SHIMMY_OK;
    /* a stop time already given cannot be lifted, nor set behind CVODE: start afresh then */
    double tn = sim->now.t;
    if (sim->mem)
        CVodeGetCurrentTime(sim->mem, &tn);
    if (!sim->stale && ((isinf(t_bound) && isfinite(sim->bound)) || t_bound < tn))
        sim->stale = 1;
    int rc = integrator_ready(sim, 0, err);
    long ncalls = 0;
    if (!rc)
        rc = sample_calls(sim, t, t_bound, &ncalls, err);
    if (rc) {
        sim->failed = 1;
        return rc;
    }
    return log_op(sim, OP_SAMPLE, t_bound, t, ncalls, err);
}

double shimmy_sim_time(const shimmy_sim *sim)
{
    return sim->now.t;
}

void shimmy_sim_state(const shimmy_sim *sim, double *state)
{
    memcpy(state, sim->now.s, SHIMMY_NSTATE * sizeof *state);
    if (sim->sd.landing)
        memcpy(state + SHIMMY_NSTATE, sim->now.s + SIM_DELTA,
               (SHIMMY_NSTATE_LANDING - SHIMMY_NSTATE) * sizeof *state);
}

int shimmy_sim_state_count(const shimmy_sim *sim)
{
    return sim->sd.landing ? SHIMMY_NSTATE_LANDING : SHIMMY_NSTATE;
}

int shimmy_sim_column_count(const shimmy_sim *sim)
{
    return sim->sd.landing ? SHIMMY_NCOL : SHIMMY_NCOL_GEAR;
}

double shimmy_sim_spinup_time(const shimmy_sim *sim)
{
    return sim->now.spun_up ? sim->now.t_spinup : NAN;
}

double sim_initial_energy(const shimmy_sim *sim)
{
    return sim->now.e0;
}

void shimmy_sim_get_counters(const shimmy_sim *sim, shimmy_sim_counters *out)
{
    long c[3];
    integrator_counters(sim, c);
    out->steps = (long)sim->now.done[0] + c[0];
    out->rhs_evaluations = (long)sim->now.done[1] + c[1];
    out->jacobian_evaluations = (long)sim->now.done[2] + c[2];
    out->friction_evaluations = sim->sd.n_friction + (long)sim->now.n_out;
}
