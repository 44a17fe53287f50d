/* Model Exchange (FMI 2.0 chapter 3): the importer integrates the simulation's outside-
 * integrator view (shimmy_sim_set_view, _rates, _event_indicators, _event_update). The
 * equations are smooth between the events of the indicators: the end of spin-up, and for a
 * landing the tyre touching or leaving the runway and the strut bottoming. */
#include <math.h>
#include <string.h>

#include "fmu/fmu_runtime.h"

static fmu_instance *enter_me(fmi2Component comp, const char *fn, int allowed)
{
    fmu_instance *c = fmu_enter(comp, fn, allowed);
    if (c && c->type != fmi2ModelExchange) {
        fmu_error(c, "%s: a Model Exchange function on a Co-Simulation instance", fn);
        return NULL;
    }
    return c;
}

static fmi2Status check_n(fmu_instance *c, const char *fn, const void *array, size_t n,
                          size_t want)
{
    if (n != want)
        return fmu_error(c, "%s: %zu values: expected %zu", fn, n, want);
    if (n && !array)
        return fmu_error(c, "%s: a NULL array", fn);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component comp)
{
    fmu_instance *c = enter_me(comp, "fmi2EnterEventMode", ST_EVENT | ST_CONTINUOUS);
    if (!c)
        return fmi2Error;
    c->state = ST_EVENT;
    c->t_event = shimmy_sim_time(c->sim); /* the importer cannot go back before it */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info)
{
    fmu_instance *c = enter_me(comp, "fmi2NewDiscreteStates", ST_EVENT);
    if (!c)
        return fmi2Error;
    if (!info)
        return fmu_error(c, "fmi2NewDiscreteStates: a NULL fmi2EventInfo");
    int changed = 0;
    shimmy_error err = {0};
    if (shimmy_sim_event_update(c->sim, &changed, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2NewDiscreteStates", &err, 0);
    if (changed)
        fmu_log(c, fmi2OK, "logEvents", "event at t = %.9g s: spun up %d, lift-offs %ld, "
                "bottomings %ld", shimmy_sim_time(c->sim),
                !isnan(shimmy_sim_spinup_time(c->sim)), shimmy_sim_liftoffs(c->sim),
                shimmy_sim_bottomings(c->sim));
    memset(info, 0, sizeof *info); /* no iteration, no jump of the states, no time event */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp)
{
    fmu_instance *c = enter_me(comp, "fmi2EnterContinuousTimeMode", ST_EVENT);
    if (!c)
        return fmi2Error;
    c->state = ST_CONTINUOUS;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean no_set_prior,
                                                   fmi2Boolean *enter_event,
                                                   fmi2Boolean *terminate)
{
    (void)no_set_prior;
    fmu_instance *c = enter_me(comp, "fmi2CompletedIntegratorStep", ST_CONTINUOUS);
    if (!c)
        return fmi2Error;
    if (!enter_event || !terminate)
        return fmu_error(c, "fmi2CompletedIntegratorStep: a NULL result pointer");
    *enter_event = fmi2False;
    *terminate = fmi2False;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real t)
{
    fmu_instance *c = enter_me(comp, "fmi2SetTime", ST_EVENT | ST_CONTINUOUS);
    if (!c)
        return fmi2Error;
    if (!(t >= c->t_event))
        return fmu_error(c, "fmi2SetTime: t = %.17g s: expected a time not before the last "
                            "event's, %.17g s",
                         t, c->t_event);
    double x[32];
    shimmy_error err = {0};
    shimmy_sim_ode_state(c->sim, x);
    if (shimmy_sim_set_view(c->sim, t, x, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2SetTime", &err, 0);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t n)
{
    fmu_instance *c = enter_me(comp, "fmi2SetContinuousStates", ST_CONTINUOUS);
    if (!c || check_n(c, "fmi2SetContinuousStates", x, n, (size_t)c->layout.nstates))
        return fmi2Error;
    shimmy_error err = {0};
    if (shimmy_sim_set_view(c->sim, shimmy_sim_time(c->sim), x, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2SetContinuousStates", &err, 0);
    return fmi2OK;
}

enum { AFTER_INIT = ST_INIT | ST_EVENT | ST_CONTINUOUS | ST_TERMINATED };

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t n)
{
    fmu_instance *c = enter_me(comp, "fmi2GetDerivatives", AFTER_INIT);
    if (!c || check_n(c, "fmi2GetDerivatives", dx, n, (size_t)c->layout.nstates) ||
        fmu_ready(c) != fmi2OK)
        return fmi2Error;
    shimmy_error err = {0};
    if (shimmy_sim_rates(c->sim, dx, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2GetDerivatives", &err, 0);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real g[], size_t n)
{
    fmu_instance *c = enter_me(comp, "fmi2GetEventIndicators", AFTER_INIT);
    if (!c || check_n(c, "fmi2GetEventIndicators", g, n, (size_t)c->layout.nevents) ||
        fmu_ready(c) != fmi2OK)
        return fmi2Error;
    shimmy_error err = {0};
    if (shimmy_sim_event_indicators(c->sim, g, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2GetEventIndicators", &err, 0);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t n)
{
    fmu_instance *c = enter_me(comp, "fmi2GetContinuousStates", AFTER_INIT);
    if (!c || check_n(c, "fmi2GetContinuousStates", x, n, (size_t)c->layout.nstates) ||
        fmu_ready(c) != fmi2OK)
        return fmi2Error;
    shimmy_sim_ode_state(c->sim, x);
    return fmi2OK;
}

/* Scales of the states: mm and mrad of the gear's deflections, the wheel's rolling spin, the
 * energy of the spun-up wheel. */
FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x[],
                                                         size_t n)
{
    fmu_instance *c = enter_me(comp, "fmi2GetNominalsOfContinuousStates",
                               AFTER_INIT | ST_INSTANTIATED);
    if (!c || check_n(c, "fmi2GetNominalsOfContinuousStates", x, n, (size_t)c->layout.nstates))
        return fmi2Error;
    static const char *const names[] = {"x", "y", "gamma", "beta", "x_dot", "y_dot",
                                        "gamma_dot", "beta_dot", "delta", "stroke",
                                        "delta_dot", "stroke_dot"};
    const double V = c->input[SHIMMY_INPUT_SPEED], R = c->cfg.gear.R;
    const double scale[] = {1e-3, 1e-3, 1e-3, V / R, 0.1, 0.1, 0.1, V / R, 0.05, 0.1, 1.0, 1.0};
    for (size_t i = 0; i < n; i++) {
        const fmu_var *v = &c->layout.var[c->layout.first_state + (int)i];
        x[i] = 0.5 * c->cfg.gear.Jy0 * (V / R) * (V / R) + 1.0; /* energies */
        for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
            if (strcmp(v->name, names[k]) == 0)
                x[i] = scale[k];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp,
                                                    const fmi2ValueReference unknown[],
                                                    size_t n_unknown,
                                                    const fmi2ValueReference known[],
                                                    size_t n_known, const fmi2Real dv_known[],
                                                    fmi2Real dv_unknown[])
{
    (void)unknown;
    (void)n_unknown;
    (void)known;
    (void)n_known;
    (void)dv_known;
    (void)dv_unknown;
    fmu_instance *c = fmu_enter(comp, "fmi2GetDirectionalDerivative", ST_ANY);
    return c ? fmu_error(c, "fmi2GetDirectionalDerivative: not provided by this FMU "
                            "(providesDirectionalDerivative = false)")
             : fmi2Error;
}
