/* The FMU's instances (fmu_runtime.h): instantiate from the resources, the state machine,
 * logging, set-up and initialisation, terminate, reset, free. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "fmu/fmu_runtime.h"

#define FMU_NEED (SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN)

/* An FMI 3.0 instance's message names the FMI 3.0 functions that the FMI 2.0 ones it names
 * stand for. */
static void fmi3_names(char *msg, size_t size)
{
    static const char *const pairs[][2] = {
        {"fmi2GetReal", "fmi3GetFloat64"},
        {"fmi2SetReal", "fmi3SetFloat64"},
        {"fmi2GetInteger", "fmi3GetInt32"},
        {"fmi2SetInteger", "fmi3SetInt32"},
        {"fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives"},
        {"fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates"},
        {"fmi2SetupExperiment", "fmi3EnterInitializationMode"},
        {"fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"},
        {"fmi2GetFMUstate", "fmi3GetFMUState"},
        {"fmi2SetFMUstate", "fmi3SetFMUState"},
        {"fmi2FreeFMUstate", "fmi3FreeFMUState"},
        {"fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"},
        {"fmi2SerializeFMUstate", "fmi3SerializeFMUState"},
        {"fmi2fmu", "fmi3fmu"}};
    char out[2 * SHIMMY_MESSAGE_MAX];
    size_t n = 0;
    for (const char *p = msg; *p && n + 1 < sizeof out;) {
        size_t len = 0;
        const char *with = NULL;
        if (strncmp(p, "fmi2", 4) == 0 && (p == msg || !isalnum((unsigned char)p[-1]))) {
            while (isalnum((unsigned char)p[len]))
                len++;
            for (size_t i = 0; i < sizeof pairs / sizeof pairs[0] && !with; i++)
                if (strlen(pairs[i][0]) == len && strncmp(p, pairs[i][0], len) == 0)
                    with = pairs[i][1];
        }
        if (with) {
            n += (size_t)snprintf(out + n, sizeof out - n, "%s", with);
            p += len;
        } else if (len) { /* fmi2X is fmi3X */
            n += (size_t)snprintf(out + n, sizeof out - n, "fmi3%.*s", (int)len - 4, p + 4);
            p += len;
        } else {
            out[n++] = *p++;
        }
        if (n >= sizeof out)
            n = sizeof out - 1;
    }
    out[n] = 0;
    snprintf(msg, size, "%s", out);
}

static void vlog(fmu_instance *c, fmi2Status status, const char *category, const char *fmt,
                 va_list ap)
{
    if ((!c->log.cb.logger && !c->log.log3) || (status < fmi2Error && !c->logging))
        return;
    char msg[2 * SHIMMY_MESSAGE_MAX];
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (c->log.log3) { /* the FMI 3.0 statuses are FMI 2.0's first five */
        fmi3_names(msg, sizeof msg);
        c->log.log3(c->log.env3, (fmi3Status)status, category, msg);
    } else { /* the logger formats the message again: its % are the message's own */
        c->log.cb.logger(c->log.cb.componentEnvironment, c->name, status, category, "%s", msg);
    }
}

void fmu_log(fmu_instance *c, fmi2Status status, const char *category, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(c, status, category, fmt, ap);
    va_end(ap);
}

fmi2Status fmu_error(fmu_instance *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog(c, fmi2Error, "logStatusError", fmt, ap);
    va_end(ap);
    return fmi2Error;
}

fmi2Status fmu_fail(fmu_instance *c, const char *fn, const shimmy_error *err, int fatal)
{
    if (fatal)
        c->state = ST_ERROR;
    return fmu_error(c, "%s: %s", fn, err->message);
}

static const char *state_name(int st, int fmi)
{
    switch (st) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initialization mode";
    case ST_EVENT: return "event mode";
    case ST_CONTINUOUS: return "continuous-time mode";
    case ST_STEP: return fmi == 3 ? "step mode" : "step complete";
    case ST_TERMINATED: return "terminated";
    default: return "error";
    }
}

fmu_instance *fmu_enter(fmi2Component comp, const char *fn, int allowed)
{
    fmu_instance *c = comp;
    if (!c)
        return NULL;
    if (!(c->state & allowed)) {
        fmu_error(c, "%s: not allowed in %s", fn, state_name(c->state, c->fmi));
        return NULL;
    }
    if (c->log_calls)
        fmu_log(c, fmi2OK, "logCalls", "%s", fn);
    return c;
}

/* ============================================================================ resources */

typedef struct {
    int airframe, fmi;
} settings;

static int settings_handler(void *user, const char *section, const char *name, const char *value)
{
    settings *st = user;
    if (strcmp(section, "fmu") != 0)
        return 0;
    if (!strcmp(name, "airframe") && (!strcmp(value, "inputs") || !strcmp(value, "internal")))
        st->airframe = !strcmp(value, "inputs");
    else if (!strcmp(name, "fmi") && (!strcmp(value, "2") || !strcmp(value, "3")))
        st->fmi = value[0] - '0';
    else
        return 0;
    return 1;
}

/* The directory of a file URI ("file:///dir", "file:/dir", "file://localhost/dir"), %XX
 * decoded. */
static int resource_dir(const char *uri, char *dir, size_t size)
{
    const char *p = uri;
    if (strncmp(p, "file://localhost/", 17) == 0)
        p += 16;
    else if (strncmp(p, "file:///", 8) == 0)
        p += 7;
    else if (strncmp(p, "file:/", 6) == 0)
        p += 5;
    else
        return 0;
    size_t n = 0;
    for (; *p && n + 1 < size; p++) {
        if (*p == '%') {
            if (!isxdigit((unsigned char)p[1]) || !isxdigit((unsigned char)p[2]))
                return 0;
            char hex[3] = {p[1], p[2], 0};
            dir[n++] = (char)strtol(hex, NULL, 16);
            p += 2;
        } else {
            dir[n++] = *p;
        }
    }
    dir[n] = 0;
    while (n > 1 && dir[n - 1] == '/')
        dir[--n] = 0;
    return *p == 0;
}

/* The configuration and the settings of the resources directory. */
static int load_resources(fmu_instance *c, const char *dir, settings *st, shimmy_error *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, FMU_RESOURCE_SETTINGS);
    st->airframe = -1;
    st->fmi = 2;
    int line = ini_parse(path, settings_handler, st);
    if (line == -1)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open it: expected the FMU's "
                                "resources there", path);
    if (line != 0 || st->airframe < 0)
        return shimmy_error_set(err, SHIMMY_EIO,
                                "%s: expected [fmu] airframe = inputs | internal, fmi = 2 | 3 "
                                "(line %d)",
                                path, line);
    snprintf(path, sizeof path, "%s/%s", dir, FMU_RESOURCE_CONFIG);
    return shimmy_config_load(path, FMU_NEED, &c->cfg, err);
}

/* A fresh instance's configuration, layout, GUID and start values from its resources (a
 * directory) for the standard of the caller (`fmi`, 2 or 3), which must be the FMU's. */
static int instance_load(fmu_instance *c, int fmi, shimmy_error *err)
{
    settings st;
    int rc = load_resources(c, c->resources, &st, err);
    if (!rc && st.fmi != fmi)
        rc = shimmy_error_set(err, SHIMMY_EINVAL,
                              "an FMI %d.0 FMU instantiated through the FMI %d.0 functions", st.fmi,
                              fmi);
    if (!rc)
        rc = fmu_layout_make(&c->cfg, st.airframe, st.fmi, &c->layout, err);
    if (rc)
        return rc;
    fmu_guid(&c->cfg, c->layout.airframe_inputs, c->layout.fmi, c->guid);
    c->start = calloc((size_t)c->layout.nstates + 1, sizeof *c->start);
    c->start_set = calloc((size_t)c->layout.nstates + 1, 1);
    if (!c->start || !c->start_set)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    for (int i = 0; i < c->layout.n; i++) {
        const fmu_var *v = &c->layout.var[i];
        if (v->source == FMU_STATE)
            c->start[v->index] = v->has_start ? v->start : 0.0;
        else if (v->source == FMU_INPUT)
            c->input[v->index] = v->start;
        else if (v->source == FMU_LOAD_FROM_INPUT)
            c->load_from_input = v->start != 0;
    }
    if (!c->layout.landing)
        c->input[SHIMMY_INPUT_ATTACHMENT_Z] = c->input[SHIMMY_INPUT_ATTACHMENT_VZ] = NAN;
    return SHIMMY_OK;
}

static void instance_release(fmu_instance *c)
{
    shimmy_sim_delete(c->sim);
    shimmy_model_delete(c->model);
    c->sim = NULL;
    c->model = NULL;
    fmu_layout_free(&c->layout);
    free(c->start);
    free(c->start_set);
    c->start = NULL;
    c->start_set = NULL;
    for (int i = 0; i < c->nstrings; i++)
        free(c->strings[i]);
    c->nstrings = 0;
}

FMI2_EXPORT const char *fmi2GetTypesPlatform(void)
{
    return SHIMMY_FMI2_TYPES_PLATFORM;
}

FMI2_EXPORT const char *fmi2GetVersion(void)
{
    return SHIMMY_FMI2_VERSION;
}

fmu_instance *fmu_make(const char *name, int cosim, const char *token, const char *dir,
                       int fmi, const fmu_logger *log, int logging)
{
    fmu_instance *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->log = *log;
    c->fmi = fmi;
    c->name = strdup(name && *name ? name : "shimmy");
    c->resources = dir ? strdup(dir) : NULL;
    for (size_t n = c->resources ? strlen(c->resources) : 0; n > 1 && c->resources[n - 1] == '/';)
        c->resources[--n] = 0;
    c->logging = logging;
    c->state = ST_INSTANTIATED;
    shimmy_error err = {0};
    const char *why = NULL;
    if (!c->name || !c->resources)
        why = dir ? "out of memory" : "the resources: expected their location";
    else if (fmi == 3 && strncmp(dir, "file:", 5) == 0)
        why = "resourcePath: expected a native directory path (FMI 3.0), not a URI";
    else if (!name || !*name)
        why = "instanceName: expected a non-empty name";
    else if (instance_load(c, fmi, &err) != SHIMMY_OK)
        why = err.message;
    else if (!token || strcmp(token, c->guid) != 0)
        why = fmi == 3 ? "instantiationToken does not match this FMU's resources: expected the "
                         "one of its modelDescription.xml"
                       : "fmuGUID does not match this FMU's resources: expected the GUID of its "
                         "modelDescription.xml";
    if (why) {
        c->logging = 1;
        fmu_log(c, fmi2Error, "logStatusError", "fmi%dInstantiate: %s", fmi, why);
        instance_release(c);
        free(c->name);
        free(c->resources);
        free(c);
        return NULL;
    }
    c->type = cosim ? fmi2CoSimulation : fmi2ModelExchange;
    c->t_stop = INFINITY;
    return c;
}

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                          fmi2String resources,
                                          const fmi2CallbackFunctions *functions,
                                          fmi2Boolean visible, fmi2Boolean logging)
{
    (void)visible;
    if (!functions || !functions->logger)
        return NULL; /* nobody to tell */
    const char *n = name && *name ? name : "shimmy";
    char dir[4096];
    if (type != fmi2ModelExchange && type != fmi2CoSimulation) {
        functions->logger(functions->componentEnvironment, n, fmi2Error, "logStatusError",
                          "fmi2Instantiate: fmuType: expected fmi2ModelExchange or "
                          "fmi2CoSimulation");
        return NULL;
    }
    if (!resources || !resource_dir(resources, dir, sizeof dir)) {
        functions->logger(functions->componentEnvironment, n, fmi2Error, "logStatusError",
                          "fmi2Instantiate: fmuResourceLocation '%s': expected a file URI of "
                          "the FMU's resources directory",
                          resources ? resources : "(null)");
        return NULL;
    }
    fmu_logger log = {*functions, NULL, NULL};
    return fmu_make(name, type == fmi2CoSimulation, guid, dir, 2, &log, logging != fmi2False);
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component comp)
{
    fmu_instance *c = comp;
    if (!c)
        return;
    instance_release(c);
    free(c->name);
    free(c->resources);
    free(c);
}

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n,
                                           const fmi2String categories[])
{
    fmu_instance *c = fmu_enter(comp, "fmi2SetDebugLogging", ST_ANY);
    if (!c)
        return fmi2Error;
    if (n > 0 && !categories)
        return fmu_error(c, "fmi2SetDebugLogging: %zu categories and no array", n);
    c->logging = on != fmi2False;
    c->log_calls = 0;
    for (size_t i = 0; i < n; i++) {
        if (!categories[i] || (strcmp(categories[i], "logStatusError") &&
                               strcmp(categories[i], "logEvents") && strcmp(categories[i], "logCalls")))
            return fmu_error(c, "fmi2SetDebugLogging: category '%s': expected logStatusError, "
                                "logEvents or logCalls",
                             categories[i] ? categories[i] : "(null)");
        c->log_calls |= c->logging && strcmp(categories[i], "logCalls") == 0;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tol_defined,
                                           fmi2Real tol, fmi2Real t_start,
                                           fmi2Boolean stop_defined, fmi2Real t_stop)
{
    fmu_instance *c = fmu_enter(comp, "fmi2SetupExperiment", ST_INSTANTIATED);
    if (!c)
        return fmi2Error;
    if (!isfinite(t_start) || (stop_defined && !(t_stop >= t_start)))
        return fmu_error(c, "fmi2SetupExperiment: start %g, stop %g: expected a finite start "
                            "and a stop time not before it",
                         t_start, t_stop);
    if (tol_defined && !(tol > 0 && tol < 1))
        return fmu_error(c, "fmi2SetupExperiment: tolerance %g: expected a number in (0, 1)", tol);
    c->t_start = t_start;
    c->stop_defined = stop_defined != fmi2False;
    c->t_stop = c->stop_defined ? t_stop : INFINITY;
    c->tol_defined = tol_defined != fmi2False;
    if (c->tol_defined && c->type == fmi2CoSimulation && tol != c->cfg.run.rtol) {
        c->cfg.run.rtol = tol; /* the relative tolerance of CVODE */
        c->cfg_dirty = 1;
    }
    return fmi2OK;
}

fmi2Status fmu_ready(fmu_instance *c)
{
    if (c->model && !c->cfg_dirty && (!c->reset_needed || c->restored))
        return fmi2OK;
    c->restored = 0; /* a parameter changed: the model and its start are made again */
    if (c->model && !c->cfg_dirty)
        return fmu_restart(c);
    shimmy_sim_delete(c->sim);
    shimmy_model_delete(c->model);
    c->sim = NULL;
    c->model = NULL;
    shimmy_error err = {0};
    int rc = shimmy_config_check(&c->cfg, FMU_NEED, &err);
    if (!rc)
        rc = shimmy_model_make(&c->cfg, &c->model, &err);
    if (!rc)
        rc = shimmy_sim_make(c->model, &c->sim, &err);
    if (rc)
        return fmu_error(c, "the parameters do not make a model: %s", err.message);
    c->cfg_dirty = 0;
    return fmu_restart(c);
}

fmi2Status fmu_restart(fmu_instance *c)
{
    shimmy_error err = {0};
    c->reset_needed = 0;
    /* the start: the touchdown state of [run] at the start time, with the start values the
     * importer set */
    double s[SHIMMY_NSTATE_LANDING] = {0};
    shimmy_sim_state(c->sim, s);
    static const char *const names[SHIMMY_NSTATE_LANDING] = {
        "x", "y", "gamma", "beta", "x_dot", "y_dot", "gamma_dot", "beta_dot",
        "delta", "stroke", "delta_dot", "stroke_dot"};
    for (int i = 0; i < c->layout.n; i++) {
        const fmu_var *v = &c->layout.var[i];
        for (int k = 0; v->source == FMU_STATE && c->start_set[v->index] &&
                        k < shimmy_sim_state_count(c->sim);
             k++)
            if (strcmp(v->name, names[k]) == 0)
                s[k] = c->start[v->index];
    }
    if (shimmy_sim_reset_state(c->sim, c->t_start, s, &err) != SHIMMY_OK)
        return fmu_error(c, "the start values: %s", err.message);
    return fmu_apply_inputs(c, "initialization");
}

fmi2Status fmu_apply_inputs(fmu_instance *c, const char *fn)
{
    if (!c->sim)
        return fmi2OK;
    shimmy_error err = {0};
    int rc = shimmy_sim_set_input(c->sim, SHIMMY_INPUT_SPEED, c->input[SHIMMY_INPUT_SPEED], &err);
    if (!rc && !c->layout.landing)
        rc = shimmy_sim_set_input(c->sim, SHIMMY_INPUT_NORMAL_LOAD,
                                  c->load_from_input ? c->input[SHIMMY_INPUT_NORMAL_LOAD] : NAN,
                                  &err);
    if (!rc && c->layout.airframe_inputs)
        rc = shimmy_sim_set_attachment(c->sim, c->input[SHIMMY_INPUT_ATTACHMENT_Z],
                                       c->input[SHIMMY_INPUT_ATTACHMENT_VZ], &err);
    return rc ? fmu_fail(c, fn, &err, 0) : fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    fmu_instance *c = fmu_enter(comp, "fmi2EnterInitializationMode", ST_INSTANTIATED);
    if (!c)
        return fmi2Error;
    c->state = ST_INIT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    fmu_instance *c = fmu_enter(comp, "fmi2ExitInitializationMode", ST_INIT);
    if (!c)
        return fmi2Error;
    if (fmu_ready(c) != fmi2OK)
        return fmi2Error;
    c->state = c->type == fmi2ModelExchange ? ST_EVENT : ST_STEP;
    c->t_event = shimmy_sim_time(c->sim);
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component comp)
{
    fmu_instance *c = fmu_enter(comp, "fmi2Terminate", ST_EVENT | ST_CONTINUOUS | ST_STEP);
    if (!c)
        return fmi2Error;
    c->state = ST_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component comp)
{
    fmu_instance *c = fmu_enter(comp, "fmi2Reset", ST_ANY);
    if (!c)
        return fmi2Error;
    /* back to the resources: the parameters' and the inputs' start values */
    shimmy_error err = {0};
    instance_release(c);
    c->cfg_dirty = 0;
    c->t_start = 0.0;
    c->t_stop = INFINITY;
    c->stop_defined = c->tol_defined = 0;
    c->restored = 0;
    c->t_event = 0.0;
    if (instance_load(c, c->fmi, &err) != SHIMMY_OK)
        return fmu_fail(c, "fmi2Reset", &err, 1);
    c->state = ST_INSTANTIATED;
    return fmi2OK;
}
