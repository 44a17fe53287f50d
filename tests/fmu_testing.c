/* What the two FMU test programs share (tests/fmu_testing.h). */
#include "fmu_testing.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "slurp.h"

/* ---- environment, work directory, commands ------------------------------------------------ */

const char *fmut_env_or(const char *name, const char *fallback)
{
    const char *v = getenv(name);
    return v && *v ? v : fallback;
}

int fmut_echo_requested(void)
{
    return getenv("SHIMMY_FMU_ECHO") && *getenv("SHIMMY_FMU_ECHO") == '1';
}

double fmut_wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int fmut_workdir_make(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/%s.XXXXXX", fmut_env_or("TMPDIR", "/tmp"), name);
    if (!mkdtemp(buf)) {
        fprintf(stderr, "mkdtemp: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

void fmut_workdir_remove(const char *workdir)
{
    char rm[PATH_MAX + 20];
    snprintf(rm, sizeof rm, "rm -rf '%s'", workdir);
    if (!getenv("SHIMMY_FMU_KEEP") && system(rm) != 0)
        fprintf(stderr, "could not remove %s\n", workdir);
}

int fmut_vshell(const char *workdir, const char *fmt, va_list ap)
{
    char cmd[8192], full[8192 + PATH_MAX + 64];
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    snprintf(full, sizeof full, "%s >'%s/command.log' 2>&1", cmd, workdir);
    int rc = system(full);
    if (rc != 0) {
        char log[PATH_MAX + 20];
        snprintf(log, sizeof log, "%s/command.log", workdir);
        char *text = slurp(log, NULL);
        fprintf(stderr, "command failed (%d): %s\n%s\n", rc, cmd, text ? text : "");
        free(text);
    }
    return rc;
}

/* ---- simulate's files ------------------------------------------------------------------------ */

void series_free(series *s)
{
    for (size_t i = 0; s->names && i < s->ncols; i++)
        free(s->names[i]);
    free(s->names);
    free(s->v);
    memset(s, 0, sizeof *s);
}

/* The header line (NUL-terminated at its end) into s->names. */
static void read_names(char *text, series *s)
{
    s->ncols = 1;
    for (char *p = text; *p; p++)
        s->ncols += *p == ',';
    s->names = calloc(s->ncols, sizeof *s->names);
    char *p = text;
    for (size_t j = 0; j < s->ncols; j++) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        char *cr = strchr(p, '\r');
        if (cr)
            *cr = '\0';
        s->names[j] = strdup(p);
        p = comma ? comma + 1 : p + strlen(p);
    }
}

int series_read(const char *path, series *s)
{
    memset(s, 0, sizeof *s);
    char *text = slurp(path, NULL);
    char *nl = text ? strchr(text, '\n') : NULL;
    if (!nl) {
        free(text);
        return -1;
    }
    *nl = '\0';
    read_names(text, s);
    size_t cap = 4096;
    s->v = malloc(cap * s->ncols * sizeof *s->v);
    for (char *p = nl + 1; *p;) {
        if (s->nrows == cap) {
            cap *= 2;
            s->v = realloc(s->v, cap * s->ncols * sizeof *s->v);
        }
        for (size_t j = 0; j < s->ncols; j++) {
            char *end;
            s->v[s->nrows * s->ncols + j] = strtod(p, &end);
            if (end == p) {
                free(text);
                series_free(s);
                return -1;
            }
            p = *end == ',' ? end + 1 : end;
        }
        while (*p == '\r' || *p == '\n')
            p++;
        s->nrows++;
    }
    free(text);
    return 0;
}

int series_col(const series *s, const char *name)
{
    for (size_t j = 0; j < s->ncols; j++)
        if (!strcmp(s->names[j], name))
            return (int)j;
    return -1;
}

double series_at(const series *s, size_t r, int c)
{
    return s->v[r * s->ncols + (size_t)c];
}

double series_max_abs(const series *s, int c)
{
    double m = 0;
    for (size_t r = 0; r < s->nrows; r++)
        m = fmax(m, fabs(series_at(s, r, c)));
    return m;
}

double summary_num(const char *json, const char *key)
{
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = json ? strstr(json, pat) : NULL;
    if (!p)
        return NAN;
    p += strlen(pat);
    char *end;
    double v = strtod(p, &end); /* strtod skips the white space before the number */
    return end == p ? NAN : v;
}

/* ---- numbers, names -------------------------------------------------------------------------- */

double rel(double a, double b, double scale)
{
    if (a == b)
        return 0.0;
    return fabs(a - b) / (scale > 0 ? scale : fmax(fabs(a), fabs(b)));
}

int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

size_t count_differing(const double *a, const double *b, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        k += !same_bits(a[i], b[i]);
    return k;
}

int in_list(const char *const *list, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(list[i], name))
            return 1;
    return 0;
}

char *fmut_mutate(const char *text, const char *from, const char *to, size_t *len)
{
    const char *at = strstr(text, from);
    if (!at)
        return NULL;
    size_t n = strlen(text) - strlen(from) + strlen(to);
    char *out = malloc(n + 1);
    if (!out)
        return NULL;
    size_t pre = (size_t)(at - text);
    memcpy(out, text, pre);
    strcpy(out + pre, to);
    strcat(out, at + strlen(from));
    *len = n;
    return out;
}

/* ---- FMI 2.0 ---------------------------------------------------------------------------------- */

fmi2Status fmut_fmi2_init(const fmu_api *f, fmi2Component c, int me, fmi2Boolean stop_defined,
                          double stop)
{
    fmi2Status st = f->SetupExperiment(c, fmi2False, 0.0, 0.0, stop_defined, stop);
    if (st == fmi2OK)
        st = f->EnterInitializationMode(c);
    if (st == fmi2OK)
        st = f->ExitInitializationMode(c);
    if (st == fmi2OK && me) {
        fmi2EventInfo ei = {0};
        ei.newDiscreteStatesNeeded = fmi2True;
        while (st == fmi2OK && ei.newDiscreteStatesNeeded && !ei.terminateSimulation)
            st = f->NewDiscreteStates(c, &ei);
        if (st == fmi2OK)
            st = f->EnterContinuousTimeMode(c);
    }
    return st;
}

/* ---- the CVODE workspace ---------------------------------------------------------------------- */

int fmut_cvode_new(fmut_cvode *cv, size_t nx)
{
    memset(cv, 0, sizeof *cv);
    if (SUNContext_Create(NULL, &cv->sun))
        return -1;
    cv->y = N_VNew_Serial((sunindextype)nx, cv->sun);
    cv->yk = N_VNew_Serial((sunindextype)nx, cv->sun);
    cv->A = SUNDenseMatrix((sunindextype)nx, (sunindextype)nx, cv->sun);
    cv->LS = SUNLinSol_Dense(cv->y, cv->A, cv->sun);
    cv->mem = CVodeCreate(CV_BDF, cv->sun);
    return cv->y && cv->yk && cv->A && cv->LS && cv->mem ? 0 : -1;
}

int fmut_cvode_init(fmut_cvode *cv, CVRhsFn rhs, CVRootFn roots, size_t nz, double t0,
                    double rtol, double atol, double stop, void *user)
{
    void *mem = cv->mem;
    return CVodeInit(mem, rhs, t0, cv->y) || CVodeSStolerances(mem, rtol, atol)
                   || CVodeSetUserData(mem, user) || CVodeSetLinearSolver(mem, cv->LS, cv->A)
                   || CVodeSetMaxNumSteps(mem, 1000000) || CVodeSetStopTime(mem, stop)
                   || (nz && CVodeRootInit(mem, (int)nz, roots))
               ? -1
               : 0;
}

void fmut_cvode_free(fmut_cvode *cv)
{
    if (cv->mem)
        CVodeFree(&cv->mem);
    if (cv->LS)
        SUNLinSolFree(cv->LS);
    if (cv->A)
        SUNMatDestroy(cv->A);
    if (cv->y)
        N_VDestroy(cv->y);
    if (cv->yk)
        N_VDestroy(cv->yk);
    if (cv->sun)
        SUNContext_Free(&cv->sun);
}
