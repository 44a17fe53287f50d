/* The switches of a simulation at its roots (simulation.c's integrator): the spin-up, the
 * tyre leaving or touching the runway, the strut bottoming, and with stick = setvalued the
 * switches between stick and slip (docs/model.md §2.9): a slip that has fallen to
 * eps sticks if the wrench that holds the spot lies inside the limit surface W, else it
 * reverses along the wrench's ray; a stick whose wrench reaches the boundary of W slips along
 * its ray. Each switch restarts the integrator where it stands (CVodeReInit). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>

#include "sim_internal.h"
#include "sundials_check.h"

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

int sim_solver_failure(const shimmy_sim *sim, int flag, shimmy_error *err)
{
    const double *s = sim->now.s;
    if (flag == CV_RTFUNC_FAIL && sim->sd.limit_failed)
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "at t = %.9g s the spot sticks but the wrench that holds it has "
                                "no ray through the limit surface (the inverse map did not "
                                "converge): expected a spot whose law maps the sphere of slip "
                                "directions one to one (docs/contact.md §8)",
                                sim->now.t);
    char *name = CVodeGetReturnFlagName(flag), vertical[200] = "";
    if (sim->sd.landing)
        snprintf(vertical, sizeof vertical,
                 ", tyre deflection %.6g m, stroke %.6g m, their rates %.6g, %.6g m/s",
                 s[SIM_DELTA], s[SIM_STROKE], s[SIM_DELTA_DOT], s[SIM_STROKE_DOT]);
    int st = shimmy_error_set(
        err, SHIMMY_ESOLVER,
        "CVODE failed at t = %.9g s: %s (%d); state x = %.6g m, y = %.6g m, gamma = %.6g rad, "
        "xdot = %.6g m/s, ydot = %.6g m/s, gammadot = %.6g rad/s, betadot = %.6g rad/s, "
        "slip w = %.6g m/s%s",
        sim->now.t, name ? name : "?", flag, s[X], s[Y], s[G], s[NQ + X], s[NQ + Y], s[NQ + G],
        s[NQ + B], sim_slip(&sim->sd, s), vertical);
    free(name);
    return st;
}

/* Steps, rhs evaluations (the linear solver's included) and Jacobians of the integrator
 * running now (zeros with none). */
void integrator_counters(const shimmy_sim *sim, long c[3])
{
    long nfels = 0;
    c[0] = c[1] = c[2] = 0;
    if (!sim->mem)
        return;
    CVodeGetNumSteps(sim->mem, &c[0]);
    CVodeGetNumRhsEvals(sim->mem, &c[1]);
    CVodeGetNumLinRhsEvals(sim->mem, &nfels);
    CVodeGetNumJacEvals(sim->mem, &c[2]);
    c[1] += nfels;
}

/* The roots of the simulation as it is now (sim_root_count). */
int roots_init(shimmy_sim *sim)
{
    int n = sim_root_count(&sim->sd), dir[4];
    int flag = CVodeRootInit(sim->mem, n, n ? sim_cvode_root : NULL);
    if (!flag && n) {
        sim_root_directions(&sim->sd, dir);
        flag = CVodeSetRootDirection(sim->mem, dir);
    }
    if (!flag && n)
        flag = CVodeSetNoInactiveRootWarn(sim->mem);
    return flag;
}

/* Set the slip now to target (v1, v2, omega); the kinetic energy the impulse adds (at most
 * that of a slip of 2 eps) goes into e0, so friction's account keeps only its work. */
static int move_slip(shimmy_sim *sim, const double target[3], shimmy_error *err)
{
    double *s = sim->now.s, e = sim_energy(&sim->sd, s);
    if (sim_set_slip(&sim->sd, s, target) != 0)
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "at t = %.9g s the contact's constraint is singular: expected a "
                                "positive definite mass matrix",
                                sim->now.t);
    sim->now.e0 += sim_energy(&sim->sd, s) - e;
    return SHIMMY_OK;
}

static int count_switch(shimmy_sim *sim, shimmy_error *err)
{
    sim_point *p = &sim->now;
    p->rapid = p->t - p->t_switch < SIM_CHATTER_GAP ? p->rapid + 1 : 0;
    p->t_switch = p->t;
    if (p->rapid >= SIM_CHATTER_MAX)
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "stick-slip chattering at t = %.9g s: %d switches between "
                                "sticking and slipping, each within %g s of the one before: "
                                "expected a run whose stick phases last (try stick = "
                                "regularised)",
                                p->t, SIM_CHATTER_MAX, SIM_CHATTER_GAP);
    return SHIMMY_OK;
}

/* Leave the stick phase (or turn the slip) along the ray of the wrench: a slip of 2 eps in
 * direction u, from which the law takes over. */
static int start_slip(shimmy_sim *sim, const double u[3], shimmy_error *err)
{
    sim_point *p = &sim->now;
    const double e2 = 2.0 * sim->sd.slip_eps;
    const double target[3] = {e2 * u[0], e2 * u[1], e2 * u[2]};
    if (p->stick) {
        p->stick = 0;
        p->stick_time += p->t - p->t_stuck;
    }
    int rc = move_slip(sim, target, err);
    return rc ? rc : count_switch(sim, err);
}

/* The ray through W of the wrench that would hold the state now stuck: *inside is 1 if the
 * wrench lies inside W, u the slip direction on its ray. */
static int stuck_ray(shimmy_sim *sim, int *inside, double u[3], shimmy_error *err)
{
    double w[3], rho;
    int rc = sim_stick_limit(&sim->sd, sim->now.t, sim->now.s, w, &rho, u);
    if (rc < 0) {
        sim->sd.limit_failed = 1;
        return sim_solver_failure(sim, CV_RTFUNC_FAIL, err);
    }
    *inside = rc == 0 && rho < 1.0; /* a spot without load (rc 1) carries nothing */
    return SHIMMY_OK;
}

/* The slip has fallen to eps: the spot sticks if the wrench that holds it lies inside W,
 * else the slip goes on along the wrench's ray (it reverses through zero). */
static int slip_ends(shimmy_sim *sim, shimmy_error *err)
{
    sim_point *p = &sim->now;
    double u[3];
    int inside, rc = stuck_ray(sim, &inside, u, err);
    if (rc)
        return rc;
    if (!inside)
        return start_slip(sim, u, err);
    const double zero[3] = {0.0, 0.0, 0.0};
    if ((rc = move_slip(sim, zero, err)) != 0)
        return rc;
    p->stick = 1;
    p->stick_phases++;
    p->t_stuck = p->t;
    if (!p->spun_up) { /* the slip w is 0 with the rest of it */
        p->spun_up = 1;
        p->t_spinup = p->t;
    }
    return count_switch(sim, err);
}

/* The wrench of the stuck spot has reached the boundary of W: slip starts on its ray. */
static int stick_ends(shimmy_sim *sim, shimmy_error *err)
{
    double u[3];
    int inside, rc = stuck_ray(sim, &inside, u, err);
    return rc ? rc : start_slip(sim, u, err);
}

/* Before an integrator starts: a stick that inputs have broken (the speed moved the slip, the
 * load shrank W) ends; a slip at eps or below ends as at its root. */
int sim_settle_mode(shimmy_sim *sim, shimmy_error *err)
{
    sim_point *p = &sim->now;
    sim->sd.stick = 0;
    double speed = sim_slip_speed(&sim->sd, p->t, p->s);
    if (p->stick) {
        if (speed > sim->sd.slip_eps) {
            p->stick = 0;
            p->stick_time += p->t - p->t_stuck;
            return SHIMMY_OK;
        }
        double u[3];
        int inside, rc = stuck_ray(sim, &inside, u, err);
        return rc || inside ? rc : start_slip(sim, u, err);
    }
    return speed <= sim->sd.slip_eps ? slip_ends(sim, err) : SHIMMY_OK;
}

int sim_jacobian_frequency(shimmy_sim *sim)
{
    /* the unregularised law's stiffness moves with the spin (~ f N / (a |omega|)): a Jacobian
     * older than two steps costs Newton failures and glitches (docs/model.md §7.2, measured);
     * the stuck gear's stays put, and CVODE's default serves */
    if (!sim->sd.setvalued)
        return 0;
    const int slip = !sim->sd.stick;
    int flag = CVodeSetJacEvalFrequency(sim->mem, slip ? SIM_SLIP_JAC_STEPS : SIM_CVODE_MSBJ);
    return flag ? flag : CVodeSetLSetupFrequency(sim->mem, slip ? SIM_SLIP_JAC_STEPS : SIM_CVODE_MSBP);
}

/* Go on from the state now with the same integrator, afresh (CVodeReInit: order 1, a new
 * first step), its counters carried over first. */
static int integrator_reinit(shimmy_sim *sim, shimmy_error *err)
{
    long c[3];
    integrator_counters(sim, c);
    for (int i = 0; i < 3; i++)
        sim->now.done[i] += c[i];
    sim->sd.stick = sim->now.stick;
    sim->sd.root_spinup = !sim->now.spun_up;
    sim->sd.limit_warm = 0;
    double *cv = N_VGetArrayPointer(sim->y);
    memcpy(cv, sim->now.s, (size_t)sim->sd.n * sizeof *cv);
    cv[NQ + B] -= sim->sd.spin_shift;
    int flag = CVodeReInit(sim->mem, sim->now.t, sim->y);
    if (!flag && isfinite(sim->bound))
        flag = CVodeSetStopTime(sim->mem, sim->bound);
    if (!flag)
        flag = roots_init(sim);
    if (!flag)
        flag = sim_jacobian_frequency(sim);
    return flag ? sim_solver_failure(sim, flag, err) : SHIMMY_OK;
}

/* A root was found at t: which (CVODE's root info, in the order of sim_cvode_root). */
int sim_on_roots(shimmy_sim *sim, double t, shimmy_error *err)
{
    int info[4] = {0, 0, 0, 0}, n = 0, flag = CVodeGetRootInfo(sim->mem, info);
    if (flag)
        return sim_solver_failure(sim, flag, err);
    int spun = 0, mode = 0, rc = SHIMMY_OK;
    if (sim->sd.root_spinup && !sim->sd.stick)
        spun = info[n++] != 0;
    if (sim->sd.setvalued)
        mode = info[n++] != 0;
    if (sim->sd.landing) {
        if (info[n] < 0) { /* delta falls through 0: the tyre leaves the runway */
            if (sim->now.liftoffs++ == 0)
                sim->now.t_liftoff = t;
        }
        if (info[n] != 0)
            sim->now.in_contact = info[n] > 0;
        if (info[n + 1] > 0) {
            sim->now.bottomings++;
            sim->now.past_stop = 1;
        }
    }
    if (spun) {
        sim->now.spun_up = 1;
        sim->now.t_spinup = t;
    }
    if (mode)
        rc = sim->now.stick ? stick_ends(sim, err) : slip_ends(sim, err);
    if (!rc && mode)
        rc = integrator_reinit(sim, err);
    else if (!rc && spun) { /* the trajectory goes on: only the roots change */
        sim->sd.root_spinup = 0;
        if ((flag = roots_init(sim)) != 0)
            rc = sim_solver_failure(sim, flag, err);
    }
    return rc;
}
