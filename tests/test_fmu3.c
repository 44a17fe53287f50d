/* The FMI 3.0 export (`shimmy fmu CONFIG --fmi 3`), through the project's own FMI 3.0 importer
 * (fmi3_import.c): every FMU figure here comes from dlopen'ed fmi3 calls; the references are the
 * files of `shimmy simulate` (timeseries.csv, summary.json), run as a separate process, and the
 * FMI 2.0 FMU of the same configuration through the FMI 2.0 importer (fmi_import.c).
 *  1. the checker of FMI 3.0 descriptions (a small description, broken copies of it, the real
 *     ones broken in memory); the three FMUs' descriptions against the standard's rules, the
 *     export's promises and their FMI 2.0 twins; the archive's files; the counts the binary
 *     reports;
 *  2. Co-Simulation: RG-1 at 1 ms (steps ending on k h, and t += h) and RG-1L with the airframe
 *     inside at 0.5 ms against simulate, to the bit; FMI 3.0 against FMI 2.0, to the bit (also
 *     with varying steps); the experiment's tolerance; parameters set through the FMI against
 *     simulate --set; the initial unknowns in Initialization Mode;
 *  3. Model Exchange: the right-hand side, event indicators and outputs against FMI 2.0's; a
 *     CVODE loop (BDF, difference-quotient Jacobian, root finding on fmi3GetEventIndicators,
 *     FMI 3.0's event handling) over the touchdown of RG-1 and RG-1L;
 *  4. FMU states: get/set, serialize into a second instance (CS and ME), refused where they do
 *     not belong; two instances in turn; fmi3Reset; start values read back; the independent
 *     variable, Initialization Mode's ME calls; logging (loggingOn, fmi3SetDebugLogging, the
 *     categories);
 *  5. error paths: each returns fmi3Error (or NULL), logs, and the process goes on;
 *  6. the coupled airframe of docs/fmu.md through FMI 3.0: first order in h to the two-mass
 *     model, and the same numbers as through FMI 2.0.
 * SHIMMY_BIN (the CLI) and SHIMMY_SOURCE_DIR come from ctest; SHIMMY_FMU_ECHO=1 prints the FMUs'
 * log messages; SHIMMY_FMU_KEEP=1 keeps the work directory. */
#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "check.h"
#include "fmi3_import.h"
#include "fmi_import.h"
#include "fmu_testing.h"
#include "slurp.h"

static char workdir[PATH_MAX];
static int echo_logs;
static fmu3_t *rg1, *rg1l_in, *rg1l_int;         /* FMI 3.0 */
static fmu_t *rg1_v2, *rg1l_in_v2, *rg1l_int_v2; /* their FMI 2.0 twins */

/* ---- environment, commands, files ------------------------------------------------------ */

/* Runs the formatted shell command in the work directory (fmut_vshell). */
static int shell(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = fmut_vshell(workdir, fmt, ap);
    va_end(ap);
    return rc;
}

static series sim_rg1, sim_rg1_8, sim_rg1l, sim_rg1l_8;
static char *sum_rg1, *sum_rg1_8, *sum_rg1l, *sum_rg1l_8;

/* ---- instances ---------------------------------------------------------------------------- */

typedef struct {
    const fmu3_t *fmu;
    fmi3Instance c;
    int me;
    int initialized;  /* init3 succeeded: fmi3Terminate before fmi3FreeInstance */
    int next_defined; /* ME: the last event iteration defined a time event */
    double next_time;
    fmu3_log log; /* lives as long as the instance (the logger's environment) */
} inst3;

static inst3 *inst_new(const fmu3_t *fmu, int me, const char *name)
{
    inst3 *in = calloc(1, sizeof *in);
    in->fmu = fmu;
    in->me = me;
    in->log.echo = echo_logs;
    in->c =
        me ? fmu3_instantiate_me(fmu, name, &in->log) : fmu3_instantiate_cs(fmu, name, &in->log);
    CHECK(in->c != NULL, "fmi3Instantiate%s %s: %s", me ? "ModelExchange" : "CoSimulation", name,
          in->log.last);
    if (!in->c) {
        free(in);
        return NULL;
    }
    return in;
}

static void inst_free(inst3 *in)
{
    if (!in)
        return;
    if (in->c && in->initialized && !in->log.errors) {
        fmi3Status st = in->fmu->fn.Terminate(in->c);
        CHECK(st == fmi3OK, "fmi3Terminate: %d: %s", (int)st, in->log.last);
    }
    if (in->c)
        in->fmu->fn.FreeInstance(in->c);
    free(in);
}

static fmi3ValueReference need_vr(const fmu3_t *fmu, const char *name)
{
    fmi3ValueReference vr = fmu3_vr(fmu, name);
    CHECK(vr != FMU3_NO_VR, "the FMU has no variable %s", name);
    return vr;
}

static int vrs_of(const fmu3_t *fmu, const char *const *names, size_t n, fmi3ValueReference *vr)
{
    int rc = 0;
    for (size_t i = 0; i < n; i++)
        if ((vr[i] = need_vr(fmu, names[i])) == FMU3_NO_VR)
            rc = -1;
    return rc;
}

static double get_f64(inst3 *in, const char *name)
{
    fmi3ValueReference vr = need_vr(in->fmu, name);
    double v = NAN;
    if (vr == FMU3_NO_VR)
        return v;
    fmi3Status st = in->fmu->fn.GetFloat64(in->c, &vr, 1, &v, 1);
    CHECK(st == fmi3OK, "fmi3GetFloat64 %s: %d: %s", name, (int)st, in->log.last);
    return v;
}

static int set_f64(inst3 *in, const char *name, double v)
{
    fmi3ValueReference vr = need_vr(in->fmu, name);
    if (vr == FMU3_NO_VR)
        return -1;
    fmi3Status st = in->fmu->fn.SetFloat64(in->c, &vr, 1, &v, 1);
    CHECK(st == fmi3OK, "fmi3SetFloat64 %s = %g: %d: %s", name, v, (int)st, in->log.last);
    return st == fmi3OK ? 0 : -1;
}

static int get_i32(inst3 *in, const char *name)
{
    fmi3ValueReference vr = need_vr(in->fmu, name);
    fmi3Int32 v = INT32_MIN;
    fmi3Status st = vr == FMU3_NO_VR ? fmi3Error : in->fmu->fn.GetInt32(in->c, &vr, 1, &v, 1);
    CHECK(st == fmi3OK, "fmi3GetInt32 %s: %d: %s", name, (int)st, in->log.last);
    return v;
}

static int get_bool(inst3 *in, const char *name)
{
    fmi3ValueReference vr = need_vr(in->fmu, name);
    fmi3Boolean v = fmi3False;
    fmi3Status st = vr == FMU3_NO_VR ? fmi3Error : in->fmu->fn.GetBoolean(in->c, &vr, 1, &v, 1);
    CHECK(st == fmi3OK, "fmi3GetBoolean %s: %d: %s", name, (int)st, in->log.last);
    return v;
}

/* ME: the event iteration of Event Mode (fmi3UpdateDiscreteStates until no update is needed);
 * *changed: the continuous states changed. */
static fmi3Status event_iteration(inst3 *in, int *changed, int *terminate)
{
    fmi3Boolean need = fmi3True, term = fmi3False, nominals = fmi3False, values = fmi3False,
                defined = fmi3False;
    double next = 0;
    fmi3Status st = fmi3OK;
    int iterations = 0;
    *changed = 0;
    *terminate = 0;
    while (st == fmi3OK && need && !term && iterations < 100) {
        st = in->fmu->fn.UpdateDiscreteStates(in->c, &need, &term, &nominals, &values, &defined,
                                              &next);
        *changed |= values;
        iterations++;
    }
    CHECK(st == fmi3OK && iterations < 100, "fmi3UpdateDiscreteStates: %d after %d: %s", (int)st,
          iterations, in->log.last);
    *terminate = term;
    in->next_defined = defined;
    in->next_time = next;
    return st;
}

/* fmi3EnterInitializationMode (tolerance as given, start 0, stop if > 0), Exit; for ME the event
 * iteration and fmi3EnterContinuousTimeMode. */
static int init3_tol(inst3 *in, int tol_defined, double tol, double stop)
{
    const fmu3_api *f = &in->fmu->fn;
    fmi3Status st =
        f->EnterInitializationMode(in->c, tol_defined, tol, 0.0, stop > 0, stop > 0 ? stop : 0.0);
    if (st == fmi3OK)
        st = f->ExitInitializationMode(in->c);
    if (st == fmi3OK && in->me) {
        int changed, terminate;
        st = event_iteration(in, &changed, &terminate);
        if (st == fmi3OK)
            st = f->EnterContinuousTimeMode(in->c);
    }
    CHECK(st == fmi3OK, "initialization: %d: %s", (int)st, in->log.last);
    in->initialized = st == fmi3OK;
    return st == fmi3OK ? 0 : -1;
}

static int init3(inst3 *in, double stop)
{
    return init3_tol(in, 0, 0.0, stop);
}

/* ---- FMI 2.0 instances, for the comparisons ---------------------------------------------- */

typedef struct {
    const fmu_t *fmu;
    fmi2Component c;
    int initialized;
    fmu_log log;
    fmi2CallbackFunctions cb;
} inst2;

static inst2 *inst2_new(const fmu_t *fmu, fmi2Type kind, const char *name)
{
    inst2 *in = calloc(1, sizeof *in);
    in->fmu = fmu;
    in->log.echo = echo_logs;
    in->cb = fmu_callbacks(&in->log);
    in->c = fmu_instantiate(fmu, kind, name, &in->cb);
    CHECK(in->c != NULL, "fmi2Instantiate %s: %s", name, in->log.last);
    if (!in->c) {
        free(in);
        return NULL;
    }
    return in;
}

static void inst2_free(inst2 *in)
{
    if (!in)
        return;
    if (in->c && in->initialized && !in->log.errors)
        in->fmu->fn.Terminate(in->c);
    if (in->c)
        in->fmu->fn.FreeInstance(in->c);
    free(in);
}

static int inst2_set_real(inst2 *in, const char *name, double v)
{
    fmi2ValueReference vr = fmu_vr(in->fmu, name);
    int ok = vr != FMU_NO_VR && in->fmu->fn.SetReal(in->c, &vr, 1, &v) == fmi2OK;
    CHECK(ok, "fmi2SetReal %s: %s", name, in->log.last);
    return ok ? 0 : -1;
}

static int inst2_init(inst2 *in, int me, double stop)
{
    fmi2Status st = fmut_fmi2_init(&in->fmu->fn, in->c, me, fmi2True, stop);
    CHECK(st == fmi2OK, "FMI 2.0 initialization: %d: %s", (int)st, in->log.last);
    in->initialized = st == fmi2OK;
    return st == fmi2OK ? 0 : -1;
}

/* ---- 1. model descriptions ---------------------------------------------------------------- */

static const char mini_xml[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"mini\" instantiationToken=\"{0}\"\n"
    "  variableNamingConvention=\"structured\">\n"
    " <ModelExchange modelIdentifier=\"mini\" canGetAndSetFMUState=\"true\"/>\n"
    " <CoSimulation modelIdentifier=\"mini\" canHandleVariableCommunicationStepSize=\"true\"/>\n"
    " <UnitDefinitions><Unit name=\"m\"><BaseUnit m=\"1\"/></Unit>\n"
    "  <Unit name=\"m/s\"><BaseUnit m=\"1\" s=\"-1\"/></Unit>"
    "<Unit name=\"kg\"><BaseUnit kg=\"1\"/></Unit>\n"
    " </UnitDefinitions>\n"
    " <TypeDefinitions><Float64Type name=\"Len\" unit=\"m\"/>\n"
    "  <EnumerationType name=\"Mode\"><Item name=\"a\" value=\"1\"/><Item name=\"b\" "
    "value=\"2\"/></EnumerationType>\n"
    " </TypeDefinitions>\n"
    " <LogCategories><Category name=\"logEvents\"/></LogCategories>\n"
    " <DefaultExperiment startTime=\"0\" stopTime=\"1\" tolerance=\"1e-6\" stepSize=\"1e-3\"/>\n"
    " <ModelVariables>\n"
    "  <Float64 name=\"time\" valueReference=\"0\" causality=\"independent\" "
    "variability=\"continuous\"/>\n"
    "  <Float64 name=\"x\" valueReference=\"1\" causality=\"output\" initial=\"exact\" unit=\"m\" "
    "start=\"0\"/>\n"
    "  <Float64 name=\"der(x)\" valueReference=\"2\" unit=\"m/s\" derivative=\"1\"/>\n"
    "  <Float64 name=\"u\" valueReference=\"3\" causality=\"input\" unit=\"m/s\" start=\"1\"/>\n"
    "  <Float64 name=\"p.m\" valueReference=\"4\" causality=\"parameter\" variability=\"fixed\" "
    "unit=\"kg\" start=\"2\"/>\n"
    "  <Enumeration name=\"p.mode\" valueReference=\"5\" causality=\"parameter\" "
    "declaredType=\"Mode\" start=\"1\"/>\n"
    "  <Float64 name=\"y\" valueReference=\"6\" causality=\"output\" unit=\"m\"/>\n"
    "  <Boolean name=\"flag\" valueReference=\"7\" causality=\"output\"/>\n"
    "  <Float64 name=\"m2\" valueReference=\"8\" causality=\"calculatedParameter\" unit=\"kg\"/>\n"
    "  <String name=\"label\" valueReference=\"9\" causality=\"parameter\"><Start "
    "value=\"t\"/></String>\n"
    "  <Float64 name=\"event.z\" valueReference=\"10\"/>\n"
    "  <Int32 name=\"count\" valueReference=\"11\" causality=\"output\"/>\n"
    "  <Int32 name=\"p.n\" valueReference=\"12\" causality=\"parameter\" start=\"3\"/>\n"
    " </ModelVariables>\n"
    " <ModelStructure>\n"
    "  <Output valueReference=\"1\"/>\n"
    "  <Output valueReference=\"6\" dependencies=\"1 3\" dependenciesKind=\"dependent "
    "constant\"/>\n"
    "  <Output valueReference=\"7\" dependencies=\"\"/>\n"
    "  <Output valueReference=\"11\" dependencies=\"\"/>\n"
    "  <ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 3\"/>\n"
    "  <InitialUnknown valueReference=\"2\" dependencies=\"1 3 4\"/>\n"
    "  <InitialUnknown valueReference=\"6\"/>\n"
    "  <InitialUnknown valueReference=\"7\"/>\n"
    "  <InitialUnknown valueReference=\"8\" dependencies=\"4\"/>\n"
    "  <InitialUnknown valueReference=\"11\"/>\n"
    "  <EventIndicator valueReference=\"10\" dependencies=\"1\"/>\n"
    " </ModelStructure>\n"
    "</fmiModelDescription>\n";

/* mini_xml with the first `from` replaced by `to`: it parses, and the checker fails with `want`
 * in its message. */
static void expect_broken(const char *from, const char *to, const char *want)
{
    size_t n = 0;
    char *xml = fmut_mutate(mini_xml, from, to, &n);
    CHECK(xml != NULL, "mutation source \"%s\" not in the mini description", from);
    if (!xml)
        return;
    fmu3_md md;
    char err[4096];
    int rc = fmu3_md_parse_memory(xml, n, &md, err, sizeof err);
    CHECK(rc == 0, "mutated description parses: %s", err);
    if (!rc) {
        rc = fmu3_md_check(&md, err, sizeof err);
        CHECK(rc != 0 && strstr(err, want),
              "\"%s\" -> \"%s\": want a failure with \"%s\", got %d: %s", from, to, want, rc, err);
        fmu3_md_free(&md);
    }
    free(xml);
}

static void test_checker(void)
{
    fmu3_md md;
    char err[4096];
    int rc = fmu3_md_parse_memory(mini_xml, strlen(mini_xml), &md, err, sizeof err);
    CHECK(rc == 0, "mini: %s", err);
    if (rc)
        return;
    CHECK(fmu3_md_check(&md, err, sizeof err) == 0, "the mini description is consistent: %s", err);
    CHECK(md.nvars == 13 && md.noutputs == 4 && md.nderivatives == 1 && md.ninitial_unknowns == 5
              && md.nevent_indicators == 1 && md.ntypes == 2 && md.types[1].nitems == 2
              && md.nunits == 3 && md.ncategories == 1,
          "mini parsed: %zu vars, %zu outputs, %zu initial unknowns, %zu types", md.nvars,
          md.noutputs, md.ninitial_unknowns, md.ntypes);
    const fmu3_var *v = md.vars;
    CHECK(v[2].has_derivative && v[2].derivative_ok && v[2].derivative == 1
              && v[2].variability == FMU3_CONTINUOUS && v[2].causality == FMU3_LOCAL,
          "der(x): derivative = the vr of x, local, continuous by default");
    CHECK(v[7].type == FMU3_BOOLEAN && v[7].variability == FMU3_DISCRETE && !v[7].variability_given
              && v[8].variability == FMU3_FIXED && v[5].type == FMU3_ENUMERATION
              && v[5].start_real == 1 && v[12].type == FMU3_INT32 && v[12].start_real == 3,
          "the defaults of variability: Boolean discrete, calculatedParameter fixed");
    CHECK(v[9].type == FMU3_STRING && v[9].start && !strcmp(v[9].start, "t")
              && v[9].nstart_elems == 1 && !v[9].start_attribute,
          "a String's start from its <Start> child");
    CHECK(fmu3_initial_effective(&v[3]) == FMU3_EXACT
              && fmu3_initial_effective(&v[6]) == FMU3_CALCULATED
              && fmu3_initial_effective(&v[0]) == FMU3_INITIAL_NONE
              && fmu3_initial_effective(&v[8]) == FMU3_CALCULATED,
          "the default initial: input exact, output calculated, independent none");
    CHECK(md.outputs[1].kinds_given && md.outputs[1].nkinds == 2
              && md.outputs[1].kinds[1] == FMU3_DEP_CONSTANT && md.outputs[2].deps_given
              && md.outputs[2].ndeps == 0 && !md.outputs[0].deps_given
              && md.event_indicators[0].vr == 10,
          "ModelStructure details");
    CHECK(md.me.present && md.cs.present && !md.se.present && md.me.can_get_and_set_fmu_state
              && !md.me.can_serialize_fmu_state
              && md.cs.can_handle_variable_communication_step_size,
          "capability flags");
    fmu3_md_free(&md);
    CHECK(fmu3_md_parse_memory("<a><b></a>", 10, &md, err, sizeof err) != 0 && *err,
          "malformed XML refused: %s", err);
    const char *other = "<fmiModel/>";
    CHECK(fmu3_md_parse_memory(other, strlen(other), &md, err, sizeof err) != 0 && *err,
          "another root refused: %s", err);

    /* value references: unique over all variables (FMI 3.0), not only per type */
    expect_broken("name=\"y\" valueReference=\"6\"", "name=\"y\" valueReference=\"4\"",
                  "value reference 4");
    expect_broken("name=\"flag\" valueReference=\"7\"", "name=\"flag\" valueReference=\"1\"",
                  "value reference 1 of Boolean flag already used by Float64 x");
    expect_broken("name=\"p.n\" valueReference=\"12\"", "name=\"p.n\" valueReference=\"5\"",
                  "value reference 5 of Int32 p.n already used by Enumeration p.mode");
    expect_broken("name=\"count\" valueReference=\"11\"", "name=\"count\" valueReference=\"-1\"",
                  "count has no valueReference");
    /* ModelStructure */
    expect_broken("<Output valueReference=\"6\"", "<Output valueReference=\"60\"",
                  "valueReference 60 names no variable");
    expect_broken("<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 3\"/>",
                  "<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 30\"/>",
                  "depends on value reference 30");
    expect_broken("<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 3\"/>",
                  "<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 x\"/>",
                  "1 dependencies are no value references");
    expect_broken("<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 3\"/>", "",
                  "der(x) has a derivative attribute but is no ContinuousStateDerivative");
    expect_broken("<ContinuousStateDerivative valueReference=\"2\" dependencies=\"1 3\"/>",
                  "<ContinuousStateDerivative valueReference=\"6\"/>",
                  "ContinuousStateDerivative y has no derivative attribute");
    expect_broken("derivative=\"1\"", "derivative=\"7\"",
                  "der(x): derivative of flag, which is not a continuous float");
    expect_broken("derivative=\"1\"", "derivative=\"99\"", "derivative names no variable");
    expect_broken("derivative=\"1\"", "derivative=\"3\"", "state u has causality input");
    expect_broken("<Output valueReference=\"11\" dependencies=\"\"/>", "",
                  "output count is not listed as Output");
    expect_broken(
        "<Output valueReference=\"11\" dependencies=\"\"/>",
        "<Output valueReference=\"11\" dependencies=\"\"/><Output valueReference=\"10\"/>",
        "Output lists event.z, which is not an output");
    expect_broken("<Output valueReference=\"1\"/>",
                  "<Output valueReference=\"1\"/><Output valueReference=\"1\"/>",
                  "Output: x listed twice");
    expect_broken("<EventIndicator valueReference=\"10\"", "<EventIndicator valueReference=\"7\"",
                  "EventIndicator flag is not a continuous float");
    expect_broken("<EventIndicator valueReference=\"10\"", "<EventIndicator valueReference=\"3\"",
                  "EventIndicator u has causality input");
    expect_broken("<InitialUnknown valueReference=\"11\"/>",
                  "<InitialUnknown valueReference=\"11\"/><InitialUnknown valueReference=\"10\"/>",
                  "InitialUnknown lists event.z");
    expect_broken("<InitialUnknown valueReference=\"8\" dependencies=\"4\"/>", "",
                  "InitialUnknown lacks m2");
    expect_broken("<InitialUnknown valueReference=\"2\" dependencies=\"1 3 4\"/>", "",
                  "InitialUnknown lacks der(x)");
    expect_broken("<InitialUnknown valueReference=\"11\"/>",
                  "<InitialUnknown valueReference=\"11\"/><InitialUnknown valueReference=\"1\"/>",
                  "InitialUnknown lists x");
    expect_broken("<InitialUnknown valueReference=\"8\" dependencies=\"4\"/>",
                  "<InitialUnknown valueReference=\"8\" dependencies=\"6\"/>",
                  "m2 depends on y, which is not a known of Initialization Mode");
    expect_broken("dependencies=\"1 3\" dependenciesKind", "dependencies=\"1 8\" dependenciesKind",
                  "y depends on m2, which is not a known");
    expect_broken("dependenciesKind=\"dependent constant\"", "dependenciesKind=\"dependent\"",
                  "1 dependenciesKind for 2 dependencies");
    expect_broken("dependenciesKind=\"dependent constant\"",
                  "dependenciesKind=\"dependent sometimes\"", "dependenciesKind 2 not allowed");
    expect_broken("<InitialUnknown valueReference=\"8\" dependencies=\"4\"/>",
                  "<InitialUnknown valueReference=\"8\" dependencies=\"4\" "
                  "dependenciesKind=\"fixed\"/>",
                  "InitialUnknown: m2: dependenciesKind 1 not allowed");
    expect_broken("<EventIndicator valueReference=\"10\" dependencies=\"1\"/>",
                  "<EventIndicator valueReference=\"10\" dependencies=\"1\"/><Outputs><Unknown "
                  "index=\"2\"/></Outputs>",
                  "children of ModelStructure are none of");
    expect_broken("<Output valueReference=\"1\"/>",
                  "<InitialUnknown valueReference=\"6\"/><Output valueReference=\"1\"/>",
                  "not in the order Output");
    /* causality, variability, initial, start */
    expect_broken("causality=\"input\" unit=\"m/s\"",
                  "causality=\"input\" initial=\"approx\" unit=\"m/s\"",
                  "initial approx is not allowed for causality input");
    expect_broken("causality=\"input\" unit=\"m/s\"",
                  "causality=\"input\" variability=\"constant\" unit=\"m/s\"",
                  "causality input with variability constant");
    expect_broken("causality=\"parameter\" variability=\"fixed\"",
                  "causality=\"parameter\" variability=\"continuous\"",
                  "causality parameter with variability continuous");
    expect_broken("causality=\"calculatedParameter\" unit=\"kg\"",
                  "causality=\"calculatedParameter\" initial=\"exact\" unit=\"kg\"",
                  "initial exact is not allowed for causality calculatedParameter");
    expect_broken("name=\"y\" valueReference=\"6\" causality=\"output\" unit=\"m\"/>",
                  "name=\"y\" valueReference=\"6\" causality=\"output\" unit=\"m\" start=\"0\"/>",
                  "y (output, initial calculated) must not have a start");
    expect_broken("unit=\"kg\" start=\"2\"", "unit=\"kg\"",
                  "p.m (parameter, initial exact) has no start");
    expect_broken("causality=\"input\" unit=\"m/s\" start=\"1\"",
                  "causality=\"input\" unit=\"m/s\"", "u (input, initial exact) has no start");
    expect_broken("causality=\"independent\" variability=\"continuous\"/>",
                  "causality=\"independent\" variability=\"continuous\" start=\"0\"/>",
                  "time (independent, initial (none)) must not have a start");
    expect_broken("causality=\"independent\"", "causality=\"local\"", "0 independent variables");
    expect_broken("name=\"time\" valueReference=\"0\" causality=\"independent\"",
                  "name=\"time\" valueReference=\"0\" causality=\"independent\" initial=\"exact\"",
                  "independent time has an initial attribute");
    expect_broken("<Boolean name=\"flag\" valueReference=\"7\" causality=\"output\"/>",
                  "<Boolean name=\"flag\" valueReference=\"7\" causality=\"output\" "
                  "variability=\"continuous\"/>",
                  "a Boolean variable cannot be continuous");
    expect_broken("causality=\"parameter\"><Start value=\"t\"/></String>",
                  "causality=\"parameter\" start=\"t\"></String>",
                  "a String takes its start as <Start value=...>, not as an attribute");
    expect_broken("declaredType=\"Mode\" start=\"1\"", "declaredType=\"Mode\" start=\"3\"",
                  "start \"3\" is not a Enumeration value of Mode");
    expect_broken("causality=\"parameter\" start=\"3\"",
                  "causality=\"parameter\" start=\"3000000000\"",
                  "start \"3000000000\" is not a Int32 value");
    expect_broken("unit=\"kg\" start=\"2\"", "unit=\"kg\" start=\"two\"",
                  "start \"two\" is not a Float64 value");
    /* units, types, names */
    expect_broken("causality=\"calculatedParameter\" unit=\"kg\"",
                  "causality=\"calculatedParameter\" unit=\"lb\"",
                  "unit \"lb\" not in UnitDefinitions");
    expect_broken("declaredType=\"Mode\"", "declaredType=\"Mood\"", "declaredType \"Mood\"");
    expect_broken("declaredType=\"Mode\"", "declaredType=\"Len\"",
                  "a Enumeration variable with declaredType Len, a Float64Type");
    expect_broken("declaredType=\"Mode\" start", "start", "Enumeration p.mode has no declaredType");
    expect_broken("<Item name=\"b\" value=\"2\"/>", "<Item name=\"b\" value=\"1\"/>",
                  "share a name or a value");
    expect_broken("name=\"y\"", "name=\"x\"", "name x used twice");
    expect_broken("name=\"m2\"", "name=\"2m\"", "name 2m does not follow the structured naming");
    expect_broken("name=\"event.z\"", "name=\"event..z\"", "name event..z does not follow");
    expect_broken("<Float64 name=\"event.z\" valueReference=\"10\"/>",
                  "<Float64 name=\"event.z\" valueReference=\"10\"><Alias name=\"x\"/></Float64>",
                  "name x used twice (an Alias of event.z)");
    expect_broken("<Float64 name=\"time\"",
                  "<ScalarVariable name=\"s\" valueReference=\"20\"><Real/></ScalarVariable>"
                  "<Float64 name=\"time\"",
                  "1 children of ModelVariables are no variable element");
    /* the header and the interfaces */
    expect_broken("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"", "fmiVersion");
    expect_broken("fmiVersion=\"3.0\"", "fmiVersion=\"3.01\"", "fmiVersion");
    expect_broken("instantiationToken=\"{0}\"", "guid=\"{0}\"", "no instantiationToken");
    expect_broken("instantiationToken=\"{0}\"",
                  "instantiationToken=\"{0}\" numberOfEventIndicators=\"1\"", "FMI 2.0 attributes");
    expect_broken("<ModelExchange modelIdentifier=\"mini\"",
                  "<ModelExchange modelIdentifier=\"2mini\"", "not a C identifier");
    expect_broken("canGetAndSetFMUState=\"true\"", "canSerializeFMUState=\"true\"",
                  "canSerializeFMUState without canGetAndSetFMUState");
    expect_broken("canHandleVariableCommunicationStepSize=\"true\"",
                  "canHandleVariableCommunicationStepSize=\"yes\"", "is not an xs:boolean");
    expect_broken("stopTime=\"1\"", "stopTime=\"-1\"", "not below stopTime");
    expect_broken("variableNamingConvention=\"structured\"", "variableNamingConvention=\"tree\"",
                  "neither flat nor structured");
    /* version 3.1 and 3.0.2-rc.1 are fine */
    const char *versions[] = {"3.1", "3.0.2-rc.1"};
    for (int i = 0; i < 2; i++) {
        char xml[sizeof mini_xml + 32];
        const char *at = strstr(mini_xml, "\"3.0\"");
        size_t pre = (size_t)(at - mini_xml);
        snprintf(xml, sizeof xml, "%.*s\"%s\"%s", (int)pre, mini_xml, versions[i], at + 5);
        rc = fmu3_md_parse_memory(xml, strlen(xml), &md, err, sizeof err);
        CHECK(rc == 0 && fmu3_md_check(&md, err, sizeof err) == 0, "fmiVersion %s accepted: %s",
              versions[i], err);
        if (!rc)
            fmu3_md_free(&md);
    }
}

/* The real RG-1 description, broken in memory and mended again. */
static void test_checker_on_rg1(void)
{
    fmu3_md *md = &rg1->md;
    char err[8192];
    int f = -1, b = -1, out = -1;
    for (size_t i = 0; i < md->nvars; i++) {
        if (md->vars[i].type == FMU3_FLOAT64 && md->vars[i].causality == FMU3_PARAMETER && f < 0)
            f = (int)i;
        if (md->vars[i].type == FMU3_BOOLEAN && b < 0)
            b = (int)i;
        if (md->vars[i].type == FMU3_FLOAT64 && md->vars[i].causality == FMU3_OUTPUT && out < 0) {
            int state = 0; /* an output that is no state: w, n_x, ... */
            for (size_t k = 0; k < md->nvars; k++)
                state |= md->vars[k].has_derivative && md->vars[k].derivative == md->vars[i].vr;
            if (!state)
                out = (int)i;
        }
    }
    CHECK(
        f >= 0 && b >= 0 && out >= 0 && md->noutputs && md->nderivatives && md->nevent_indicators,
        "RG-1: a Float64 parameter and output, a Boolean, outputs, derivatives, event indicators");
    if (f < 0 || b < 0 || out < 0 || !md->noutputs || !md->nderivatives || !md->nevent_indicators)
        return;
    /* a Boolean sharing a Float64's value reference: allowed in FMI 2.0, not in 3.0 */
    fmi3ValueReference keep = md->vars[b].vr;
    md->vars[b].vr = md->vars[f].vr;
    CHECK(fmu3_md_check(md, err, sizeof err) != 0 && strstr(err, "already used by"),
          "a Boolean with a Float64's vr found: %s", err);
    md->vars[b].vr = keep;
    /* an Output naming no variable */
    keep = md->outputs[0].vr;
    md->outputs[0].vr = 0xfffffff0u;
    CHECK(fmu3_md_check(md, err, sizeof err) != 0 && strstr(err, "names no variable"),
          "a dangling Output found: %s", err);
    md->outputs[0].vr = keep;
    /* a dependency naming an output (no known) */
    fmu3_unknown *u = NULL;
    for (size_t k = 0; k < md->noutputs && !u; k++)
        if (md->outputs[k].ndeps)
            u = &md->outputs[k];
    CHECK(u != NULL, "an Output with dependencies");
    if (u) {
        keep = u->deps[0];
        u->deps[0] = md->vars[out].vr;
        CHECK(fmu3_md_check(md, err, sizeof err) != 0 && strstr(err, "which is not a known"),
              "a dependency on an output found: %s", err);
        u->deps[0] = keep;
    }
    /* a derivative naming the Boolean */
    int d = fmu3_md_index_of_vr(md, md->derivatives[0].vr);
    if (d >= 0) {
        keep = md->vars[d].derivative;
        md->vars[d].derivative = md->vars[b].vr;
        CHECK(fmu3_md_check(md, err, sizeof err) != 0 && strstr(err, "not a continuous float"),
              "a derivative of a Boolean found: %s", err);
        md->vars[d].derivative = keep;
    }
    /* an event indicator that is a Boolean */
    keep = md->event_indicators[0].vr;
    md->event_indicators[0].vr = md->vars[b].vr;
    CHECK(fmu3_md_check(md, err, sizeof err) != 0 && strstr(err, "EventIndicator"),
          "a Boolean event indicator found: %s", err);
    md->event_indicators[0].vr = keep;
    /* one ContinuousStateDerivative fewer */
    md->nderivatives--;
    CHECK(fmu3_md_check(md, err, sizeof err) != 0
              && strstr(err, "but is no ContinuousStateDerivative"),
          "a derivative left out of ContinuousStateDerivative found: %s", err);
    md->nderivatives++;
    CHECK(fmu3_md_check(md, err, sizeof err) == 0, "RG-1 mended: %s", err);
}

static const char *const state_names_all[] = {"x",
                                              "y",
                                              "gamma",
                                              "beta",
                                              "x_dot",
                                              "y_dot",
                                              "gamma_dot",
                                              "beta_dot",
                                              "work_aircraft",
                                              "friction_dissipation",
                                              "damping_dissipation",
                                              "delta",
                                              "delta_dot",
                                              "strut_dissipation",
                                              "tyre_dissipation",
                                              "stroke",
                                              "stroke_dot"};

/* The states: what the ContinuousStateDerivatives are derivatives of, in their order. */
static size_t state_list(const fmu3_t *fmu, const char **names, size_t cap)
{
    size_t n = 0;
    for (size_t k = 0; k < fmu->md.nderivatives && n < cap; k++) {
        int d = fmu3_md_index_of_vr(&fmu->md, fmu->md.derivatives[k].vr);
        int s = d >= 0 && fmu->md.vars[d].derivative_ok
                    ? fmu3_md_index_of_vr(&fmu->md, fmu->md.vars[d].derivative)
                    : -1;
        names[n++] = s >= 0 ? fmu->md.vars[s].name : "?";
    }
    return n;
}

static void expect_var(const fmu3_t *fmu, const char *what, const char *name, fmu3_type type,
                       fmu3_causality caus)
{
    const fmu3_var *v = fmu3_var_by_name(fmu, name);
    CHECK(v && v->type == type && v->causality == caus, "%s: %s as %s %s (%s)", what, name,
          fmu3_causality_name(caus), fmu3_type_name(type),
          v ? "wrong type or causality" : "missing");
}

/* The files of the unpacked FMU, "a/b" each, into list (sorted); their count. */
static size_t list_files(const char *root, const char *sub, char **list, size_t n, size_t cap)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s%s%s", root, *sub ? "/" : "", sub);
    DIR *d = opendir(path);
    if (!d)
        return n;
    struct dirent *e;
    while ((e = readdir(d)) && n < cap) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char rel_path[PATH_MAX], full[2 * PATH_MAX];
        snprintf(rel_path, sizeof rel_path, "%s%s%s", sub, *sub ? "/" : "", e->d_name);
        snprintf(full, sizeof full, "%s/%s", root, rel_path);
        struct stat st;
        if (!lstat(full, &st) && S_ISDIR(st.st_mode))
            n = list_files(root, rel_path, list, n, cap);
        else
            list[n++] = strdup(rel_path);
    }
    closedir(d);
    return n;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void check_files(const fmu3_t *fmu, const char *what, const char *id)
{
    char *files[64];
    size_t n = list_files(fmu->dir, "", files, 0, 64);
    qsort(files, n, sizeof *files, cmp_str);
    char so[256], got[2048] = "";
    snprintf(so, sizeof so, "binaries/x86_64-linux/%s.so", id);
    const char *want[] = {so, "documentation/index.html", "modelDescription.xml",
                          "resources/config.ini", "resources/fmu.ini"};
    int same = n == 5;
    size_t len = 0;
    for (size_t i = 0; i < n; i++) {
        same = same && !strcmp(files[i], want[i]);
        len +=
            (size_t)snprintf(got + len, len < sizeof got ? sizeof got - len : 0, " %s", files[i]);
        if (len >= sizeof got)
            len = sizeof got - 1;
    }
    CHECK(same,
          "%s: the archive holds%s (want %s documentation/index.html modelDescription.xml "
          "resources/config.ini resources/fmu.ini)",
          what, got, so);
    for (size_t i = 0; i < n; i++)
        free(files[i]);
    CHECK(!strcmp(fmu->resource_path + strlen(fmu->resource_path) - 11, "/resources/"),
          "resource path %s ends with /resources/", fmu->resource_path);
}

/* One FMU's description: the standard's rules, then what the export promises. */
static void check_description(const fmu3_t *fmu, const char *what, const char *id, int landing,
                              int internal, const series *ts)
{
    char err[16384];
    int rc = fmu3_check_description(fmu, err, sizeof err);
    CHECK(rc == 0, "%s: modelDescription.xml breaks FMI 3.0's rules: %s", what, err);
    const fmu3_md *md = &fmu->md;
    CHECK(md->fmi_version && !strcmp(md->fmi_version, "3.0"), "%s: fmiVersion %s", what,
          md->fmi_version ? md->fmi_version : "(none)");
    CHECK(md->instantiation_token && md->instantiation_token[0] == '{'
              && md->instantiation_token[strlen(md->instantiation_token) - 1] == '}',
          "%s: instantiationToken {...}: %s", what,
          md->instantiation_token ? md->instantiation_token : "(none)");
    CHECK(md->model_name && *md->model_name, "%s: modelName", what);
    CHECK(md->variable_naming_convention && !strcmp(md->variable_naming_convention, "structured"),
          "%s: variableNamingConvention structured", what);
    CHECK(md->me.present && md->cs.present && !md->se.present,
          "%s: ModelExchange and CoSimulation, no ScheduledExecution", what);
    CHECK(md->me.model_identifier && !strcmp(md->me.model_identifier, id) && md->cs.model_identifier
              && !strcmp(md->cs.model_identifier, id),
          "%s: modelIdentifier %s", what, id);
    CHECK(!md->me.needs_completed_integrator_step && md->me.can_get_and_set_fmu_state
              && md->me.can_serialize_fmu_state && !md->me.provides_directional_derivatives
              && !md->me.provides_adjoint_derivatives && !md->me.provides_evaluate_discrete_states,
          "%s: ModelExchange's flags", what);
    CHECK(md->cs.can_handle_variable_communication_step_size && md->cs.can_get_and_set_fmu_state
              && md->cs.can_serialize_fmu_state && !md->cs.has_event_mode
              && !md->cs.provides_intermediate_update
              && !md->cs.can_return_early_after_intermediate_update
              && !md->cs.might_return_early_from_do_step
              && !md->cs.provides_directional_derivatives,
          "%s: CoSimulation's flags", what);
    CHECK(md->nunits > 5 && md->ncategories > 0, "%s: %zu units, %zu log categories", what,
          md->nunits, md->ncategories);
    size_t nenum_types = 0;
    for (size_t i = 0; i < md->ntypes; i++)
        nenum_types += md->types[i].type == FMU3_ENUMERATION;
    CHECK(nenum_types > 0, "%s: EnumerationTypes", what);
    CHECK(md->has_default_experiment && md->de_has_start && md->de_start == 0 && md->de_has_stop
              && md->de_stop == 2.0 && md->de_has_tolerance && md->de_tolerance == 1e-6
              && md->de_has_step && md->de_step == 5e-4,
          "%s: DefaultExperiment 0..%g tol %g step %g (want 0..2, 1e-6, 5e-4)", what, md->de_stop,
          md->de_tolerance, md->de_step);
    expect_var(fmu, what, "time", FMU3_FLOAT64, FMU3_INDEPENDENT);

    /* the states and their derivatives: derivative = the state's value reference */
    const char *states[64];
    size_t ns = state_list(fmu, states, 64);
    size_t nwant = landing ? (internal ? 17 : 15) : 11;
    CHECK(ns == nwant, "%s: %zu states, want %zu", what, ns, nwant);
    for (size_t i = 0; i < nwant; i++) {
        const char *s = state_names_all[i];
        CHECK(in_list(states, ns, s), "%s: %s is a state", what, s);
        const fmu3_var *v = fmu3_var_by_name(fmu, s);
        CHECK(v && v->type == FMU3_FLOAT64 && v->causality == FMU3_OUTPUT
                  && v->variability == FMU3_CONTINUOUS,
              "%s: state %s is a continuous Float64 output", what, s);
        char der[80];
        snprintf(der, sizeof der, "der(%s)", s);
        const fmu3_var *dv = fmu3_var_by_name(fmu, der);
        CHECK(dv && v && dv->type == FMU3_FLOAT64 && dv->causality == FMU3_LOCAL
                  && dv->has_derivative && dv->derivative == v->vr,
              "%s: %s is local with derivative = %u (the vr of %s), got %s%u", what, der,
              v ? v->vr : 0, s, dv ? "" : "(missing) ", dv ? dv->derivative : 0);
    }
    if (!internal)
        CHECK(!in_list(states, ns, "stroke"), "%s: stroke is no state with the airframe as inputs",
              what);
    size_t nderattr = 0, ndims = 0, naliases = 0;
    for (size_t i = 0; i < md->nvars; i++) {
        nderattr += md->vars[i].has_derivative;
        ndims += md->vars[i].ndims;
        naliases += md->vars[i].naliases;
        if (md->vars[i].has_derivative)
            CHECK(md->vars[i].name && !strncmp(md->vars[i].name, "der(", 4),
                  "%s: %s has a derivative attribute", what, md->vars[i].name);
    }
    CHECK(nderattr == nwant, "%s: %zu variables with a derivative attribute", what, nderattr);
    CHECK(ndims == 0, "%s: %zu Dimension elements (the FMU's variables are scalars)", what, ndims);

    /* event indicators: local Float64 variables event.* */
    const char *events[] = {"event.spin_up", "event.tyre_contact", "event.bottom_stop"};
    size_t nev = landing ? 3 : 1;
    CHECK(md->nevent_indicators == nev, "%s: %zu EventIndicators, want %zu", what,
          md->nevent_indicators, nev);
    for (size_t k = 0; k < nev; k++) {
        const fmu3_var *v = fmu3_var_by_name(fmu, events[k]);
        CHECK(v && v->type == FMU3_FLOAT64 && v->causality == FMU3_LOCAL
                  && v->variability == FMU3_CONTINUOUS,
              "%s: %s a continuous local Float64", what, events[k]);
        int listed = 0;
        for (size_t j = 0; v && j < md->nevent_indicators; j++)
            listed |= md->event_indicators[j].vr == v->vr;
        CHECK(listed, "%s: %s listed as EventIndicator", what, events[k]);
    }

    expect_var(fmu, what, "speed", FMU3_FLOAT64, FMU3_INPUT);
    if (!landing) {
        expect_var(fmu, what, "normal_load", FMU3_FLOAT64, FMU3_INPUT);
        expect_var(fmu, what, "fmu.load_from_input", FMU3_BOOLEAN, FMU3_PARAMETER);
    } else {
        expect_var(fmu, what, "airframe.mass", FMU3_FLOAT64, FMU3_CALCULATED_PARAMETER);
        expect_var(fmu, what, "airframe.lift", FMU3_FLOAT64, FMU3_CALCULATED_PARAMETER);
        expect_var(fmu, what, "airframe.sink_speed", FMU3_FLOAT64, FMU3_CALCULATED_PARAMETER);
        expect_var(fmu, what, "liftoffs", FMU3_INT32, FMU3_OUTPUT);
        expect_var(fmu, what, "bottomings", FMU3_INT32, FMU3_OUTPUT);
        if (!internal) {
            expect_var(fmu, what, "attachment_z", FMU3_FLOAT64, FMU3_INPUT);
            expect_var(fmu, what, "attachment_vz", FMU3_FLOAT64, FMU3_INPUT);
            const fmu3_var *vz = fmu3_var_by_name(fmu, "attachment_vz");
            CHECK(vz && vz->start_real == -3.05, "%s: attachment_vz start %s (want -3.05)", what,
                  vz && vz->start ? vz->start : "none");
        } else
            CHECK(!fmu3_var_by_name(fmu, "attachment_z"), "%s: no attachment_z input", what);
    }
    const char *outs[] = {"attachment.drag", "attachment.side", "attachment.vertical",
                          "attachment.torsion", "spin_up_time"};
    for (size_t i = 0; i < 5; i++)
        expect_var(fmu, what, outs[i], FMU3_FLOAT64, FMU3_OUTPUT);
    expect_var(fmu, what, "spun_up", FMU3_BOOLEAN, FMU3_OUTPUT);
    for (size_t j = 0; ts && j < ts->ncols; j++) {
        if (!strcmp(ts->names[j], "t"))
            continue;
        const fmu3_var *v = fmu3_var_by_name(fmu, ts->names[j]);
        CHECK(v && v->type == FMU3_FLOAT64 && v->causality == FMU3_OUTPUT,
              "%s: timeseries column %s is a Float64 output", what, ts->names[j]);
    }
    size_t npar = 0, nenum = 0, nstr = 0, nint = 0;
    for (size_t i = 0; i < md->nvars; i++) {
        const fmu3_var *v = &md->vars[i];
        if (v->causality != FMU3_PARAMETER)
            continue;
        npar++;
        nenum += v->type == FMU3_ENUMERATION;
        nstr += v->type == FMU3_STRING;
        nint += v->type == FMU3_INT32;
        CHECK(v->name && strchr(v->name, '.') && v->variability == FMU3_FIXED
                  && fmu3_initial_effective(v) == FMU3_EXACT,
              "%s: parameter %s is section.key, fixed, exact", what, v->name);
    }
    const fmu3_var *f1 = fmu3_var_by_name(fmu, "contact.f1");
    CHECK(f1 && f1->causality == FMU3_PARAMETER && f1->type == FMU3_FLOAT64
              && f1->start_real == 0.6,
          "%s: contact.f1 a Float64 parameter with start 0.6", what);
    const fmu3_var *rt = fmu3_var_by_name(fmu, "run.rtol");
    CHECK(rt && rt->start_real == 1e-6, "%s: run.rtol start 1e-6", what);
    const fmu3_var *al = fmu3_var_by_name(fmu, "gear.alpha_deg");
    CHECK(al && al->start_real == 5, "%s: gear.alpha_deg in degrees", what);
    CHECK(nenum > 0, "%s: some parameters are Enumerations", what);
    if (landing)
        CHECK(nstr > 0, "%s: the tables are String parameters", what);
    check_files(fmu, what, id);
    printf("  %s: %zu variables (%zu parameters: %zu enumerations, %zu strings, %zu Int32), %zu "
           "states, %zu outputs, %zu initial unknowns, %zu event indicators, %zu types, %zu units, "
           "%zu aliases\n",
           what, md->nvars, npar, nenum, nstr, nint, ns, md->noutputs, md->ninitial_unknowns,
           md->nevent_indicators, md->ntypes, md->nunits, naliases);
}

static const char *variability_names_of(fmu3_variability v)
{
    static const char *const names[] = {"constant", "fixed", "tunable", "discrete", "continuous"};
    return v < FMU3_VARIABILITY_BAD ? names[v] : "(bad)";
}

/* The FMI 3.0 description against the FMI 2.0 one of the same configuration: the same
 * variables (names, types, causality, variability, start, derivative), plus the event
 * indicators. */
static void check_twin(const fmu3_t *f3, const fmu_t *f2, const char *what)
{
    static const fmu3_type map[] = {FMU3_FLOAT64, FMU3_INT32, FMU3_BOOLEAN, FMU3_STRING,
                                    FMU3_ENUMERATION};
    static const char *const var2[] = {"constant", "fixed", "tunable", "discrete", "continuous"};
    size_t bad = 0, extra = 0;
    for (size_t i = 0; i < f2->md.nvars; i++) {
        const fmu_var *a = &f2->md.vars[i];
        const fmu3_var *b = fmu3_var_by_name(f3, a->name);
        int ok = b && a->type < FMU_NTYPES && b->type == map[a->type]
                 && !strcmp(fmu3_causality_name(b->causality),
                            a->causality == FMU_PARAMETER              ? "parameter"
                            : a->causality == FMU_CALCULATED_PARAMETER ? "calculatedParameter"
                            : a->causality == FMU_INPUT                ? "input"
                            : a->causality == FMU_OUTPUT               ? "output"
                            : a->causality == FMU_LOCAL                ? "local"
                                                                       : "independent")
                 && a->variability < FMU_VARIABILITY_BAD && b->variability < FMU3_VARIABILITY_BAD
                 && !strcmp(variability_names_of(b->variability), var2[a->variability]);
        if (ok && a->start)
            ok = b->start
                 && (a->type == FMU_STRING ? !strcmp(a->start, b->start)
                                           : a->start_real == b->start_real);
        if (ok && !a->start)
            ok = !b->start;
        if (ok && a->derivative > 0) {
            int s = b->derivative_ok ? fmu3_md_index_of_vr(&f3->md, b->derivative) : -1;
            ok = s >= 0 && !strcmp(f3->md.vars[s].name, f2->md.vars[a->derivative - 1].name);
        }
        if (!ok) {
            bad++;
            CHECK(0, "%s: %s of the FMI 2.0 FMU: FMI 3.0 has %s", what, a->name,
                  b ? "another type, causality, variability, start or derivative" : "nothing");
        }
    }
    for (size_t i = 0; i < f3->md.nvars; i++)
        if (fmu_var_index(f2, f3->md.vars[i].name) < 0) {
            extra++;
            CHECK(0, "%s: %s only in FMI 3.0", what, f3->md.vars[i].name);
        }
    size_t same_vr = 0;
    for (size_t i = 0; i < f2->md.nvars; i++) {
        const fmu3_var *b = fmu3_var_by_name(f3, f2->md.vars[i].name);
        same_vr += b && b->vr == f2->md.vars[i].vr;
    }
    CHECK(f2->md.number_of_event_indicators == (int)f3->md.nevent_indicators,
          "%s: event indicators FMI 2.0 %d, 3.0 %zu", what, f2->md.number_of_event_indicators,
          f3->md.nevent_indicators);
    CHECK(f2->md.nderivatives == f3->md.nderivatives, "%s: states FMI 2.0 %zu, 3.0 %zu", what,
          f2->md.nderivatives, f3->md.nderivatives);
    /* the states in the same order (the order of the state vector) */
    const char *s3[64];
    size_t n3 = state_list(f3, s3, 64), same_order = n3 == f2->md.nderivatives;
    for (size_t k = 0; same_order && k < n3; k++) {
        int d = f2->md.derivatives[k].index, s = d >= 1 ? f2->md.vars[d - 1].derivative : 0;
        same_order = s >= 1 && !strcmp(f2->md.vars[s - 1].name, s3[k]);
    }
    CHECK(same_order, "%s: the state vector in the FMI 2.0 order", what);
    printf("  %s against its FMI 2.0 twin: %zu of %zu variables differ, %zu only in FMI 3.0; %zu "
           "with the same value reference\n",
           what, bad, f2->md.nvars, extra, same_vr);
}

/* What the binary says: the version, the functions, the counts. */
static void check_binary(const fmu3_t *fmu, const char *what)
{
    char missing[2048];
    size_t nm = fmu3_count_missing(fmu, missing, sizeof missing);
    CHECK(nm == 0, "%s: the binary lacks%s", what, missing);
    CHECK(fmu->fn.GetVersion && !strcmp(fmu->fn.GetVersion(), "3.0"), "%s: fmi3GetVersion %s", what,
          fmu->fn.GetVersion ? fmu->fn.GetVersion() : "(none)");
    inst3 *in = inst_new(fmu, 1, "counts");
    if (!in)
        return;
    size_t nz = 99, nx = 99;
    fmi3Status s1 = fmu->fn.GetNumberOfEventIndicators(in->c, &nz),
               s2 = fmu->fn.GetNumberOfContinuousStates(in->c, &nx);
    CHECK(s1 == fmi3OK && nz == fmu->md.nevent_indicators,
          "%s: fmi3GetNumberOfEventIndicators (instantiated) %d, %zu; the description %zu", what,
          (int)s1, nz, fmu->md.nevent_indicators);
    CHECK(s2 == fmi3OK && nx == fmu->md.nderivatives,
          "%s: fmi3GetNumberOfContinuousStates (instantiated) %d, %zu; the description %zu", what,
          (int)s2, nx, fmu->md.nderivatives);
    if (!init3(in, 2.0)) {
        nz = nx = 99;
        s1 = fmu->fn.GetNumberOfEventIndicators(in->c, &nz);
        s2 = fmu->fn.GetNumberOfContinuousStates(in->c, &nx);
        CHECK(s1 == fmi3OK && nz == fmu->md.nevent_indicators && s2 == fmi3OK
                  && nx == fmu->md.nderivatives,
              "%s: the counts in Continuous-Time Mode: %zu, %zu", what, nz, nx);
    }
    inst_free(in);
}

/* ---- 2. Co-Simulation ------------------------------------------------------------------- */

/* What the fmi3DoStep calls of a run returned besides their status. */
typedef struct {
    long steps;
    long flagged;    /* eventHandlingNeeded, terminateSimulation or earlyReturn set */
    double max_ulps; /* lastSuccessfulTime against tc + h */
} step_stats;

static double last_time; /* lastSuccessfulTime of the last step3 */

static int step3(inst3 *in, double tc, double h, fmi3Boolean no_prior, step_stats *ss)
{
    fmi3Boolean ev = fmi3True, term = fmi3True, early = fmi3True;
    double last = NAN;
    fmi3Status st = in->fmu->fn.DoStep(in->c, tc, h, no_prior, &ev, &term, &early, &last);
    if (st != fmi3OK) {
        CHECK(0, "fmi3DoStep(%.17g, %.17g): %d: %s", tc, h, (int)st, in->log.last);
        return -1;
    }
    last_time = last;
    if (ss) {
        double want = tc + h, ulp = nextafter(fabs(want), INFINITY) - fabs(want);
        ss->steps++;
        ss->flagged += ev || term || early;
        ss->max_ulps = fmax(ss->max_ulps, isnan(last) ? INFINITY : fabs(last - want) / ulp);
    }
    return 0;
}

/* A step schedule. The communication points: */
typedef enum {
    ON_GRID,    /* steps that end on k h exactly: tc = k h, step (k + 1) h - tc */
    PLAIN,      /* tc = k h, step h (tc + h is k h within an ulp or two) */
    ACCUMULATE, /* t += h, the importer's time drifting from k h */
    REACHED,    /* the next step from fmi3DoStep's lastSuccessfulTime */
    PATTERN     /* the steps hs[] in turn, t += h, the last one cut at t_end */
} step_mode;

typedef struct {
    double h;
    step_mode mode;
    const double *hs;
    size_t nh;
    double t_end;
} schedule;

static double next_step(const schedule *s, long k, double t)
{
    switch (s->mode) {
    case ON_GRID:
        return (double)(k + 1) * s->h - t;
    case PATTERN:
        return fmin(s->hs[(size_t)k % s->nh], s->t_end - t);
    default:
        return s->h;
    }
}

/* The communication point after step k (0-based) of h from t. */
static double next_point(const schedule *s, long k, double t, double h, double reached)
{
    switch (s->mode) {
    case ON_GRID:
    case PLAIN:
        return (double)(k + 1) * s->h;
    case REACHED:
        return reached;
    default:
        return t + h;
    }
}

static int schedule_done(const schedule *s, long k, double t)
{
    if (s->mode == PATTERN)
        return t >= s->t_end;
    return k >= lround(s->t_end / s->h);
}

static const char *mode_name(step_mode m)
{
    static const char *const names[] = {"steps ending on k h", "tc = k h, steps of h", "t += h",
                                        "from lastSuccessfulTime", "varying steps"};
    return names[m];
}

typedef struct {
    size_t nrows, ncols, cap;
    double *v; /* row: t, then the ncols - 1 outputs */
} table;

static void table_add(table *tb, double t, const double *y)
{
    if (tb->nrows == tb->cap) {
        tb->cap = tb->cap ? 2 * tb->cap : 1024;
        tb->v = realloc(tb->v, tb->cap * tb->ncols * sizeof *tb->v);
    }
    double *row = tb->v + tb->nrows++ * tb->ncols;
    row[0] = t;
    memcpy(row + 1, y, (tb->ncols - 1) * sizeof *y);
}

typedef struct {
    double spin;
    int spun, liftoffs, bottomings;
} run_end;

/* A CS run of the FMI 3.0 FMU with run.output_step = s->h (and the experiment's tolerance if
 * tol > 0), the Float64 outputs named sampled after initialization and every step. */
static int cs_run3(const fmu3_t *fmu, const schedule *s, double tol, const char *const *names,
                   size_t n, table *out, run_end *end, step_stats *ss)
{
    inst3 *in = inst_new(fmu, 0, "cs");
    if (!in)
        return -1;
    fmi3ValueReference *vr = malloc(n * sizeof *vr);
    double *y = malloc(n * sizeof *y);
    int rc = vrs_of(fmu, names, n, vr) || set_f64(in, "run.output_step", s->h)
             || init3_tol(in, tol > 0, tol, s->t_end);
    out->ncols = n + 1;
    double t = 0;
    long k = 0;
    if (!rc && fmu->fn.GetFloat64(in->c, vr, n, y, n) == fmi3OK)
        table_add(out, t, y);
    else
        rc = -1;
    while (!rc && !schedule_done(s, k, t)) {
        double h = next_step(s, k, t);
        rc = step3(in, t, h, fmi3True, ss);
        t = next_point(s, k, t, h, last_time);
        k++;
        if (!rc && fmu->fn.GetFloat64(in->c, vr, n, y, n) == fmi3OK)
            table_add(out, t, y);
        else if (!rc) {
            CHECK(0, "fmi3GetFloat64 of %zu outputs: %s", n, in->log.last);
            rc = -1;
        }
    }
    if (!rc && end) {
        end->spin = get_f64(in, "spin_up_time");
        end->spun = get_bool(in, "spun_up");
        if (fmu3_var_by_name(fmu, "liftoffs")) {
            end->liftoffs = get_i32(in, "liftoffs");
            end->bottomings = get_i32(in, "bottomings");
        }
    }
    free(vr);
    free(y);
    inst_free(in);
    return rc;
}

/* The same run through the FMI 2.0 FMU: Real outputs of the same names. */
static int cs_run2(const fmu_t *fmu, const schedule *s, const char *const *names, size_t n,
                   table *out, run_end *end)
{
    inst2 *in = inst2_new(fmu, fmi2CoSimulation, "cs2");
    if (!in)
        return -1;
    fmi2ValueReference *vr = malloc(n * sizeof *vr);
    double *y = malloc(n * sizeof *y);
    int rc = 0;
    for (size_t i = 0; i < n; i++)
        if ((vr[i] = fmu_vr(fmu, names[i])) == FMU_NO_VR)
            rc = -1;
    rc = rc || inst2_set_real(in, "run.output_step", s->h) || inst2_init(in, 0, s->t_end);
    out->ncols = n + 1;
    double t = 0;
    long k = 0;
    if (!rc && fmu->fn.GetReal(in->c, vr, n, y) == fmi2OK)
        table_add(out, t, y);
    else
        rc = -1;
    while (!rc && !schedule_done(s, k, t)) {
        double h = next_step(s, k, t);
        fmi2Status st = fmu->fn.DoStep(in->c, t, h, fmi2True);
        double reached = t + h;
        if (s->mode == REACHED) {
            fmi2Real lst = NAN;
            fmu->fn.GetRealStatus(in->c, fmi2LastSuccessfulTime, &lst);
            reached = lst;
        }
        t = next_point(s, k, t, h, reached);
        k++;
        if (st == fmi2OK && fmu->fn.GetReal(in->c, vr, n, y) == fmi2OK)
            table_add(out, t, y);
        else {
            CHECK(0, "FMI 2.0 run at %g: %s", t, in->log.last);
            rc = -1;
        }
    }
    if (!rc && end) {
        fmi2ValueReference v = fmu_vr(fmu, "spin_up_time");
        fmu->fn.GetReal(in->c, &v, 1, &end->spin);
        v = fmu_vr(fmu, "spun_up");
        fmi2Boolean b = 0;
        fmu->fn.GetBoolean(in->c, &v, 1, &b);
        end->spun = b;
        fmi2ValueReference iv[2] = {fmu_vr(fmu, "liftoffs"), fmu_vr(fmu, "bottomings")};
        if (iv[0] != FMU_NO_VR && iv[1] != FMU_NO_VR) {
            fmi2Integer c[2] = {-1, -1};
            fmu->fn.GetInteger(in->c, iv, 2, c);
            end->liftoffs = c[0];
            end->bottomings = c[1];
        }
    }
    free(vr);
    free(y);
    inst2_free(in);
    return rc;
}

/* The columns of simulate's series but t that the FMU has. */
static size_t series_names(const series *ts, const fmu3_t *fmu, const char **names, size_t cap)
{
    size_t n = 0;
    for (size_t j = 0; j < ts->ncols && n < cap; j++)
        if (strcmp(ts->names[j], "t") && fmu3_vr(fmu, ts->names[j]) != FMU3_NO_VR)
            names[n++] = ts->names[j];
    return n;
}

/* Every Float64 output of the FMI 3.0 FMU that the FMI 2.0 twin has as a Real. */
static size_t common_outputs(const fmu3_t *f3, const fmu_t *f2, const char **names, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; i < f3->md.nvars && n < cap; i++) {
        const fmu3_var *v = &f3->md.vars[i];
        const fmu_var *w = v->name ? fmu_var_by_name(f2, v->name) : NULL;
        if (v->type == FMU3_FLOAT64 && v->causality == FMU3_OUTPUT && w && w->type == FMU_REAL)
            names[n++] = v->name;
    }
    return n;
}

/* The run against simulate's series: with tol = 0 every column to the bit (the times too), else
 * every column within tol of its max. */
static void compare_to_simulate(const char *what, const series *ts, const table *got,
                                const char *const *names, size_t n, double tol)
{
    CHECK(got->nrows == ts->nrows, "%s: %zu samples, simulate %zu", what, got->nrows, ts->nrows);
    size_t rows = got->nrows < ts->nrows ? got->nrows : ts->nrows, cols_bad = 0, total_bad = 0;
    double worst = 0;
    const char *worst_name = "-";
    int tc = series_col(ts, "t");
    size_t tbad = 0;
    for (size_t r = 0; tc >= 0 && r < rows; r++)
        tbad += !same_bits(got->v[r * got->ncols], series_at(ts, r, tc));
    if (tol == 0)
        CHECK(tbad == 0, "%s: %zu communication points differ from simulate's t", what, tbad);
    for (size_t j = 0; j < n; j++) {
        int c = series_col(ts, names[j]);
        if (c < 0)
            continue;
        double scale = series_max_abs(ts, c), mx = 0;
        size_t nd = 0, first = 0;
        for (size_t r = 0; r < rows; r++) {
            double a = got->v[r * got->ncols + 1 + j], b = series_at(ts, r, c);
            if (!same_bits(a, b)) {
                if (!nd)
                    first = r;
                nd++;
            }
            mx = fmax(mx, rel(a, b, scale));
        }
        cols_bad += nd > 0;
        total_bad += nd;
        if (mx > worst) {
            worst = mx;
            worst_name = names[j];
        }
        CHECK(tol == 0 ? nd == 0 : mx <= tol,
              "%s: %s differs from simulate in %zu of %zu samples (first at row %zu: %.17g vs "
              "%.17g; max diff %.3g of the column's max)",
              what, names[j], nd, rows, first, got->v[first * got->ncols + 1 + j],
              series_at(ts, first, c), mx);
    }
    printf("  %s: %zu samples x %zu columns; %zu columns, %zu numbers not bit-identical to "
           "simulate (largest difference %.3g of the column's max, %s); %zu times differ\n",
           what, rows, n, cols_bad, total_bad, worst, worst_name, tbad);
}

/* RG-1 at h = run.output_step = 1 ms, four ways of choosing the communication points. Steps
 * that end on k h, steps of h from k h (tc + h is not always k h: 0.009 + 0.001 =
 * 0.010000000000000002; the FMU ends a step within 4 ulps of a multiple of run.output_step on
 * it), and the next step from fmi3DoStep's lastSuccessfulTime: simulate's series to the bit. The
 * importer's own t += h drifts from k h by more than 4 ulps (7 by 1.015 s), and there the FMU
 * samples where it is asked: within 1e-9 of the columns' max. */
static void test_cs_rg1(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t n = series_names(&sim_rg1, rg1, names, 64);
    const step_mode modes[] = {ON_GRID, PLAIN, REACHED, ACCUMULATE};
    for (int i = 0; i < 4; i++) {
        schedule s = {1e-3, modes[i], NULL, 0, 2.0};
        table got = {0};
        run_end end = {NAN, 0, 0, 0};
        step_stats ss = {0, 0, 0};
        char what[128];
        snprintf(what, sizeof what, "RG-1 CS 1 ms, %s", mode_name(modes[i]));
        int rc = cs_run3(rg1, &s, 0, names, n, &got, &end, &ss);
        CHECK(rc == 0, "%s: the run", what);
        if (!rc) {
            int exact = modes[i] != ACCUMULATE;
            compare_to_simulate(what, &sim_rg1, &got, names, n, exact ? 0 : 1e-9);
            double want = summary_num(sum_rg1, "spinup_time");
            if (exact)
                CHECK(same_bits(end.spin, want), "%s: spin_up_time %.17g vs summary %.17g", what,
                      end.spin, want);
            else
                CHECK(rel(end.spin, want, want) <= 1e-9, "%s: spin_up_time %.17g vs summary %.17g",
                      what, end.spin, want);
            CHECK(end.spun, "%s: spun_up at the end", what);
            CHECK(ss.flagged == 0,
                  "%s: %ld of %ld steps set eventHandlingNeeded, terminateSimulation or "
                  "earlyReturn",
                  what, ss.flagged, ss.steps);
            if (modes[i] == ON_GRID)
                CHECK(ss.max_ulps == 0, "%s: lastSuccessfulTime up to %.3g ulps from tc + h", what,
                      ss.max_ulps);
            else if (exact)
                CHECK(ss.max_ulps <= 4, "%s: lastSuccessfulTime up to %.3g ulps from tc + h", what,
                      ss.max_ulps);
            double drift = fabs(got.v[(got.nrows - 1) * got.ncols] - 2.0);
            printf("    spin_up_time %.17g (summary %.17g, rel %.3g); %ld steps, "
                   "lastSuccessfulTime within %.0f ulps of tc + h; the importer's last time "
                   "%.17g (%.3g from 2)\n",
                   end.spin, want, rel(end.spin, want, want), ss.steps, ss.max_ulps,
                   got.v[(got.nrows - 1) * got.ncols], drift);
        }
        free(got.v);
    }
    printf("  RG-1 CS: %.2f s\n", fmut_wall() - t0);
}

static void test_cs_rg1l_internal(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t n = series_names(&sim_rg1l, rg1l_int, names, 64);
    schedule s = {5e-4, ON_GRID, NULL, 0, 2.0};
    table got = {0};
    run_end end = {NAN, 0, -1, -1};
    int rc = cs_run3(rg1l_int, &s, 0, names, n, &got, &end, NULL);
    CHECK(rc == 0, "RG-1L internal CS run");
    if (!rc) {
        compare_to_simulate("RG-1L internal CS 0.5 ms", &sim_rg1l, &got, names, n, 0);
        double want = summary_num(sum_rg1l, "spinup_time");
        CHECK(same_bits(end.spin, want), "RG-1L spin_up_time %.17g vs summary %.17g", end.spin,
              want);
        CHECK(end.liftoffs == (int)summary_num(sum_rg1l, "liftoffs")
                  && end.bottomings == (int)summary_num(sum_rg1l, "bottomings"),
              "RG-1L CS: %d lift-offs, %d bottomings (simulate %g, %g)", end.liftoffs,
              end.bottomings, summary_num(sum_rg1l, "liftoffs"),
              summary_num(sum_rg1l, "bottomings"));
        printf("    spin_up_time %.17g (summary %.17g), %d lift-offs, %d bottomings\n", end.spin,
               want, end.liftoffs, end.bottomings);
    }
    free(got.v);
    printf("  RG-1L internal CS: %.2f s\n", fmut_wall() - t0);
}

/* FMI 3.0 against FMI 2.0: the same configuration, the same steps, every common output. */
static void compare_versions(const char *what, const fmu3_t *f3, const fmu_t *f2, const schedule *s)
{
    const char *names[256];
    size_t n = common_outputs(f3, f2, names, 256);
    table a = {0}, b = {0};
    run_end e3 = {NAN, 0, -1, -1}, e2 = {NAN, 0, -1, -1};
    int rc = cs_run3(f3, s, 0, names, n, &a, &e3, NULL) || cs_run2(f2, s, names, n, &b, &e2);
    CHECK(!rc, "%s: the runs", what);
    if (!rc) {
        CHECK(a.nrows == b.nrows, "%s: %zu vs %zu samples", what, a.nrows, b.nrows);
        size_t rows = a.nrows < b.nrows ? a.nrows : b.nrows;
        size_t nd = count_differing(a.v, b.v, rows * a.ncols), first = 0;
        for (size_t i = 0; nd && i < rows * a.ncols; i++)
            if (!same_bits(a.v[i], b.v[i])) {
                first = i;
                break;
            }
        CHECK(nd == 0,
              "%s: %zu of %zu numbers differ between FMI 3.0 and 2.0 (first: %s at t = %g: "
              "%.17g vs %.17g)",
              what, nd, rows * a.ncols, first % a.ncols ? names[first % a.ncols - 1] : "t",
              a.v[first - first % a.ncols], a.v[first], b.v[first]);
        CHECK(same_bits(e3.spin, e2.spin) && e3.spun == e2.spun && e3.liftoffs == e2.liftoffs
                  && e3.bottomings == e2.bottomings,
              "%s: at the end spin-up %.17g vs %.17g, spun_up %d vs %d, lift-offs %d vs %d", what,
              e3.spin, e2.spin, e3.spun, e2.spun, e3.liftoffs, e2.liftoffs);
        printf("  %s: %zu samples x %zu outputs, %zu numbers differ between FMI 3.0 and FMI 2.0\n",
               what, rows, n, nd);
    }
    free(a.v);
    free(b.v);
}

static void test_cs_versions(void)
{
    double t0 = fmut_wall();
    schedule grid = {1e-3, ON_GRID, NULL, 0, 2.0};
    compare_versions("RG-1 CS 1 ms, FMI 3.0 vs 2.0", rg1, rg1_v2, &grid);
    static const double hs[] = {3e-4, 7e-4, 1.1e-3, 4e-4};
    schedule varying = {1e-3, PATTERN, hs, 4, 2.0};
    compare_versions("RG-1 CS, steps 0.3/0.7/1.1/0.4 ms, FMI 3.0 vs 2.0", rg1, rg1_v2, &varying);
    schedule half = {5e-4, ON_GRID, NULL, 0, 2.0};
    compare_versions("RG-1L internal CS 0.5 ms, FMI 3.0 vs 2.0", rg1l_int, rg1l_int_v2, &half);
    printf("  FMI 3.0 vs 2.0: %.2f s\n", fmut_wall() - t0);
}

/* fmi3EnterInitializationMode's tolerance: 1e-8 against the default (run.rtol 1e-6) and
 * simulate at rtol 1e-8. */
static void test_cs_tolerance(void)
{
    const char *names[] = {"x"};
    double spin[2] = {NAN, NAN};
    for (int i = 0; i < 2; i++) {
        schedule s = {1e-3, ON_GRID, NULL, 0, 2.0};
        table tb = {0};
        run_end end = {NAN, 0, 0, 0};
        int rc = cs_run3(rg1, &s, i ? 1e-8 : 0, names, 1, &tb, &end, NULL);
        CHECK(!rc, "tolerance run %d", i);
        spin[i] = end.spin;
        free(tb.v);
    }
    double d6 = summary_num(sum_rg1, "spinup_time"), d8 = summary_num(sum_rg1_8, "spinup_time");
    printf("  CS tolerance: spin-up %.15g (no tolerance), %.15g (tolerance 1e-8); simulate %.15g "
           "(rtol 1e-6), %.15g (1e-8)\n",
           spin[0], spin[1], d6, d8);
    CHECK(same_bits(spin[0], d6), "no tolerance defined: the default run (%.17g vs %.17g)", spin[0],
          d6);
    CHECK(fabs(spin[1] - d8) < fabs(spin[0] - d8),
          "a defined tolerance 1e-8 is used: spin-up %.15g closer to simulate at 1e-8 (%.15g) "
          "than %.15g",
          spin[1], d8, spin[0]);
}

/* Parameters set through the FMI (a Float64, an Enumeration through fmi3SetInt64, degrees; a
 * state's start) give what simulate --set gives, to the bit. */
typedef struct {
    const char *name;
    double value;
    const char *item; /* an Enumeration: the item's name */
} param_set;

static int enum_value(const fmu3_t *fmu, const char *var, const char *item, long long *out)
{
    const fmu3_var *v = fmu3_var_by_name(fmu, var);
    for (size_t i = 0; v && v->declared_type && i < fmu->md.ntypes; i++) {
        const fmu3_type_def *t = &fmu->md.types[i];
        if (!t->name || strcmp(t->name, v->declared_type))
            continue;
        for (size_t k = 0; k < t->nitems; k++)
            if (!strcmp(t->items[k].name, item)) {
                *out = t->items[k].value;
                return 0;
            }
    }
    return -1;
}

static void check_params(const char *what, const param_set *ps, size_t n, const char *sets)
{
    int rc = shell("'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_set' --set "
                   "run.output_step=0.001 %s --no-plot",
                   fmut_env_or("SHIMMY_BIN", "shimmy"), fmut_env_or("SHIMMY_SOURCE_DIR", "."),
                   workdir, sets);
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sim_set/timeseries.csv", workdir);
    series ref;
    if (rc || series_read(path, &ref)) {
        CHECK(0, "%s: simulate %s", what, sets);
        return;
    }
    snprintf(path, sizeof path, "%s/sim_set/summary.json", workdir);
    char *sum = slurp(path, NULL);
    inst3 *in = inst_new(rg1, 0, "params");
    rc = !in || set_f64(in, "run.output_step", 1e-3);
    for (size_t i = 0; !rc && i < n; i++) {
        fmi3ValueReference vr = need_vr(rg1, ps[i].name);
        fmi3Status st = fmi3Error;
        long long e;
        if (!ps[i].item)
            st = rg1->fn.SetFloat64(in->c, &vr, 1, &ps[i].value, 1);
        else if (!enum_value(rg1, ps[i].name, ps[i].item, &e)) {
            fmi3Int64 v = e;
            st = rg1->fn.SetInt64(in->c, &vr, 1, &v, 1);
        }
        CHECK(st == fmi3OK, "%s: set %s: %d: %s", what, ps[i].name, (int)st,
              in ? in->log.last : "");
        rc = st != fmi3OK;
    }
    rc = rc || init3(in, 2.0);
    const char *names[64];
    size_t k = series_names(&ref, rg1, names, 64), ndiff = 0;
    fmi3ValueReference vr[64];
    double y[64];
    vrs_of(rg1, names, k, vr);
    for (size_t r = 0; !rc && r < ref.nrows; r++) {
        double tc = r ? (double)(r - 1) * 1e-3 : 0.0;
        if (r > 0 && step3(in, tc, (double)r * 1e-3 - tc, fmi3True, NULL)) {
            rc = -1;
            break;
        }
        rc = rg1->fn.GetFloat64(in->c, vr, k, y, k) != fmi3OK;
        for (size_t j = 0; !rc && j < k; j++)
            ndiff += !same_bits(y[j], series_at(&ref, r, series_col(&ref, names[j])));
    }
    double spin = rc ? NAN : get_f64(in, "spin_up_time"), want = summary_num(sum, "spinup_time");
    CHECK(!rc && ndiff == 0 && same_bits(spin, want),
          "%s: %zu of %zu samples differ from simulate %s; spin-up %.17g vs %.17g", what, ndiff,
          k * ref.nrows, sets, spin, want);
    printf("  %s: %zu of %zu samples differ from simulate %s; spin-up %.15g vs %.15g\n", what,
           ndiff, k * ref.nrows, sets, spin, want);
    inst_free(in);
    free(sum);
    series_free(&ref);
}

static void test_params(void)
{
    const param_set a[] = {
        {"contact.f1", 0.7, NULL}, {"contact.pressure", 0, "uniform"}, {"gear.alpha_deg", 6, NULL}};
    check_params("f1, pressure (fmi3SetInt64), alpha_deg", a, 3,
                 "--set contact.f1=0.7 --set contact.pressure=uniform --set gear.alpha_deg=6");
    const param_set b[] = {{"y", 1e-3, NULL}};
    check_params("the start of the state y", b, 1, "--set run.y0=0.001");
}

/* In Initialization Mode the initial unknowns are there: simulate's first row. */
static void test_initial_unknowns(void)
{
    inst3 *in = inst_new(rg1, 0, "init_mode");
    if (!in)
        return;
    fmi3Status st = rg1->fn.EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0);
    CHECK(st == fmi3OK, "fmi3EnterInitializationMode: %s", in->log.last);
    size_t n = 0, bad = 0;
    for (size_t k = 0; st == fmi3OK && k < rg1->md.ninitial_unknowns; k++) {
        int i = fmu3_md_index_of_vr(&rg1->md, rg1->md.initial_unknowns[k].vr);
        if (i < 0 || rg1->md.vars[i].type != FMU3_FLOAT64)
            continue;
        const fmu3_var *v = &rg1->md.vars[i];
        double x = NAN;
        fmi3Status s2 = rg1->fn.GetFloat64(in->c, &v->vr, 1, &x, 1);
        int c = series_col(&sim_rg1, v->name);
        n++;
        if (s2 != fmi3OK || (c >= 0 && !same_bits(x, series_at(&sim_rg1, 0, c)))) {
            bad++;
            CHECK(0, "initial unknown %s in Initialization Mode: %d, %.17g (simulate %.17g)",
                  v->name, (int)s2, x, c >= 0 ? series_at(&sim_rg1, 0, c) : NAN);
        }
    }
    if (st == fmi3OK)
        in->initialized = rg1->fn.ExitInitializationMode(in->c) == fmi3OK;
    CHECK(n > 10, "%zu Float64 initial unknowns", n);
    printf("  %zu Float64 initial unknowns read in Initialization Mode, %zu differ from "
           "simulate's t = 0\n",
           n, bad);
    inst_free(in);
}

/* ---- 3. Model Exchange -------------------------------------------------------------------- */

typedef struct {
    inst3 *in;
    size_t nx, nz;
    int failed;
    long nrhs;
} me3;

static int me_set(me3 *m, double t, const double *x)
{
    const fmu3_api *f = &m->in->fmu->fn;
    if (f->SetTime(m->in->c, t) != fmi3OK || f->SetContinuousStates(m->in->c, x, m->nx) != fmi3OK) {
        m->failed = 1;
        return -1;
    }
    return 0;
}

static int me_rhs(me3 *m, double t, const double *x, double *dx)
{
    m->nrhs++;
    if (me_set(m, t, x))
        return -1;
    fmi3Status st = m->in->fmu->fn.GetContinuousStateDerivatives(m->in->c, dx, m->nx);
    if (st == fmi3Discard)
        return 1; /* CVODE tries a smaller step */
    if (st != fmi3OK) {
        m->failed = 1;
        return -1;
    }
    return 0;
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    return me_rhs(user, t, NV_DATA_S(y), NV_DATA_S(yd));
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user)
{
    me3 *m = user;
    if (me_set(m, t, NV_DATA_S(y)))
        return -1;
    return m->in->fmu->fn.GetEventIndicators(m->in->c, g, m->nz) == fmi3OK ? 0 : -1;
}

/* An event at the FMU's current time: fmi3EnterEventMode, the iteration,
 * fmi3EnterContinuousTimeMode. 1 if the continuous states changed. */
static int me_event(inst3 *in, int *terminate)
{
    const fmu3_api *f = &in->fmu->fn;
    fmi3Status st = f->EnterEventMode(in->c);
    CHECK(st == fmi3OK, "fmi3EnterEventMode: %d: %s", (int)st, in->log.last);
    int changed = 0;
    event_iteration(in, &changed, terminate);
    st = f->EnterContinuousTimeMode(in->c);
    CHECK(st == fmi3OK, "fmi3EnterContinuousTimeMode: %d: %s", (int)st, in->log.last);
    return changed;
}

typedef void (*me_observer)(void *user, inst3 *in, double t);

typedef struct {
    long steps, events, nrhs, root_returns, step_events, time_events;
    double t_end;
} me_stats;

/* CVODE (BDF, dense linear solver with its difference-quotient Jacobian, root finding on the
 * event indicators) on the ME instance in Continuous-Time Mode at t0, to t1; the event handling
 * at each root, step event (fmi3CompletedIntegratorStep) or time event (nextEventTime). obs:
 * with grid = 0 after every step and event; with grid > 0 at the multiples of grid, the states
 * there from CVODE's interpolant (CVodeGetDky). */
static int me_cvode(inst3 *in, double t0, double t1, double rtol, double atol, me_observer obs,
                    void *user, me_stats *stats, fmi3Boolean no_set_prior, double grid)
{
    const fmu3_api *f = &in->fmu->fn;
    me3 m = {in, in->fmu->md.nderivatives, in->fmu->md.nevent_indicators, 0, 0};
    memset(stats, 0, sizeof *stats);
    fmut_cvode cv;
    long next = grid > 0 ? (long)floor(t0 / grid + 1e-9) + 1 : 0;
    int rc = -1;
    double stop = t1;
    if (fmut_cvode_new(&cv, m.nx))
        goto done;
    void *mem = cv.mem;
    N_Vector y = cv.y, yk = cv.yk;
    if (f->GetContinuousStates(in->c, NV_DATA_S(y), m.nx) != fmi3OK)
        goto done;
    if (in->next_defined && in->next_time > t0 && in->next_time < t1)
        stop = in->next_time;
    if (fmut_cvode_init(&cv, cv_rhs, cv_roots, m.nz, t0, rtol, atol, stop, &m))
        goto done;
    double t = t0;
    for (;;) {
        int flag = CVode(mem, t1, y, &t, CV_ONE_STEP);
        if (flag < 0 || m.failed) {
            CHECK(0, "CVODE flag %d at t = %.9g (FMU failed: %d): %s", flag, t, m.failed,
                  in->log.last);
            goto done;
        }
        stats->steps++;
        for (; obs && grid > 0 && (double)next * grid <= t; next++) {
            double tk = (double)next * grid;
            if (CVodeGetDky(mem, tk, 0, yk) || me_set(&m, tk, NV_DATA_S(yk)))
                goto done;
            obs(user, in, tk);
        }
        if (me_set(&m, t, NV_DATA_S(y))) /* the FMU at the step's end */
            goto done;
        fmi3Boolean enter = fmi3True, term = fmi3True;
        fmi3Status st = f->CompletedIntegratorStep(in->c, no_set_prior, &enter, &term);
        if (st != fmi3OK) {
            CHECK(0, "fmi3CompletedIntegratorStep: %d: %s", (int)st, in->log.last);
            goto done;
        }
        if (obs && grid <= 0)
            obs(user, in, t);
        int time_event = stop < t1 && t >= stop;
        if (flag == CV_ROOT_RETURN || enter || time_event) {
            stats->root_returns += flag == CV_ROOT_RETURN;
            stats->step_events += enter != 0;
            stats->time_events += time_event;
            stats->events++;
            int terminate = 0;
            if (me_event(in, &terminate))
                f->GetContinuousStates(in->c, NV_DATA_S(y), m.nx);
            if (obs && grid <= 0)
                obs(user, in, t);
            if (terminate || term)
                break;
            stop = in->next_defined && in->next_time > t && in->next_time < t1 ? in->next_time : t1;
            if (CVodeReInit(mem, t, y) || CVodeSetStopTime(mem, stop))
                goto done;
        }
        if (t >= t1)
            break;
    }
    rc = 0;
    stats->t_end = t;
done:
    stats->nrhs = m.nrhs;
    fmut_cvode_free(&cv);
    return rc;
}

/* The ME interface against FMI 2.0's at the same points: the states, their derivatives, the
 * event indicators (and the event.* variables), the nominals and every common output, to the bit.
 * The points: the initial state and 40 states about it, at t = 0 ... 0.39 s. */
static void test_me_versions(const fmu3_t *f3, const fmu_t *f2, const char *what)
{
    inst3 *a = inst_new(f3, 1, "me_v3");
    inst2 *b = inst2_new(f2, fmi2ModelExchange, "me_v2");
    if (!a || !b || init3(a, 2.0) || inst2_init(b, 1, 2.0)) {
        inst_free(a);
        inst2_free(b);
        return;
    }
    const char *names[256];
    size_t no = common_outputs(f3, f2, names, 256), nx = f3->md.nderivatives,
           nz = f3->md.nevent_indicators;
    fmi3ValueReference *v3 = malloc(no * sizeof *v3), ev[8];
    fmi2ValueReference *v2 = malloc(no * sizeof *v2);
    for (size_t i = 0; i < no; i++) {
        v3[i] = fmu3_vr(f3, names[i]);
        v2[i] = fmu_vr(f2, names[i]);
    }
    for (size_t k = 0; k < nz && k < 8; k++)
        ev[k] = f3->md.event_indicators[k].vr;
    double *x0 = calloc(nx, sizeof *x0), *xb = calloc(nx, sizeof *xb), *x = calloc(nx, sizeof *x);
    double *d3 = calloc(nx, sizeof *d3), *d2 = calloc(nx, sizeof *d2),
           *nom = calloc(nx, sizeof *nom);
    double *y3 = calloc(no + 1, sizeof *y3), *y2 = calloc(no + 1, sizeof *y2);
    double z3[8], z2[8], ze[8];
    fmi3Status s3 = f3->fn.GetContinuousStates(a->c, x0, nx);
    fmi2Status s2 = f2->fn.GetContinuousStates(b->c, xb, nx);
    CHECK(s3 == fmi3OK && s2 == fmi2OK && count_differing(x0, xb, nx) == 0,
          "%s: the initial states as FMI 2.0's", what);
    f3->fn.GetNominalsOfContinuousStates(a->c, nom, nx);
    f2->fn.GetNominalsOfContinuousStates(b->c, d2, nx);
    CHECK(count_differing(nom, d2, nx) == 0, "%s: the nominals as FMI 2.0's", what);
    size_t nd_der = 0, nd_z = 0, nd_y = 0, nd_ev = 0, probes = 0;
    int fail = 0;
    for (int p = 0; p <= 40 && !fail; p++) {
        double t = 0.01 * p;
        for (size_t i = 0; i < nx; i++) /* a deterministic spread about the initial state */
            x[i] = x0[i] + (p ? 1e-3 * nom[i] * sin(1.7 * (double)(p * (int)(i + 1))) : 0.0);
        fail |= f3->fn.SetTime(a->c, t) != fmi3OK || f2->fn.SetTime(b->c, t) != fmi2OK;
        fail |= f3->fn.SetContinuousStates(a->c, x, nx) != fmi3OK
                || f2->fn.SetContinuousStates(b->c, x, nx) != fmi2OK;
        fail |= f3->fn.GetContinuousStateDerivatives(a->c, d3, nx) != fmi3OK
                || f2->fn.GetDerivatives(b->c, d2, nx) != fmi2OK;
        fail |= f3->fn.GetEventIndicators(a->c, z3, nz) != fmi3OK
                || f2->fn.GetEventIndicators(b->c, z2, nz) != fmi2OK
                || f3->fn.GetFloat64(a->c, ev, nz, ze, nz) != fmi3OK;
        fail |= f3->fn.GetFloat64(a->c, v3, no, y3, no) != fmi3OK
                || f2->fn.GetReal(b->c, v2, no, y2) != fmi2OK;
        if (fail)
            break;
        probes++;
        nd_der += count_differing(d3, d2, nx);
        nd_z += count_differing(z3, z2, nz);
        nd_ev += count_differing(z3, ze, nz);
        nd_y += count_differing(y3, y2, no);
    }
    CHECK(!fail, "%s: the probes: %s / %s", what, a->log.last, b->log.last);
    CHECK(
        nd_der == 0 && nd_z == 0 && nd_y == 0,
        "%s: at %zu points %zu derivatives, %zu event indicators, %zu outputs differ from FMI 2.0",
        what, probes, nd_der, nd_z, nd_y);
    CHECK(nd_ev == 0, "%s: the event.* variables differ from fmi3GetEventIndicators in %zu values",
          what, nd_ev);
    printf("  %s: %zu points x (%zu derivatives, %zu event indicators, %zu outputs): %zu, %zu, "
           "%zu differ from FMI 2.0; event.* vs fmi3GetEventIndicators: %zu differ\n",
           what, probes, nx, nz, no, nd_der, nd_z, nd_y, nd_ev);
    free(v3);
    free(v2);
    free(x0);
    free(xb);
    free(x);
    free(d3);
    free(d2);
    free(nom);
    free(y3);
    free(y2);
    inst_free(a);
    inst2_free(b);
}

typedef struct {
    fmi3ValueReference vr[3];
    double max[3];
    double step;
    size_t nrows;
    double *v; /* nrows x 3 */
} me_grid;

static void observe_grid(void *user, inst3 *in, double t)
{
    me_grid *g = user;
    double v[3];
    if (in->fmu->fn.GetFloat64(in->c, g->vr, 3, v, 3) != fmi3OK)
        return;
    size_t k = (size_t)llround(t / g->step);
    if (k < g->nrows)
        memcpy(g->v + 3 * k, v, sizeof v);
    for (int i = 0; i < 3; i++)
        g->max[i] = fmax(g->max[i], fabs(v[i]));
}

/* RG-1 by Model Exchange over the whole touchdown (CVODE at rtol 1e-8), sampled on the 1 ms grid
 * from the interpolant: against simulate at rtol 1e-8 and at its default 1e-6. */
static void test_me_rg1(void)
{
    double t0 = fmut_wall();
    inst3 *in = inst_new(rg1, 1, "me_rg1");
    if (!in || init3(in, 2.0)) {
        inst_free(in);
        return;
    }
    const char *names[] = {"n_x", "n_y", "y"};
    me_grid g = {
        {0}, {0, 0, 0}, 1e-3, sim_rg1_8.nrows, calloc(3 * (sim_rg1_8.nrows + 1), sizeof(double))};
    vrs_of(rg1, names, 3, g.vr);
    observe_grid(&g, in, 0.0);
    me_stats st;
    int rc = me_cvode(in, 0.0, 2.0, 1e-8, 1e-10, observe_grid, &g, &st, fmi3True, 1e-3);
    CHECK(rc == 0 && st.t_end == 2.0, "RG-1 ME CVODE to 2 s (ended at %g)", st.t_end);
    double spin = get_f64(in, "spin_up_time");
    int spun = get_bool(in, "spun_up");
    inst_free(in);
    CHECK(st.events >= 1 && st.root_returns >= 1 && spun,
          "the spin-up is an event found by root finding (%ld events, %ld roots, spun_up %d)",
          st.events, st.root_returns, spun);
    double w8 = summary_num(sum_rg1_8, "spinup_time"), w6 = summary_num(sum_rg1, "spinup_time");
    /* measured: 4.3e-10 against simulate at rtol 1e-8 (as through FMI 2.0); 2.0e-8 against the
     * default run */
    CHECK(rel(spin, w8, w8) <= 1e-8, "ME spin_up_time %.15g vs simulate (rtol 1e-8) %.15g", spin,
          w8);
    CHECK(rel(spin, w6, w6) <= 1e-6, "ME spin_up_time %.15g vs simulate (rtol 1e-6) %.15g", spin,
          w6);
    printf("  RG-1 ME CVODE: spin-up %.15g s; simulate at rtol 1e-8 %.15g (rel %.3g), at 1e-6 "
           "%.15g (rel %.3g); %ld steps, %ld events (%ld roots, %ld step, %ld time), %ld rhs\n",
           spin, w8, rel(spin, w8, w8), w6, rel(spin, w6, w6), st.steps, st.events, st.root_returns,
           st.step_events, st.time_events, st.nrhs);
    for (int i = 0; !rc && i < 3; i++) {
        int c = series_col(&sim_rg1_8, names[i]);
        if (c < 0)
            continue;
        double ref = series_max_abs(&sim_rg1_8, c), worst = 0;
        size_t at = 0;
        for (size_t r = 0; r < sim_rg1_8.nrows; r++) {
            double d = rel(g.v[3 * r + i], series_at(&sim_rg1_8, r, c), ref);
            if (d > worst) {
                worst = d;
                at = r;
            }
        }
        /* measured on the 1 ms grid, both at rtol 1e-8: the maxima within 0 (n_x, at t = 0),
         * 1.3e-6 (n_y), 3.9e-7 (y); the series within 5.6e-5 (n_x, in the stiff stick phase
         * after the spin-up), 8.8e-6 (n_y), 1.3e-6 (y) of the column's max */
        const double max_tol[] = {1e-9, 1e-5, 4e-6}, series_tol[] = {5e-4, 1e-4, 1.5e-5};
        CHECK(rel(g.max[i], ref, ref) <= max_tol[i],
              "ME max |%s| %.12g vs simulate (rtol 1e-8) %.12g", names[i], g.max[i], ref);
        CHECK(worst <= series_tol[i],
              "ME %s on the 1 ms grid within %.3g of its max of simulate's (at %g s)", names[i],
              worst, (double)at * 1e-3);
        printf("    max |%s| %.12g, simulate %.12g (rel %.3g); the series within %.3g of its max "
               "(worst at %.4g s)\n",
               names[i], g.max[i], ref, rel(g.max[i], ref, ref), worst, (double)at * 1e-3);
    }
    free(g.v);
    printf("  RG-1 ME: %.2f s\n", fmut_wall() - t0);
}

/* RG-1L with the airframe inside by Model Exchange: three event indicators, the lift-off. */
static void test_me_landing(void)
{
    double t0 = fmut_wall();
    inst3 *in = inst_new(rg1l_int, 1, "me_landing");
    if (!in || init3(in, 2.0)) {
        inst_free(in);
        return;
    }
    const char *names[] = {"N", "stroke", "delta"};
    me_grid g = {
        {0}, {0, 0, 0}, 5e-4, sim_rg1l_8.nrows, calloc(3 * (sim_rg1l_8.nrows + 1), sizeof(double))};
    vrs_of(rg1l_int, names, 3, g.vr);
    observe_grid(&g, in, 0.0);
    me_stats st;
    int rc = me_cvode(in, 0.0, 2.0, 1e-8, 1e-10, observe_grid, &g, &st, fmi3True, 5e-4);
    CHECK(rc == 0 && st.t_end == 2.0, "RG-1L ME CVODE to 2 s (ended at %g)", st.t_end);
    double spin = get_f64(in, "spin_up_time");
    int lo = get_i32(in, "liftoffs"), bo = get_i32(in, "bottomings");
    inst_free(in);
    double want = summary_num(sum_rg1l_8, "spinup_time");
    CHECK(lo == (int)summary_num(sum_rg1l_8, "liftoffs")
              && bo == (int)summary_num(sum_rg1l_8, "bottomings"),
          "RG-1L ME: %d lift-offs, %d bottomings (simulate %g, %g)", lo, bo,
          summary_num(sum_rg1l_8, "liftoffs"), summary_num(sum_rg1l_8, "bottomings"));
    CHECK(st.root_returns >= 2, "RG-1L ME: %ld root events (spin-up, lift-off)", st.root_returns);
    /* measured: 1.7e-8 (as through FMI 2.0) */
    CHECK(rel(spin, want, want) <= 1e-7, "RG-1L ME spin_up_time %.15g vs simulate %.15g", spin,
          want);
    double worst[3] = {0, 0, 0}, dmax[3] = {0, 0, 0};
    for (int j = 0; !rc && j < 3; j++) {
        int c = series_col(&sim_rg1l_8, names[j]);
        if (c < 0)
            continue;
        double ref = series_max_abs(&sim_rg1l_8, c);
        for (size_t r = 0; r < sim_rg1l_8.nrows; r++)
            worst[j] = fmax(worst[j], rel(g.v[3 * r + j], series_at(&sim_rg1l_8, r, c), ref));
        dmax[j] = rel(g.max[j], ref, ref);
        /* measured (rtol 1e-8 both): maxima within 1.1e-9 (N), 1.4e-10 (stroke); the series
         * within 8.4e-9 (N), 2.0e-9 (stroke), 8.2e-10 (delta) of their max */
        CHECK(dmax[j] <= 1e-8, "RG-1L ME max %s %.12g vs simulate %.12g", names[j], g.max[j], ref);
        CHECK(worst[j] <= 1e-7, "RG-1L ME %s series within %.3g of its max", names[j], worst[j]);
    }
    printf("  RG-1L ME CVODE: spin-up %.12g (simulate rtol 1e-8 %.12g, rel %.3g); peak N %.10g "
           "(rel %.3g), max stroke %.10g (rel %.3g); series within %.3g (N), %.3g (stroke), %.3g "
           "(delta) of their max; %d lift-offs, %d bottomings; %ld steps, %ld events; %.2f s\n",
           spin, want, rel(spin, want, want), g.max[0], dmax[0], g.max[1], dmax[1], worst[0],
           worst[1], worst[2], lo, bo, st.steps, st.events, fmut_wall() - t0);
    free(g.v);
}

/* ---- 4. FMU states ---------------------------------------------------------------------- */

/* n steps of h from *t, sampling the Float64 outputs vr into out (n x k). */
static int cs_steps(inst3 *in, double *t, double h, size_t n, const fmi3ValueReference *vr,
                    size_t k, double *out)
{
    for (size_t s = 0; s < n; s++) {
        if (step3(in, *t, h, fmi3False, NULL))
            return -1;
        *t += h;
        if (in->fmu->fn.GetFloat64(in->c, vr, k, out + s * k, k) != fmi3OK)
            return -1;
    }
    return 0;
}

static void test_states_cs(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t k = series_names(&sim_rg1, rg1, names, 64);
    fmi3ValueReference vr[64];
    vrs_of(rg1, names, k, vr);
    const double h = 1e-3;
    const size_t n1 = 600, n2 = 200; /* to 0.6 s, then past the spin-up at 0.708 s */
    double *straight = malloc((n1 + n2) * k * sizeof(double)),
           *scratch = malloc(n1 * k * sizeof(double));
    double *cont = malloc(n2 * k * sizeof(double)), *again = malloc(n2 * k * sizeof(double)),
           *third = malloc(n2 * k * sizeof(double));
    const fmu3_api *f = &rg1->fn;
    inst3 *a = inst_new(rg1, 0, "straight");
    double t = 0;
    int rc = !a || set_f64(a, "run.output_step", h) || init3(a, 2.0)
             || cs_steps(a, &t, h, n1 + n2, vr, k, straight);
    inst_free(a);
    inst3 *b = inst_new(rg1, 0, "saved");
    t = 0;
    rc |= !b || set_f64(b, "run.output_step", h) || init3(b, 2.0)
          || cs_steps(b, &t, h, n1, vr, k, scratch);
    CHECK(!rc && count_differing(scratch, straight, n1 * k) == 0, "to t1 as straight through");
    fmi3FMUState s = NULL;
    fmi3Byte *buf = NULL;
    size_t size = 0;
    double t1 = t;
    if (!rc) {
        fmi3Status st = f->GetFMUState(b->c, &s);
        CHECK(st == fmi3OK && s, "fmi3GetFMUState (CS): %d: %s", (int)st, b->log.last);
        rc |= cs_steps(b, &t, h, n2, vr, k, cont);
        CHECK(!rc && count_differing(cont, straight + n1 * k, n2 * k) == 0,
              "getting a state leaves the run alone");
        st = f->SetFMUState(b->c, s);
        CHECK(st == fmi3OK, "fmi3SetFMUState (CS): %d: %s", (int)st, b->log.last);
        t = t1;
        rc |= cs_steps(b, &t, h, n2, vr, k, again);
        size_t d = count_differing(again, cont, n2 * k);
        CHECK(!rc && d == 0,
              "CS: after fmi3SetFMUState the same outputs to the bit (%zu of %zu "
              "differ)",
              d, n2 * k);
        st = f->SerializedFMUStateSize(b->c, s, &size);
        CHECK(st == fmi3OK && size > 0, "fmi3SerializedFMUStateSize: %d, %zu bytes", (int)st, size);
        buf = malloc(size ? size : 1);
        st = f->SerializeFMUState(b->c, s, buf, size);
        CHECK(st == fmi3OK, "fmi3SerializeFMUState: %d: %s", (int)st, b->log.last);
        st = f->FreeFMUState(b->c, &s);
        CHECK(st == fmi3OK && s == NULL, "fmi3FreeFMUState: %d, the state set to NULL", (int)st);
        printf("  CS state at %g s: %zu bytes serialized\n", t1, size);
    }
    inst_free(b);
    if (!rc && buf) {
        /* into a second instance */
        inst3 *c = inst_new(rg1, 0, "second");
        fmi3FMUState s2 = NULL;
        if (c && !set_f64(c, "run.output_step", h) && !init3(c, 2.0)) {
            fmi3Status st = f->DeserializeFMUState(c->c, buf, size, &s2);
            CHECK(st == fmi3OK && s2, "fmi3DeserializeFMUState into a second instance: %d: %s",
                  (int)st, c->log.last);
            if (st == fmi3OK) {
                st = f->SetFMUState(c->c, s2);
                CHECK(st == fmi3OK, "fmi3SetFMUState of the deserialized state: %d", (int)st);
                t = t1;
                int r3 = cs_steps(c, &t, h, n2, vr, k, third);
                size_t d = count_differing(third, straight + n1 * k, n2 * k);
                CHECK(!r3 && d == 0,
                      "deserialized in a second instance: the straight run to the bit (%zu of %zu "
                      "differ)",
                      d, n2 * k);
                double spin = get_f64(c, "spin_up_time");
                CHECK(spin > 0.7 && spin < 0.71, "spin-up after the restore: %g", spin);
            }
            if (s2)
                f->FreeFMUState(c->c, &s2);
            /* a truncated or foreign buffer, a changed byte: refused */
            fmi3FMUState s3 = NULL;
            int before = c->log.count;
            st = f->DeserializeFMUState(c->c, buf, size / 2, &s3);
            CHECK(st == fmi3Error && c->log.count > before,
                  "fmi3DeserializeFMUState of half the bytes: %d", (int)st);
            if (s3)
                f->FreeFMUState(c->c, &s3);
            fmi3Byte *junk = malloc(size);
            memset(junk, 0xab, size);
            st = f->DeserializeFMUState(c->c, junk, size, &s3);
            CHECK(st == fmi3Error, "fmi3DeserializeFMUState of 0xab bytes: %d", (int)st);
            if (s3)
                f->FreeFMUState(c->c, &s3);
            free(junk);
            size_t flips = 0, refused = 0;
            for (size_t at = 0; at < size; at += 1 + size / 97, flips++) {
                buf[at] ^= 0x10;
                st = f->DeserializeFMUState(c->c, buf, size, &s3);
                refused += st == fmi3Error;
                if (s3)
                    f->FreeFMUState(c->c, &s3);
                buf[at] ^= 0x10;
            }
            CHECK(refused == flips, "a changed byte: %zu of %zu states refused", refused, flips);
        }
        inst_free(c);
        /* set right after instantiation: the initialization goes on from it */
        inst3 *e = inst_new(rg1, 0, "restored_first");
        fmi3FMUState s5 = NULL;
        if (e && !set_f64(e, "run.output_step", h)) {
            fmi3Status st = f->DeserializeFMUState(e->c, buf, size, &s5);
            if (st == fmi3OK)
                st = f->SetFMUState(e->c, s5);
            CHECK(st == fmi3OK, "fmi3SetFMUState in Instantiated: %d: %s", (int)st, e->log.last);
            if (st == fmi3OK && !init3(e, 2.0)) {
                t = t1;
                int r5 = cs_steps(e, &t, h, n2, vr, k, third);
                size_t d = count_differing(third, straight + n1 * k, n2 * k);
                CHECK(!r5 && d == 0,
                      "a state set before the initialization: the straight run to "
                      "the bit (%zu of %zu differ)",
                      d, n2 * k);
            }
            if (s5)
                f->FreeFMUState(e->c, &s5);
        }
        inst_free(e);
        /* an ME instance of the same FMU refuses a CS state */
        inst3 *m = inst_new(rg1, 1, "me_gets_cs_state");
        if (m) {
            fmi3FMUState s6 = NULL;
            fmi3Status st = f->DeserializeFMUState(m->c, buf, size, &s6);
            if (st == fmi3OK)
                st = f->SetFMUState(m->c, s6);
            CHECK(st == fmi3Error && m->log.count > 0, "a CS state into an ME instance: %d",
                  (int)st);
            if (s6)
                f->FreeFMUState(m->c, &s6);
            inst_free(m);
        }
        /* another FMU's instance refuses it */
        inst3 *o = inst_new(rg1l_int, 0, "other_fmu");
        if (o) {
            fmi3FMUState s4 = NULL;
            fmi3Status st = rg1l_int->fn.DeserializeFMUState(o->c, buf, size, &s4);
            CHECK(st == fmi3Error && o->log.count > 0, "RG-1's state into an RG-1L instance: %d",
                  (int)st);
            if (s4)
                rg1l_int->fn.FreeFMUState(o->c, &s4);
            inst_free(o);
        }
    }
    CHECK(!rc, "CS state runs");
    free(buf);
    free(straight);
    free(scratch);
    free(cont);
    free(again);
    free(third);
    printf("  CS states: %.2f s\n", fmut_wall() - t0);
}

typedef struct {
    fmi3ValueReference vr[4];
    size_t n;
    double samples[4 * 4096];
    double times[4096];
} me_trace;

static void observe_trace(void *user, inst3 *in, double t)
{
    me_trace *tr = user;
    if (tr->n >= 4096)
        return;
    in->fmu->fn.GetFloat64(in->c, tr->vr, 4, tr->samples + 4 * tr->n, 4);
    tr->times[tr->n++] = t;
}

static void test_states_me(void)
{
    double t0 = fmut_wall();
    const char *names[] = {"x", "y", "n_y", "spin_up_time"};
    me_trace *tr[3];
    for (int i = 0; i < 3; i++) {
        tr[i] = calloc(1, sizeof **tr);
        vrs_of(rg1, names, 4, tr[i]->vr);
    }
    const double t1 = 0.6, t2 = 0.8;
    const fmu3_api *f = &rg1->fn;
    inst3 *a = inst_new(rg1, 1, "me_state");
    me_stats s0, s1, s2;
    int rc = !a || init3(a, 2.0) || me_cvode(a, 0.0, t1, 1e-8, 1e-10, NULL, NULL, &s0, fmi3True, 0);
    fmi3FMUState s = NULL;
    if (!rc) {
        fmi3Status st = f->GetFMUState(a->c, &s);
        CHECK(st == fmi3OK && s, "fmi3GetFMUState (ME): %d", (int)st);
        rc |= me_cvode(a, t1, t2, 1e-8, 1e-10, observe_trace, tr[0], &s1, fmi3False, 0);
        st = f->SetFMUState(a->c, s);
        CHECK(st == fmi3OK, "fmi3SetFMUState (ME): %d: %s", (int)st, a->log.last);
        rc |= me_cvode(a, t1, t2, 1e-8, 1e-10, observe_trace, tr[1], &s2, fmi3False, 0);
        CHECK(!rc && tr[0]->n == tr[1]->n && s1.events == 1 && s2.events == 1
                  && count_differing(tr[0]->samples, tr[1]->samples, 4 * tr[0]->n) == 0
                  && count_differing(tr[0]->times, tr[1]->times, tr[0]->n) == 0,
              "ME: after fmi3SetFMUState the same steps and outputs to the bit (%zu and %zu "
              "samples, %ld and %ld events)",
              tr[0]->n, tr[1]->n, s1.events, s2.events);
        size_t size = 0;
        f->SerializedFMUStateSize(a->c, s, &size);
        fmi3Byte *buf = malloc(size ? size : 1);
        st = f->SerializeFMUState(a->c, s, buf, size);
        CHECK(st == fmi3OK, "fmi3SerializeFMUState (ME): %d", (int)st);
        f->FreeFMUState(a->c, &s);
        inst3 *b = inst_new(rg1, 1, "me_second");
        fmi3FMUState sb = NULL;
        if (b && !init3(b, 2.0) && f->DeserializeFMUState(b->c, buf, size, &sb) == fmi3OK
            && f->SetFMUState(b->c, sb) == fmi3OK) {
            int r3 = me_cvode(b, t1, t2, 1e-8, 1e-10, observe_trace, tr[2], &s2, fmi3False, 0);
            CHECK(!r3 && tr[2]->n == tr[0]->n
                      && count_differing(tr[0]->samples, tr[2]->samples, 4 * tr[0]->n) == 0,
                  "ME: deserialized into a second instance, the same to the bit (%zu vs %zu "
                  "samples)",
                  tr[2]->n, tr[0]->n);
        } else
            CHECK(0, "ME: deserialize into a second instance: %s", b ? b->log.last : "no instance");
        if (sb)
            f->FreeFMUState(b->c, &sb);
        inst_free(b);
        free(buf);
        printf("  ME state at %g s: %zu bytes; %zu samples after it, %ld events\n", t1, size,
               tr[0]->n, s1.events);
    }
    CHECK(!rc, "ME state runs");
    inst_free(a);
    for (int i = 0; i < 3; i++)
        free(tr[i]);
    printf("  ME states: %.2f s\n", fmut_wall() - t0);
}

/* Two instances stepped in turn (the second with contact.f1 = 0.7), each as it is alone. */
static void test_two_instances(void)
{
    const char *names[] = {"x", "y", "gamma", "beta_dot", "n_x", "N", "spin_up_time"};
    fmi3ValueReference vr[7];
    vrs_of(rg1, names, 7, vr);
    const size_t n = 900, k = 7;
    double *alone[2], *side[2];
    int rc = 0;
    for (int i = 0; i < 2; i++) {
        alone[i] = malloc(n * k * sizeof(double));
        side[i] = malloc(n * k * sizeof(double));
        inst3 *a = inst_new(rg1, 0, i ? "alone_f07" : "alone");
        double t = 0;
        rc |= !a || set_f64(a, "run.output_step", 1e-3) || (i && set_f64(a, "contact.f1", 0.7))
              || init3(a, 2.0) || cs_steps(a, &t, 1e-3, n, vr, k, alone[i]);
        inst_free(a);
    }
    inst3 *p[2] = {inst_new(rg1, 0, "side_a"), inst_new(rg1, 0, "side_b")};
    rc |= !p[0] || !p[1];
    for (int i = 0; !rc && i < 2; i++)
        rc |= set_f64(p[i], "run.output_step", 1e-3) || (i && set_f64(p[i], "contact.f1", 0.7))
              || init3(p[i], 2.0);
    double t[2] = {0, 0};
    for (size_t s = 0; !rc && s < n; s++)
        for (int i = 0; i < 2 && !rc; i++)
            rc |= cs_steps(p[i], &t[i], 1e-3, 1, vr, k, side[i] + s * k);
    CHECK(!rc, "interleaved runs");
    size_t d[2] = {0, 0};
    for (int i = 0; !rc && i < 2; i++) {
        d[i] = count_differing(alone[i], side[i], n * k);
        CHECK(d[i] == 0, "instance %d interleaved: %zu of %zu outputs differ from it alone", i,
              d[i], n * k);
    }
    if (!rc)
        CHECK(alone[1][(n - 1) * k + 6] > 0
                  && alone[1][(n - 1) * k + 6] < alone[0][(n - 1) * k + 6],
              "f1 = 0.7 spins up sooner (%g vs %g)", alone[1][(n - 1) * k + 6],
              alone[0][(n - 1) * k + 6]);
    printf(
        "  two CS instances stepped in turn: %zu and %zu of %zu outputs differ from each alone\n",
        d[0], d[1], n * k);
    for (int i = 0; i < 2; i++) {
        inst_free(p[i]);
        free(alone[i]);
        free(side[i]);
    }
}

/* fmi3Reset, and the same run again to the bit. */
static void test_reset(void)
{
    const char *names[] = {"x", "y", "gamma", "beta_dot", "n_x", "N"};
    fmi3ValueReference vr[6];
    vrs_of(rg1, names, 6, vr);
    const size_t n = 300;
    double *r1 = malloc(n * 6 * sizeof *r1), *r2 = malloc(n * 6 * sizeof *r2);
    inst3 *a = inst_new(rg1, 0, "reset");
    double t = 0;
    int rc = !a || set_f64(a, "run.output_step", 1e-3) || init3(a, 2.0)
             || cs_steps(a, &t, 1e-3, n, vr, 6, r1);
    if (!rc) {
        fmi3Status st = rg1->fn.Reset(a->c);
        CHECK(st == fmi3OK, "fmi3Reset: %d: %s", (int)st, a->log.last);
        a->initialized = 0;
        double os = get_f64(a, "run.output_step");
        const fmu3_var *ov = fmu3_var_by_name(rg1, "run.output_step");
        CHECK(ov && os == ov->start_real,
              "after fmi3Reset the start values again (run.output_step %g, start %g)", os,
              ov ? ov->start_real : NAN);
        t = 0;
        rc = st != fmi3OK || set_f64(a, "run.output_step", 1e-3) || init3(a, 2.0)
             || cs_steps(a, &t, 1e-3, n, vr, 6, r2);
        CHECK(!rc && count_differing(r1, r2, n * 6) == 0,
              "after fmi3Reset the same run to the bit");
    }
    CHECK(!rc, "reset runs");
    inst_free(a);
    free(r1);
    free(r2);
}

/* After instantiation the values are the description's starts (parameters, inputs). */
static void test_start_values(const fmu3_t *fmu, const char *what)
{
    inst3 *in = inst_new(fmu, 0, "starts");
    if (!in)
        return;
    size_t checked = 0, bad = 0;
    for (size_t i = 0; i < fmu->md.nvars; i++) {
        const fmu3_var *v = &fmu->md.vars[i];
        if (!v->start || (v->causality != FMU3_PARAMETER && v->causality != FMU3_INPUT))
            continue;
        fmi3Status st = fmi3Error;
        int same = 0;
        char got[128] = "";
        if (v->type == FMU3_FLOAT64) {
            double d = NAN;
            st = fmu->fn.GetFloat64(in->c, &v->vr, 1, &d, 1);
            same = d == v->start_real;
            snprintf(got, sizeof got, "%.17g", d);
        } else if (v->type == FMU3_INT32) {
            fmi3Int32 k = -12345;
            st = fmu->fn.GetInt32(in->c, &v->vr, 1, &k, 1);
            same = (double)k == v->start_real;
            snprintf(got, sizeof got, "%d", (int)k);
        } else if (v->type == FMU3_ENUMERATION) {
            fmi3Int64 k = -12345;
            st = fmu->fn.GetInt64(in->c, &v->vr, 1, &k, 1);
            same = (double)k == v->start_real;
            snprintf(got, sizeof got, "%lld", (long long)k);
        } else if (v->type == FMU3_BOOLEAN) {
            fmi3Boolean b = fmi3False;
            st = fmu->fn.GetBoolean(in->c, &v->vr, 1, &b, 1);
            same = b == (v->start_real != 0);
            snprintf(got, sizeof got, "%d", (int)b);
        } else if (v->type == FMU3_STRING) {
            fmi3String str = NULL;
            st = fmu->fn.GetString(in->c, &v->vr, 1, &str, 1);
            same = str && !strcmp(str, v->start);
            snprintf(got, sizeof got, "%.100s", str ? str : "(null)");
        }
        checked++;
        if (st != fmi3OK || !same) {
            bad++;
            CHECK(0, "%s: %s (%s) after instantiation: %d, %s; start %s", what, v->name,
                  fmu3_type_name(v->type), (int)st, got, v->start);
        }
    }
    CHECK(checked > 30, "%s: %zu start values checked", what, checked);
    printf("  %s: %zu parameter and input start values read back, %zu differ\n", what, checked,
           bad);
    inst_free(in);
}

/* Odds and ends: the independent variable read back (CS and ME), the nominals, the event
 * indicators at t = 0, the logging switches of an ME instance. */
static void test_misc(void)
{
    inst3 *in = inst_new(rg1, 0, "time_cs");
    if (in && !set_f64(in, "run.output_step", 1e-3) && !init3(in, 2.0)) {
        double t = 0;
        for (int k = 0; k < 10 && !step3(in, t, 1e-3, fmi3True, NULL); k++)
            t = (double)(k + 1) * 1e-3;
        double tv = get_f64(in, "time");
        CHECK(same_bits(tv, t), "CS: time after 10 steps %.17g, want %.17g", tv, t);
    }
    inst_free(in);
    const fmu3_api *f = &rg1->fn;
    size_t nx = rg1->md.nderivatives, nz = rg1->md.nevent_indicators;
    double nom[64], z[8], x[64], dx[64], xi[64], dxi[64], zi[8], nomi[64];
    /* ME in Initialization Mode: the states, their derivatives, the event indicators and the
     * nominals are there (FMI 3.0, Initialization Mode's allowed calls), the same as after it */
    in = inst_new(rg1, 1, "me_init_mode");
    if (in) {
        fmi3Status st = f->EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0);
        fmi3Status s1 = f->GetContinuousStates(in->c, xi, nx),
                   s2 = f->GetContinuousStateDerivatives(in->c, dxi, nx),
                   s3 = f->GetEventIndicators(in->c, zi, nz),
                   s4 = f->GetNominalsOfContinuousStates(in->c, nomi, nx);
        CHECK(st == fmi3OK && s1 == fmi3OK && s2 == fmi3OK && s3 == fmi3OK && s4 == fmi3OK,
              "ME in Initialization Mode: fmi3GetContinuousStates %d, "
              "fmi3GetContinuousStateDerivatives %d, fmi3GetEventIndicators %d, "
              "fmi3GetNominalsOfContinuousStates %d: %s",
              (int)s1, (int)s2, (int)s3, (int)s4, in->log.last);
        int changed, terminate;
        if (st == fmi3OK)
            st = f->ExitInitializationMode(in->c);
        if (st == fmi3OK)
            st = event_iteration(in, &changed, &terminate);
        if (st == fmi3OK)
            st = f->EnterContinuousTimeMode(in->c);
        in->initialized = st == fmi3OK;
        if (st == fmi3OK && s1 == fmi3OK && s2 == fmi3OK && s3 == fmi3OK) {
            f->GetContinuousStates(in->c, x, nx);
            f->GetContinuousStateDerivatives(in->c, dx, nx);
            f->GetEventIndicators(in->c, z, nz);
            CHECK(count_differing(x, xi, nx) == 0 && count_differing(dx, dxi, nx) == 0
                      && count_differing(z, zi, nz) == 0,
                  "the states, derivatives and event indicators of Initialization Mode as at t = 0 "
                  "after it");
        }
        inst_free(in);
    }
    in = inst_new(rg1, 1, "me_misc");
    if (!in || init3(in, 2.0)) {
        inst_free(in);
        return;
    }
    fmi3Status st = f->GetNominalsOfContinuousStates(in->c, nom, nx);
    int ok = st == fmi3OK;
    for (size_t i = 0; ok && i < nx; i++)
        ok = nom[i] > 0 && isfinite(nom[i]);
    CHECK(ok, "fmi3GetNominalsOfContinuousStates: %d, all > 0", (int)st);
    st = f->GetEventIndicators(in->c, z, nz);
    CHECK(st == fmi3OK && nz >= 1 && z[0] > 0 && isfinite(z[0]),
          "the event indicator at t = 0: %d, %g (> 0 before the spin-up)", (int)st,
          nz ? z[0] : NAN);
    st = f->GetContinuousStates(in->c, x, nx);
    if (st == fmi3OK)
        st = f->SetTime(in->c, 0.3);
    if (st == fmi3OK)
        st = f->SetContinuousStates(in->c, x, nx);
    double tv = get_f64(in, "time");
    CHECK(st == fmi3OK && tv == 0.3, "ME: time after fmi3SetTime(0.3): %g", tv);
    fmi3ValueReference vs = need_vr(rg1, "speed");
    double v = 71;
    CHECK(f->SetFloat64(in->c, &vs, 1, &v, 1) == fmi3OK, "an input set in Continuous-Time Mode: %s",
          in->log.last);
    CHECK(f->SetDebugLogging(in->c, fmi3True, 0, NULL) == fmi3OK
              && f->SetDebugLogging(in->c, fmi3False, 0, NULL) == fmi3OK,
          "fmi3SetDebugLogging on ME");
    inst_free(in);
}

/* A value reference no variable has. */
static fmi3ValueReference unused_vr(const fmu3_t *fmu)
{
    for (fmi3ValueReference vr = 100000;; vr++)
        if (fmu3_md_index_of_vr(&fmu->md, vr) < 0)
            return vr;
}

/* Logging (FMI 3.0, fmi3Instantiate's loggingOn, fmi3SetDebugLogging): with logging off no
 * message but for errors; every message in a category of LogCategories. */
typedef struct {
    fmu3_log log;
    int unknown_category; /* messages in a category the description does not list */
    char first_unknown[64];
    int fmi2_named; /* messages naming an FMI 2.0 function */
    char first_fmi2[160];
} category_log;

static const fmu3_md *log_md; /* the description the messages' categories are looked up in */

static void category_logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                            fmi3String message)
{
    category_log *cl = env;
    fmu3_logger(&cl->log, status, category, message);
    int known = 0;
    for (size_t i = 0; category && log_md && i < log_md->ncategories; i++)
        known |= log_md->categories[i] && !strcmp(log_md->categories[i], category);
    if (!known && !cl->unknown_category++)
        snprintf(cl->first_unknown, sizeof cl->first_unknown, "%s", category ? category : "(NULL)");
    if (message && strstr(message, "fmi2") && !cl->fmi2_named++)
        snprintf(cl->first_fmi2, sizeof cl->first_fmi2, "%s", message);
}

/* A CS run of RG-1 over the spin-up (0.75 s at 1 ms) and the messages it drew. debug: 0 no
 * fmi3SetDebugLogging, 1 all off, 2 logCalls on, 3 logCalls on and then all off. */
static int logged_run(fmi3Boolean logging_on, int debug, category_log *cl)
{
    const fmu3_api *f = &rg1->fn;
    memset(cl, 0, sizeof *cl);
    cl->log.echo = echo_logs;
    log_md = &rg1->md;
    fmi3Instance c = f->InstantiateCoSimulation(
        "logging", rg1->md.instantiation_token, rg1->resource_path, fmi3False, logging_on,
        fmi3False, fmi3False, NULL, 0, cl, category_logger, NULL);
    if (!c)
        return -1;
    fmi3String calls = "logCalls";
    fmi3Status st = fmi3OK;
    if (debug >= 2)
        st = f->SetDebugLogging(c, fmi3True, 1, &calls);
    if (st == fmi3OK && (debug == 1 || debug == 3))
        st = f->SetDebugLogging(c, fmi3False, 0, NULL);
    cl->log.count = 0;
    if (st == fmi3OK)
        st = f->EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 2.0);
    if (st == fmi3OK)
        st = f->ExitInitializationMode(c);
    fmi3Boolean e1, e2, e3;
    double last;
    for (int k = 0; st == fmi3OK && k < 750; k++)
        st = f->DoStep(c, (double)k * 1e-3, (double)(k + 1) * 1e-3 - (double)k * 1e-3, fmi3True,
                       &e1, &e2, &e3, &last);
    int quiet = cl->log.count;
    fmi3ValueReference bad = unused_vr(rg1);
    double v;
    f->GetFloat64(c, &bad, 1, &v, 1); /* an error: logged whatever the setting */
    int after_error = cl->log.errors;
    if (st == fmi3OK)
        f->Terminate(c);
    f->FreeInstance(c);
    cl->log.count = quiet;
    return st == fmi3OK && after_error > 0 ? 0 : -1;
}

static void test_logging(void)
{
    category_log runs[5];
    const fmi3Boolean on[5] = {fmi3True, fmi3False, fmi3True, fmi3True, fmi3False};
    const int debug[5] = {0, 0, 1, 2, 3};
    const char *what[5] = {"loggingOn", "loggingOn = false", "loggingOn, then all off",
                           "logCalls on", "logCalls on, then all off"};
    int unknown = 0;
    for (int i = 0; i < 5; i++) {
        int rc = logged_run(on[i], debug[i], &runs[i]);
        CHECK(rc == 0, "%s: the run, and an error logged whatever the setting", what[i]);
        unknown += runs[i].unknown_category;
        printf("  logging, %-26s: %4d messages over the spin-up (CS), %d in categories not in "
               "LogCategories\n",
               what[i], runs[i].log.count, runs[i].unknown_category);
    }
    CHECK(runs[1].log.count == 0 && runs[2].log.count == 0 && runs[4].log.count == 0,
          "logging off: %d, %d, %d messages in a run without errors", runs[1].log.count,
          runs[2].log.count, runs[4].log.count);
    CHECK(runs[3].log.count >= 750 && !strcmp(runs[3].log.last_category, "logCalls"),
          "logCalls on: %d messages (at least one a call), the last in %s", runs[3].log.count,
          runs[3].log.last_category);
    CHECK(!strncmp(runs[3].log.last, "fmi3", 4) && runs[3].fmi2_named == 0,
          "logCalls names the FMI 3.0 functions called: %d messages name FMI 2.0 ones (first: "
          "\"%s\")",
          runs[3].fmi2_named, runs[3].first_fmi2);
    printf("  logging, logCalls: the last message \"%s\"\n", runs[3].log.last);
    CHECK(unknown == 0, "%d messages in categories not in LogCategories (first: %s)", unknown,
          runs[0].unknown_category ? runs[0].first_unknown : runs[3].first_unknown);
    /* ME: the spin-up is logged under logEvents with logging on, not with it off */
    for (int k = 0; k < 2; k++) {
        category_log cl;
        memset(&cl, 0, sizeof cl);
        cl.log.echo = echo_logs;
        log_md = &rg1->md;
        inst3 in = {rg1, NULL, 1, 0, 0, 0, {0}};
        in.c = rg1->fn.InstantiateModelExchange("me_logging", rg1->md.instantiation_token,
                                                rg1->resource_path, fmi3False, k == 0, &cl,
                                                category_logger);
        CHECK(in.c != NULL, "ME instance for logging");
        if (!in.c)
            continue;
        me_stats st;
        int rc =
            init3(&in, 2.0) || me_cvode(&in, 0.0, 0.75, 1e-6, 1e-8, NULL, NULL, &st, fmi3True, 0);
        CHECK(!rc && st.events == 1, "ME over the spin-up: %ld events", st.events);
        if (k == 0)
            CHECK(cl.log.count > 0 && !strcmp(cl.log.last_category, "logEvents"),
                  "ME, loggingOn: the spin-up logged under logEvents (%d messages, last [%s] %s)",
                  cl.log.count, cl.log.last_category, cl.log.last);
        else
            CHECK(cl.log.count == 0, "ME, loggingOn = false: %d messages (last: %s)", cl.log.count,
                  cl.log.last);
        CHECK(cl.unknown_category == 0, "ME: messages in categories not in LogCategories: %s",
              cl.first_unknown);
        printf("  logging, ME %-23s: %d messages over the spin-up (last: [%s] %.70s)\n",
               k ? "loggingOn = false" : "loggingOn", cl.log.count, cl.log.last_category,
               cl.log.last);
        rg1->fn.Terminate(in.c);
        rg1->fn.FreeInstance(in.c);
    }
}

/* ---- 5. error paths ----------------------------------------------------------------------- */

/* A failing call: fmi3Error and a message through the logger. */
#define EXPECT_ERROR(in, call, what)                                                  \
    do {                                                                              \
        int before_ = (in)->log.count;                                                \
        fmi3Status st_ = (call);                                                      \
        CHECK(st_ == fmi3Error, "%s: status %d, want fmi3Error (%s)", what, (int)st_, \
              (in)->log.last);                                                        \
        CHECK((in)->log.count > before_, "%s: no message logged", what);              \
        printf("  error path: %-52s -> %d, \"%.110s\"\n", what, (int)st_,             \
               (in)->log.count > before_ ? (in)->log.last : "");                      \
        errors_tried++;                                                               \
        note_fmi2((in)->log.count > before_ ? (in)->log.last : "", what);             \
    } while (0)

static int errors_tried, fmi2_named;

/* The FMI 3.0 functions' messages name FMI 3.0's functions: count those naming an fmi2 one. */
static void note_fmi2(const char *message, const char *what)
{
    if (strstr(message, "fmi2")) {
        fmi2_named++;
        fprintf(stderr, "  (FMI 2.0 named in the message of %s: \"%s\")\n", what, message);
    }
}

static inst3 *fresh(int me, int init)
{
    inst3 *in = inst_new(rg1, me, me ? "me_errors" : "cs_errors");
    if (in && init && init3(in, 2.0)) {
        inst_free(in);
        return NULL;
    }
    return in;
}

/* Instantiation refused: NULL and (if there is a logger) a message. */
static void expect_no_instance(fmi3Instance c, const fmu3_log *log, const char *what, int logged)
{
    CHECK(c == NULL, "%s: an instance", what);
    if (logged)
        CHECK(log->count > 0, "%s: no message", what);
    printf("  error path: %-52s -> %s, \"%.110s\"\n", what, c ? "an instance" : "NULL",
           log->count ? log->last : "");
    errors_tried++;
    note_fmi2(log->count ? log->last : "", what);
    if (c)
        rg1->fn.FreeInstance(c);
}

static void test_instantiation_errors(void)
{
    const fmu3_api *f = &rg1->fn;
    const char *tok = rg1->md.instantiation_token, *res = rg1->resource_path;
    fmu3_log log = {0};
    log.echo = echo_logs;
    fmi3Instance c;
    c = f->InstantiateCoSimulation("wrong_token", "{not-the-token}", res, fmi3False, fmi3True,
                                   fmi3False, fmi3False, NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, wrong token", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateModelExchange("wrong_token", "{not-the-token}", res, fmi3False, fmi3True,
                                    &log, fmu3_logger);
    expect_no_instance(c, &log, "fmi3InstantiateModelExchange, wrong token", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("null_token", NULL, res, fmi3False, fmi3True, fmi3False,
                                   fmi3False, NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, token NULL", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation(NULL, tok, res, fmi3False, fmi3True, fmi3False, fmi3False, NULL,
                                   0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, instanceName NULL", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("", tok, res, fmi3False, fmi3True, fmi3False, fmi3False, NULL, 0,
                                   &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, instanceName \"\"", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("no_resources", tok, NULL, fmi3False, fmi3True, fmi3False,
                                   fmi3False, NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, resourcePath NULL", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("missing", tok, "/nonexistent/resources/", fmi3False, fmi3True,
                                   fmi3False, fmi3False, NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, a missing resourcePath", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("uri", tok, "file:///tmp/resources/", fmi3False, fmi3True,
                                   fmi3False, fmi3False, NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, a URI as resourcePath", 1);
    fmu3_log_reset(&log);
    c = f->InstantiateCoSimulation("event_mode", tok, res, fmi3False, fmi3True, fmi3True, fmi3False,
                                   NULL, 0, &log, fmu3_logger, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateCoSimulation, eventModeUsed (hasEventMode false)",
                       1);
    fmu3_log_reset(&log);
    c = f->InstantiateScheduledExecution("se", tok, res, fmi3False, fmi3True, &log, fmu3_logger,
                                         NULL, NULL, NULL);
    expect_no_instance(c, &log, "fmi3InstantiateScheduledExecution", 1);
    /* the resource path without its trailing separator: an absolute directory all the same */
    {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%.*s", (int)strlen(res) - 1, res);
        fmu3_log_reset(&log);
        c = f->InstantiateCoSimulation("no_slash", tok, path, fmi3False, fmi3True, fmi3False,
                                       fmi3False, NULL, 0, &log, fmu3_logger, NULL);
        printf("  resource path without the trailing '/': %s (%s)\n", c ? "an instance" : "NULL",
               log.count ? log.last : "no message");
        CHECK(c || log.count > 0, "a resource path without '/': NULL without a message");
        if (c)
            f->FreeInstance(c);
    }
    /* logMessage NULL is allowed (FMI 3.0): an instance that runs, and errors are survived */
    c = f->InstantiateCoSimulation("no_logger", tok, res, fmi3False, fmi3True, fmi3False, fmi3False,
                                   NULL, 0, NULL, NULL, NULL);
    CHECK(c != NULL, "fmi3InstantiateCoSimulation with logMessage NULL: no instance");
    if (c) {
        fmi3ValueReference bad = unused_vr(rg1);
        double v;
        CHECK(f->GetFloat64(c, &bad, 1, &v, 1) == fmi3Error, "an error without a logger");
        fmi3Boolean e, t, r;
        double last;
        fmi3Status st = f->EnterInitializationMode(c, fmi3False, 0, 0, fmi3True, 2.0);
        if (st == fmi3OK)
            st = f->ExitInitializationMode(c);
        if (st == fmi3OK)
            st = f->DoStep(c, 0.0, 1e-3, fmi3True, &e, &t, &r, &last);
        CHECK(st == fmi3OK, "the instance without a logger steps: %d", (int)st);
        f->FreeInstance(c);
    }
    c = f->InstantiateModelExchange("no_logger_me", tok, res, fmi3False, fmi3True, NULL, NULL);
    CHECK(c != NULL, "fmi3InstantiateModelExchange with logMessage NULL: no instance");
    if (c)
        f->FreeInstance(c);
    /* instanceEnvironment NULL is allowed too */
    c = f->InstantiateCoSimulation("no_env", tok, res, fmi3False, fmi3True, fmi3False, fmi3False,
                                   NULL, 0, NULL, fmu3_logger, NULL);
    CHECK(c != NULL, "fmi3InstantiateCoSimulation with instanceEnvironment NULL: no instance");
    if (c)
        f->FreeInstance(c);
    /* earlyReturnAllowed: allowed, never used */
    c = f->InstantiateCoSimulation("early", tok, res, fmi3False, fmi3False, fmi3False, fmi3True,
                                   NULL, 0, &log, fmu3_logger, NULL);
    CHECK(c != NULL, "fmi3InstantiateCoSimulation with earlyReturnAllowed: %s", log.last);
    if (c)
        f->FreeInstance(c);
    f->FreeInstance(NULL); /* harmless */
}

static void test_errors(void)
{
    double t0 = fmut_wall();
    const fmu3_api *f = &rg1->fn;
    inst3 *in;
    fmi3Boolean e1, e2, e3;
    double last;
    fmi3ValueReference vx = need_vr(rg1, "x"), vbad = unused_vr(rg1);
    /* calls out of order */
    if ((in = fresh(0, 0))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep before initialization");
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        f->EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0);
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep in Initialization Mode");
        EXPECT_ERROR(in, f->EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0),
                     "fmi3EnterInitializationMode twice");
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        EXPECT_ERROR(in, f->ExitInitializationMode(in->c), "fmi3ExitInitializationMode first");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) {
        double dx[64];
        EXPECT_ERROR(in, f->GetContinuousStateDerivatives(in->c, dx, rg1->md.nderivatives),
                     "fmi3GetContinuousStateDerivatives on CS");
        EXPECT_ERROR(in, f->EnterEventMode(in->c), "fmi3EnterEventMode on CS (no event mode)");
        EXPECT_ERROR(in, f->EnterContinuousTimeMode(in->c), "fmi3EnterContinuousTimeMode on CS");
        EXPECT_ERROR(in, f->EnterStepMode(in->c), "fmi3EnterStepMode (no event mode)");
        fmi3Boolean a, b, c, d, e;
        double tn;
        EXPECT_ERROR(in, f->UpdateDiscreteStates(in->c, &a, &b, &c, &d, &e, &tn),
                     "fmi3UpdateDiscreteStates in Step Mode");
        inst_free(in);
    }
    if ((in = fresh(1, 1))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep on ME");
        fmi3Boolean a, b, c, d, e;
        double tn;
        EXPECT_ERROR(in, f->UpdateDiscreteStates(in->c, &a, &b, &c, &d, &e, &tn),
                     "fmi3UpdateDiscreteStates in Continuous-Time Mode");
        EXPECT_ERROR(in, f->EnterContinuousTimeMode(in->c),
                     "fmi3EnterContinuousTimeMode in Continuous-Time Mode");
        double x[64];
        EXPECT_ERROR(in, f->GetContinuousStates(in->c, x, rg1->md.nderivatives + 1),
                     "fmi3GetContinuousStates with nx + 1");
        double z[8];
        EXPECT_ERROR(in, f->GetEventIndicators(in->c, z, rg1->md.nevent_indicators + 1),
                     "fmi3GetEventIndicators with nz + 1");
        EXPECT_ERROR(in, f->SetTime(in->c, -1.0), "fmi3SetTime before the start time");
        f->EnterEventMode(in->c);
        fmi3Boolean enter, term;
        EXPECT_ERROR(in, f->CompletedIntegratorStep(in->c, fmi3True, &enter, &term),
                     "fmi3CompletedIntegratorStep in Event Mode");
        inst_free(in);
    }
    if ((in = fresh(1, 0))) {
        EXPECT_ERROR(in, f->SetTime(in->c, 0.1), "fmi3SetTime in Instantiated");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) {
        in->initialized = 0;
        CHECK(f->Terminate(in->c) == fmi3OK, "fmi3Terminate");
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep after fmi3Terminate");
        inst_free(in);
    }
    /* value references and types */
    if ((in = fresh(0, 1))) {
        double v = 0;
        EXPECT_ERROR(in, f->GetFloat64(in->c, &vbad, 1, &v, 1), "fmi3GetFloat64 of an unknown vr");
        v = 1;
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vbad, 1, &v, 1), "fmi3SetFloat64 of an unknown vr");
        fmi3Int32 k = 0;
        EXPECT_ERROR(in, f->GetInt32(in->c, &vx, 1, &k, 1), "fmi3GetInt32 of a Float64 vr (x)");
        fmi3Boolean b = 0;
        EXPECT_ERROR(in, f->GetBoolean(in->c, &vx, 1, &b, 1), "fmi3GetBoolean of a Float64 vr");
        fmi3Float32 f32 = 0;
        EXPECT_ERROR(in, f->GetFloat32(in->c, &vx, 1, &f32, 1), "fmi3GetFloat32 of a Float64 vr");
        fmi3Int64 k64 = 0;
        EXPECT_ERROR(in, f->GetInt64(in->c, &vx, 1, &k64, 1), "fmi3GetInt64 of a Float64 vr");
        fmi3UInt8 u8 = 0;
        EXPECT_ERROR(in, f->GetUInt8(in->c, &vx, 1, &u8, 1), "fmi3GetUInt8 of a Float64 vr");
        fmi3String str = NULL;
        EXPECT_ERROR(in, f->GetString(in->c, &vx, 1, &str, 1), "fmi3GetString of a Float64 vr");
        fmi3ValueReference vs = need_vr(rg1, "spun_up");
        EXPECT_ERROR(in, f->GetFloat64(in->c, &vs, 1, &v, 1), "fmi3GetFloat64 of a Boolean vr");
        const fmu3_var *en = NULL;
        for (size_t i = 0; i < rg1->md.nvars && !en; i++)
            if (rg1->md.vars[i].type == FMU3_ENUMERATION)
                en = &rg1->md.vars[i];
        if (en)
            EXPECT_ERROR(in, f->GetInt32(in->c, &en->vr, 1, &k, 1),
                         "fmi3GetInt32 of an Enumeration (Int64's)");
        double two[2];
        fmi3ValueReference vx2[1] = {vx};
        EXPECT_ERROR(in, f->GetFloat64(in->c, vx2, 1, two, 2),
                     "fmi3GetFloat64, nValues 2 for 1 vr");
        EXPECT_ERROR(in, f->GetFloat64(in->c, NULL, 1, &v, 1), "fmi3GetFloat64, vr NULL");
        EXPECT_ERROR(in, f->GetFloat64(in->c, &vx, 1, NULL, 1), "fmi3GetFloat64, values NULL");
        CHECK(f->GetFloat64(in->c, NULL, 0, NULL, 0) == fmi3OK, "fmi3GetFloat64 of nothing");
        inst_free(in);
    }
    /* settable or not */
    if ((in = fresh(0, 1))) {
        fmi3ValueReference vr = need_vr(rg1, "contact.f1");
        double v = 0.5;
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1),
                     "fmi3SetFloat64 contact.f1 after initialization");
        vr = need_vr(rg1, "n_x");
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1), "fmi3SetFloat64 of the output n_x");
        vr = need_vr(rg1, "der(x)");
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1), "fmi3SetFloat64 of the local der(x)");
        vr = need_vr(rg1, "time");
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1), "fmi3SetFloat64 of time");
        vr = need_vr(rg1, "event.spin_up");
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1),
                     "fmi3SetFloat64 of the event indicator");
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        fmi3ValueReference vr = need_vr(rg1, "spin_up_time");
        double v = 0.5;
        EXPECT_ERROR(in, f->SetFloat64(in->c, &vr, 1, &v, 1),
                     "fmi3SetFloat64 of spin_up_time (calculated) in Instantiated");
        fmi3ValueReference vp = need_vr(rg1, "contact.f1");
        fmi3String sv = "0.5";
        EXPECT_ERROR(in, f->SetString(in->c, &vp, 1, &sv, 1), "fmi3SetString on a Float64's vr");
        inst_free(in);
    }
    /* bad values */
    if ((in = fresh(0, 1))) {
        fmi3ValueReference vr = need_vr(rg1, "speed");
        double v = NAN;
        int before = in->log.count;
        fmi3Status st = f->SetFloat64(in->c, &vr, 1, &v, 1);
        const char *where = "at the set";
        if (st == fmi3OK) {
            st = f->DoStep(in->c, 0.0, 1e-3, fmi3True, &e1, &e2, &e3, &last);
            where = "at the next step";
        }
        CHECK(st == fmi3Error && in->log.count > before, "speed = NaN: %d, no message or accepted",
              (int)st);
        printf("  error path: %-52s -> %d %s, \"%.110s\"\n", "speed = NaN", (int)st, where,
               in->log.last);
        note_fmi2(in->log.last, "speed = NaN");
        errors_tried++;
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        const fmu3_var *e = NULL;
        for (size_t i = 0; i < rg1->md.nvars && !e; i++)
            if (rg1->md.vars[i].type == FMU3_ENUMERATION
                && rg1->md.vars[i].causality == FMU3_PARAMETER)
                e = &rg1->md.vars[i];
        if (e) {
            fmi3Int64 v = 9999;
            int before = in->log.count;
            fmi3Status st = f->SetInt64(in->c, &e->vr, 1, &v, 1);
            if (st == fmi3OK) {
                st = f->EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0);
                if (st == fmi3OK)
                    st = f->ExitInitializationMode(in->c);
            }
            CHECK(st == fmi3Error && in->log.count > before, "enumeration %s = 9999 accepted (%d)",
                  e->name, (int)st);
            CHECK(strstr(in->log.last, "9999") != NULL, "the message names the value: %s",
                  in->log.last);
            printf("  error path: %-52s -> %d, \"%.110s\"\n", "an enumeration parameter = 9999",
                   (int)st, in->log.last);
            note_fmi2(in->log.last, "an enumeration parameter = 9999");
            errors_tried++;
        }
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        fmi3ValueReference vr = need_vr(rg1, "contact.f1");
        double v = -1;
        int before = in->log.count;
        fmi3Status st = f->SetFloat64(in->c, &vr, 1, &v, 1);
        if (st == fmi3OK) {
            st = f->EnterInitializationMode(in->c, fmi3False, 0, 0, fmi3True, 2.0);
            if (st == fmi3OK)
                st = f->ExitInitializationMode(in->c);
        }
        CHECK(st == fmi3Error && in->log.count > before && strstr(in->log.last, "f1"),
              "contact.f1 = -1: %d, \"%s\"", (int)st, in->log.last);
        printf("  error path: %-52s -> %d, \"%.110s\"\n", "contact.f1 = -1", (int)st, in->log.last);
        note_fmi2(in->log.last, "contact.f1 = -1");
        errors_tried++;
        inst_free(in);
    }
    /* steps */
    if ((in = fresh(0, 1))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, -1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep with h < 0");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.5, 1e-3, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep from t = 0.5 (the FMU at 0)");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) { /* FMI 3.0: communicationStepSize must be > 0 */
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 0.0, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep with h = 0");
        inst_free(in);
    }
    if ((in = fresh(1, 1))) { /* not back in time over the last fmi3EnterEventMode */
        fmi3Boolean enter, term;
        int changed, terminate;
        fmi3Status st = f->SetTime(in->c, 0.1);
        if (st == fmi3OK)
            st = f->CompletedIntegratorStep(in->c, fmi3True, &enter, &term);
        if (st == fmi3OK)
            st = f->EnterEventMode(in->c);
        if (st == fmi3OK)
            st = event_iteration(in, &changed, &terminate);
        if (st == fmi3OK)
            st = f->EnterContinuousTimeMode(in->c);
        CHECK(st == fmi3OK, "to an event at 0.1 s: %s", in->log.last);
        if (st == fmi3OK)
            EXPECT_ERROR(in, f->SetTime(in->c, 0.05), "fmi3SetTime(0.05) after an event at 0.1 s");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 2.5, fmi3True, &e1, &e2, &e3, &last),
                     "fmi3DoStep past the stop time 2 s");
        inst_free(in);
    }
    if ((in = fresh(0, 1))) {
        EXPECT_ERROR(in, f->DoStep(in->c, 0.0, 1e-3, fmi3True, NULL, NULL, NULL, NULL),
                     "fmi3DoStep with its out arguments NULL");
        inst_free(in);
    }
    /* ME values */
    if ((in = fresh(1, 1))) {
        double x[64];
        size_t nx = rg1->md.nderivatives;
        f->GetContinuousStates(in->c, x, nx);
        x[0] = NAN;
        int before = in->log.count;
        fmi3Status st = f->SetContinuousStates(in->c, x, nx);
        if (st == fmi3OK) {
            double dx[64];
            st = f->GetContinuousStateDerivatives(in->c, dx, nx);
        }
        CHECK((st == fmi3Error || st == fmi3Discard) && in->log.count > before,
              "a NaN state accepted (%d)", (int)st);
        printf("  error path: %-52s -> %d, \"%.110s\"\n", "fmi3SetContinuousStates x[0] = NaN",
               (int)st, in->log.last);
        note_fmi2(in->log.last, "fmi3SetContinuousStates x[0] = NaN");
        errors_tried++;
        inst_free(in);
    }
    /* NULL instances */
    {
        double v = 0;
        CHECK(f->GetFloat64(NULL, &vx, 1, &v, 1) == fmi3Error, "fmi3GetFloat64(NULL instance)");
        CHECK(f->DoStep(NULL, 0, 1e-3, fmi3True, &e1, &e2, &e3, &last) == fmi3Error,
              "fmi3DoStep(NULL instance)");
        CHECK(f->EnterInitializationMode(NULL, fmi3False, 0, 0, fmi3False, 0) == fmi3Error,
              "fmi3EnterInitializationMode(NULL)");
        fmi3FMUState s = NULL;
        CHECK(f->GetFMUState(NULL, &s) == fmi3Error, "fmi3GetFMUState(NULL instance)");
        CHECK(f->Terminate(NULL) == fmi3Error && f->Reset(NULL) == fmi3Error,
              "fmi3Terminate, fmi3Reset (NULL)");
        errors_tried += 5;
    }
    /* FMU states */
    if ((in = fresh(0, 1))) {
        fmi3FMUState s = NULL;
        CHECK(f->FreeFMUState(in->c, &s) == fmi3OK, "fmi3FreeFMUState of a NULL state: a no-op");
        EXPECT_ERROR(in, f->GetFMUState(in->c, NULL), "fmi3GetFMUState(state = NULL)");
        EXPECT_ERROR(in, f->SetFMUState(in->c, NULL), "fmi3SetFMUState(NULL)");
        CHECK(f->GetFMUState(in->c, &s) == fmi3OK && s, "fmi3GetFMUState");
        size_t size = 0;
        f->SerializedFMUStateSize(in->c, s, &size);
        fmi3Byte *buf = malloc(size + 1);
        EXPECT_ERROR(in, f->SerializeFMUState(in->c, s, buf, size ? size - 1 : 0),
                     "fmi3SerializeFMUState into size - 1 bytes");
        free(buf);
        f->FreeFMUState(in->c, &s);
        inst_free(in);
    }
    /* what the FMU does not offer */
    if ((in = fresh(0, 1))) {
        fmi3Clock clk = fmi3False;
        EXPECT_ERROR(in, f->GetClock(in->c, &vx, 1, &clk), "fmi3GetClock");
        EXPECT_ERROR(in, f->SetClock(in->c, &vx, 1, &clk), "fmi3SetClock");
        size_t sz = 0;
        fmi3Binary bin = NULL;
        EXPECT_ERROR(in, f->GetBinary(in->c, &vx, 1, &sz, &bin, 1), "fmi3GetBinary");
        const fmi3Byte byte = 0;
        fmi3Binary bv = &byte;
        sz = 1;
        EXPECT_ERROR(in, f->SetBinary(in->c, &vx, 1, &sz, &bv, 1), "fmi3SetBinary");
        EXPECT_ERROR(in, f->ActivateModelPartition(in->c, vx, 0.0), "fmi3ActivateModelPartition");
        double d = 0, seed = 1;
        fmi3ValueReference unk = need_vr(rg1, "n_x"), kn = need_vr(rg1, "speed");
        EXPECT_ERROR(in, f->GetDirectionalDerivative(in->c, &unk, 1, &kn, 1, &seed, 1, &d, 1),
                     "fmi3GetDirectionalDerivative");
        EXPECT_ERROR(in, f->GetAdjointDerivative(in->c, &unk, 1, &kn, 1, &seed, 1, &d, 1),
                     "fmi3GetAdjointDerivative");
        fmi3Int32 order = 1;
        EXPECT_ERROR(in, f->GetOutputDerivatives(in->c, &unk, 1, &order, &d, 1),
                     "fmi3GetOutputDerivatives");
        EXPECT_ERROR(in, f->EvaluateDiscreteStates(in->c), "fmi3EvaluateDiscreteStates");
        size_t nd = 0;
        EXPECT_ERROR(in, f->GetNumberOfVariableDependencies(in->c, unk, &nd),
                     "fmi3GetNumberOfVariableDependencies");
        size_t ei = 0, ii = 0;
        fmi3ValueReference ind = 0;
        fmi3DependencyKind dk = fmi3Dependent;
        EXPECT_ERROR(in, f->GetVariableDependencies(in->c, unk, &ei, &ind, &ii, &dk, 1),
                     "fmi3GetVariableDependencies");
        fmi3IntervalQualifier q = fmi3IntervalNotYetKnown;
        fmi3UInt64 cnt = 0, reso = 0;
        EXPECT_ERROR(in, f->GetIntervalDecimal(in->c, &vx, 1, &d, &q), "fmi3GetIntervalDecimal");
        EXPECT_ERROR(in, f->GetIntervalFraction(in->c, &vx, 1, &cnt, &reso, &q),
                     "fmi3GetIntervalFraction");
        EXPECT_ERROR(in, f->GetShiftDecimal(in->c, &vx, 1, &d), "fmi3GetShiftDecimal");
        EXPECT_ERROR(in, f->GetShiftFraction(in->c, &vx, 1, &cnt, &reso), "fmi3GetShiftFraction");
        EXPECT_ERROR(in, f->SetIntervalDecimal(in->c, &vx, 1, &d), "fmi3SetIntervalDecimal");
        EXPECT_ERROR(in, f->SetIntervalFraction(in->c, &vx, 1, &cnt, &reso),
                     "fmi3SetIntervalFraction");
        EXPECT_ERROR(in, f->SetShiftDecimal(in->c, &vx, 1, &d), "fmi3SetShiftDecimal");
        EXPECT_ERROR(in, f->SetShiftFraction(in->c, &vx, 1, &cnt, &reso), "fmi3SetShiftFraction");
        fmi3Float32 f32 = 1;
        EXPECT_ERROR(in, f->SetFloat32(in->c, &vx, 1, &f32, 1), "fmi3SetFloat32 (no Float32)");
        fmi3UInt64 u64 = 1;
        EXPECT_ERROR(in, f->SetUInt64(in->c, &vx, 1, &u64, 1), "fmi3SetUInt64 (no UInt64)");
        inst_free(in);
    }
    if ((in = fresh(0, 0))) {
        EXPECT_ERROR(in, f->EnterConfigurationMode(in->c), "fmi3EnterConfigurationMode");
        EXPECT_ERROR(in, f->ExitConfigurationMode(in->c), "fmi3ExitConfigurationMode");
        inst_free(in);
    }
    /* logging: the categories of the description, not others */
    if ((in = fresh(0, 0))) {
        const char *cat = rg1->md.ncategories ? rg1->md.categories[0] : "logEvents";
        CHECK(f->SetDebugLogging(in->c, fmi3True, 1, &cat) == fmi3OK, "fmi3SetDebugLogging(%s): %s",
              cat, in->log.last);
        CHECK(f->SetDebugLogging(in->c, fmi3True, 0, NULL) == fmi3OK, "fmi3SetDebugLogging(all)");
        CHECK(f->SetDebugLogging(in->c, fmi3False, 0, NULL) == fmi3OK, "fmi3SetDebugLogging(off)");
        const char *bad = "logNoSuchCategory";
        int before = in->log.count;
        fmi3Status st = f->SetDebugLogging(in->c, fmi3True, 1, &bad);
        CHECK((st == fmi3Error || st == fmi3Warning) && in->log.count > before,
              "fmi3SetDebugLogging of an unknown category: %d", (int)st);
        printf("  error path: %-52s -> %d, \"%.110s\"\n", "fmi3SetDebugLogging(logNoSuchCategory)",
               (int)st, in->log.last);
        note_fmi2(in->log.last, "fmi3SetDebugLogging(logNoSuchCategory)");
        errors_tried++;
        inst_free(in);
    }
    /* after all that, a fresh instance works */
    if ((in = fresh(0, 1))) {
        CHECK(step3(in, 0.0, 1e-3, fmi3True, NULL) == 0, "a fresh instance after the errors steps");
        inst_free(in);
    }
    CHECK(fmi2_named == 0, "%d of the FMI 3.0 functions' messages name FMI 2.0 functions",
          fmi2_named);
    printf("  %d error paths tried, %d messages name FMI 2.0 functions; %.2f s\n", errors_tried,
           fmi2_named, fmut_wall() - t0);
}

/* ---- 6. the coupled airframe ---------------------------------------------------------------- */

typedef struct {
    double max_N, max_stroke, t_max_N;
    int ok;
    size_t n;
    double *trace; /* n x 3: attachment.vertical, N, stroke after every step */
} coupled_result;

/* RG-1L's gear (the airframe as inputs) with the sprung mass integrated here (semi-implicit
 * Euler, m z'' = -m g + L + F_vertical), the inputs set before every step of h; to T. */
static coupled_result coupled3(double h, double T)
{
    coupled_result r = {0, 0, 0, 0, 0, NULL};
    inst3 *in = inst_new(rg1l_in, 0, "coupled");
    if (!in)
        return r;
    const fmu3_api *f = &rg1l_in->fn;
    fmi3ValueReference vin[2], vout[3];
    const char *inputs[] = {"attachment_z", "attachment_vz"};
    const char *outputs[] = {"attachment.vertical", "N", "stroke"};
    if (vrs_of(rg1l_in, inputs, 2, vin) || vrs_of(rg1l_in, outputs, 3, vout)
        || set_f64(in, "run.output_step", h) || init3(in, 2.0)) {
        inst_free(in);
        return r;
    }
    double m = get_f64(in, "airframe.mass"), L = get_f64(in, "airframe.lift"),
           vs = get_f64(in, "airframe.sink_speed");
    CHECK(m > 0 && L > 0 && vs > 0, "airframe m %g, L %g, sink %g", m, L, vs);
    long steps = lround(T / h);
    r.trace = malloc((size_t)steps * 3 * sizeof *r.trace);
    double z = 0, vz = -vs, t = 0, y[3];
    for (long k = 0; k < steps; k++) {
        double u[2] = {z, vz};
        if (f->SetFloat64(in->c, vin, 2, u, 2) != fmi3OK || step3(in, t, h, fmi3True, NULL)
            || f->GetFloat64(in->c, vout, 3, y, 3) != fmi3OK) {
            CHECK(0, "coupled run h = %g stopped at t = %g: %s", h, t, in->log.last);
            inst_free(in);
            return r;
        }
        t = (double)(k + 1) * h;
        vz += h * (-m * G_STD + L + y[0]) / m;
        z += h * vz;
        if (y[1] > r.max_N) {
            r.max_N = y[1];
            r.t_max_N = t;
        }
        r.max_stroke = fmax(r.max_stroke, y[2]);
        memcpy(r.trace + 3 * r.n++, y, sizeof y);
    }
    r.ok = 1;
    inst_free(in);
    return r;
}

/* The same loop through the FMI 2.0 twin (its trace only). */
static coupled_result coupled2(double h, double T)
{
    coupled_result r = {0, 0, 0, 0, 0, NULL};
    inst2 *in = inst2_new(rg1l_in_v2, fmi2CoSimulation, "coupled2");
    if (!in)
        return r;
    const fmu_api *f = &rg1l_in_v2->fn;
    const char *inputs[] = {"attachment_z", "attachment_vz"};
    const char *outputs[] = {"attachment.vertical", "N", "stroke"};
    fmi2ValueReference vin[2], vout[3];
    for (int i = 0; i < 2; i++)
        vin[i] = fmu_vr(rg1l_in_v2, inputs[i]);
    for (int i = 0; i < 3; i++)
        vout[i] = fmu_vr(rg1l_in_v2, outputs[i]);
    if (inst2_set_real(in, "run.output_step", h) || inst2_init(in, 0, 2.0)) {
        inst2_free(in);
        return r;
    }
    fmi2ValueReference par[3] = {fmu_vr(rg1l_in_v2, "airframe.mass"),
                                 fmu_vr(rg1l_in_v2, "airframe.lift"),
                                 fmu_vr(rg1l_in_v2, "airframe.sink_speed")};
    double p[3] = {NAN, NAN, NAN};
    f->GetReal(in->c, par, 3, p);
    long steps = lround(T / h);
    r.trace = malloc((size_t)steps * 3 * sizeof *r.trace);
    double z = 0, vz = -p[2], t = 0, y[3];
    for (long k = 0; k < steps; k++) {
        double u[2] = {z, vz};
        if (f->SetReal(in->c, vin, 2, u) != fmi2OK || f->DoStep(in->c, t, h, fmi2True) != fmi2OK
            || f->GetReal(in->c, vout, 3, y) != fmi2OK) {
            CHECK(0, "FMI 2.0 coupled run stopped at t = %g: %s", t, in->log.last);
            inst2_free(in);
            return r;
        }
        t = (double)(k + 1) * h;
        vz += h * (-p[0] * G_STD + p[1] + y[0]) / p[0];
        z += h * vz;
        memcpy(r.trace + 3 * r.n++, y, sizeof y);
    }
    r.ok = 1;
    inst2_free(in);
    return r;
}

static void test_coupled(void)
{
    double t0 = fmut_wall();
    double want_N = summary_num(sum_rg1l, "max_N"), want_s = summary_num(sum_rg1l, "max_stroke");
    const double hs[] = {1e-3, 2.5e-4};
    double dN[2] = {NAN, NAN}, ds[2] = {NAN, NAN};
    int ok = 1;
    for (int i = 0; i < 2; i++) {
        double ti = fmut_wall();
        coupled_result r = coupled3(hs[i], 0.3);
        ok &= r.ok;
        if (r.ok) {
            dN[i] = rel(r.max_N, want_N, want_N);
            ds[i] = rel(r.max_stroke, want_s, want_s);
            printf("  coupled h = %-7g: peak N %.8g (at %.4g s; two-mass %.8g, rel %.3g), max "
                   "stroke %.8g (two-mass %.8g, rel %.3g); %.2f s\n",
                   hs[i], r.max_N, r.t_max_N, want_N, dN[i], r.max_stroke, want_s, ds[i],
                   fmut_wall() - ti);
        }
        if (r.ok && i == 0) { /* the same loop through FMI 2.0 */
            coupled_result r2 = coupled2(hs[i], 0.3);
            CHECK(r2.ok && r2.n == r.n, "the FMI 2.0 coupled run");
            if (r2.ok && r2.n == r.n) {
                size_t nd = count_differing(r.trace, r2.trace, 3 * r.n);
                CHECK(nd == 0, "coupled h = %g: %zu of %zu outputs differ between FMI 3.0 and 2.0",
                      hs[i], nd, 3 * r.n);
                printf("  coupled h = %g through FMI 2.0: %zu of %zu outputs differ\n", hs[i], nd,
                       3 * r.n);
            }
            free(r2.trace);
        }
        free(r.trace);
    }
    CHECK(ok, "coupled runs");
    if (!ok)
        return;
    double pN = log(dN[0] / dN[1]) / log(hs[0] / hs[1]),
           ps = log(ds[0] / ds[1]) / log(hs[0] / hs[1]);
    printf("  coupled: observed order 1e-3 -> 2.5e-4: peak N %.2f, max stroke %.2f; %.2f s\n", pN,
           ps, fmut_wall() - t0);
    /* explicit coupling, a first-order airframe integrator: order about 1 (measured through FMI
     * 2.0: 1.06 and 1.00 over the same pair) */
    CHECK(dN[1] < dN[0] && ds[1] < ds[0],
          "the difference shrinks with h (N %.3g -> %.3g, stroke "
          "%.3g -> %.3g)",
          dN[0], dN[1], ds[0], ds[1]);
    CHECK(pN > 0.8 && pN < 1.3 && ps > 0.8 && ps < 1.3, "observed orders %.3g, %.3g (want 1)", pN,
          ps);
    CHECK(dN[1] < 5e-4 && ds[1] < 3e-3,
          "at h = 2.5e-4 within 0.05%% (N: %.3g) and 0.3%% (stroke: "
          "%.3g) of the two-mass model",
          dN[1], ds[1]);
}

/* ---- main ---------------------------------------------------------------------------------- */

static int read_sim(const char *dir, series *ts, char **sum, size_t rows)
{
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/%s/timeseries.csv", workdir, dir);
    int ok = series_read(path, ts) == 0 && ts->nrows == rows;
    CHECK(ok, "%s/timeseries.csv: %zu rows, want %zu", dir, ts->nrows, rows);
    snprintf(path, sizeof path, "%s/%s/summary.json", workdir, dir);
    *sum = slurp(path, NULL);
    CHECK(*sum != NULL, "%s/summary.json", dir);
    return ok && *sum ? 0 : -1;
}

static fmu3_t *open3(const char *file)
{
    char path[PATH_MAX + 64], err[1024];
    snprintf(path, sizeof path, "%s/%s", workdir, file);
    fmu3_t *fmu = NULL;
    int rc = fmu3_open(path, &fmu, err, sizeof err);
    CHECK(rc == 0, "fmu3_open %s: %s", file, err);
    return fmu;
}

static fmu_t *open2(const char *file)
{
    char path[PATH_MAX + 64], err[1024];
    snprintf(path, sizeof path, "%s/%s", workdir, file);
    fmu_t *fmu = NULL;
    int rc = fmu_open(path, &fmu, err, sizeof err);
    CHECK(rc == 0, "fmu_open %s: %s", file, err);
    return fmu;
}

static int setup(void)
{
    const char *bin = fmut_env_or("SHIMMY_BIN", "shimmy"),
               *src = fmut_env_or("SHIMMY_SOURCE_DIR", ".");
    const char *l = "examples/rg1_landing.ini";
    int rc = shell("'%s' fmu '%s/examples/rg1.ini' --fmi 3 --out '%s/rg1.fmu'", bin, src, workdir);
    rc |= shell("'%s' fmu '%s/%s' --fmi 3 --out '%s/rg1l_in.fmu' --name rg1l_in --airframe inputs",
                bin, src, l, workdir);
    rc |= shell("'%s' fmu '%s/%s' --fmi 3 --out '%s/rg1l_int.fmu' --name rg1l_int --airframe "
                "internal",
                bin, src, l, workdir);
    CHECK(rc == 0, "shimmy fmu --fmi 3");
    int rc2 = shell("'%s' fmu '%s/examples/rg1.ini' --out '%s/rg1_v2.fmu'", bin, src, workdir);
    rc2 |= shell("'%s' fmu '%s/%s' --out '%s/rg1l_in_v2.fmu' --name rg1l_in --airframe "
                 "inputs",
                 bin, src, l, workdir);
    rc2 |= shell("'%s' fmu '%s/%s' --out '%s/rg1l_int_v2.fmu' --name rg1l_int --airframe internal",
                 bin, src, l, workdir);
    CHECK(rc2 == 0, "shimmy fmu (FMI 2.0)");
    int rs = shell("'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_rg1' --set "
                   "run.output_step=0.001 --no-plot",
                   bin, src, workdir);
    rs |= shell("'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_rg1_8' --set "
                "run.output_step=0.001 --set run.rtol=1e-8 --set run.atol=1e-10 --no-plot",
                bin, src, workdir);
    rs |= shell("'%s' simulate '%s/%s' --out '%s/sim_rg1l' --no-plot", bin, src, l, workdir);
    rs |= shell("'%s' simulate '%s/%s' --out '%s/sim_rg1l_8' --set run.rtol=1e-8 --set "
                "run.atol=1e-10 --no-plot",
                bin, src, l, workdir);
    CHECK(rs == 0, "shimmy simulate");
    int rr = read_sim("sim_rg1", &sim_rg1, &sum_rg1, 2001)
             | read_sim("sim_rg1_8", &sim_rg1_8, &sum_rg1_8, 2001)
             | read_sim("sim_rg1l", &sim_rg1l, &sum_rg1l, 4001)
             | read_sim("sim_rg1l_8", &sim_rg1l_8, &sum_rg1l_8, 4001);
    if (rc || rc2 || rs || rr)
        return -1;
    rg1 = open3("rg1.fmu");
    rg1l_in = open3("rg1l_in.fmu");
    rg1l_int = open3("rg1l_int.fmu");
    rg1_v2 = open2("rg1_v2.fmu");
    rg1l_in_v2 = open2("rg1l_in_v2.fmu");
    rg1l_int_v2 = open2("rg1l_int_v2.fmu");
    return rg1 && rg1l_in && rg1l_int && rg1_v2 && rg1l_in_v2 && rg1l_int_v2 ? 0 : -1;
}

/* The importer itself: a file that is no FMU, an FMI 2.0 FMU (no x86_64-linux binary), a
 * missing one: refused with a message, nothing left behind. */
static void test_importer_refuses(void)
{
    char path[PATH_MAX + 64], err[1024];
    fmu3_t *fmu = (fmu3_t *)1;
    snprintf(path, sizeof path, "%s/sim_rg1/summary.json", workdir);
    CHECK(fmu3_open(path, &fmu, err, sizeof err) != 0 && !fmu && *err, "a JSON file: %s", err);
    snprintf(path, sizeof path, "%s/rg1_v2.fmu", workdir);
    CHECK(fmu3_open(path, &fmu, err, sizeof err) != 0 && !fmu && *err,
          "the FMI 2.0 FMU through the FMI 3.0 importer: %s", err);
    snprintf(path, sizeof path, "%s/none.fmu", workdir);
    CHECK(fmu3_open(path, &fmu, err, sizeof err) != 0 && !fmu && *err, "a missing FMU: %s", err);
    fmu3_close(NULL);
}

int main(void)
{
    double t0 = fmut_wall();
    echo_logs = fmut_echo_requested();
    if (fmut_workdir_make(workdir, sizeof workdir, "test_fmu3"))
        return 1;
    printf("1. the checker\n");
    test_checker();
    if (setup() == 0) {
        test_importer_refuses();
        printf("1. descriptions\n");
        check_description(rg1, "RG-1", "rg1", 0, 0, &sim_rg1);
        check_description(rg1l_in, "RG-1L inputs", "rg1l_in", 1, 0, &sim_rg1l);
        check_description(rg1l_int, "RG-1L internal", "rg1l_int", 1, 1, &sim_rg1l);
        check_twin(rg1, rg1_v2, "RG-1");
        check_twin(rg1l_in, rg1l_in_v2, "RG-1L inputs");
        check_twin(rg1l_int, rg1l_int_v2, "RG-1L internal");
        check_binary(rg1, "RG-1");
        check_binary(rg1l_in, "RG-1L inputs");
        check_binary(rg1l_int, "RG-1L internal");
        test_checker_on_rg1();
        printf("2. Co-Simulation\n");
        test_cs_rg1();
        test_cs_rg1l_internal();
        test_cs_versions();
        test_cs_tolerance();
        test_params();
        test_initial_unknowns();
        printf("3. Model Exchange\n");
        test_me_versions(rg1, rg1_v2, "RG-1 ME vs FMI 2.0");
        test_me_versions(rg1l_int, rg1l_int_v2, "RG-1L internal ME vs FMI 2.0");
        test_me_rg1();
        test_me_landing();
        printf("4. FMU states, reset, start values\n");
        test_states_cs();
        test_states_me();
        test_two_instances();
        test_reset();
        test_start_values(rg1, "RG-1");
        test_start_values(rg1l_in, "RG-1L inputs");
        test_start_values(rg1l_int, "RG-1L internal");
        test_misc();
        test_logging();
        printf("5. error paths\n");
        test_instantiation_errors();
        test_errors();
        printf("6. coupled airframe\n");
        test_coupled();
    }
    fmu3_close(rg1);
    fmu3_close(rg1l_in);
    fmu3_close(rg1l_int);
    fmu_close(rg1_v2);
    fmu_close(rg1l_in_v2);
    fmu_close(rg1l_int_v2);
    series_free(&sim_rg1);
    series_free(&sim_rg1_8);
    series_free(&sim_rg1l);
    series_free(&sim_rg1l_8);
    free(sum_rg1);
    free(sum_rg1_8);
    free(sum_rg1l);
    free(sum_rg1l_8);
    fmut_workdir_remove(workdir);
    printf("test_fmu3: %.1f s\n", fmut_wall() - t0);
    return check_report("test_fmu3");
}
