/* The project's own FMI 3.0 importer, for the tests: unzips an FMU into a fresh temporary
 * directory (minizip), reads its modelDescription.xml (libxml2) into fmu3_md, opens
 * binaries/x86_64-linux/<modelIdentifier>.so (dlopen) and looks up every fmi3 function of
 * src/fmu/fmi3.h. fmu3_md_check checks the description against the rules of the FMI 3.0
 * standard (section 2.4). Written for shimmy from the standard's text; the FMI 2.0 importer is
 * tests/fmi_import.h. */
#ifndef SHIMMY_TEST_FMI3_IMPORT_H
#define SHIMMY_TEST_FMI3_IMPORT_H

#include <stddef.h>

#include "fmi_common.h"
#include "fmu/fmi3.h"

/* ---- modelDescription.xml ---------------------------------------------------------------- */

/* The element of a variable (<Float64 .../>) or, with "Type" appended, of a type definition.
 * FMU3_NTYPES: none / unknown. */
typedef enum {
    FMU3_FLOAT32,
    FMU3_FLOAT64,
    FMU3_INT8,
    FMU3_UINT8,
    FMU3_INT16,
    FMU3_UINT16,
    FMU3_INT32,
    FMU3_UINT32,
    FMU3_INT64,
    FMU3_UINT64,
    FMU3_BOOLEAN,
    FMU3_STRING,
    FMU3_BINARY,
    FMU3_ENUMERATION,
    FMU3_CLOCK,
    FMU3_NTYPES
} fmu3_type;

/* *_BAD: an attribute with an unknown value (the checker reports it). Absent attributes get the
 * standard's defaults: causality local; variability fixed for the parameters, continuous for
 * Float32/Float64, discrete otherwise. initial stays FMU3_INITIAL_NONE when absent
 * (fmu3_initial_effective gives the default of the standard's table). */
typedef enum {
    FMU3_PARAMETER,
    FMU3_CALCULATED_PARAMETER,
    FMU3_INPUT,
    FMU3_OUTPUT,
    FMU3_LOCAL,
    FMU3_INDEPENDENT,
    FMU3_STRUCTURAL_PARAMETER,
    FMU3_CAUSALITY_BAD
} fmu3_causality;
typedef enum {
    FMU3_CONSTANT,
    FMU3_FIXED,
    FMU3_TUNABLE,
    FMU3_DISCRETE,
    FMU3_CONTINUOUS,
    FMU3_VARIABILITY_BAD
} fmu3_variability;
typedef enum {
    FMU3_INITIAL_NONE,
    FMU3_EXACT,
    FMU3_APPROX,
    FMU3_CALCULATED,
    FMU3_INITIAL_BAD
} fmu3_initial;

typedef struct {
    char *name;
    fmi3ValueReference vr;
    int has_vr;
    char *description;
    fmu3_type type;
    fmu3_causality causality;
    fmu3_variability variability; /* as written, else the default */
    int variability_given;
    fmu3_initial initial; /* as written (FMU3_INITIAL_NONE if absent) */
    /* start: the attribute as written; for String and Binary the value of the first <Start>
     * child. NULL if none. */
    char *start;
    int start_attribute; /* a start attribute is present (not allowed on String, Binary) */
    size_t nstart_elems; /* <Start> children */
    double start_real;   /* start parsed (floats, integers, Enumeration; Boolean 0/1), NAN */
    char *unit;          /* Float32/Float64 */
    char *declared_type;
    int has_derivative;            /* a derivative attribute is present */
    int derivative_ok;             /* ... and reads as a value reference */
    fmi3ValueReference derivative; /* the vr of the variable this is the derivative of */
    int has_previous;              /* the attribute previous (clocked states) */
    int has_clocks;                /* the attribute clocks */
    size_t ndims;                  /* <Dimension> children */
    size_t naliases;
    char **aliases; /* the names of the <Alias> children */
} fmu3_var;

typedef struct {
    char *name;
    long long value;
    char *description;
} fmu3_enum_item;

typedef struct {
    char *name;
    fmu3_type type; /* of the element Float64Type, EnumerationType, ... */
    char *unit;
    size_t nitems;
    fmu3_enum_item *items;
} fmu3_type_def;

/* dependenciesKind values */
typedef enum {
    FMU3_DEP_DEPENDENT,
    FMU3_DEP_CONSTANT,
    FMU3_DEP_FIXED,
    FMU3_DEP_TUNABLE,
    FMU3_DEP_DISCRETE,
    FMU3_DEP_BAD
} fmu3_dep_kind;

/* An element of ModelStructure: Output, ContinuousStateDerivative, ClockedState, InitialUnknown
 * or EventIndicator. */
typedef struct {
    fmi3ValueReference vr;
    int has_vr;
    int deps_given; /* the dependencies attribute is present */
    size_t ndeps;
    fmi3ValueReference *deps;
    size_t nbad_deps; /* entries that are no value reference */
    int kinds_given;  /* the dependenciesKind attribute is present */
    size_t nkinds;
    fmu3_dep_kind *kinds;
} fmu3_unknown;

/* <ModelExchange>, <CoSimulation>, <ScheduledExecution>: the capability flags (false when
 * absent, the standard's default for every Boolean attribute). */
typedef struct {
    int present;
    char *model_identifier;
    int needs_execution_tool;
    int can_be_instantiated_only_once_per_process;
    int can_get_and_set_fmu_state;
    int can_serialize_fmu_state;
    int provides_directional_derivatives;
    int provides_adjoint_derivatives;
    int provides_per_element_dependencies;
    int provides_evaluate_discrete_states;
    int needs_completed_integrator_step;             /* ModelExchange */
    int can_handle_variable_communication_step_size; /* CoSimulation from here */
    int has_event_mode;
    int provides_intermediate_update;
    int might_return_early_from_do_step;
    int can_return_early_after_intermediate_update;
    int max_output_derivative_order;
    char *bad_flag; /* the first Boolean attribute that is no xs:boolean, NULL if none */
} fmu3_kind;

typedef struct {
    char *fmi_version;
    char *model_name;
    char *instantiation_token;
    char *description;
    char *generation_tool;
    char *variable_naming_convention;
    int fmi2_attributes; /* guid or numberOfEventIndicators: FMI 2.0's, not FMI 3.0's */
    fmu3_kind me, cs, se;
    int has_default_experiment;
    int de_has_start, de_has_stop, de_has_tolerance, de_has_step;
    double de_start, de_stop, de_tolerance, de_step;
    size_t nunits;
    char **units;
    size_t ntypes;
    fmu3_type_def *types;
    size_t ncategories;
    char **categories;
    size_t nvars;
    fmu3_var *vars;
    size_t nvars_unknown_elem; /* children of ModelVariables that are no variable element */
    size_t noutputs, nderivatives, nclocked_states, ninitial_unknowns, nevent_indicators;
    fmu3_unknown *outputs, *derivatives, *clocked_states, *initial_unknowns, *event_indicators;
    size_t nstructure_other; /* children of ModelStructure none of the five (FMI 2.0's Unknown) */
    int structure_order_bad; /* the five not in the schema's order */
} fmu3_md;

/* Reads a modelDescription.xml into *md (zeroed first). 0 on success; else -1 and a message. */
int fmu3_md_parse_file(const char *path, fmu3_md *md, char *err, size_t errsize);
/* The same from memory. */
int fmu3_md_parse_memory(const char *xml, size_t len, fmu3_md *md, char *err, size_t errsize);
void fmu3_md_free(fmu3_md *md);
/* The FMI 3.0 rules (see fmi3_import.c for the list). 0 if all hold; else -1 and every broken
 * rule in err, separated by "; " (cut at errsize). */
int fmu3_md_check(const fmu3_md *md, char *err, size_t errsize);
/* The initial of a variable: as written, else the default of the standard's table for its
 * causality and variability (FMU3_INITIAL_NONE where none is allowed). */
fmu3_initial fmu3_initial_effective(const fmu3_var *v);
const char *fmu3_type_name(fmu3_type t);
const char *fmu3_causality_name(fmu3_causality c);

/* Lookups: the 0-based index into md->vars, or -1. */
int fmu3_md_index(const fmu3_md *md, const char *name);
int fmu3_md_index_of_vr(const fmu3_md *md, fmi3ValueReference vr);

/* ---- the FMU: files, library, functions ------------------------------------------------- */

/* clang-format off */
#define FMU3_GETSET_TYPES(X)                                                                   \
    X(Float32) X(Float64) X(Int8) X(UInt8) X(Int16) X(UInt16) X(Int32) X(UInt32) X(Int64)      \
    X(UInt64) X(Boolean) X(String)
#define FMU3_COMMON_FUNCTIONS(X)                                                               \
    X(GetVersion) X(SetDebugLogging) X(InstantiateModelExchange) X(InstantiateCoSimulation)    \
    X(InstantiateScheduledExecution) X(FreeInstance) X(EnterInitializationMode)                \
    X(ExitInitializationMode) X(EnterEventMode) X(Terminate) X(Reset)                          \
    X(GetFloat32) X(GetFloat64) X(GetInt8) X(GetUInt8) X(GetInt16) X(GetUInt16) X(GetInt32)    \
    X(GetUInt32) X(GetInt64) X(GetUInt64) X(GetBoolean) X(GetString) X(GetBinary) X(GetClock)  \
    X(SetFloat32) X(SetFloat64) X(SetInt8) X(SetUInt8) X(SetInt16) X(SetUInt16) X(SetInt32)    \
    X(SetUInt32) X(SetInt64) X(SetUInt64) X(SetBoolean) X(SetString) X(SetBinary) X(SetClock)  \
    X(GetNumberOfVariableDependencies) X(GetVariableDependencies) X(GetFMUState)               \
    X(SetFMUState) X(FreeFMUState) X(SerializedFMUStateSize) X(SerializeFMUState)              \
    X(DeserializeFMUState) X(GetDirectionalDerivative) X(GetAdjointDerivative)                 \
    X(EnterConfigurationMode) X(ExitConfigurationMode) X(GetIntervalDecimal)                   \
    X(GetIntervalFraction) X(GetShiftDecimal) X(GetShiftFraction) X(SetIntervalDecimal)        \
    X(SetIntervalFraction) X(SetShiftDecimal) X(SetShiftFraction) X(EvaluateDiscreteStates)    \
    X(UpdateDiscreteStates)
#define FMU3_ME_FUNCTIONS(X)                                                                   \
    X(EnterContinuousTimeMode) X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates)    \
    X(GetContinuousStateDerivatives) X(GetEventIndicators) X(GetContinuousStates)              \
    X(GetNominalsOfContinuousStates) X(GetNumberOfEventIndicators)                             \
    X(GetNumberOfContinuousStates)
#define FMU3_CS_FUNCTIONS(X) X(EnterStepMode) X(GetOutputDerivatives) X(DoStep)
#define FMU3_SE_FUNCTIONS(X) X(ActivateModelPartition)
#define FMU3_ALL_FUNCTIONS(X)                                                                  \
    FMU3_COMMON_FUNCTIONS(X) FMU3_ME_FUNCTIONS(X) FMU3_CS_FUNCTIONS(X) FMU3_SE_FUNCTIONS(X)
/* clang-format on */

#define FMU3_MEMBER_(n) fmi3##n##TYPE *n;
typedef struct {
    FMU3_ALL_FUNCTIONS(FMU3_MEMBER_)
} fmu3_api;
#undef FMU3_MEMBER_

typedef struct {
    char *dir;           /* the temporary directory the FMU was unpacked into */
    char *resource_path; /* <dir>/resources/ (a native path with the trailing separator) */
    char *library_path;  /* <dir>/binaries/x86_64-linux/<modelIdentifier>.so */
    void *library;       /* dlopen handle */
    fmu3_md md;
    /* after fmu3_open the common functions and those of the interfaces the description
     * declares are non-NULL; the others as dlsym found them (fmu3_count_missing). */
    fmu3_api fn;
} fmu3_t;

/* Unzips fmu_path, parses, dlopens and looks up. 0 on success (*out set); else -1, *out NULL,
 * a message in err and nothing left behind. */
int fmu3_open(const char *fmu_path, fmu3_t **out, char *err, size_t errsize);
/* Frees everything, dlcloses and removes the temporary directory. NULL is allowed. */
void fmu3_close(fmu3_t *fmu);
/* fmu3_md_check of the FMU's description. */
int fmu3_check_description(const fmu3_t *fmu, char *err, size_t errsize);
/* How many of the functions of FMU3_ALL_FUNCTIONS the binary lacks; their names into buf. */
size_t fmu3_count_missing(const fmu3_t *fmu, char *buf, size_t size);

const fmu3_var *fmu3_var_by_name(const fmu3_t *fmu, const char *name);
/* The value reference of the named variable, or FMU3_NO_VR if there is none. */
fmi3ValueReference fmu3_vr(const fmu3_t *fmu, const char *name);
#define FMU3_NO_VR ((fmi3ValueReference)-1)

/* ---- the logger: what the FMU said ------------------------------------------------------- */

/* count, errors (status fmi3Error or fmi3Fatal), echo (also print every message to stderr),
 * last_status (an fmi3Status), last_category, last (the last message). */
typedef fmi_log fmu3_log;

/* The logMessage callback: env is an fmu3_log. */
void fmu3_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                 fmi3String message);
void fmu3_log_reset(fmu3_log *log);

/* fmi3InstantiateModelExchange / fmi3InstantiateCoSimulation with the FMU's instantiation
 * token and resource path, visible false, logging on, the logger writing into *log; for CS
 * eventModeUsed and earlyReturnAllowed false, no intermediate variables or callback. */
fmi3Instance fmu3_instantiate_me(const fmu3_t *fmu, const char *name, fmu3_log *log);
fmi3Instance fmu3_instantiate_cs(const fmu3_t *fmu, const char *name, fmu3_log *log);

#endif
