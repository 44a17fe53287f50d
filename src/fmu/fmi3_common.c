/* FMI 3.0 (docs/fmu.md): the functions of the standard over the same instances as FMI 2.0's
 * (fmu_runtime.h). Where the two standards mean the same the FMI 2.0 function does the work
 * (the statuses and the instance, value reference and Float64 types coincide); here are
 * instantiation, initialisation, the typed getters and setters, and states. */
#include <math.h>
#include <string.h>

#include "fmu/fmu_runtime.h"

FMI2_EXPORT const char *fmi3GetVersion(void)
{
    return SHIMMY_FMI3_VERSION;
}

FMI2_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean on, size_t n,
                                           const fmi3String categories[])
{
    return (fmi3Status)fmi2SetDebugLogging(instance, on, n, categories);
}

/* An instance from the FMI 3.0 arguments: resourcePath a directory (with its trailing /). */
static fmi3Instance instantiate(fmi3String name, fmi3String token, fmi3String path, int cosim,
                                fmi3Boolean logging, fmi3InstanceEnvironment env,
                                fmi3LogMessageCallback log)
{
    /* a NULL logger is allowed (FMI 3.0): then nothing is told */
    fmu_logger logger = {{NULL, NULL, NULL, NULL, NULL}, log, env};
    return fmu_make(name, cosim, token, path, 3, &logger, logging);
}

FMI2_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token,
                                                      fmi3String path, fmi3Boolean visible,
                                                      fmi3Boolean logging,
                                                      fmi3InstanceEnvironment env,
                                                      fmi3LogMessageCallback log)
{
    (void)visible;
    return instantiate(name, token, path, 0, logging, env, log);
}

FMI2_EXPORT fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String name, fmi3String token, fmi3String path, fmi3Boolean visible,
    fmi3Boolean logging, fmi3Boolean event_mode, fmi3Boolean early_return,
    const fmi3ValueReference required[], size_t n_required, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback log, fmi3IntermediateUpdateCallback update)
{
    (void)visible;
    (void)early_return; /* no early return is ever made */
    (void)required;
    (void)update;
    if (log && (event_mode || n_required)) {
        log(env, fmi3Error, "logStatusError",
            event_mode ? "fmi3InstantiateCoSimulation: eventModeUsed: this FMU has no event "
                         "mode in Co-Simulation (hasEventMode = false)"
                       : "fmi3InstantiateCoSimulation: requiredIntermediateVariables: this FMU "
                         "gives no intermediate updates");
        return NULL;
    }
    return instantiate(name, token, path, 1, logging, env, log);
}

FMI2_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String name, fmi3String token, fmi3String path, fmi3Boolean visible,
    fmi3Boolean logging, fmi3InstanceEnvironment env, fmi3LogMessageCallback log,
    fmi3ClockUpdateCallback clock, fmi3LockPreemptionCallback lock,
    fmi3UnlockPreemptionCallback unlock)
{
    (void)name;
    (void)token;
    (void)path;
    (void)visible;
    (void)logging;
    (void)clock;
    (void)lock;
    (void)unlock;
    if (log)
        log(env, fmi3Error, "logStatusError",
            "fmi3InstantiateScheduledExecution: this FMU offers Model Exchange and "
            "Co-Simulation only");
    return NULL;
}

FMI2_EXPORT void fmi3FreeInstance(fmi3Instance instance)
{
    fmi2FreeInstance(instance);
}

FMI2_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean tol_defined,
                                                   fmi3Float64 tol, fmi3Float64 start,
                                                   fmi3Boolean stop_defined, fmi3Float64 stop)
{
    fmi2Status st = fmi2SetupExperiment(instance, tol_defined, tol, start, stop_defined, stop);
    return (fmi3Status)(st == fmi2OK ? fmi2EnterInitializationMode(instance) : st);
}

FMI2_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    return (fmi3Status)fmi2ExitInitializationMode(instance);
}

FMI2_EXPORT fmi3Status fmi3Terminate(fmi3Instance instance)
{
    return (fmi3Status)fmi2Terminate(instance);
}

FMI2_EXPORT fmi3Status fmi3Reset(fmi3Instance instance)
{
    return (fmi3Status)fmi2Reset(instance);
}

/* ============================================================================ values */

/* One value a value reference (the call's state and arguments are checked by the FMI 2.0
 * layer it goes on to). */
static fmi3Status check_counts(fmi3Instance instance, const char *fn, size_t nvr, size_t n)
{
    fmu_instance *c = instance;
    if (!c)
        return fmi3Error;
    if (n != nvr)
        return (fmi3Status)fmu_error(c, "%s: %zu values for %zu value references: expected one "
                                        "each (every variable is a scalar)",
                                     fn, n, nvr);
    return fmi3OK;
}

FMI2_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[],
                                      size_t nvr, fmi3Float64 values[], size_t n)
{
    fmi3Status st = check_counts(instance, "fmi3GetFloat64", nvr, n);
    return st ? st : (fmi3Status)fmu_get_numbers(instance, "fmi3GetFloat64", FMU_REAL, vr, nvr, values);
}

FMI2_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[],
                                      size_t nvr, const fmi3Float64 values[], size_t n)
{
    fmi3Status st = check_counts(instance, "fmi3SetFloat64", nvr, n);
    return st ? st : (fmi3Status)fmu_set_numbers(instance, "fmi3SetFloat64", FMU_REAL, vr, nvr, values);
}

/* Int32, Int64 (the Enumerations) and Boolean through doubles, a chunk at a time. */
enum { CHUNK = 64, INT32, INT64, BOOL };

static fmi3Status get_chunked(fmi3Instance instance, const char *fn, int kind,
                              const fmi3ValueReference vr[], size_t nvr, void *values, size_t n)
{
    fmi3Status st = check_counts(instance, fn, nvr, n);
    fmu_type type = kind == INT32 ? FMU_INTEGER : kind == INT64 ? FMU_ENUMERATION : FMU_BOOLEAN;
    double buf[CHUNK];
    if (st || nvr == 0)
        return st ? st : (fmi3Status)fmu_get_numbers(instance, fn, type, vr, 0, NULL);
    for (size_t i = 0; i < nvr; i += CHUNK) {
        size_t m = nvr - i < CHUNK ? nvr - i : CHUNK;
        st = (fmi3Status)fmu_get_numbers(instance, fn, type, vr ? vr + i : NULL, m,
                                         values ? buf : NULL);
        for (size_t k = 0; st == fmi3OK && k < m; k++) {
            if (kind == INT32)
                ((fmi3Int32 *)values)[i + k] = (fmi3Int32)buf[k];
            else if (kind == INT64)
                ((fmi3Int64 *)values)[i + k] = (fmi3Int64)buf[k];
            else
                ((fmi3Boolean *)values)[i + k] = buf[k] != 0;
        }
        if (st)
            return st;
    }
    return fmi3OK;
}

static fmi3Status set_chunked(fmi3Instance instance, const char *fn, int kind,
                              const fmi3ValueReference vr[], size_t nvr, const void *values,
                              size_t n)
{
    fmi3Status st = check_counts(instance, fn, nvr, n);
    fmu_type type = kind == INT32 ? FMU_INTEGER : kind == INT64 ? FMU_ENUMERATION : FMU_BOOLEAN;
    double buf[CHUNK];
    if (st || nvr == 0)
        return st ? st : (fmi3Status)fmu_set_numbers(instance, fn, type, vr, 0, NULL);
    for (size_t i = 0; i < nvr; i += CHUNK) {
        size_t m = nvr - i < CHUNK ? nvr - i : CHUNK;
        for (size_t k = 0; values && k < m; k++)
            buf[k] = kind == INT32   ? ((const fmi3Int32 *)values)[i + k]
                     : kind == INT64 ? (double)((const fmi3Int64 *)values)[i + k]
                                     : ((const fmi3Boolean *)values)[i + k];
        st = (fmi3Status)fmu_set_numbers(instance, fn, type, vr ? vr + i : NULL, m,
                                         values ? buf : NULL);
        if (st)
            return st;
    }
    return fmi3OK;
}

FMI2_EXPORT fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, fmi3Int32 values[], size_t n)
{
    return get_chunked(instance, "fmi3GetInt32", INT32, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Int32 values[], size_t n)
{
    return set_chunked(instance, "fmi3SetInt32", INT32, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3GetInt64(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, fmi3Int64 values[], size_t n)
{
    return get_chunked(instance, "fmi3GetInt64", INT64, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3SetInt64(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Int64 values[], size_t n)
{
    return set_chunked(instance, "fmi3SetInt64", INT64, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[],
                                      size_t nvr, fmi3Boolean values[], size_t n)
{
    return get_chunked(instance, "fmi3GetBoolean", BOOL, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[],
                                      size_t nvr, const fmi3Boolean values[], size_t n)
{
    return set_chunked(instance, "fmi3SetBoolean", BOOL, vr, nvr, values, n);
}

FMI2_EXPORT fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, fmi3String values[], size_t n)
{
    fmi3Status st = check_counts(instance, "fmi3GetString", nvr, n);
    return st ? st : (fmi3Status)fmi2GetString(instance, vr, nvr, values);
}

FMI2_EXPORT fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[],
                                     size_t nvr, const fmi3String values[], size_t n)
{
    fmi3Status st = check_counts(instance, "fmi3SetString", nvr, n);
    return st ? st : (fmi3Status)fmi2SetString(instance, vr, nvr, values);
}

/* ============================================================================ states */

FMI2_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    return (fmi3Status)fmi2GetFMUstate(instance, state);
}

FMI2_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state)
{
    return (fmi3Status)fmi2SetFMUstate(instance, state);
}

FMI2_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    return (fmi3Status)fmi2FreeFMUstate(instance, state);
}

FMI2_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state,
                                                  size_t *size)
{
    return (fmi3Status)fmi2SerializedFMUstateSize(instance, state, size);
}

FMI2_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state,
                                             fmi3Byte bytes[], size_t size)
{
    return (fmi3Status)fmi2SerializeFMUstate(instance, state, (fmi2Byte *)bytes, size);
}

FMI2_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte bytes[],
                                               size_t size, fmi3FMUState *state)
{
    return (fmi3Status)fmi2DeSerializeFMUstate(instance, (const fmi2Byte *)bytes, size, state);
}
