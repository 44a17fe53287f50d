/* modelDescription.xml of an FMU (FMI 2.0, written from the standard's section 2.2): the
 * layout's variables with their units, the enumerations of the configuration's choices, the
 * model structure with its dependencies. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fmu_internal.h"

/* ---- units: the registry's notation to SI exponents ---- */

typedef struct {
    const char *name;
    fmu_unit u;
} unit_atom;

static const unit_atom atoms[] = {
    {"kg", {1, 0, 0, 0, 1.0}},  {"m", {0, 1, 0, 0, 1.0}},  {"s", {0, 0, 1, 0, 1.0}},
    {"rad", {0, 0, 0, 1, 1.0}}, {"N", {1, 1, -2, 0, 1.0}}, {"Pa", {1, -1, -2, 0, 1.0}},
    {"J", {1, 2, -2, 0, 1.0}},  {"W", {1, 2, -3, 0, 1.0}},
    {"deg", {0, 0, 0, 1, 0.017453292519943295}},
    {"g", {0, 1, -2, 0, 9.80665}}, {"1", {0, 0, 0, 0, 1.0}}};

/* One factor "name" or "name^k" raised to sign. */
static int unit_factor(const char *tok, size_t n, int sign, fmu_unit *u)
{
    char name[16];
    int power = 1;
    const char *caret = memchr(tok, '^', n);
    size_t len = caret ? (size_t)(caret - tok) : n;
    if (len == 0 || len >= sizeof name)
        return 0;
    memcpy(name, tok, len);
    name[len] = 0;
    if (caret && sscanf(caret + 1, "%d", &power) != 1)
        return 0;
    for (size_t i = 0; i < sizeof atoms / sizeof atoms[0]; i++) {
        if (strcmp(atoms[i].name, name) != 0)
            continue;
        int p = sign * power;
        u->kg += p * atoms[i].u.kg;
        u->m += p * atoms[i].u.m;
        u->s += p * atoms[i].u.s;
        u->rad += p * atoms[i].u.rad;
        u->factor *= pow(atoms[i].u.factor, p);
        return 1;
    }
    return 0;
}

int fmu_unit_parse(const char *text, fmu_unit *u)
{
    *u = (fmu_unit){0, 0, 0, 0, 1.0};
    int sign = 1;
    const char *p = text;
    while (*p) {
        if (*p == ' ') {
            p++;
            continue;
        }
        if (*p == '/') {
            if (sign < 0)
                return 0; /* one denominator */
            sign = -1;
            p++;
            continue;
        }
        size_t n = strcspn(p, " /");
        if (!unit_factor(p, n, sign, u))
            return 0;
        p += n;
    }
    return 1;
}

/* ---- XML ---- */

void fmu_xml_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\n': fputs(" ", f); break;
        default: fputc(*s, f);
        }
    }
}

void fmu_xml_attr(FILE *f, const char *name, const char *value)
{
    if (!value)
        return;
    fprintf(f, " %s=\"", name);
    fmu_xml_text(f, value);
    fputc('"', f);
}

void fmu_write_units(FILE *f, const fmu_layout *l)
{
    fputs("  <UnitDefinitions>\n", f);
    for (int i = 0; i < l->n; i++) {
        const char *u = l->var[i].unit;
        int seen = 0;
        for (int j = 0; u && j < i && !seen; j++)
            seen = l->var[j].unit && strcmp(l->var[j].unit, u) == 0;
        fmu_unit su;
        if (!u || seen || !fmu_unit_parse(u, &su))
            continue;
        fputs("    <Unit", f);
        fmu_xml_attr(f, "name", u);
        fputs("><BaseUnit", f);
        const int exps[4] = {su.kg, su.m, su.s, su.rad};
        const char *names[4] = {"kg", "m", "s", "rad"};
        for (int k = 0; k < 4; k++)
            if (exps[k])
                fprintf(f, " %s=\"%d\"", names[k], exps[k]);
        if (su.factor != 1.0)
            fprintf(f, " factor=\"%.17g\"", su.factor);
        fputs("/></Unit>\n", f);
    }
    fputs("  </UnitDefinitions>\n", f);
}

void fmu_write_types(FILE *f, const fmu_layout *l)
{
    /* FMI 2.0: SimpleType/Enumeration; FMI 3.0: EnumerationType */
    const char *open = l->fmi == 3 ? "    <EnumerationType" : "    <SimpleType";
    const char *close = l->fmi == 3 ? "</EnumerationType>\n" : "</Enumeration></SimpleType>\n";
    fputs("  <TypeDefinitions>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (v->type != FMU_ENUMERATION)
            continue;
        const shimmy_param *p = shimmy_param_at(v->index);
        fputs(open, f);
        fmu_xml_attr(f, "name", v->name);
        fputs(l->fmi == 3 ? ">" : "><Enumeration>", f);
        for (int k = 0; p->choices[k]; k++) {
            fputs("<Item", f);
            fmu_xml_attr(f, "name", p->choices[k]);
            fprintf(f, " value=\"%d\"/>", k + 1);
        }
        fputs(close, f);
    }
    fputs("  </TypeDefinitions>\n", f);
}

void fmu_write_start(FILE *f, const fmu_var *v)
{
    if (!v->has_start)
        return;
    switch (v->type) {
    case FMU_REAL: fprintf(f, " start=\"%.17g\"", v->start); break;
    case FMU_INTEGER: fprintf(f, " start=\"%d\"", (int)v->start); break;
    case FMU_ENUMERATION: fprintf(f, " start=\"%d\"", (int)v->start + 1); break;
    case FMU_BOOLEAN: fprintf(f, " start=\"%s\"", v->start != 0 ? "true" : "false"); break;
    case FMU_STRING: fmu_xml_attr(f, "start", v->start_text); break;
    }
}

static void write_variables(FILE *f, const fmu_layout *l)
{
    static const char *const elements[] = {"Real", "Integer", "Boolean", "String", "Enumeration"};
    fputs("  <ModelVariables>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        fprintf(f, "    <!-- %d -->\n    <ScalarVariable", i + 1);
        fmu_xml_attr(f, "name", v->name);
        fprintf(f, " valueReference=\"%u\"", v->vr);
        fmu_xml_attr(f, "description", v->description);
        fmu_xml_attr(f, "causality", v->causality);
        fmu_xml_attr(f, "variability", v->variability);
        fmu_xml_attr(f, "initial", v->initial);
        fprintf(f, ">\n      <%s", elements[v->type]);
        if (v->type == FMU_ENUMERATION)
            fmu_xml_attr(f, "declaredType", v->name);
        fmu_xml_attr(f, "unit", v->unit);
        fmu_write_start(f, v);
        if (v->state_of >= 0)
            fprintf(f, " derivative=\"%d\"", v->state_of + 1);
        fputs("/>\n    </ScalarVariable>\n", f);
    }
    fputs("  </ModelVariables>\n", f);
}

/* The knowns an output or a derivative may depend on, as 1-based indices (FMI 2.0) or value
 * references (FMI 3.0): the mechanical states (not the energy integrals, which feed nothing
 * back) and the inputs. */
void fmu_write_knowns(FILE *f, const fmu_layout *l, int by_vr)
{
    const char *sep = "";
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        int energy = v->source == FMU_STATE &&
                     (strstr(v->name, "dissipation") || strcmp(v->name, "work_aircraft") == 0);
        if ((v->source == FMU_STATE && !energy) || v->source == FMU_INPUT) {
            fprintf(f, "%s%u", sep, by_vr ? v->vr : (unsigned)i + 1);
            sep = " ";
        }
    }
}

/* der(q) = q_dot: 1 + the variable index of the velocity state of a position state, 0 if
 * none. */
int fmu_velocity_of(const fmu_layout *l, const fmu_var *state)
{
    char name[FMU_NAME_MAX + 8];
    snprintf(name, sizeof name, "%s_dot", state->name);
    for (int i = 0; i < l->n; i++)
        if (l->var[i].source == FMU_STATE && strcmp(l->var[i].name, name) == 0)
            return i + 1;
    return 0;
}

static void write_structure(FILE *f, const fmu_layout *l)
{
    fputs("  <ModelStructure>\n    <Outputs>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (strcmp(v->causality, "output") != 0)
            continue;
        fprintf(f, "      <Unknown index=\"%d\" dependencies=\"", i + 1);
        if (v->source == FMU_STATE)
            fprintf(f, "%d", i + 1);
        else if (strcmp(v->variability, "continuous") == 0)
            fmu_write_knowns(f, l, 0);
        fputs("\"/>\n", f);
    }
    fputs("    </Outputs>\n    <Derivatives>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (v->source != FMU_DERIVATIVE)
            continue;
        int vel = fmu_velocity_of(l, &l->var[v->state_of]);
        fprintf(f, "      <Unknown index=\"%d\" dependencies=\"", i + 1);
        if (vel)
            fprintf(f, "%d", vel);
        else
            fmu_write_knowns(f, l, 0);
        fputs("\"/>\n", f);
    }
    fputs("    </Derivatives>\n    <InitialUnknowns>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        int calc = v->initial && strcmp(v->initial, "exact") != 0;
        if ((calc && (strcmp(v->causality, "output") == 0 ||
                      strcmp(v->causality, "calculatedParameter") == 0)) ||
            v->source == FMU_DERIVATIVE)
            fprintf(f, "      <Unknown index=\"%d\"/>\n", i + 1);
    }
    fputs("    </InitialUnknowns>\n  </ModelStructure>\n", f);
}

const char *fmu_model_text(const fmu_layout *l)
{
    return l->landing ? "Main landing gear at touchdown: slip-spin friction of an elliptic "
                        "spot, the wheel's spin-up, shock strut and tyre (shimmy)"
                      : "Main landing gear at touchdown: slip-spin friction of an elliptic "
                        "spot and the wheel's spin-up under a given load (shimmy)";
}

void fmu_write_definitions(FILE *f, const shimmy_config *cfg, const fmu_layout *l)
{
    fmu_write_units(f, l);
    fmu_write_types(f, l);
    fputs("  <LogCategories>\n    <Category name=\"logStatusError\" description=\"errors\"/>\n"
          "    <Category name=\"logEvents\" description=\"spin-up, lift-off, bottoming\"/>\n"
          "    <Category name=\"logCalls\" description=\"every FMI call\"/>\n  </LogCategories>\n", f);
    fprintf(f, "  <DefaultExperiment startTime=\"0\" stopTime=\"%.17g\" tolerance=\"%.17g\" "
               "stepSize=\"%.17g\"/>\n",
            cfg->run.t_end, cfg->run.rtol, cfg->run.output_step);
}

int fmu_write_description(FILE *f, const shimmy_config *cfg, const fmu_layout *l,
                          const char *identifier, const char *model_name)
{
    char guid[40];
    fmu_guid(cfg, l->airframe_inputs, l->fmi, guid);
    const char *caps = " canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\""
                       " canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"";
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\"", f);
    fmu_xml_attr(f, "modelName", model_name);
    fmu_xml_attr(f, "guid", guid);
    fmu_xml_attr(f, "description", fmu_model_text(l));
    fputs(" generationTool=\"shimmy " SHIMMY_VERSION_STRING "\" variableNamingConvention=\"structured\"", f);
    fprintf(f, " numberOfEventIndicators=\"%d\">\n", l->nevents);
    fputs("  <ModelExchange", f);
    fmu_xml_attr(f, "modelIdentifier", identifier);
    fprintf(f, " completedIntegratorStepNotNeeded=\"true\"%s/>\n", caps);
    fputs("  <CoSimulation", f);
    fmu_xml_attr(f, "modelIdentifier", identifier);
    fprintf(f, " canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\""
               " maxOutputDerivativeOrder=\"0\"%s/>\n", caps);
    fmu_write_definitions(f, cfg, l);
    write_variables(f, l);
    write_structure(f, l);
    fputs("</fmiModelDescription>\n", f);
    return ferror(f) ? SHIMMY_EIO : SHIMMY_OK;
}
