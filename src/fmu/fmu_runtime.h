/* The FMU's instance (docs/fmu.md): an FMI 2.0 component over one shimmy model and simulation.
 * Every FMI function checks the state machine of the standard (its section 3.2.3 for Model
 * Exchange, 4.2.4 for Co-Simulation) and its arguments, and answers fmi2Error with a logged
 * message rather than crash. */
#ifndef SHIMMY_FMU_RUNTIME_H
#define SHIMMY_FMU_RUNTIME_H

#include "fmu/fmi2.h"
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

typedef struct {
    char *name, *resources; /* the instance's name, the resources' URI */
    fmi2Type type;
    fmi2CallbackFunctions cb;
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
    int stop_defined, tol_defined;
    double tol;
    double input[4];     /* by shimmy_input */
    int load_from_input; /* fmu.load_from_input */
    double *start;       /* start values of the states with initial exact */
    unsigned char *start_set; /* which of them the importer set (the rest follow [run]) */
    char *strings[8];    /* the texts fmi2GetString returned last (valid until the next call) */
    int nstrings;
} fmu_instance;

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

/* The simulation at the start: time, the states' start values, the inputs. */
fmi2Status fmu_restart(fmu_instance *c);

/* The inputs as set, given to the simulation (the airframe's only if driven). */
fmi2Status fmu_apply_inputs(fmu_instance *c, const char *fn);

#endif
