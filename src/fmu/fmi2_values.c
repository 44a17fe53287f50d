/* Getting and setting the FMU's variables (fmu_internal.h's layout): inputs, the states' start
 * values and the parameters before initialisation, outputs from the simulation's view. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu/fmu_runtime.h"

enum { ALL_BUT_ERROR = ST_ANY & ~ST_ERROR };

static const char *const type_names[] = {"Real", "Integer", "Boolean", "String", "Enumeration"};

/* What one call computes at most once: the columns, the rates, the ODE state. */
typedef struct {
    int have_row, have_rates, have_x, have_events;
    double row[SHIMMY_NCOL], rates[32], x[32], events[4];
} view_cache;

/* The variable of a value reference of a type (Enumerations answer to Integer calls). */
/* The variable of a value reference for a call of a type: its own type, or an Enumeration
 * for FMI 2.0's Integer calls (FMI 3.0 has them by Int64 calls, given FMU_ENUMERATION). */
static const fmu_var *lookup(fmu_instance *c, const char *fn, fmu_type type, fmi2ValueReference vr)
{
    int i = fmu_layout_find(&c->layout, type, vr);
    if (i < 0 && type == FMU_INTEGER && c->fmi == 2)
        i = fmu_layout_find(&c->layout, FMU_ENUMERATION, vr);
    if (i < 0) {
        static const char *const fmi3_names[] = {"Float64", "Int32", "Boolean", "String",
                                                 "Enumeration (Int64)"};
        fmu_error(c, "%s: value reference %u: no %s variable has it", fn, vr,
                  c->fmi == 3 ? fmi3_names[type] : type_names[type]);
        return NULL;
    }
    return &c->layout.var[i];
}

static int needs_view(const fmu_var *v)
{
    return v->source == FMU_STATE || v->source == FMU_DERIVATIVE || v->source == FMU_COLUMN ||
           v->source == FMU_ATTACHMENT || v->source == FMU_SPINUP_TIME || v->source == FMU_EVENT ||
           v->source == FMU_SPUN_UP || v->source == FMU_LIFTOFFS || v->source == FMU_BOTTOMINGS;
}

static int view_value(fmu_instance *c, const fmu_var *v, view_cache *vc, double *out,
                      shimmy_error *err)
{
    shimmy_sim *sim = c->sim;
    if ((v->source == FMU_COLUMN || v->source == FMU_ATTACHMENT) && !vc->have_row) {
        if (shimmy_sim_outputs(sim, vc->row, err) != SHIMMY_OK)
            return err->status;
        vc->have_row = 1;
    }
    switch (v->source) {
    case FMU_STATE:
        if (!vc->have_x)
            shimmy_sim_ode_state(sim, vc->x);
        vc->have_x = 1;
        *out = vc->x[v->index];
        return SHIMMY_OK;
    case FMU_DERIVATIVE:
        if (!vc->have_rates && shimmy_sim_rates(sim, vc->rates, err) != SHIMMY_OK)
            return err->status;
        vc->have_rates = 1;
        *out = vc->rates[v->index];
        return SHIMMY_OK;
    case FMU_COLUMN:
        *out = vc->row[v->index];
        return SHIMMY_OK;
    case FMU_EVENT:
        if (!vc->have_events && shimmy_sim_event_indicators(sim, vc->events, err) != SHIMMY_OK)
            return err->status;
        vc->have_events = 1;
        *out = vc->events[v->index];
        return SHIMMY_OK;
    case FMU_ATTACHMENT: {
        const int cols[4] = {SHIMMY_COL_AXLE_DRAG, SHIMMY_COL_AXLE_SIDE,
                             c->layout.landing ? SHIMMY_COL_STRUT_FORCE : SHIMMY_COL_N,
                             SHIMMY_COL_AXLE_TORQUE};
        *out = vc->row[cols[v->index]];
        return SHIMMY_OK;
    }
    case FMU_SPINUP_TIME:
        *out = isnan(shimmy_sim_spinup_time(sim)) ? -1.0 : shimmy_sim_spinup_time(sim);
        return SHIMMY_OK;
    case FMU_SPUN_UP:
        *out = !isnan(shimmy_sim_spinup_time(sim));
        return SHIMMY_OK;
    case FMU_LIFTOFFS:
        *out = (double)shimmy_sim_liftoffs(sim);
        return SHIMMY_OK;
    default:
        *out = (double)shimmy_sim_bottomings(sim);
        return SHIMMY_OK;
    }
}

/* The value of a numeric variable (Booleans 0/1, Enumerations their item value). */
static int value_of(fmu_instance *c, const fmu_var *v, view_cache *vc, double *out,
                    shimmy_error *err)
{
    switch (v->source) {
    case FMU_TIME:
        *out = c->sim ? shimmy_sim_time(c->sim) : c->t_start;
        return SHIMMY_OK;
    case FMU_INPUT:
        *out = c->input[v->index];
        return SHIMMY_OK;
    case FMU_PARAMETER: {
        int rc = shimmy_config_get_number(&c->cfg, v->name, out, err);
        if (!rc && v->type == FMU_ENUMERATION)
            *out += 1.0;
        return rc;
    }
    case FMU_LOAD_FROM_INPUT:
        *out = c->load_from_input;
        return SHIMMY_OK;
    case FMU_AIRFRAME:
        *out = fmu_airframe_value(&c->cfg, v->index);
        return SHIMMY_OK;
    default:
        break;
    }
    if (v->source == FMU_STATE && c->state == ST_INSTANTIATED && c->start_set[v->index]) {
        *out = c->start[v->index];
        return SHIMMY_OK;
    }
    if (!c->sim)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "'%s' has no value before the initialization mode", v->name);
    return view_value(c, v, vc, out, err);
}

/* Get n numbers of a type. */
fmi2Status fmu_get_numbers(fmi2Component comp, const char *fn, fmu_type type,
                              const fmi2ValueReference vr[], size_t n, double *out)
{
    fmu_instance *c = fmu_enter(comp, fn, ALL_BUT_ERROR);
    if (!c)
        return fmi2Error;
    if (n && (!vr || !out))
        return fmu_error(c, "%s: %zu values and a NULL array", fn, n);
    int states = 0; /* a state's start before initialisation follows [run] as set */
    for (size_t i = 0; c->state == ST_INSTANTIATED && i < n; i++) {
        int k = fmu_layout_find(&c->layout, type, vr[i]);
        states |= k >= 0 && c->layout.var[k].source == FMU_STATE;
    }
    if ((c->state == ST_INIT || states) && fmu_ready(c) != fmi2OK)
        return fmi2Error;
    view_cache vc = {0};
    shimmy_error err = {0};
    for (size_t i = 0; i < n; i++) {
        const fmu_var *v = lookup(c, fn, type, vr[i]);
        if (!v)
            return fmi2Error;
        if (c->state == ST_INSTANTIATED && needs_view(v) && v->source != FMU_STATE)
            return fmu_error(c, "%s: '%s' has no value before the initialization mode", fn,
                             v->name);
        if (value_of(c, v, &vc, &out[i], &err) != SHIMMY_OK)
            return fmu_fail(c, fn, &err, 0);
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                   fmi2Real value[])
{
    return fmu_get_numbers(c, "fmi2GetReal", FMU_REAL, vr, n, value);
}

/* Integers and Booleans (both int) through a buffer of doubles, a chunk at a time. */
#define CHUNK 64

static fmi2Status get_ints(fmi2Component c, const char *fn, fmu_type type,
                           const fmi2ValueReference vr[], size_t n, int value[])
{
    double buf[CHUNK];
    if (n == 0)
        return fmu_get_numbers(c, fn, type, vr, 0, NULL);
    for (size_t i = 0; i < n; i += CHUNK) {
        size_t m = n - i < CHUNK ? n - i : CHUNK;
        fmi2Status st = fmu_get_numbers(c, fn, type, vr ? vr + i : NULL, m, value ? buf : NULL);
        if (st != fmi2OK)
            return st;
        for (size_t k = 0; k < m; k++)
            value[i + k] = type == FMU_BOOLEAN ? buf[k] != 0 : (int)buf[k];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      fmi2Integer value[])
{
    return get_ints(c, "fmi2GetInteger", FMU_INTEGER, vr, n, value);
}

FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      fmi2Boolean value[])
{
    return get_ints(c, "fmi2GetBoolean", FMU_BOOLEAN, vr, n, value);
}

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[],
                                     size_t n, fmi2String value[])
{
    fmu_instance *c = fmu_enter(comp, "fmi2GetString", ALL_BUT_ERROR);
    if (!c)
        return fmi2Error;
    if (n && (!vr || !value))
        return fmu_error(c, "fmi2GetString: %zu values and a NULL array", n);
    if (n > sizeof c->strings / sizeof c->strings[0])
        return fmu_error(c, "fmi2GetString: %zu values: expected at most %zu a call", n,
                         sizeof c->strings / sizeof c->strings[0]);
    for (int i = 0; i < c->nstrings; i++)
        free(c->strings[i]);
    c->nstrings = 0;
    shimmy_error err = {0};
    for (size_t i = 0; i < n; i++) {
        const fmu_var *v = lookup(c, "fmi2GetString", FMU_STRING, vr[i]);
        if (!v)
            return fmi2Error;
        char text[4096];
        if (shimmy_config_get(&c->cfg, v->name, text, sizeof text, &err) != SHIMMY_OK)
            return fmu_fail(c, "fmi2GetString", &err, 0);
        if (!(c->strings[c->nstrings] = strdup(text)))
            return fmu_error(c, "fmi2GetString: out of memory");
        value[i] = c->strings[c->nstrings++];
    }
    return fmi2OK;
}

/* ============================================================================ setting */

/* Set one number (Booleans 0/1, Enumerations their item value); *inputs notes an input. */
static fmi2Status set_one(fmu_instance *c, const char *fn, const fmu_var *v, double value,
                          int *inputs)
{
    int before_init = c->state & (ST_INSTANTIATED | ST_INIT);
    shimmy_error err = {0};
    if (!isfinite(value))
        return fmu_error(c, "%s: %s = %g: expected a finite number", fn, v->name, value);
    switch (v->source) {
    case FMU_INPUT:
        c->input[v->index] = value;
        *inputs = 1;
        return fmi2OK;
    case FMU_PARAMETER:
        if (v->type == FMU_ENUMERATION) {
            const shimmy_param *p = shimmy_param_at(v->index);
            int k = 0;
            while (p->choices[k])
                k++;
            if (!(value >= 1 && value <= k && value == floor(value)))
                return fmu_error(c, "%s: %s = %g: expected an item value 1..%d of its "
                                    "enumeration (%s = 1, ...)",
                                 fn, v->name, value, k, p->choices[0]);
        }
        /* fall through */
    case FMU_STATE:
    case FMU_LOAD_FROM_INPUT:
        if (!before_init || strcmp(v->causality, "calculatedParameter") == 0 ||
            (v->source == FMU_STATE && (!v->initial || strcmp(v->initial, "exact") != 0)))
            return fmu_error(c, "%s: '%s' (%s, %s) can be set only before "
                                "fmi2ExitInitializationMode%s",
                             fn, v->name, v->causality, v->variability,
                             v->source == FMU_STATE ? ", as a start value" : "");
        break;
    default:
        return fmu_error(c, "%s: '%s' is of causality %s: expected an input or a parameter", fn, v->name,
                         v->causality);
    }
    c->reset_needed = 1; /* the start made again at its next use */
    if (v->source == FMU_STATE) {
        c->start[v->index] = value;
        c->start_set[v->index] = 1;
    } else if (v->source == FMU_LOAD_FROM_INPUT) {
        c->load_from_input = value != 0;
    } else if (shimmy_config_set_number(&c->cfg, v->name,
                                        v->type == FMU_ENUMERATION ? value - 1 : value,
                                        &err) != SHIMMY_OK) {
        return fmu_fail(c, fn, &err, 0);
    } else {
        c->cfg_dirty = 1; /* and the model */
    }
    return fmi2OK;
}

fmi2Status fmu_set_numbers(fmi2Component comp, const char *fn, fmu_type type,
                              const fmi2ValueReference vr[], size_t n, const double *value)
{
    fmu_instance *c = fmu_enter(comp, fn, ALL_BUT_ERROR & ~ST_TERMINATED);
    if (!c)
        return fmi2Error;
    if (n && (!vr || !value))
        return fmu_error(c, "%s: %zu values and a NULL array", fn, n);
    int inputs = 0;
    for (size_t i = 0; i < n; i++) {
        const fmu_var *v = lookup(c, fn, type, vr[i]);
        if (!v || set_one(c, fn, v, value[i], &inputs) != fmi2OK)
            return fmi2Error;
    }
    if (inputs && !(c->state & (ST_INSTANTIATED | ST_INIT)))
        return fmu_apply_inputs(c, fn);
    if (inputs)
        c->reset_needed = 1; /* the initial values follow */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                   const fmi2Real value[])
{
    return fmu_set_numbers(c, "fmi2SetReal", FMU_REAL, vr, n, value);
}

static fmi2Status set_ints(fmi2Component c, const char *fn, fmu_type type,
                           const fmi2ValueReference vr[], size_t n, const int value[])
{
    double buf[CHUNK];
    if (n == 0)
        return fmu_set_numbers(c, fn, type, vr, 0, NULL);
    for (size_t i = 0; i < n; i += CHUNK) {
        size_t m = n - i < CHUNK ? n - i : CHUNK;
        for (size_t k = 0; value && k < m; k++)
            buf[k] = type == FMU_BOOLEAN ? value[i + k] != fmi2False : value[i + k];
        fmi2Status st = fmu_set_numbers(c, fn, type, vr ? vr + i : NULL, m, value ? buf : NULL);
        if (st != fmi2OK)
            return st;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Integer value[])
{
    return set_ints(c, "fmi2SetInteger", FMU_INTEGER, vr, n, value);
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Boolean value[])
{
    return set_ints(c, "fmi2SetBoolean", FMU_BOOLEAN, vr, n, value);
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[],
                                     size_t n, const fmi2String value[])
{
    fmu_instance *c = fmu_enter(comp, "fmi2SetString", ST_INSTANTIATED | ST_INIT);
    if (!c)
        return fmi2Error;
    if (n && (!vr || !value))
        return fmu_error(c, "fmi2SetString: %zu values and a NULL array", n);
    shimmy_error err = {0};
    for (size_t i = 0; i < n; i++) {
        const fmu_var *v = lookup(c, "fmi2SetString", FMU_STRING, vr[i]);
        if (!v)
            return fmi2Error;
        if (!value[i])
            return fmu_error(c, "fmi2SetString: %s: a NULL string", v->name);
        size_t len = strlen(v->name) + strlen(value[i]) + 2;
        char *assignment = malloc(len);
        if (!assignment)
            return fmu_error(c, "fmi2SetString: out of memory");
        snprintf(assignment, len, "%s=%s", v->name, value[i]);
        int rc = shimmy_config_set(&c->cfg, assignment, &err);
        free(assignment);
        if (rc != SHIMMY_OK)
            return fmu_fail(c, "fmi2SetString", &err, 0);
        c->cfg_dirty = 1;
    }
    return fmi2OK;
}
