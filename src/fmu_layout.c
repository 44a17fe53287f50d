/* The FMU's variables of a configuration (fmu_internal.h, docs/fmu.md): time, inputs, the
 * continuous states of the simulation's outside-integrator view and their derivatives, every
 * time-series column, the loads on the airframe at the attachment, the spin-up and the counts,
 * every configuration key of the sections the model uses, the airframe's quantities. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "columns.h"
#include "fmu_internal.h"
#include "hash.h"
#include "landing_internal.h"
#include "sim_internal.h"
#include "spot_laws.h"

typedef struct {
    fmu_layout *l;
    int cap;
    unsigned next_vr; /* unique over every type: FMI 3.0 asks it, FMI 2.0 allows it */
} builder;

static fmu_var *add(builder *b, const char *name, fmu_type type, fmu_source src, int index,
                    const char *causality, const char *variability, const char *initial)
{
    if (b->l->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 128;
        fmu_var *v = realloc(b->l->var, (size_t)cap * sizeof *v);
        if (!v)
            return NULL;
        b->l->var = v;
        b->cap = cap;
    }
    fmu_var *v = &b->l->var[b->l->n++];
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", name);
    v->type = type;
    v->source = src;
    v->index = index;
    v->vr = b->next_vr++;
    v->causality = causality;
    v->variability = variability;
    v->initial = initial;
    v->state_of = -1;
    return v;
}

static const char *unit_or_null(const char *u)
{
    return u && *u && strcmp(u, "-") != 0 ? u : NULL;
}

static int add_inputs(builder *b, const shimmy_config *cfg)
{
    fmu_var *v = add(b, "speed", FMU_REAL, FMU_INPUT, SHIMMY_INPUT_SPEED, "input", "continuous", NULL);
    if (!v)
        return 1;
    v->unit = "m/s";
    v->description = "aircraft forward speed V";
    v->has_start = 1;
    v->start = cfg->run.V;
    if (!b->l->landing) {
        if (!(v = add(b, "normal_load", FMU_REAL, FMU_INPUT, SHIMMY_INPUT_NORMAL_LOAD, "input",
                      "continuous", NULL)))
            return 1;
        v->unit = "N";
        v->description = "normal load N on the wheel (used when fmu.load_from_input is true)";
        v->has_start = 1;
        v->start = spot_load_at(&cfg->contact, 0.0);
    } else if (b->l->airframe_inputs) {
        if (!(v = add(b, "attachment_z", FMU_REAL, FMU_INPUT, SHIMMY_INPUT_ATTACHMENT_Z, "input",
                      "continuous", NULL)))
            return 1;
        v->unit = "m";
        v->description = "height of the gear attachment above its height at touchdown, + up";
        v->has_start = 1;
        v->start = 0.0;
        if (!(v = add(b, "attachment_vz", FMU_REAL, FMU_INPUT, SHIMMY_INPUT_ATTACHMENT_VZ, "input",
                      "continuous", NULL)))
            return 1;
        v->unit = "m/s";
        v->description = "vertical velocity of the gear attachment, + up";
        v->has_start = 1;
        v->start = -shimmy_landing_sink_speed(cfg);
    }
    return 0;
}

/* Unit of the rate of a quantity in unit u (NULL: none). */
static const char *rate_unit(const char *u)
{
    static const char *const pairs[][2] = {
        {"m", "m/s"}, {"m/s", "m/s^2"}, {"rad", "rad/s"}, {"rad/s", "rad/s^2"}, {"J", "W"}};
    for (size_t i = 0; u && i < sizeof pairs / sizeof pairs[0]; i++)
        if (!strcmp(u, pairs[i][0]))
            return pairs[i][1];
    return NULL;
}

/* Touchdown value of the simulation's state entry `name` (NaN for the energies). */
static double touchdown_value(const shimmy_config *cfg, const char *name)
{
    const shimmy_run *r = &cfg->run;
    static const char *const names[] = {"x", "y", "gamma", "x_dot", "y_dot", "gamma_dot"};
    const double v[] = {r->x0, r->y0, r->gamma0, r->xdot0, r->ydot0, r->gammadot0};
    for (int i = 0; i < 6; i++)
        if (strcmp(name, names[i]) == 0)
            return v[i];
    if (!strcmp(name, "beta") || !strcmp(name, "beta_dot") || !strcmp(name, "delta") ||
        !strcmp(name, "stroke_dot"))
        return 0.0;
    if (!strcmp(name, "delta_dot"))
        return shimmy_landing_sink_speed(cfg);
    if (!strcmp(name, "stroke")) {
        landing_model m;
        shimmy_error err;
        return landing_model_init(&m, cfg, &err) == SHIMMY_OK ? m.s0 : 0.0;
    }
    return NAN;
}

static int add_states(builder *b, const shimmy_config *cfg)
{
    fmu_layout *l = b->l;
    int driven = l->landing && l->airframe_inputs;
    l->first_state = l->n;
    const char *name;
    for (int i = 0; (name = sim_ode_name(l->landing, driven, i)) != NULL; i++) {
        double x0 = touchdown_value(cfg, name);
        int column = shimmy_column_index(name);
        fmu_var *v = add(b, name, FMU_REAL, FMU_STATE, i, "output", "continuous",
                         isnan(x0) ? "calculated" : "exact");
        if (!v)
            return 1;
        v->unit = strcmp(name, "beta") == 0 ? "rad" : unit_or_null(column_unit(column));
        v->description = strcmp(name, "beta") == 0 ? "rotation angle of the wheel"
                                                   : column_description(column);
        v->has_start = !isnan(x0);
        v->start = x0;
        l->nstates++;
    }
    for (int i = 0; i < l->nstates; i++) {
        char der[FMU_NAME_MAX + 8];
        const fmu_var *s = &l->var[l->first_state + i];
        snprintf(der, sizeof der, "der(%s)", s->name);
        fmu_var *v = add(b, der, FMU_REAL, FMU_DERIVATIVE, i, "local", "continuous", NULL);
        if (!v)
            return 1;
        v->state_of = l->first_state + i;
        v->description = "rate of the state";
        v->unit = rate_unit(l->var[v->state_of].unit);
    }
    return 0;
}

/* Every column that is not time nor a state; then the airframe's loads and the events. */
static int add_outputs(builder *b)
{
    fmu_layout *l = b->l;
    int ncol = l->landing ? SHIMMY_NCOL : SHIMMY_NCOL_GEAR;
    for (int c = 1; c < ncol; c++) {
        const char *name = shimmy_column_name(c);
        int is_state = 0;
        for (int i = 0; i < l->nstates; i++)
            is_state |= strcmp(l->var[l->first_state + i].name, name) == 0;
        if (is_state)
            continue;
        fmu_var *v = add(b, name, FMU_REAL, FMU_COLUMN, c, "output", "continuous", "calculated");
        if (!v)
            return 1;
        v->unit = unit_or_null(column_unit(c));
        v->description = column_description(c);
    }
    static const char *const loads[4][3] = {
        {"attachment.drag", "N", "force on the airframe at the attachment, aircraft x, + forward"},
        {"attachment.side", "N", "force on the airframe at the attachment, aircraft y, + left"},
        {"attachment.vertical", "N", "force on the airframe at the attachment, + up"},
        {"attachment.torsion", "N m", "torque on the airframe about the gear axis (the gear's torsion)"}};
    for (int i = 0; i < 4; i++) {
        fmu_var *v = add(b, loads[i][0], FMU_REAL, FMU_ATTACHMENT, i, "output", "continuous",
                         "calculated");
        if (!v)
            return 1;
        v->unit = loads[i][1];
        v->description = loads[i][2];
    }
    static const char *const events[3][2] = {
        {"event.spin_up", "event indicator: the slip less its spin-up threshold"},
        {"event.tyre_contact", "event indicator: the tyre deflection (touching or leaving)"},
        {"event.bottom_stop", "event indicator: the stroke less s_max"}};
    for (int i = 0; i < l->nevents; i++) {
        fmu_var *e = add(b, events[i][0], FMU_REAL, FMU_EVENT, i, "local", "continuous", NULL);
        if (!e)
            return 1;
        e->unit = i ? "m" : "m/s";
        e->description = events[i][1];
    }
    fmu_var *v = add(b, "spin_up_time", FMU_REAL, FMU_SPINUP_TIME, 0, "output", "discrete", "calculated");
    if (!v)
        return 1;
    v->unit = "s";
    v->description = "when the wheel spun up (the slip fell to its threshold), -1 until then";
    if (!(v = add(b, "spun_up", FMU_BOOLEAN, FMU_SPUN_UP, 0, "output", "discrete", "calculated")))
        return 1;
    v->description = "the wheel has spun up";
    if (!l->landing)
        return 0;
    if (!(v = add(b, "liftoffs", FMU_INTEGER, FMU_LIFTOFFS, 0, "output", "discrete", "calculated")))
        return 1;
    v->description = "times the tyre left the runway";
    if (!(v = add(b, "bottomings", FMU_INTEGER, FMU_BOTTOMINGS, 0, "output", "discrete", "calculated")))
        return 1;
    v->description = "times the strut reached its full stroke";
    return 0;
}

static int section_used(int landing, const char *section)
{
    if (!strcmp(section, "contact") || !strcmp(section, "gear") || !strcmp(section, "run"))
        return 1;
    return landing && (!strcmp(section, "landing") || !strcmp(section, "strut") ||
                       !strcmp(section, "tyre_vertical"));
}

/* The INI text of the keys marked used; line[k] the key on line k (-1: none). */
static int write_text(const shimmy_config *cfg, const unsigned char *used, char **text,
                      size_t *len, int *line, int nline)
{
    FILE *f = open_memstream(text, len);
    if (!f)
        return 1;
    int at = 1;
    for (int k = 0; k < nline; k++)
        line[k] = -1;
    fprintf(f, "; the configuration of this FMU, written by shimmy %s\n", SHIMMY_VERSION_STRING);
    at++;
    const char *section = "";
    char value[4096];
    shimmy_error err;
    for (int i = 0; i < shimmy_param_count(); i++) {
        const shimmy_param *p = shimmy_param_at(i);
        if (!used[i] || shimmy_config_get(cfg, p->name, value, sizeof value, &err) != SHIMMY_OK)
            continue;
        if (strcmp(section, p->section) != 0) {
            fprintf(f, "\n[%s]\n", section = p->section);
            at += 2;
        }
        /* a table over lines of at most ~100 characters, the file's continuation lines */
        fprintf(f, "%s =", p->key);
        size_t width = strlen(p->key) + 2;
        for (const char *v = value; *v;) {
            size_t n = strcspn(v, ",");
            n += v[n] == ',';
            if (width + n > 96) {
                if (at < nline)
                    line[at] = i;
                at++;
                fputs("\n   ", f);
                width = 3;
            }
            fprintf(f, " %.*s", (int)n, v);
            width += n + 1;
            v += n;
            while (*v == ' ')
                v++;
        }
        fputc('\n', f);
        if (at < nline)
            line[at] = i;
        at++;
    }
    return fclose(f) != 0;
}

/* The key a refusal of the text names: the line of a key given but not used; of two
 * alternatives both given, the first unless it is to be kept (one is derived from the other:
 * a damping coefficient from its fraction of critical, or a default). -1 if none. */
static int refused_key(const shimmy_error *e, const char *name, const int *line, int nline,
                       const unsigned char *keep)
{
    int at = 0;
    size_t skip = strlen(name);
    if (strncmp(e->message, name, skip) != 0 || sscanf(e->message + skip, ":%d:", &at) != 1 ||
        at <= 0 || at >= nline || line[at] < 0)
        return -1;
    char section[64], k1[64], full[140];
    const char *br = strchr(e->message + skip, '[');
    if (br && strstr(br, "are both given") &&
        sscanf(br, "[%63[^]]] '%63[^']'", section, k1) == 2) {
        snprintf(full, sizeof full, "%s.%s", section, k1);
        int k = shimmy_param_find(full);
        if (k >= 0 && !keep[k])
            return k;
    }
    return line[at];
}

/* The first key of a section the model uses whose value differs, NULL if none. */
static const char *same_model(const shimmy_config *a, const shimmy_config *b)
{
    char va[4096], vb[4096];
    shimmy_error err;
    for (int i = 0; i < shimmy_param_count(); i++) {
        const shimmy_param *p = shimmy_param_at(i);
        if (!section_used(a->contact.load == SHIMMY_LOAD_LANDING, p->section))
            continue;
        shimmy_config_get(a, p->name, va, sizeof va, &err);
        shimmy_config_get(b, p->name, vb, sizeof vb, &err);
        if (strcmp(va, vb) != 0)
            return p->name;
    }
    return NULL;
}

/* One pass: every key with a value, less those the file's rules refuse, each refusal naming
 * its line. SHIMMY_OK with *text read back to cfg's model, or *wrong the key that came back
 * otherwise (-1: an error). */
static int prune(const shimmy_config *cfg, char **text, size_t *len, unsigned char *used,
                 const unsigned char *keep, shimmy_config *out, int *wrong, shimmy_error *err)
{
    const int n = shimmy_param_count(), nline = 4 * n + 32;
    const char *name = "the FMU's configuration";
    char value[4096];
    int *line = malloc((size_t)nline * sizeof *line), rc = SHIMMY_OK;
    *wrong = -1;
    *text = NULL;
    if (!line)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    for (int i = 0; i < n; i++) {
        const shimmy_param *p = shimmy_param_at(i);
        used[i] = section_used(cfg->contact.load == SHIMMY_LOAD_LANDING, p->section) &&
                  shimmy_config_get(cfg, p->name, value, sizeof value, err) == SHIMMY_OK && *value;
    }
    for (int round = 0; round <= n; round++) {
        shimmy_config back;
        shimmy_error e = {0};
        if (write_text(cfg, used, text, len, line, nline)) {
            rc = shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
            break;
        }
        if (shimmy_config_load_string(*text, name, 0, &back, &e) == SHIMMY_OK) {
            const char *differs = same_model(cfg, &back);
            if (differs) {
                *wrong = shimmy_param_find(differs);
                rc = shimmy_error_set(err, SHIMMY_EINVAL,
                                      "fmu: the configuration does not read back to itself "
                                      "from its keys (%s): a defect of shimmy, please report it",
                                      differs);
            } else if (out) {
                *out = back;
            }
            break;
        }
        int drop = refused_key(&e, name, line, nline, keep);
        free(*text);
        *text = NULL;
        if (drop < 0) {
            rc = shimmy_error_set(err, SHIMMY_EINVAL, "fmu: %s", e.message);
            break;
        }
        used[drop] = 0;
    }
    free(line);
    if (rc) {
        free(*text);
        *text = NULL;
    }
    return rc;
}

int fmu_config_text(const shimmy_config *cfg, char **text, size_t *len, unsigned char *used,
                    shimmy_config *out, shimmy_error *err)
{
    const int n = shimmy_param_count();
    unsigned char *keep = calloc((size_t)n, 1);
    if (!keep)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    int rc = SHIMMY_EINVAL, wrong = -1;
    /* an alternative dropped that came back wrong is kept the next pass */
    for (int pass = 0; pass <= n; pass++) {
        rc = prune(cfg, text, len, used, keep, out, &wrong, err);
        if (rc == SHIMMY_OK || wrong < 0 || keep[wrong])
            break;
        keep[wrong] = 1;
    }
    free(keep);
    return rc;
}

static int add_parameter(builder *b, const shimmy_config *cfg, int i, const shimmy_param *p,
                         const char *text, shimmy_error *err)
{
    static const fmu_type types[] = {FMU_REAL, FMU_REAL, FMU_INTEGER, FMU_ENUMERATION, FMU_STRING};
    int structural = strcmp(p->name, "contact.load") == 0; /* the states depend on it */
    fmu_var *v = add(b, p->name, types[p->type], FMU_PARAMETER, i,
                     structural ? "calculatedParameter" : "parameter", "fixed",
                     structural ? "calculated" : "exact");
    if (!v)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    v->unit = p->type == SHIMMY_PARAM_DEGREES ? "deg" : p->type <= 1 ? unit_or_null(p->unit) : NULL;
    v->description = p->description;
    v->has_start = !structural;
    snprintf(v->start_text, sizeof v->start_text, "%s", text);
    if (p->type != SHIMMY_PARAM_TABLE &&
        shimmy_config_get_number(cfg, p->name, &v->start, err) != SHIMMY_OK)
        return err->status;
    return SHIMMY_OK;
}

static int add_parameters(builder *b, const shimmy_config *cfg, shimmy_error *err)
{
    fmu_layout *l = b->l;
    fmu_var *v;
    if (!l->landing) {
        if (!(v = add(b, "fmu.load_from_input", FMU_BOOLEAN, FMU_LOAD_FROM_INPUT, 0, "parameter",
                      "fixed", "exact")))
            return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
        v->description = "the input normal_load is the load (else the configured load law)";
        v->has_start = 1;
        v->start = cfg->contact.load == SHIMMY_LOAD_CONSTANT;
    } else {
        static const char *const names[3][3] = {
            {"airframe.mass", "kg", "sprung mass m_s on this gear (the airframe's share)"},
            {"airframe.lift", "N", "lift on the sprung mass"},
            {"airframe.sink_speed", "m/s", "sink speed at touchdown"}};
        for (int i = 0; i < 3; i++) {
            if (!(v = add(b, names[i][0], FMU_REAL, FMU_AIRFRAME, i, "calculatedParameter",
                          "fixed", "calculated")))
                return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
            v->unit = names[i][1];
            v->description = names[i][2];
        }
    }
    unsigned char *used = malloc((size_t)shimmy_param_count());
    char *ini = NULL;
    size_t len = 0;
    if (!used)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    int rc = fmu_config_text(cfg, &ini, &len, used, NULL, err);
    free(ini);
    for (int i = 0; !rc && i < shimmy_param_count(); i++) {
        char text[4096];
        const shimmy_param *p = shimmy_param_at(i);
        if (used[i] && shimmy_config_get(cfg, p->name, text, sizeof text, err) == SHIMMY_OK)
            rc = add_parameter(b, cfg, i, p, text, err);
    }
    free(used);
    return rc;
}

int fmu_layout_make(const shimmy_config *cfg, int airframe_inputs, int fmi, fmu_layout *out,
                    shimmy_error *err)
{
    memset(out, 0, sizeof *out);
    int rc = shimmy_config_check(cfg, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN, err);
    if (rc)
        return rc;
    out->landing = cfg->contact.load == SHIMMY_LOAD_LANDING;
    out->airframe_inputs = out->landing && airframe_inputs;
    out->nevents = out->landing ? 3 : 1;
    out->fmi = fmi == 3 ? 3 : 2;
    builder b = {out, 0, 0};
    fmu_var *t = add(&b, "time", FMU_REAL, FMU_TIME, 0, "independent", "continuous", NULL);
    if (t) {
        t->unit = "s";
        t->description = "time since touchdown";
    }
    if (!t || add_inputs(&b, cfg) || add_states(&b, cfg) || add_outputs(&b))
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "fmu: out of memory");
    if (!rc)
        rc = add_parameters(&b, cfg, err);
    if (rc)
        fmu_layout_free(out);
    return rc;
}

void fmu_layout_free(fmu_layout *layout)
{
    free(layout->var);
    layout->var = NULL;
    layout->n = 0;
}

int fmu_layout_find(const fmu_layout *layout, fmu_type type, unsigned vr)
{
    for (int i = 0; i < layout->n; i++)
        if (layout->var[i].type == type && layout->var[i].vr == vr)
            return i;
    return -1;
}

void fmu_guid(const shimmy_config *cfg, int airframe_inputs, int fmi, char guid[40])
{
    char extra[64];
    unsigned long long a = shimmy_config_fingerprint(cfg);
    snprintf(extra, sizeof extra, "layout %d airframe %d fmi %d %s", FMU_LAYOUT_VERSION,
             airframe_inputs != 0, fmi, SHIMMY_VERSION_STRING);
    unsigned long long b = hash_fnv1a64(extra, strlen(extra), a ^ 0x9e3779b97f4a7c15ULL);
    snprintf(guid, 40, "{%08llx-%04llx-%04llx-%04llx-%012llx}", a >> 32, (a >> 16) & 0xffff,
             a & 0xffff, b >> 48, b & 0xffffffffffffULL);
}

double fmu_airframe_value(const shimmy_config *cfg, int which)
{
    double ms = shimmy_landing_sprung_mass(cfg);
    if (which == 0)
        return ms;
    if (which == 1)
        return cfg->landing.lift_ratio * (ms + cfg->gear.m) * LANDING_G;
    return shimmy_landing_sink_speed(cfg);
}
