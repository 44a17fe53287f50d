/* The project's own FMI 2.0 importer, for the tests: unzips an FMU into a fresh temporary
 * directory (minizip), reads its modelDescription.xml (libxml2) into fmu_md, opens
 * binaries/linux64/<modelIdentifier>.so (dlopen) and looks up every fmi2 function of
 * src/fmu/fmi2.h. fmu_check_description checks the description against the rules of the
 * FMI 2.0 standard (section 2.2). Written for shimmy from the standard's text. */
#ifndef SHIMMY_TEST_FMI_IMPORT_H
#define SHIMMY_TEST_FMI_IMPORT_H

#include <stddef.h>

#include "fmi_common.h"
#include "fmu/fmi2.h"

/* ---- modelDescription.xml ---------------------------------------------------------------- */

/* The type element of a ScalarVariable or SimpleType. FMU_NTYPES: none / unknown. */
typedef enum {
    FMU_REAL,
    FMU_INTEGER,
    FMU_BOOLEAN,
    FMU_STRING,
    FMU_ENUMERATION,
    FMU_NTYPES
} fmu_type;

/* FMU_CAUSALITY_BAD / FMU_VARIABILITY_BAD / FMU_INITIAL_BAD: an attribute with an unknown
 * value (the checker reports it). The defaults of the standard are applied where the
 * attribute is absent (causality local, variability continuous); initial stays
 * FMU_INITIAL_NONE when absent (fmu_initial_effective gives the standard's default). */
typedef enum {
    FMU_PARAMETER,
    FMU_CALCULATED_PARAMETER,
    FMU_INPUT,
    FMU_OUTPUT,
    FMU_LOCAL,
    FMU_INDEPENDENT,
    FMU_CAUSALITY_BAD
} fmu_causality;
typedef enum {
    FMU_CONSTANT,
    FMU_FIXED,
    FMU_TUNABLE,
    FMU_DISCRETE,
    FMU_CONTINUOUS,
    FMU_VARIABILITY_BAD
} fmu_variability;
typedef enum {
    FMU_INITIAL_NONE,
    FMU_EXACT,
    FMU_APPROX,
    FMU_CALCULATED,
    FMU_INITIAL_BAD
} fmu_initial;

typedef struct {
    char *name;
    fmi2ValueReference vr;
    int has_vr;
    char *description;
    fmu_type type;
    fmu_causality causality;
    fmu_variability variability;
    fmu_initial initial; /* as written (FMU_INITIAL_NONE if absent) */
    char *start;         /* the start attribute as written, NULL if absent */
    double start_real;   /* start parsed (Real, Integer, Enumeration; Boolean 0/1) */
    char *unit;          /* Real only */
    char *declared_type;
    int derivative; /* Real: 1-based index of the state this is the derivative of; 0 */
} fmu_var;

typedef struct {
    char *name;
    long long value;
    char *description;
} fmu_enum_item;

typedef struct {
    char *name;
    fmu_type type;
    char *unit;
    size_t nitems;
    fmu_enum_item *items;
} fmu_simple_type;

typedef struct {
    int index;      /* 1-based into the ModelVariables */
    int deps_given; /* the dependencies attribute is present */
    size_t ndeps;
    int *deps;       /* 1-based; an entry of 0 marks an unreadable number */
    int kinds_given; /* the dependenciesKind attribute is present */
    size_t nkinds;
} fmu_unknown;

typedef struct {
    int present;
    char *model_identifier;
    int can_get_and_set_fmu_state;
    int can_serialize_fmu_state;
    int provides_directional_derivative;
    int can_handle_variable_communication_step_size; /* CoSimulation only */
    int needs_execution_tool;
} fmu_kind;

typedef struct {
    char *fmi_version;
    char *model_name;
    char *guid;
    char *variable_naming_convention;
    char *number_of_event_indicators_text; /* as written; NULL if absent */
    int number_of_event_indicators;        /* parsed; 0 if absent */
    fmu_kind me, cs;
    int has_default_experiment;
    int de_has_start, de_has_stop, de_has_tolerance, de_has_step;
    double de_start, de_stop, de_tolerance, de_step;
    size_t nunits;
    char **units;
    size_t ntypes;
    fmu_simple_type *types;
    size_t nvars;
    fmu_var *vars;
    size_t noutputs, nderivatives, ninitial_unknowns;
    fmu_unknown *outputs, *derivatives, *initial_unknowns;
} fmu_md;

/* Reads a modelDescription.xml into *md (zeroed first). 0 on success; else -1 and a message. */
int fmu_md_parse_file(const char *path, fmu_md *md, char *err, size_t errsize);
/* The same from memory. */
int fmu_md_parse_memory(const char *xml, size_t len, fmu_md *md, char *err, size_t errsize);
void fmu_md_free(fmu_md *md);
/* The FMI 2.0 rules (see fmi_import.c for the list). 0 if all hold; else -1 and every broken
 * rule in err, separated by "; " (cut at errsize). */
int fmu_md_check(const fmu_md *md, char *err, size_t errsize);
/* The initial of a variable: as written, else the standard's default for its causality and
 * variability (FMU_INITIAL_NONE where none is allowed). */
fmu_initial fmu_initial_effective(const fmu_var *v);
const char *fmu_type_name(fmu_type t);

/* ---- the FMU: files, library, functions ------------------------------------------------- */

/* clang-format off */
#define FMU_FUNCTIONS(X)                                                                       \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance)        \
    X(SetupExperiment) X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate)       \
    X(Reset) X(GetReal) X(GetInteger) X(GetBoolean) X(GetString) X(SetReal) X(SetInteger)      \
    X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)                    \
    X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)                      \
    X(GetDirectionalDerivative)
#define FMU_ME_FUNCTIONS(X)                                                                    \
    X(EnterEventMode) X(NewDiscreteStates) X(EnterContinuousTimeMode)                          \
    X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates) X(GetDerivatives)             \
    X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)
#define FMU_CS_FUNCTIONS(X)                                                                    \
    X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep) X(CancelStep)             \
    X(GetStatus) X(GetRealStatus) X(GetIntegerStatus) X(GetBooleanStatus) X(GetStringStatus)
/* clang-format on */

#define FMU_MEMBER_(n) fmi2##n##TYPE *n;
typedef struct {
    FMU_FUNCTIONS(FMU_MEMBER_)
    FMU_ME_FUNCTIONS(FMU_MEMBER_)
    FMU_CS_FUNCTIONS(FMU_MEMBER_)
} fmu_api;
#undef FMU_MEMBER_

typedef struct {
    char *dir;          /* the temporary directory the FMU was unpacked into */
    char *resource_uri; /* file://<dir>/resources, percent-encoded */
    char *library_path; /* <dir>/binaries/linux64/<modelIdentifier>.so */
    void *library;      /* dlopen handle */
    fmu_md md;
    fmu_api fn; /* every function is non-NULL after fmu_open */
} fmu_t;

/* Unzips fmu_path, parses, dlopens and looks up. 0 on success (*out set); else -1, *out NULL,
 * a message in err and nothing left behind. */
int fmu_open(const char *fmu_path, fmu_t **out, char *err, size_t errsize);
/* Frees everything, dlcloses and removes the temporary directory. NULL is allowed. */
void fmu_close(fmu_t *fmu);
/* fmu_md_check of the FMU's description. */
int fmu_check_description(const fmu_t *fmu, char *err, size_t errsize);

/* "file://" + dir + tail, percent-encoded (RFC 3986: all but unreserved characters and '/').
 * 0, or -1 if it does not fit in size. */
int fmu_file_uri(const char *dir, const char *tail, char *out, size_t size);

/* Lookups by name: the 0-based index into md.vars, or -1. */
int fmu_var_index(const fmu_t *fmu, const char *name);
const fmu_var *fmu_var_by_name(const fmu_t *fmu, const char *name);
/* The value reference of the named variable, or (fmi2ValueReference)-1 if there is none. */
fmi2ValueReference fmu_vr(const fmu_t *fmu, const char *name);
#define FMU_NO_VR ((fmi2ValueReference)-1)

/* ---- callbacks: a logger that keeps what the FMU said ---------------------------------- */

/* count, errors (status fmi2Error or fmi2Fatal), echo (also print every message to stderr),
 * last_status (an fmi2Status), last_category, last (the last message, formatted). */
typedef fmi_log fmu_log;

/* Callbacks whose logger writes into *log (componentEnvironment = log) and whose memory
 * functions are calloc and free. */
fmi2CallbackFunctions fmu_callbacks(fmu_log *log);
/* fmi2Instantiate with the FMU's GUID and resource URI (visible false, loggingOn true). */
fmi2Component fmu_instantiate(const fmu_t *fmu, fmi2Type kind, const char *name,
                              const fmi2CallbackFunctions *cb);
void fmu_log_reset(fmu_log *log);

#endif
