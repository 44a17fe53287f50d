/* Smooth vector fields u' = f(u; p1, p2) for continuation and direct simulation: parameters,
 * Jacobians, steady states and their eigenvalues (docs/bifurcation.md). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "field_internal.h"
#include "lapack_internal.h"

static const char *const model_names[] = {"classical", "friction", "nosegear", "normal_form"};

const char *shimmy_field_model_name(int model)
{
    return model >= 0 && model < 4 ? model_names[model] : NULL;
}

int shimmy_field_model_parse(const char *name, int *model, shimmy_error *err)
{
    for (int i = 0; name && i < 4; i++)
        if (strcmp(name, model_names[i]) == 0) {
            *model = i;
            return SHIMMY_OK;
        }
    return shimmy_error_set(err, SHIMMY_EINVAL, "model '%s': expected classical, friction, "
                            "nosegear or normal_form", name ? name : "(null)");
}

int shimmy_field_model_infer(const shimmy_config *cfg, int *model, shimmy_error *err)
{
    if (cfg->has_nosegear + cfg->has_normal_form + (cfg->has_gear != 0) > 1)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: it describes more than one model "
                                "([gear], [nosegear], [normal_form]): expected --model to name "
                                "one", cfg->source);
    if (cfg->has_nosegear || cfg->has_normal_form) {
        *model = cfg->has_nosegear ? SHIMMY_FIELD_NOSEGEAR : SHIMMY_FIELD_NORMAL_FORM;
        return SHIMMY_OK;
    }
    if (cfg->has_gear && cfg->has_tyre != cfg->has_contact) {
        *model = cfg->has_tyre ? SHIMMY_FIELD_CLASSICAL : SHIMMY_FIELD_FRICTION;
        return SHIMMY_OK;
    }
    return shimmy_error_set(err, SHIMMY_EINVAL,
                            "%s: %s: expected --model classical (the [tyre] of the stability "
                            "analysis) or friction (the spot of [contact])", cfg->source,
                            cfg->has_gear ? "the gear has both [tyre] and [contact]"
                                          : "no model: no [gear], [nosegear] or [normal_form]");
}

static int set_param(shimmy_field *f, int k, const char *name, shimmy_error *err)
{
    if (!name || !*name)
        return SHIMMY_OK;
    if (shimmy_param_find(name) < 0) /* its message names the sections and keys */
        return shimmy_config_get_number(&f->cfg, name, &f->pcur[k], err);
    int kind = field_models_param_kind(f, name);
    if (kind < 0) {
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "parameter '%s': the %s model does not depend on it%s", name,
                                model_names[f->model],
                                f->model == SHIMMY_FIELD_FRICTION
                                    ? ": expected run.speed, contact.normal_load or a key of "
                                      "[contact] or [gear]"
                                    : "");
    }
    const shimmy_param *info = shimmy_param_at(shimmy_param_find(name));
    if (info->type != SHIMMY_PARAM_REAL && info->type != SHIMMY_PARAM_DEGREES)
        return shimmy_error_set(err, SHIMMY_EINVAL, "parameter '%s' is not a number (a choice, "
                                "a whole number or a table would change the model's form): "
                                "expected a real-valued key", name);
    if (k == 1 && strcmp(name, f->pname[0]) == 0)
        return shimmy_error_set(err, SHIMMY_EINVAL, "parameter '%s' is given twice: expected a "
                                "second parameter other than the first", name);
    snprintf(f->pname[k], sizeof f->pname[k], "%s", name);
    f->native[k] = kind;
    f->np = k + 1;
    int rc = shimmy_config_get_number(&f->cfg, name, &f->pcur[k], err);
    if (!rc && f->model == SHIMMY_FIELD_CLASSICAL && kind && !f->cfg.has_run)
        f->pcur[k] = f->V; /* no [run]: the stability analysis's lowest speed */
    f->pinit[k] = f->pcur[k];
    return rc;
}

int shimmy_field_make(const shimmy_config *cfg, int model, const char *p1, const char *p2,
                      shimmy_field **out, shimmy_error *err)
{
    *out = NULL;
    if (!shimmy_field_model_name(model))
        return shimmy_error_set(err, SHIMMY_EINVAL, "field model %d: expected 0..3", model);
    if (!p1 || !*p1)
        return shimmy_error_set(err, SHIMMY_EINVAL, "no parameter: expected SECTION.KEY");
    shimmy_field *f = calloc(1, sizeof *f);
    if (!f)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    f->model = model;
    f->cfg = *cfg;
    int rc = field_models_init(f, err);
    if (!rc)
        rc = set_param(f, 0, p1, err);
    if (!rc)
        rc = set_param(f, 1, p2, err);
    for (int k = 0; !rc && k < f->np; k++)
        if (f->native[k])
            rc = f->apply(f, k, f->pcur[k], err);
    if (rc) {
        shimmy_field_delete(f);
        return rc;
    }
    *out = f;
    return SHIMMY_OK;
}

void shimmy_field_delete(shimmy_field *field)
{
    if (!field)
        return;
    field_models_free(field);
    free(field);
}

int shimmy_field_dimension(const shimmy_field *field)
{
    return field->n;
}

const char *shimmy_field_state_name(const shimmy_field *field, int i)
{
    return i >= 0 && i < field->n ? field->names[i] : NULL;
}

void shimmy_field_parameters(const shimmy_field *field, double par[2])
{
    par[0] = field->pinit[0];
    par[1] = field->np > 1 ? field->pinit[1] : 0;
}

/* A change the model refused: back to the values it held, and its model made of them. */
static int roll_back(shimmy_field *f, const shimmy_config *cfg, const double held[2], int rc)
{
    if (cfg != &f->cfg)
        f->cfg = *cfg;
    f->pcur[0] = held[0], f->pcur[1] = held[1];
    if (f->rebuild)
        f->rebuild(f, NULL);
    for (int k = 0; k < f->np; k++)
        if (f->native[k])
            f->apply(f, k, held[k], NULL);
    return rc;
}

/* Bring the model to par (native values set, configuration keys applied and the model made
 * again); a refused value leaves the model as it was. */
static int field_apply(shimmy_field *f, const double par[2], shimmy_error *err)
{
    int rc = SHIMMY_OK;
    double held[2] = {f->pcur[0], f->pcur[1]};
    shimmy_config *saved = NULL; /* to undo a refused change of a configuration key */
    for (int k = 0; k < f->np && !rc; k++) {
        if (par[k] == f->pcur[k])
            continue;
        if (!isfinite(par[k])) {
            rc = shimmy_error_set(err, SHIMMY_EINVAL, "parameter %s = %g: expected a finite "
                                  "value", f->pname[k], par[k]);
        } else if (f->native[k]) {
            rc = f->apply(f, k, par[k], err);
        } else {
            if (!saved) {
                if (!(saved = malloc(sizeof *saved)))
                    return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
                *saved = f->cfg;
            }
            rc = shimmy_config_set_number(&f->cfg, f->pname[k], par[k], err);
        }
        if (!rc)
            f->pcur[k] = par[k];
    }
    if (!rc && saved && f->rebuild)
        rc = f->rebuild(f, err);
    if (rc)
        roll_back(f, saved ? saved : &f->cfg, held, rc);
    free(saved);
    return rc;
}

int shimmy_field_rates(shimmy_field *field, const double *u, const double par[2], double *du,
                       shimmy_error *err)
{
    int rc = field_apply(field, par, err);
    if (rc)
        return rc;
    rc = field->rates(field, u, du, err);
    for (int i = 0; !rc && i < field->n; i++)
        if (!isfinite(du[i]))
            rc = shimmy_error_set(err, SHIMMY_ESOLVER, "%s model: rate of %s is not finite at "
                                  "%s = %g", model_names[field->model], field->names[i],
                                  field->pname[0], par[0]);
    return rc;
}

int shimmy_field_jacobian(shimmy_field *field, const double *u, const double par[2], double *J,
                          shimmy_error *err)
{
    int rc = field_apply(field, par, err);
    if (rc)
        return rc;
    if (field->jacobian)
        return field->jacobian(field, u, J, err);
    /* central differences, step scaled to each state */
    const int n = field->n;
    double up[SHIMMY_FIELD_MAX], fp[SHIMMY_FIELD_MAX], fm[SHIMMY_FIELD_MAX];
    memcpy(up, u, sizeof(double) * (size_t)n);
    for (int j = 0; j < n; j++) {
        double h = 1e-6 * fmax(fabs(u[j]), 1e-3);
        if (field->fd_cap[j] > 0) /* a steep law (friction near v = 0) needs small steps */
            h = fmin(h, field->fd_cap[j]);
        up[j] = u[j] + h;
        if ((rc = field->rates(field, up, fp, err)) != SHIMMY_OK)
            return rc;
        up[j] = u[j] - h;
        if ((rc = field->rates(field, up, fm, err)) != SHIMMY_OK)
            return rc;
        up[j] = u[j];
        for (int i = 0; i < n; i++)
            J[i * n + j] = (fp[i] - fm[i]) / (2 * h);
    }
    return SHIMMY_OK;
}

/* Solve the n x n row-major system A x = b in place (partial pivoting); -1 if singular. */
static int field_solve(int n, double *A, double *b)
{
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(A[r * n + c]) > fabs(A[p * n + c]))
                p = r;
        if (!(fabs(A[p * n + c]) > 0))
            return -1;
        for (int j = 0; j < n; j++) {
            double t = A[c * n + j];
            A[c * n + j] = A[p * n + j];
            A[p * n + j] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < n; r++) {
            double m = A[r * n + c] / A[c * n + c];
            for (int j = c; j < n; j++)
                A[r * n + j] -= m * A[c * n + j];
            b[r] -= m * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        for (int j = r + 1; j < n; j++)
            b[r] -= A[r * n + j] * b[j];
        b[r] /= A[r * n + r];
    }
    return 0;
}

/* Scale of a state for the convergence test: its guess, or 1e-6 for a zero guess. */
static double state_scale(double guess)
{
    return fmax(fabs(guess), 1e-6);
}

static double norm2(int n, const double *r)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += r[i] * r[i];
    return s;
}

/* One damped Newton step: the full step, halved until the residual falls (a steep law, as
 * friction within delta of zero slip, throws the full step far out). */
static int newton_step(shimmy_field *f, const double par[2], double *u, double *r, double *J,
                       const double *scale, double *step, double *taken, double *after,
                       shimmy_error *err)
{
    const int n = f->n;
    double d[SHIMMY_FIELD_MAX], trial[SHIMMY_FIELD_MAX], rt[SHIMMY_FIELD_MAX];
    memcpy(d, r, sizeof(double) * (size_t)n);
    if (field_solve(n, J, d) != 0)
        return shimmy_error_set(err, SHIMMY_ESOLVER, "%s model at %s = %g: the Jacobian of "
                                "the steady state is singular", model_names[f->model],
                                f->pname[0], par[0]);
    double r0 = norm2(n, r), lambda = 1, full = 0, rn = r0;
    for (int i = 0; i < n; i++)
        full = fmax(full, fabs(d[i]) / scale[i]);
    for (int half = 0; half < 40; half++, lambda /= 2) {
        for (int i = 0; i < n; i++)
            trial[i] = u[i] - lambda * d[i];
        if (full < 1e-13) /* at the solution already (to rounding): the full step */
            break;
        if (f->rates(f, trial, rt, err) == SHIMMY_OK && (rn = norm2(n, rt)) < r0)
            break;
    }
    *step = 0;
    *taken = lambda;
    *after = rn;
    for (int i = 0; i < n; i++) {
        *step = fmax(*step, fabs(lambda * d[i]) / scale[i]);
        u[i] = trial[i];
    }
    return SHIMMY_OK;
}

int shimmy_field_equilibrium(shimmy_field *field, const double par[2], double *u,
                             shimmy_error *err)
{
    const int n = field->n;
    double J[SHIMMY_FIELD_MAX * SHIMMY_FIELD_MAX], r[SHIMMY_FIELD_MAX], scale[SHIMMY_FIELD_MAX];
    int rc = field_apply(field, par, err);
    if (rc)
        return rc;
    field->guess(field, u);
    for (int i = 0; i < n; i++)
        scale[i] = state_scale(u[i]);
    double first = -1;
    for (int it = 0; it < 100; it++) {
        double step = 0, taken = 0, after = 0;
        if ((rc = shimmy_field_rates(field, u, par, r, err)) ||
            (rc = shimmy_field_jacobian(field, u, par, J, err)) ||
            (rc = newton_step(field, par, u, r, J, scale, &step, &taken, &after, err)))
            return rc;
        if (first < 0)
            first = norm2(n, r);
        /* converged: a tiny full step (Newton's own region), or a tiny damped one that left
         * the residual at 1e-8 of the guess's, its floor of rounding (the friction law's
         * stiff terms cancel in the rates); any other tiny step is a stall */
        if (step < 1e-13 && (taken == 1 || after <= 1e-16 * first))
            return SHIMMY_OK;
        if (step < 1e-13)
            break;
    }
    return shimmy_error_set(err, SHIMMY_ESOLVER, "%s model at %s = %g: Newton's method found no "
                            "steady state (it stalled, or ran 100 steps)",
                            model_names[field->model], field->pname[0], par[0]);
}

int shimmy_field_eigen(shimmy_field *field, const double *u, const double par[2], double *re,
                       double *im, shimmy_error *err)
{
    const int n = field->n;
    double J[SHIMMY_FIELD_MAX * SHIMMY_FIELD_MAX], vr[SHIMMY_FIELD_MAX * SHIMMY_FIELD_MAX];
    int rc = shimmy_field_jacobian(field, u, par, J, err);
    if (!rc)
        rc = lapack_dgeev(n, J, re, im, vr, err);
    if (rc)
        return rc;
    for (int i = 1; i < n; i++) /* by decreasing real part, then imaginary part */
        for (int j = i; j > 0 && (re[j] > re[j - 1] || (re[j] == re[j - 1] && im[j] > im[j - 1]));
             j--) {
            double t = re[j];
            re[j] = re[j - 1];
            re[j - 1] = t;
            t = im[j];
            im[j] = im[j - 1];
            im[j - 1] = t;
        }
    return SHIMMY_OK;
}
