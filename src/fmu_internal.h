/* Internal: the variables of the FMU of a configuration (docs/fmu.md), one table for the
 * exporter's modelDescription.xml (fmu_export.c) and for the FMU's own functions (src/fmu/):
 * names, value references, causality, variability, units, and where each value comes from. */
#ifndef SHIMMY_FMU_INTERNAL_H
#define SHIMMY_FMU_INTERNAL_H

#include <stdio.h>

#include "shimmy.h"

/* The layout's version: part of the GUID, so that an FMU built by another layout is refused. */
#define FMU_LAYOUT_VERSION 1
#define FMU_NAME_MAX 104

typedef enum { FMU_REAL, FMU_INTEGER, FMU_BOOLEAN, FMU_STRING, FMU_ENUMERATION } fmu_type;

/* Where a variable's value comes from. */
typedef enum {
    FMU_TIME,        /* the independent variable */
    FMU_INPUT,       /* index: a shimmy_input */
    FMU_STATE,       /* index: entry of the simulation's ODE state */
    FMU_DERIVATIVE,  /* index: entry of the ODE state whose rate it is */
    FMU_COLUMN,      /* index: a time-series column */
    FMU_ATTACHMENT,  /* index: 0 drag, 1 side, 2 vertical, 3 torsion */
    FMU_EVENT,       /* index: an event indicator (FMI 3.0 lists them as variables) */
    FMU_SPINUP_TIME, /* -1 until spun up */
    FMU_SPUN_UP,
    FMU_LIFTOFFS,
    FMU_BOTTOMINGS,
    FMU_PARAMETER,   /* index: a registry key */
    FMU_LOAD_FROM_INPUT,
    FMU_AIRFRAME     /* index: 0 mass, 1 lift, 2 sink speed */
} fmu_source;

typedef struct {
    char name[FMU_NAME_MAX];
    fmu_type type;
    fmu_source source;
    int index;
    unsigned vr;
    const char *causality, *variability, *initial; /* initial NULL: not written */
    const char *unit;                               /* NULL: none */
    const char *description;
    int has_start;
    double start;       /* numbers */
    char start_text[4096]; /* strings (tables), enumerations' item names */
    int state_of;       /* FMU_DERIVATIVE: the variable index (0-based) of its state */
} fmu_var;

typedef struct {
    fmu_var *var;
    int n;
    int landing, airframe_inputs;
    int fmi;         /* 2 or 3: the standard of the FMU (part of its GUID) */
    int nstates, nevents;
    int first_state; /* variable index of the first state; states are consecutive, as are the
                        derivatives after them */
} fmu_layout;

/* The layout of cfg (checked) with the airframe as inputs or not, for FMI 2 or 3; free with
 * fmu_layout_free. */
int fmu_layout_make(const shimmy_config *cfg, int airframe_inputs, int fmi, fmu_layout *out,
                    shimmy_error *err);
void fmu_layout_free(fmu_layout *layout);

/* The configuration as the INI text of the keys the model uses (a section it uses, a value,
 * not refused by the file's rules), checked to read back to cfg's model; used[i]
 * (shimmy_param_count entries) is 1 for those keys: the FMU's parameters; *out (may be NULL)
 * the configuration read back, the FMU's (its GUID is that configuration's). */
int fmu_config_text(const shimmy_config *cfg, char **text, size_t *len, unsigned char *used,
                    shimmy_config *out, shimmy_error *err);

/* Index of a variable of a type by value reference, -1 if none (value references are unique
 * over all types). */
int fmu_layout_find(const fmu_layout *layout, fmu_type type, unsigned vr);

/* The GUID of an FMU of cfg: "{8-4-4-4-12 hex}" from the configuration's fingerprint, the
 * airframe choice, the standard and the layout's version. */
void fmu_guid(const shimmy_config *cfg, int airframe_inputs, int fmi, char guid[40]);

/* A unit's SI exponents (kg, m, s, rad) and factor, from the registry's notation ("N m/rad",
 * "kg/m^3", "deg"); 0 if it is not one the FMU knows. */
typedef struct {
    int kg, m, s, rad;
    double factor;
} fmu_unit;
int fmu_unit_parse(const char *text, fmu_unit *u);

/* modelDescription.xml of a layout for FMI 2.0 (fmu_description.c) or 3.0
 * (fmu_description3.c). */
int fmu_write_description(FILE *f, const shimmy_config *cfg, const fmu_layout *l,
                          const char *identifier, const char *model_name);
int fmu_write_description3(FILE *f, const shimmy_config *cfg, const fmu_layout *l,
                           const char *identifier, const char *model_name);

/* The pieces both write: XML text and attributes (escaped; NULL value: none), the unit
 * definitions, the enumeration types, a start value, the knowns of a dependency list, the
 * velocity state of a position state. */
void fmu_xml_text(FILE *f, const char *s);
void fmu_xml_attr(FILE *f, const char *name, const char *value);
void fmu_write_units(FILE *f, const fmu_layout *l);
const char *fmu_model_text(const fmu_layout *l); /* the model's description attribute */
/* units, enumeration types, log categories and the default experiment, in the order of both */
void fmu_write_definitions(FILE *f, const shimmy_config *cfg, const fmu_layout *l);
void fmu_write_types(FILE *f, const fmu_layout *l);
void fmu_write_start(FILE *f, const fmu_var *v); /* a start attribute (FMI 2.0's strings too) */
void fmu_write_knowns(FILE *f, const fmu_layout *l, int by_vr);
int fmu_velocity_of(const fmu_layout *l, const fmu_var *state);

/* The airframe's quantities of a landing model: sprung mass, lift, sink speed. */
double fmu_airframe_value(const shimmy_config *cfg, int which);

/* Text of the resource that carries the FMU's own settings (resources/fmu.ini). */
#define FMU_RESOURCE_CONFIG "config.ini"
#define FMU_RESOURCE_SETTINGS "fmu.ini"

#endif
