/* The FMI 2.0 export (`shimmy fmu`), through the project's own importer (fmi_import.c): every
 * FMU figure here comes from dlopen'ed fmi2 calls; the references are the files of
 * `shimmy simulate` (timeseries.csv, summary.json), run as a separate process.
 *  1. the model descriptions against the standard's rules (and the checker against broken ones);
 *  2. Co-Simulation of RG-1 (and RG-1L's two-mass model) at h = run.output_step against
 *     simulate's time series; variable steps; the experiment's tolerance; parameters set
 *     through the FMI against simulate --set; the initial unknowns in initialization mode;
 *  3. Model Exchange: a fixed-step RK4 loop over the first 50 ms, and a CVODE loop with root
 *     finding on the event indicators over the whole touchdown (RG-1 and RG-1L);
 *  4. FMU states: get/set, serialize into a second instance, two instances side by side;
 *     fmi2Reset; inputs at their start values; start values read back;
 *  5. error paths: each returns fmi2Error or fmi2Discard (or NULL), logs, and the process goes
 *     on; resource locations;
 *  6. the worked example of docs/fmu.md: RG-1L's gear coupled to an airframe mass integrated
 *     here, against the two-mass model of simulate, as the communication step shrinks.
 * SHIMMY_BIN (the CLI) and SHIMMY_SOURCE_DIR come from ctest; SHIMMY_FMU_ECHO=1 prints the
 * FMUs' log messages. */
#include <errno.h>
#include <limits.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cvode/cvode.h>
#include <lapacke.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "check.h"
#include "fmi_import.h"
#include "fmu_testing.h"
#include "slurp.h"

static char workdir[PATH_MAX];
static fmu_t *rg1, *rg1l_in, *rg1l_int;
static int echo_logs;

/* ---- environment, commands, files ----------------------------------------------------- */

/* Runs the formatted command in the work directory (fmut_vshell); its exit status. */
static int run_cmd(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = fmut_vshell(workdir, fmt, ap);
    va_end(ap);
    return rc;
}

/* ---- instances ------------------------------------------------------------------------- */

typedef struct {
    const fmu_t *fmu;
    fmi2Component c;
    fmi2Type kind;
    int initialized; /* inst_init succeeded: fmi2Terminate before fmi2FreeInstance */
    fmu_log log;
    fmi2CallbackFunctions cb; /* must live as long as the instance */
} inst_t;

static inst_t *inst_new(const fmu_t *fmu, fmi2Type kind, const char *name)
{
    inst_t *in = calloc(1, sizeof *in);
    in->fmu = fmu;
    in->kind = kind;
    in->log.echo = echo_logs;
    in->cb = fmu_callbacks(&in->log);
    in->c = fmu_instantiate(fmu, kind, name, &in->cb);
    CHECK(in->c != NULL, "fmi2Instantiate %s (%s): %s", name,
          kind == fmi2CoSimulation ? "CS" : "ME", in->log.last);
    if (!in->c) {
        free(in);
        return NULL;
    }
    return in;
}

/* fmi2Terminate (if initialized and nothing failed), then fmi2FreeInstance. */
static void inst_free(inst_t *in)
{
    if (!in)
        return;
    if (in->c && in->initialized && !in->log.errors) {
        fmi2Status st = in->fmu->fn.Terminate(in->c);
        CHECK(st == fmi2OK, "fmi2Terminate: %d: %s", (int)st, in->log.last);
    }
    if (in->c)
        in->fmu->fn.FreeInstance(in->c);
    free(in);
}

static fmi2ValueReference vr_of(const fmu_t *fmu, const char *name)
{
    fmi2ValueReference vr = fmu_vr(fmu, name);
    CHECK(vr != FMU_NO_VR, "the FMU has no variable %s", name);
    return vr;
}

static double get_real(inst_t *in, const char *name)
{
    fmi2ValueReference vr = vr_of(in->fmu, name);
    double v = NAN;
    if (vr == FMU_NO_VR)
        return v;
    fmi2Status st = in->fmu->fn.GetReal(in->c, &vr, 1, &v);
    CHECK(st == fmi2OK, "fmi2GetReal %s: status %d: %s", name, (int)st, in->log.last);
    return v;
}

static int set_real(inst_t *in, const char *name, double v)
{
    fmi2ValueReference vr = vr_of(in->fmu, name);
    if (vr == FMU_NO_VR)
        return -1;
    fmi2Status st = in->fmu->fn.SetReal(in->c, &vr, 1, &v);
    CHECK(st == fmi2OK, "fmi2SetReal %s = %g: status %d: %s", name, v, (int)st, in->log.last);
    return st == fmi2OK ? 0 : -1;
}

/* SetupExperiment (the tolerance left to the FMU; stop time defined if stop > 0), Enter and
 * ExitInitializationMode. For ME, the event iteration and EnterContinuousTimeMode too. */
static int inst_init(inst_t *in, double stop)
{
    fmi2Status st = fmut_fmi2_init(&in->fmu->fn, in->c, in->kind == fmi2ModelExchange, stop > 0,
                                   stop > 0 ? stop : 0);
    CHECK(st == fmi2OK, "initialization: status %d: %s", (int)st, in->log.last);
    in->initialized = st == fmi2OK;
    return st == fmi2OK ? 0 : -1;
}

/* The value references of names (all Real); -1 if one is missing. */
static int vrs_of(const fmu_t *fmu, const char *const *names, size_t n, fmi2ValueReference *vr)
{
    int ok = 0;
    for (size_t i = 0; i < n; i++) {
        vr[i] = vr_of(fmu, names[i]);
        if (vr[i] == FMU_NO_VR)
            ok = -1;
    }
    return ok;
}

/* ---- 1. model descriptions ---------------------------------------------------------- */

static const char mini_xml[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"mini\" guid=\"{0}\"\n"
    "  numberOfEventIndicators=\"1\" variableNamingConvention=\"structured\">\n"
    " <ModelExchange modelIdentifier=\"mini\" canGetAndSetFMUstate=\"true\"/>\n"
    " <CoSimulation modelIdentifier=\"mini\" canHandleVariableCommunicationStepSize=\"true\"/>\n"
    " <UnitDefinitions><Unit name=\"m\"><BaseUnit m=\"1\"/></Unit>\n"
    "  <Unit name=\"m/s\"><BaseUnit m=\"1\" s=\"-1\"/></Unit><Unit name=\"kg\"><BaseUnit "
    "kg=\"1\"/></Unit>\n"
    " </UnitDefinitions>\n"
    " <TypeDefinitions><SimpleType name=\"Mode\"><Enumeration><Item name=\"a\" value=\"1\"/>\n"
    "  <Item name=\"b\" value=\"2\"/></Enumeration></SimpleType></TypeDefinitions>\n"
    " <DefaultExperiment startTime=\"0\" stopTime=\"1\" tolerance=\"1e-6\" stepSize=\"1e-3\"/>\n"
    " <ModelVariables>\n"
    "  <ScalarVariable name=\"time\" valueReference=\"0\" causality=\"independent\" "
    "variability=\"continuous\"><Real/></ScalarVariable>\n"
    "  <ScalarVariable name=\"x\" valueReference=\"1\" causality=\"output\" "
    "variability=\"continuous\" initial=\"exact\"><Real unit=\"m\" start=\"0\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"der(x)\" valueReference=\"2\" causality=\"local\" "
    "variability=\"continuous\"><Real unit=\"m/s\" derivative=\"2\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"u\" valueReference=\"3\" causality=\"input\" "
    "variability=\"continuous\"><Real unit=\"m/s\" start=\"1\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"p.m\" valueReference=\"4\" causality=\"parameter\" "
    "variability=\"fixed\" initial=\"exact\"><Real unit=\"kg\" start=\"2\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"p.mode\" valueReference=\"0\" causality=\"parameter\" "
    "variability=\"fixed\"><Enumeration declaredType=\"Mode\" start=\"1\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"y\" valueReference=\"5\" causality=\"output\" "
    "variability=\"continuous\"><Real unit=\"m\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"flag\" valueReference=\"0\" causality=\"output\" "
    "variability=\"discrete\"><Boolean/></ScalarVariable>\n"
    "  <ScalarVariable name=\"m2\" valueReference=\"6\" causality=\"calculatedParameter\" "
    "variability=\"fixed\"><Real unit=\"kg\"/></ScalarVariable>\n"
    "  <ScalarVariable name=\"label\" valueReference=\"0\" causality=\"parameter\" "
    "variability=\"fixed\"><String start=\"t\"/></ScalarVariable>\n"
    " </ModelVariables>\n"
    " <ModelStructure>\n"
    "  <Outputs><Unknown index=\"2\"/><Unknown index=\"7\" dependencies=\"2 4\"/><Unknown "
    "index=\"8\" dependencies=\"\"/></Outputs>\n"
    "  <Derivatives><Unknown index=\"3\" dependencies=\"2 4\"/></Derivatives>\n"
    "  <InitialUnknowns><Unknown index=\"3\" dependencies=\"2 4 5\"/><Unknown index=\"7\"/>"
    "<Unknown index=\"8\"/><Unknown index=\"9\" dependencies=\"5\"/></InitialUnknowns>\n"
    " </ModelStructure>\n"
    "</fmiModelDescription>\n";

/* mini_xml with the first `from` replaced by `to`: the checker must fail with `want` in its
 * message. */
static void expect_broken(const char *from, const char *to, const char *want)
{
    size_t n = 0;
    char *xml = fmut_mutate(mini_xml, from, to, &n);
    CHECK(xml != NULL, "mutation source \"%s\" not in the mini description", from);
    if (!xml)
        return;
    fmu_md md;
    char err[4096];
    int rc = fmu_md_parse_memory(xml, n, &md, err, sizeof err);
    CHECK(rc == 0, "mutated description parses: %s", err);
    if (rc == 0) {
        rc = fmu_md_check(&md, err, sizeof err);
        CHECK(rc != 0 && strstr(err, want),
              "\"%s\" -> \"%s\": want a failure with \"%s\", got %d: %s", from, to, want, rc, err);
        fmu_md_free(&md);
    }
    free(xml);
}

static void test_checker(void)
{
    fmu_md md;
    char err[4096];
    CHECK(fmu_md_parse_memory(mini_xml, strlen(mini_xml), &md, err, sizeof err) == 0, "mini: %s",
          err);
    CHECK(fmu_md_check(&md, err, sizeof err) == 0, "the mini description is consistent: %s", err);
    CHECK(md.nvars == 10 && md.noutputs == 3 && md.nderivatives == 1 && md.ninitial_unknowns == 4
              && md.ntypes == 1 && md.types[0].nitems == 2 && md.nunits == 3,
          "mini parsed: %zu vars %zu outputs", md.nvars, md.noutputs);
    CHECK(md.vars[2].derivative == 2 && md.vars[5].type == FMU_ENUMERATION
              && md.vars[5].start_real == 1 && md.outputs[1].deps_given && md.outputs[1].ndeps == 2
              && md.outputs[2].deps_given && md.outputs[2].ndeps == 0 && !md.outputs[0].deps_given,
          "mini details");
    CHECK(md.cs.present && md.cs.can_handle_variable_communication_step_size
              && md.me.can_get_and_set_fmu_state && !md.me.can_serialize_fmu_state,
          "capability flags");
    fmu_md_free(&md);
    CHECK(fmu_md_parse_memory("<a><b></a>", 10, &md, err, sizeof err) != 0 && *err,
          "malformed XML refused: %s", err);

    expect_broken("name=\"y\" valueReference=\"5\"", "name=\"y\" valueReference=\"4\"",
                  "value reference 4");
    expect_broken("<Unknown index=\"7\" dependencies=\"2 4\"/>",
                  "<Unknown index=\"17\" dependencies=\"2 4\"/>", "index 17, not in 1..10");
    expect_broken("dependencies=\"2 4\"/></Derivatives>", "dependencies=\"2 40\"/></Derivatives>",
                  "depends on index 40");
    expect_broken("derivative=\"2\"", "derivative=\"8\"", "not a continuous Real");
    expect_broken("<Derivatives><Unknown index=\"3\" dependencies=\"2 4\"/></Derivatives>",
                  "<Derivatives/>", "not in Derivatives");
    expect_broken("<Unknown index=\"8\" dependencies=\"\"/>", "", "output flag is not in Outputs");
    expect_broken("valueReference=\"4\" causality=\"parameter\" variability=\"fixed\"",
                  "valueReference=\"4\" causality=\"parameter\" variability=\"continuous\"",
                  "causality parameter with variability continuous");
    expect_broken("causality=\"input\" variability=\"continuous\"",
                  "causality=\"input\" variability=\"continuous\" initial=\"exact\"",
                  "initial exact is not allowed for causality input");
    expect_broken("causality=\"input\" variability=\"continuous\"",
                  "causality=\"input\" variability=\"constant\"",
                  "causality input with variability constant");
    expect_broken("<Real unit=\"m\"/></ScalarVariable>",
                  "<Real unit=\"m\" start=\"0\"/></ScalarVariable>",
                  "y (output, initial calculated) must not have a start");
    expect_broken("<Real unit=\"kg\" start=\"2\"/>", "<Real unit=\"kg\"/>",
                  "p.m (parameter, initial exact) has no start");
    expect_broken("<Real unit=\"kg\"/></ScalarVariable>", "<Real unit=\"lb\"/></ScalarVariable>",
                  "unit \"lb\" not in UnitDefinitions");
    expect_broken("declaredType=\"Mode\"", "declaredType=\"Mood\"", "declaredType \"Mood\"");
    expect_broken("name=\"y\"", "name=\"x\"", "name x used");
    expect_broken("numberOfEventIndicators=\"1\"", "numberOfEventIndicators=\"-1\"",
                  "numberOfEventIndicators");
    expect_broken("numberOfEventIndicators=\"1\"", "numberOfEventIndicators=\"1.5\"",
                  "numberOfEventIndicators");
    expect_broken("<Unknown index=\"9\" dependencies=\"5\"/>", "", "InitialUnknowns lacks m2");
    expect_broken("<Unknown index=\"8\"/><Unknown index=\"9\"",
                  "<Unknown index=\"8\"/><Unknown index=\"10\"/><Unknown index=\"9\"",
                  "InitialUnknowns lists label");
    expect_broken("<Real/></ScalarVariable>", "<Real start=\"0\"/></ScalarVariable>",
                  "time (independent, initial (none)) must not have a start");
    expect_broken("causality=\"calculatedParameter\" variability=\"fixed\"",
                  "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"exact\"",
                  "initial exact is not allowed for causality calculatedParameter");
    expect_broken("<Derivatives><Unknown index=\"3\" dependencies=\"2 4\"/>",
                  "<Derivatives><Unknown index=\"3\" dependencies=\"2 4\"/><Unknown index=\"7\"/>",
                  "Derivatives lists y");
    expect_broken("<Unknown index=\"7\" dependencies=\"2 4\"/>",
                  "<Unknown index=\"7\" dependencies=\"2 5\"/>",
                  "y depends on p.m, which is not a known");
    expect_broken("declaredType=\"Mode\" start=\"1\"", "declaredType=\"Mode\" start=\"3\"",
                  "not a value of enumeration Mode");
    expect_broken("causality=\"output\" variability=\"discrete\"><Boolean/>",
                  "causality=\"output\" variability=\"continuous\"><Boolean/>",
                  "cannot be continuous");
    expect_broken("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", "fmiVersion");
    expect_broken("<ModelExchange modelIdentifier=\"mini\"",
                  "<ModelExchange modelIdentifier=\"2mini\"", "not a C identifier");
}

/* The real RG-1 description, broken in memory and mended again. */
static void test_checker_on_rg1(void)
{
    fmu_md *md = &rg1->md;
    char err[8192];
    int r1 = -1, r2 = -1, b = -1;
    for (size_t i = 0; i < md->nvars; i++) {
        if (md->vars[i].type == FMU_REAL && r1 < 0)
            r1 = (int)i;
        else if (md->vars[i].type == FMU_REAL && r2 < 0)
            r2 = (int)i;
        if (md->vars[i].type == FMU_BOOLEAN && b < 0)
            b = (int)i;
    }
    CHECK(r1 >= 0 && r2 >= 0 && b >= 0 && md->noutputs > 0 && md->nderivatives > 0,
          "RG-1: two Reals, a Boolean, outputs and derivatives");
    if (r1 < 0 || r2 < 0 || b < 0 || !md->noutputs || !md->nderivatives
        || md->derivatives[0].index < 1 || (size_t)md->derivatives[0].index > md->nvars)
        return;
    fmi2ValueReference keep = md->vars[r2].vr;
    md->vars[r2].vr = md->vars[r1].vr;
    CHECK(fmu_md_check(md, err, sizeof err) != 0 && strstr(err, "value reference"),
          "duplicate Real vr found: %s", err);
    md->vars[r2].vr = keep;
    int ki = md->outputs[0].index;
    md->outputs[0].index = (int)md->nvars + 5;
    CHECK(fmu_md_check(md, err, sizeof err) != 0 && strstr(err, "not in 1.."),
          "dangling Outputs index found: %s", err);
    md->outputs[0].index = ki;
    fmu_var *d = &md->vars[md->derivatives[0].index - 1];
    int kd = d->derivative;
    d->derivative = b + 1;
    CHECK(fmu_md_check(md, err, sizeof err) != 0 && strstr(err, "not a continuous Real"),
          "derivative of a Boolean found: %s", err);
    d->derivative = kd;
    CHECK(fmu_md_check(md, err, sizeof err) == 0, "RG-1 mended: %s", err);
}

/* The states (the variables Derivatives' entries are derivatives of), by name. */
static size_t state_names(const fmu_t *fmu, const char **names, size_t cap)
{
    size_t n = 0;
    for (size_t k = 0; k < fmu->md.nderivatives && n < cap; k++) {
        int i = fmu->md.derivatives[k].index;
        if (i < 1 || (size_t)i > fmu->md.nvars)
            continue;
        int s = fmu->md.vars[i - 1].derivative;
        if (s >= 1 && (size_t)s <= fmu->md.nvars)
            names[n++] = fmu->md.vars[s - 1].name;
    }
    return n;
}

static void expect_var(const fmu_t *fmu, const char *what, const char *name, fmu_type type,
                       fmu_causality caus)
{
    const fmu_var *v = fmu_var_by_name(fmu, name);
    CHECK(v && v->type == type && v->causality == caus, "%s: variable %s as %s, causality %d (%s)",
          what, name, fmu_type_name(type), (int)caus, v ? "wrong type or causality" : "missing");
}

/* One FMU's description: the standard's rules, then what the export promises. */
static void check_fmu_description(const fmu_t *fmu, const char *what, int landing, int internal,
                                  const series *ts)
{
    char err[16384];
    int rc = fmu_check_description(fmu, err, sizeof err);
    CHECK(rc == 0, "%s: modelDescription.xml breaks the standard's rules: %s", what, err);
    const fmu_md *md = &fmu->md;
    CHECK(md->fmi_version && !strcmp(md->fmi_version, "2.0"), "%s: fmiVersion", what);
    CHECK(md->variable_naming_convention && !strcmp(md->variable_naming_convention, "structured"),
          "%s: variableNamingConvention structured", what);
    CHECK(md->me.present && md->cs.present, "%s: both ModelExchange and CoSimulation", what);
    CHECK(md->me.can_get_and_set_fmu_state && md->me.can_serialize_fmu_state
              && md->cs.can_get_and_set_fmu_state && md->cs.can_serialize_fmu_state
              && md->cs.can_handle_variable_communication_step_size,
          "%s: capability flags", what);
    CHECK(md->number_of_event_indicators == (landing ? 3 : 1), "%s: %d event indicators", what,
          md->number_of_event_indicators);
    CHECK(md->has_default_experiment && md->de_has_start && md->de_start == 0 && md->de_has_stop
              && md->de_stop == 2.0 && md->de_has_tolerance && md->de_tolerance == 1e-6
              && md->de_has_step && md->de_step == 5e-4,
          "%s: DefaultExperiment 0..%g tol %g step %g (want 0..2, 1e-6, 5e-4)", what, md->de_stop,
          md->de_tolerance, md->de_step);
    const fmu_var *t = fmu_var_by_name(fmu, "time");
    CHECK(t && t->causality == FMU_INDEPENDENT, "%s: time is independent", what);

    const char *states[64];
    size_t ns = state_names(fmu, states, 64);
    const char *want[] = {"x",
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
    size_t nwant = landing ? (internal ? 17 : 15) : 11;
    CHECK(ns == nwant, "%s: %zu states, want %zu", what, ns, nwant);
    for (size_t i = 0; i < nwant; i++) {
        CHECK(in_list(states, ns, want[i]), "%s: %s is a state", what, want[i]);
        const fmu_var *v = fmu_var_by_name(fmu, want[i]);
        CHECK(v && v->causality == FMU_OUTPUT, "%s: state %s is an output", what, want[i]);
        char der[80];
        snprintf(der, sizeof der, "der(%s)", want[i]);
        const fmu_var *dv = fmu_var_by_name(fmu, der);
        CHECK(dv && dv->type == FMU_REAL && dv->derivative > 0
                  && (size_t)dv->derivative <= md->nvars && md->vars[dv->derivative - 1].name
                  && !strcmp(md->vars[dv->derivative - 1].name, want[i]),
              "%s: %s names the derivative of %s", what, der, want[i]);
    }
    if (!internal)
        CHECK(!in_list(states, ns, "stroke"), "%s: stroke is no state with the airframe as inputs",
              what);

    expect_var(fmu, what, "speed", FMU_REAL, FMU_INPUT);
    if (!landing) {
        expect_var(fmu, what, "normal_load", FMU_REAL, FMU_INPUT);
        expect_var(fmu, what, "fmu.load_from_input", FMU_BOOLEAN, FMU_PARAMETER);
    } else {
        expect_var(fmu, what, "airframe.mass", FMU_REAL, FMU_CALCULATED_PARAMETER);
        expect_var(fmu, what, "airframe.lift", FMU_REAL, FMU_CALCULATED_PARAMETER);
        expect_var(fmu, what, "airframe.sink_speed", FMU_REAL, FMU_CALCULATED_PARAMETER);
        expect_var(fmu, what, "bottomings", FMU_INTEGER, FMU_OUTPUT);
        if (!internal) {
            expect_var(fmu, what, "attachment_z", FMU_REAL, FMU_INPUT);
            expect_var(fmu, what, "attachment_vz", FMU_REAL, FMU_INPUT);
            const fmu_var *vz = fmu_var_by_name(fmu, "attachment_vz");
            CHECK(vz && vz->start && vz->start_real == -3.05,
                  "%s: attachment_vz start %s (want -3.05)", what,
                  vz && vz->start ? vz->start : "none");
        } else {
            CHECK(fmu_var_index(fmu, "attachment_z") < 0, "%s: no attachment_z input", what);
        }
    }
    const char *outs[] = {"attachment.drag", "attachment.side", "attachment.vertical",
                          "attachment.torsion", "spin_up_time"};
    for (size_t i = 0; i < 5; i++)
        expect_var(fmu, what, outs[i], FMU_REAL, FMU_OUTPUT);
    expect_var(fmu, what, "spun_up", FMU_BOOLEAN, FMU_OUTPUT);
    if (landing)
        expect_var(fmu, what, "liftoffs", FMU_INTEGER, FMU_OUTPUT);
    /* every column of simulate's series but t is a Real output of the same name */
    for (size_t j = 0; ts && j < ts->ncols; j++) {
        if (!strcmp(ts->names[j], "t"))
            continue;
        const fmu_var *v = fmu_var_by_name(fmu, ts->names[j]);
        CHECK(v && v->type == FMU_REAL && v->causality == FMU_OUTPUT,
              "%s: timeseries column %s is a Real output", what, ts->names[j]);
    }
    /* the parameters: section.key, fixed, exact */
    size_t npar = 0, nenum = 0, nstr = 0;
    for (size_t i = 0; i < md->nvars; i++) {
        const fmu_var *v = &md->vars[i];
        if (v->causality != FMU_PARAMETER)
            continue;
        npar++;
        nenum += v->type == FMU_ENUMERATION;
        nstr += v->type == FMU_STRING;
        CHECK(v->name && strchr(v->name, '.') && v->variability == FMU_FIXED
                  && fmu_initial_effective(v) == FMU_EXACT,
              "%s: parameter %s is section.key, fixed, exact", what, v->name);
    }
    const fmu_var *f1 = fmu_var_by_name(fmu, "contact.f1");
    CHECK(f1 && f1->causality == FMU_PARAMETER && f1->type == FMU_REAL && f1->start_real == 0.6,
          "%s: contact.f1 parameter with start 0.6", what);
    const fmu_var *rt = fmu_var_by_name(fmu, "run.rtol");
    CHECK(rt && rt->start_real == 1e-6, "%s: run.rtol start 1e-6", what);
    const fmu_var *al = fmu_var_by_name(fmu, "gear.alpha_deg");
    CHECK(al && al->start_real == 5, "%s: gear.alpha_deg in degrees", what);
    CHECK(nenum > 0, "%s: some parameters are Enumerations", what);
    if (landing)
        CHECK(nstr > 0, "%s: the tables are String parameters", what);
    printf("  %s: %zu variables, %zu parameters (%zu enumerations, %zu strings), %zu states, "
           "%zu outputs, %zu initial unknowns, %zu simple types, %zu units\n",
           what, md->nvars, npar, nenum, nstr, ns, md->noutputs, md->ninitial_unknowns, md->ntypes,
           md->nunits);
}

/* ---- 2. Co-Simulation against simulate -------------------------------------------------- */

typedef struct {
    size_t nrows, ncols;
    double *v;
} table_t;

/* A CS run of fmu from 0 to t_end at step h with the parameter run.output_step = h, sampling
 * the Real outputs named in names at every communication point (row 0 after initialization);
 * the final spin_up_time and spun_up in *spin, *spun. */
static int cs_run(const fmu_t *fmu, double h, int on_grid, double t_end, const char *const *names,
                  size_t n, table_t *out, double *spin, int *spun, int *counts)
{
    inst_t *in = inst_new(fmu, fmi2CoSimulation, "cs");
    if (!in)
        return -1;
    fmi2ValueReference *vr = malloc(n * sizeof *vr);
    int rc = vrs_of(fmu, names, n, vr);
    if (!rc)
        rc = set_real(in, "run.output_step", h);
    if (!rc)
        rc = inst_init(in, t_end);
    size_t steps = (size_t)llround(t_end / h);
    out->nrows = steps + 1;
    out->ncols = n;
    out->v = calloc(out->nrows * n, sizeof *out->v);
    for (size_t k = 0; !rc && k <= steps; k++) {
        if (k > 0) {
            /* on_grid: the step that ends on k h exactly (tc + step rounds to k h: the
             * difference of two neighbouring multiples is exact); else h */
            double tc = (double)(k - 1) * h, step = on_grid ? (double)k * h - tc : h;
            fmi2Status st = fmu->fn.DoStep(in->c, tc, step, fmi2True);
            CHECK(st == fmi2OK, "DoStep at %g: status %d: %s", tc, (int)st, in->log.last);
            if (st != fmi2OK) {
                rc = -1;
                break;
            }
        }
        fmi2Status st = fmu->fn.GetReal(in->c, vr, n, out->v + k * n);
        if (st != fmi2OK)
            rc = -1;
    }
    if (!rc && spin)
        *spin = get_real(in, "spin_up_time");
    if (!rc && counts) { /* liftoffs, bottomings */
        fmi2ValueReference ivr[2] = {vr_of(fmu, "liftoffs"), vr_of(fmu, "bottomings")};
        fmi2Integer k[2] = {-1, -1};
        fmu->fn.GetInteger(in->c, ivr, 2, k);
        counts[0] = k[0];
        counts[1] = k[1];
    }
    if (!rc && spun) {
        fmi2ValueReference bvr = vr_of(fmu, "spun_up");
        fmi2Boolean b = fmi2False;
        fmu->fn.GetBoolean(in->c, &bvr, 1, &b);
        *spun = b;
    }
    free(vr);
    inst_free(in);
    return rc;
}

static series sim_rg1, sim_rg1l;
static char *sum_rg1, *sum_rg1l;

/* The FMU's series against simulate's, column by column; exact: the columns that must agree to
 * the bit. Prints the largest relative differences. */
static void compare_series(const char *what, const series *ref, const table_t *got,
                           const char *const *names, size_t n, const char *const *exact,
                           size_t nexact)
{
    CHECK(got->nrows == ref->nrows, "%s: %zu samples, simulate %zu", what, got->nrows, ref->nrows);
    size_t rows = got->nrows < ref->nrows ? got->nrows : ref->nrows;
    double worst = 0, worst_exact = 0;
    const char *worst_name = "-";
    size_t differing = 0;
    for (size_t j = 0; j < n; j++) {
        int c = series_col(ref, names[j]);
        if (c < 0)
            continue;
        double scale = series_max_abs(ref, c), mx = 0, mx_pt = 0;
        size_t ndiff = 0, first = 0;
        for (size_t r = 0; r < rows; r++) {
            double a = got->v[r * n + j], b = series_at(ref, r, c);
            if (a != b && !(isnan(a) && isnan(b))) {
                if (!ndiff)
                    first = r;
                ndiff++;
            }
            mx = fmax(mx, rel(a, b, scale));
            mx_pt = fmax(mx_pt, rel(a, b, 0));
        }
        differing += ndiff > 0;
        if (mx > worst) {
            worst = mx;
            worst_name = names[j];
        }
        int must = in_list(exact, nexact, names[j]);
        if (must) {
            worst_exact = fmax(worst_exact, mx_pt);
            CHECK(ndiff == 0,
                  "%s: %s differs from simulate in %zu of %zu samples (first at row %zu: "
                  "%.17g vs %.17g; max pointwise rel %.3g, rel to its max %.3g)",
                  what, names[j], ndiff, rows, first, got->v[first * n + j],
                  series_at(ref, first, c), mx_pt, mx);
        }
        CHECK(mx <= 1e-6, "%s: %s: max |diff| / max |value| = %.3g", what, names[j], mx);
    }
    printf(
        "  %s: %zu samples x %zu columns; columns not bit-identical: %zu; max pointwise rel diff "
        "of the exact set %.3g; max diff rel to the column's max %.3g (%s)\n",
        what, rows, n, differing, worst_exact, worst, worst_name);
}

static double table_max_abs(const table_t *t, size_t j)
{
    double m = 0;
    for (size_t r = 0; r < t->nrows; r++)
        m = fmax(m, fabs(t->v[r * t->ncols + j]));
    return m;
}

/* Reference names: the columns of simulate's series but t that the FMU has (the description
 * test reports those it lacks). */
static size_t series_names(const series *ref, const fmu_t *fmu, const char **names, size_t cap)
{
    size_t n = 0;
    for (size_t j = 0; j < ref->ncols && n < cap; j++)
        if (strcmp(ref->names[j], "t") && fmu_vr(fmu, ref->names[j]) != FMU_NO_VR)
            names[n++] = ref->names[j];
    return n;
}

/* RG-1 at h = run.output_step = 1 ms. The communication points are k h: with steps that end
 * there exactly (tc + step rounds to k h) the FMU reproduces simulate to the bit; with the
 * plain step h, tc + h is not always k h in floating point (0.009 + 0.001 = 0.010000000000000002),
 * and the FMU ends such a step on the multiple of run.output_step a few ulps away: to the bit
 * too. */
static void test_cs_rg1(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t n = series_names(&sim_rg1, rg1, names, 64);
    for (int on_grid = 1; on_grid >= 0; on_grid--) {
        table_t got = {0};
        double spin = NAN;
        int spun = 0;
        int rc = cs_run(rg1, 1e-3, on_grid, 2.0, names, n, &got, &spin, &spun, NULL);
        CHECK(rc == 0, "RG-1 CS run");
        if (rc) {
            free(got.v);
            continue;
        }
        const char *exact[] = {"x", "y", "gamma", "w", "n_x", "n_y", "F_x", "N"};
        compare_series(on_grid ? "RG-1 CS, steps ending on k h" : "RG-1 CS, steps of h", &sim_rg1,
                       &got, names, n, exact, 8);
        double want = summary_num(sum_rg1, "spinup_time");
        CHECK(fabs(spin - want) <= 1e-6 * want, "spin_up_time %.17g vs summary %.17g", spin, want);
        CHECK(spun, "spun_up at the end");
        printf("    spin_up_time %.17g, summary %.17g (rel %.3g)\n", spin, want,
               rel(spin, want, want));
        const char *maxes[] = {"n_x", "n_y", "y"};
        for (size_t i = 0; i < 3; i++) {
            size_t j = 0;
            while (j < n && strcmp(names[j], maxes[i]))
                j++;
            int c = series_col(&sim_rg1, maxes[i]);
            if (j == n || c < 0)
                continue;
            double a = table_max_abs(&got, j), b = series_max_abs(&sim_rg1, c);
            CHECK(rel(a, b, b) <= 1e-6, "max |%s|: FMU %.17g, simulate %.17g", maxes[i], a, b);
            printf("    max |%s| %.17g, simulate's series %.17g (rel %.3g)\n", maxes[i], a, b,
                   rel(a, b, b));
        }
        free(got.v);
    }
    printf("  RG-1 CS: %.2f s\n", fmut_wall() - t0);
}

/* RG-1L with the airframe inside the FMU, at simulate's own output step. */
static void test_cs_rg1l_internal(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t n = series_names(&sim_rg1l, rg1l_int, names, 64);
    table_t got = {0};
    double spin = NAN;
    int counts[2] = {-1, -1};
    int rc = cs_run(rg1l_int, 5e-4, 1, 2.0, names, n, &got, &spin, NULL, counts);
    CHECK(rc == 0, "RG-1L internal CS run");
    if (!rc) {
        const char *exact[] = {"x", "y", "gamma", "w", "n_x", "n_y", "F_x", "N", "stroke", "delta"};
        compare_series("RG-1L internal CS h=0.5ms", &sim_rg1l, &got, names, n, exact, 10);
        double want = summary_num(sum_rg1l, "spinup_time");
        CHECK(fabs(spin - want) <= 1e-6 * want, "RG-1L spin_up_time %.17g vs summary %.17g", spin,
              want);
        CHECK(counts[0] == (int)summary_num(sum_rg1l, "liftoffs")
                  && counts[1] == (int)summary_num(sum_rg1l, "bottomings"),
              "RG-1L CS: %d lift-offs, %d bottomings (simulate %g, %g)", counts[0], counts[1],
              summary_num(sum_rg1l, "liftoffs"), summary_num(sum_rg1l, "bottomings"));
    }
    free(got.v);
    printf("  RG-1L internal CS: %.2f s\n", fmut_wall() - t0);
}

/* ---- 3. Model Exchange ------------------------------------------------------------------ */

typedef struct {
    inst_t *in;
    size_t nx, nz;
    int failed;
    long nrhs;
} me_ctx;

static int me_set(me_ctx *m, double t, const double *x)
{
    const fmu_api *f = &m->in->fmu->fn;
    if (f->SetTime(m->in->c, t) != fmi2OK || f->SetContinuousStates(m->in->c, x, m->nx) != fmi2OK) {
        m->failed = 1;
        return -1;
    }
    return 0;
}

static int me_deriv(me_ctx *m, double t, const double *x, double *dx)
{
    m->nrhs++;
    if (me_set(m, t, x))
        return -1;
    fmi2Status st = m->in->fmu->fn.GetDerivatives(m->in->c, dx, m->nx);
    if (st == fmi2Discard)
        return 1;
    if (st != fmi2OK) {
        m->failed = 1;
        return -1;
    }
    return 0;
}

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    return me_deriv(user, t, NV_DATA_S(y), NV_DATA_S(yd));
}

static int cv_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *user)
{
    me_ctx *m = user;
    if (me_set(m, t, NV_DATA_S(y)))
        return -1;
    return m->in->fmu->fn.GetEventIndicators(m->in->c, g, m->nz) == fmi2OK ? 0 : -1;
}

/* The event iteration at the FMU's current time; 1 if the continuous states changed. */
static int me_event(inst_t *in, int *terminate)
{
    const fmu_api *f = &in->fmu->fn;
    fmi2EventInfo ei = {0};
    fmi2Status st = f->EnterEventMode(in->c);
    CHECK(st == fmi2OK, "EnterEventMode: %d: %s", (int)st, in->log.last);
    int changed = 0, iterations = 0;
    ei.newDiscreteStatesNeeded = fmi2True;
    while (st == fmi2OK && ei.newDiscreteStatesNeeded && !ei.terminateSimulation
           && iterations < 100) {
        st = f->NewDiscreteStates(in->c, &ei);
        changed |= ei.valuesOfContinuousStatesChanged;
        iterations++;
    }
    CHECK(st == fmi2OK && iterations < 100, "NewDiscreteStates: %d after %d: %s", (int)st,
          iterations, in->log.last);
    *terminate = ei.terminateSimulation;
    st = f->EnterContinuousTimeMode(in->c);
    CHECK(st == fmi2OK, "EnterContinuousTimeMode: %d", (int)st);
    return changed;
}

typedef void (*me_observer)(void *user, inst_t *in, double t);

typedef struct {
    long steps, events, nrhs, root_returns;
    double t_end;
} me_stats;

/* Integrates the ME instance (in continuous-time mode at t0) to t1 with CVODE: BDF, dense
 * linear solver with CVODE's difference-quotient Jacobian, root finding on the event
 * indicators, the event iteration at each root or step event. obs: with grid = 0 after every
 * step and event; with grid > 0 at the multiples of grid only, the states there from CVODE's
 * interpolant (CVodeGetDky), as a fixed output grid would sample them. */
static int me_cvode(inst_t *in, double t0, double t1, double rtol, double atol, me_observer obs,
                    void *user, me_stats *stats, fmi2Boolean no_set_prior, double grid)
{
    const fmu_api *f = &in->fmu->fn;
    me_ctx m = {in, in->fmu->md.nderivatives, (size_t)in->fmu->md.number_of_event_indicators, 0, 0};
    memset(stats, 0, sizeof *stats);
    fmut_cvode cv;
    long next = grid > 0 ? (long)floor(t0 / grid + 1e-9) + 1 : 0; /* the next grid point */
    int rc = -1;
    if (fmut_cvode_new(&cv, m.nx))
        goto done;
    void *mem = cv.mem;
    N_Vector y = cv.y, yk = cv.yk;
    if (f->GetContinuousStates(in->c, NV_DATA_S(y), m.nx) != fmi2OK)
        goto done;
    if (fmut_cvode_init(&cv, cv_rhs, cv_roots, m.nz, t0, rtol, atol, t1, &m))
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
        /* the FMU at the step's end (the last evaluation may have been elsewhere) */
        if (me_set(&m, t, NV_DATA_S(y)))
            goto done;
        fmi2Boolean enter = fmi2False, term = fmi2False;
        fmi2Status st = f->CompletedIntegratorStep(in->c, no_set_prior, &enter, &term);
        if (st != fmi2OK) {
            CHECK(0, "CompletedIntegratorStep: %d", (int)st);
            goto done;
        }
        if (obs && grid <= 0)
            obs(user, in, t);
        if (flag == CV_ROOT_RETURN || enter) {
            stats->root_returns += flag == CV_ROOT_RETURN;
            stats->events++;
            int terminate = 0;
            if (me_event(in, &terminate))
                f->GetContinuousStates(in->c, NV_DATA_S(y), m.nx);
            if (obs && grid <= 0)
                obs(user, in, t);
            if (terminate)
                break;
            if (CVodeReInit(mem, t, y))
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

/* The Jacobian of the ME right-hand side at the current state by central differences and its
 * eigenvalues: the largest |lambda| (and the most negative real part) for the RK4 step. */
static void me_spectrum(inst_t *in, double t, size_t nx, double *rho, double *min_re)
{
    me_ctx m = {in, nx, 0, 0, 0};
    double *x = malloc(nx * sizeof *x), *xp = malloc(nx * sizeof *x), *fp = malloc(nx * sizeof *x),
           *fm = malloc(nx * sizeof *x), *J = malloc(nx * nx * sizeof *x),
           *wr = malloc(nx * sizeof *x), *wi = malloc(nx * sizeof *x);
    in->fmu->fn.GetContinuousStates(in->c, x, nx);
    for (size_t j = 0; j < nx; j++) {
        memcpy(xp, x, nx * sizeof *x);
        double e = 1e-6 * fmax(1.0, fabs(x[j]));
        xp[j] = x[j] + e;
        me_deriv(&m, t, xp, fp);
        xp[j] = x[j] - e;
        me_deriv(&m, t, xp, fm);
        for (size_t i = 0; i < nx; i++)
            J[i * nx + j] = (fp[i] - fm[i]) / (2 * e);
    }
    me_set(&m, t, x);
    *rho = 0;
    *min_re = 0;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', (lapack_int)nx, J, (lapack_int)nx,
                                    wr, wi, NULL, 1, NULL, 1);
    CHECK(info == 0, "dgeev %d", (int)info);
    for (size_t i = 0; info == 0 && i < nx; i++) {
        *rho = fmax(*rho, hypot(wr[i], wi[i]));
        *min_re = fmin(*min_re, wr[i]);
    }
    free(x);
    free(xp);
    free(fp);
    free(fm);
    free(J);
    free(wr);
    free(wi);
}

/* RK4 from the instance's state at 0 to T with step h; the final states in xT. */
static int me_rk4(inst_t *in, double T, double h, double *xT)
{
    size_t nx = in->fmu->md.nderivatives;
    me_ctx m = {in, nx, 0, 0, 0};
    double *x = malloc(5 * nx * sizeof *x), *k1 = x + nx, *k2 = k1 + nx, *k3 = k2 + nx,
           *k4 = k3 + nx;
    double *xs = malloc(nx * sizeof *xs);
    in->fmu->fn.GetContinuousStates(in->c, x, nx);
    long steps = lround(T / h);
    int rc = 0;
    for (long s = 0; s < steps && !rc; s++) {
        double t = (double)s * h;
        rc |= me_deriv(&m, t, x, k1);
        for (size_t i = 0; i < nx; i++)
            xs[i] = x[i] + 0.5 * h * k1[i];
        rc |= me_deriv(&m, t + 0.5 * h, xs, k2);
        for (size_t i = 0; i < nx; i++)
            xs[i] = x[i] + 0.5 * h * k2[i];
        rc |= me_deriv(&m, t + 0.5 * h, xs, k3);
        for (size_t i = 0; i < nx; i++)
            xs[i] = x[i] + h * k3[i];
        rc |= me_deriv(&m, t + h, xs, k4);
        for (size_t i = 0; i < nx; i++)
            x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        rc |= me_set(&m, (double)(s + 1) * h, x);
        fmi2Boolean enter = fmi2False, term = fmi2False;
        rc |= in->fmu->fn.CompletedIntegratorStep(in->c, fmi2True, &enter, &term) != fmi2OK;
        CHECK(!enter, "no step event in the first %g s", T);
    }
    memcpy(xT, x, nx * sizeof *x);
    free(x);
    free(xs);
    return rc;
}

static series sim_fine; /* RG-1 at rtol 1e-8, atol 1e-10, output step FINE_STEP */
static char *sum_fine;
static series sim_l8; /* RG-1L at rtol 1e-8, atol 1e-10, its output step 0.5 ms */
static char *sum_l8;
#define FINE_STEP 2e-5

/* The largest |value| of a column over its rows 0..last. */
static double col_max_upto(const series *c, int col, size_t last)
{
    double m = 0;
    for (size_t r = 0; r <= last && r < c->nrows; r++)
        m = fmax(m, fabs(series_at(c, r, col)));
    return m;
}

/* (a) RK4 over the first T = 50 ms. The step: the Jacobian's spectrum at t = 0 (central
 * differences of fmi2GetDerivatives, LAPACK's dgeev) has its largest |lambda| ~ 196 1/s, the
 * Schlippe tyre's lag V / sigma = 70 / 0.35 = 200 1/s; the gear's modes (75 to 160 rad/s) are
 * below it. The friction law's own stiffness, f1 N / v_reg ~ 6e7 N s/m on a 150 kg wheel, acts
 * only when the slip w approaches v_reg = 1e-4 m/s, i.e. at the spin-up (0.708 s); over these
 * 50 ms w stays above 60 m/s, which the spectrum at T confirms. RK4 is stable for h |lambda| up
 * to about 2.8; h |lambda|max <= 0.02 is taken so that RK4's own error (~ (h lambda)^5 / 120 a
 * step) stays far below the reference's. */
static void test_me_rk4(void)
{
    double t0 = fmut_wall();
    const double T = 0.05;
    inst_t *in = inst_new(rg1, fmi2ModelExchange, "me_rk4");
    if (!in || inst_init(in, 2.0)) {
        inst_free(in);
        return;
    }
    size_t nx = rg1->md.nderivatives;
    double rho, min_re, rho_T, min_re_T;
    me_spectrum(in, 0.0, nx, &rho, &min_re);
    CHECK(rho > 0 && isfinite(rho), "spectral radius %g", rho);
    double h = T / ceil(T * rho / 0.02);
    double *x1 = malloc(nx * sizeof *x1), *x2 = malloc(nx * sizeof *x2);
    int rc = me_rk4(in, T, h, x1);
    CHECK(rc == 0, "RK4 run h = %g: %s", h, in->log.last);
    me_spectrum(in, T, nx, &rho_T, &min_re_T);
    inst_free(in);
    printf("  ME RK4: spectral radius %.4g 1/s at t = 0, %.4g at %g s (most negative real part "
           "%.4g, %.4g) -> h = %.4g s (h rho = %.3g)\n",
           rho, rho_T, T, min_re, min_re_T, h, h * rho);
    CHECK(rho_T < 2 * rho, "no stiffer at T: %g vs %g", rho_T, rho);
    /* the same at h / 2: RK4's own error */
    in = inst_new(rg1, fmi2ModelExchange, "me_rk4_half");
    rc = !in || inst_init(in, 2.0) || me_rk4(in, T, h / 2, x2);
    CHECK(rc == 0, "RK4 run h = %g", h / 2);
    inst_free(in);
    const char *states[64];
    size_t ns = state_names(rg1, states, 64);
    size_t row_fine = (size_t)llround(T / FINE_STEP), row = (size_t)llround(T / 1e-3);
    double worst_self = 0, worst_fine = 0, worst_default = 0;
    const char *wn = "-", *wd = "-";
    for (size_t i = 0; !rc && i < ns && i < nx; i++) {
        int c = series_col(&sim_fine, states[i]), cd = series_col(&sim_rg1, states[i]);
        double scale = c >= 0 ? col_max_upto(&sim_fine, c, row_fine) : fabs(x2[i]);
        worst_self = fmax(worst_self, rel(x1[i], x2[i], scale));
        if (c < 0 || cd < 0)
            continue; /* beta: not a column */
        double d = rel(x2[i], series_at(&sim_fine, row_fine, c), scale);
        double dd = rel(x2[i], series_at(&sim_rg1, row, cd), scale);
        if (d > worst_fine) {
            worst_fine = d;
            wn = states[i];
        }
        if (dd > worst_default) {
            worst_default = dd;
            wd = states[i];
        }
        /* measured: 3.6e-7 (gamma_dot) against simulate at rtol 1e-8 */
        CHECK(d <= 1e-6,
              "RK4 %s at %g: %.12g, simulate (rtol 1e-8) %.12g (rel to its max over "
              "[0, T] %.3g)",
              states[i], T, x2[i], series_at(&sim_fine, row_fine, c), d);
        /* measured: 5.4e-5 (y_dot) against simulate at its rtol 1e-6 */
        CHECK(dd <= 5e-4, "RK4 %s at %g: %.12g, simulate (rtol 1e-6) %.12g (rel %.3g)", states[i],
              T, x2[i], series_at(&sim_rg1, row, cd), dd);
    }
    CHECK(!rc && worst_self <= 1e-8, "RK4 at h and h/2 agree to %.3g", worst_self);
    printf("  ME RK4 over [0, %g] s: h vs h/2 %.3g; against simulate at rtol 1e-8 %.3g (%s), at "
           "rtol 1e-6 %.3g (%s) (differences relative to the state's max over [0, T]); %.2f s\n",
           T, worst_self, worst_fine, wn, worst_default, wd, fmut_wall() - t0);
    free(x1);
    free(x2);
}

typedef struct {
    fmi2ValueReference vr[3]; /* n_x, n_y, y */
    double max[3];
    size_t nrows; /* samples on the grid, row k at k FINE_STEP */
    double *v;    /* nrows x 3 */
} me_grid;

static void observe_grid(void *user, inst_t *in, double t)
{
    me_grid *g = user;
    double v[3];
    if (in->fmu->fn.GetReal(in->c, g->vr, 3, v) != fmi2OK)
        return;
    size_t k = (size_t)llround(t / FINE_STEP);
    if (k < g->nrows)
        memcpy(g->v + 3 * k, v, sizeof v);
    for (int i = 0; i < 3; i++)
        g->max[i] = fmax(g->max[i], fabs(v[i]));
}

/* (b) CVODE (BDF, rtol 1e-8, atol 1e-10) with root finding over the whole touchdown, sampled on
 * simulate's fine grid (FINE_STEP) from CVODE's interpolant: against simulate at the same
 * tolerances and grid, and against the default run (rtol 1e-6, 1 ms). */
static void test_me_cvode(void)
{
    double t0 = fmut_wall();
    inst_t *in = inst_new(rg1, fmi2ModelExchange, "me_cvode");
    if (!in || inst_init(in, 2.0)) {
        inst_free(in);
        return;
    }
    const char *names[] = {"n_x", "n_y", "y"};
    me_grid g = {{0}, {0, 0, 0}, sim_fine.nrows, calloc(3 * (sim_fine.nrows + 1), sizeof(double))};
    vrs_of(rg1, names, 3, g.vr);
    observe_grid(&g, in, 0.0);
    me_stats stats;
    int rc = me_cvode(in, 0.0, 2.0, 1e-8, 1e-10, observe_grid, &g, &stats, fmi2True, FINE_STEP);
    CHECK(rc == 0 && stats.t_end == 2.0, "ME CVODE run to 2 s (ended at %g)", stats.t_end);
    double spin = get_real(in, "spin_up_time");
    fmi2ValueReference bvr = vr_of(rg1, "spun_up");
    fmi2Boolean spun = fmi2False;
    rg1->fn.GetBoolean(in->c, &bvr, 1, &spun);
    inst_free(in);
    CHECK(stats.events >= 1 && stats.root_returns >= 1 && spun,
          "the spin-up end is an event (%ld "
          "events, spun_up %d)",
          stats.events, spun);
    double want = summary_num(sum_fine, "spinup_time"),
           want_d = summary_num(sum_rg1, "spinup_time");
    /* measured: 4.3e-10 against simulate at rtol 1e-8; 2.0e-8 against the default run */
    CHECK(rel(spin, want, want) <= 1e-8, "ME spin_up_time %.15g vs simulate (rtol 1e-8) %.15g",
          spin, want);
    CHECK(rel(spin, want_d, want_d) <= 1e-6, "ME spin_up_time %.15g vs simulate %.15g", spin,
          want_d);
    printf(
        "  ME CVODE: spin-up %.15g s; simulate at rtol 1e-8 %.15g (rel %.3g), default %.15g (rel "
        "%.3g); %ld steps, %ld events, %ld rhs\n",
        spin, want, rel(spin, want, want), want_d, rel(spin, want_d, want_d), stats.steps,
        stats.events, stats.nrhs);
    const char *keys[] = {"max_abs_nx_g", "max_abs_ny_g", "max_abs_y"};
    for (int i = 0; !rc && i < 3; i++) {
        int c = series_col(&sim_fine, names[i]);
        if (c < 0)
            continue;
        double ref = series_max_abs(&sim_fine, c), worst = 0;
        size_t at = 0;
        for (size_t r = 0; r < sim_fine.nrows; r++) {
            double d = rel(g.v[3 * r + i], series_at(&sim_fine, r, c), ref);
            if (d > worst) {
                worst = d;
                at = r;
            }
        }
        double sd = summary_num(sum_rg1, keys[i]);
        /* measured on the 2e-5 s grid, both at rtol 1e-8: maxima within 3.8e-7 (y; n_y 3.6e-7,
         * n_x 0: at t = 0); the series within 2.4e-4 of the column's max for n_x (after the
         * spin-up, in the stiff stick phase of the friction, at 1.13 s), 1.3e-5 for n_y, 1.3e-6
         * for y */
        CHECK(rel(g.max[i], ref, ref) <= 2e-6,
              "ME max |%s| %.12g vs simulate (rtol 1e-8, same grid) "
              "%.12g",
              names[i], g.max[i], ref);
        CHECK(worst <= 1e-3, "ME %s on the grid vs simulate: %.3g of its max at t = %g", names[i],
              worst, (double)at * FINE_STEP);
        printf(
            "  ME CVODE: max |%s| %.12g; simulate rtol 1e-8 on the same grid %.12g (rel %.3g); the "
            "series within %.3g of its max (worst at %.5g s); default summary %s %.12g (rel "
            "%.3g)\n",
            names[i], g.max[i], ref, rel(g.max[i], ref, ref), worst, (double)at * FINE_STEP,
            keys[i], sd, rel(g.max[i], sd, sd));
    }
    /* the default summary samples every 1 ms and misses the 0.1 ms spike of n_y just after the
     * spin-up (3.15 g at 0.70865 s, 1.76 g on the 1 ms grid): only n_x and y compare there */
    double snx = summary_num(sum_rg1, "max_abs_nx_g"), sy = summary_num(sum_rg1, "max_abs_y");
    CHECK(rel(g.max[0], snx, snx) <= 1e-9, "max |n_x| (at t = 0) %.15g vs summary %.15g", g.max[0],
          snx);
    /* measured: 2.0e-5 (rtol 1e-8 here, 1e-6 and a 1 ms grid there) */
    CHECK(rel(g.max[2], sy, sy) <= 1e-4, "max |y| %.12g vs summary %.12g", g.max[2], sy);
    free(g.v);
    printf("  ME CVODE: %.2f s\n", fmut_wall() - t0);
}

typedef struct {
    fmi2ValueReference vr[2]; /* N, stroke */
    double step;
    size_t nrows;
    double *v; /* nrows x 2 */
} me_grid2;

static void observe_grid2(void *user, inst_t *in, double t)
{
    me_grid2 *g = user;
    double v[2];
    size_t k = (size_t)llround(t / g->step);
    if (k < g->nrows && in->fmu->fn.GetReal(in->c, g->vr, 2, v) == fmi2OK)
        memcpy(g->v + 2 * k, v, sizeof v);
}

/* (c) RG-1L with the airframe inside, by Model Exchange: three event indicators (spin-up, tyre
 * contact, bottom stop), the lift-off at 0.459 s among them. */
static void test_me_landing(void)
{
    double t0 = fmut_wall();
    inst_t *in = inst_new(rg1l_int, fmi2ModelExchange, "me_landing");
    if (!in || inst_init(in, 2.0)) {
        inst_free(in);
        return;
    }
    const char *names[] = {"N", "stroke"};
    me_grid2 g = {{0}, 5e-4, sim_l8.nrows, calloc(2 * (sim_l8.nrows + 1), sizeof(double))};
    vrs_of(rg1l_int, names, 2, g.vr);
    observe_grid2(&g, in, 0.0);
    me_stats stats;
    int rc = me_cvode(in, 0.0, 2.0, 1e-8, 1e-10, observe_grid2, &g, &stats, fmi2True, 5e-4);
    CHECK(rc == 0 && stats.t_end == 2.0, "RG-1L ME CVODE run to 2 s (ended at %g)", stats.t_end);
    double spin = get_real(in, "spin_up_time");
    fmi2ValueReference ivr[2] = {vr_of(rg1l_int, "liftoffs"), vr_of(rg1l_int, "bottomings")};
    fmi2Integer counts[2] = {-1, -1};
    rg1l_int->fn.GetInteger(in->c, ivr, 2, counts);
    inst_free(in);
    double want = summary_num(sum_l8, "spinup_time");
    CHECK(counts[0] == (int)summary_num(sum_l8, "liftoffs")
              && counts[1] == (int)summary_num(sum_l8, "bottomings"),
          "RG-1L ME: %d lift-offs, %d bottomings (simulate %g, %g)", counts[0], counts[1],
          summary_num(sum_l8, "liftoffs"), summary_num(sum_l8, "bottomings"));
    CHECK(stats.root_returns >= 2, "RG-1L ME: %ld root events (spin-up, lift-off)",
          stats.root_returns);
    /* measured (both at rtol 1e-8): 1.7e-8 */
    CHECK(rel(spin, want, want) <= 1e-7, "RG-1L ME spin_up_time %.15g vs simulate %.15g", spin,
          want);
    double worst[2] = {0, 0}, mx[2] = {0, 0}, ref[2] = {0, 0};
    for (int j = 0; j < 2; j++) {
        int c = series_col(&sim_l8, names[j]);
        if (c < 0)
            continue;
        ref[j] = series_max_abs(&sim_l8, c);
        for (size_t r = 0; r < sim_l8.nrows; r++) {
            worst[j] = fmax(worst[j], rel(g.v[2 * r + j], series_at(&sim_l8, r, c), ref[j]));
            mx[j] = fmax(mx[j], fabs(g.v[2 * r + j]));
        }
        /* measured: peak N within 1.1e-9, max stroke 1.4e-10; the series within 8.4e-9 (N) and
         * 2.0e-9 (stroke) of their max */
        CHECK(rel(mx[j], ref[j], ref[j]) <= 1e-6, "RG-1L ME max %s %.12g vs simulate %.12g",
              names[j], mx[j], ref[j]);
        CHECK(worst[j] <= 1e-4, "RG-1L ME %s series within %.3g of its max", names[j], worst[j]);
    }
    printf("  RG-1L ME CVODE: spin-up %.12g (simulate rtol 1e-8 %.12g, rel %.3g); peak N %.10g "
           "(rel %.3g), "
           "max stroke %.10g (rel %.3g); series within %.3g (N), %.3g (stroke) of their max; %d "
           "lift-offs; "
           "%ld steps, %ld events; %.2f s\n",
           spin, want, rel(spin, want, want), mx[0], rel(mx[0], ref[0], ref[0]), mx[1],
           rel(mx[1], ref[1], ref[1]), worst[0], worst[1], counts[0], stats.steps, stats.events,
           fmut_wall() - t0);
    free(g.v);
}

/* Co-Simulation with communication steps that vary (0.3, 0.7, 1.1, 0.4 ms in turn), the
 * spin-up falling inside one: the touchdown as at fixed steps. */
static void test_cs_variable_steps(void)
{
    inst_t *in = inst_new(rg1, fmi2CoSimulation, "variable");
    if (!in || inst_init(in, 2.0)) {
        inst_free(in);
        return;
    }
    const double hs[] = {3e-4, 7e-4, 1.1e-3, 4e-4};
    double t = 0;
    long k = 0;
    int rc = 0;
    while (!rc && t < 2.0) {
        double h = fmin(hs[k++ % 4], 2.0 - t);
        fmi2Status st = rg1->fn.DoStep(in->c, t, h, fmi2True);
        CHECK(st == fmi2OK, "variable DoStep at %g + %g: %d: %s", t, h, (int)st, in->log.last);
        rc = st != fmi2OK;
        t += h;
    }
    double spin = get_real(in, "spin_up_time"), want = summary_num(sum_rg1, "spinup_time");
    const char *names[] = {"x", "y", "gamma", "beta_dot"};
    double worst = 0;
    for (int j = 0; !rc && j < 4; j++) {
        int c = series_col(&sim_rg1, names[j]);
        worst = fmax(worst, rel(get_real(in, names[j]), series_at(&sim_rg1, sim_rg1.nrows - 1, c),
                                series_max_abs(&sim_rg1, c)));
    }
    /* measured: spin-up 1.4e-9, the end state within 1.1e-6 of the columns' max */
    CHECK(!rc && rel(spin, want, want) <= 1e-6, "variable steps: spin-up %.12g vs %.12g", spin,
          want);
    CHECK(!rc && worst <= 1e-4, "variable steps: the state at 2 s within %.3g", worst);
    printf("  CS, %ld variable steps: spin-up %.12g (rel %.3g to simulate), the state at 2 s "
           "within %.3g of "
           "the columns' max\n",
           k, spin, rel(spin, want, want), worst);
    inst_free(in);
}

/* SetupExperiment's tolerance: CS at h = 1 ms with tolerance 1e-8 against the same run with the
 * default (run.rtol 1e-6) and against simulate at rtol 1e-8. */
static void test_cs_tolerance(void)
{
    double spin[2] = {NAN, NAN};
    for (int i = 0; i < 2; i++) {
        inst_t *in = inst_new(rg1, fmi2CoSimulation, "tolerance");
        if (!in)
            return;
        fmi2Status st = set_real(in, "run.output_step", 1e-3) ? fmi2Error : fmi2OK;
        if (st == fmi2OK)
            st = rg1->fn.SetupExperiment(in->c, i == 1, 1e-8, 0.0, fmi2True, 2.0);
        if (st == fmi2OK)
            st = rg1->fn.EnterInitializationMode(in->c);
        if (st == fmi2OK)
            st = rg1->fn.ExitInitializationMode(in->c);
        in->initialized = st == fmi2OK;
        for (long k = 1; st == fmi2OK && k <= 2000; k++) {
            double tc = (double)(k - 1) * 1e-3;
            st = rg1->fn.DoStep(in->c, tc, (double)k * 1e-3 - tc, fmi2True);
        }
        CHECK(st == fmi2OK, "tolerance run %d: %s", i, in->log.last);
        spin[i] = get_real(in, "spin_up_time");
        inst_free(in);
    }
    double d1 = summary_num(sum_rg1, "spinup_time"), d8 = summary_num(sum_fine, "spinup_time");
    printf("  CS tolerance: spin-up %.15g with the default, %.15g with tolerance 1e-8 (simulate: "
           "%.15g at "
           "rtol 1e-6, %.15g at 1e-8)\n",
           spin[0], spin[1], d1, d8);
    CHECK(spin[0] == d1, "no tolerance: the default run (%.17g vs %.17g)", spin[0], d1);
    CHECK(fabs(spin[1] - d8) < fabs(spin[0] - d8),
          "a defined tolerance 1e-8 is used (spin-up %.15g, "
          "closer to simulate at rtol 1e-8 %.15g than the default's %.15g)",
          spin[1], d8, spin[0]);
}

/* Parameters set through the FMI (a Real, an Enumeration, degrees; a state's start and the
 * parameter of the same start) give what simulate gives with the same --set, to the bit. */
typedef struct {
    const char *name;
    fmu_type type;
    double value;
    const char *item; /* Enumeration: the item's name */
} param_set;

static int enum_value(const fmu_t *fmu, const char *var, const char *item, fmi2Integer *out)
{
    const fmu_var *v = fmu_var_by_name(fmu, var);
    for (size_t i = 0; v && v->declared_type && i < fmu->md.ntypes; i++) {
        const fmu_simple_type *t = &fmu->md.types[i];
        if (!t->name || strcmp(t->name, v->declared_type))
            continue;
        for (size_t k = 0; k < t->nitems; k++)
            if (!strcmp(t->items[k].name, item)) {
                *out = (fmi2Integer)t->items[k].value;
                return 0;
            }
    }
    return -1;
}

static void check_params_like_simulate(const char *what, const param_set *ps, size_t n,
                                       const char *sets)
{
    int rc = run_cmd(
        "'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_set' --set run.output_step=0.001 %s "
        "--no-plot",
        fmut_env_or("SHIMMY_BIN", "shimmy"), fmut_env_or("SHIMMY_SOURCE_DIR", "."), workdir, sets);
    CHECK(rc == 0, "%s: simulate %s", what, sets);
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sim_set/timeseries.csv", workdir);
    series ref;
    if (rc || series_read(path, &ref)) {
        CHECK(0, "%s: reference series", what);
        return;
    }
    snprintf(path, sizeof path, "%s/sim_set/summary.json", workdir);
    char *sum = slurp(path, NULL);
    inst_t *in = inst_new(rg1, fmi2CoSimulation, "params");
    rc = !in || set_real(in, "run.output_step", 1e-3);
    for (size_t i = 0; !rc && i < n; i++) {
        fmi2ValueReference vr = vr_of(rg1, ps[i].name);
        fmi2Status st = fmi2Error;
        if (ps[i].type == FMU_REAL)
            st = rg1->fn.SetReal(in->c, &vr, 1, &ps[i].value);
        else if (ps[i].type == FMU_ENUMERATION) {
            fmi2Integer k;
            if (!enum_value(rg1, ps[i].name, ps[i].item, &k))
                st = rg1->fn.SetInteger(in->c, &vr, 1, &k);
        }
        CHECK(st == fmi2OK, "%s: set %s: %d: %s", what, ps[i].name, (int)st, in->log.last);
        rc = st != fmi2OK;
    }
    rc = rc || inst_init(in, 2.0);
    const char *names[] = {"x", "y", "gamma", "w", "n_x", "n_y", "F_x", "N"};
    fmi2ValueReference vr[8];
    vrs_of(rg1, names, 8, vr);
    size_t ndiff = 0;
    for (size_t k = 0; !rc && k < ref.nrows; k++) {
        double tc = (double)(k - 1) * 1e-3, y[8];
        if (k > 0 && rg1->fn.DoStep(in->c, tc, (double)k * 1e-3 - tc, fmi2True) != fmi2OK) {
            rc = -1;
            break;
        }
        rg1->fn.GetReal(in->c, vr, 8, y);
        for (int j = 0; j < 8; j++) {
            double r = series_at(&ref, k, series_col(&ref, names[j]));
            ndiff += memcmp(&r, &y[j], sizeof r) != 0;
        }
    }
    double spin = rc ? NAN : get_real(in, "spin_up_time"), want = summary_num(sum, "spinup_time");
    CHECK(!rc && ndiff == 0 && spin == want,
          "%s: %zu of %zu samples differ from simulate %s; spin-up %.17g "
          "vs %.17g",
          what, ndiff, 8 * ref.nrows, sets, spin, want);
    printf("  %s: %zu of %zu samples differ from simulate %s; spin-up %.15g vs %.15g\n", what,
           ndiff, 8 * ref.nrows, sets, spin, want);
    inst_free(in);
    free(sum);
    series_free(&ref);
}

static void test_params(void)
{
    const param_set a[] = {{"contact.f1", FMU_REAL, 0.7, NULL},
                           {"contact.pressure", FMU_ENUMERATION, 0, "uniform"},
                           {"gear.alpha_deg", FMU_REAL, 6, NULL}};
    check_params_like_simulate(
        "f1, pressure, alpha_deg", a, 3,
        "--set contact.f1=0.7 --set contact.pressure=uniform --set gear.alpha_deg=6");
    const param_set b[] = {{"y", FMU_REAL, 1e-3, NULL}};
    check_params_like_simulate("the start of the state y", b, 1, "--set run.y0=0.001");
    const param_set c[] = {{"run.y0", FMU_REAL, 1e-3, NULL}};
    check_params_like_simulate("the parameter run.y0", c, 1, "--set run.y0=0.001");
}

/* In initialization mode the initial unknowns are there: the outputs at t = 0 as simulate's
 * first row. */
/* A state's start read before the initialisation follows [run] as set. */
static void test_start_follows_run(void)
{
    inst_t *a = inst_new(rg1, fmi2CoSimulation, "start_follows_run");
    CHECK(a && !set_real(a, "run.y0", 1e-3), "run.y0 set");
    if (a)
        CHECK(get_real(a, "y") == 1e-3, "y before initialisation after run.y0 = 1e-3: %g",
              get_real(a, "y"));
    inst_free(a);
}

static void test_initial_unknowns(void)
{
    inst_t *in = inst_new(rg1, fmi2CoSimulation, "init_mode");
    if (!in)
        return;
    const fmu_api *f = &rg1->fn;
    fmi2Status st = f->SetupExperiment(in->c, fmi2False, 0, 0, fmi2True, 2.0);
    if (st == fmi2OK)
        st = f->EnterInitializationMode(in->c);
    CHECK(st == fmi2OK, "into initialization mode: %s", in->log.last);
    size_t n = 0, bad = 0;
    for (size_t k = 0; st == fmi2OK && k < rg1->md.ninitial_unknowns; k++) {
        int idx = rg1->md.initial_unknowns[k].index;
        if (idx < 1 || (size_t)idx > rg1->md.nvars)
            continue; /* the description check reports it */
        const fmu_var *v = &rg1->md.vars[idx - 1];
        if (v->type != FMU_REAL)
            continue;
        double x = NAN;
        fmi2Status s2 = f->GetReal(in->c, &v->vr, 1, &x);
        int c = series_col(&sim_rg1, v->name);
        n++;
        if (s2 != fmi2OK || (c >= 0 && memcmp(&x, &sim_rg1.v[c], sizeof x) != 0)) {
            bad++;
            CHECK(0, "initial unknown %s in initialization mode: %d, %.17g (simulate %.17g)",
                  v->name, (int)s2, x, c >= 0 ? series_at(&sim_rg1, 0, c) : NAN);
        }
    }
    if (st == fmi2OK)
        in->initialized = f->ExitInitializationMode(in->c) == fmi2OK;
    printf("  %zu Real initial unknowns read in initialization mode, %zu differ from simulate's t "
           "= 0\n",
           n, bad);
    inst_free(in);
}

/* ---- 4. FMU states ------------------------------------------------------------------- */

/* n steps of h from t, sampling every Real output named into out (n x k). */
static int cs_steps(inst_t *in, double *t, double h, size_t n, const fmi2ValueReference *vr,
                    size_t k, double *out)
{
    for (size_t s = 0; s < n; s++) {
        fmi2Status st = in->fmu->fn.DoStep(in->c, *t, h, fmi2False);
        if (st != fmi2OK) {
            CHECK(0, "DoStep at %g: %d: %s", *t, (int)st, in->log.last);
            return -1;
        }
        *t += h;
        if (in->fmu->fn.GetReal(in->c, vr, k, out + s * k) != fmi2OK)
            return -1;
    }
    return 0;
}

static void test_states_cs(void)
{
    double t0 = fmut_wall();
    const char *names[64];
    size_t k = series_names(&sim_rg1, rg1, names, 64);
    fmi2ValueReference vr[64];
    vrs_of(rg1, names, k, vr);
    const double h = 1e-3;
    const size_t n1 = 600, n2 = 200; /* t1 = 0.6 s; on past the spin-up at 0.708 s to 0.8 s */
    double *straight = malloc((n1 + n2) * k * sizeof *straight);
    double *again = malloc(n2 * k * sizeof *again), *third = malloc(n2 * k * sizeof *third),
           *cont = malloc(n2 * k * sizeof *cont);
    /* straight through */
    inst_t *a = inst_new(rg1, fmi2CoSimulation, "straight");
    double t = 0;
    int rc = !a || set_real(a, "run.output_step", h) || inst_init(a, 2.0)
             || cs_steps(a, &t, h, n1 + n2, vr, k, straight);
    inst_free(a);
    /* to t1, save, on, back, on again */
    inst_t *b = inst_new(rg1, fmi2CoSimulation, "saved");
    t = 0;
    fmi2FMUstate s = NULL;
    double *scratch = malloc(n1 * k * sizeof *scratch);
    rc |= !b || set_real(b, "run.output_step", h) || inst_init(b, 2.0)
          || cs_steps(b, &t, h, n1, vr, k, scratch);
    CHECK(!rc && count_differing(scratch, straight, n1 * k) == 0,
          "to t1: the same as straight through");
    free(scratch);
    if (!rc) {
        fmi2Status st = rg1->fn.GetFMUstate(b->c, &s);
        CHECK(st == fmi2OK && s, "fmi2GetFMUstate (CS): %d", (int)st);
        double t1 = t;
        rc |= cs_steps(b, &t, h, n2, vr, k, cont);
        CHECK(!rc && count_differing(cont, straight + n1 * k, n2 * k) == 0,
              "getting a state does not perturb the run");
        st = rg1->fn.SetFMUstate(b->c, s);
        CHECK(st == fmi2OK, "fmi2SetFMUstate (CS): %d", (int)st);
        t = t1;
        rc |= cs_steps(b, &t, h, n2, vr, k, again);
        size_t d = count_differing(again, cont, n2 * k);
        CHECK(!rc && d == 0,
              "CS: after SetFMUstate the same outputs bit for bit (%zu of %zu differ)", d, n2 * k);
        /* serialize, free, deserialize into a second instance */
        size_t size = 0;
        st = rg1->fn.SerializedFMUstateSize(b->c, s, &size);
        CHECK(st == fmi2OK && size > 0, "SerializedFMUstateSize %d, %zu bytes", (int)st, size);
        fmi2Byte *buf = malloc(size ? size : 1);
        st = rg1->fn.SerializeFMUstate(b->c, s, buf, size);
        CHECK(st == fmi2OK, "SerializeFMUstate %d", (int)st);
        st = rg1->fn.FreeFMUstate(b->c, &s);
        CHECK(st == fmi2OK && s == NULL, "FreeFMUstate %d, state set to NULL", (int)st);
        inst_free(b);
        b = NULL;
        inst_t *c = inst_new(rg1, fmi2CoSimulation, "second");
        fmi2FMUstate s2 = NULL;
        if (c && !set_real(c, "run.output_step", h) && !inst_init(c, 2.0)) {
            st = rg1->fn.DeSerializeFMUstate(c->c, buf, size, &s2);
            CHECK(st == fmi2OK && s2, "DeSerializeFMUstate into a second instance: %d: %s", (int)st,
                  c->log.last);
            if (st == fmi2OK) {
                st = rg1->fn.SetFMUstate(c->c, s2);
                CHECK(st == fmi2OK, "SetFMUstate of the deserialized state: %d", (int)st);
                t = t1;
                int r3 = cs_steps(c, &t, h, n2, vr, k, third);
                d = count_differing(third, straight + n1 * k, n2 * k);
                CHECK(!r3 && d == 0,
                      "deserialized in a second instance: the straight run bit for bit "
                      "(%zu of %zu differ)",
                      d, n2 * k);
                double spin = get_real(c, "spin_up_time");
                CHECK(spin > 0.7 && spin < 0.71, "spin-up after the restore %g", spin);
                rg1->fn.FreeFMUstate(c->c, &s2);
            }
            /* a truncated buffer is refused, not read past */
            fmi2FMUstate s3 = NULL;
            st = rg1->fn.DeSerializeFMUstate(c->c, buf, size / 2, &s3);
            CHECK(st == fmi2Error || st == fmi2Discard, "DeSerializeFMUstate of half the bytes: %d",
                  (int)st);
            if (s3)
                rg1->fn.FreeFMUstate(c->c, &s3);
            fmi2Byte *junk = malloc(size ? size : 1);
            memset(junk, 0xab, size);
            st = rg1->fn.DeSerializeFMUstate(c->c, junk, size, &s3);
            CHECK(st == fmi2Error || st == fmi2Discard, "DeSerializeFMUstate of 0xab bytes: %d",
                  (int)st);
            if (s3)
                rg1->fn.FreeFMUstate(c->c, &s3);
            free(junk);
            /* one byte changed anywhere is refused (the state's checksum) */
            size_t flips = 0, refused = 0;
            for (size_t at = 0; at < size; at += 1 + size / 97, flips++) {
                buf[at] ^= 0x10;
                st = rg1->fn.DeSerializeFMUstate(c->c, buf, size, &s3);
                refused += st == fmi2Error;
                if (s3)
                    rg1->fn.FreeFMUstate(c->c, &s3);
                buf[at] ^= 0x10;
            }
            CHECK(refused == flips, "a changed byte: %zu of %zu states refused", refused, flips);
        }
        inst_free(c);
        /* set right after fmi2Instantiate (as fmusim's --initial-fmu-state-file does): the
         * initialisation goes on from it */
        inst_t *e = inst_new(rg1, fmi2CoSimulation, "restored_first");
        fmi2FMUstate s5 = NULL;
        if (e && !set_real(e, "run.output_step", h)) {
            st = rg1->fn.DeSerializeFMUstate(e->c, buf, size, &s5);
            fmi2Status set = st == fmi2OK ? rg1->fn.SetFMUstate(e->c, s5) : st;
            CHECK(set == fmi2OK, "SetFMUstate in instantiated: %d: %s", (int)set, e->log.last);
            if (set == fmi2OK && !inst_init(e, 2.0)) {
                t = t1;
                int r5 = cs_steps(e, &t, h, n2, vr, k, third);
                d = count_differing(third, straight + n1 * k, n2 * k);
                CHECK(!r5 && d == 0,
                      "a state set before the initialisation: the straight run bit for bit "
                      "(%zu of %zu differ)",
                      d, n2 * k);
            }
            if (s5)
                rg1->fn.FreeFMUstate(e->c, &s5);
        }
        inst_free(e);
        /* another FMU's instance refuses it */
        inst_t *o = inst_new(rg1l_int, fmi2CoSimulation, "other_fmu");
        if (o) {
            fmi2FMUstate s4 = NULL;
            st = rg1l_int->fn.DeSerializeFMUstate(o->c, buf, size, &s4);
            CHECK(st == fmi2Error && o->log.count > 0, "RG-1's state into an RG-1L instance: %d",
                  (int)st);
            if (s4)
                rg1l_int->fn.FreeFMUstate(o->c, &s4);
            inst_free(o);
        }
        free(buf);
    }
    inst_free(b);
    CHECK(!rc, "CS state runs");
    free(straight);
    free(again);
    free(third);
    free(cont);
    printf("  CS states: %.2f s\n", fmut_wall() - t0);
}

/* Two instances, interleaved (the second with contact.f1 = 0.7), each as it is alone. */
static void test_two_instances(void)
{
    double t0 = fmut_wall();
    const char *names[] = {"x", "y", "gamma", "beta_dot", "n_x", "N", "spin_up_time"};
    size_t k = 7;
    fmi2ValueReference vr[7];
    vrs_of(rg1, names, k, vr);
    const double h = 1e-3;
    const size_t n = 900;
    double *alone[2], *side[2];
    for (int i = 0; i < 2; i++) {
        alone[i] = malloc(n * k * sizeof(double));
        side[i] = malloc(n * k * sizeof(double));
    }
    int rc = 0;
    for (int i = 0; i < 2; i++) {
        inst_t *a = inst_new(rg1, fmi2CoSimulation, i ? "alone_f07" : "alone");
        double t = 0;
        rc |= !a || set_real(a, "run.output_step", h) || (i && set_real(a, "contact.f1", 0.7))
              || inst_init(a, 2.0) || cs_steps(a, &t, h, n, vr, k, alone[i]);
        inst_free(a);
    }
    inst_t *p[2] = {inst_new(rg1, fmi2CoSimulation, "side_a"),
                    inst_new(rg1, fmi2CoSimulation, "side_b")};
    rc |= !p[0] || !p[1];
    for (int i = 0; !rc && i < 2; i++)
        rc |= set_real(p[i], "run.output_step", h) || (i && set_real(p[i], "contact.f1", 0.7))
              || inst_init(p[i], 2.0);
    double t[2] = {0, 0};
    for (size_t s = 0; !rc && s < n; s++)
        for (int i = 0; i < 2 && !rc; i++)
            rc |= cs_steps(p[i], &t[i], h, 1, vr, k, side[i] + s * k);
    CHECK(!rc, "interleaved runs");
    for (int i = 0; !rc && i < 2; i++) {
        size_t d = count_differing(alone[i], side[i], n * k);
        CHECK(d == 0, "instance %d interleaved: %zu of %zu outputs differ from it alone", i, d,
              n * k);
    }
    if (!rc)
        CHECK(alone[1][(n - 1) * k + 6] < alone[0][(n - 1) * k + 6]
                  && alone[1][(n - 1) * k + 6] > 0,
              "f1 = 0.7 spins up sooner (%g vs %g)", alone[1][(n - 1) * k + 6],
              alone[0][(n - 1) * k + 6]);
    for (int i = 0; i < 2; i++) {
        inst_free(p[i]);
        free(alone[i]);
        free(side[i]);
    }
    printf("  two instances: %.2f s\n", fmut_wall() - t0);
}

typedef struct {
    fmi2ValueReference vr[4];
    size_t n;
    double samples[4 * 4096];
    double times[4096];
} me_trace;

static void observe_trace(void *user, inst_t *in, double t)
{
    me_trace *tr = user;
    if (tr->n >= 4096)
        return;
    in->fmu->fn.GetReal(in->c, tr->vr, 4, tr->samples + 4 * tr->n);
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
    inst_t *a = inst_new(rg1, fmi2ModelExchange, "me_state");
    me_stats st0, st1, st2;
    int rc =
        !a || inst_init(a, 2.0) || me_cvode(a, 0.0, t1, 1e-8, 1e-10, NULL, NULL, &st0, fmi2True, 0);
    fmi2FMUstate s = NULL;
    if (!rc) {
        fmi2Status st = rg1->fn.GetFMUstate(a->c, &s);
        CHECK(st == fmi2OK && s, "fmi2GetFMUstate (ME): %d", (int)st);
        rc |= me_cvode(a, t1, t2, 1e-8, 1e-10, observe_trace, tr[0], &st1, fmi2False, 0);
        st = rg1->fn.SetFMUstate(a->c, s);
        CHECK(st == fmi2OK, "fmi2SetFMUstate (ME): %d", (int)st);
        rc |= me_cvode(a, t1, t2, 1e-8, 1e-10, observe_trace, tr[1], &st2, fmi2False, 0);
        CHECK(!rc && tr[0]->n == tr[1]->n && st1.events == 1 && st2.events == 1
                  && count_differing(tr[0]->samples, tr[1]->samples, 4 * tr[0]->n) == 0
                  && count_differing(tr[0]->times, tr[1]->times, tr[0]->n) == 0,
              "ME: after SetFMUstate the same steps and outputs bit for bit (%zu and %zu samples, "
              "%ld and %ld events)",
              tr[0]->n, tr[1]->n, st1.events, st2.events);
        size_t size = 0;
        rg1->fn.SerializedFMUstateSize(a->c, s, &size);
        fmi2Byte *buf = malloc(size ? size : 1);
        st = rg1->fn.SerializeFMUstate(a->c, s, buf, size);
        CHECK(st == fmi2OK, "SerializeFMUstate (ME) %d", (int)st);
        rg1->fn.FreeFMUstate(a->c, &s);
        inst_t *b = inst_new(rg1, fmi2ModelExchange, "me_second");
        fmi2FMUstate s2 = NULL;
        if (b && !inst_init(b, 2.0) && rg1->fn.DeSerializeFMUstate(b->c, buf, size, &s2) == fmi2OK
            && rg1->fn.SetFMUstate(b->c, s2) == fmi2OK) {
            int r3 = me_cvode(b, t1, t2, 1e-8, 1e-10, observe_trace, tr[2], &st2, fmi2False, 0);
            CHECK(!r3 && tr[2]->n == tr[0]->n
                      && count_differing(tr[0]->samples, tr[2]->samples, 4 * tr[0]->n) == 0,
                  "ME: deserialized into a second instance, the same bit for bit (%zu vs %zu "
                  "samples)",
                  tr[2]->n, tr[0]->n);
        } else
            CHECK(0, "ME: deserialize into a second instance: %s", b ? b->log.last : "no instance");
        if (s2)
            rg1->fn.FreeFMUstate(b->c, &s2);
        inst_free(b);
        free(buf);
    }
    CHECK(!rc, "ME state runs");
    inst_free(a);
    for (int i = 0; i < 3; i++)
        free(tr[i]);
    printf("  ME states: %.2f s\n", fmut_wall() - t0);
}

/* ---- 5. error paths ------------------------------------------------------------------ */

static int is_failure(fmi2Status st)
{
    return st == fmi2Error || st == fmi2Discard;
}

/* Reset, and the same run again to the bit. */
static void test_reset(void)
{
    const char *names[] = {"x", "y", "gamma", "beta_dot", "n_x", "N"};
    fmi2ValueReference vr[6];
    vrs_of(rg1, names, 6, vr);
    const size_t n = 300;
    double *r1 = malloc(n * 6 * sizeof *r1), *r2 = malloc(n * 6 * sizeof *r2);
    inst_t *a = inst_new(rg1, fmi2CoSimulation, "reset");
    double t = 0;
    int rc = !a || set_real(a, "run.output_step", 1e-3) || inst_init(a, 2.0)
             || cs_steps(a, &t, 1e-3, n, vr, 6, r1);
    if (!rc) {
        fmi2Status st = rg1->fn.Reset(a->c);
        CHECK(st == fmi2OK, "fmi2Reset: %d", (int)st);
        t = 0;
        rc = st != fmi2OK || set_real(a, "run.output_step", 1e-3) || inst_init(a, 2.0)
             || cs_steps(a, &t, 1e-3, n, vr, 6, r2);
        CHECK(!rc && count_differing(r1, r2, n * 6) == 0,
              "after fmi2Reset the same run bit for bit");
        double last = NAN;
        st = rg1->fn.GetRealStatus(a->c, fmi2LastSuccessfulTime, &last);
        /* the importer's t += h, or the multiple of output_step it rounds to (fmi2DoStep) */
        CHECK(st == fmi2OK && fabs(last - t) <= 4 * DBL_EPSILON * t,
              "fmi2GetRealStatus(LastSuccessfulTime) %d: %.17g (at %.17g)", (int)st, last, t);
    }
    CHECK(!rc, "reset runs");
    inst_free(a);
    free(r1);
    free(r2);
}

/* The values after fmi2Instantiate are the description's start values (parameters, inputs). */
static void test_start_values(const fmu_t *fmu, const char *what)
{
    inst_t *in = inst_new(fmu, fmi2CoSimulation, "starts");
    if (!in)
        return;
    size_t checked = 0, bad = 0;
    for (size_t i = 0; i < fmu->md.nvars; i++) {
        const fmu_var *v = &fmu->md.vars[i];
        if (!v->start || (v->causality != FMU_PARAMETER && v->causality != FMU_INPUT))
            continue;
        fmi2Status st = fmi2Error;
        int same = 0;
        char got[128] = "";
        if (v->type == FMU_REAL) {
            double d = NAN;
            st = fmu->fn.GetReal(in->c, &v->vr, 1, &d);
            same = d == v->start_real;
            snprintf(got, sizeof got, "%.17g", d);
        } else if (v->type == FMU_INTEGER || v->type == FMU_ENUMERATION) {
            fmi2Integer k = -12345;
            st = fmu->fn.GetInteger(in->c, &v->vr, 1, &k);
            same = (double)k == v->start_real;
            snprintf(got, sizeof got, "%d", k);
        } else if (v->type == FMU_BOOLEAN) {
            fmi2Boolean b = 7;
            st = fmu->fn.GetBoolean(in->c, &v->vr, 1, &b);
            same = (b != 0) == (v->start_real != 0);
            snprintf(got, sizeof got, "%d", b);
        } else if (v->type == FMU_STRING) {
            fmi2String str = NULL;
            st = fmu->fn.GetString(in->c, &v->vr, 1, &str);
            same = str && !strcmp(str, v->start);
            snprintf(got, sizeof got, "%.100s", str ? str : "(null)");
        }
        checked++;
        if (st != fmi2OK || !same) {
            bad++;
            CHECK(0, "%s: %s after instantiation: status %d, %s; start %s", what, v->name, (int)st,
                  got, v->start);
        }
    }
    CHECK(checked > 30, "%s: %zu start values checked", what, checked);
    printf("  %s: %zu parameter and input start values read back, %zu differ\n", what, checked,
           bad);
    inst_free(in);
}

/* Inputs set every step to their start values leave the run as it is, to the bit. */
static void test_inputs_unperturbed(void)
{
    const char *names[] = {"x", "y", "gamma", "w", "n_x", "n_y", "F_x", "N"};
    fmi2ValueReference vr[8], vin[2];
    const char *inputs[] = {"speed", "normal_load"};
    if (vrs_of(rg1, names, 8, vr) || vrs_of(rg1, inputs, 2, vin))
        return;
    double u[2] = {fmu_var_by_name(rg1, "speed")->start_real,
                   fmu_var_by_name(rg1, "normal_load")->start_real};
    for (int from_input = 0; from_input < 2; from_input++) {
        inst_t *in = inst_new(rg1, fmi2CoSimulation, "inputs");
        if (!in)
            return;
        fmi2ValueReference bvr = vr_of(rg1, "fmu.load_from_input");
        fmi2Boolean b = from_input;
        int rc = set_real(in, "run.output_step", 1e-3)
                 || rg1->fn.SetBoolean(in->c, &bvr, 1, &b) != fmi2OK || inst_init(in, 2.0);
        size_t rows = sim_rg1.nrows, ndiff = 0;
        double worst = 0;
        for (size_t k = 0; !rc && k < rows; k++) {
            double tc = (double)(k - 1) * 1e-3;
            if (k > 0
                && (rg1->fn.SetReal(in->c, vin, 2, u) != fmi2OK
                    || rg1->fn.DoStep(in->c, tc, (double)k * 1e-3 - tc, fmi2True) != fmi2OK)) {
                rc = -1;
                break;
            }
            double y[8];
            rc = rg1->fn.GetReal(in->c, vr, 8, y) != fmi2OK;
            for (int j = 0; !rc && j < 8; j++) {
                int c = series_col(&sim_rg1, names[j]);
                double ref = series_at(&sim_rg1, k, c);
                ndiff += memcmp(&y[j], &ref, sizeof ref) != 0;
                worst = fmax(worst, rel(y[j], ref, series_max_abs(&sim_rg1, c)));
            }
        }
        CHECK(!rc, "run with inputs set every step (load_from_input %d): %s", from_input,
              in->log.last);
        /* the configured load is the constant 10 kN: the input at 10 kN is the same load */
        CHECK(!rc && worst <= 1e-12,
              "inputs at their starts every step, load_from_input %d: %zu samples "
              "differ, by %.3g of the column's max",
              from_input, ndiff, worst);
        if (!from_input)
            CHECK(ndiff == 0, "inputs at their starts every step: %zu samples differ", ndiff);
        printf("  inputs at their start values every step, fmu.load_from_input = %d: %zu of %zu "
               "samples "
               "differ from simulate (max %.3g of the column's max)\n",
               from_input, ndiff, rows * 8, worst);
        inst_free(in);
    }
}

/* Odds and ends of the ME interface: nominals, a directional derivative not provided. */
static void test_me_misc(void)
{
    inst_t *in = inst_new(rg1, fmi2ModelExchange, "me_misc");
    if (!in || inst_init(in, 2.0)) {
        inst_free(in);
        return;
    }
    size_t nx = rg1->md.nderivatives, nz = (size_t)rg1->md.number_of_event_indicators;
    double nom[64], z[8];
    fmi2Status st = rg1->fn.GetNominalsOfContinuousStates(in->c, nom, nx);
    int ok = st == fmi2OK;
    for (size_t i = 0; ok && i < nx; i++)
        ok = nom[i] > 0 && isfinite(nom[i]);
    CHECK(ok, "fmi2GetNominalsOfContinuousStates: %d, all > 0", (int)st);
    st = rg1->fn.GetEventIndicators(in->c, z, nz);
    CHECK(st == fmi2OK && nz >= 1 && z[0] != 0 && isfinite(z[0]),
          "event indicators at t = 0: %d, %g", (int)st, nz ? z[0] : NAN);
    st = rg1->fn.SetDebugLogging(in->c, fmi2True, 0, NULL);
    CHECK(st == fmi2OK, "fmi2SetDebugLogging(all categories): %d", (int)st);
    st = rg1->fn.SetDebugLogging(in->c, fmi2False, 0, NULL);
    CHECK(st == fmi2OK, "fmi2SetDebugLogging(off): %d", (int)st);
    inst_free(in);
    if (!rg1->md.me.provides_directional_derivative) {
        in = inst_new(rg1, fmi2ModelExchange, "me_dd");
        if (in && !inst_init(in, 2.0)) {
            fmi2ValueReference u = vr_of(rg1, "der(x)"), k = vr_of(rg1, "x");
            double dv = 1, out = 0;
            int before = in->log.count;
            st = rg1->fn.GetDirectionalDerivative(in->c, &u, 1, &k, 1, &dv, &out);
            CHECK(is_failure(st) && in->log.count > before,
                  "fmi2GetDirectionalDerivative, not provided: status %d", (int)st);
        }
        inst_free(in);
    }
}

/* A failing call: its status is Error or Discard and it logged a message. */
#define EXPECT_FAIL(in, call, what)                                                                \
    do {                                                                                           \
        int before_ = (in)->log.count;                                                             \
        fmi2Status st_ = (call);                                                                   \
        CHECK(is_failure(st_), "%s: status %d, want fmi2Error or fmi2Discard", what, (int)st_);    \
        CHECK((in)->log.count > before_, "%s: no message logged", what);                           \
        printf("  error path: %-44s -> status %d, \"%.120s\"\n", what, (int)st_,                   \
               (in)->log.count > before_ ? (in)->log.last : "");                                   \
    } while (0)

/* A vr of type t that no variable of that base type has. */
static fmi2ValueReference unused_vr(const fmu_t *fmu, fmu_type t)
{
    for (fmi2ValueReference vr = 100000;; vr++) {
        int used = 0;
        for (size_t i = 0; i < fmu->md.nvars && !used; i++) {
            fmu_type u = fmu->md.vars[i].type;
            if (u == FMU_ENUMERATION)
                u = FMU_INTEGER;
            used = u == t && fmu->md.vars[i].vr == vr;
        }
        if (!used)
            return vr;
    }
}

static inst_t *fresh_cs(int init)
{
    inst_t *in = inst_new(rg1, fmi2CoSimulation, "errors");
    if (in && init && inst_init(in, 2.0)) {
        inst_free(in);
        return NULL;
    }
    return in;
}

static void test_errors(void)
{
    double t0 = fmut_wall();
    const fmu_api *f = &rg1->fn;
    inst_t *in;
    /* DoStep before initialization, and during it */
    if ((in = fresh_cs(0))) {
        EXPECT_FAIL(in, f->DoStep(in->c, 0.0, 1e-3, fmi2True), "DoStep before initialization");
        inst_free(in);
    }
    if ((in = fresh_cs(0))) {
        f->SetupExperiment(in->c, fmi2False, 0, 0, fmi2True, 2.0);
        f->EnterInitializationMode(in->c);
        EXPECT_FAIL(in, f->DoStep(in->c, 0.0, 1e-3, fmi2True), "DoStep in initialization mode");
        inst_free(in);
    }
    /* an ME function on a CS instance */
    if ((in = fresh_cs(1))) {
        double dx[64];
        EXPECT_FAIL(in, f->GetDerivatives(in->c, dx, rg1->md.nderivatives), "GetDerivatives on CS");
        inst_free(in);
    }
    /* bad value references */
    if ((in = fresh_cs(1))) {
        fmi2ValueReference bad = unused_vr(rg1, FMU_REAL);
        double v = 0;
        EXPECT_FAIL(in, f->GetReal(in->c, &bad, 1, &v), "GetReal of an unknown vr");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        fmi2ValueReference bad = unused_vr(rg1, FMU_REAL);
        double v = 1;
        EXPECT_FAIL(in, f->SetReal(in->c, &bad, 1, &v), "SetReal of an unknown vr");
        inst_free(in);
    }
    /* a NaN input: refused at the set or at the next step */
    if ((in = fresh_cs(1))) {
        fmi2ValueReference vr = vr_of(rg1, "speed");
        double v = NAN;
        int before = in->log.count;
        fmi2Status st = f->SetReal(in->c, &vr, 1, &v);
        const char *where = "at SetReal";
        if (!is_failure(st)) {
            st = f->DoStep(in->c, 0.0, 1e-3, fmi2True);
            where = "at the DoStep after it";
        }
        CHECK(is_failure(st), "speed = NaN: accepted at the set and at the step (status %d)",
              (int)st);
        CHECK(in->log.count > before, "speed = NaN: no message");
        printf("  error path: %-44s -> status %d %s, \"%.120s\"\n", "speed = NaN", (int)st, where,
               in->log.last);
        inst_free(in);
    }
    /* a negative step, and a step from the wrong time */
    if ((in = fresh_cs(1))) {
        EXPECT_FAIL(in, f->DoStep(in->c, 0.0, -1e-3, fmi2True), "DoStep with h < 0");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        EXPECT_FAIL(in, f->DoStep(in->c, 0.5, 1e-3, fmi2True), "DoStep from t = 0.5 (FMU at 0)");
        inst_free(in);
    }
    /* a wrong GUID: NULL, with a message */
    {
        fmu_log log = {0};
        log.echo = echo_logs;
        fmi2CallbackFunctions cb = fmu_callbacks(&log);
        fmi2Component c = f->Instantiate("wrong_guid", fmi2CoSimulation, "{not-the-guid}",
                                         rg1->resource_uri, &cb, fmi2False, fmi2True);
        CHECK(c == NULL, "Instantiate with a wrong GUID returned an instance");
        CHECK(log.count > 0, "wrong GUID: no message logged");
        printf("  error path: %-44s -> %s, \"%.120s\"\n", "Instantiate, wrong GUID",
               c ? "instance" : "NULL", log.last);
        if (c)
            f->FreeInstance(c);
        c = f->Instantiate("no_callbacks", fmi2CoSimulation, rg1->md.guid, rg1->resource_uri, NULL,
                           fmi2False, fmi2True);
        CHECK(c == NULL, "Instantiate without callbacks returned an instance");
        if (c)
            f->FreeInstance(c);
        fmi2CallbackFunctions nolog = {NULL, NULL, NULL, NULL, NULL};
        c = f->Instantiate("null_logger", fmi2CoSimulation, rg1->md.guid, rg1->resource_uri, &nolog,
                           fmi2False, fmi2True);
        CHECK(c == NULL, "Instantiate with NULL logger and memory functions returned an instance");
        if (c)
            f->FreeInstance(c);
        c = f->Instantiate(NULL, fmi2CoSimulation, rg1->md.guid, rg1->resource_uri, &cb, fmi2False,
                           fmi2True);
        CHECK(c == NULL, "Instantiate with a NULL instance name returned an instance");
        if (c)
            f->FreeInstance(c);
        c = f->Instantiate("bad_kind", (fmi2Type)7, rg1->md.guid, rg1->resource_uri, &cb, fmi2False,
                           fmi2True);
        CHECK(c == NULL, "Instantiate with fmuType 7 returned an instance");
        if (c)
            f->FreeInstance(c);
    }
    /* NULL pointers */
    f->FreeInstance(NULL); /* must be harmless */
    {
        double v = 0;
        fmi2ValueReference vr = 0;
        CHECK(is_failure(f->GetReal(NULL, &vr, 1, &v)), "GetReal on a NULL instance");
        CHECK(is_failure(f->DoStep(NULL, 0, 1e-3, fmi2True)), "DoStep on a NULL instance");
        CHECK(is_failure(f->SetupExperiment(NULL, fmi2False, 0, 0, fmi2False, 0)),
              "SetupExperiment(NULL)");
        fmi2FMUstate s = NULL;
        CHECK(is_failure(f->GetFMUstate(NULL, &s)), "GetFMUstate on a NULL instance");
    }
    if ((in = fresh_cs(1))) {
        double v = 0;
        EXPECT_FAIL(in, f->GetReal(in->c, NULL, 1, &v), "GetReal with vr = NULL");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        fmi2ValueReference vr = vr_of(rg1, "x");
        EXPECT_FAIL(in, f->GetReal(in->c, &vr, 1, NULL), "GetReal with value = NULL");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        EXPECT_FAIL(in, f->GetFMUstate(in->c, NULL), "GetFMUstate with state = NULL");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        fmi2ValueReference vr = vr_of(rg1, "x");
        double v = 0;
        CHECK(f->GetReal(in->c, &vr, 0, &v) == fmi2OK, "GetReal of no variables is fine");
        CHECK(f->GetReal(in->c, NULL, 0, NULL) == fmi2OK, "GetReal(NULL, 0, NULL) is fine");
        inst_free(in);
    }
    {
        inst_t *me = inst_new(rg1, fmi2ModelExchange, "me_errors");
        if (me && !inst_init(me, 2.0)) {
            f->EnterEventMode(me->c);
            EXPECT_FAIL(me, f->NewDiscreteStates(me->c, NULL), "NewDiscreteStates(info = NULL)");
        }
        inst_free(me);
        me = inst_new(rg1, fmi2ModelExchange, "me_errors2");
        if (me && !inst_init(me, 2.0)) {
            double x[64];
            EXPECT_FAIL(me, f->GetContinuousStates(me->c, x, rg1->md.nderivatives + 1),
                        "GetContinuousStates with nx + 1");
        }
        inst_free(me);
        me = inst_new(rg1, fmi2ModelExchange, "me_errors3");
        if (me && !inst_init(me, 2.0))
            EXPECT_FAIL(me, f->DoStep(me->c, 0.0, 1e-3, fmi2True), "DoStep on an ME instance");
        inst_free(me);
    }
    /* a fixed parameter after initialization */
    if ((in = fresh_cs(1))) {
        fmi2ValueReference vr = vr_of(rg1, "contact.f1");
        double v = 0.5;
        EXPECT_FAIL(in, f->SetReal(in->c, &vr, 1, &v), "SetReal contact.f1 after initialization");
        inst_free(in);
    }
    /* an output is not settable */
    if ((in = fresh_cs(1))) {
        fmi2ValueReference vr = vr_of(rg1, "n_x");
        double v = 0.5;
        EXPECT_FAIL(in, f->SetReal(in->c, &vr, 1, &v), "SetReal of the output n_x");
        inst_free(in);
    }
    /* SetString on a Real's vr (one no String variable has) */
    if ((in = fresh_cs(0))) {
        fmi2ValueReference vr = FMU_NO_VR;
        for (size_t i = 0; i < rg1->md.nvars && vr == FMU_NO_VR; i++) {
            const fmu_var *v = &rg1->md.vars[i];
            if (v->type != FMU_REAL || v->causality != FMU_PARAMETER)
                continue;
            int taken = 0;
            for (size_t j = 0; j < rg1->md.nvars; j++)
                taken |= rg1->md.vars[j].type == FMU_STRING && rg1->md.vars[j].vr == v->vr;
            if (!taken)
                vr = v->vr;
        }
        CHECK(vr != FMU_NO_VR, "a Real parameter whose vr no String has");
        fmi2String sv = "0.5";
        if (vr != FMU_NO_VR)
            EXPECT_FAIL(in, f->SetString(in->c, &vr, 1, &sv), "SetString on a Real parameter's vr");
        inst_free(in);
    }
    /* an enumeration parameter set to no item's value */
    if ((in = fresh_cs(0))) {
        const fmu_var *e = NULL;
        for (size_t i = 0; i < rg1->md.nvars && !e; i++)
            if (rg1->md.vars[i].type == FMU_ENUMERATION
                && rg1->md.vars[i].causality == FMU_PARAMETER)
                e = &rg1->md.vars[i];
        if (e) {
            fmi2Integer v = 9999;
            int before = in->log.count;
            fmi2Status st = f->SetInteger(in->c, &e->vr, 1, &v);
            if (!is_failure(st)) {
                f->SetupExperiment(in->c, fmi2False, 0, 0, fmi2True, 2.0);
                f->EnterInitializationMode(in->c);
                st = f->ExitInitializationMode(in->c);
            }
            CHECK(is_failure(st) && in->log.count > before, "enumeration %s = 9999 accepted (%d)",
                  e->name, (int)st);
            CHECK(strstr(in->log.last, "= 9999") && strstr(in->log.last, "item value 1.."),
                  "the message names the item values the importer gave: %s", in->log.last);
            printf("  error path: %-44s -> status %d, \"%.120s\"\n", "enumeration parameter = 9999",
                   (int)st, in->log.last);
        }
        inst_free(in);
    }
    /* a parameter out of range: contact.f1 = -1, refused at the set or at the exit */
    if ((in = fresh_cs(0))) {
        fmi2ValueReference vr = vr_of(rg1, "contact.f1");
        double v = -1;
        int before = in->log.count;
        fmi2Status st = f->SetReal(in->c, &vr, 1, &v);
        const char *where = "at SetReal";
        if (!is_failure(st)) {
            st = f->SetupExperiment(in->c, fmi2False, 0, 0, fmi2True, 2.0);
            if (st == fmi2OK)
                st = f->EnterInitializationMode(in->c);
            if (st == fmi2OK)
                st = f->ExitInitializationMode(in->c);
            where = "at ExitInitializationMode";
        }
        CHECK(is_failure(st), "contact.f1 = -1 accepted (status %d)", (int)st);
        CHECK(in->log.count > before && strstr(in->log.last, "f1"),
              "contact.f1 = -1: message \"%s\"", in->log.last);
        printf("  error path: %-44s -> status %d %s, \"%.120s\"\n", "contact.f1 = -1", (int)st,
               where, in->log.last);
        inst_free(in);
    }
    /* more of the same: past the stop time, wrong counts, NaN states, short buffers */
    if ((in = fresh_cs(1))) {
        EXPECT_FAIL(in, f->DoStep(in->c, 0.0, 2.5, fmi2True), "DoStep past the stop time 2 s");
        inst_free(in);
    }
    if ((in = fresh_cs(1))) {
        fmi2FMUstate s = NULL;
        CHECK(f->FreeFMUstate(in->c, &s) == fmi2OK, "FreeFMUstate of a NULL state is a no-op");
        CHECK(f->GetFMUstate(in->c, &s) == fmi2OK && s, "GetFMUstate");
        size_t size = 0;
        f->SerializedFMUstateSize(in->c, s, &size);
        fmi2Byte *buf = malloc(size + 1);
        EXPECT_FAIL(in, f->SerializeFMUstate(in->c, s, buf, size ? size - 1 : 0),
                    "SerializeFMUstate into size - 1 bytes");
        free(buf);
        f->FreeFMUstate(in->c, &s);
        inst_free(in);
    }
    {
        inst_t *me = inst_new(rg1, fmi2ModelExchange, "me_errors4");
        if (me && !inst_init(me, 2.0)) {
            double z[8];
            EXPECT_FAIL(
                me, f->GetEventIndicators(me->c, z, (size_t)rg1->md.number_of_event_indicators + 1),
                "GetEventIndicators with nz + 1");
        }
        inst_free(me);
        me = inst_new(rg1, fmi2ModelExchange, "me_errors5");
        if (me && !inst_init(me, 2.0)) {
            double x[64];
            size_t nx = rg1->md.nderivatives;
            f->GetContinuousStates(me->c, x, nx);
            x[0] = NAN;
            int before = me->log.count;
            fmi2Status st = f->SetContinuousStates(me->c, x, nx);
            if (!is_failure(st)) {
                double dx[64];
                st = f->GetDerivatives(me->c, dx, nx);
            }
            CHECK(is_failure(st) && me->log.count > before, "a NaN state accepted (%d)", (int)st);
            printf("  error path: %-44s -> status %d, \"%.120s\"\n",
                   "SetContinuousStates x[0] = NaN", (int)st, me->log.last);
        }
        inst_free(me);
    }
    /* after an error, the instance can still be freed (done above), and a new one works */
    if ((in = fresh_cs(1))) {
        CHECK(f->DoStep(in->c, 0.0, 1e-3, fmi2True) == fmi2OK,
              "a fresh instance after the errors steps");
        inst_free(in);
    }
    printf("  error paths: %.2f s\n", fmut_wall() - t0);
}

/* Resource locations: percent-encoded (a space), file:/ and file://localhost/ forms; none,
 * a missing directory, another scheme refused with a message. */
static void test_resource_uris(void)
{
    char dir[PATH_MAX + 64], uri[3 * PATH_MAX + 128];
    snprintf(dir, sizeof dir, "%s/with space", workdir);
    int rc = run_cmd("mkdir -p '%s' && cp -r '%s' '%s/'", dir, rg1->resource_uri + 7, dir);
    CHECK(rc == 0, "copy of the resources");
    const char *forms[] = {"encoded", "file:/", "file://localhost/"};
    for (int i = 0; !rc && i < 3; i++) {
        if (i == 0)
            fmu_file_uri(dir, "/resources", uri, sizeof uri);
        else {
            char enc[3 * PATH_MAX + 64];
            fmu_file_uri(dir, "/resources", enc, sizeof enc); /* file:///... */
            snprintf(uri, sizeof uri, "%s%s", i == 1 ? "file:" : "file://localhost", enc + 7);
        }
        fmu_log log = {0};
        fmi2CallbackFunctions cb = fmu_callbacks(&log);
        fmi2Component c = rg1->fn.Instantiate("uri", fmi2CoSimulation, rg1->md.guid, uri, &cb,
                                              fmi2False, fmi2True);
        CHECK(c != NULL, "resource location %s (%s): %s", uri, forms[i], log.last);
        if (c)
            rg1->fn.FreeInstance(c);
    }
    const char *bad[] = {NULL, "file:///nonexistent/resources", "http://example.invalid/resources"};
    for (int i = 0; i < 3; i++) {
        fmu_log log = {0};
        fmi2CallbackFunctions cb = fmu_callbacks(&log);
        fmi2Component c = rg1->fn.Instantiate("bad_uri", fmi2CoSimulation, rg1->md.guid, bad[i],
                                              &cb, fmi2False, fmi2True);
        CHECK(c == NULL && log.count > 0, "resource location %s: %s, %d messages",
              bad[i] ? bad[i] : "NULL", c ? "an instance" : "NULL", log.count);
        CHECK(i != 1 || strstr(log.last, "cannot open"), "a missing resource is named: %s",
              log.last);
        printf("  error path: %-44s -> %s, \"%.120s\"\n",
               bad[i] ? bad[i] : "resource location NULL", c ? "instance" : "NULL", log.last);
        if (c)
            rg1->fn.FreeInstance(c);
    }
}

/* ---- 6. the coupled airframe ------------------------------------------------------------ */

typedef struct {
    double max_N, max_stroke, t_max_N;
    int ok;
} coupled_result;

static coupled_result coupled_run(double h, double T)
{
    coupled_result r = {0, 0, 0, 0};
    inst_t *in = inst_new(rg1l_in, fmi2CoSimulation, "coupled");
    if (!in)
        return r;
    const fmu_api *f = &rg1l_in->fn;
    fmi2ValueReference vin[2], vout[3];
    const char *inputs[] = {"attachment_z", "attachment_vz"};
    const char *outputs[] = {"attachment.vertical", "N", "stroke"};
    if (vrs_of(rg1l_in, inputs, 2, vin) || vrs_of(rg1l_in, outputs, 3, vout)
        || set_real(in, "run.output_step", h) || inst_init(in, 2.0)) {
        inst_free(in);
        return r;
    }
    double m = get_real(in, "airframe.mass"), L = get_real(in, "airframe.lift"),
           vs = get_real(in, "airframe.sink_speed");
    CHECK(m > 0 && L > 0 && vs > 0, "airframe m %g, L %g, sink %g", m, L, vs);
    double z = 0, vz = -vs, t = 0, y[3];
    long steps = lround(T / h);
    for (long k = 0; k < steps; k++) {
        double u[2] = {z, vz};
        if (f->SetReal(in->c, vin, 2, u) != fmi2OK || f->DoStep(in->c, t, h, fmi2True) != fmi2OK
            || f->GetReal(in->c, vout, 3, y) != fmi2OK) {
            CHECK(0, "coupled run h = %g stopped at t = %g: %s", h, t, in->log.last);
            inst_free(in);
            return r;
        }
        t = (double)(k + 1) * h;
        /* the airframe, semi-implicit Euler: m z'' = -m g + L + F_vertical */
        vz += h * (-m * G_STD + L + y[0]) / m;
        z += h * vz;
        if (y[1] > r.max_N) {
            r.max_N = y[1];
            r.t_max_N = t;
        }
        r.max_stroke = fmax(r.max_stroke, y[2]);
    }
    r.ok = 1;
    inst_free(in);
    return r;
}

static void test_coupled(void)
{
    double t0 = fmut_wall();
    double want_N = summary_num(sum_rg1l, "max_N"), want_s = summary_num(sum_rg1l, "max_stroke");
    const double hs[] = {1e-3, 5e-4, 2.5e-4, 1e-4};
    double dN[4], ds[4];
    int ok = 1;
    for (int i = 0; i < 4; i++) {
        double ti = fmut_wall();
        coupled_result r = coupled_run(hs[i], 0.3);
        ok &= r.ok;
        if (!r.ok)
            break;
        dN[i] = rel(r.max_N, want_N, want_N);
        ds[i] = rel(r.max_stroke, want_s, want_s);
        printf(
            "  coupled h = %-7g: peak N %.8g (at %.4g s; two-mass %.8g, rel %.3g), max stroke %.8g "
            "(two-mass %.8g, rel %.3g); %.2f s\n",
            hs[i], r.max_N, r.t_max_N, want_N, dN[i], r.max_stroke, want_s, ds[i],
            fmut_wall() - ti);
    }
    CHECK(ok, "coupled runs");
    if (!ok)
        return;
    for (int i = 1; i < 4; i++) {
        double pN = log(dN[i - 1] / dN[i]) / log(hs[i - 1] / hs[i]);
        double ps = log(ds[i - 1] / ds[i]) / log(hs[i - 1] / hs[i]);
        printf("  coupled: observed order %g -> %g: peak N %.2f, max stroke %.2f\n", hs[i - 1],
               hs[i], pN, ps);
        CHECK(dN[i] < dN[i - 1] && ds[i] < ds[i - 1],
              "the difference shrinks with h (%g: N %.3g, "
              "stroke %.3g; %g: N %.3g, stroke %.3g)",
              hs[i - 1], dN[i - 1], ds[i - 1], hs[i], dN[i], ds[i]);
    }
    double pN = log(dN[0] / dN[3]) / log(hs[0] / hs[3]),
           ps = log(ds[0] / ds[3]) / log(hs[0] / hs[3]);
    printf("  coupled: order over 1e-3 -> 1e-4: peak N %.2f, max stroke %.2f; %.2f s\n", pN, ps,
           fmut_wall() - t0);
    /* explicit coupling with a first-order airframe integrator: order about 1 */
    CHECK(pN > 0.7 && ps > 0.7, "observed orders %g, %g (want about 1)", pN, ps);
    CHECK(dN[3] < 5e-3 && ds[3] < 5e-3,
          "at h = 1e-4 within 0.5%% of the two-mass model (N %.3g, stroke %.3g)", dN[3], ds[3]);
}

/* ---- main -------------------------------------------------------------------------------- */

static fmu_t *open_fmu(const char *file)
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
    int rc = run_cmd("'%s' fmu '%s/examples/rg1.ini' --out '%s/rg1.fmu'", bin, src, workdir);
    rc |= run_cmd("'%s' fmu '%s/examples/rg1_landing.ini' --out '%s/rg1l_in.fmu' --name rg1l_in "
                  "--airframe inputs",
                  bin, src, workdir);
    rc |= run_cmd("'%s' fmu '%s/examples/rg1_landing.ini' --out '%s/rg1l_int.fmu' --name rg1l_int "
                  "--airframe internal",
                  bin, src, workdir);
    CHECK(rc == 0, "shimmy fmu");
    rc = run_cmd(
        "'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_rg1' --set run.output_step=0.001 "
        "--no-plot",
        bin, src, workdir);
    rc |= run_cmd("'%s' simulate '%s/examples/rg1_landing.ini' --out '%s/sim_rg1l' --no-plot", bin,
                  src, workdir);
    rc |=
        run_cmd("'%s' simulate '%s/examples/rg1.ini' --out '%s/sim_fine' --set run.output_step=%g "
                "--set run.rtol=1e-8 --set run.atol=1e-10 --no-plot",
                bin, src, workdir, FINE_STEP);
    rc |=
        run_cmd("'%s' simulate '%s/examples/rg1_landing.ini' --out '%s/sim_l8' --set run.rtol=1e-8 "
                "--set run.atol=1e-10 --no-plot",
                bin, src, workdir);
    CHECK(rc == 0, "shimmy simulate");
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sim_rg1/timeseries.csv", workdir);
    CHECK(series_read(path, &sim_rg1) == 0 && sim_rg1.nrows == 2001, "RG-1 series: %zu rows",
          sim_rg1.nrows);
    snprintf(path, sizeof path, "%s/sim_rg1l/timeseries.csv", workdir);
    CHECK(series_read(path, &sim_rg1l) == 0 && sim_rg1l.nrows == 4001, "RG-1L series: %zu rows",
          sim_rg1l.nrows);
    snprintf(path, sizeof path, "%s/sim_rg1/summary.json", workdir);
    sum_rg1 = slurp(path, NULL);
    snprintf(path, sizeof path, "%s/sim_rg1l/summary.json", workdir);
    sum_rg1l = slurp(path, NULL);
    snprintf(path, sizeof path, "%s/sim_fine/timeseries.csv", workdir);
    CHECK(series_read(path, &sim_fine) == 0 && sim_fine.nrows == 100001,
          "fine RG-1 series: %zu rows", sim_fine.nrows);
    snprintf(path, sizeof path, "%s/sim_fine/summary.json", workdir);
    sum_fine = slurp(path, NULL);
    snprintf(path, sizeof path, "%s/sim_l8/timeseries.csv", workdir);
    CHECK(series_read(path, &sim_l8) == 0 && sim_l8.nrows == 4001,
          "RG-1L rtol 1e-8 series: %zu rows", sim_l8.nrows);
    snprintf(path, sizeof path, "%s/sim_l8/summary.json", workdir);
    sum_l8 = slurp(path, NULL);
    CHECK(sum_rg1 && sum_rg1l && sum_fine && sum_l8, "summaries");
    rg1 = open_fmu("rg1.fmu");
    rg1l_in = open_fmu("rg1l_in.fmu");
    rg1l_int = open_fmu("rg1l_int.fmu");
    return rg1 && rg1l_in && rg1l_int && sum_rg1 && sum_rg1l && sum_fine && sum_l8 && sim_rg1.nrows
                   && sim_rg1l.nrows && sim_fine.nrows && sim_l8.nrows
               ? 0
               : -1;
}

static void test_importer_refuses(void)
{
    /* not a zip, and a missing file: refused with a message, nothing left behind */
    char path[PATH_MAX + 64], err[1024];
    snprintf(path, sizeof path, "%s/sim_rg1/summary.json", workdir);
    fmu_t *fmu = (fmu_t *)1;
    CHECK(fmu_open(path, &fmu, err, sizeof err) != 0 && fmu == NULL && *err,
          "a JSON file is no FMU: %s", err);
    snprintf(path, sizeof path, "%s/none.fmu", workdir);
    CHECK(fmu_open(path, &fmu, err, sizeof err) != 0 && fmu == NULL && *err, "a missing FMU: %s",
          err);
    fmu_close(NULL);
    /* the FMU's own answers to the version questions */
    CHECK(!strcmp(rg1->fn.GetVersion(), "2.0") && !strcmp(rg1->fn.GetTypesPlatform(), "default"),
          "fmi2GetVersion %s, fmi2GetTypesPlatform %s", rg1->fn.GetVersion(),
          rg1->fn.GetTypesPlatform());
    CHECK(!strncmp(rg1->resource_uri, "file:///", 8), "resource URI %s", rg1->resource_uri);
}

int main(void)
{
    double t0 = fmut_wall();
    echo_logs = fmut_echo_requested();
    if (fmut_workdir_make(workdir, sizeof workdir, "test_fmu"))
        return 1;
    printf("1. the checker\n");
    test_checker();
    if (setup() == 0) {
        test_importer_refuses();
        printf("1. descriptions\n");
        check_fmu_description(rg1, "RG-1", 0, 0, &sim_rg1);
        check_fmu_description(rg1l_in, "RG-1L inputs", 1, 0, &sim_rg1l);
        check_fmu_description(rg1l_int, "RG-1L internal", 1, 1, &sim_rg1l);
        test_checker_on_rg1();
        printf("2. Co-Simulation\n");
        test_cs_rg1();
        test_cs_rg1l_internal();
        test_cs_variable_steps();
        test_cs_tolerance();
        test_params();
        test_start_follows_run();
    test_initial_unknowns();
        printf("3. Model Exchange\n");
        test_me_rk4();
        test_me_cvode();
        test_me_landing();
        printf("4. FMU states\n");
        test_states_cs();
        test_states_me();
        test_two_instances();
        test_reset();
        printf("   inputs, start values\n");
        test_inputs_unperturbed();
        test_start_values(rg1, "RG-1");
        test_start_values(rg1l_in, "RG-1L inputs");
        test_start_values(rg1l_int, "RG-1L internal");
        test_me_misc();
        printf("5. error paths\n");
        test_errors();
        test_resource_uris();
        printf("6. coupled airframe\n");
        test_coupled();
    }
    fmu_close(rg1);
    fmu_close(rg1l_in);
    fmu_close(rg1l_int);
    series_free(&sim_rg1);
    series_free(&sim_rg1l);
    series_free(&sim_fine);
    series_free(&sim_l8);
    free(sum_l8);
    free(sum_rg1);
    free(sum_rg1l);
    free(sum_fine);
    fmut_workdir_remove(workdir);
    printf("test_fmu: %.1f s\n", fmut_wall() - t0);
    return check_report("test_fmu");
}
