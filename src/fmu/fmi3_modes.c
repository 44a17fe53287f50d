/* FMI 3.0 Model Exchange and Co-Simulation (chapters 3 and 4) over the FMI 2.0 functions of
 * the same instance, and the functions of what this FMU does not offer (clocks, Scheduled
 * Execution, binaries, derivatives, configuration mode, the small integer types), which
 * answer fmi3Error with a message. */
#include <string.h>

#include "fmu/fmu_runtime.h"

FMI2_EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    return (fmi3Status)fmi2EnterEventMode(instance);
}

FMI2_EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean *again,
                                                fmi3Boolean *terminate,
                                                fmi3Boolean *nominals_changed,
                                                fmi3Boolean *values_changed,
                                                fmi3Boolean *next_defined, fmi3Float64 *next)
{
    fmi2EventInfo info;
    fmu_instance *c = instance;
    if (c && (!again || !terminate || !nominals_changed || !values_changed || !next_defined ||
              !next))
        return (fmi3Status)fmu_error(c, "fmi3UpdateDiscreteStates: a NULL result pointer");
    fmi2Status st = fmi2NewDiscreteStates(instance, &info);
    if (st != fmi2OK)
        return (fmi3Status)st;
    *again = info.newDiscreteStatesNeeded;
    *terminate = info.terminateSimulation;
    *nominals_changed = info.nominalsOfContinuousStatesChanged;
    *values_changed = info.valuesOfContinuousStatesChanged;
    *next_defined = info.nextEventTimeDefined;
    *next = info.nextEventTime;
    return fmi3OK;
}

FMI2_EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance)
{
    return (fmi3Status)fmi2EnterContinuousTimeMode(instance);
}

FMI2_EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean no_set,
                                                   fmi3Boolean *enter_event,
                                                   fmi3Boolean *terminate)
{
    fmi2Boolean e = fmi2False, t = fmi2False;
    fmi2Status st = fmi2CompletedIntegratorStep(instance, no_set, enter_event ? &e : NULL,
                                                terminate ? &t : NULL);
    if (st == fmi2OK) {
        *enter_event = e != fmi2False;
        *terminate = t != fmi2False;
    }
    return (fmi3Status)st;
}

FMI2_EXPORT fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 t)
{
    return (fmi3Status)fmi2SetTime(instance, t);
}

FMI2_EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 x[],
                                               size_t n)
{
    return (fmi3Status)fmi2SetContinuousStates(instance, x, n);
}

FMI2_EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 dx[],
                                                         size_t n)
{
    return (fmi3Status)fmi2GetDerivatives(instance, dx, n);
}

FMI2_EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 g[], size_t n)
{
    return (fmi3Status)fmi2GetEventIndicators(instance, g, n);
}

FMI2_EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 x[], size_t n)
{
    return (fmi3Status)fmi2GetContinuousStates(instance, x, n);
}

FMI2_EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance,
                                                         fmi3Float64 nominals[], size_t n)
{
    return (fmi3Status)fmi2GetNominalsOfContinuousStates(instance, nominals, n);
}

static fmi3Status count_of(fmi3Instance instance, const char *fn, size_t *out, int events)
{
    fmu_instance *c = fmu_enter(instance, fn, ST_ANY);
    if (!c)
        return fmi3Error;
    if (!out)
        return (fmi3Status)fmu_error(c, "%s: a NULL result pointer", fn);
    *out = (size_t)(events ? c->layout.nevents : c->layout.nstates);
    return fmi3OK;
}

FMI2_EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t *n)
{
    return count_of(instance, "fmi3GetNumberOfEventIndicators", n, 1);
}

FMI2_EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t *n)
{
    return count_of(instance, "fmi3GetNumberOfContinuousStates", n, 0);
}

FMI2_EXPORT fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 t, fmi3Float64 h,
                                  fmi3Boolean no_set, fmi3Boolean *event_needed,
                                  fmi3Boolean *terminate, fmi3Boolean *early_return,
                                  fmi3Float64 *last_time)
{
    fmu_instance *c = instance;
    if (c && (!event_needed || !terminate || !early_return || !last_time))
        return (fmi3Status)fmu_error(c, "fmi3DoStep: a NULL result pointer");
    fmi2Status st = fmi2DoStep(instance, t, h, no_set);
    if (c && event_needed) {
        *event_needed = *terminate = *early_return = fmi3False;
        *last_time = c->sim ? shimmy_sim_time(c->sim) : t;
    }
    return (fmi3Status)st;
}

/* ============================================================================ not offered */

static fmi3Status refuse(fmi3Instance instance, const char *fn, const char *why)
{
    fmu_instance *c = fmu_enter(instance, fn, ST_ANY);
    return c ? (fmi3Status)fmu_error(c, "%s: %s", fn, why) : fmi3Error;
}

/* Getters and setters of the types no variable has: an empty call is fine, any value
 * reference is no variable's. */
#define NO_SUCH_TYPE(T)                                                                        \
    FMI2_EXPORT fmi3Status fmi3Get##T(fmi3Instance instance, const fmi3ValueReference vr[],   \
                                      size_t nvr, fmi3##T values[], size_t n)                 \
    {                                                                                          \
        return nvr ? refuse(instance, "fmi3Get" #T, "no variable of this FMU is a " #T)        \
                   : fmi3OK;                                                                   \
    }                                                                                          \
    FMI2_EXPORT fmi3Status fmi3Set##T(fmi3Instance instance, const fmi3ValueReference vr[],   \
                                      size_t nvr, const fmi3##T values[], size_t n)           \
    {                                                                                          \
        return nvr ? refuse(instance, "fmi3Set" #T, "no variable of this FMU is a " #T)        \
                   : fmi3OK;                                                                   \
    }
NO_SUCH_TYPE(Float32)
NO_SUCH_TYPE(Int8)
NO_SUCH_TYPE(UInt8)
NO_SUCH_TYPE(Int16)
NO_SUCH_TYPE(UInt16)
NO_SUCH_TYPE(UInt32)
NO_SUCH_TYPE(UInt64)

#define NOT_OFFERED(name, why, ...)                                                            \
    FMI2_EXPORT fmi3Status fmi3##name(fmi3Instance instance, __VA_ARGS__)                     \
    {                                                                                          \
        return refuse(instance, "fmi3" #name, why);                                            \
    }

static const char no_binary[] = "no variable of this FMU is a Binary";
static const char no_clock[] = "this FMU has no clocks";
static const char no_derivatives[] =
    "not provided by this FMU (providesDirectionalDerivatives and providesAdjointDerivatives "
    "false): build the Jacobian by differences";

/* (their arguments go unused: each only refuses) */
NOT_OFFERED(GetBinary, no_binary, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
            fmi3Binary values[], size_t n)
NOT_OFFERED(SetBinary, no_binary, const fmi3ValueReference vr[], size_t nvr,
            const size_t sizes[], const fmi3Binary values[], size_t n)
NOT_OFFERED(GetClock, no_clock, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
NOT_OFFERED(SetClock, no_clock, const fmi3ValueReference vr[], size_t nvr,
            const fmi3Clock values[])
NOT_OFFERED(GetIntervalDecimal, no_clock, const fmi3ValueReference vr[], size_t nvr,
            fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
NOT_OFFERED(GetIntervalFraction, no_clock, const fmi3ValueReference vr[], size_t nvr,
            fmi3UInt64 counters[], fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
NOT_OFFERED(GetShiftDecimal, no_clock, const fmi3ValueReference vr[], size_t nvr,
            fmi3Float64 shifts[])
NOT_OFFERED(GetShiftFraction, no_clock, const fmi3ValueReference vr[], size_t nvr,
            fmi3UInt64 counters[], fmi3UInt64 resolutions[])
NOT_OFFERED(SetIntervalDecimal, no_clock, const fmi3ValueReference vr[], size_t nvr,
            const fmi3Float64 intervals[])
NOT_OFFERED(SetIntervalFraction, no_clock, const fmi3ValueReference vr[], size_t nvr,
            const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT_OFFERED(SetShiftDecimal, no_clock, const fmi3ValueReference vr[], size_t nvr,
            const fmi3Float64 shifts[])
NOT_OFFERED(SetShiftFraction, no_clock, const fmi3ValueReference vr[], size_t nvr,
            const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT_OFFERED(ActivateModelPartition, no_clock, fmi3ValueReference clock, fmi3Float64 t)
NOT_OFFERED(GetDirectionalDerivative, no_derivatives, const fmi3ValueReference unknowns[],
            size_t nu, const fmi3ValueReference knowns[], size_t nk, const fmi3Float64 seed[],
            size_t ns, fmi3Float64 sensitivity[], size_t nsens)
NOT_OFFERED(GetAdjointDerivative, no_derivatives, const fmi3ValueReference unknowns[],
            size_t nu, const fmi3ValueReference knowns[], size_t nk, const fmi3Float64 seed[],
            size_t ns, fmi3Float64 sensitivity[], size_t nsens)
NOT_OFFERED(GetNumberOfVariableDependencies,
            "the dependencies are those of modelDescription.xml's ModelStructure",
            fmi3ValueReference vr, size_t *n)
NOT_OFFERED(GetVariableDependencies,
            "the dependencies are those of modelDescription.xml's ModelStructure",
            fmi3ValueReference dependent, size_t element_dependent[],
            fmi3ValueReference independents[], size_t element_independents[],
            fmi3DependencyKind kinds[], size_t n)
NOT_OFFERED(GetOutputDerivatives, "maxOutputDerivativeOrder = 0",
            const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
            fmi3Float64 values[], size_t n)

FMI2_EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance)
{
    return refuse(instance, "fmi3EnterConfigurationMode",
                  "this FMU has no structural parameters to configure");
}

FMI2_EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance)
{
    return refuse(instance, "fmi3ExitConfigurationMode", "not in configuration mode");
}

FMI2_EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return refuse(instance, "fmi3EnterStepMode",
                  "this FMU has no event mode in Co-Simulation (hasEventMode = false): it is "
                  "in step mode after fmi3ExitInitializationMode");
}

FMI2_EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance)
{
    return refuse(instance, "fmi3EvaluateDiscreteStates", no_clock);
}
