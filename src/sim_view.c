/* What a simulation shows at its time now: the outputs of every time-series column, and the
 * equations for an outside integrator (Model Exchange): the state vector it integrates, the
 * rates, the event indicators and the update at an event. */
#include <math.h>
#include <string.h>

#include "sim_internal.h"

#define G_STD 9.80665

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };


int shimmy_sim_outputs(shimmy_sim *sim, double *row, shimmy_error *err)
{
    const double *s = sim->now.s;
    const sim_data *sd = &sim->sd;
    const gear_model *g = &sd->gear;
    sim_loads l;
    double qdd[NQ];
    sim->now.n_out++;
    if (sim_eval_at(sd, sim->now.t, s, &l, qdd) != 0)
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "the mass matrix lost positive definiteness at t = %.9g s "
                                "(gamma = %.6g rad): the motion left the linear model",
                                sim->now.t, s[G]);
    row[SHIMMY_COL_T] = sim->now.t;
    row[SHIMMY_COL_X] = s[X];
    row[SHIMMY_COL_Y] = s[Y];
    row[SHIMMY_COL_GAMMA] = s[G];
    row[SHIMMY_COL_BETA_DOT] = s[NQ + B];
    row[SHIMMY_COL_W] = l.k.vcx;
    row[SHIMMY_COL_NX] = (qdd[X] - g->tc * qdd[G]) / G_STD;
    row[SHIMMY_COL_NY] = qdd[Y] / G_STD;
    row[SHIMMY_COL_FX] = l.load.Fx;
    row[SHIMMY_COL_FY] = l.load.Fy;
    row[SHIMMY_COL_MZ] = l.load.Mz;
    row[SHIMMY_COL_N] = l.load.N;
    row[SHIMMY_COL_MY] = l.load.My;
    row[SHIMMY_COL_XDOT] = s[NQ + X];
    row[SHIMMY_COL_YDOT] = s[NQ + Y];
    row[SHIMMY_COL_GAMMA_DOT] = s[NQ + G];
    row[SHIMMY_COL_KINETIC] = gear_kinetic(g, s, s + NQ);
    row[SHIMMY_COL_POTENTIAL] = gear_potential(g, s);
    row[SHIMMY_COL_WORK_AIRCRAFT] = s[SIM_E_AIRCRAFT];
    row[SHIMMY_COL_FRICTION_DISSIPATION] = s[SIM_E_FRICTION];
    row[SHIMMY_COL_DAMPING_DISSIPATION] = s[SIM_E_DAMPING];
    row[SHIMMY_COL_ENERGY_RESIDUAL] = sim_energy_residual(sd, s, sim->now.e0);
    /* what the gear's springs and dampers carry: positive forward, left, and as gamma */
    row[SHIMMY_COL_AXLE_DRAG] = g->cx * s[X] + g->kdx * s[NQ + X];
    row[SHIMMY_COL_AXLE_SIDE] = g->cy * s[Y] + g->kdy * s[NQ + Y];
    row[SHIMMY_COL_AXLE_TORQUE] = g->cg * s[G] + g->kdg * s[NQ + G];
    if (!sd->landing)
        return SHIMMY_OK;
    const landing_model *m = &sd->lm;
    row[SHIMMY_COL_DELTA] = s[SIM_DELTA];
    row[SHIMMY_COL_DELTA_DOT] = s[SIM_DELTA_DOT];
    row[SHIMMY_COL_STROKE] = s[SIM_STROKE];
    row[SHIMMY_COL_STROKE_DOT] = s[SIM_STROKE_DOT];
    row[SHIMMY_COL_STRUT_FORCE] = l.v.Fs;
    row[SHIMMY_COL_AIR_FORCE] = l.v.Fair;
    row[SHIMMY_COL_OIL_FORCE] = l.v.Foil;
    row[SHIMMY_COL_STOP_FORCE] = l.v.Fstop;
    row[SHIMMY_COL_BEARING_FORCE] = l.v.Fbear;
    row[SHIMMY_COL_NZ] = (l.v.Fs + m->lift) / (m->ms * G_STD);
    row[SHIMMY_COL_ROLLING_RADIUS] = l.R;
    row[SHIMMY_COL_STRUT_DISSIPATION] = s[SIM_E_STRUT];
    row[SHIMMY_COL_TYRE_DISSIPATION] = s[SIM_E_TYRE];
    return SHIMMY_OK;
}

int shimmy_column_index(const char *name)
{
    for (int c = 0; c < SHIMMY_NCOL; c++)
        if (strcmp(shimmy_column_name(c), name) == 0)
            return c;
    return -1;
}

int shimmy_sim_output(shimmy_sim *sim, const char *name, double *value, shimmy_error *err)
{
    int c = shimmy_column_index(name);
    if (c < 0)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "output '%s': no such column: expected a name of "
                                "timeseries.csv's header (docs/outputs.md)",
                                name);
    if (c >= shimmy_sim_column_count(sim))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "output '%s': a column of the landing model: expected a model "
                                "with [contact] load = landing",
                                name);
    double row[SHIMMY_NCOL];
    int rc = shimmy_sim_outputs(sim, row, err);
    if (!rc)
        *value = row[c];
    return rc;
}

/* ============================================================================ outside integrator */

static const char *const ode_names[NSIM_MAX] = {
    "x", "y", "gamma", "beta", "x_dot", "y_dot", "gamma_dot", "beta_dot", "work_aircraft",
    "friction_dissipation", "damping_dissipation", "delta", "stroke", "delta_dot", "stroke_dot",
    "strut_dissipation", "tyre_dissipation"};

/* The state entries an outside integrator holds: all but the stroke and its rate while the
 * attachment is driven (they follow from its height). */
static int ode_entries(int landing, int driven, int idx[NSIM_MAX])
{
    int n = 0;
    for (int i = 0; i < (landing ? NSIM_MAX : NSIM_STATE); i++)
        if (!(driven && (i == SIM_STROKE || i == SIM_STROKE_DOT)))
            idx[n++] = i;
    return n;
}

static int ode_map(const shimmy_sim *sim, int idx[NSIM_MAX])
{
    return ode_entries(sim->sd.landing, sim->now.driven, idx);
}

const char *sim_ode_name(int landing, int driven, int i)
{
    int idx[NSIM_MAX], n = ode_entries(landing, driven, idx);
    return i >= 0 && i < n ? ode_names[idx[i]] : NULL;
}

int shimmy_sim_ode_count(const shimmy_sim *sim)
{
    int idx[NSIM_MAX];
    return ode_map(sim, idx);
}

const char *shimmy_sim_ode_name(const shimmy_sim *sim, int i)
{
    return sim_ode_name(sim->sd.landing, sim->now.driven, i);
}

void shimmy_sim_ode_state(const shimmy_sim *sim, double *x)
{
    int idx[NSIM_MAX], n = ode_map(sim, idx);
    for (int i = 0; i < n; i++)
        x[i] = sim->now.s[idx[i]];
}

/* The set-valued law has no smooth right-hand side for an outside integrator. */
static int refuse_setvalued(const shimmy_sim *sim, const char *call, shimmy_error *err)
{
    if (!sim->sd.setvalued)
        return SHIMMY_OK;
    return shimmy_error_set(err, SHIMMY_EINVAL,
                            "%s: stick = setvalued switches between stick and slip at roots of "
                            "its own and has no smooth right-hand side for an outside "
                            "integrator: expected stick = regularised",
                            call);
}

int shimmy_sim_set_view(shimmy_sim *sim, double t, const double *x, shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    int rc = refuse_setvalued(sim, "set_view", err);
    if (rc)
        return rc;
    int idx[NSIM_MAX], n = ode_map(sim, idx);
    if (!isfinite(t))
        return shimmy_error_set(err, SHIMMY_EINVAL, "time %g: expected a finite time", t);
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "state %s = %g: expected a finite value", ode_names[idx[i]],
                                    x[i]);
    sim->now.t = t;
    for (int i = 0; i < n; i++)
        sim->now.s[idx[i]] = x[i];
    if (sim->now.driven)
        sim_attach_stroke(sim, t, sim->now.s);
    sim->stale = 1;
    return SHIMMY_OK;
}

int shimmy_sim_rates(shimmy_sim *sim, double *xdot, shimmy_error *err)
{
    int rc = refuse_setvalued(sim, "rates", err);
    if (rc)
        return rc;
    double f[NSIM_MAX];
    const double *s = sim->now.s;
    if (sim_rates(&sim->sd, sim->now.t, s, f) != 0) {
        if (sim->sd.landing && !landing_state_valid(&sim->sd.lm, s[SIM_DELTA], s[SIM_STROKE]))
            return shimmy_error_set(err, SHIMMY_ESOLVER,
                                    "rates at t = %.9g s: stroke %.6g m, tyre deflection "
                                    "%.6g m leave no air in the strut or no rolling radius",
                                    sim->now.t, s[SIM_STROKE], s[SIM_DELTA]);
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "rates at t = %.9g s: the mass matrix lost positive "
                                "definiteness (gamma = %.6g rad)",
                                sim->now.t, s[G]);
    }
    int idx[NSIM_MAX], n = ode_map(sim, idx);
    for (int i = 0; i < n; i++)
        xdot[i] = f[idx[i]];
    return SHIMMY_OK;
}

int shimmy_sim_event_count(const shimmy_sim *sim)
{
    return sim->sd.landing ? 3 : 1;
}

int shimmy_sim_event_indicators(shimmy_sim *sim, double *g, shimmy_error *err)
{
    int rc = refuse_setvalued(sim, "event_indicators", err);
    if (rc)
        return rc;
    const double *s = sim->now.s;
    g[0] = sim_slip(&sim->sd, s) - sim->sd.delta_root;
    if (sim->sd.landing) {
        g[1] = s[SIM_DELTA];
        g[2] = s[SIM_STROKE] - sim->sd.lm.smax;
    }
    return SHIMMY_OK;
}

int shimmy_sim_event_update(shimmy_sim *sim, int *changed, shimmy_error *err)
{
    int rc = refuse_setvalued(sim, "event_update", err);
    if (rc)
        return rc;
    sim_point *p = &sim->now;
    const double *s = p->s;
    int c = 0;
    if (!p->spun_up && sim_slip(&sim->sd, s) <= sim->sd.delta_root) {
        p->spun_up = 1;
        p->t_spinup = p->t;
        c = 1;
    }
    if (sim->sd.landing) {
        int contact = sim_on_runway(s), past = s[SIM_STROKE] > sim->sd.lm.smax;
        if (p->in_contact && !contact && p->liftoffs++ == 0)
            p->t_liftoff = p->t;
        if (!p->past_stop && past)
            p->bottomings++;
        c = c || contact != p->in_contact || past != p->past_stop;
        p->in_contact = contact;
        p->past_stop = past;
    }
    if (changed)
        *changed = c;
    sim->stale = sim->stale || c;
    return SHIMMY_OK;
}

long shimmy_sim_liftoffs(const shimmy_sim *sim)
{
    return (long)sim->now.liftoffs;
}

long shimmy_sim_bottomings(const shimmy_sim *sim)
{
    return (long)sim->now.bottomings;
}

int shimmy_sim_sticks(const shimmy_sim *sim)
{
    return sim->now.stick ? 1 : 0;
}

long shimmy_sim_stick_phases(const shimmy_sim *sim)
{
    return (long)sim->now.stick_phases;
}

double shimmy_sim_stick_time(const shimmy_sim *sim)
{
    const sim_point *p = &sim->now;
    return p->stick_time + (p->stick ? p->t - p->t_stuck : 0.0);
}
