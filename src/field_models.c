/* The models of the nonlinear analysis (docs/bifurcation.md): the classical gear with a
 * saturating tyre, the gear rolling on its spot with the regularised friction law, the nose-gear
 * benchmark and the Hopf normal form. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "field_internal.h"

static void name_states(shimmy_field *f, int n, const char *const *names)
{
    f->n = n;
    for (int i = 0; i < n; i++) {
        snprintf(f->namebuf[i], sizeof f->namebuf[i], "%s", names[i]);
        f->names[i] = f->namebuf[i];
    }
}

static void guess_zero(const shimmy_field *f, double *u)
{
    memset(u, 0, sizeof(double) * (size_t)f->n);
}

/* ---------------------------------------------------------------------------------------- */
/* Hopf normal form: x' = mu x - omega y + (a r^2 + b r^4) x, y' = omega x + mu y + (...) y   */

static int normal_form_rates(shimmy_field *f, const double *u, double *du, shimmy_error *err)
{
    (void)err;
    const shimmy_normal_form *p = &f->cfg.normal_form;
    double r2 = u[0] * u[0] + u[1] * u[1], g = p->mu + r2 * (p->cubic + p->quintic * r2);
    du[0] = g * u[0] - p->omega * u[1];
    du[1] = p->omega * u[0] + g * u[1];
    return SHIMMY_OK;
}

static int normal_form_jacobian(shimmy_field *f, const double *u, double *J, shimmy_error *err)
{
    (void)err;
    const shimmy_normal_form *p = &f->cfg.normal_form;
    double r2 = u[0] * u[0] + u[1] * u[1], g = p->mu + r2 * (p->cubic + p->quintic * r2);
    double dg = 2 * (p->cubic + 2 * p->quintic * r2); /* dg/dx = dg * x */
    J[0] = g + dg * u[0] * u[0];
    J[1] = -p->omega + dg * u[0] * u[1];
    J[2] = p->omega + dg * u[1] * u[0];
    J[3] = g + dg * u[1] * u[1];
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Nose gear (Thota, Krauskopf, Lowenberg 2009): u = (psi, psi_dot, delta, delta_dot, lambda) */

/* Side force and aligning torque of the tyre at deflection lambda. */
static void nosegear_tyre(const shimmy_nosegear *p, double lambda, double *Fy, double *Mz)
{
    double alpha = atan(lambda / p->relaxation_length);
    double T = atan(7 * tan(alpha));
    *Fy = 0.01 * T * cos(0.95 * T) * p->vertical_load; /* the benchmark's formula, as given */
    double ag = p->slip_angle_limit;
    *Mz = fabs(alpha) <= ag ? -p->vertical_load * p->aligning_coefficient * (ag / M_PI) *
                                  sin(M_PI * alpha / ag)
                            : 0.0;
}

static int nosegear_rates(shimmy_field *f, const double *u, double *du, shimmy_error *err)
{
    (void)err;
    const shimmy_nosegear *p = &f->cfg.nosegear;
    const double cphi = cos(p->rake), sphi = sin(p->rake), V = p->speed, Fz = p->vertical_load;
    const double e_eff = p->caster * cphi + (p->radius + p->caster * sphi) * tan(p->rake);
    double psi = u[0], psid = u[1], delta = u[2], deltad = u[3], lambda = u[4];
    double c = cos(psi * cphi), s = sin(psi * cphi), Fy, Mz;
    nosegear_tyre(p, lambda, &Fy, &Mz);
    du[0] = psid;
    du[1] = (-p->torsional_stiffness * psi - p->torsional_damping * psid - e_eff * Fy + Mz -
             p->tread_damping * cphi * psid / V + Fz * sphi * e_eff * s) /
            p->inertia_z;
    du[2] = deltad;
    du[3] = (-p->lateral_stiffness * delta - p->lateral_damping * deltad -
             Fy * c * p->strut_length * cphi * cos(delta) + Fz * e_eff * s) /
            p->inertia_x;
    du[4] = V * s + (e_eff - p->half_length) * psid * c * cphi -
            (V / p->relaxation_length) * lambda * c + p->strut_length * cos(delta) * deltad;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* The nose gear's and the normal form's keys are plain numbers of their section: the model
 * takes a value itself (AUTO changes a parameter at every collocation point), checked against
 * the key's range as shimmy_config_set would. */

static double *plain_slot(shimmy_field *f, const char *name)
{
    shimmy_nosegear *n = &f->cfg.nosegear;
    shimmy_normal_form *m = &f->cfg.normal_form;
    static const char *const ng[] = {"inertia_z", "inertia_x", "torsional_stiffness",
                                     "torsional_damping", "lateral_stiffness", "lateral_damping",
                                     "tread_damping", "aligning_coefficient", "relaxation_length",
                                     "slip_angle_limit_deg", "strut_length", "radius", "caster",
                                     "half_length", "rake_deg", "vertical_load", "speed"};
    double *ns[] = {&n->inertia_z, &n->inertia_x, &n->torsional_stiffness,
                    &n->torsional_damping, &n->lateral_stiffness, &n->lateral_damping,
                    &n->tread_damping, &n->aligning_coefficient, &n->relaxation_length,
                    &n->slip_angle_limit, &n->strut_length, &n->radius, &n->caster,
                    &n->half_length, &n->rake, &n->vertical_load, &n->speed};
    static const char *const nf[] = {"mu", "omega", "cubic", "quintic"};
    double *ms[] = {&m->mu, &m->omega, &m->cubic, &m->quintic};
    const char *key = strchr(name, '.') + 1;
    int nose = f->model == SHIMMY_FIELD_NOSEGEAR;
    for (int i = 0; i < (nose ? 17 : 4); i++)
        if (strcmp(key, nose ? ng[i] : nf[i]) == 0)
            return nose ? ns[i] : ms[i];
    return NULL;
}

static int plain_apply(shimmy_field *f, int k, double value, shimmy_error *err)
{
    const shimmy_param *p = shimmy_param_at(shimmy_param_find(f->pname[k]));
    double *slot = plain_slot(f, f->pname[k]);
    int low = p->min_excluded ? !(value > p->min) : !(value >= p->min);
    int high = p->max_excluded ? !(value < p->max) : !(value <= p->max);
    if (!slot || low || high)
        return shimmy_error_set(err, SHIMMY_EINVAL, "parameter %s = %g: expected a number from "
                                "%g%s to %g%s (%s)", f->pname[k], value, p->min,
                                p->min_excluded ? " (excluded)" : "", p->max,
                                p->max_excluded ? " (excluded)" : "", p->description);
    const shimmy_normal_form *m = &f->cfg.normal_form;
    double cubic = strcmp(p->key, "cubic") == 0 ? value : m->cubic;
    double quintic = strcmp(p->key, "quintic") == 0 ? value : m->quintic;
    if (f->model == SHIMMY_FIELD_NORMAL_FORM && cubic > 0 && !(quintic < 0))
        return shimmy_error_set(err, SHIMMY_EINVAL, "parameter %s = %g: cubic > 0 needs "
                                "quintic < 0 (the cycles would grow without bound)", f->pname[k],
                                value);
    *slot = p->type == SHIMMY_PARAM_DEGREES ? value * (M_PI / 180) : value;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Classical gear: z' = A(V) z with the elastic side force saturated                       */

/* The saturated deflection's excess over lambda, and its derivative. */
static double saturation(const shimmy_tyre *t, double lambda, double *slope)
{
    double Fs = t->side_force_limit, cl = t->cornering_stiffness / t->relaxation_length;
    if (!(Fs > 0)) { /* NaN: linear */
        *slope = 0;
        return 0;
    }
    double th = tanh(cl * lambda / Fs);
    *slope = -th * th; /* d(excess)/d(lambda) = sech^2 - 1 */
    return Fs / cl * th - lambda;
}

/* Column of the generalised accelerations that a unit of saturated-deflection excess adds
 * (constant for a model: made with it). */
static void saturation_column(shimmy_field *f)
{
    double *col = f->sat_col;
    const stab_model *sm = &f->sm;
    const shimmy_tyre *t = &sm->tyre;
    double cl = t->cornering_stiffness / t->relaxation_length;
    double dFy = cl, dMz = t->model == SHIMMY_TYRE_SCHLIPPE ? -t->aligning_stiffness /
                                                              t->relaxation_length
                                                            : 0.0;
    const double B[3][2] = {{0, 0}, {1, 0}, {sm->g.e, sm->g.cos_a}};
    for (int i = 0; i < sm->nq; i++) {
        col[i] = 0;
        for (int l = 0; l < sm->nq; l++) {
            int c = sm->coord[l];
            col[i] += sm->Minv[i][l] * (B[c][0] * dFy + B[c][1] * dMz);
        }
    }
}

static int classical_rebuild(shimmy_field *f, shimmy_error *err)
{
    int rc = stab_model_init(&f->sm, &f->cfg, err);
    if (rc)
        return rc;
    static const char *const q[3] = {"x", "y", "gamma"}, *const qd[3] = {"x_dot", "y_dot",
                                                                          "gamma_dot"};
    const char *names[SHIMMY_FIELD_MAX];
    for (int i = 0; i < f->sm.nq; i++) {
        names[i] = q[f->sm.coord[i]];
        names[f->sm.nq + i] = qd[f->sm.coord[i]];
    }
    names[2 * f->sm.nq] = "lambda";
    if (f->sm.ns == 2)
        names[2 * f->sm.nq + 1] = "phi";
    name_states(f, f->sm.n, names);
    stab_matrix(&f->sm, f->V, f->A);
    saturation_column(f);
    return SHIMMY_OK;
}

static int classical_apply(shimmy_field *f, int k, double value, shimmy_error *err)
{
    (void)k;
    if (!(value > 0))
        return shimmy_error_set(err, SHIMMY_EINVAL, "run.speed = %g: expected a speed > 0",
                                value);
    f->V = value;
    stab_matrix(&f->sm, f->V, f->A);
    return SHIMMY_OK;
}

static int classical_rates(shimmy_field *f, const double *u, double *du, shimmy_error *err)
{
    (void)err;
    const int n = f->n, nq = f->sm.nq;
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int j = 0; j < n; j++)
            s += f->A[i * n + j] * u[j];
        du[i] = s;
    }
    double slope, excess = saturation(&f->sm.tyre, u[2 * nq + STAB_LAMBDA], &slope);
    for (int i = 0; excess != 0 && i < nq; i++)
        du[nq + i] += f->sat_col[i] * excess;
    return SHIMMY_OK;
}

static int classical_jacobian(shimmy_field *f, const double *u, double *J, shimmy_error *err)
{
    (void)err;
    const int n = f->n, nq = f->sm.nq, il = 2 * nq + STAB_LAMBDA;
    memcpy(J, f->A, sizeof(double) * (size_t)(n * n));
    double slope;
    saturation(&f->sm.tyre, u[il], &slope);
    for (int i = 0; slope != 0 && i < nq; i++)
        J[(nq + i) * n + il] += f->sat_col[i] * slope;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Friction: the touchdown model's equations at constant V and N, u = (q, q_dot, beta_dot)   */

static int friction_rates(shimmy_field *f, const double *u, double *du, shimmy_error *err)
{
    double *x = f->view;
    memset(x, 0, sizeof(double) * (size_t)f->nview); /* beta and the energies do not act */
    x[0] = u[0], x[1] = u[1], x[2] = u[2];
    x[4] = u[3], x[5] = u[4], x[6] = u[5], x[7] = u[6];
    int rc = shimmy_sim_set_view(f->sim, 0, x, err);
    if (!rc)
        rc = shimmy_sim_rates(f->sim, f->view_rates, err);
    if (rc)
        return rc;
    const double *r = f->view_rates;
    du[0] = r[0], du[1] = r[1], du[2] = r[2];
    du[3] = r[4], du[4] = r[5], du[5] = r[6], du[6] = r[7];
    return SHIMMY_OK;
}

static int friction_apply(shimmy_field *f, int k, double value, shimmy_error *err)
{
    int speed = strcmp(f->pname[k], "run.speed") == 0;
    if (speed)
        f->V = value;
    else
        f->N = value;
    return shimmy_sim_set_input(f->sim, speed ? SHIMMY_INPUT_SPEED : SHIMMY_INPUT_NORMAL_LOAD,
                                value, err);
}

/* A key of [contact] or [gear] changed: the touchdown model is made again, at V and N. */
static int friction_rebuild(shimmy_field *f, shimmy_error *err)
{
    shimmy_sim_delete(f->sim);
    shimmy_model_delete(f->gear_model);
    f->sim = NULL;
    f->gear_model = NULL;
    int rc = shimmy_model_make(&f->cfg, &f->gear_model, err);
    if (!rc)
        rc = shimmy_sim_make(f->gear_model, &f->sim, err);
    if (!rc)
        rc = shimmy_sim_set_input(f->sim, SHIMMY_INPUT_SPEED, f->V, err);
    if (!rc)
        rc = shimmy_sim_set_input(f->sim, SHIMMY_INPUT_NORMAL_LOAD, f->N, err);
    return rc;
}

static void friction_guess(const shimmy_field *f, double *u)
{
    memset(u, 0, sizeof(double) * 7);
    u[6] = f->V / f->cfg.gear.R; /* rolling: slip w = V - R beta_dot near 0 */
}

static int friction_init(shimmy_field *f, shimmy_error *err)
{
    const shimmy_config *c = &f->cfg;
    if (c->contact.load == SHIMMY_LOAD_LANDING)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: [contact] load = landing: the friction "
                                "model rolls at a given load: expected another load kind",
                                c->source);
    if (c->contact.stick != SHIMMY_STICK_REGULARISED)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: [contact] stick = setvalued: "
                                "continuation needs a smooth field: expected stick = "
                                "regularised", c->source);
    int rc = shimmy_model_make(c, &f->gear_model, err);
    if (!rc)
        rc = shimmy_sim_make(f->gear_model, &f->sim, err);
    if (rc)
        return rc;
    f->nview = shimmy_sim_ode_count(f->sim);
    f->V = c->run.V;
    f->N = c->contact.spot.N;
    static const char *const names[7] = {"x", "y", "gamma", "x_dot", "y_dot", "gamma_dot",
                                         "beta_dot"};
    name_states(f, 7, names);
    /* the law turns within delta of zero slip: rates and beta_dot (times R) step well inside */
    double cap = 1e-2 * c->contact.spot.delta;
    for (int i = 3; i < 6; i++)
        f->fd_cap[i] = cap;
    f->fd_cap[5] = cap / fmax(c->gear.R, 1e-3);
    f->fd_cap[6] = cap / c->gear.R;
    f->rates = friction_rates;
    f->apply = friction_apply;
    f->rebuild = friction_rebuild;
    f->guess = friction_guess;
    /* the load is held at N: the load law's time does not enter */
    return shimmy_sim_set_input(f->sim, SHIMMY_INPUT_NORMAL_LOAD, f->N, err);
}

/* ---------------------------------------------------------------------------------------- */

int field_models_init(shimmy_field *f, shimmy_error *err)
{
    const shimmy_config *c = &f->cfg;
    f->guess = guess_zero;
    switch (f->model) {
    case SHIMMY_FIELD_NORMAL_FORM: {
        static const char *const names[2] = {"x", "y"};
        if (!c->has_normal_form)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: missing section [normal_form]: "
                                    "expected mu (and omega, cubic, quintic)", c->source);
        name_states(f, 2, names);
        f->rates = normal_form_rates;
        f->jacobian = normal_form_jacobian;
        f->apply = plain_apply;
        return SHIMMY_OK;
    }
    case SHIMMY_FIELD_NOSEGEAR: {
        static const char *const names[5] = {"psi", "psi_dot", "delta", "delta_dot", "lambda"};
        if (!c->has_nosegear)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: missing section [nosegear]: "
                                    "expected the nose gear's parameters", c->source);
        name_states(f, 5, names);
        f->rates = nosegear_rates;
        f->apply = plain_apply;
        return SHIMMY_OK;
    }
    case SHIMMY_FIELD_CLASSICAL:
        f->V = c->has_run ? c->run.V : c->tyre.speed_min;
        f->rates = classical_rates;
        f->jacobian = classical_jacobian;
        f->apply = classical_apply;
        f->rebuild = classical_rebuild;
        return classical_rebuild(f, err);
    default:
        if (!c->has_contact || !c->has_gear || !c->has_run)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: the friction model needs [contact], "
                                    "[gear] and [run]", c->source);
        return friction_init(f, err);
    }
}

int field_models_param_kind(const shimmy_field *f, const char *name)
{
    const char *dot = strchr(name, '.');
    size_t len = dot ? (size_t)(dot - name) : 0;
    switch (f->model) {
    case SHIMMY_FIELD_NORMAL_FORM:
        return len == 11 && strncmp(name, "normal_form", len) == 0 ? 1 : -1;
    case SHIMMY_FIELD_NOSEGEAR:
        return len == 8 && strncmp(name, "nosegear", len) == 0 ? 1 : -1;
    case SHIMMY_FIELD_CLASSICAL:
        if (strcmp(name, "run.speed") == 0)
            return 1;
        return (len == 4 && strncmp(name, "gear", 4) == 0) ||
                       (len == 4 && strncmp(name, "tyre", 4) == 0)
                   ? 0
                   : -1;
    default:
        if (strcmp(name, "run.speed") == 0 || strcmp(name, "contact.normal_load") == 0)
            return 1;
        return (len == 7 && strncmp(name, "contact", 7) == 0) ||
                       (len == 4 && strncmp(name, "gear", 4) == 0)
                   ? 0
                   : -1;
    }
}

void field_models_free(shimmy_field *f)
{
    shimmy_sim_delete(f->sim);
    shimmy_model_delete(f->gear_model);
    f->sim = NULL;
    f->gear_model = NULL;
}
