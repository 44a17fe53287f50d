/* The smooth vector fields of the nonlinear analysis (src/field.c, src/field_models.c) against
 * closed forms and independent computations:
 *  - normal_form: the rates against the formula written out here, the analytic Jacobian
 *    against central differences, the equilibrium 0 with eigenvalues mu +- i omega;
 *  - nosegear: u = 0 is a steady state at every speed; its Jacobian against the small-angle
 *    linearisation derived here by hand; the model is odd, f(-u) = -f(u); its eigenvalues
 *    against LAPACK's on the hand-written matrix;
 *  - classical (Somieski, RG-1): without a side-force limit the field is z' = A(V) z of the
 *    stability analysis (Jacobian bitwise, rates to round-off) at any speed, the cache
 *    following the speed; with one the correction is O(lambda^3) at small deflection and the
 *    saturated force F_s tanh(C_F lambda / (sigma F_s)) at large, checked through the gear's
 *    mass matrix (both M^-1 and M); Jacobian against differences; eigenvalues at 0 against
 *    stab_eigen; a generic key against a configuration made with it;
 *  - friction (RG-1): the steady state rolls at V/R with rates at round-off; its rates are
 *    those of the public Model-Exchange view, bit for bit, and do not depend on beta or on the
 *    speed's history; a [gear] key equals a configuration made with it; with the exact law,
 *    the Jacobian and eigenvalues at the steady state against fine central differences;
 *  - errors of shimmy_field_make and shimmy_field_rates (a refused value stays refused, the
 *    dimension does not change); model inference and names. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "random.h"
#include "shimmy.h"
#include "stability_internal.h"

enum { NMAX = SHIMMY_FIELD_MAX };

static unsigned long long rng = 0x5EED0F1E1DULL;

static double uniform(double lo, double hi)
{
    return lo + (hi - lo) * random_uniform(&rng);
}

static const char *source_dir(void)
{
    const char *d = getenv("SHIMMY_SOURCE_DIR");
    return d ? d : ".";
}

static int load_example(const char *file, int need, shimmy_config *cfg)
{
    char path[1024];
    shimmy_error err;
    snprintf(path, sizeof path, "%s/examples/%s", source_dir(), file);
    int rc = shimmy_config_load(path, need, cfg, &err);
    CHECK(rc == 0, "load %s: %s", path, err.message);
    return rc;
}

static int set(shimmy_config *cfg, const char *assignment)
{
    shimmy_error err;
    int rc = shimmy_config_set(cfg, assignment, &err);
    CHECK(rc == 0, "%s: %s", assignment, err.message);
    return rc;
}

static shimmy_field *make_field(const shimmy_config *cfg, int model, const char *p1,
                                const char *p2)
{
    shimmy_field *f = NULL;
    shimmy_error err;
    int rc = shimmy_field_make(cfg, model, p1, p2, &f, &err);
    CHECK(rc == 0 && f, "make the %s field (%s, %s): %s", shimmy_field_model_name(model), p1,
          p2 ? p2 : "-", err.message);
    return rc ? NULL : f;
}

static int rates(shimmy_field *f, const double *u, const double par[2], double *du)
{
    shimmy_error err;
    int rc = shimmy_field_rates(f, u, par, du, &err);
    CHECK(rc == 0, "rates at par (%g, %g): %s", par[0], par[1], err.message);
    return rc;
}

static int jacobian(shimmy_field *f, const double *u, const double par[2], double *J)
{
    shimmy_error err;
    int rc = shimmy_field_jacobian(f, u, par, J, &err);
    CHECK(rc == 0, "jacobian at par (%g, %g): %s", par[0], par[1], err.message);
    return rc;
}

/* Central differences of the field's rates, step h[j] in state j, row-major. */
static int differences(shimmy_field *f, const double *u, const double par[2], const double *h,
                       double *J)
{
    const int n = shimmy_field_dimension(f);
    double up[NMAX], fp[NMAX], fm[NMAX];
    memcpy(up, u, sizeof(double) * (size_t)n);
    for (int j = 0; j < n; j++) {
        up[j] = u[j] + h[j];
        if (rates(f, up, par, fp))
            return -1;
        up[j] = u[j] - h[j];
        if (rates(f, up, par, fm))
            return -1;
        up[j] = u[j];
        for (int i = 0; i < n; i++)
            J[i * n + j] = (fp[i] - fm[i]) / (2 * h[j]);
    }
    return 0;
}

static double frobenius(int m, const double *a)
{
    double s = 0;
    for (int i = 0; i < m; i++)
        s += a[i] * a[i];
    return sqrt(s);
}

static double max_diff(int m, const double *a, const double *b)
{
    double d = 0;
    for (int i = 0; i < m; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    return d;
}

/* Eigenvalues of the row-major n x n matrix a (copied) by LAPACK. */
static int lapack_eigen(int n, const double *a, double *wr, double *wi)
{
    double w[NMAX * NMAX];
    memcpy(w, a, sizeof(double) * (size_t)(n * n));
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, w, n, wr, wi, NULL, 1, NULL, 1);
    CHECK(info == 0, "LAPACKE_dgeev: info %d", (int)info);
    return info == 0 ? 0 : -1;
}

/* Largest distance of each eigenvalue of set 1 to its nearest (not yet taken) one in set 2,
 * relative to max(1, |lambda|). */
static double eigen_mismatch(int n, const double *re1, const double *im1, const double *re2,
                             const double *im2)
{
    int used[NMAX] = {0};
    double worst = 0;
    for (int i = 0; i < n; i++) {
        int best = -1;
        double bd = INFINITY;
        for (int j = 0; j < n; j++)
            if (!used[j] && hypot(re1[i] - re2[j], im1[i] - im2[j]) < bd) {
                bd = hypot(re1[i] - re2[j], im1[i] - im2[j]);
                best = j;
            }
        if (best < 0)
            return INFINITY;
        used[best] = 1;
        worst = fmax(worst, bd / fmax(1.0, hypot(re1[i], im1[i])));
    }
    return worst;
}

static int count_positive(int n, const double *re)
{
    int c = 0;
    for (int i = 0; i < n; i++)
        c += re[i] > 0;
    return c;
}

static void check_names(const shimmy_field *f, int n, const char *const *names, const char *what)
{
    CHECK(shimmy_field_dimension(f) == n, "%s: dimension %d, want %d", what,
          shimmy_field_dimension(f), n);
    for (int i = 0; i < n && i < shimmy_field_dimension(f); i++) {
        const char *s = shimmy_field_state_name(f, i);
        CHECK(s && strcmp(s, names[i]) == 0, "%s: state %d is '%s', want '%s'", what, i,
              s ? s : "(null)", names[i]);
    }
    CHECK(shimmy_field_state_name(f, -1) == NULL, "%s: state -1 has a name", what);
    CHECK(shimmy_field_state_name(f, n) == NULL, "%s: state %d has a name", what, n);
}

/* ---------------------------------------------------------------------------------------- */
/* Hopf normal form: x' = mu x - omega y + (a r^2 + b r^4) x, y' = omega x + mu y + (...) y   */

static shimmy_field *normal_form_field(double mu, double omega, double a, double b,
                                       shimmy_config *cfg)
{
    char text[256];
    snprintf(text, sizeof text, "[normal_form]\nmu = %.17g\nomega = %.17g\ncubic = %.17g\n"
             "quintic = %.17g\n", mu, omega, a, b);
    shimmy_error err;
    int rc = shimmy_config_load_string(text, "nf", SHIMMY_NEED_NORMAL_FORM, cfg, &err);
    CHECK(rc == 0, "load the normal form: %s", err.message);
    if (rc)
        return NULL;
    return make_field(cfg, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", "normal_form.cubic");
}

static void test_normal_form(void)
{
    const double mu = -0.35, omega = 2.5, a = 0.8, b = -0.6;
    shimmy_config cfg;
    shimmy_field *f = normal_form_field(mu, omega, a, b, &cfg);
    if (!f)
        return;
    static const char *const names[2] = {"x", "y"};
    check_names(f, 2, names, "normal_form");
    double par[2];
    shimmy_field_parameters(f, par);
    CHECK(par[0] == mu && par[1] == a, "normal_form parameters (%g, %g), want (%g, %g)", par[0],
          par[1], mu, a);

    /* rates against the formula, at the configuration's (mu, a) and at others */
    const double pars[3][2] = {{mu, a}, {0.4, -1.1}, {-0.05, 0.3}};
    for (int k = 0; k < 3; k++) {
        const double m = pars[k][0], c = pars[k][1];
        for (int t = 0; t < 6; t++) {
            double u[2] = {uniform(-1.5, 1.5), uniform(-1.5, 1.5)}, du[2];
            if (rates(f, u, pars[k], du))
                return;
            double r2 = u[0] * u[0] + u[1] * u[1], g = m + c * r2 + b * r2 * r2;
            double scale = (fabs(m) + fabs(c) * r2 + fabs(b) * r2 * r2 + omega) *
                           (fabs(u[0]) + fabs(u[1]));
            CHECK_NEAR(du[0], g * u[0] - omega * u[1], 1e-14 * scale, "normal_form x'");
            CHECK_NEAR(du[1], omega * u[0] + g * u[1], 1e-14 * scale, "normal_form y'");
        }
    }

    /* analytic Jacobian against central differences */
    for (int t = 0; t < 6; t++) {
        const double *p = pars[t % 3];
        double u[2] = {uniform(-1.2, 1.2), uniform(-1.2, 1.2)}, J[4], D[4];
        double h[2] = {1e-5 * fmax(1, fabs(u[0])), 1e-5 * fmax(1, fabs(u[1]))};
        if (jacobian(f, u, p, J) || differences(f, u, p, h, D))
            return;
        double d = max_diff(4, J, D), nrm = frobenius(4, D);
        CHECK(d <= 1e-7 * nrm, "normal_form Jacobian at (%g, %g): differs from central "
              "differences by %g (norm %g)", u[0], u[1], d, nrm);
    }

    /* the steady state 0, eigenvalues mu +- i omega */
    for (int k = 0; k < 3; k++) {
        double u[2] = {0.3, -0.2}, re[2], im[2];
        shimmy_error err;
        int rc = shimmy_field_equilibrium(f, pars[k], u, &err);
        CHECK(rc == 0, "normal_form equilibrium at mu = %g: %s", pars[k][0], err.message);
        CHECK(fabs(u[0]) <= 1e-15 && fabs(u[1]) <= 1e-15, "normal_form equilibrium (%g, %g), "
              "want 0", u[0], u[1]);
        rc = shimmy_field_eigen(f, u, pars[k], re, im, &err);
        CHECK(rc == 0, "normal_form eigen: %s", err.message);
        if (rc)
            continue;
        CHECK_NEAR(re[0], pars[k][0], 1e-12, "normal_form Re lambda_1");
        CHECK_NEAR(re[1], pars[k][0], 1e-12, "normal_form Re lambda_2");
        CHECK_NEAR(im[0], omega, 1e-12, "normal_form Im lambda_1 (sorted: + first)");
        CHECK_NEAR(im[1], -omega, 1e-12, "normal_form Im lambda_2");
    }
    shimmy_field_delete(f);
}

/* ---------------------------------------------------------------------------------------- */
/* Nose gear: the small-angle linearisation about u = 0, by hand.
 *   cos(psi cos phi) ~ 1, sin(psi cos phi) ~ psi cos phi, cos(delta) ~ 1;
 *   alpha = atan(lambda/sigma) ~ lambda/sigma; T = atan(7 tan alpha) ~ 7 alpha;
 *   F_y = 0.01 T cos(0.95 T) F_z ~ 0.07 F_z lambda/sigma;
 *   M_z = -F_z c_Ma (alpha_g/pi) sin(pi alpha/alpha_g) ~ -F_z c_Ma lambda/sigma.
 * With e_eff = e cos phi + (R + e sin phi) tan phi:
 *   I_z psi''   = -k_psi psi - c_psi psi' - e_eff F_y + M_z - kappa cos(phi) psi'/V
 *                 + F_z sin(phi) e_eff psi cos(phi)
 *   I_x delta'' = -k_d delta - c_d delta' - F_y L cos(phi) + F_z e_eff psi cos(phi)
 *   lambda'     = V psi cos(phi) + (e_eff - a) cos(phi) psi' - (V/sigma) lambda + L delta'  */

static void nosegear_linear(const shimmy_nosegear *p, double V, double A[25])
{
    const double cphi = cos(p->rake), sphi = sin(p->rake), Fz = p->vertical_load;
    const double sg = p->relaxation_length;
    const double ee = p->caster * cphi + (p->radius + p->caster * sphi) * tan(p->rake);
    const double dFy = 0.01 * 7 * Fz / sg, dMz = -Fz * p->aligning_coefficient / sg;
    memset(A, 0, sizeof(double) * 25);
    A[0 * 5 + 1] = 1;
    A[1 * 5 + 0] = (-p->torsional_stiffness + Fz * sphi * ee * cphi) / p->inertia_z;
    A[1 * 5 + 1] = (-p->torsional_damping - p->tread_damping * cphi / V) / p->inertia_z;
    A[1 * 5 + 4] = (-ee * dFy + dMz) / p->inertia_z;
    A[2 * 5 + 3] = 1;
    A[3 * 5 + 0] = Fz * ee * cphi / p->inertia_x;
    A[3 * 5 + 2] = -p->lateral_stiffness / p->inertia_x;
    A[3 * 5 + 3] = -p->lateral_damping / p->inertia_x;
    A[3 * 5 + 4] = -dFy * p->strut_length * cphi / p->inertia_x;
    A[4 * 5 + 0] = V * cphi;
    A[4 * 5 + 1] = (ee - p->half_length) * cphi;
    A[4 * 5 + 3] = p->strut_length;
    A[4 * 5 + 4] = -V / sg;
}

static void test_nosegear(void)
{
    shimmy_config cfg;
    if (load_example("nosegear.ini", SHIMMY_NEED_NOSEGEAR, &cfg))
        return;
    shimmy_field *f = make_field(&cfg, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", NULL);
    if (!f)
        return;
    static const char *const names[5] = {"psi", "psi_dot", "delta", "delta_dot", "lambda"};
    check_names(f, 5, names, "nosegear");
    double par[2];
    shimmy_field_parameters(f, par);
    CHECK(par[0] == cfg.nosegear.speed && par[1] == 0, "nosegear parameters (%g, %g), want "
          "(%g, 0)", par[0], par[1], cfg.nosegear.speed);

    const double zero[5] = {0};
    const double speeds[] = {0.5, 1, 10, 30, 50, 90};
    for (size_t k = 0; k < sizeof speeds / sizeof *speeds; k++) {
        const double p[2] = {speeds[k], 0};
        double du[5], u[5], A[25], J[25], D[25];
        if (rates(f, zero, p, du))
            return;
        for (int i = 0; i < 5; i++)
            CHECK(du[i] == 0, "nosegear at V = %g: rate of %s at u = 0 is %g", speeds[k],
                  names[i], du[i]);
        shimmy_error err;
        int rc = shimmy_field_equilibrium(f, p, u, &err);
        CHECK(rc == 0, "nosegear equilibrium at V = %g: %s", speeds[k], err.message);
        for (int i = 0; !rc && i < 5; i++)
            CHECK(u[i] == 0, "nosegear equilibrium at V = %g: %s = %g", speeds[k], names[i],
                  u[i]);
        /* the field's Jacobian and differences of its rates against the hand linearisation */
        nosegear_linear(&cfg.nosegear, speeds[k], A);
        const double h[5] = {1e-7, 1e-7, 1e-7, 1e-7, 1e-7};
        if (jacobian(f, zero, p, J) || differences(f, zero, p, h, D))
            return;
        double nrm = frobenius(25, A), dj = max_diff(25, J, A), dd = max_diff(25, D, A);
        CHECK(dj <= 1e-5 * nrm, "nosegear at V = %g: shimmy_field_jacobian differs from the "
              "linearisation by %g (norm %g)", speeds[k], dj, nrm);
        CHECK(dd <= 1e-5 * nrm, "nosegear at V = %g: differences of the rates differ from the "
              "linearisation by %g (norm %g)", speeds[k], dd, nrm);
        if (dd > 1e-5 * nrm)
            for (int i = 0; i < 25; i++)
                if (fabs(D[i] - A[i]) > 1e-5 * nrm)
                    fprintf(stderr, "  entry (%d, %d): field %.10g, by hand %.10g\n", i / 5,
                            i % 5, D[i], A[i]);
    }

    /* the model is odd */
    for (int t = 0; t < 20; t++) {
        const double p[2] = {uniform(1, 100), 0};
        double u[5] = {uniform(-0.3, 0.3), uniform(-3, 3), uniform(-0.02, 0.02),
                       uniform(-0.3, 0.3), uniform(-0.08, 0.08)};
        double mu[5], fu[5], fm[5];
        for (int i = 0; i < 5; i++)
            mu[i] = -u[i];
        if (rates(f, u, p, fu) || rates(f, mu, p, fm))
            return;
        for (int i = 0; i < 5; i++)
            CHECK(fabs(fm[i] + fu[i]) <= 1e-13 * fabs(fu[i]), "nosegear at V = %g: f(-u)_%s = "
                  "%.17g, -f(u) = %.17g", p[0], names[i], fm[i], -fu[i]);
    }

    /* eigenvalues at the steady state against LAPACK on the hand-written matrix */
    const double eig_speeds[2] = {1, 30};
    for (int k = 0; k < 2; k++) {
        const double p[2] = {eig_speeds[k], 0};
        double re[5], im[5], wr[5], wi[5], A[25];
        shimmy_error err;
        int rc = shimmy_field_eigen(f, zero, p, re, im, &err);
        CHECK(rc == 0, "nosegear eigen at V = %g: %s", p[0], err.message);
        nosegear_linear(&cfg.nosegear, p[0], A);
        if (rc || lapack_eigen(5, A, wr, wi))
            continue;
        double mis = eigen_mismatch(5, wr, wi, re, im);
        CHECK(mis <= 1e-6, "nosegear at V = %g: eigenvalues differ from the hand-linearised "
              "ones by %g (relative)", p[0], mis);
        double mine = -INFINITY, theirs = -INFINITY;
        for (int i = 0; i < 5; i++) {
            mine = fmax(mine, wr[i]);
            theirs = fmax(theirs, re[i]);
        }
        printf("nosegear V = %g: largest real part %.6g (field) %.6g (by hand), %d unstable\n",
               p[0], theirs, mine, count_positive(5, wr));
        CHECK(count_positive(5, re) == count_positive(5, wr), "nosegear at V = %g: %d unstable "
              "eigenvalues, by hand %d", p[0], count_positive(5, re), count_positive(5, wr));
        CHECK(fabs(mine) > 1e-3 && (mine > 0) == (theirs > 0), "nosegear at V = %g: largest "
              "real part %g, by hand %g: the stability character differs or is marginal", p[0],
              theirs, mine);
        for (int i = 1; i < 5; i++)
            CHECK(re[i] <= re[i - 1], "nosegear eigen at V = %g not sorted by real part", p[0]);
    }
    shimmy_field_delete(f);
}

/* ---------------------------------------------------------------------------------------- */
/* Classical gear                                                                            */

/* A random state of the classical model with lambda given. */
static void classical_state(int n, int nq, double lambda, double *z)
{
    for (int i = 0; i < n; i++)
        z[i] = (i < nq ? 1e-2 : 1e-1) * uniform(-1, 1);
    z[2 * nq + STAB_LAMBDA] = lambda;
}

/* A z, with the sum of |A_ij z_j| of each row for a round-off scale. */
static void matvec(int n, const double *A, const double *z, double *out, double *scale)
{
    for (int i = 0; i < n; i++) {
        double s = 0, a = 0;
        for (int j = 0; j < n; j++) {
            s += A[i * n + j] * z[j];
            a += fabs(A[i * n + j] * z[j]);
        }
        out[i] = s;
        scale[i] = a;
    }
}

/* Rates of the field at par against A(V) z of sm, at a few random states. */
static void check_linear_rates(shimmy_field *f, const stab_model *sm, const double par[2],
                               double V, const char *what)
{
    const int n = sm->n;
    double A[NMAX * NMAX], J[NMAX * NMAX], z[NMAX], du[NMAX], az[NMAX], sc[NMAX];
    stab_matrix(sm, V, A);
    for (int t = 0; t < 3; t++) {
        classical_state(n, sm->nq, 1e-2 * uniform(-1, 1), z);
        if (rates(f, z, par, du) || jacobian(f, z, par, J))
            return;
        CHECK(memcmp(J, A, sizeof(double) * (size_t)(n * n)) == 0, "%s at V = %g: the "
              "Jacobian is not A(V)", what, V);
        matvec(n, A, z, az, sc);
        for (int i = 0; i < n; i++)
            CHECK(fabs(du[i] - az[i]) <= 1e-14 * sc[i], "%s at V = %g: rate %d = %.17g, "
                  "(A z) = %.17g", what, V, i, du[i], az[i]);
    }
}

/* The correction that the saturated deflection adds to the generalised accelerations, from
 * the gear's M^-1 and B = {{0, 0}, {1, 0}, {e, cos alpha}} acting on (dF_y, dM_z). */
static void saturation_correction(const stab_model *sm, double lambda, double corr[3],
                                  double *dFy, double *dMz)
{
    const shimmy_tyre *t = &sm->tyre;
    const double Fs = t->side_force_limit, cl = t->cornering_stiffness / t->relaxation_length;
    const double lambda_s = Fs / cl * tanh(cl * lambda / Fs); /* saturated deflection */
    *dFy = Fs * tanh(cl * lambda / Fs) - cl * lambda;
    /* von Schlippe's M_z = -C_M lambda / sigma of the same (saturated) deflection */
    *dMz = -t->aligning_stiffness / t->relaxation_length * (lambda_s - lambda);
    const double B[3][2] = {{0, 0}, {1, 0}, {sm->g.e, sm->g.cos_a}};
    for (int i = 0; i < sm->nq; i++) {
        corr[i] = 0;
        for (int l = 0; l < sm->nq; l++) {
            int c = sm->coord[l];
            corr[i] += sm->Minv[i][l] * (B[c][0] * *dFy + B[c][1] * *dMz);
        }
    }
}

static void test_classical_case(shimmy_config *cfg, const char *what)
{
    shimmy_error err;
    stab_model sm;
    int rc = stab_model_init(&sm, cfg, &err);
    CHECK(rc == 0, "%s: stab_model_init: %s", what, err.message);
    if (rc)
        return;
    const int n = sm.n, nq = sm.nq, il = 2 * nq + STAB_LAMBDA;
    CHECK(isnan(cfg->tyre.side_force_limit), "%s: side_force_limit %g by default, want NaN",
          what, cfg->tyre.side_force_limit);

    /* ---- linear: the field is A(V) z ---- */
    shimmy_field *f = make_field(cfg, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
    if (!f)
        return;
    CHECK(shimmy_field_dimension(f) == n, "%s: dimension %d, want %d", what,
          shimmy_field_dimension(f), n);
    const char *ln = shimmy_field_state_name(f, il);
    CHECK(ln && strcmp(ln, "lambda") == 0, "%s: state %d is '%s', want lambda", what, il,
          ln ? ln : "(null)");
    double par[2];
    shimmy_field_parameters(f, par);
    double want_V = cfg->has_run ? cfg->run.V : cfg->tyre.speed_min;
    CHECK(par[0] == want_V && par[1] == 0, "%s: parameters (%g, %g), want (%g, 0)", what,
          par[0], par[1], want_V);
    /* the speed is native: each call at another speed follows it, and back again */
    const double speeds[] = {par[0], 5, 42.5, 120, 5, par[0]};
    for (size_t k = 0; k < sizeof speeds / sizeof *speeds; k++) {
        const double p[2] = {speeds[k], 0};
        check_linear_rates(f, &sm, p, speeds[k], what);
    }

    /* a generic key: rates at c equal those of a field made with c set */
    double cg = NAN;
    rc = shimmy_config_get_number(cfg, "gear.c_gamma", &cg, &err);
    CHECK(rc == 0 && cg > 0, "%s: gear.c_gamma: %s", what, err.message);
    shimmy_field *fg = make_field(cfg, SHIMMY_FIELD_CLASSICAL, "gear.c_gamma", NULL);
    shimmy_field *fgv = make_field(cfg, SHIMMY_FIELD_CLASSICAL, "gear.c_gamma", "run.speed");
    shimmy_config cfg_c = *cfg;
    const double c_new = 1.37 * cg;
    rc = shimmy_config_set_number(&cfg_c, "gear.c_gamma", c_new, &err);
    CHECK(rc == 0, "%s: set gear.c_gamma: %s", what, err.message);
    shimmy_field *fc = rc ? NULL : make_field(&cfg_c, SHIMMY_FIELD_CLASSICAL, "gear.c_gamma", NULL);
    shimmy_field *fcv = rc ? NULL : make_field(&cfg_c, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
    if (fg && fgv && fc && fcv) {
        double z[NMAX], d0[NMAX], d1[NMAX], d2[NMAX], d3[NMAX], J1[NMAX * NMAX], J2[NMAX * NMAX];
        classical_state(n, nq, 3e-3, z);
        const double p0[2] = {cg, 0}, p1[2] = {c_new, 0};
        if (!rates(fg, z, p0, d0) && !rates(fg, z, p1, d1) && !rates(fc, z, p1, d2) &&
            !jacobian(fg, z, p1, J1) && !jacobian(fc, z, p1, J2)) {
            CHECK(memcmp(d1, d2, sizeof(double) * (size_t)n) == 0, "%s: rates at gear.c_gamma "
                  "= %g differ from a field made with it", what, c_new);
            CHECK(memcmp(J1, J2, sizeof(double) * (size_t)(n * n)) == 0, "%s: Jacobian at "
                  "gear.c_gamma = %g differs from a field made with it", what, c_new);
            CHECK(memcmp(d0, d1, sizeof(double) * (size_t)n) != 0, "%s: gear.c_gamma has no "
                  "effect on the rates", what);
            if (!rates(fg, z, p0, d3))
                CHECK(memcmp(d0, d3, sizeof(double) * (size_t)n) == 0, "%s: rates at "
                      "gear.c_gamma = %g again differ from the first ones", what, cg);
        }
        /* generic and native together: the rebuild keeps the speed */
        const double V2 = 33.3, pv[2] = {c_new, V2}, pc[2] = {V2, 0};
        if (!rates(fgv, z, pv, d1) && !rates(fcv, z, pc, d2))
            CHECK(memcmp(d1, d2, sizeof(double) * (size_t)n) == 0, "%s: rates at (gear.c_gamma "
                  "= %g, V = %g) differ from a field made with that c_gamma", what, c_new, V2);
        const double pv2[2] = {c_new, 61.0}, pc2[2] = {61.0, 0};
        if (!rates(fgv, z, pv2, d1) && !rates(fcv, z, pc2, d2))
            CHECK(memcmp(d1, d2, sizeof(double) * (size_t)n) == 0, "%s: rates at V = 61 with "
                  "c_gamma fixed differ", what);
    }
    shimmy_field_delete(fg);
    shimmy_field_delete(fgv);
    shimmy_field_delete(fc);
    shimmy_field_delete(fcv);
    shimmy_field_delete(f);

    /* ---- with a side-force limit ---- */
    shimmy_config cs = *cfg;
    if (set(&cs, "tyre.side_force_limit=20000"))
        return;
    stab_model ss;
    rc = stab_model_init(&ss, &cs, &err);
    CHECK(rc == 0, "%s saturated: stab_model_init: %s", what, err.message);
    shimmy_field *fs = rc ? NULL : make_field(&cs, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
    if (!fs)
        return;
    const double Fs = 20000, cl = cs.tyre.cornering_stiffness / cs.tyre.relaxation_length;
    const double lam_s = Fs / cl; /* where the saturation sets in */
    const double V = 30, p[2] = {V, 0};
    double A[NMAX * NMAX];
    stab_matrix(&ss, V, A);

    /* small deflection: the excess is O(lambda^3) */
    double z[NMAX], du[NMAX], az[NMAX], sc[NMAX], dev[2];
    classical_state(n, nq, 0, z);
    for (int h = 0; h < 2; h++) {
        z[il] = 0.08 * lam_s / (1 << h);
        if (rates(fs, z, p, du))
            return;
        matvec(n, A, z, az, sc);
        dev[h] = 0;
        for (int i = 0; i < n; i++)
            dev[h] = fmax(dev[h], fabs(du[i] - az[i]));
    }
    double ratio = dev[0] / dev[1];
    printf("%s: saturated minus linear rates %.3g at lambda = %.3g m, %.3g at half: ratio %.4g\n",
           what, dev[0], 0.08 * lam_s, dev[1], ratio);
    CHECK(ratio > 6 && ratio < 10, "%s: halving lambda scales the saturation's excess by "
          "%g, want ~8 (cubic)", what, ratio);

    /* any deflection, large ones saturated: the excess through M^-1 B, and through M */
    const double lams[] = {0.08, 0.5, 2, 5, 20, -3};
    for (size_t k = 0; k < sizeof lams / sizeof *lams; k++) {
        double lambda = lams[k] * lam_s, corr[3], dFy, dMz;
        classical_state(n, nq, lambda, z);
        if (rates(fs, z, p, du))
            return;
        matvec(n, A, z, az, sc);
        saturation_correction(&ss, lambda, corr, &dFy, &dMz);
        for (int i = 0; i < n; i++) {
            int qd = i >= nq && i < 2 * nq;
            double want = az[i] + (qd ? corr[i - nq] : 0);
            double tol = 1e-13 * sc[i] + (qd ? 1e-10 * fabs(corr[i - nq]) : 0);
            CHECK(fabs(du[i] - want) <= tol, "%s: lambda = %g lambda_s: rate %d = %.17g, A z + "
                  "M^-1 B dF = %.17g (A z %.17g)", what, lams[k], i, du[i], want, az[i]);
        }
        if (nq == 3) {
            /* generalised force of the excess: Q = M (du - A z) over the q_dot rows */
            double Q[3];
            for (int i = 0; i < 3; i++) {
                Q[i] = 0;
                for (int l = 0; l < 3; l++)
                    Q[i] += ss.M[ss.coord[i]][ss.coord[l]] * (du[nq + l] - az[nq + l]);
            }
            double tol = 1e-8 * (fabs(dFy) + fabs(dMz)) + 1e-12 * cl * fabs(lambda);
            CHECK_NEAR(Q[0], 0, tol, "excess generalised force on x");
            CHECK_NEAR(Q[1], dFy, tol, "excess side force (Q_y)");
            CHECK_NEAR((Q[2] - ss.g.e * Q[1]) / ss.g.cos_a, dMz, tol / ss.g.cos_a,
                       "excess aligning torque ((Q_gamma - e Q_y)/cos alpha)");
            double Fy = cl * lambda + Q[1]; /* the elastic side force */
            CHECK(fabs(Fy) <= Fs * (1 + 1e-12), "%s: elastic side force %g beyond F_s", what,
                  Fy);
            if (fabs(lams[k]) >= 5)
                CHECK(fabs(Fy) >= Fs * (1 - 1e-3), "%s: elastic side force %g at lambda = %g "
                      "lambda_s: not saturated at F_s", what, Fy, lams[k]);
        }
    }

    /* analytic Jacobian against central differences, in and out of the saturation */
    const double jl[] = {0, 0.3, 1, 3, -1.7};
    for (size_t k = 0; k < sizeof jl / sizeof *jl; k++) {
        double J[NMAX * NMAX], D[NMAX * NMAX], h[NMAX];
        classical_state(n, nq, jl[k] * lam_s, z);
        for (int j = 0; j < n; j++)
            h[j] = j == il ? 1e-4 * lam_s : 1e-6;
        if (jacobian(fs, z, p, J) || differences(fs, z, p, h, D))
            return;
        double d = max_diff(n * n, J, D), nrm = frobenius(n * n, D);
        CHECK(d <= 1e-6 * nrm, "%s: Jacobian at lambda = %g lambda_s differs from central "
              "differences by %g (norm %g)", what, jl[k], d, nrm);
        if (jl[k] != 0)
            CHECK(memcmp(J, A, sizeof(double) * (size_t)(n * n)) != 0, "%s: the saturated "
                  "Jacobian at lambda = %g lambda_s is A(V)", what, jl[k]);
    }

    /* the steady state 0 and its eigenvalues: those of the stability analysis */
    const double eig_speeds[] = {V, 80};
    for (int k = 0; k < 2; k++) {
        const double pe[2] = {eig_speeds[k], 0};
        double u[NMAX], re[NMAX], im[NMAX], wr[NMAX], wi[NMAX];
        int mode[NMAX];
        for (int i = 0; i < n; i++)
            u[i] = 1;
        rc = shimmy_field_equilibrium(fs, pe, u, &err);
        CHECK(rc == 0, "%s: equilibrium at V = %g: %s", what, pe[0], err.message);
        if (rc)
            continue;
        for (int i = 0; i < n; i++)
            CHECK(u[i] == 0, "%s: equilibrium state %d = %g, want 0", what, i, u[i]);
        rc = shimmy_field_eigen(fs, u, pe, re, im, &err);
        CHECK(rc == 0, "%s: eigen at V = %g: %s", what, pe[0], err.message);
        int rs = stab_eigen(&ss, pe[0], wr, wi, mode, &err);
        CHECK(rs == 0, "%s: stab_eigen: %s", what, err.message);
        if (rc || rs)
            continue;
        /* sort stab_eigen's by decreasing real part, then imaginary part */
        for (int i = 1; i < n; i++)
            for (int j = i; j > 0 && (wr[j] > wr[j - 1] || (wr[j] == wr[j - 1] &&
                                                            wi[j] > wi[j - 1])); j--) {
                double t = wr[j];
                wr[j] = wr[j - 1];
                wr[j - 1] = t;
                t = wi[j];
                wi[j] = wi[j - 1];
                wi[j - 1] = t;
            }
        for (int i = 0; i < n; i++) {
            double s = fmax(1, hypot(wr[i], wi[i]));
            CHECK(fabs(re[i] - wr[i]) <= 1e-9 * s && fabs(im[i] - wi[i]) <= 1e-9 * s,
                  "%s at V = %g: eigenvalue %d %.12g%+.12gi, stab_eigen %.12g%+.12gi", what,
                  pe[0], i, re[i], im[i], wr[i], wi[i]);
        }
    }
    shimmy_field_delete(fs);
}

static void test_classical(void)
{
    shimmy_config cfg;
    if (!load_example("somieski.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &cfg)) {
        shimmy_field *f = make_field(&cfg, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
        if (f) {
            static const char *const names[3] = {"gamma", "gamma_dot", "lambda"};
            check_names(f, 3, names, "somieski");
            shimmy_field_delete(f);
        }
        test_classical_case(&cfg, "somieski");
    }
    if (!load_example("rg1.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &cfg)) {
        shimmy_field *f = make_field(&cfg, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
        if (f) {
            static const char *const names[7] = {"x",     "y",         "gamma", "x_dot",
                                                 "y_dot", "gamma_dot", "lambda"};
            check_names(f, 7, names, "rg1 classical");
            shimmy_field_delete(f);
        }
        test_classical_case(&cfg, "rg1 classical");
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Friction: RG-1 rolling on its spot                                                         */

/* Rates of the public Model-Exchange view at the field's state u (beta given). */
static int view_rates(shimmy_sim *sim, double V, double N, const double *u, double beta,
                      double *r7)
{
    shimmy_error err;
    double x[32] = {0}, xd[32];
    int nx = shimmy_sim_ode_count(sim);
    CHECK(nx == 11, "friction view: %d entries, want 11", nx);
    if (nx != 11)
        return -1;
    x[0] = u[0], x[1] = u[1], x[2] = u[2], x[3] = beta;
    x[4] = u[3], x[5] = u[4], x[6] = u[5], x[7] = u[6];
    int rc = shimmy_sim_set_input(sim, SHIMMY_INPUT_SPEED, V, &err);
    if (!rc)
        rc = shimmy_sim_set_input(sim, SHIMMY_INPUT_NORMAL_LOAD, N, &err);
    if (!rc)
        rc = shimmy_sim_set_view(sim, 0, x, &err);
    if (!rc)
        rc = shimmy_sim_rates(sim, xd, &err);
    CHECK(rc == 0, "friction view rates: %s", err.message);
    if (rc)
        return rc;
    static const int idx[7] = {0, 1, 2, 4, 5, 6, 7};
    for (int i = 0; i < 7; i++)
        r7[i] = xd[idx[i]];
    return 0;
}

/* The friction field's Jacobian at its steady state against central differences whose
 * steps stay well inside the law's regularisation (slip speeds of 1e-3 delta), themselves
 * checked against steps a quarter as long; and the eigenvalues of the two. */
static void friction_jacobian_check(const shimmy_config *cfg, double V, double N)
{
    static const char *const names[7] = {"x",     "y",         "gamma",   "x_dot",
                                         "y_dot", "gamma_dot", "beta_dot"};
    shimmy_field *f = make_field(cfg, SHIMMY_FIELD_FRICTION, "run.speed", "contact.normal_load");
    if (!f)
        return;
    const double p[2] = {V, N}, delta = cfg->contact.spot.delta, R = cfg->gear.R;
    double u[7], du[7], J[49], D[49], D4[49], h[7], h4[7];
    shimmy_error err;
    int rc = shimmy_field_equilibrium(f, p, u, &err);
    CHECK(rc == 0, "friction (exact law) equilibrium: %s", err.message);
    if (rc || rates(f, u, p, du)) {
        shimmy_field_delete(f);
        return;
    }
    const double sc_acc = N / cfg->gear.m, sc_spin = N * R / cfg->gear.Jy0;
    const double scale[7] = {V, V, V, sc_acc, sc_acc, sc_acc, sc_spin};
    for (int i = 0; i < 7; i++)
        CHECK(fabs(du[i]) <= 1e-9 * scale[i], "friction (exact law) steady state: rate of %s = "
              "%g (scale %g)", names[i], du[i], scale[i]);
    for (int j = 0; j < 7; j++) {
        h[j] = j < 3 ? 1e-9 : j < 6 ? 1e-3 * delta : 1e-3 * delta / R;
        h4[j] = h[j] / 4;
    }
    if (!jacobian(f, u, p, J) && !differences(f, u, p, h, D) && !differences(f, u, p, h4, D4)) {
        double nrm = frobenius(49, D), self = max_diff(49, D, D4), d = max_diff(49, J, D);
        CHECK(self <= 1e-6 * nrm, "friction (exact law): the reference differences are not "
              "converged (%g, norm %g)", self, nrm);
        CHECK(d <= 1e-4 * nrm, "friction (exact law): shimmy_field_jacobian at the steady state "
              "differs from fine central differences by %g (norm %g, relative %.3g)", d, nrm,
              d / nrm);
        for (int i = 0; i < 49; i++)
            if (fabs(J[i] - D[i]) > 1e-4 * nrm)
                fprintf(stderr, "  d(%s rate)/d(%s): field %.10g, fine differences %.10g\n",
                        names[i / 7], names[i % 7], J[i], D[i]);
        double re[7], im[7], wr[7], wi[7];
        rc = shimmy_field_eigen(f, u, p, re, im, &err);
        CHECK(rc == 0, "friction eigen: %s", err.message);
        if (!rc && !lapack_eigen(7, D, wr, wi)) {
            double mis = eigen_mismatch(7, wr, wi, re, im);
            CHECK(mis <= 1e-4, "friction (exact law): eigenvalues at the steady state differ "
                  "from those of fine differences by %.3g (relative)", mis);
            for (int i = 0; mis > 1e-4 && i < 7; i++)
                fprintf(stderr, "  field %.8g%+.8gi   fine differences %.8g%+.8gi\n", re[i],
                        im[i], wr[i], wi[i]);
        }
    }
    shimmy_field_delete(f);
}

static void test_friction(void)
{
    shimmy_config cfg;
    shimmy_error err;
    int rc = shimmy_config_rg1(&cfg, &err);
    CHECK(rc == 0, "rg1: %s", err.message);
    if (rc)
        return;
    shimmy_field *f = make_field(&cfg, SHIMMY_FIELD_FRICTION, "run.speed", "contact.normal_load");
    if (!f)
        return;
    static const char *const names[7] = {"x",     "y",         "gamma",   "x_dot",
                                         "y_dot", "gamma_dot", "beta_dot"};
    check_names(f, 7, names, "friction");
    double par[2];
    shimmy_field_parameters(f, par);
    const double V = 70, N = cfg.contact.spot.N;
    CHECK(par[0] == cfg.run.V && par[1] == N, "friction parameters (%g, %g), want (%g, %g)",
          par[0], par[1], cfg.run.V, N);
    CHECK(cfg.run.V == V, "rg1 speed %g, want 70", cfg.run.V);

    const double p[2] = {V, N};
    double u[7], du[7];
    rc = shimmy_field_equilibrium(f, p, u, &err);
    CHECK(rc == 0, "friction equilibrium at V = %g, N = %g: %s", V, N, err.message);
    if (rc || rates(f, u, p, du)) {
        shimmy_field_delete(f);
        return;
    }
    const double sc_acc = N / cfg.gear.m, sc_spin = N * cfg.gear.R / cfg.gear.Jy0;
    const double scale[7] = {V, V, V, sc_acc, sc_acc, sc_acc, sc_spin};
    printf("friction steady state at V = %g: x %.6g y %.6g gamma %.6g beta_dot %.9g (V/R %.9g)\n",
           V, u[0], u[1], u[2], u[6], V / cfg.gear.R);
    for (int i = 0; i < 7; i++)
        CHECK(fabs(du[i]) <= 1e-9 * scale[i], "friction steady state: rate of %s = %g (scale %g)",
              names[i], du[i], scale[i]);
    CHECK_NEAR(u[6], V / cfg.gear.R, 1e-3 * V / cfg.gear.R, "friction: beta_dot against V/R");
    for (int i = 3; i < 6; i++)
        CHECK(fabs(u[i]) <= 1e-9, "friction steady state: %s = %g, want ~0", names[i], u[i]);

    /* the rates are those of the public view, bit for bit, and beta does not enter */
    shimmy_model *model = NULL;
    shimmy_sim *sim = NULL;
    rc = shimmy_model_make(&cfg, &model, &err);
    if (!rc)
        rc = shimmy_sim_make(model, &sim, &err);
    CHECK(rc == 0, "friction: model and simulation: %s", err.message);
    if (!rc) {
        double states[4][7];
        memcpy(states[0], u, sizeof u);
        for (int s = 1; s < 4; s++) {
            for (int i = 0; i < 3; i++)
                states[s][i] = u[i] + 1e-3 * uniform(-1, 1);
            for (int i = 3; i < 6; i++)
                states[s][i] = 0.05 * uniform(-1, 1);
            states[s][6] = u[6] * (1 + 1e-4 * uniform(-1, 1));
        }
        for (int s = 0; s < 4; s++) {
            double fr[7], vr[7], vb[7];
            if (rates(f, states[s], p, fr) || view_rates(sim, V, N, states[s], 0, vr) ||
                view_rates(sim, V, N, states[s], 1.234, vb))
                break;
            CHECK(memcmp(fr, vr, sizeof fr) == 0, "friction state %d: the field's rates differ "
                  "from the view's", s);
            CHECK(memcmp(vb, vr, sizeof fr) == 0, "friction state %d: the view's rates depend "
                  "on beta", s);
            for (int i = 0; i < 7; i++)
                if (fr[i] != vr[i] || vb[i] != vr[i])
                    fprintf(stderr, "  %s: field %.17g view %.17g view(beta) %.17g\n",
                            names[i], fr[i], vr[i], vb[i]);
        }
        /* another speed and load in the view: the field follows them too */
        const double p2[2] = {50, 0.7 * N};
        double fr[7], vr[7];
        if (!rates(f, states[1], p2, fr) && !view_rates(sim, p2[0], p2[1], states[1], 0, vr))
            CHECK(memcmp(fr, vr, sizeof fr) == 0, "friction at (50, 0.7 N): the field's rates "
                  "differ from the view's");
    }
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);

    /* the speed's history does not matter */
    double r0[7], r1[7], r2[7];
    const double p50[2] = {50, N};
    if (!rates(f, u, p, r0) && !rates(f, u, p50, r1) && !rates(f, u, p, r2)) {
        CHECK(memcmp(r0, r2, sizeof r0) == 0, "friction: rates at V = 70 after V = 50 differ");
        CHECK(memcmp(r0, r1, sizeof r0) != 0, "friction: the speed has no effect on the rates");
    }
    const double pN[2] = {V, 0.5 * N};
    if (!rates(f, u, pN, r1) && !rates(f, u, p, r2)) {
        CHECK(memcmp(r0, r2, sizeof r0) == 0, "friction: rates at N after N/2 differ");
        CHECK(memcmp(r0, r1, sizeof r0) != 0, "friction: the load has no effect on the rates");
    }

    /* the Jacobian at the steady state: with the exact law, which is smooth down to round-off
     * (the table's interpolation has structure of its own at slips far below delta) */
    shimmy_config ce = cfg;
    if (!set(&ce, "contact.method=exact"))
        friction_jacobian_check(&ce, V, N);

    /* a generic key of [gear]: the touchdown model made again with it */
    double cx = NAN;
    rc = shimmy_config_get_number(&cfg, "gear.c_x", &cx, &err);
    CHECK(rc == 0 && cx > 0, "rg1 gear.c_x: %s", err.message);
    shimmy_config cfg_c = cfg;
    rc = shimmy_config_set_number(&cfg_c, "gear.c_x", 1.25 * cx, &err);
    CHECK(rc == 0, "set gear.c_x: %s", err.message);
    shimmy_field *fg = make_field(&cfg, SHIMMY_FIELD_FRICTION, "gear.c_x", "run.speed");
    shimmy_field *fc = rc ? NULL : make_field(&cfg_c, SHIMMY_FIELD_FRICTION, "run.speed", NULL);
    if (fg && fc) {
        double a[7], b[7], c[7], z[7];
        memcpy(z, u, sizeof z);
        z[0] += 1e-3, z[4] += 0.02;
        const double pg[2] = {1.25 * cx, 60}, pc[2] = {60, 0}, pg0[2] = {cx, 60};
        const double pf[2] = {60, N};
        if (!rates(fg, z, pg, a) && !rates(fc, z, pc, b))
            CHECK(memcmp(a, b, sizeof a) == 0, "friction: rates at gear.c_x = %g differ from a "
                  "field made with it", 1.25 * cx);
        if (!rates(fg, z, pg0, a) && !rates(f, z, pf, c)) {
            CHECK(memcmp(a, c, sizeof a) == 0, "friction: rates at gear.c_x = %g again differ "
                  "from the configuration's", cx);
            CHECK(memcmp(a, b, sizeof a) != 0, "friction: gear.c_x has no effect");
        }
    }
    shimmy_field_delete(fg);
    shimmy_field_delete(fc);
    shimmy_field_delete(f);
}

/* ---------------------------------------------------------------------------------------- */
/* Errors                                                                                     */

static void expect_make_error(const shimmy_config *cfg, int model, const char *p1,
                              const char *p2, const char *needle, const char *what)
{
    static char sentinel;
    shimmy_field *f = (shimmy_field *)(void *)&sentinel; /* not NULL: the call must clear it */
    shimmy_error err;
    err.message[0] = '\0';
    int rc = shimmy_field_make(cfg, model, p1, p2, &f, &err);
    printf("%s: %s\n", what, err.message);
    CHECK(rc != 0, "%s: made a field", what);
    CHECK(f == NULL, "%s: *out not NULL", what);
    CHECK(err.message[0] != '\0', "%s: no message", what);
    if (needle)
        CHECK(strstr(err.message, needle) != NULL, "%s: message '%s' does not mention '%s'",
              what, err.message, needle);
    if (!rc && f != (shimmy_field *)(void *)&sentinel)
        shimmy_field_delete(f);
}

static void test_errors(void)
{
    shimmy_config som, ng, rg1, nf;
    shimmy_error err;
    if (load_example("somieski.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &som) ||
        load_example("nosegear.ini", SHIMMY_NEED_NOSEGEAR, &ng))
        return;
    int rc = shimmy_config_rg1(&rg1, &err);
    CHECK(rc == 0, "rg1: %s", err.message);
    rc |= shimmy_config_load_string("[normal_form]\nmu = 0.1\n", "nf", SHIMMY_NEED_NORMAL_FORM,
                                    &nf, &err);
    CHECK(rc == 0, "normal form: %s", err.message);
    if (rc)
        return;

    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, "gear.nonsense", NULL, "nonsense",
                      "classical, unknown key");
    expect_make_error(&ng, SHIMMY_FIELD_NOSEGEAR, "gear.nonsense", NULL, "nonsense",
                      "nosegear, unknown key");
    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, "run.speed", "tyre.nonsense", "nonsense",
                      "classical, unknown second key");
    expect_make_error(&ng, SHIMMY_FIELD_NOSEGEAR, "gear.c_x", NULL, "gear.c_x",
                      "nosegear, a key it does not use");
    /* friction reads run.speed, contact.normal_load and the keys of [contact] and [gear] */
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "tyre.cornering_stiffness", NULL,
                      "run.speed", "friction, a key it does not use");
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "run.speed", "run.t_end", "run.t_end",
                      "friction, a second key it does not use");
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "nosegear.speed", NULL, "nosegear.speed",
                      "friction, a key of another model");
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "gear.nonsense", NULL, "nonsense",
                      "friction, unknown key");
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "gear.c_x", "gear.c_x", "twice",
                      "friction, a generic key twice");
    expect_make_error(&nf, SHIMMY_FIELD_NORMAL_FORM, "nosegear.speed", NULL, "nosegear.speed",
                      "normal_form, a key it does not use");
    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, "contact.f1", NULL, "contact.f1",
                      "classical, a key it does not use");
    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, "run.speed", "run.speed", "twice",
                      "classical, the same key twice");
    expect_make_error(&rg1, SHIMMY_FIELD_FRICTION, "contact.normal_load", "contact.normal_load",
                      "twice", "friction, the same key twice");
    expect_make_error(&ng, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", "nosegear.speed", "twice",
                      "nosegear, the same key twice");
    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, NULL, NULL, NULL, "classical, no p1");
    expect_make_error(&som, SHIMMY_FIELD_CLASSICAL, "", NULL, NULL, "classical, empty p1");
    expect_make_error(&som, 7, "run.speed", NULL, NULL, "model 7");
    expect_make_error(&som, -1, "run.speed", NULL, NULL, "model -1");
    expect_make_error(&ng, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", NULL, "normal_form",
                      "normal_form of a configuration without it");
    expect_make_error(&som, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", NULL, "nosegear",
                      "nosegear of a configuration without it");
    expect_make_error(&som, SHIMMY_FIELD_FRICTION, "run.speed", NULL, NULL,
                      "friction of a configuration without [contact]");
    shimmy_config sv = rg1;
    if (!set(&sv, "contact.stick=setvalued"))
        expect_make_error(&sv, SHIMMY_FIELD_FRICTION, "run.speed", NULL, "regularised",
                          "friction with stick = setvalued");

    /* rates at a non-finite parameter */
    shimmy_field *fs = make_field(&som, SHIMMY_FIELD_CLASSICAL, "run.speed", NULL);
    shimmy_field *fn = make_field(&ng, SHIMMY_FIELD_NOSEGEAR, "nosegear.speed", NULL);
    shimmy_field *ff = make_field(&rg1, SHIMMY_FIELD_FRICTION, "run.speed", "contact.normal_load");
    shimmy_field *fnf = make_field(&nf, SHIMMY_FIELD_NORMAL_FORM, "normal_form.mu", NULL);
    shimmy_field *fields[4] = {fs, fn, ff, fnf};
    const char *labels[4] = {"classical", "nosegear", "friction", "normal_form"};
    for (int k = 0; k < 4; k++) {
        shimmy_field *f = fields[k];
        if (!f)
            continue;
        double u[NMAX] = {0}, du[NMAX], J[NMAX * NMAX], ok[2], bad[2];
        shimmy_field_parameters(f, ok);
        const double nonfinite[3] = {NAN, INFINITY, -INFINITY};
        for (int b = 0; b < 3; b++) {
            bad[0] = nonfinite[b], bad[1] = ok[1];
            err.message[0] = '\0';
            rc = shimmy_field_rates(f, u, bad, du, &err);
            CHECK(rc == SHIMMY_EINVAL, "%s: rates at par %g: status %d, want EINVAL", labels[k],
                  bad[0], rc);
            CHECK(err.message[0] != '\0', "%s: rates at par %g: no message", labels[k], bad[0]);
            rc = shimmy_field_jacobian(f, u, bad, J, &err);
            CHECK(rc == SHIMMY_EINVAL, "%s: Jacobian at par %g: status %d, want EINVAL",
                  labels[k], bad[0], rc);
        }
        if (k == 2) { /* the second parameter too */
            bad[0] = ok[0], bad[1] = NAN;
            rc = shimmy_field_rates(f, u, bad, du, &err);
            CHECK(rc == SHIMMY_EINVAL, "friction: rates at N = NaN: status %d", rc);
        }
        rc = shimmy_field_rates(f, u, ok, du, &err);
        CHECK(rc == 0, "%s: rates at its own parameters after the errors: %s", labels[k],
              err.message);
    }

    /* a classical speed <= 0 */
    if (fs) {
        double u[3] = {0.01, 0.1, 0.001}, du[3], before[3], p[2] = {1, 0};
        rates(fs, u, p, before);
        p[0] = -5;
        rc = shimmy_field_rates(fs, u, p, du, &err);
        CHECK(rc == SHIMMY_EINVAL, "classical at V = -5: status %d, want EINVAL", rc);
        p[0] = 0;
        rc = shimmy_field_rates(fs, u, p, du, &err);
        CHECK(rc == SHIMMY_EINVAL, "classical at V = 0: status %d, want EINVAL", rc);
        p[0] = 1;
        if (!rates(fs, u, p, du))
            CHECK(memcmp(du, before, sizeof du) == 0, "classical: rates at V = 1 changed by "
                  "the refused speeds");
    }

    /* a generic key out of its range */
    shimmy_field *fi = make_field(&ng, SHIMMY_FIELD_NOSEGEAR, "nosegear.inertia_z", NULL);
    if (fi) {
        double u[5] = {0.01, 0.1, 0.001, 0.01, 0.002}, du[5], before[5], p[2];
        shimmy_field_parameters(fi, p);
        CHECK(p[0] == ng.nosegear.inertia_z, "nosegear.inertia_z parameter %g, want %g", p[0],
              ng.nosegear.inertia_z);
        rates(fi, u, p, before);
        for (int t = 0; t < 2; t++) { /* refused twice: the bad value is not kept */
            const double bad[2] = {-1, 0};
            err.message[0] = '\0';
            rc = shimmy_field_rates(fi, u, bad, du, &err);
            printf("nosegear.inertia_z = -1: %s\n", err.message);
            CHECK(rc != 0, "nosegear.inertia_z = -1 accepted (call %d)", t + 1);
            CHECK(err.message[0] != '\0', "nosegear.inertia_z = -1: no message");
        }
        if (!rates(fi, u, p, du))
            CHECK(memcmp(du, before, sizeof du) == 0, "nosegear: rates at the original inertia "
                  "changed by the refused value");
        /* and a value in range acts as I_z: psi'' scales as 1 / I_z */
        const double p2[2] = {2 * p[0], 0};
        if (!rates(fi, u, p2, du))
            CHECK_NEAR(du[1], before[1] / 2, 1e-14 * fabs(before[1]), "nosegear psi'' at 2 I_z");
        shimmy_field_delete(fi);
    }

    /* a value the key itself accepts but the model refuses (speed_min above speed_max):
     * refused at every call, not only the first */
    shimmy_field *fm = make_field(&som, SHIMMY_FIELD_CLASSICAL, "tyre.speed_min", NULL);
    if (fm) {
        double u[3] = {0.01, 0.1, 0.001}, du[NMAX], before[NMAX], p[2];
        shimmy_field_parameters(fm, p);
        rates(fm, u, p, before);
        for (int t = 0; t < 2; t++) {
            const double bad[2] = {2 * som.tyre.speed_max, 0};
            err.message[0] = '\0';
            rc = shimmy_field_rates(fm, u, bad, du, &err);
            printf("tyre.speed_min = %g, call %d: status %d %s\n", bad[0], t + 1, rc,
                   err.message);
            CHECK(rc != 0, "classical tyre.speed_min = %g > speed_max accepted at call %d",
                  bad[0], t + 1);
        }
        if (!rates(fm, u, p, du))
            CHECK(memcmp(du, before, sizeof(double) * 3) == 0, "classical: rates at the "
                  "original speed_min changed by the refused value");
        shimmy_field_delete(fm);
    }

    /* a key that would change the number of states: refused, or the dimension holds */
    shimmy_field *fl = NULL;
    rc = shimmy_field_make(&som, SHIMMY_FIELD_CLASSICAL, "tyre.locked", NULL, &fl, &err);
    if (rc == 0) {
        double u[NMAX] = {0.01, 0.1, 0.001}, du[NMAX], p[2] = {0, 0}; /* locked = none */
        int n0 = shimmy_field_dimension(fl);
        rc = shimmy_field_rates(fl, u, p, du, &err);
        CHECK(rc != 0 || shimmy_field_dimension(fl) == n0, "classical tyre.locked = none: "
              "accepted and the dimension went from %d to %d", n0, shimmy_field_dimension(fl));
        shimmy_field_delete(fl);
    }
    for (int k = 0; k < 4; k++)
        shimmy_field_delete(fields[k]);
}

/* ---------------------------------------------------------------------------------------- */
/* Model names and inference                                                                   */

static void test_models(void)
{
    static const char *const names[4] = {"classical", "friction", "nosegear", "normal_form"};
    shimmy_error err;
    for (int m = 0; m < 4; m++) {
        const char *s = shimmy_field_model_name(m);
        CHECK(s && strcmp(s, names[m]) == 0, "model %d is named '%s', want '%s'", m,
              s ? s : "(null)", names[m]);
        int back = -1;
        int rc = shimmy_field_model_parse(names[m], &back, &err);
        CHECK(rc == 0 && back == m, "parse '%s': rc %d model %d", names[m], rc, back);
    }
    CHECK(SHIMMY_FIELD_CLASSICAL == 0 && SHIMMY_FIELD_FRICTION == 1 &&
          SHIMMY_FIELD_NOSEGEAR == 2 && SHIMMY_FIELD_NORMAL_FORM == 3, "model codes");
    CHECK(shimmy_field_model_name(-1) == NULL && shimmy_field_model_name(4) == NULL,
          "names of codes out of range");
    const char *bad[] = {"hopf", "Classical", "", "normal-form", NULL};
    for (int i = 0; i < 5; i++) {
        int m = 99;
        err.message[0] = '\0';
        int rc = shimmy_field_model_parse(bad[i], &m, &err);
        CHECK(rc == SHIMMY_EINVAL, "parse '%s': status %d, want EINVAL", bad[i] ? bad[i] : "NULL",
              rc);
        CHECK(m == 99, "parse '%s' changed the model", bad[i] ? bad[i] : "NULL");
        CHECK(err.message[0] != '\0', "parse '%s': no message", bad[i] ? bad[i] : "NULL");
    }

    shimmy_config cfg;
    int m = -1, rc;
    if (!load_example("nosegear.ini", SHIMMY_NEED_NOSEGEAR, &cfg)) {
        rc = shimmy_field_model_infer(&cfg, &m, &err);
        CHECK(rc == 0 && m == SHIMMY_FIELD_NOSEGEAR, "infer nosegear.ini: rc %d model %d", rc, m);
    }
    m = -1;
    if (!load_example("somieski.ini", SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE, &cfg)) {
        rc = shimmy_field_model_infer(&cfg, &m, &err);
        CHECK(rc == 0 && m == SHIMMY_FIELD_CLASSICAL, "infer somieski.ini: rc %d model %d", rc,
              m);
    }
    m = -1;
    rc = shimmy_config_load_string("[normal_form]\nmu = -0.2\nomega = 3\n", "nf",
                                   SHIMMY_NEED_NORMAL_FORM, &cfg, &err);
    CHECK(rc == 0, "normal form text: %s", err.message);
    if (!rc) {
        rc = shimmy_field_model_infer(&cfg, &m, &err);
        CHECK(rc == 0 && m == SHIMMY_FIELD_NORMAL_FORM, "infer normal form: rc %d model %d", rc,
              m);
    }
    m = 99;
    rc = shimmy_config_rg1(&cfg, &err);
    CHECK(rc == 0, "rg1: %s", err.message);
    if (!rc) {
        CHECK(cfg.has_tyre && cfg.has_contact, "rg1 has [tyre] and [contact]");
        err.message[0] = '\0';
        rc = shimmy_field_model_infer(&cfg, &m, &err);
        printf("infer rg1: %s\n", err.message);
        CHECK(rc == SHIMMY_EINVAL, "infer rg1 (both [tyre] and [contact]): status %d", rc);
        CHECK(m == 99, "infer rg1 set a model %d", m);
        CHECK(strstr(err.message, "--model") != NULL, "infer rg1: message '%s' does not name "
              "--model", err.message);
    }
    /* RG-1 without its [tyre] (its last section): friction */
    const char *text = shimmy_config_rg1_text(), *tyre = strstr(text, "\n[tyre]");
    CHECK(tyre != NULL, "rg1 text has a [tyre] section");
    if (tyre) {
        size_t len = (size_t)(tyre - text) + 1;
        char *head = malloc(len + 1);
        memcpy(head, text, len);
        head[len] = '\0';
        CHECK(strstr(head, "[tyre]") == NULL && strstr(tyre + 1, "\n[") == NULL,
              "[tyre] is the last section of rg1");
        m = -1;
        rc = shimmy_config_load_string(head, "rg1-friction", SHIMMY_NEED_CONTACT, &cfg, &err);
        CHECK(rc == 0, "rg1 without [tyre]: %s", err.message);
        if (!rc) {
            rc = shimmy_field_model_infer(&cfg, &m, &err);
            CHECK(rc == 0 && m == SHIMMY_FIELD_FRICTION, "infer rg1 without [tyre]: rc %d "
                  "model %d", rc, m);
        }
        free(head);
    }
}

int main(void)
{
    test_normal_form();
    test_nosegear();
    test_classical();
    test_friction();
    test_errors();
    test_models();
    return check_report("test_field");
}
