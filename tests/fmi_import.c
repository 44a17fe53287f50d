/* The project's own FMI 2.0 importer (tests/fmi_import.h): unzip, modelDescription.xml,
 * dlopen, and the standard's rules for a model description.
 *
 * The rules fmu_md_check applies (FMI 2.0, section 2.2; "must" of the standard unless marked
 * "ours", a stricter rule of this project):
 *  - fmiVersion "2.0"; modelName and guid present and not empty; variableNamingConvention
 *    flat or structured; at least one of ModelExchange and CoSimulation, each with a
 *    modelIdentifier that is a C identifier; numberOfEventIndicators (if given) an integer >= 0;
 *    the DefaultExperiment's startTime < stopTime, tolerance > 0, stepSize > 0.
 *  - every ScalarVariable has a name (unique), a valueReference, exactly one type element;
 *    value references unique per base type (Real; Integer and Enumeration; Boolean; String) —
 *    the standard allows aliases, ours: none; at most one independent variable.
 *  - causality and variability: a combination of the table of section 2.2.7 (constant: output,
 *    local; fixed and tunable: parameter, calculatedParameter, local; discrete: input, output,
 *    local; continuous: input, output, local, independent) and continuous only for Real;
 *    independent is Real.
 *  - initial: parameter exact; calculatedParameter and local fixed/tunable calculated or
 *    approx; input and independent none; output and local discrete/continuous calculated, exact
 *    or approx; constant exact.
 *  - start: present for inputs, parameters and initial exact or approx (so constants); absent
 *    for initial calculated and for the independent variable; readable as its type (Real a
 *    number, Integer an integer, Boolean true/false/1/0, Enumeration an item's value).
 *  - units: every unit of a Real variable or Real SimpleType is defined in UnitDefinitions;
 *    every declaredType names a SimpleType of the same type element; an Enumeration variable
 *    has one.
 *  - derivative: a 1-based index of a Real, continuous variable (the state), on a Real
 *    continuous variable; no state has two derivatives.
 *  - ModelStructure: every index and dependency is in 1..nvars, no Unknown listed twice in
 *    one list, dependenciesKind (if given) as long as dependencies; Outputs lists exactly the
 *    causality="output" variables; Derivatives exactly the variables with a derivative
 *    attribute; InitialUnknowns exactly the outputs with initial approx or calculated, the
 *    calculatedParameters, and the states and derivatives with initial approx or calculated;
 *    the dependencies of Outputs and Derivatives are knowns of the continuous-time mode
 *    (inputs, states, the independent variable); those of InitialUnknowns knowns of the
 *    initialization mode (inputs, the independent variable, variables with initial exact). */
#include "fmi_import.h"
#include "fmi_common.h"

#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

/* ---- small helpers (the rest in fmi_common.c) ----------------------------------------- */

static int bool_attr(xmlNode *n, const char *name)
{
    char *s = fmi_xml_attr(n, name);
    int b = fmi_read_bool(s);
    free(s);
    return b == 1;
}

static int double_attr(xmlNode *n, const char *name, double *out)
{
    char *s = fmi_xml_attr(n, name);
    int rc = s ? fmi_read_double(s, out) : -1;
    free(s);
    return rc == 0;
}

const char *fmu_type_name(fmu_type t)
{
    static const char *const names[] = {"Real", "Integer", "Boolean", "String", "Enumeration"};
    return t < FMU_NTYPES ? names[t] : "(none)";
}

static fmu_type type_of(const xmlNode *n)
{
    for (int t = 0; t < FMU_NTYPES; t++)
        if (fmi_xml_is(n, fmu_type_name((fmu_type)t)))
            return (fmu_type)t;
    return FMU_NTYPES;
}

static const char *const causality_names[] = {"parameter", "calculatedParameter", "input", "output",
                                              "local",     "independent"};
static const char *const variability_names[] = {"constant", "fixed", "tunable", "discrete",
                                                "continuous"};
static const char *const initial_names[] = {"(none)", "exact", "approx", "calculated", "(bad)"};

/* ---- modelDescription.xml --------------------------------------------------------------- */

static void parse_kind(xmlNode *n, fmu_kind *k, int cs)
{
    k->present = 1;
    k->model_identifier = fmi_xml_attr(n, "modelIdentifier");
    k->can_get_and_set_fmu_state = bool_attr(n, "canGetAndSetFMUstate");
    k->can_serialize_fmu_state = bool_attr(n, "canSerializeFMUstate");
    k->provides_directional_derivative = bool_attr(n, "providesDirectionalDerivative");
    k->needs_execution_tool = bool_attr(n, "needsExecutionTool");
    if (cs)
        k->can_handle_variable_communication_step_size =
            bool_attr(n, "canHandleVariableCommunicationStepSize");
}

static int parse_units(xmlNode *n, fmu_md *md)
{
    size_t cnt = fmi_xml_count(n, "Unit");
    md->units = calloc(cnt ? cnt : 1, sizeof *md->units);
    if (!md->units)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next)
        if (fmi_xml_is(c, "Unit"))
            md->units[md->nunits++] = fmi_xml_attr(c, "name");
    return 0;
}

static int parse_types(xmlNode *n, fmu_md *md)
{
    size_t cnt = fmi_xml_count(n, "SimpleType");
    md->types = calloc(cnt ? cnt : 1, sizeof *md->types);
    if (!md->types)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (!fmi_xml_is(c, "SimpleType"))
            continue;
        fmu_simple_type *st = &md->types[md->ntypes++];
        st->name = fmi_xml_attr(c, "name");
        st->type = FMU_NTYPES;
        for (xmlNode *e = c->children; e; e = e->next) {
            fmu_type t = type_of(e);
            if (t == FMU_NTYPES)
                continue;
            st->type = t;
            if (t == FMU_REAL)
                st->unit = fmi_xml_attr(e, "unit");
            if (t == FMU_ENUMERATION) {
                size_t ni = fmi_xml_count(e, "Item");
                st->items = calloc(ni ? ni : 1, sizeof *st->items);
                if (!st->items)
                    return -1;
                for (xmlNode *it = e->children; it; it = it->next) {
                    if (!fmi_xml_is(it, "Item"))
                        continue;
                    fmu_enum_item *item = &st->items[st->nitems++];
                    item->name = fmi_xml_attr(it, "name");
                    item->description = fmi_xml_attr(it, "description");
                    char *v = fmi_xml_attr(it, "value");
                    if (fmi_read_ll(v, &item->value))
                        item->value = LLONG_MIN; /* the checker reports it */
                    free(v);
                }
            }
        }
    }
    return 0;
}

static int parse_variables(xmlNode *n, fmu_md *md, char *err, size_t errsize)
{
    size_t cnt = fmi_xml_count(n, "ScalarVariable");
    md->vars = calloc(cnt ? cnt : 1, sizeof *md->vars);
    if (!md->vars)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (!fmi_xml_is(c, "ScalarVariable"))
            continue;
        fmu_var *v = &md->vars[md->nvars++];
        v->name = fmi_xml_attr(c, "name");
        v->description = fmi_xml_attr(c, "description");
        char *s = fmi_xml_attr(c, "valueReference");
        long long vr;
        if (s && !fmi_read_ll(s, &vr) && vr >= 0 && vr <= (long long)0xffffffffu) {
            v->vr = (fmi2ValueReference)vr;
            v->has_vr = 1;
        }
        free(s);
        s = fmi_xml_attr(c, "causality");
        v->causality =
            (fmu_causality)fmi_lookup(s, causality_names, 6, FMU_LOCAL, FMU_CAUSALITY_BAD);
        free(s);
        s = fmi_xml_attr(c, "variability");
        v->variability = (fmu_variability)fmi_lookup(s, variability_names, 5, FMU_CONTINUOUS,
                                                     FMU_VARIABILITY_BAD);
        free(s);
        s = fmi_xml_attr(c, "initial");
        v->initial = (fmu_initial)fmi_lookup(s, initial_names + 1, 3, -1, FMU_INITIAL_BAD - 1) + 1;
        free(s);
        v->type = FMU_NTYPES;
        int ntype = 0;
        for (xmlNode *e = c->children; e; e = e->next) {
            fmu_type t = type_of(e);
            if (t == FMU_NTYPES)
                continue;
            if (ntype++) {
                fmi_seterr(err, errsize, "variable %s: more than one type element",
                           v->name ? v->name : "?");
                return -1;
            }
            v->type = t;
            v->start = fmi_xml_attr(e, "start");
            v->declared_type = fmi_xml_attr(e, "declaredType");
            if (t == FMU_REAL) {
                v->unit = fmi_xml_attr(e, "unit");
                char *d = fmi_xml_attr(e, "derivative");
                long long di;
                if (d)
                    v->derivative =
                        (!fmi_read_ll(d, &di) && di > 0 && di <= INT_MAX) ? (int)di : -1;
                free(d);
            }
            if (v->start) {
                if (t == FMU_BOOLEAN)
                    v->start_real = fmi_read_bool(v->start) == 1;
                else if (t != FMU_STRING && fmi_read_double(v->start, &v->start_real))
                    v->start_real = NAN;
            }
        }
    }
    return 0;
}

/* "1 2 3" into a malloc'd array; unreadable entries become 0. */
static int parse_index_list(const char *s, int **out, size_t *n)
{
    size_t cap = 8, k = 0;
    int *a = malloc(cap * sizeof *a);
    if (!a)
        return -1;
    const char *p = s;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r')
            p++;
        if (!*p)
            break;
        char *end;
        errno = 0;
        long v = strtol(p, &end, 10);
        int bad = end == p || errno || v <= 0 || v > INT_MAX
                  || (*end && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r');
        if (bad) /* skip the token */
            for (end = (char *)p; *end && *end != ' ' && *end != '\t' && *end != '\n'; end++)
                ;
        if (k == cap) {
            int *b = realloc(a, 2 * cap * sizeof *a);
            if (!b) {
                free(a);
                return -1;
            }
            a = b;
            cap *= 2;
        }
        a[k++] = bad ? 0 : (int)v;
        p = end;
    }
    *out = a;
    *n = k;
    return 0;
}

static size_t count_words(const char *s)
{
    size_t n = 0;
    int in = 0;
    for (; *s; s++) {
        int sp = *s == ' ' || *s == '\t' || *s == '\n' || *s == '\r';
        if (!sp && !in)
            n++;
        in = !sp;
    }
    return n;
}

static int parse_unknowns(xmlNode *n, fmu_unknown **list, size_t *count)
{
    size_t cnt = fmi_xml_count(n, "Unknown");
    *list = calloc(cnt ? cnt : 1, sizeof **list);
    if (!*list)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (!fmi_xml_is(c, "Unknown"))
            continue;
        fmu_unknown *u = &(*list)[(*count)++];
        char *s = fmi_xml_attr(c, "index");
        long long idx;
        u->index = (s && !fmi_read_ll(s, &idx) && idx > 0 && idx <= INT_MAX) ? (int)idx : 0;
        free(s);
        s = fmi_xml_attr(c, "dependencies");
        if (s) {
            u->deps_given = 1;
            if (parse_index_list(s, &u->deps, &u->ndeps)) {
                free(s);
                return -1;
            }
        }
        free(s);
        s = fmi_xml_attr(c, "dependenciesKind");
        if (s) {
            u->kinds_given = 1;
            u->nkinds = count_words(s);
        }
        free(s);
    }
    return 0;
}

static int parse_structure(xmlNode *n, fmu_md *md)
{
    for (xmlNode *c = n->children; c; c = c->next) {
        int rc = 0;
        if (fmi_xml_is(c, "Outputs"))
            rc = parse_unknowns(c, &md->outputs, &md->noutputs);
        else if (fmi_xml_is(c, "Derivatives"))
            rc = parse_unknowns(c, &md->derivatives, &md->nderivatives);
        else if (fmi_xml_is(c, "InitialUnknowns"))
            rc = parse_unknowns(c, &md->initial_unknowns, &md->ninitial_unknowns);
        if (rc)
            return rc;
    }
    return 0;
}

static int parse_doc(xmlDoc *doc, fmu_md *md, char *err, size_t errsize)
{
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!root || !fmi_xml_is(root, "fmiModelDescription")) {
        fmi_seterr(err, errsize, "the root element is not fmiModelDescription");
        return -1;
    }
    md->fmi_version = fmi_xml_attr(root, "fmiVersion");
    md->model_name = fmi_xml_attr(root, "modelName");
    md->guid = fmi_xml_attr(root, "guid");
    md->variable_naming_convention = fmi_xml_attr(root, "variableNamingConvention");
    md->number_of_event_indicators_text = fmi_xml_attr(root, "numberOfEventIndicators");
    long long nei;
    if (md->number_of_event_indicators_text
        && !fmi_read_ll(md->number_of_event_indicators_text, &nei) && nei >= 0 && nei <= INT_MAX)
        md->number_of_event_indicators = (int)nei;
    int seen_vars = 0;
    for (xmlNode *c = root->children; c; c = c->next) {
        int rc = 0;
        if (fmi_xml_is(c, "ModelExchange"))
            parse_kind(c, &md->me, 0);
        else if (fmi_xml_is(c, "CoSimulation"))
            parse_kind(c, &md->cs, 1);
        else if (fmi_xml_is(c, "UnitDefinitions"))
            rc = parse_units(c, md);
        else if (fmi_xml_is(c, "TypeDefinitions"))
            rc = parse_types(c, md);
        else if (fmi_xml_is(c, "DefaultExperiment")) {
            md->has_default_experiment = 1;
            md->de_has_start = double_attr(c, "startTime", &md->de_start);
            md->de_has_stop = double_attr(c, "stopTime", &md->de_stop);
            md->de_has_tolerance = double_attr(c, "tolerance", &md->de_tolerance);
            md->de_has_step = double_attr(c, "stepSize", &md->de_step);
        } else if (fmi_xml_is(c, "ModelVariables")) {
            seen_vars = 1;
            rc = parse_variables(c, md, err, errsize);
            if (rc && err && !*err)
                fmi_seterr(err, errsize, "out of memory");
        } else if (fmi_xml_is(c, "ModelStructure"))
            rc = parse_structure(c, md);
        if (rc) {
            if (err && !*err)
                fmi_seterr(err, errsize, "out of memory reading the description");
            return -1;
        }
    }
    if (!seen_vars) {
        fmi_seterr(err, errsize, "no ModelVariables element");
        return -1;
    }
    return 0;
}

/* The document (NULL: fmi_xml_read said why) into *md; it is freed. */
static int parse_common(xmlDoc *doc, fmu_md *md, char *err, size_t errsize)
{
    memset(md, 0, sizeof *md);
    if (!doc)
        return -1;
    int rc = parse_doc(doc, md, err, errsize);
    xmlFreeDoc(doc);
    if (rc)
        fmu_md_free(md);
    return rc;
}

int fmu_md_parse_file(const char *path, fmu_md *md, char *err, size_t errsize)
{
    return parse_common(fmi_xml_read(path, NULL, 0, err, errsize), md, err, errsize);
}

int fmu_md_parse_memory(const char *xml, size_t len, fmu_md *md, char *err, size_t errsize)
{
    return parse_common(fmi_xml_read(NULL, xml, len, err, errsize), md, err, errsize);
}

static void free_unknowns(fmu_unknown *u, size_t n)
{
    for (size_t i = 0; u && i < n; i++)
        free(u[i].deps);
    free(u);
}

void fmu_md_free(fmu_md *md)
{
    if (!md)
        return;
    free(md->fmi_version);
    free(md->model_name);
    free(md->guid);
    free(md->variable_naming_convention);
    free(md->number_of_event_indicators_text);
    free(md->me.model_identifier);
    free(md->cs.model_identifier);
    for (size_t i = 0; i < md->nunits; i++)
        free(md->units[i]);
    free(md->units);
    for (size_t i = 0; i < md->ntypes; i++) {
        fmu_simple_type *t = &md->types[i];
        free(t->name);
        free(t->unit);
        for (size_t k = 0; k < t->nitems; k++) {
            free(t->items[k].name);
            free(t->items[k].description);
        }
        free(t->items);
    }
    free(md->types);
    for (size_t i = 0; i < md->nvars; i++) {
        fmu_var *v = &md->vars[i];
        free(v->name);
        free(v->description);
        free(v->start);
        free(v->unit);
        free(v->declared_type);
    }
    free(md->vars);
    free_unknowns(md->outputs, md->noutputs);
    free_unknowns(md->derivatives, md->nderivatives);
    free_unknowns(md->initial_unknowns, md->ninitial_unknowns);
    memset(md, 0, sizeof *md);
}

/* ---- the rules ------------------------------------------------------------------------- */

fmu_initial fmu_initial_effective(const fmu_var *v)
{
    if (v->initial != FMU_INITIAL_NONE)
        return v->initial;
    switch (v->causality) {
    case FMU_PARAMETER:
        return FMU_EXACT;
    case FMU_CALCULATED_PARAMETER:
        return FMU_CALCULATED;
    case FMU_INPUT:
    case FMU_INDEPENDENT:
        return FMU_INITIAL_NONE;
    case FMU_OUTPUT:
    case FMU_LOCAL:
        if (v->variability == FMU_CONSTANT)
            return FMU_EXACT;
        return FMU_CALCULATED;
    default:
        return FMU_INITIAL_NONE;
    }
}

static const char *vname(const fmu_md *md, size_t i)
{
    return md->vars[i].name ? md->vars[i].name : "(unnamed)";
}

static const fmu_simple_type *find_type(const fmu_md *md, const char *name)
{
    for (size_t i = 0; name && i < md->ntypes; i++)
        if (md->types[i].name && !strcmp(md->types[i].name, name))
            return &md->types[i];
    return NULL;
}

static int unit_defined(const fmu_md *md, const char *u)
{
    for (size_t i = 0; i < md->nunits; i++)
        if (md->units[i] && !strcmp(md->units[i], u))
            return 1;
    return 0;
}

/* Is the combination allowed (section 2.2.7's table)? */
static int combination_allowed(fmu_causality c, fmu_variability v)
{
    switch (v) {
    case FMU_CONSTANT:
        return c == FMU_OUTPUT || c == FMU_LOCAL;
    case FMU_FIXED:
    case FMU_TUNABLE:
        return c == FMU_PARAMETER || c == FMU_CALCULATED_PARAMETER || c == FMU_LOCAL;
    case FMU_DISCRETE:
        return c == FMU_INPUT || c == FMU_OUTPUT || c == FMU_LOCAL;
    case FMU_CONTINUOUS:
        return c == FMU_INPUT || c == FMU_OUTPUT || c == FMU_LOCAL || c == FMU_INDEPENDENT;
    default:
        return 0;
    }
}

/* Is `initial` (as written; FMU_INITIAL_NONE = absent) allowed for the combination? */
static int initial_allowed(fmu_causality c, fmu_variability v, fmu_initial i)
{
    if (i == FMU_INITIAL_NONE)
        return 1; /* the default applies; every allowed combination has one or needs none */
    if (v == FMU_CONSTANT)
        return i == FMU_EXACT;
    switch (c) {
    case FMU_PARAMETER:
        return i == FMU_EXACT;
    case FMU_CALCULATED_PARAMETER:
        return i == FMU_CALCULATED || i == FMU_APPROX;
    case FMU_LOCAL:
        if (v == FMU_FIXED || v == FMU_TUNABLE)
            return i == FMU_CALCULATED || i == FMU_APPROX;
        return i == FMU_CALCULATED || i == FMU_EXACT || i == FMU_APPROX;
    case FMU_OUTPUT:
        return i == FMU_CALCULATED || i == FMU_EXACT || i == FMU_APPROX;
    case FMU_INPUT:
    case FMU_INDEPENDENT:
    default:
        return 0;
    }
}

static int base_group(fmu_type t)
{
    return t == FMU_ENUMERATION ? FMU_INTEGER : (int)t;
}

static void check_header(const fmu_md *md, fmi_findings *r)
{
    if (!md->fmi_version || strcmp(md->fmi_version, "2.0"))
        fmi_problem(r, "fmiVersion is \"%s\", not \"2.0\"", md->fmi_version ? md->fmi_version : "");
    if (!md->model_name || !*md->model_name)
        fmi_problem(r, "no modelName");
    if (!md->guid || !*md->guid)
        fmi_problem(r, "no guid");
    const char *nc = md->variable_naming_convention;
    if (nc && strcmp(nc, "flat") && strcmp(nc, "structured"))
        fmi_problem(r, "variableNamingConvention \"%s\" is neither flat nor structured", nc);
    if (!md->me.present && !md->cs.present)
        fmi_problem(r, "neither ModelExchange nor CoSimulation");
    if (md->me.present && !fmi_c_identifier(md->me.model_identifier))
        fmi_problem(r, "ModelExchange modelIdentifier \"%s\" is not a C identifier",
                    md->me.model_identifier ? md->me.model_identifier : "");
    if (md->cs.present && !fmi_c_identifier(md->cs.model_identifier))
        fmi_problem(r, "CoSimulation modelIdentifier \"%s\" is not a C identifier",
                    md->cs.model_identifier ? md->cs.model_identifier : "");
    const char *ne = md->number_of_event_indicators_text;
    long long n;
    if (ne && (fmi_read_ll(ne, &n) || n < 0 || strchr(ne, '.') || strchr(ne, 'e')))
        fmi_problem(r, "numberOfEventIndicators \"%s\" is not an integer >= 0", ne);
    if (md->de_has_start && md->de_has_stop && !(md->de_start < md->de_stop))
        fmi_problem(r, "DefaultExperiment startTime %g not below stopTime %g", md->de_start,
                    md->de_stop);
    if (md->de_has_tolerance && !(md->de_tolerance > 0))
        fmi_problem(r, "DefaultExperiment tolerance %g not positive", md->de_tolerance);
    if (md->de_has_step && !(md->de_step > 0))
        fmi_problem(r, "DefaultExperiment stepSize %g not positive", md->de_step);
}

static void check_types(const fmu_md *md, fmi_findings *r)
{
    for (size_t i = 0; i < md->ntypes; i++) {
        const fmu_simple_type *t = &md->types[i];
        if (!t->name || !*t->name)
            fmi_problem(r, "SimpleType %zu has no name", i + 1);
        for (size_t k = 0; k < i; k++)
            if (t->name && md->types[k].name && !strcmp(t->name, md->types[k].name))
                fmi_problem(r, "SimpleType %s defined twice", t->name);
        if (t->type == FMU_NTYPES)
            fmi_problem(r, "SimpleType %s has no type element", t->name ? t->name : "?");
        if (t->type == FMU_REAL && t->unit && !unit_defined(md, t->unit))
            fmi_problem(r, "SimpleType %s: unit \"%s\" not in UnitDefinitions", t->name, t->unit);
        if (t->type == FMU_ENUMERATION) {
            if (!t->nitems)
                fmi_problem(r, "Enumeration %s has no Item", t->name);
            for (size_t k = 0; k < t->nitems; k++) {
                if (!t->items[k].name || t->items[k].value == LLONG_MIN)
                    fmi_problem(r, "Enumeration %s: item %zu without a name or an integer value",
                                t->name, k + 1);
                for (size_t j = 0; j < k; j++)
                    if (t->items[j].value == t->items[k].value
                        || (t->items[j].name && t->items[k].name
                            && !strcmp(t->items[j].name, t->items[k].name)))
                        fmi_problem(r, "Enumeration %s: items %zu and %zu share a name or a value",
                                    t->name, j + 1, k + 1);
            }
        }
    }
}

static void check_start(const fmu_md *md, size_t i, fmi_findings *r)
{
    const fmu_var *v = &md->vars[i];
    fmu_initial ini = fmu_initial_effective(v);
    int need = v->causality == FMU_INPUT || v->causality == FMU_PARAMETER || ini == FMU_EXACT
               || ini == FMU_APPROX;
    int forbid = ini == FMU_CALCULATED || v->causality == FMU_INDEPENDENT;
    if (need && !v->start)
        fmi_problem(r, "%s (%s, initial %s) has no start", vname(md, i),
                    causality_names[v->causality], initial_names[ini]);
    if (forbid && v->start)
        fmi_problem(r, "%s (%s, initial %s) must not have a start", vname(md, i),
                    v->causality < FMU_CAUSALITY_BAD ? causality_names[v->causality] : "?",
                    initial_names[ini]);
    if (!v->start)
        return;
    double d;
    long long ll;
    switch (v->type) {
    case FMU_REAL:
        if (fmi_read_double(v->start, &d))
            fmi_problem(r, "%s: start \"%s\" is not a number", vname(md, i), v->start);
        break;
    case FMU_INTEGER:
        if (fmi_read_ll(v->start, &ll))
            fmi_problem(r, "%s: start \"%s\" is not an integer", vname(md, i), v->start);
        break;
    case FMU_BOOLEAN:
        if (fmi_read_bool(v->start) < 0)
            fmi_problem(r, "%s: start \"%s\" is not a boolean", vname(md, i), v->start);
        break;
    case FMU_ENUMERATION: {
        const fmu_simple_type *t = find_type(md, v->declared_type);
        int found = 0;
        if (!fmi_read_ll(v->start, &ll) && t)
            for (size_t k = 0; k < t->nitems; k++)
                found |= t->items[k].value == ll;
        if (!found)
            fmi_problem(r, "%s: start \"%s\" is not a value of enumeration %s", vname(md, i),
                        v->start, v->declared_type ? v->declared_type : "?");
        break;
    }
    default:
        break;
    }
}

static void check_variables(const fmu_md *md, fmi_findings *r)
{
    size_t nindep = 0;
    for (size_t i = 0; i < md->nvars; i++) {
        const fmu_var *v = &md->vars[i];
        if (!v->name || !*v->name)
            fmi_problem(r, "variable %zu has no name", i + 1);
        for (size_t k = 0; k < i; k++)
            if (v->name && md->vars[k].name && !strcmp(v->name, md->vars[k].name)) {
                fmi_problem(r, "name %s used by variables %zu and %zu", v->name, k + 1, i + 1);
                break;
            }
        if (!v->has_vr)
            fmi_problem(r, "%s has no valueReference", vname(md, i));
        if (v->type == FMU_NTYPES) {
            fmi_problem(r, "%s has no type element", vname(md, i));
            continue;
        }
        for (size_t k = 0; k < i && v->has_vr; k++) {
            const fmu_var *o = &md->vars[k];
            if (o->has_vr && o->type != FMU_NTYPES && o->vr == v->vr
                && base_group(o->type) == base_group(v->type)) {
                fmi_problem(r, "value reference %u of %s %s already used by %s", v->vr,
                            fmu_type_name(v->type), vname(md, i), vname(md, k));
                break;
            }
        }
        if (v->causality == FMU_CAUSALITY_BAD) {
            fmi_problem(r, "%s: unknown causality", vname(md, i));
            continue;
        }
        if (v->variability == FMU_VARIABILITY_BAD) {
            fmi_problem(r, "%s: unknown variability", vname(md, i));
            continue;
        }
        if (v->initial == FMU_INITIAL_BAD) {
            fmi_problem(r, "%s: unknown initial", vname(md, i));
            continue;
        }
        if (!combination_allowed(v->causality, v->variability))
            fmi_problem(r, "%s: causality %s with variability %s is not allowed", vname(md, i),
                        causality_names[v->causality], variability_names[v->variability]);
        else if (!initial_allowed(v->causality, v->variability, v->initial))
            fmi_problem(r, "%s: initial %s is not allowed for causality %s, variability %s",
                        vname(md, i), initial_names[v->initial], causality_names[v->causality],
                        variability_names[v->variability]);
        if (v->variability == FMU_CONTINUOUS && v->type != FMU_REAL)
            fmi_problem(r, "%s: a %s variable cannot be continuous", vname(md, i),
                        fmu_type_name(v->type));
        if (v->causality == FMU_INDEPENDENT) {
            nindep++;
            if (v->type != FMU_REAL)
                fmi_problem(r, "independent %s is not Real", vname(md, i));
        }
        check_start(md, i, r);
        if (v->unit && !unit_defined(md, v->unit))
            fmi_problem(r, "%s: unit \"%s\" not in UnitDefinitions", vname(md, i), v->unit);
        if (v->declared_type) {
            const fmu_simple_type *t = find_type(md, v->declared_type);
            if (!t)
                fmi_problem(r, "%s: declaredType \"%s\" not in TypeDefinitions", vname(md, i),
                            v->declared_type);
            else if (t->type != v->type)
                fmi_problem(r, "%s: a %s variable with declaredType %s of type %s", vname(md, i),
                            fmu_type_name(v->type), t->name, fmu_type_name(t->type));
        } else if (v->type == FMU_ENUMERATION)
            fmi_problem(r, "Enumeration %s has no declaredType", vname(md, i));
        if (v->derivative) {
            if (v->derivative < 0 || (size_t)v->derivative > md->nvars)
                fmi_problem(r, "%s: derivative index out of 1..%zu", vname(md, i), md->nvars);
            else {
                const fmu_var *s = &md->vars[v->derivative - 1];
                if (s->type != FMU_REAL || s->variability != FMU_CONTINUOUS)
                    fmi_problem(r, "%s: derivative of %s, which is not a continuous Real",
                                vname(md, i), vname(md, (size_t)v->derivative - 1));
                if (v->variability != FMU_CONTINUOUS)
                    fmi_problem(r, "derivative %s is not continuous", vname(md, i));
                for (size_t k = 0; k < i; k++)
                    if (md->vars[k].derivative == v->derivative)
                        fmi_problem(r, "%s and %s are both derivatives of %s", vname(md, k),
                                    vname(md, i), vname(md, (size_t)v->derivative - 1));
            }
        }
    }
    if (nindep > 1)
        fmi_problem(r, "%zu independent variables (at most one)", nindep);
}

/* Flags of the variables listed, 1-based indices checked; duplicates reported. */
static unsigned char *listed(const fmu_md *md, const fmu_unknown *u, size_t n, const char *what,
                             fmi_findings *r)
{
    unsigned char *in = calloc(md->nvars + 1, 1);
    if (!in)
        return NULL;
    for (size_t k = 0; k < n; k++) {
        int idx = u[k].index;
        if (idx < 1 || (size_t)idx > md->nvars) {
            fmi_problem(r, "%s: Unknown %zu has index %d, not in 1..%zu", what, k + 1, idx,
                        md->nvars);
            continue;
        }
        if (in[idx])
            fmi_problem(r, "%s: %s listed twice", what, vname(md, (size_t)idx - 1));
        in[idx] = 1;
        if (u[k].kinds_given && (!u[k].deps_given || u[k].nkinds != u[k].ndeps))
            fmi_problem(r, "%s: %s has %zu dependenciesKind for %zu dependencies", what,
                        vname(md, (size_t)idx - 1), u[k].nkinds, u[k].ndeps);
    }
    return in;
}

/* Every dependency in range and a known; initial: of the initialization mode. */
static void check_deps(const fmu_md *md, const fmu_unknown *u, size_t n, const char *what,
                       const unsigned char *state, int initial, fmi_findings *r)
{
    for (size_t k = 0; k < n; k++) {
        const char *un = (u[k].index >= 1 && (size_t)u[k].index <= md->nvars)
                             ? vname(md, (size_t)u[k].index - 1)
                             : "?";
        for (size_t j = 0; j < u[k].ndeps; j++) {
            int d = u[k].deps[j];
            if (d < 1 || (size_t)d > md->nvars) {
                fmi_problem(r, "%s: %s depends on index %d, not in 1..%zu", what, un, d, md->nvars);
                continue;
            }
            const fmu_var *v = &md->vars[d - 1];
            int known;
            if (initial)
                known = v->causality == FMU_INPUT || v->causality == FMU_INDEPENDENT
                        || fmu_initial_effective(v) == FMU_EXACT;
            else
                known = v->causality == FMU_INPUT || v->causality == FMU_INDEPENDENT || state[d];
            if (!known)
                fmi_problem(r, "%s: %s depends on %s, which is not a known%s", what, un,
                            vname(md, (size_t)d - 1), initial ? " of the initialization mode" : "");
        }
    }
}

static void check_structure(const fmu_md *md, fmi_findings *r)
{
    size_t n = md->nvars;
    unsigned char *state = calloc(n + 1, 1), *deriv = calloc(n + 1, 1);
    unsigned char *out = listed(md, md->outputs, md->noutputs, "Outputs", r);
    unsigned char *der = listed(md, md->derivatives, md->nderivatives, "Derivatives", r);
    unsigned char *ini =
        listed(md, md->initial_unknowns, md->ninitial_unknowns, "InitialUnknowns", r);
    if (!state || !deriv || !out || !der || !ini) {
        fmi_problem(r, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        int d = md->vars[i].derivative;
        if (d > 0 && (size_t)d <= n) {
            state[d] = 1;
            deriv[i + 1] = 1;
        }
    }
    for (size_t i = 1; i <= n; i++) {
        const fmu_var *v = &md->vars[i - 1];
        int is_out = v->causality == FMU_OUTPUT;
        if (is_out && !out[i])
            fmi_problem(r, "output %s is not in Outputs", v->name);
        if (!is_out && out[i])
            fmi_problem(r, "Outputs lists %s, which is not an output", v->name);
        if (deriv[i] && !der[i])
            fmi_problem(r, "%s has a derivative attribute but is not in Derivatives", v->name);
        if (!deriv[i] && der[i])
            fmi_problem(r, "Derivatives lists %s, which has no derivative attribute", v->name);
        fmu_initial e = fmu_initial_effective(v);
        int ac = e == FMU_APPROX || e == FMU_CALCULATED;
        int need = (is_out && ac) || v->causality == FMU_CALCULATED_PARAMETER
                   || ((state[i] || deriv[i]) && ac);
        if (need && !ini[i])
            fmi_problem(r, "InitialUnknowns lacks %s (%s, initial %s)", v->name,
                        v->causality < FMU_CAUSALITY_BAD ? causality_names[v->causality] : "?",
                        initial_names[e]);
        if (!need && ini[i])
            fmi_problem(r,
                        "InitialUnknowns lists %s, which is not an unknown of the initialization "
                        "mode (initial %s)",
                        v->name, initial_names[e]);
    }
    check_deps(md, md->outputs, md->noutputs, "Outputs", state, 0, r);
    check_deps(md, md->derivatives, md->nderivatives, "Derivatives", state, 0, r);
    check_deps(md, md->initial_unknowns, md->ninitial_unknowns, "InitialUnknowns", state, 1, r);
done:
    free(state);
    free(deriv);
    free(out);
    free(der);
    free(ini);
}

int fmu_md_check(const fmu_md *md, char *err, size_t errsize)
{
    fmi_findings r = {err, errsize, 0, 0};
    if (err && errsize)
        err[0] = '\0';
    check_header(md, &r);
    check_types(md, &r);
    check_variables(md, &r);
    check_structure(md, &r);
    return r.count ? -1 : 0;
}

/* ---- the FMU ---------------------------------------------------------------------------- */

void fmu_close(fmu_t *fmu)
{
    if (!fmu)
        return;
    if (fmu->library)
        dlclose(fmu->library);
    fmu_md_free(&fmu->md);
    fmi_remove_tree(fmu->dir);
    free(fmu->dir);
    free(fmu->resource_uri);
    free(fmu->library_path);
    free(fmu);
}

static int lookup_functions(fmu_t *fmu, char *err, size_t errsize)
{
    char missing[1024] = "";
    size_t len = 0;
    void *sym;
#define FMU_LOOKUP_(n)                                                                             \
    sym = dlsym(fmu->library, "fmi2" #n);                                                          \
    memcpy(&fmu->fn.n, &sym, sizeof sym);                                                          \
    if (!sym && want && len + 40 < sizeof missing)                                                 \
        len += (size_t)snprintf(missing + len, sizeof missing - len, " fmi2" #n);
    int want = 1;
    FMU_FUNCTIONS(FMU_LOOKUP_)
    want = fmu->md.me.present;
    FMU_ME_FUNCTIONS(FMU_LOOKUP_)
    want = fmu->md.cs.present;
    FMU_CS_FUNCTIONS(FMU_LOOKUP_)
#undef FMU_LOOKUP_
    if (len) {
        fmi_seterr(err, errsize, "%s lacks:%s", fmu->library_path, missing);
        return -1;
    }
    return 0;
}

int fmu_open(const char *fmu_path, fmu_t **out, char *err, size_t errsize)
{
    *out = NULL;
    if (err && errsize)
        err[0] = '\0';
    fmu_t *fmu = calloc(1, sizeof *fmu);
    if (!fmu) {
        fmi_seterr(err, errsize, "%s: out of memory", fmu_path);
        return -1;
    }
    if (fmi_unpack_temp(fmu_path, "shimmy_fmu", &fmu->dir, err, errsize))
        goto fail;
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/modelDescription.xml", fmu->dir);
    char perr[512];
    if (fmu_md_parse_file(path, &fmu->md, perr, sizeof perr)) {
        fmi_seterr(err, errsize, "%s: %s", fmu_path, perr);
        goto fail;
    }
    const char *id = fmu->md.cs.present   ? fmu->md.cs.model_identifier
                     : fmu->md.me.present ? fmu->md.me.model_identifier
                                          : NULL;
    if (!id || !fmi_c_identifier(id)) {
        fmi_seterr(err, errsize, "%s: no usable modelIdentifier", fmu_path);
        goto fail;
    }
    if (fmu->md.me.present && fmu->md.cs.present
        && (!fmu->md.me.model_identifier || strcmp(fmu->md.me.model_identifier, id))) {
        fmi_seterr(err, errsize,
                   "%s: ModelExchange and CoSimulation name different binaries "
                   "(not supported by this importer)",
                   fmu_path);
        goto fail;
    }
    size_t n = 3 * strlen(fmu->dir) + strlen(id) + 64;
    fmu->library_path = malloc(n);
    fmu->resource_uri = malloc(n);
    if (!fmu->library_path || !fmu->resource_uri)
        goto fail;
    snprintf(fmu->library_path, n, "%s/binaries/linux64/%s.so", fmu->dir, id);
    if (fmu_file_uri(fmu->dir, "/resources", fmu->resource_uri, n) != 0)
        goto fail;
    fmu->library = fmi_dlopen(fmu->library_path, err, errsize);
    if (!fmu->library)
        goto fail;
    if (lookup_functions(fmu, err, errsize))
        goto fail;
    *out = fmu;
    return 0;
fail:
    if (err && errsize && !err[0])
        fmi_seterr(err, errsize, "%s: out of memory", fmu_path);
    fmu_close(fmu);
    return -1;
}

int fmu_file_uri(const char *dir, const char *tail, char *out, size_t size)
{
    static const char hex[] = "0123456789ABCDEF";
    size_t n = 0;
    const char *parts[2] = {dir, tail ? tail : ""};
    if (size < 8)
        return -1;
    memcpy(out, "file://", 7);
    n = 7;
    for (int k = 0; k < 2; k++)
        for (const unsigned char *p = (const unsigned char *)parts[k]; *p; p++) {
            int plain = (*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z')
                        || (*p >= '0' && *p <= '9') || strchr("-._~/", *p);
            if (n + (plain ? 1 : 3) + 1 > size)
                return -1;
            if (plain)
                out[n++] = (char)*p;
            else {
                out[n++] = '%';
                out[n++] = hex[*p >> 4];
                out[n++] = hex[*p & 15];
            }
        }
    out[n] = '\0';
    return 0;
}

int fmu_check_description(const fmu_t *fmu, char *err, size_t errsize)
{
    return fmu_md_check(&fmu->md, err, errsize);
}

int fmu_var_index(const fmu_t *fmu, const char *name)
{
    for (size_t i = 0; i < fmu->md.nvars; i++)
        if (fmu->md.vars[i].name && !strcmp(fmu->md.vars[i].name, name))
            return (int)i;
    return -1;
}

const fmu_var *fmu_var_by_name(const fmu_t *fmu, const char *name)
{
    int i = fmu_var_index(fmu, name);
    return i < 0 ? NULL : &fmu->md.vars[i];
}

fmi2ValueReference fmu_vr(const fmu_t *fmu, const char *name)
{
    const fmu_var *v = fmu_var_by_name(fmu, name);
    return v && v->has_vr ? v->vr : FMU_NO_VR;
}

/* ---- callbacks -------------------------------------------------------------------------- */

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    fmu_log *log = env;
    char text[1024];
    va_list ap;
    va_start(ap, message);
    if (message)
        vsnprintf(text, sizeof text, message, ap);
    else
        snprintf(text, sizeof text, "(null message)");
    va_end(ap);
    if (!log)
        return;
    fmi_log_note(log, status, status == fmi2Error || status == fmi2Fatal, category, text);
    if (log->echo)
        fprintf(stderr, "  [fmu %s %d %s] %s\n", instance ? instance : "?", (int)status,
                category ? category : "", text);
}

static void *alloc_mem(size_t nobj, size_t size)
{
    return calloc(nobj ? nobj : 1, size ? size : 1);
}

fmi2CallbackFunctions fmu_callbacks(fmu_log *log)
{
    fmi2CallbackFunctions cb = {logger, alloc_mem, free, NULL, log};
    return cb;
}

void fmu_log_reset(fmu_log *log)
{
    fmi_log_reset(log);
}

fmi2Component fmu_instantiate(const fmu_t *fmu, fmi2Type kind, const char *name,
                              const fmi2CallbackFunctions *cb)
{
    return fmu->fn.Instantiate(name, kind, fmu->md.guid, fmu->resource_uri, cb, fmi2False,
                               fmi2True);
}
