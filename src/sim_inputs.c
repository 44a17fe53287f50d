/* Inputs of a simulation between steps: the aircraft's speed, the normal load of a given-load
 * model, the attachment's vertical motion of a landing model (the airframe closing the loop
 * through the strut force). A change takes effect at once for outputs and rates; the
 * integrator starts afresh at the next advance, step or sample. */
#include <math.h>

#include "sim_internal.h"
#include "spot_laws.h"

enum { NQ = SHIMMY_NQ };

/* The attachment's height and velocity now: -(delta + s - s_0), -(delta' + s'), for the
 * model's own sprung mass as for a driven one (0 at touchdown, the strut on its top stop). */
static void attachment_now(const shimmy_sim *sim, double *z, double *vz)
{
    const double *s = sim->now.s;
    *z = -(s[SIM_DELTA] + s[SIM_STROKE] - sim->sd.lm.s0);
    *vz = -(s[SIM_DELTA_DOT] + s[SIM_STROKE_DOT]);
}

void sim_attach_stroke(const shimmy_sim *sim, double t, double *s)
{
    const sim_point *p = &sim->now;
    double z = p->attach_z + p->attach_vz * (t - p->t_attach), s0 = sim->sd.lm.s0;
    if (sim->sd.lm.locked) { /* one body: the tyre follows the airframe */
        s[SIM_DELTA] = s0 - z - s[SIM_STROKE];
        s[SIM_DELTA_DOT] = -p->attach_vz;
        s[SIM_STROKE_DOT] = 0.0;
        return;
    }
    s[SIM_STROKE] = s0 - z - s[SIM_DELTA];
    s[SIM_STROKE_DOT] = -p->attach_vz - s[SIM_DELTA_DOT];
}

/* Drive the attachment at (z, vz) from now on, or (NaN, NaN) hand it back to the sprung mass.
 * The stroke follows the height at once. When the sprung mass changes hands, the energy's zero
 * moves by the sprung mass's energy, which then counts (or no longer does); a jump of the
 * height itself shows in the residual (a co-simulation's coupling error). */
static int set_attachment(shimmy_sim *sim, double z, double vz, shimmy_error *err)
{
    sim_point *p = &sim->now;
    int driven = !isnan(z);
    if (driven == p->driven && (!driven || (z == p->attach_z + p->attach_vz * (p->t - p->t_attach) &&
                                            vz == p->attach_vz)))
        return SHIMMY_OK; /* unchanged: no restart */
    const sim_point saved = *p;
    p->driven = driven;
    p->attach_z = z;
    p->attach_vz = vz;
    p->t_attach = p->t;
    if (driven)
        sim_attach_stroke(sim, p->t, p->s);
    if (!landing_state_valid(&sim->sd.lm, p->s[SIM_DELTA], p->s[SIM_STROKE])) {
        double s = p->s[SIM_STROKE], d = p->s[SIM_DELTA];
        *p = saved;
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "input attachment z = %g m: the stroke would be %g m with the "
                                "tyre at %g m: expected air left in the strut and a positive "
                                "rolling radius",
                                z, s, d);
    }
    if (driven != saved.driven) { /* the energy that counts changes, not the state's */
        double e_old = sim_energy(&sim->sd, p->s);
        sim->sd.lm.driven = driven;
        p->e0 += sim_energy(&sim->sd, p->s) - e_old;
    }
    sim->stale = 1;
    return SHIMMY_OK;
}

int shimmy_sim_set_attachment(shimmy_sim *sim, double z, double vz, shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    if (!sim->sd.landing)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "input attachment: a given-load model has no strut: expected a "
                                "model with [contact] load = landing");
    if (isnan(z) != isnan(vz) || (!isnan(z) && (!isfinite(z) || !isfinite(vz))))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "input attachment z = %g m, vz = %g m/s: expected two finite "
                                "numbers, or NaN for both (the model's own sprung mass)",
                                z, vz);
    return set_attachment(sim, z, vz, err);
}

static int set_speed_load(shimmy_sim *sim, double V, double N)
{
    if (V == sim->now.V && (N == sim->now.N_input || (isnan(N) && isnan(sim->now.N_input))))
        return SHIMMY_OK; /* unchanged: no restart */
    sim->now.V = V;
    sim->now.N_input = N;
    sim_set_inputs(&sim->sd, V, N);
    sim->stale = 1;
    return SHIMMY_OK;
}

int shimmy_sim_set_input(shimmy_sim *sim, shimmy_input input, double value, shimmy_error *err)
{
    if (sim->failed)
        return refuse_failed(sim, err);
    double V = sim->now.V, N = sim->now.N_input, z, vz;
    switch (input) {
    case SHIMMY_INPUT_SPEED:
        if (!(value > 0) || !isfinite(value))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "input speed = %g: expected a finite speed > 0 m/s", value);
        return set_speed_load(sim, value, N);
    case SHIMMY_INPUT_NORMAL_LOAD:
        if (sim->sd.landing)
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "input normal_load: the landing model's tyre makes N: "
                                    "expected a model with a given load");
        if (!isnan(value) && (!(value >= 0) || !isfinite(value)))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "input normal_load = %g: expected a finite load >= 0 N, or "
                                    "NaN for the configured load law",
                                    value);
        return set_speed_load(sim, V, value);
    case SHIMMY_INPUT_ATTACHMENT_Z:
    case SHIMMY_INPUT_ATTACHMENT_VZ:
        if (!sim->sd.landing)
            return shimmy_sim_set_attachment(sim, value, value, err);
        if (!isfinite(value))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "input attachment_%s = %g: expected a finite number "
                                    "(shimmy_sim_set_attachment hands it back with NaN)",
                                    input == SHIMMY_INPUT_ATTACHMENT_Z ? "z" : "vz", value);
        attachment_now(sim, &z, &vz);
        if (input == SHIMMY_INPUT_ATTACHMENT_Z)
            z = value;
        else
            vz = value;
        return shimmy_sim_set_attachment(sim, z, vz, err);
    default:
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "input %d: expected one of shimmy_input's values", (int)input);
    }
}

double shimmy_sim_input(const shimmy_sim *sim, shimmy_input input)
{
    double z = NAN, vz = NAN;
    if (sim->sd.landing)
        attachment_now(sim, &z, &vz);
    switch (input) {
    case SHIMMY_INPUT_SPEED:
        return sim->now.V;
    case SHIMMY_INPUT_ATTACHMENT_Z:
        return z;
    case SHIMMY_INPUT_ATTACHMENT_VZ:
        return vz;
    case SHIMMY_INPUT_NORMAL_LOAD:
        break;
    default:
        return NAN;
    }
    if (!isnan(sim->now.N_input))
        return sim->now.N_input;
    if (sim->sd.landing) {
        sim_loads l;
        double qdd[NQ];
        sim_eval_at(&sim->sd, sim->now.t, sim->now.s, &l, qdd);
        return l.load.N;
    }
    return spot_load_at(&sim->model->cfg.contact, sim->now.t);
}

int shimmy_sim_driven(const shimmy_sim *sim)
{
    return sim->now.driven;
}
