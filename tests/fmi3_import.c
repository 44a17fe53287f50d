/* The project's own FMI 3.0 importer (tests/fmi3_import.h): unzip, modelDescription.xml,
 * dlopen, and the FMI 3.0 standard's rules for a model description.
 *
 * The rules fmu3_md_check applies (FMI 3.0, section 2.4 "FMI Description Schema"; "must" of the
 * standard unless marked "ours", a stricter rule of this project):
 *  - fmiVersion 3.MINOR[.PATCH][-suffix]; modelName and instantiationToken present and not
 *    empty; variableNamingConvention flat or structured; ours: no FMI 2.0 attributes (guid,
 *    numberOfEventIndicators) on the root.
 *  - at least one of ModelExchange, CoSimulation, ScheduledExecution, each with a
 *    modelIdentifier that is a C identifier; capability flags are xs:boolean;
 *    canSerializeFMUState only with canGetAndSetFMUState.
 *  - the DefaultExperiment's startTime < stopTime, tolerance > 0, stepSize > 0.
 *  - units and type definitions have unique, non-empty names; a float type's unit is defined;
 *    an EnumerationType has items with names and integer values, none twice; log categories
 *    have unique, non-empty names.
 *  - ModelVariables holds only variable elements (Float32 ... Clock); every variable has a
 *    name, unique among variables and their aliases; with variableNamingConvention
 *    "structured", the name follows the standard's grammar (identifiers with "." and "[i]",
 *    'quoted' names, der(name[, n])); a valueReference, unique for all variables of the FMU
 *    (not only per type as in FMI 2.0); exactly one independent variable, a float without
 *    start or initial.
 *  - causality and variability: a combination of the standard's table (constant: output,
 *    local; fixed and tunable: structuralParameter, parameter, calculatedParameter, local;
 *    discrete: input, output, local; continuous: input, output, local, independent);
 *    continuous only for Float32/Float64; a Clock input, output or local and discrete.
 *  - initial: structuralParameter and parameter exact; calculatedParameter and local
 *    fixed/tunable calculated or approx; input exact; output and local discrete/continuous
 *    calculated, exact or approx; constant exact; independent none.
 *  - start: present for inputs, parameters, structural parameters, constants and initial exact
 *    or approx (Clocks excepted); absent for initial calculated and the independent variable; for
 *    String and Binary as <Start value=.../> children, never an attribute; readable as its
 *    type (floats a number, integer types an integer in their range, Boolean an xs:boolean,
 *    Enumeration an item's value of its type, Binary hexadecimal).
 *  - unit: defined in UnitDefinitions; declaredType: a type definition of the variable's own
 *    kind (Float64 -> Float64Type); an Enumeration has one.
 *  - derivative: only on Float32/Float64, a value reference of an existing continuous float
 *    variable; the derivative itself continuous.
 *  - ModelStructure: only Output, ContinuousStateDerivative, ClockedState, InitialUnknown and
 *    EventIndicator, in this order; every valueReference and dependency names a variable, no
 *    element twice in one list, dependenciesKind (if given) needs dependencies of the same
 *    length and words of the standard (InitialUnknown: dependent and constant only);
 *    Output lists exactly the causality="output" variables; a ContinuousStateDerivative has a
 *    derivative attribute, is a continuous float, and its state (the variable its derivative
 *    names) a continuous float with causality local or output, no state twice; ours: every
 *    variable with a derivative attribute is a ContinuousStateDerivative; an EventIndicator is
 *    a continuous float with causality local or output; a ClockedState is discrete, clocked,
 *    has previous and is no Clock; InitialUnknown lists exactly the outputs with initial approx
 *    or calculated (not clocked), the calculatedParameters, and the states and state
 *    derivatives with initial approx or calculated; the dependencies of Output and
 *    ContinuousStateDerivative are knowns of Event/Continuous-Time Mode (inputs, continuous and
 *    clocked states, parameters, the independent variable), those of InitialUnknown knowns of
 *    Initialization Mode (inputs, variables with initial exact, the independent variable). */
#include "fmi3_import.h"
#include "fmi_common.h"

#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

/* ---- strings, numbers -------------------------------------------------------------------- */

static int read_vr(const char *s, fmi3ValueReference *out)
{
    unsigned long long v;
    if (fmi_read_ull(s, &v) || v > 0xffffffffull)
        return -1;
    *out = (fmi3ValueReference)v;
    return 0;
}

/* ---- the structured naming convention ---------------------------------------------------- */

static int nondigit(char c)
{
    return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static int digit(char c)
{
    return c >= '0' && c <= '9';
}

/* B-name: nondigit {digit | nondigit} | Q-name ('...' with \-escapes). The end, or NULL. */
static const char *scan_bname(const char *p)
{
    if (nondigit(*p)) {
        while (nondigit(*p) || digit(*p))
            p++;
        return p;
    }
    if (*p != '\'')
        return NULL;
    p++;
    if (*p == '\'')
        return NULL; /* at least one q-char */
    while (*p && *p != '\'') {
        if (*p == '\\' && !*++p)
            return NULL;
        p++;
    }
    return *p == '\'' ? p + 1 : NULL;
}

/* "[" unsignedInteger {"," unsignedInteger} "]" */
static const char *scan_indices(const char *p)
{
    if (*p++ != '[')
        return NULL;
    for (;;) {
        while (*p == ' ')
            p++;
        if (!digit(*p))
            return NULL;
        while (digit(*p))
            p++;
        while (*p == ' ')
            p++;
        if (*p == ']')
            return p + 1;
        if (*p++ != ',')
            return NULL;
    }
}

/* identifier: B-name [indices] {"." B-name [indices]} */
static const char *scan_identifier(const char *p)
{
    for (;;) {
        p = scan_bname(p);
        if (!p)
            return NULL;
        if (*p == '[' && !(p = scan_indices(p)))
            return NULL;
        if (*p != '.')
            return p;
        p++;
    }
}

/* name: identifier | "der(" identifier ["," unsignedInteger] ")" */
static int structured_name(const char *s)
{
    const char *p;
    if (!strncmp(s, "der(", 4)) {
        p = scan_identifier(s + 4);
        if (!p)
            return 0;
        if (*p == ',') {
            p++;
            if (!digit(*p))
                return 0;
            while (digit(*p))
                p++;
        }
        return p[0] == ')' && p[1] == '\0';
    }
    p = scan_identifier(s);
    return p && !*p;
}

/* ---- XML helpers ------------------------------------------------------------------------- */

static int has_prop(xmlNode *n, const char *name)
{
    return xmlHasProp(n, (const xmlChar *)name) != NULL;
}

static size_t count_elements(xmlNode *parent)
{
    size_t k = 0;
    for (xmlNode *c = parent->children; c; c = c->next)
        k += c->type == XML_ELEMENT_NODE;
    return k;
}

/* A Boolean capability flag: its value (0 when absent); an unreadable one is remembered. */
static int flag(xmlNode *n, const char *name, fmu3_kind *k)
{
    char *s = fmi_xml_attr(n, name);
    if (!s)
        return 0;
    int b = fmi_read_bool(s);
    free(s);
    if (b < 0 && !k->bad_flag)
        k->bad_flag = fmi_strdup(name);
    return b == 1;
}

static const char *const type_names[] = {"Float32", "Float64", "Int8",   "UInt8",       "Int16",
                                         "UInt16",  "Int32",   "UInt32", "Int64",       "UInt64",
                                         "Boolean", "String",  "Binary", "Enumeration", "Clock"};

const char *fmu3_type_name(fmu3_type t)
{
    return t < FMU3_NTYPES ? type_names[t] : "(none)";
}

/* The type of a variable element ("Float64") or, with suffix "Type", of a type definition. */
static fmu3_type element_type(const xmlNode *n, const char *suffix)
{
    if (n->type != XML_ELEMENT_NODE)
        return FMU3_NTYPES;
    const char *s = (const char *)n->name;
    size_t ls = strlen(s), lx = strlen(suffix);
    for (int t = 0; t < FMU3_NTYPES; t++) {
        size_t lt = strlen(type_names[t]);
        if (ls == lt + lx && !strncmp(s, type_names[t], lt) && !strcmp(s + lt, suffix))
            return (fmu3_type)t;
    }
    return FMU3_NTYPES;
}

static int is_float(fmu3_type t)
{
    return t == FMU3_FLOAT32 || t == FMU3_FLOAT64;
}

static int is_integer(fmu3_type t)
{
    return t >= FMU3_INT8 && t <= FMU3_UINT64;
}

static const char *const causality_names[] = {
    "parameter",   "calculatedParameter", "input", "output", "local",
    "independent", "structuralParameter"};
static const char *const variability_names[] = {"constant", "fixed", "tunable", "discrete",
                                                "continuous"};
static const char *const initial_names[] = {"(none)", "exact", "approx", "calculated", "(bad)"};
static const char *const kind_names[] = {"dependent", "constant", "fixed", "tunable", "discrete"};

const char *fmu3_causality_name(fmu3_causality c)
{
    return c < FMU3_CAUSALITY_BAD ? causality_names[c] : "(bad)";
}

/* ---- parsing ------------------------------------------------------------------------------ */

static void parse_kind(xmlNode *n, fmu3_kind *k)
{
    k->present = 1;
    k->model_identifier = fmi_xml_attr(n, "modelIdentifier");
    k->needs_execution_tool = flag(n, "needsExecutionTool", k);
    k->can_be_instantiated_only_once_per_process =
        flag(n, "canBeInstantiatedOnlyOncePerProcess", k);
    k->can_get_and_set_fmu_state = flag(n, "canGetAndSetFMUState", k);
    k->can_serialize_fmu_state = flag(n, "canSerializeFMUState", k);
    k->provides_directional_derivatives = flag(n, "providesDirectionalDerivatives", k);
    k->provides_adjoint_derivatives = flag(n, "providesAdjointDerivatives", k);
    k->provides_per_element_dependencies = flag(n, "providesPerElementDependencies", k);
    k->provides_evaluate_discrete_states = flag(n, "providesEvaluateDiscreteStates", k);
    k->needs_completed_integrator_step = flag(n, "needsCompletedIntegratorStep", k);
    k->can_handle_variable_communication_step_size =
        flag(n, "canHandleVariableCommunicationStepSize", k);
    k->has_event_mode = flag(n, "hasEventMode", k);
    k->provides_intermediate_update = flag(n, "providesIntermediateUpdate", k);
    k->might_return_early_from_do_step = flag(n, "mightReturnEarlyFromDoStep", k);
    k->can_return_early_after_intermediate_update =
        flag(n, "canReturnEarlyAfterIntermediateUpdate", k);
    char *s = fmi_xml_attr(n, "maxOutputDerivativeOrder");
    long long v;
    k->max_output_derivative_order = s && !fmi_read_ll(s, &v) && v >= 0 && v < INT_MAX ? (int)v : 0;
    free(s);
}

/* The name attributes of the children called `elem` into a malloc'd array. */
static int parse_names(xmlNode *n, const char *elem, char ***out, size_t *count)
{
    size_t k = fmi_xml_count(n, elem);
    *out = calloc(k ? k : 1, sizeof **out);
    if (!*out)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next)
        if (fmi_xml_is(c, elem))
            (*out)[(*count)++] = fmi_xml_attr(c, "name");
    return 0;
}

static int parse_type_defs(xmlNode *n, fmu3_md *md)
{
    md->types = calloc(count_elements(n) + 1, sizeof *md->types);
    if (!md->types)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE)
            continue;
        fmu3_type_def *td = &md->types[md->ntypes++];
        td->type = element_type(c, "Type");
        td->name = fmi_xml_attr(c, "name");
        if (is_float(td->type))
            td->unit = fmi_xml_attr(c, "unit");
        if (td->type != FMU3_ENUMERATION)
            continue;
        size_t ni = fmi_xml_count(c, "Item");
        td->items = calloc(ni ? ni : 1, sizeof *td->items);
        if (!td->items)
            return -1;
        for (xmlNode *it = c->children; it; it = it->next) {
            if (!fmi_xml_is(it, "Item"))
                continue;
            fmu3_enum_item *item = &td->items[td->nitems++];
            item->name = fmi_xml_attr(it, "name");
            item->description = fmi_xml_attr(it, "description");
            char *v = fmi_xml_attr(it, "value");
            if (fmi_read_ll(v, &item->value))
                item->value = LLONG_MIN; /* reported by the checker */
            free(v);
        }
    }
    return 0;
}

static void parse_start_real(fmu3_var *v)
{
    v->start_real = NAN;
    if (!v->start)
        return;
    if (v->type == FMU3_BOOLEAN) {
        int b = fmi_read_bool(v->start);
        v->start_real = b < 0 ? NAN : b;
    } else if (is_float(v->type) || is_integer(v->type) || v->type == FMU3_ENUMERATION) {
        double d;
        if (!fmi_read_double(v->start, &d))
            v->start_real = d;
    }
}

static int parse_variable(xmlNode *c, fmu3_type t, fmu3_var *v)
{
    v->type = t;
    v->name = fmi_xml_attr(c, "name");
    v->description = fmi_xml_attr(c, "description");
    char *s = fmi_xml_attr(c, "valueReference");
    v->has_vr = s && !read_vr(s, &v->vr);
    free(s);
    s = fmi_xml_attr(c, "causality");
    v->causality =
        (fmu3_causality)fmi_lookup(s, causality_names, 7, FMU3_LOCAL, FMU3_CAUSALITY_BAD);
    free(s);
    s = fmi_xml_attr(c, "variability");
    v->variability_given = s != NULL;
    int dflt = (v->causality == FMU3_PARAMETER || v->causality == FMU3_CALCULATED_PARAMETER
                || v->causality == FMU3_STRUCTURAL_PARAMETER)
                   ? FMU3_FIXED
               : is_float(t) ? FMU3_CONTINUOUS
                             : FMU3_DISCRETE;
    v->variability =
        (fmu3_variability)fmi_lookup(s, variability_names, 5, dflt, FMU3_VARIABILITY_BAD);
    free(s);
    s = fmi_xml_attr(c, "initial");
    v->initial =
        s ? (fmu3_initial)(fmi_lookup(s, initial_names + 1, 3, -1, FMU3_INITIAL_BAD - 1) + 1)
          : FMU3_INITIAL_NONE;
    free(s);
    v->declared_type = fmi_xml_attr(c, "declaredType");
    v->start_attribute = has_prop(c, "start");
    if (is_float(t)) {
        v->unit = fmi_xml_attr(c, "unit");
        s = fmi_xml_attr(c, "derivative");
        if (s) {
            v->has_derivative = 1;
            v->derivative_ok = !read_vr(s, &v->derivative);
        }
        free(s);
    }
    v->has_previous = has_prop(c, "previous");
    v->has_clocks = has_prop(c, "clocks");
    size_t nal = fmi_xml_count(c, "Alias");
    v->aliases = calloc(nal ? nal : 1, sizeof *v->aliases);
    if (!v->aliases)
        return -1;
    for (xmlNode *e = c->children; e; e = e->next) {
        if (fmi_xml_is(e, "Dimension"))
            v->ndims++;
        else if (fmi_xml_is(e, "Alias"))
            v->aliases[v->naliases++] = fmi_xml_attr(e, "name");
        else if (fmi_xml_is(e, "Start")) {
            if (!v->nstart_elems++ && (t == FMU3_STRING || t == FMU3_BINARY))
                v->start = fmi_xml_attr(e, "value");
        }
    }
    if (t != FMU3_STRING && t != FMU3_BINARY)
        v->start = fmi_xml_attr(c, "start");
    parse_start_real(v);
    return 0;
}

static int parse_variables(xmlNode *n, fmu3_md *md)
{
    md->vars = calloc(count_elements(n) + 1, sizeof *md->vars);
    if (!md->vars)
        return -1;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE)
            continue;
        fmu3_type t = element_type(c, "");
        if (t == FMU3_NTYPES) {
            md->nvars_unknown_elem++;
            continue;
        }
        if (parse_variable(c, t, &md->vars[md->nvars++]))
            return -1;
    }
    return 0;
}

/* A list of value references ("1 2 3"); entries that are none are counted in *bad. */
static int parse_vr_list(const char *s, fmi3ValueReference **out, size_t *n, size_t *bad)
{
    size_t words = 0;
    for (const char *p = s; *p;) {
        while (fmi_is_space(*p))
            p++;
        if (!*p)
            break;
        words++;
        while (*p && !fmi_is_space(*p))
            p++;
    }
    *out = calloc(words ? words : 1, sizeof **out);
    if (!*out)
        return -1;
    char tok[64];
    for (const char *p = s; *p;) {
        while (fmi_is_space(*p))
            p++;
        if (!*p)
            break;
        size_t len = 0;
        while (p[len] && !fmi_is_space(p[len]))
            len++;
        fmi3ValueReference vr;
        if (len < sizeof tok) {
            memcpy(tok, p, len);
            tok[len] = '\0';
        }
        if (len < sizeof tok && !read_vr(tok, &vr))
            (*out)[(*n)++] = vr;
        else
            (*bad)++;
        p += len;
    }
    return 0;
}

static int parse_kinds(const char *s, fmu3_dep_kind **out, size_t *n)
{
    size_t cap = strlen(s) / 2 + 1;
    *out = calloc(cap, sizeof **out);
    if (!*out)
        return -1;
    char tok[32];
    for (const char *p = s; *p;) {
        while (fmi_is_space(*p))
            p++;
        if (!*p)
            break;
        size_t len = 0;
        while (p[len] && !fmi_is_space(p[len]))
            len++;
        int k = FMU3_DEP_BAD;
        if (len < sizeof tok) {
            memcpy(tok, p, len);
            tok[len] = '\0';
            k = fmi_lookup(tok, kind_names, 5, FMU3_DEP_BAD, FMU3_DEP_BAD);
        }
        (*out)[(*n)++] = (fmu3_dep_kind)k;
        p += len;
    }
    return 0;
}

static int parse_unknown(xmlNode *c, fmu3_unknown *u)
{
    char *s = fmi_xml_attr(c, "valueReference");
    u->has_vr = s && !read_vr(s, &u->vr);
    free(s);
    s = fmi_xml_attr(c, "dependencies");
    if (s) {
        u->deps_given = 1;
        if (parse_vr_list(s, &u->deps, &u->ndeps, &u->nbad_deps)) {
            free(s);
            return -1;
        }
    }
    free(s);
    s = fmi_xml_attr(c, "dependenciesKind");
    if (s) {
        u->kinds_given = 1;
        if (parse_kinds(s, &u->kinds, &u->nkinds)) {
            free(s);
            return -1;
        }
    }
    free(s);
    return 0;
}

static const char *const structure_names[] = {"Output", "ContinuousStateDerivative", "ClockedState",
                                              "InitialUnknown", "EventIndicator"};

static int parse_structure(xmlNode *n, fmu3_md *md)
{
    fmu3_unknown **lists[5] = {&md->outputs, &md->derivatives, &md->clocked_states,
                               &md->initial_unknowns, &md->event_indicators};
    size_t *counts[5] = {&md->noutputs, &md->nderivatives, &md->nclocked_states,
                         &md->ninitial_unknowns, &md->nevent_indicators};
    for (int k = 0; k < 5; k++) {
        size_t cnt = fmi_xml_count(n, structure_names[k]);
        *lists[k] = calloc(cnt ? cnt : 1, sizeof **lists[k]);
        if (!*lists[k])
            return -1;
    }
    int last = 0;
    for (xmlNode *c = n->children; c; c = c->next) {
        if (c->type != XML_ELEMENT_NODE)
            continue;
        int k = fmi_lookup((const char *)c->name, structure_names, 5, -1, -1);
        if (k < 0) {
            md->nstructure_other++;
            continue;
        }
        if (k < last)
            md->structure_order_bad = 1;
        last = k;
        if (parse_unknown(c, &(*lists[k])[(*counts[k])++]))
            return -1;
    }
    return 0;
}

static int parse_root(xmlDoc *doc, fmu3_md *md, char *err, size_t errsize)
{
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!root || !fmi_xml_is(root, "fmiModelDescription")) {
        fmi_seterr(err, errsize, "the root element is not fmiModelDescription");
        return -1;
    }
    md->fmi_version = fmi_xml_attr(root, "fmiVersion");
    md->model_name = fmi_xml_attr(root, "modelName");
    md->instantiation_token = fmi_xml_attr(root, "instantiationToken");
    md->description = fmi_xml_attr(root, "description");
    md->generation_tool = fmi_xml_attr(root, "generationTool");
    md->variable_naming_convention = fmi_xml_attr(root, "variableNamingConvention");
    md->fmi2_attributes = has_prop(root, "guid") || has_prop(root, "numberOfEventIndicators");
    int have_vars = 0;
    for (xmlNode *c = root->children; c; c = c->next) {
        int rc = 0;
        if (fmi_xml_is(c, "ModelExchange"))
            parse_kind(c, &md->me);
        else if (fmi_xml_is(c, "CoSimulation"))
            parse_kind(c, &md->cs);
        else if (fmi_xml_is(c, "ScheduledExecution"))
            parse_kind(c, &md->se);
        else if (fmi_xml_is(c, "UnitDefinitions"))
            rc = parse_names(c, "Unit", &md->units, &md->nunits);
        else if (fmi_xml_is(c, "TypeDefinitions"))
            rc = parse_type_defs(c, md);
        else if (fmi_xml_is(c, "LogCategories"))
            rc = parse_names(c, "Category", &md->categories, &md->ncategories);
        else if (fmi_xml_is(c, "DefaultExperiment")) {
            md->has_default_experiment = 1;
            char *s;
            s = fmi_xml_attr(c, "startTime");
            md->de_has_start = s && !fmi_read_double(s, &md->de_start);
            free(s);
            s = fmi_xml_attr(c, "stopTime");
            md->de_has_stop = s && !fmi_read_double(s, &md->de_stop);
            free(s);
            s = fmi_xml_attr(c, "tolerance");
            md->de_has_tolerance = s && !fmi_read_double(s, &md->de_tolerance);
            free(s);
            s = fmi_xml_attr(c, "stepSize");
            md->de_has_step = s && !fmi_read_double(s, &md->de_step);
            free(s);
        } else if (fmi_xml_is(c, "ModelVariables")) {
            have_vars = 1;
            rc = parse_variables(c, md);
        } else if (fmi_xml_is(c, "ModelStructure"))
            rc = parse_structure(c, md);
        if (rc) {
            fmi_seterr(err, errsize, "out of memory reading the description");
            return -1;
        }
    }
    if (!have_vars) {
        fmi_seterr(err, errsize, "no ModelVariables element");
        return -1;
    }
    return 0;
}

/* The document (NULL: fmi_xml_read said why) into *md; it is freed. */
static int parse_doc(xmlDoc *doc, fmu3_md *md, char *err, size_t errsize)
{
    memset(md, 0, sizeof *md);
    if (!doc)
        return -1;
    int rc = parse_root(doc, md, err, errsize);
    xmlFreeDoc(doc);
    if (rc)
        fmu3_md_free(md);
    return rc;
}

int fmu3_md_parse_file(const char *path, fmu3_md *md, char *err, size_t errsize)
{
    return parse_doc(fmi_xml_read(path, NULL, 0, err, errsize), md, err, errsize);
}

int fmu3_md_parse_memory(const char *xml, size_t len, fmu3_md *md, char *err, size_t errsize)
{
    return parse_doc(fmi_xml_read(NULL, xml, len, err, errsize), md, err, errsize);
}

static void free_strings(char **s, size_t n)
{
    for (size_t i = 0; s && i < n; i++)
        free(s[i]);
    free(s);
}

static void free_list(fmu3_unknown *u, size_t n)
{
    for (size_t i = 0; u && i < n; i++) {
        free(u[i].deps);
        free(u[i].kinds);
    }
    free(u);
}

static void free_kind(fmu3_kind *k)
{
    free(k->model_identifier);
    free(k->bad_flag);
}

void fmu3_md_free(fmu3_md *md)
{
    if (!md)
        return;
    free(md->fmi_version);
    free(md->model_name);
    free(md->instantiation_token);
    free(md->description);
    free(md->generation_tool);
    free(md->variable_naming_convention);
    free_kind(&md->me);
    free_kind(&md->cs);
    free_kind(&md->se);
    free_strings(md->units, md->nunits);
    free_strings(md->categories, md->ncategories);
    for (size_t i = 0; md->types && i < md->ntypes; i++) {
        fmu3_type_def *t = &md->types[i];
        free(t->name);
        free(t->unit);
        for (size_t k = 0; k < t->nitems; k++) {
            free(t->items[k].name);
            free(t->items[k].description);
        }
        free(t->items);
    }
    free(md->types);
    for (size_t i = 0; md->vars && i < md->nvars; i++) {
        fmu3_var *v = &md->vars[i];
        free(v->name);
        free(v->description);
        free(v->start);
        free(v->unit);
        free(v->declared_type);
        free_strings(v->aliases, v->naliases);
    }
    free(md->vars);
    free_list(md->outputs, md->noutputs);
    free_list(md->derivatives, md->nderivatives);
    free_list(md->clocked_states, md->nclocked_states);
    free_list(md->initial_unknowns, md->ninitial_unknowns);
    free_list(md->event_indicators, md->nevent_indicators);
    memset(md, 0, sizeof *md);
}

int fmu3_md_index(const fmu3_md *md, const char *name)
{
    for (size_t i = 0; name && i < md->nvars; i++)
        if (md->vars[i].name && !strcmp(md->vars[i].name, name))
            return (int)i;
    return -1;
}

int fmu3_md_index_of_vr(const fmu3_md *md, fmi3ValueReference vr)
{
    for (size_t i = 0; i < md->nvars; i++)
        if (md->vars[i].has_vr && md->vars[i].vr == vr)
            return (int)i;
    return -1;
}

/* ---- the rules ---------------------------------------------------------------------------- */

fmu3_initial fmu3_initial_effective(const fmu3_var *v)
{
    if (v->initial != FMU3_INITIAL_NONE)
        return v->initial;
    if (v->causality == FMU3_INDEPENDENT)
        return FMU3_INITIAL_NONE;
    switch (v->variability) {
    case FMU3_CONSTANT:
        return v->causality == FMU3_OUTPUT || v->causality == FMU3_LOCAL ? FMU3_EXACT
                                                                         : FMU3_INITIAL_NONE;
    case FMU3_FIXED:
    case FMU3_TUNABLE:
        if (v->causality == FMU3_PARAMETER || v->causality == FMU3_STRUCTURAL_PARAMETER)
            return FMU3_EXACT;
        if (v->causality == FMU3_CALCULATED_PARAMETER || v->causality == FMU3_LOCAL)
            return FMU3_CALCULATED;
        return FMU3_INITIAL_NONE;
    case FMU3_DISCRETE:
    case FMU3_CONTINUOUS:
        if (v->causality == FMU3_INPUT)
            return FMU3_EXACT;
        if (v->causality == FMU3_OUTPUT || v->causality == FMU3_LOCAL)
            return FMU3_CALCULATED;
        return FMU3_INITIAL_NONE;
    default:
        return FMU3_INITIAL_NONE;
    }
}

static int combination_ok(fmu3_causality c, fmu3_variability v)
{
    switch (v) {
    case FMU3_CONSTANT:
        return c == FMU3_OUTPUT || c == FMU3_LOCAL;
    case FMU3_FIXED:
    case FMU3_TUNABLE:
        return c == FMU3_STRUCTURAL_PARAMETER || c == FMU3_PARAMETER
               || c == FMU3_CALCULATED_PARAMETER || c == FMU3_LOCAL;
    case FMU3_DISCRETE:
        return c == FMU3_INPUT || c == FMU3_OUTPUT || c == FMU3_LOCAL;
    case FMU3_CONTINUOUS:
        return c == FMU3_INPUT || c == FMU3_OUTPUT || c == FMU3_LOCAL || c == FMU3_INDEPENDENT;
    default:
        return 0;
    }
}

/* initial as written (NONE: absent, the default applies) for an allowed combination */
static int initial_ok(fmu3_causality c, fmu3_variability v, fmu3_initial i)
{
    if (i == FMU3_INITIAL_NONE)
        return 1;
    if (c == FMU3_INDEPENDENT)
        return 0;
    if (v == FMU3_CONSTANT)
        return i == FMU3_EXACT;
    switch (c) {
    case FMU3_PARAMETER:
    case FMU3_STRUCTURAL_PARAMETER:
    case FMU3_INPUT:
        return i == FMU3_EXACT;
    case FMU3_CALCULATED_PARAMETER:
        return i == FMU3_CALCULATED || i == FMU3_APPROX;
    case FMU3_LOCAL:
        if (v == FMU3_FIXED || v == FMU3_TUNABLE)
            return i == FMU3_CALCULATED || i == FMU3_APPROX;
        return 1;
    case FMU3_OUTPUT:
        return 1;
    default:
        return 0;
    }
}

static const char *var_name(const fmu3_md *md, size_t i)
{
    return md->vars[i].name ? md->vars[i].name : "(unnamed)";
}

static const fmu3_type_def *type_def(const fmu3_md *md, const char *name)
{
    for (size_t i = 0; name && i < md->ntypes; i++)
        if (md->types[i].name && !strcmp(md->types[i].name, name))
            return &md->types[i];
    return NULL;
}

static int unit_known(const fmu3_md *md, const char *u)
{
    for (size_t i = 0; i < md->nunits; i++)
        if (md->units[i] && !strcmp(md->units[i], u))
            return 1;
    return 0;
}

static void check_unique_names(char **names, size_t n, const char *what, fmi_findings *f)
{
    for (size_t i = 0; i < n; i++) {
        if (!names[i] || !*names[i]) {
            fmi_problem(f, "%s %zu has no name", what, i + 1);
            continue;
        }
        for (size_t k = 0; k < i; k++)
            if (names[k] && !strcmp(names[k], names[i])) {
                fmi_problem(f, "%s %s defined twice", what, names[i]);
                break;
            }
    }
}

static int version_ok(const char *s)
{
    /* 3.MINOR or 3.MINOR.PATCH, no leading zeros, an optional -suffix */
    if (!s || s[0] != '3' || s[1] != '.')
        return 0;
    const char *p = s + 2;
    for (int part = 0; part < 2; part++) {
        if (!digit(*p) || (*p == '0' && digit(p[1])))
            return 0;
        while (digit(*p))
            p++;
        if (*p != '.' || part == 1)
            break;
        p++;
    }
    return !*p || (*p == '-' && p[1]);
}

static void check_kind(const fmu3_kind *k, const char *what, fmi_findings *f)
{
    if (!k->present)
        return;
    if (!fmi_c_identifier(k->model_identifier))
        fmi_problem(f, "%s modelIdentifier \"%s\" is not a C identifier", what,
                    k->model_identifier ? k->model_identifier : "");
    if (k->bad_flag)
        fmi_problem(f, "%s: %s is not an xs:boolean", what, k->bad_flag);
    if (k->can_serialize_fmu_state && !k->can_get_and_set_fmu_state)
        fmi_problem(f, "%s: canSerializeFMUState without canGetAndSetFMUState", what);
}

static void check_header(const fmu3_md *md, fmi_findings *f)
{
    if (!version_ok(md->fmi_version))
        fmi_problem(f, "fmiVersion \"%s\" is not 3.MINOR[.PATCH]",
                    md->fmi_version ? md->fmi_version : "");
    if (!md->model_name || !*md->model_name)
        fmi_problem(f, "no modelName");
    if (!md->instantiation_token || !*md->instantiation_token)
        fmi_problem(f, "no instantiationToken");
    const char *nc = md->variable_naming_convention;
    if (nc && strcmp(nc, "flat") && strcmp(nc, "structured"))
        fmi_problem(f, "variableNamingConvention \"%s\" is neither flat nor structured", nc);
    if (md->fmi2_attributes)
        fmi_problem(f, "FMI 2.0 attributes (guid, numberOfEventIndicators) on fmiModelDescription");
    if (!md->me.present && !md->cs.present && !md->se.present)
        fmi_problem(f, "none of ModelExchange, CoSimulation, ScheduledExecution");
    check_kind(&md->me, "ModelExchange", f);
    check_kind(&md->cs, "CoSimulation", f);
    check_kind(&md->se, "ScheduledExecution", f);
    if (md->de_has_start && md->de_has_stop && !(md->de_start < md->de_stop))
        fmi_problem(f, "DefaultExperiment startTime %g not below stopTime %g", md->de_start,
                    md->de_stop);
    if (md->de_has_tolerance && !(md->de_tolerance > 0))
        fmi_problem(f, "DefaultExperiment tolerance %g not positive", md->de_tolerance);
    if (md->de_has_step && !(md->de_step > 0))
        fmi_problem(f, "DefaultExperiment stepSize %g not positive", md->de_step);
}

static void check_definitions(const fmu3_md *md, fmi_findings *f)
{
    check_unique_names(md->units, md->nunits, "Unit", f);
    check_unique_names(md->categories, md->ncategories, "log Category", f);
    for (size_t i = 0; i < md->ntypes; i++) {
        const fmu3_type_def *t = &md->types[i];
        const char *tn = t->name ? t->name : "?";
        if (!t->name || !*t->name)
            fmi_problem(f, "type definition %zu has no name", i + 1);
        for (size_t k = 0; t->name && k < i; k++)
            if (md->types[k].name && !strcmp(md->types[k].name, t->name)) {
                fmi_problem(f, "type %s defined twice", t->name);
                break;
            }
        if (t->type == FMU3_NTYPES)
            fmi_problem(f, "type definition %s is no Float32Type ... ClockType element", tn);
        if (t->unit && !unit_known(md, t->unit))
            fmi_problem(f, "type %s: unit \"%s\" not in UnitDefinitions", tn, t->unit);
        if (t->type != FMU3_ENUMERATION)
            continue;
        if (!t->nitems)
            fmi_problem(f, "EnumerationType %s has no Item", tn);
        for (size_t k = 0; k < t->nitems; k++) {
            if (!t->items[k].name || !*t->items[k].name || t->items[k].value == LLONG_MIN)
                fmi_problem(f, "EnumerationType %s: item %zu without a name or an integer value",
                            tn, k + 1);
            for (size_t j = 0; j < k; j++)
                if (t->items[j].value == t->items[k].value
                    || (t->items[j].name && t->items[k].name
                        && !strcmp(t->items[j].name, t->items[k].name)))
                    fmi_problem(f, "EnumerationType %s: items %zu and %zu share a name or a value",
                                tn, j + 1, k + 1);
        }
    }
}

/* Is s a value of its type (start values)? */
static int value_ok(const fmu3_md *md, const fmu3_var *v, const char *s)
{
    double d;
    long long ll;
    unsigned long long ull;
    switch (v->type) {
    case FMU3_FLOAT32:
    case FMU3_FLOAT64:
        return !fmi_read_double(s, &d);
    case FMU3_INT8:
        return !fmi_read_ll(s, &ll) && ll >= INT8_MIN && ll <= INT8_MAX;
    case FMU3_INT16:
        return !fmi_read_ll(s, &ll) && ll >= INT16_MIN && ll <= INT16_MAX;
    case FMU3_INT32:
        return !fmi_read_ll(s, &ll) && ll >= INT32_MIN && ll <= INT32_MAX;
    case FMU3_INT64:
        return !fmi_read_ll(s, &ll);
    case FMU3_UINT8:
        return !fmi_read_ull(s, &ull) && ull <= UINT8_MAX;
    case FMU3_UINT16:
        return !fmi_read_ull(s, &ull) && ull <= UINT16_MAX;
    case FMU3_UINT32:
        return !fmi_read_ull(s, &ull) && ull <= UINT32_MAX;
    case FMU3_UINT64:
        return !fmi_read_ull(s, &ull);
    case FMU3_BOOLEAN:
        return fmi_read_bool(s) >= 0;
    case FMU3_ENUMERATION: {
        const fmu3_type_def *t = type_def(md, v->declared_type);
        if (fmi_read_ll(s, &ll) || !t)
            return 0;
        for (size_t k = 0; k < t->nitems; k++)
            if (t->items[k].value == ll)
                return 1;
        return 0;
    }
    case FMU3_BINARY: {
        size_t n = 0;
        for (const char *p = s; *p; p++, n++)
            if (!((*p >= '0' && *p <= '9') || (*p >= 'a' && *p <= 'f') || (*p >= 'A' && *p <= 'F')))
                return 0;
        return n % 2 == 0;
    }
    default:
        return 1;
    }
}

static void check_start(const fmu3_md *md, size_t i, fmi_findings *f)
{
    const fmu3_var *v = &md->vars[i];
    fmu3_initial ini = fmu3_initial_effective(v);
    int text_type = v->type == FMU3_STRING || v->type == FMU3_BINARY;
    int given = text_type ? v->nstart_elems > 0 : v->start_attribute;
    int need = ini == FMU3_EXACT || ini == FMU3_APPROX || v->causality == FMU3_PARAMETER
               || v->causality == FMU3_STRUCTURAL_PARAMETER || v->variability == FMU3_CONSTANT
               || v->causality == FMU3_INPUT;
    int forbid = ini == FMU3_CALCULATED || v->causality == FMU3_INDEPENDENT;
    if (v->type == FMU3_CLOCK)
        need = 0; /* a Clock's start is not its value */
    if (text_type && v->start_attribute)
        fmi_problem(f, "%s: a %s takes its start as <Start value=...>, not as an attribute",
                    var_name(md, i), fmu3_type_name(v->type));
    if (!text_type && v->nstart_elems)
        fmi_problem(f, "%s: <Start> elements on a %s", var_name(md, i), fmu3_type_name(v->type));
    if (need && !given)
        fmi_problem(f, "%s (%s, initial %s) has no start", var_name(md, i),
                    fmu3_causality_name(v->causality), initial_names[ini]);
    if (forbid && given)
        fmi_problem(f, "%s (%s, initial %s) must not have a start", var_name(md, i),
                    fmu3_causality_name(v->causality), initial_names[ini]);
    if (v->start && !value_ok(md, v, v->start))
        fmi_problem(f, "%s: start \"%s\" is not a %s value%s%s", var_name(md, i), v->start,
                    fmu3_type_name(v->type), v->declared_type ? " of " : "",
                    v->declared_type ? v->declared_type : "");
}

static void check_variables(const fmu3_md *md, fmi_findings *f)
{
    size_t nindep = 0;
    if (md->nvars_unknown_elem)
        fmi_problem(f, "%zu children of ModelVariables are no variable element",
                    md->nvars_unknown_elem);
    int structured =
        md->variable_naming_convention && !strcmp(md->variable_naming_convention, "structured");
    for (size_t i = 0; i < md->nvars; i++) {
        const fmu3_var *v = &md->vars[i];
        const char *vn = var_name(md, i);
        if (!v->name || !*v->name)
            fmi_problem(f, "variable %zu has no name", i + 1);
        else {
            int dup = 0;
            for (size_t k = 0; k < i && !dup; k++) {
                const fmu3_var *o = &md->vars[k];
                dup = o->name && !strcmp(o->name, v->name);
                for (size_t a = 0; a < o->naliases && !dup; a++)
                    dup = o->aliases[a] && !strcmp(o->aliases[a], v->name);
            }
            if (dup)
                fmi_problem(f, "name %s used twice", v->name);
            if (structured && !structured_name(v->name))
                fmi_problem(f, "name %s does not follow the structured naming convention", v->name);
        }
        for (size_t a = 0; a < v->naliases; a++) {
            const char *an = v->aliases[a];
            if (!an || !*an) {
                fmi_problem(f, "%s: an Alias without a name", vn);
                continue;
            }
            int dup = 0;
            for (size_t k = 0; k < md->nvars && !dup; k++) {
                const fmu3_var *o = &md->vars[k];
                dup = o->name && !strcmp(o->name, an);
                /* the aliases before this one: of the variables before, and its own */
                size_t upto = k < i ? o->naliases : k == i ? a : 0;
                for (size_t b = 0; b < upto && !dup; b++)
                    dup = o->aliases[b] && !strcmp(o->aliases[b], an);
            }
            if (dup)
                fmi_problem(f, "name %s used twice (an Alias of %s)", an, vn);
        }
        if (!v->has_vr)
            fmi_problem(f, "%s has no valueReference", vn);
        for (size_t k = 0; k < i && v->has_vr; k++)
            if (md->vars[k].has_vr && md->vars[k].vr == v->vr) {
                fmi_problem(f, "value reference %u of %s %s already used by %s %s", v->vr,
                            fmu3_type_name(v->type), vn, fmu3_type_name(md->vars[k].type),
                            var_name(md, k));
                break;
            }
        if (v->causality == FMU3_CAUSALITY_BAD) {
            fmi_problem(f, "%s: unknown causality", vn);
            continue;
        }
        if (v->variability == FMU3_VARIABILITY_BAD) {
            fmi_problem(f, "%s: unknown variability", vn);
            continue;
        }
        if (v->initial == FMU3_INITIAL_BAD) {
            fmi_problem(f, "%s: unknown initial", vn);
            continue;
        }
        if (!combination_ok(v->causality, v->variability))
            fmi_problem(f, "%s: causality %s with variability %s is not allowed", vn,
                        causality_names[v->causality], variability_names[v->variability]);
        else if (!initial_ok(v->causality, v->variability, v->initial))
            fmi_problem(f, "%s: initial %s is not allowed for causality %s, variability %s", vn,
                        initial_names[v->initial], causality_names[v->causality],
                        variability_names[v->variability]);
        if (v->variability == FMU3_CONTINUOUS && !is_float(v->type))
            fmi_problem(f, "%s: a %s variable cannot be continuous", vn, fmu3_type_name(v->type));
        if (v->type == FMU3_CLOCK
            && (v->variability != FMU3_DISCRETE
                || !(v->causality == FMU3_INPUT || v->causality == FMU3_OUTPUT
                     || v->causality == FMU3_LOCAL)))
            fmi_problem(f, "Clock %s must be a discrete input, output or local", vn);
        if (v->causality == FMU3_INDEPENDENT) {
            nindep++;
            if (!is_float(v->type))
                fmi_problem(f, "independent %s is not a float", vn);
            if (v->initial != FMU3_INITIAL_NONE)
                fmi_problem(f, "independent %s has an initial attribute", vn);
        }
        check_start(md, i, f);
        if (v->unit && !unit_known(md, v->unit))
            fmi_problem(f, "%s: unit \"%s\" not in UnitDefinitions", vn, v->unit);
        if (v->declared_type) {
            const fmu3_type_def *t = type_def(md, v->declared_type);
            if (!t)
                fmi_problem(f, "%s: declaredType \"%s\" not in TypeDefinitions", vn,
                            v->declared_type);
            else if (t->type != v->type)
                fmi_problem(f, "%s: a %s variable with declaredType %s, a %sType", vn,
                            fmu3_type_name(v->type), v->declared_type, fmu3_type_name(t->type));
        } else if (v->type == FMU3_ENUMERATION)
            fmi_problem(f, "Enumeration %s has no declaredType", vn);
        if (v->has_derivative) {
            int s = v->derivative_ok ? fmu3_md_index_of_vr(md, v->derivative) : -1;
            if (s < 0)
                fmi_problem(f, "%s: derivative names no variable's value reference", vn);
            else if (!is_float(md->vars[s].type) || md->vars[s].variability != FMU3_CONTINUOUS)
                fmi_problem(f, "%s: derivative of %s, which is not a continuous float", vn,
                            var_name(md, (size_t)s));
            if (v->variability != FMU3_CONTINUOUS)
                fmi_problem(f, "derivative %s is not continuous", vn);
        }
    }
    if (nindep != 1)
        fmi_problem(f, "%zu independent variables (exactly one is required)", nindep);
}

/* Per variable (0-based): listed in a ModelStructure list; vrs checked, duplicates reported. */
static unsigned char *mark_list(const fmu3_md *md, const fmu3_unknown *u, size_t n,
                                const char *what, int initial, fmi_findings *f)
{
    unsigned char *in = calloc(md->nvars + 1, 1);
    if (!in)
        return NULL;
    for (size_t k = 0; k < n; k++) {
        int i = u[k].has_vr ? fmu3_md_index_of_vr(md, u[k].vr) : -1;
        if (i < 0) {
            if (u[k].has_vr)
                fmi_problem(f, "%s %zu: valueReference %u names no variable", what, k + 1, u[k].vr);
            else
                fmi_problem(f, "%s %zu: no valueReference", what, k + 1);
            continue;
        }
        if (in[i])
            fmi_problem(f, "%s: %s listed twice", what, var_name(md, (size_t)i));
        in[i] = 1;
        if (u[k].kinds_given) {
            if (!u[k].deps_given || u[k].nkinds != u[k].ndeps + u[k].nbad_deps)
                fmi_problem(f, "%s: %s has %zu dependenciesKind for %zu dependencies", what,
                            var_name(md, (size_t)i), u[k].nkinds, u[k].ndeps + u[k].nbad_deps);
            for (size_t j = 0; j < u[k].nkinds; j++) {
                fmu3_dep_kind dk = u[k].kinds[j];
                if (dk == FMU3_DEP_BAD
                    || (initial && dk != FMU3_DEP_DEPENDENT && dk != FMU3_DEP_CONSTANT)
                    || (dk != FMU3_DEP_DEPENDENT && !is_float(md->vars[i].type))) {
                    fmi_problem(f, "%s: %s: dependenciesKind %zu not allowed here", what,
                                var_name(md, (size_t)i), j + 1);
                    break;
                }
            }
        }
    }
    return in;
}

/* Dependencies: every one a variable and a known (initial: of Initialization Mode). */
static void check_dependencies(const fmu3_md *md, const fmu3_unknown *u, size_t n, const char *what,
                               const unsigned char *state, const unsigned char *clocked,
                               int initial, fmi_findings *f)
{
    for (size_t k = 0; k < n; k++) {
        int ui = u[k].has_vr ? fmu3_md_index_of_vr(md, u[k].vr) : -1;
        const char *un = ui >= 0 ? var_name(md, (size_t)ui) : "?";
        if (u[k].nbad_deps)
            fmi_problem(f, "%s: %s: %zu dependencies are no value references", what, un,
                        u[k].nbad_deps);
        for (size_t j = 0; j < u[k].ndeps; j++) {
            int d = fmu3_md_index_of_vr(md, u[k].deps[j]);
            if (d < 0) {
                fmi_problem(f, "%s: %s depends on value reference %u, which names no variable",
                            what, un, u[k].deps[j]);
                continue;
            }
            const fmu3_var *v = &md->vars[d];
            int known = v->causality == FMU3_INPUT || v->causality == FMU3_INDEPENDENT;
            if (initial)
                known |= fmu3_initial_effective(v) == FMU3_EXACT;
            else
                known |= state[d] || clocked[d] || v->causality == FMU3_PARAMETER
                         || v->causality == FMU3_STRUCTURAL_PARAMETER;
            if (!known)
                fmi_problem(f, "%s: %s depends on %s, which is not a known%s", what, un,
                            var_name(md, (size_t)d), initial ? " of Initialization Mode" : "");
        }
    }
}

static void check_structure(const fmu3_md *md, fmi_findings *f)
{
    size_t n = md->nvars;
    if (md->nstructure_other)
        fmi_problem(f,
                    "%zu children of ModelStructure are none of Output, "
                    "ContinuousStateDerivative, ClockedState, InitialUnknown, EventIndicator",
                    md->nstructure_other);
    if (md->structure_order_bad)
        fmi_problem(f, "ModelStructure's elements are not in the order Output, "
                       "ContinuousStateDerivative, ClockedState, InitialUnknown, EventIndicator");
    unsigned char *out = mark_list(md, md->outputs, md->noutputs, "Output", 0, f);
    unsigned char *der =
        mark_list(md, md->derivatives, md->nderivatives, "ContinuousStateDerivative", 0, f);
    unsigned char *clk =
        mark_list(md, md->clocked_states, md->nclocked_states, "ClockedState", 0, f);
    unsigned char *ini =
        mark_list(md, md->initial_unknowns, md->ninitial_unknowns, "InitialUnknown", 1, f);
    unsigned char *evi =
        mark_list(md, md->event_indicators, md->nevent_indicators, "EventIndicator", 0, f);
    unsigned char *state = calloc(n + 1, 1);
    if (!out || !der || !clk || !ini || !evi || !state) {
        fmi_problem(f, "out of memory");
        goto done;
    }
    /* the states: what the listed derivatives are derivatives of */
    for (size_t i = 0; i < n; i++) {
        const fmu3_var *v = &md->vars[i];
        if (!der[i])
            continue;
        if (!v->has_derivative) {
            fmi_problem(f, "ContinuousStateDerivative %s has no derivative attribute",
                        var_name(md, i));
            continue;
        }
        if (!is_float(v->type) || v->variability != FMU3_CONTINUOUS)
            fmi_problem(f, "ContinuousStateDerivative %s is not a continuous float",
                        var_name(md, i));
        int s = v->derivative_ok ? fmu3_md_index_of_vr(md, v->derivative) : -1;
        if (s < 0)
            continue; /* reported with the variable */
        if (state[s])
            fmi_problem(f, "state %s has two ContinuousStateDerivatives", var_name(md, (size_t)s));
        state[s] = 1;
        const fmu3_var *sv = &md->vars[s];
        if (sv->causality != FMU3_LOCAL && sv->causality != FMU3_OUTPUT)
            fmi_problem(f, "state %s has causality %s (local or output required)",
                        var_name(md, (size_t)s), fmu3_causality_name(sv->causality));
    }
    for (size_t i = 0; i < n; i++) {
        const fmu3_var *v = &md->vars[i];
        const char *vn = var_name(md, i);
        int is_out = v->causality == FMU3_OUTPUT;
        if (is_out && !out[i])
            fmi_problem(f, "output %s is not listed as Output", vn);
        if (!is_out && out[i])
            fmi_problem(f, "Output lists %s, which is not an output", vn);
        if (v->has_derivative && !der[i])
            fmi_problem(
                f, "%s has a derivative attribute but is no ContinuousStateDerivative (ours)", vn);
        if (evi[i]) {
            if (!is_float(v->type) || v->variability != FMU3_CONTINUOUS)
                fmi_problem(f, "EventIndicator %s is not a continuous float", vn);
            if (v->causality != FMU3_LOCAL && v->causality != FMU3_OUTPUT)
                fmi_problem(f, "EventIndicator %s has causality %s (local or output required)", vn,
                            fmu3_causality_name(v->causality));
        }
        if (clk[i]
            && (v->variability != FMU3_DISCRETE || !v->has_clocks || !v->has_previous
                || v->type == FMU3_CLOCK))
            fmi_problem(f, "ClockedState %s is not a discrete clocked variable with previous", vn);
        fmu3_initial e = fmu3_initial_effective(v);
        int ac = e == FMU3_APPROX || e == FMU3_CALCULATED;
        int need = (is_out && !v->has_clocks && ac) || v->causality == FMU3_CALCULATED_PARAMETER
                   || ((state[i] || der[i]) && ac);
        if (need && !ini[i])
            fmi_problem(f, "InitialUnknown lacks %s (%s, initial %s)", vn,
                        fmu3_causality_name(v->causality), initial_names[e]);
        if (!need && ini[i] && !(v->has_clocks))
            fmi_problem(f,
                        "InitialUnknown lists %s, which is not an unknown of Initialization Mode "
                        "(%s, initial %s%s)",
                        vn, fmu3_causality_name(v->causality), initial_names[e],
                        evi[i] ? ", an event indicator" : "");
    }
    check_dependencies(md, md->outputs, md->noutputs, "Output", state, clk, 0, f);
    check_dependencies(md, md->derivatives, md->nderivatives, "ContinuousStateDerivative", state,
                       clk, 0, f);
    check_dependencies(md, md->initial_unknowns, md->ninitial_unknowns, "InitialUnknown", state,
                       clk, 1, f);
    check_dependencies(md, md->event_indicators, md->nevent_indicators, "EventIndicator", state,
                       clk, 0, f);
done:
    free(out);
    free(der);
    free(clk);
    free(ini);
    free(evi);
    free(state);
}

int fmu3_md_check(const fmu3_md *md, char *err, size_t errsize)
{
    fmi_findings f = {err, errsize, 0, 0};
    if (err && errsize)
        err[0] = '\0';
    check_header(md, &f);
    check_definitions(md, &f);
    check_variables(md, &f);
    check_structure(md, &f);
    return f.count ? -1 : 0;
}

/* ---- the FMU ------------------------------------------------------------------------------ */

void fmu3_close(fmu3_t *fmu)
{
    if (!fmu)
        return;
    if (fmu->library)
        dlclose(fmu->library);
    fmu3_md_free(&fmu->md);
    if (fmu->dir)
        fmi_remove_tree(fmu->dir);
    free(fmu->dir);
    free(fmu->resource_path);
    free(fmu->library_path);
    free(fmu);
}

static void *symbol(void *lib, const char *name)
{
    return dlsym(lib, name);
}

static int find_functions(fmu3_t *fmu, char *err, size_t errsize)
{
    char missing[2048] = "";
    size_t len = 0;
    int need;
    void *p;
#define FMU3_FIND_(n)                            \
    p = symbol(fmu->library, "fmi3" #n);         \
    memcpy(&fmu->fn.n, &p, sizeof p);            \
    if (!p && need && len + 48 < sizeof missing) \
        len += (size_t)snprintf(missing + len, sizeof missing - len, " fmi3" #n);
    need = 1;
    FMU3_COMMON_FUNCTIONS(FMU3_FIND_)
    need = fmu->md.me.present;
    FMU3_ME_FUNCTIONS(FMU3_FIND_)
    need = fmu->md.cs.present;
    FMU3_CS_FUNCTIONS(FMU3_FIND_)
    need = fmu->md.se.present;
    FMU3_SE_FUNCTIONS(FMU3_FIND_)
#undef FMU3_FIND_
    if (len) {
        fmi_seterr(err, errsize, "%s lacks:%s", fmu->library_path, missing);
        return -1;
    }
    return 0;
}

size_t fmu3_count_missing(const fmu3_t *fmu, char *buf, size_t size)
{
    size_t n = 0, len = 0;
    if (buf && size)
        buf[0] = '\0';
#define FMU3_COUNT_(f)                                                  \
    if (!fmu->fn.f) {                                                   \
        n++;                                                            \
        if (buf && len + 48 < size)                                     \
            len += (size_t)snprintf(buf + len, size - len, " fmi3" #f); \
    }
    FMU3_ALL_FUNCTIONS(FMU3_COUNT_)
#undef FMU3_COUNT_
    return n;
}

int fmu3_open(const char *fmu_path, fmu3_t **out, char *err, size_t errsize)
{
    *out = NULL;
    fmi_seterr(err, errsize, "%s", "");
    fmu3_t *fmu = calloc(1, sizeof *fmu);
    if (!fmu) {
        fmi_seterr(err, errsize, "%s: out of memory", fmu_path);
        return -1;
    }
    char perr[512];
    char *md_path = NULL;
    if (fmi_unpack_temp(fmu_path, "shimmy_fmu3", &fmu->dir, err, errsize))
        goto fail;
    size_t n = strlen(fmu->dir) + 64;
    md_path = malloc(n);
    if (!md_path)
        goto fail;
    snprintf(md_path, n, "%s/modelDescription.xml", fmu->dir);
    if (fmu3_md_parse_file(md_path, &fmu->md, perr, sizeof perr)) {
        fmi_seterr(err, errsize, "%s: %s", fmu_path, perr);
        goto fail;
    }
    const fmu3_kind *k = fmu->md.cs.present ? &fmu->md.cs : fmu->md.me.present ? &fmu->md.me : NULL;
    const char *id = k ? k->model_identifier : NULL;
    if (!fmi_c_identifier(id)) {
        fmi_seterr(err, errsize, "%s: no usable modelIdentifier (ModelExchange or CoSimulation)",
                   fmu_path);
        goto fail;
    }
    if (fmu->md.me.present && fmu->md.cs.present
        && (!fmu->md.me.model_identifier || strcmp(fmu->md.me.model_identifier, id))) {
        fmi_seterr(
            err, errsize,
            "%s: ModelExchange and CoSimulation name different binaries (not supported here)",
            fmu_path);
        goto fail;
    }
    n = strlen(fmu->dir) + strlen(id) + 64;
    fmu->library_path = malloc(n);
    fmu->resource_path = malloc(n);
    if (!fmu->library_path || !fmu->resource_path)
        goto fail;
    snprintf(fmu->library_path, n, "%s/binaries/x86_64-linux/%s.so", fmu->dir, id);
    snprintf(fmu->resource_path, n, "%s/resources/", fmu->dir);
    fmu->library = fmi_dlopen(fmu->library_path, err, errsize);
    if (!fmu->library)
        goto fail;
    if (find_functions(fmu, err, errsize))
        goto fail;
    free(md_path);
    *out = fmu;
    return 0;
fail:
    if (err && errsize && !err[0])
        fmi_seterr(err, errsize, "%s: out of memory", fmu_path);
    free(md_path);
    fmu3_close(fmu);
    return -1;
}

int fmu3_check_description(const fmu3_t *fmu, char *err, size_t errsize)
{
    return fmu3_md_check(&fmu->md, err, errsize);
}

const fmu3_var *fmu3_var_by_name(const fmu3_t *fmu, const char *name)
{
    int i = fmu3_md_index(&fmu->md, name);
    return i < 0 ? NULL : &fmu->md.vars[i];
}

fmi3ValueReference fmu3_vr(const fmu3_t *fmu, const char *name)
{
    const fmu3_var *v = fmu3_var_by_name(fmu, name);
    return v && v->has_vr ? v->vr : FMU3_NO_VR;
}

/* ---- the logger ---------------------------------------------------------------------------- */

void fmu3_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                 fmi3String message)
{
    fmu3_log *log = env;
    if (!log)
        return;
    fmi_log_note(log, status, status == fmi3Error || status == fmi3Fatal, category, message);
    if (log->echo)
        fprintf(stderr, "  [fmu3 %d %s] %s\n", (int)status, log->last_category, log->last);
}

void fmu3_log_reset(fmu3_log *log)
{
    fmi_log_reset(log);
}

fmi3Instance fmu3_instantiate_me(const fmu3_t *fmu, const char *name, fmu3_log *log)
{
    return fmu->fn.InstantiateModelExchange(name, fmu->md.instantiation_token, fmu->resource_path,
                                            fmi3False, fmi3True, log, fmu3_logger);
}

fmi3Instance fmu3_instantiate_cs(const fmu3_t *fmu, const char *name, fmu3_log *log)
{
    return fmu->fn.InstantiateCoSimulation(name, fmu->md.instantiation_token, fmu->resource_path,
                                           fmi3False, fmi3True, fmi3False, fmi3False, NULL, 0, log,
                                           fmu3_logger, NULL);
}
