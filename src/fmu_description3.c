/* modelDescription.xml of an FMI 3.0 FMU (written from the standard's chapter 2.4): the same
 * layout as FMI 2.0's, with its variables typed Float64, Int32, Boolean, String and
 * Enumeration, derivatives and dependencies by value reference, the event indicators as
 * variables of the model structure. */
#include <stdio.h>
#include <string.h>

#include "fmu_internal.h"

static void write_variable(FILE *f, const fmu_layout *l, const fmu_var *v)
{
    static const char *const elements[] = {"Float64", "Int32", "Boolean", "String",
                                           "Enumeration"};
    fprintf(f, "    <%s", elements[v->type]);
    fmu_xml_attr(f, "name", v->name);
    fprintf(f, " valueReference=\"%u\"", v->vr);
    fmu_xml_attr(f, "description", v->description);
    fmu_xml_attr(f, "causality", v->causality);
    fmu_xml_attr(f, "variability", v->variability);
    fmu_xml_attr(f, "initial", v->initial);
    if (v->type == FMU_ENUMERATION)
        fmu_xml_attr(f, "declaredType", v->name);
    fmu_xml_attr(f, "unit", v->unit);
    if (v->state_of >= 0)
        fprintf(f, " derivative=\"%u\"", l->var[v->state_of].vr);
    if (v->type != FMU_STRING)
        fmu_write_start(f, v);
    if (v->type == FMU_STRING && v->has_start) {
        fputs("><Start", f);
        fmu_xml_attr(f, "value", v->start_text);
        fputs("/></String>\n", f);
    } else {
        fputs("/>\n", f);
    }
}

static void write_structure(FILE *f, const fmu_layout *l)
{
    fputs("  <ModelStructure>\n", f);
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (strcmp(v->causality, "output") != 0)
            continue;
        fprintf(f, "    <Output valueReference=\"%u\" dependencies=\"", v->vr);
        if (v->source == FMU_STATE)
            fprintf(f, "%u", v->vr);
        else if (strcmp(v->variability, "continuous") == 0)
            fmu_write_knowns(f, l, 1);
        fputs("\"/>\n", f);
    }
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        if (v->source != FMU_DERIVATIVE)
            continue;
        int vel = fmu_velocity_of(l, &l->var[v->state_of]);
        fprintf(f, "    <ContinuousStateDerivative valueReference=\"%u\" dependencies=\"", v->vr);
        if (vel)
            fprintf(f, "%u", l->var[vel - 1].vr);
        else
            fmu_write_knowns(f, l, 1);
        fputs("\"/>\n", f);
    }
    for (int i = 0; i < l->n; i++) {
        const fmu_var *v = &l->var[i];
        int calc = v->initial && strcmp(v->initial, "exact") != 0;
        if ((calc && (strcmp(v->causality, "output") == 0 ||
                      strcmp(v->causality, "calculatedParameter") == 0)) ||
            v->source == FMU_DERIVATIVE)
            fprintf(f, "    <InitialUnknown valueReference=\"%u\"/>\n", v->vr);
    }
    for (int i = 0; i < l->n; i++)
        if (l->var[i].source == FMU_EVENT)
            fprintf(f, "    <EventIndicator valueReference=\"%u\"/>\n", l->var[i].vr);
    fputs("  </ModelStructure>\n", f);
}

int fmu_write_description3(FILE *f, const shimmy_config *cfg, const fmu_layout *l,
                           const char *identifier, const char *model_name)
{
    char guid[40];
    fmu_guid(cfg, l->airframe_inputs, 3, guid);
    const char *caps = " canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\""
                       " providesDirectionalDerivatives=\"false\""
                       " providesAdjointDerivatives=\"false\"";
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\"", f);
    fmu_xml_attr(f, "modelName", model_name);
    fmu_xml_attr(f, "instantiationToken", guid);
    fmu_xml_attr(f, "description", fmu_model_text(l));
    fputs(" generationTool=\"shimmy " SHIMMY_VERSION_STRING
          "\" variableNamingConvention=\"structured\">\n", f);
    fputs("  <ModelExchange", f);
    fmu_xml_attr(f, "modelIdentifier", identifier);
    fprintf(f, " needsCompletedIntegratorStep=\"false\"%s/>\n", caps);
    fputs("  <CoSimulation", f);
    fmu_xml_attr(f, "modelIdentifier", identifier);
    fprintf(f, " canHandleVariableCommunicationStepSize=\"true\" hasEventMode=\"false\""
               " providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\""
               " maxOutputDerivativeOrder=\"0\"%s/>\n", caps);
    fmu_write_definitions(f, cfg, l);
    fputs("  <ModelVariables>\n", f);
    for (int i = 0; i < l->n; i++)
        write_variable(f, l, &l->var[i]);
    fputs("  </ModelVariables>\n", f);
    write_structure(f, l);
    fputs("</fmiModelDescription>\n", f);
    return ferror(f) ? SHIMMY_EIO : SHIMMY_OK;
}
