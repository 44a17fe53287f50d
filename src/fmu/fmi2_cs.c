/* Co-Simulation (FMI 2.0 chapter 4): CVODE inside. A step samples the simulation at its end
 * (shimmy_sim_sample_at) towards the experiment's stop time: communication points leave the
 * trajectory alone, so that steps of run.output_step give shimmy simulate's samples; an input
 * that changes starts the integrator afresh there. Any step size, synchronous only. */
#include <float.h>
#include <math.h>

#include "fmu/fmu_runtime.h"

static fmu_instance *enter_cs(fmi2Component comp, const char *fn, int allowed)
{
    fmu_instance *c = fmu_enter(comp, fn, allowed);
    if (c && c->type != fmi2CoSimulation) {
        fmu_error(c, "%s: a Co-Simulation function on a Model Exchange instance", fn);
        return NULL;
    }
    return c;
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h,
                                  fmi2Boolean no_set_prior)
{
    (void)no_set_prior;
    fmu_instance *c = enter_cs(comp, "fmi2DoStep", ST_STEP);
    if (!c)
        return fmi2Error;
    double now = shimmy_sim_time(c->sim);
    if (!(h > 0) || !isfinite(h) || !isfinite(t))
        return fmu_error(c, "fmi2DoStep: communication step %g at %g: expected a finite step "
                            "> 0",
                         h, t);
    if (fabs(t - now) > 1e-9 * fmax(1.0, fabs(now)))
        return fmu_error(c, "fmi2DoStep: communication point %.17g: expected the FMU's time "
                            "%.17g",
                         t, now);
    double end = t + h;
    /* a step that ends a few ulps from a multiple of run.output_step (the default
     * experiment's step) ends on it: an importer's (k - 1) h + h then meets shimmy simulate's
     * samples, k output_step (a time summed over many steps drifts further, docs/fmu.md) */
    double grid = c->cfg.run.output_step, k = nearbyint(end / grid);
    if (k > 0 && fabs(end - k * grid) <= 4.0 * DBL_EPSILON * fabs(end))
        end = k * grid;
    if (end > c->t_stop && end - c->t_stop <= 1e-9 * fmax(1.0, fabs(c->t_stop)))
        end = c->t_stop; /* the last step, rounded */
    if (end > c->t_stop)
        return fmu_error(c, "fmi2DoStep: to %.17g s: past the experiment's stop time %.17g s",
                         end, c->t_stop);
    shimmy_error err = {0};
    if (end > now && shimmy_sim_sample_at(c->sim, end, c->t_stop, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2DoStep", &err, 1);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component comp)
{
    fmu_instance *c = enter_cs(comp, "fmi2CancelStep", ST_ANY);
    return c ? fmu_error(c, "fmi2CancelStep: steps are synchronous: nothing to cancel")
             : fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp,
                                                   const fmi2ValueReference vr[], size_t n,
                                                   const fmi2Integer order[],
                                                   const fmi2Real value[])
{
    (void)vr;
    (void)n;
    (void)order;
    (void)value;
    fmu_instance *c = enter_cs(comp, "fmi2SetRealInputDerivatives", ST_ANY);
    return c ? fmu_error(c, "fmi2SetRealInputDerivatives: inputs are held over a step "
                            "(canInterpolateInputs = false; the attachment's height follows "
                            "its velocity input)")
             : fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp,
                                                    const fmi2ValueReference vr[], size_t n,
                                                    const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)n;
    (void)order;
    (void)value;
    fmu_instance *c = enter_cs(comp, "fmi2GetRealOutputDerivatives", ST_ANY);
    return c ? fmu_error(c, "fmi2GetRealOutputDerivatives: maxOutputDerivativeOrder = 0")
             : fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind kind,
                                     fmi2Status *value)
{
    fmu_instance *c = enter_cs(comp, "fmi2GetStatus", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!value || kind != fmi2DoStepStatus)
        return fmu_error(c, "fmi2GetStatus: expected fmi2DoStepStatus and a result pointer");
    *value = c->state == ST_ERROR ? fmi2Error : fmi2OK;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind kind,
                                         fmi2Real *value)
{
    fmu_instance *c = enter_cs(comp, "fmi2GetRealStatus", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!value || kind != fmi2LastSuccessfulTime)
        return fmu_error(c, "fmi2GetRealStatus: expected fmi2LastSuccessfulTime and a "
                            "result pointer");
    *value = c->sim ? shimmy_sim_time(c->sim) : c->t_start;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind kind,
                                            fmi2Integer *value)
{
    (void)kind;
    (void)value;
    fmu_instance *c = enter_cs(comp, "fmi2GetIntegerStatus", ST_ANY);
    return c ? fmu_error(c, "fmi2GetIntegerStatus: no integer status") : fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind kind,
                                            fmi2Boolean *value)
{
    fmu_instance *c = enter_cs(comp, "fmi2GetBooleanStatus", ST_ANY);
    if (!c)
        return fmi2Error;
    if (!value || kind != fmi2Terminated)
        return fmu_error(c, "fmi2GetBooleanStatus: expected fmi2Terminated and a result "
                            "pointer");
    *value = fmi2False; /* the FMU never asks to end the simulation */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind kind,
                                           fmi2String *value)
{
    (void)kind;
    (void)value;
    fmu_instance *c = enter_cs(comp, "fmi2GetStringStatus", ST_ANY);
    return c ? fmu_error(c, "fmi2GetStringStatus: no string status (steps are synchronous)")
             : fmi2Error;
}
