/* The FMU's instance (docs/fmu.md): an FMI 2.0 component over one shimmy model and simulation.
 * Every FMI function checks the state machine of the standard (its section 3.2.3 for Model
 * Exchange, 4.2.4 for Co-Simulation) and its arguments, and answers fmi2Error with a logged
 * message rather than crash. */
#ifndef SHIMMY_FMU_RUNTIME_H
#define SHIMMY_FMU_RUNTIME_H

#include "fmu/fmi2.h"
#include "fmu/fmi3.h"
#include "fmu_internal.h"

#define FMI2_EXPORT __attribute__((visibility("default")))

/* Every function of the standard, declared by its type: a definition that strays from it
 * does not compile. */
FMI2_EXPORT fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
FMI2_EXPORT fmi2GetVersionTYPE fmi2GetVersion;
FMI2_EXPORT fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
FMI2_EXPORT fmi2InstantiateTYPE fmi2Instantiate;
FMI2_EXPORT fmi2FreeInstanceTYPE fmi2FreeInstance;
FMI2_EXPORT fmi2SetupExperimentTYPE fmi2SetupExperiment;
FMI2_EXPORT fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
FMI2_EXPORT fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
FMI2_EXPORT fmi2TerminateTYPE fmi2Terminate;
FMI2_EXPORT fmi2ResetTYPE fmi2Reset;
FMI2_EXPORT fmi2GetRealTYPE fmi2GetReal;
FMI2_EXPORT fmi2GetIntegerTYPE fmi2GetInteger;
FMI2_EXPORT fmi2GetBooleanTYPE fmi2GetBoolean;
FMI2_EXPORT fmi2GetStringTYPE fmi2GetString;
FMI2_EXPORT fmi2SetRealTYPE fmi2SetReal;
FMI2_EXPORT fmi2SetIntegerTYPE fmi2SetInteger;
FMI2_EXPORT fmi2SetBooleanTYPE fmi2SetBoolean;
FMI2_EXPORT fmi2SetStringTYPE fmi2SetString;
FMI2_EXPORT fmi2GetFMUstateTYPE fmi2GetFMUstate;
FMI2_EXPORT fmi2SetFMUstateTYPE fmi2SetFMUstate;
FMI2_EXPORT fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
FMI2_EXPORT fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
FMI2_EXPORT fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
FMI2_EXPORT fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
FMI2_EXPORT fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
FMI2_EXPORT fmi2EnterEventModeTYPE fmi2EnterEventMode;
FMI2_EXPORT fmi2NewDiscreteStatesTYPE fmi2NewDiscreteStates;
FMI2_EXPORT fmi2EnterContinuousTimeModeTYPE fmi2EnterContinuousTimeMode;
FMI2_EXPORT fmi2CompletedIntegratorStepTYPE fmi2CompletedIntegratorStep;
FMI2_EXPORT fmi2SetTimeTYPE fmi2SetTime;
FMI2_EXPORT fmi2SetContinuousStatesTYPE fmi2SetContinuousStates;
FMI2_EXPORT fmi2GetDerivativesTYPE fmi2GetDerivatives;
FMI2_EXPORT fmi2GetEventIndicatorsTYPE fmi2GetEventIndicators;
FMI2_EXPORT fmi2GetContinuousStatesTYPE fmi2GetContinuousStates;
FMI2_EXPORT fmi2GetNominalsOfContinuousStatesTYPE fmi2GetNominalsOfContinuousStates;
FMI2_EXPORT fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
FMI2_EXPORT fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
FMI2_EXPORT fmi2DoStepTYPE fmi2DoStep;
FMI2_EXPORT fmi2CancelStepTYPE fmi2CancelStep;
FMI2_EXPORT fmi2GetStatusTYPE fmi2GetStatus;
FMI2_EXPORT fmi2GetRealStatusTYPE fmi2GetRealStatus;
FMI2_EXPORT fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
FMI2_EXPORT fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
FMI2_EXPORT fmi2GetStringStatusTYPE fmi2GetStringStatus;

/* And every FMI 3.0 function. */
FMI2_EXPORT fmi3GetVersionTYPE fmi3GetVersion;
FMI2_EXPORT fmi3SetDebugLoggingTYPE fmi3SetDebugLogging;
FMI2_EXPORT fmi3InstantiateModelExchangeTYPE fmi3InstantiateModelExchange;
FMI2_EXPORT fmi3InstantiateCoSimulationTYPE fmi3InstantiateCoSimulation;
FMI2_EXPORT fmi3InstantiateScheduledExecutionTYPE fmi3InstantiateScheduledExecution;
FMI2_EXPORT fmi3FreeInstanceTYPE fmi3FreeInstance;
FMI2_EXPORT fmi3EnterInitializationModeTYPE fmi3EnterInitializationMode;
FMI2_EXPORT fmi3ExitInitializationModeTYPE fmi3ExitInitializationMode;
FMI2_EXPORT fmi3EnterEventModeTYPE fmi3EnterEventMode;
FMI2_EXPORT fmi3TerminateTYPE fmi3Terminate;
FMI2_EXPORT fmi3ResetTYPE fmi3Reset;
FMI2_EXPORT fmi3GetFloat32TYPE fmi3GetFloat32;
FMI2_EXPORT fmi3GetFloat64TYPE fmi3GetFloat64;
FMI2_EXPORT fmi3GetInt8TYPE fmi3GetInt8;
FMI2_EXPORT fmi3GetUInt8TYPE fmi3GetUInt8;
FMI2_EXPORT fmi3GetInt16TYPE fmi3GetInt16;
FMI2_EXPORT fmi3GetUInt16TYPE fmi3GetUInt16;
FMI2_EXPORT fmi3GetInt32TYPE fmi3GetInt32;
FMI2_EXPORT fmi3GetUInt32TYPE fmi3GetUInt32;
FMI2_EXPORT fmi3GetInt64TYPE fmi3GetInt64;
FMI2_EXPORT fmi3GetUInt64TYPE fmi3GetUInt64;
FMI2_EXPORT fmi3GetBooleanTYPE fmi3GetBoolean;
FMI2_EXPORT fmi3GetStringTYPE fmi3GetString;
FMI2_EXPORT fmi3GetBinaryTYPE fmi3GetBinary;
FMI2_EXPORT fmi3GetClockTYPE fmi3GetClock;
FMI2_EXPORT fmi3SetFloat32TYPE fmi3SetFloat32;
FMI2_EXPORT fmi3SetFloat64TYPE fmi3SetFloat64;
FMI2_EXPORT fmi3SetInt8TYPE fmi3SetInt8;
FMI2_EXPORT fmi3SetUInt8TYPE fmi3SetUInt8;
FMI2_EXPORT fmi3SetInt16TYPE fmi3SetInt16;
FMI2_EXPORT fmi3SetUInt16TYPE fmi3SetUInt16;
FMI2_EXPORT fmi3SetInt32TYPE fmi3SetInt32;
FMI2_EXPORT fmi3SetUInt32TYPE fmi3SetUInt32;
FMI2_EXPORT fmi3SetInt64TYPE fmi3SetInt64;
FMI2_EXPORT fmi3SetUInt64TYPE fmi3SetUInt64;
FMI2_EXPORT fmi3SetBooleanTYPE fmi3SetBoolean;
FMI2_EXPORT fmi3SetStringTYPE fmi3SetString;
FMI2_EXPORT fmi3SetBinaryTYPE fmi3SetBinary;
FMI2_EXPORT fmi3SetClockTYPE fmi3SetClock;
FMI2_EXPORT fmi3GetNumberOfVariableDependenciesTYPE fmi3GetNumberOfVariableDependencies;
FMI2_EXPORT fmi3GetVariableDependenciesTYPE fmi3GetVariableDependencies;
FMI2_EXPORT fmi3GetFMUStateTYPE fmi3GetFMUState;
FMI2_EXPORT fmi3SetFMUStateTYPE fmi3SetFMUState;
FMI2_EXPORT fmi3FreeFMUStateTYPE fmi3FreeFMUState;
FMI2_EXPORT fmi3SerializedFMUStateSizeTYPE fmi3SerializedFMUStateSize;
FMI2_EXPORT fmi3SerializeFMUStateTYPE fmi3SerializeFMUState;
FMI2_EXPORT fmi3DeserializeFMUStateTYPE fmi3DeserializeFMUState;
FMI2_EXPORT fmi3GetDirectionalDerivativeTYPE fmi3GetDirectionalDerivative;
FMI2_EXPORT fmi3GetAdjointDerivativeTYPE fmi3GetAdjointDerivative;
FMI2_EXPORT fmi3EnterConfigurationModeTYPE fmi3EnterConfigurationMode;
FMI2_EXPORT fmi3ExitConfigurationModeTYPE fmi3ExitConfigurationMode;
FMI2_EXPORT fmi3GetIntervalDecimalTYPE fmi3GetIntervalDecimal;
FMI2_EXPORT fmi3GetIntervalFractionTYPE fmi3GetIntervalFraction;
FMI2_EXPORT fmi3GetShiftDecimalTYPE fmi3GetShiftDecimal;
FMI2_EXPORT fmi3GetShiftFractionTYPE fmi3GetShiftFraction;
FMI2_EXPORT fmi3SetIntervalDecimalTYPE fmi3SetIntervalDecimal;
FMI2_EXPORT fmi3SetIntervalFractionTYPE fmi3SetIntervalFraction;
FMI2_EXPORT fmi3SetShiftDecimalTYPE fmi3SetShiftDecimal;
FMI2_EXPORT fmi3SetShiftFractionTYPE fmi3SetShiftFraction;
FMI2_EXPORT fmi3EvaluateDiscreteStatesTYPE fmi3EvaluateDiscreteStates;
FMI2_EXPORT fmi3UpdateDiscreteStatesTYPE fmi3UpdateDiscreteStates;
FMI2_EXPORT fmi3EnterContinuousTimeModeTYPE fmi3EnterContinuousTimeMode;
FMI2_EXPORT fmi3CompletedIntegratorStepTYPE fmi3CompletedIntegratorStep;
FMI2_EXPORT fmi3SetTimeTYPE fmi3SetTime;
FMI2_EXPORT fmi3SetContinuousStatesTYPE fmi3SetContinuousStates;
FMI2_EXPORT fmi3GetContinuousStateDerivativesTYPE fmi3GetContinuousStateDerivatives;
FMI2_EXPORT fmi3GetEventIndicatorsTYPE fmi3GetEventIndicators;
FMI2_EXPORT fmi3GetContinuousStatesTYPE fmi3GetContinuousStates;
FMI2_EXPORT fmi3GetNominalsOfContinuousStatesTYPE fmi3GetNominalsOfContinuousStates;
FMI2_EXPORT fmi3GetNumberOfEventIndicatorsTYPE fmi3GetNumberOfEventIndicators;
FMI2_EXPORT fmi3GetNumberOfContinuousStatesTYPE fmi3GetNumberOfContinuousStates;
FMI2_EXPORT fmi3EnterStepModeTYPE fmi3EnterStepMode;
FMI2_EXPORT fmi3GetOutputDerivativesTYPE fmi3GetOutputDerivatives;
FMI2_EXPORT fmi3DoStepTYPE fmi3DoStep;
FMI2_EXPORT fmi3ActivateModelPartitionTYPE fmi3ActivateModelPartition;

/* The states of the standard's state machines, as bits so that a function names those it is
 * allowed in. */
enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_EVENT = 1 << 2,      /* Model Exchange */
    ST_CONTINUOUS = 1 << 3, /* Model Exchange */
    ST_STEP = 1 << 4,       /* Co-Simulation: stepComplete */
    ST_TERMINATED = 1 << 5,
    ST_ERROR = 1 << 6,
    ST_ANY = 0x7f
};

/* Where messages go: an FMI 2.0 logger, or an FMI 3.0 one (log3 not NULL). */
typedef struct {
    fmi2CallbackFunctions cb;
    fmi3LogMessageCallback log3;
    fmi3InstanceEnvironment env3;
} fmu_logger;

typedef struct {
    char *name, *resources; /* the instance's name, the resources' directory */
    fmi2Type type;          /* Model Exchange or Co-Simulation, of either standard */
    int fmi;                /* the standard: 2 or 3 */
    fmu_logger log;
    int logging, log_calls;
    int state;
    char guid[40];
    shimmy_config cfg;  /* the resources' configuration with the parameters set */
    int cfg_dirty;      /* a parameter changed since the model was made */
    int reset_needed;   /* a start value or an input changed since the start was made */
    int restored;       /* a state was set before the initialisation ended: keep it */
    fmu_layout layout;
    shimmy_model *model;
    shimmy_sim *sim;
    double t_start, t_stop;
    double t_event;      /* Model Exchange: the last event's time (fmi2SetTime not before) */
    int stop_defined, tol_defined;
    double tol;
    double input[4];     /* by shimmy_input */
    int load_from_input; /* fmu.load_from_input */
    double *start;       /* start values of the states with initial exact */
    unsigned char *start_set; /* which of them the importer set (the rest follow [run]) */
    char *strings[8];    /* the texts fmi2GetString returned last (valid until the next call) */
    int nstrings;
} fmu_instance;

/* A new instance of the FMU whose resources are in dir, for the standard fmi (2 or 3); NULL
 * (logged) if the resources, the standard or the token are not this FMU's. */
fmu_instance *fmu_make(const char *name, int cosim, const char *token, const char *dir,
                       int fmi, const fmu_logger *log, int logging);

/* Log through the importer's logger (errors always, the rest when logging is on). */
void fmu_log(fmu_instance *c, fmi2Status status, const char *category, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* fmi2Error with a message, the instance to the error state when fatal_for_instance. */
fmi2Status fmu_error(fmu_instance *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The instance of a component if `fn` may be called in its state now; else NULL, logged. */
fmu_instance *fmu_enter(fmi2Component comp, const char *fn, int allowed);

/* The model and simulation of the configuration as set (made, or made again if parameters
 * changed); fmi2Error logged if they cannot be. */
fmi2Status fmu_ready(fmu_instance *c);

/* A shimmy error as the FMU's: logged, fmi2Error; the instance to the error state if
 * `fatal` (a failed integration). */
fmi2Status fmu_fail(fmu_instance *c, const char *fn, const shimmy_error *err, int fatal);

/* Get or set n numbers of variables of a type (an Enumeration's values are its items'),
 * checked and logged as fn; Booleans 0 or 1. */
fmi2Status fmu_get_numbers(fmi2Component comp, const char *fn, fmu_type type,
                           const fmi2ValueReference vr[], size_t n, double *out);
fmi2Status fmu_set_numbers(fmi2Component comp, const char *fn, fmu_type type,
                           const fmi2ValueReference vr[], size_t n, const double *value);

/* The simulation at the start: time, the states' start values, the inputs. */
fmi2Status fmu_restart(fmu_instance *c);

/* The inputs as set, given to the simulation (the airframe's only if driven). */
fmi2Status fmu_apply_inputs(fmu_instance *c, const char *fn);

#endif
