/* Contact API: method names, spot validation, prepared laws, regularisation, and the physics
 * invariants of the exact law on random spots and kinematics (docs/model.md §2). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

#define PI 3.14159265358979323846

static shimmy_spot base_spot(void)
{
    shimmy_spot s;
    memset(&s, 0, sizeof s);
    s.a = 0.08;
    s.b = 0.06;
    s.pressure = SHIMMY_PRESSURE_HERTZ;
    s.exponent = 0.5;
    s.f1 = 0.6;
    s.f2 = 0.5;
    s.h = 5.0;
    s.N = 1e4;
    s.delta = 0.0;
    return s;
}

static void test_names(void)
{
    const char *names[] = {"exact", "table", "pade", "ellipsoid"};
    for (int k = 0; k < 4; k++) {
        shimmy_friction_method m = SHIMMY_FRICTION_EXACT;
        const char *n = shimmy_friction_method_name((shimmy_friction_method)k);
        CHECK(n && !strcmp(n, names[k]), "name of method %d", k);
        CHECK(shimmy_friction_method_parse(names[k], &m) == SHIMMY_OK && (int)m == k, "parse %s",
              names[k]);
    }
    shimmy_friction_method m = SHIMMY_FRICTION_TABLE;
    CHECK(shimmy_friction_method_parse("Exact", &m) == SHIMMY_EINVAL, "parse is exact-case");
    CHECK(shimmy_friction_method_parse("", &m) == SHIMMY_EINVAL, "empty name");
    CHECK(shimmy_friction_method_parse(NULL, &m) == SHIMMY_EINVAL, "NULL name");
    CHECK(m == SHIMMY_FRICTION_TABLE, "failed parse leaves the method alone");
    CHECK(shimmy_friction_method_name((shimmy_friction_method)7) == NULL, "unknown code");
    CHECK(shimmy_friction_method_name((shimmy_friction_method)-1) == NULL, "negative code");
}

/* One bad field: rejected with EINVAL and a message naming it. */
static void expect_reject(const shimmy_spot *s, const char *field, const char *what)
{
    shimmy_error err;
    memset(&err, 0, sizeof err);
    const int st = shimmy_spot_check(s, &err);
    CHECK(st == SHIMMY_EINVAL, "%s: status %d", what, st);
    CHECK(strstr(err.message, field) != NULL, "%s: message '%s' should name '%s'", what,
          err.message, field);
    CHECK(strstr(err.message, "expected") != NULL, "%s: message '%s' should say what is expected",
          what, err.message);
    shimmy_contact_load L;
    CHECK(shimmy_contact_exact(s, 1.0, 0.0, 0.0, &L, NULL) == SHIMMY_EINVAL, "%s: exact rejects",
          what);
    shimmy_friction *fr = (shimmy_friction *)1;
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, s, 0.5, 1.0, &fr, NULL) == SHIMMY_EINVAL &&
              fr == NULL,
          "%s: make rejects", what);
}

static void test_spot_check(void)
{
    const double nan = NAN, inf = INFINITY;
    shimmy_spot s = base_spot();
    shimmy_error err;
    CHECK(shimmy_spot_check(&s, &err) == SHIMMY_OK, "RG-1 spot is valid");
    const double bad_len[] = {0.0, -0.01, nan, inf};
    for (int k = 0; k < 4; k++) {
        s = base_spot(), s.a = bad_len[k], expect_reject(&s, "a =", "a");
        s = base_spot(), s.b = bad_len[k], expect_reject(&s, "b =", "b");
        s = base_spot(), s.f1 = bad_len[k], expect_reject(&s, "f1", "f1");
        s = base_spot(), s.f2 = bad_len[k], expect_reject(&s, "f2", "f2");
    }
    const double bad_nonneg[] = {-1e-9, -5.0, nan, inf};
    for (int k = 0; k < 4; k++) {
        s = base_spot(), s.N = bad_nonneg[k], expect_reject(&s, "N =", "N");
        s = base_spot(), s.delta = bad_nonneg[k], expect_reject(&s, "delta", "delta");
        s = base_spot(), s.pressure = SHIMMY_PRESSURE_POWER, s.exponent = bad_nonneg[k],
        expect_reject(&s, "exponent", "exponent");
    }
    /* |h| a <= 1 keeps the pressure >= 0 */
    s = base_spot(), s.h = 1.0 / s.a * 1.000001, expect_reject(&s, "h =", "h too large");
    s = base_spot(), s.h = -1.0 / s.a * 1.000001, expect_reject(&s, "h =", "h too negative");
    s = base_spot(), s.h = nan, expect_reject(&s, "h =", "h NaN");
    s = base_spot(), s.h = 1.0 / s.a;
    CHECK(shimmy_spot_check(&s, NULL) == SHIMMY_OK, "|h| a = 1 is allowed");
    /* profile and exponent must agree */
    s = base_spot(), s.exponent = 0.0, expect_reject(&s, "exponent", "Hertz with p = 0");
    s = base_spot(), s.pressure = SHIMMY_PRESSURE_UNIFORM, s.exponent = 0.5,
    expect_reject(&s, "exponent", "uniform with p = 0.5");
    s = base_spot(), s.pressure = (shimmy_pressure)9, expect_reject(&s, "pressure", "pressure code");
    s = base_spot(), s.N = 0.0;
    CHECK(shimmy_spot_check(&s, NULL) == SHIMMY_OK, "N = 0 is allowed");
    /* b/a beyond 1e3 either way is a line contact; the bound itself is a spot */
    s = base_spot(), s.a = s.b * 1000.001, expect_reject(&s, "b/a", "b/a too small");
    s = base_spot(), s.a = 1e-300, s.h = 0.0, expect_reject(&s, "b/a", "b/a far too large");
    s = base_spot(), s.a = s.b / 1000.0, s.h = 0.0;
    CHECK(shimmy_spot_check(&s, NULL) == SHIMMY_OK, "b/a = 1e3 is allowed");
    /* resultants that would overflow */
    s = base_spot(), s.N = 1e308, expect_reject(&s, "overflows", "f N overflows");
    /* kinematics */
    s = base_spot();
    shimmy_contact_load L;
    CHECK(shimmy_contact_exact(&s, nan, 0.0, 1.0, &L, &err) == SHIMMY_EINVAL, "NaN kinematics");
}

/* Kinematics of any finite size give finite resultants: the laws see (v1, v2, a omega) scaled
 * by a power of two (so their direction and the results are unchanged), the regularisation the
 * actual speed. */
static void test_extreme_kinematics(void)
{
    const shimmy_friction_method methods[] = {SHIMMY_FRICTION_EXACT, SHIMMY_FRICTION_TABLE,
                                              SHIMMY_FRICTION_PADE, SHIMMY_FRICTION_ELLIPSOID};
    const double dirs[][3] = {{1, 0, 0}, {0.3, -0.8, 2.0}, {-1, 1, 0.5}, {0, 0, 1}, {2, 1, -7}};
    const double sizes[] = {0x1p600, 1e155, 1e300, 1.7e308, 0x1p-600, 1e-300};
    for (int im = 0; im < 4; im++) {
        shimmy_spot s = base_spot();
        s.delta = 1e-3;
        shimmy_friction *fr = NULL;
        CHECK(shimmy_friction_make(methods[im], &s, 0.5, 1.0, &fr, NULL) == SHIMMY_OK, "make");
        if (!fr)
            continue;
        for (int d = 0; d < 5; d++) {
            shimmy_contact_load ref, L;
            shimmy_spot s0 = s;
            s0.delta = 0.0;
            shimmy_friction_eval(fr, &s0, dirs[d][0], dirs[d][1], dirs[d][2] / s.a, &ref);
            for (int k = 0; k < 6; k++) {
                const double z = sizes[k] / 128.0; /* 7 z / a stays finite */
                shimmy_friction_eval(fr, &s, dirs[d][0] * z, dirs[d][1] * z,
                                     dirs[d][2] * z / s.a, &L);
                const double q = z * sqrt(dirs[d][0] * dirs[d][0] + dirs[d][1] * dirs[d][1] +
                                          dirs[d][2] * dirs[d][2]);
                /* q / sqrt(q^2 + delta^2) without overflow */
                const double reg = q > 1.0 ? 1.0 / hypot(1.0, s.delta / q) : q / hypot(q, s.delta);
                const double tol = 1e-12 * s.f1 * s.N;
                CHECK(isfinite(L.F1) && isfinite(L.F2) && isfinite(L.Mz),
                      "%s: (%g, %g, %g) x %g: finite", shimmy_friction_method_name(methods[im]),
                      dirs[d][0], dirs[d][1], dirs[d][2], z);
                CHECK(fabs(L.F1 - reg * ref.F1) <= tol && fabs(L.F2 - reg * ref.F2) <= tol &&
                          fabs(L.Mz - reg * ref.Mz) <= tol * s.a,
                      "%s: direction %d size %g: (%g, %g, %g) against (%g, %g, %g) x %g",
                      shimmy_friction_method_name(methods[im]), d, z, L.F1, L.F2, L.Mz, ref.F1,
                      ref.F2, ref.Mz, reg);
            }
        }
        shimmy_friction_delete(fr);
    }
    /* the exact entry point too, and omega whose a omega alone would overflow */
    shimmy_spot s = base_spot();
    shimmy_contact_load L;
    CHECK(shimmy_contact_exact(&s, 1e155, 0.0, 0.0, &L, NULL) == SHIMMY_OK &&
              fabs(L.F1 + s.f1 * s.N) <= 1e-9 * s.N && L.F2 == 0.0,
          "exact: v1 = 1e155 slides with F1 = -f1 N (got %g)", L.F1);
    s.a = 4.0, s.b = 3.0, s.h = 0.0;
    CHECK(shimmy_contact_exact(&s, 0.0, 0.0, 1e308, &L, NULL) == SHIMMY_OK && isfinite(L.Mz) &&
              L.Mz < 0.0 && L.F1 == 0.0,
          "exact: omega = 1e308 with a = 4 m: pure spin, finite Mz < 0 (got %g)", L.Mz);
}

/* Every law dissipates (F.v + Mz omega <= 0) on the spots it takes, rolling shift and
 * anisotropy included; the Pade law, which does not beyond them (b/a = 0.25: +0.02 f N |v|),
 * refuses b/a outside [0.4, 10], the table outside [0.05, 5], naming the range. */
static double urand(void);

static void test_law_domains(void)
{
    const double aspects[] = {0.001, 0.05, 0.4, 1.0, 5.0, 10.0, 1000.0};
    /* exact, table, pade, ellipsoid */
    const double los[4] = {1e-3, 0.05, 0.4, 1e-3}, his[4] = {1e3, 5.0, 10.0, 1e3};
    for (int m = 0; m < 4; m++) {
        const double lo = los[m], hi = his[m];
        for (int ia = 0; ia < 7; ia++) {
            const double A = aspects[ia];
            const int takes = A >= lo && A <= hi;
            double worst = 0.0;
            for (int ih = -1; ih <= 1; ih++) {
                shimmy_spot s = base_spot();
                s.b = s.a * A, s.h = ih / s.a, s.f2 = 0.3, s.pressure = SHIMMY_PRESSURE_POWER;
                s.exponent = 2.0;
                shimmy_friction *fr = NULL;
                shimmy_error err = {0};
                const int rc = shimmy_friction_make((shimmy_friction_method)m, &s, A, A, &fr, &err);
                if (!takes) {
                    CHECK(rc == SHIMMY_EINVAL && !fr && strstr(err.message, "b/a <=") &&
                              (A < 1e-3 || A > 1e3 || strstr(err.message, "only")),
                          "%s: b/a = %g taken (%s)", shimmy_friction_method_name(m), A, err.message);
                    continue;
                }
                CHECK(rc == SHIMMY_OK, "%s: b/a = %g: %s", shimmy_friction_method_name(m), A,
                      err.message);
                for (int k = 0; k < 3000 && fr; k++) {
                    const double v1 = urand() - 0.5, v2 = urand() - 0.5;
                    const double w = (urand() - 0.5) / s.a * pow(10.0, 3.0 * (urand() - 0.5));
                    shimmy_contact_load L;
                    shimmy_friction_eval(fr, &s, v1, v2, w, &L);
                    const double scale = s.f1 * s.N * (hypot(v1, v2) + fmax(s.a, s.b) * fabs(w));
                    worst = fmax(worst, (L.F1 * v1 + L.F2 * v2 + L.Mz * w) / scale);
                }
                shimmy_friction_delete(fr);
            }
            if (takes)
                CHECK(worst <= 1e-12, "%s: b/a = %g: friction power %.3g f N |v| > 0",
                      shimmy_friction_method_name(m), A, worst);
        }
    }
}

static void test_prepared(void)
{
    shimmy_spot s = base_spot();
    shimmy_friction *fr = NULL;
    shimmy_error err;
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, &s, 0.5, 1.0, &fr, &err) == SHIMMY_OK,
          "make exact: %s", err.message);
    CHECK(fr && shimmy_friction_get_method(fr) == SHIMMY_FRICTION_EXACT, "get_method");
    /* the prepared law follows the spot's size, load, f, h (and aspect) at each call */
    const double kin[][3] = {{3.0, 0.2, 4.0}, {0.0, 0.0, 5.0}, {1.0, -2.0, 0.0}, {0.01, 0.3, -30.0}};
    for (int k = 0; k < 4; k++) {
        shimmy_spot t = s;
        t.a = 0.05 + 0.01 * k;
        t.b = 0.04 + 0.015 * k;
        t.N = 3e3 * (k + 1);
        t.f1 = 0.3 + 0.1 * k;
        shimmy_contact_load A, B;
        shimmy_friction_eval(fr, &t, kin[k][0], kin[k][1], kin[k][2], &A);
        CHECK(shimmy_contact_exact(&t, kin[k][0], kin[k][1], kin[k][2], &B, NULL) == SHIMMY_OK, "exact");
        CHECK(A.F1 == B.F1 && A.F2 == B.F2 && A.Mz == B.Mz && A.N == B.N && A.My == B.My,
              "eval of the exact law equals shimmy_contact_exact (case %d)", k);
    }
    shimmy_friction_delete(fr);
    shimmy_friction_delete(NULL);

    fr = (shimmy_friction *)1;
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, &s, 1.0, 0.5, &fr, &err) == SHIMMY_EINVAL &&
              fr == NULL && strstr(err.message, "aspect"),
          "inverted aspect range: %s", err.message);
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, &s, 0.0, 0.5, &fr, NULL) == SHIMMY_EINVAL,
          "aspect_min = 0");
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, &s, NAN, 0.5, &fr, NULL) == SHIMMY_EINVAL,
          "aspect_min NaN");
    CHECK(shimmy_friction_make((shimmy_friction_method)11, &s, 0.5, 1.0, &fr, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "method"),
          "unknown method: %s", err.message);
}

/* delta -> 0: the resultants approach the exact ones as 1 - delta^2/(2 q^2); at rest no friction. */
static void test_regularisation(void)
{
    shimmy_spot s = base_spot();
    const double v1 = 0.02, v2 = -0.01, omega = 0.3;
    const double q = sqrt(v1 * v1 + v2 * v2 + (s.a * omega) * (s.a * omega));
    shimmy_contact_load L0, L;
    CHECK(shimmy_contact_exact(&s, v1, v2, omega, &L0, NULL) == SHIMMY_OK, "exact");
    double prev = INFINITY;
    for (int k = 0; k < 8; k++) {
        s.delta = 0.1 * pow(0.1, k);
        CHECK(shimmy_contact_exact(&s, v1, v2, omega, &L, NULL) == SHIMMY_OK, "regularised");
        const double e = fmax(fmax(fabs(L.F1 - L0.F1), fabs(L.F2 - L0.F2)), fabs(L.Mz - L0.Mz) / s.a);
        const double bound = s.f1 * s.N * 0.5 * s.delta * s.delta / (q * q) * 1.000001 + 1e-12 * s.N;
        CHECK(e <= bound, "delta %g: deviation %g exceeds delta^2/(2q^2) f N = %g", s.delta, e, bound);
        CHECK(e < prev || e <= 1e-12 * s.N, "delta %g: not converging (%g after %g)", s.delta, e, prev);
        prev = e;
        CHECK(L.F1 * v1 + L.F2 * v2 + L.Mz * omega <= 0.0, "regularised power <= 0");
        CHECK(L.N == L0.N && L.My == L0.My, "N, My do not depend on delta");
    }
    /* q << delta: friction vanishes linearly, like a viscous law */
    s.delta = 1.0;
    CHECK(shimmy_contact_exact(&s, 1e-6, 0.0, 0.0, &L, NULL) == SHIMMY_OK, "slow");
    CHECK_NEAR(L.F1, -s.f1 * s.N * 1e-6, 1e-12 * s.N, "viscous limit below delta");
    /* at rest: no friction, N and My intact */
    s.delta = 0.0;
    CHECK(shimmy_contact_exact(&s, 0.0, 0.0, 0.0, &L, NULL) == SHIMMY_OK, "rest");
    CHECK(L.F1 == 0.0 && L.F2 == 0.0 && L.Mz == 0.0, "no friction at rest");
    CHECK_NEAR(L.My, -s.h * s.N * s.a * s.a / 5.0, 1e-12, "My at rest (Hertz: 2(p+2) = 5)");
    CHECK(L.N == s.N, "N at rest");
}

/* ---- random invariants ---- */

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;

static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void random_spot(shimmy_spot *s, int zero_h)
{
    memset(s, 0, sizeof *s);
    s->a = 0.02 + 0.2 * urand();
    s->b = s->a * (0.3 + 2.7 * urand());
    const int kind = (int)(4.0 * urand());
    s->pressure = kind == 0 ? SHIMMY_PRESSURE_UNIFORM : kind == 1 ? SHIMMY_PRESSURE_HERTZ : SHIMMY_PRESSURE_POWER;
    s->exponent = kind == 0 ? 0.0 : kind == 1 ? 0.5 : kind == 2 ? 1.0 : 3.0 * urand();
    s->f1 = 0.1 + urand();
    s->f2 = 0.1 + urand();
    s->h = zero_h ? 0.0 : (2.0 * urand() - 1.0) / s->a;
    s->N = 1e5 * urand();
    s->delta = 0.0;
}

/* Kinematics covering every place of P: inside, near the edge, outside, far, pure spin/slide. */
static void random_kinematics(const shimmy_spot *s, double *v1, double *v2, double *omega)
{
    const double r = urand();
    const double speed = pow(10.0, 4.0 * urand() - 2.0);
    const double ang = 2.0 * PI * urand();
    double Qabs;
    if (r < 0.05) { /* pure sliding */
        *v1 = speed * cos(ang);
        *v2 = speed * sin(ang);
        *omega = 0.0;
        return;
    }
    if (r < 0.1)
        Qabs = 0.0;
    else if (r < 0.3)
        Qabs = 1.0 + (2.0 * urand() - 1.0) * pow(10.0, -12.0 * urand());
    else
        Qabs = pow(10.0, 6.0 * urand() - 3.0);
    const double w = (urand() < 0.5 ? -1.0 : 1.0) * speed / (1.0 + Qabs);
    const double qa = 2.0 * PI * urand();
    const double A = s->b / s->a;
    /* Q = (P1, P2/A), P = (-v2/w, v1/w), in units of a; omega = w/a */
    *v2 = -Qabs * cos(qa) * w;
    *v1 = Qabs * sin(qa) * A * w;
    *omega = w / s->a;
}

static void test_invariants(int n)
{
    double worst_power = -INFINITY, worst_hom = 0.0, worst_mirror = 0.0, worst_rev = 0.0, worst_mx = 0.0;
    for (int i = 0; i < n; i++) {
        shimmy_spot s;
        const int zero_h = i % 4 == 0;
        random_spot(&s, zero_h);
        double v1, v2, om;
        random_kinematics(&s, &v1, &v2, &om);
        shimmy_contact_load L, M;
        if (shimmy_contact_exact(&s, v1, v2, om, &L, NULL) != SHIMMY_OK) {
            CHECK(0, "exact failed on a valid random spot");
            continue;
        }
        const double q = sqrt(v1 * v1 + v2 * v2 + s.a * om * s.a * om);
        const double fN = fmax(s.f1, s.f2) * s.N;
        /* friction never does positive work */
        const double power = L.F1 * v1 + L.F2 * v2 + L.Mz * om;
        if (s.N > 0.0)
            worst_power = fmax(worst_power, power / (fN * q));
        CHECK(power <= 1e-13 * fN * q, "power %g > 0 (case %d)", power, i);
        /* symmetries (docs/model.md): each a different evaluation of the same physics */
        double e;
        const double lam = pow(10.0, 6.0 * urand() - 3.0);
        shimmy_contact_exact(&s, lam * v1, lam * v2, lam * om, &M, NULL); /* homogeneity */
        e = fmax(fmax(fabs(M.F1 - L.F1), fabs(M.F2 - L.F2)), fabs(M.Mz - L.Mz) / s.a);
        worst_hom = fmax(worst_hom, e / (fN + 1e-300));
        CHECK(e <= 1e-11 * fN, "homogeneity (lambda %g) broken by %g fN (case %d)", lam, e / fN, i);
        shimmy_contact_exact(&s, v1, -v2, -om, &M, NULL); /* mirror xi2 -> -xi2 */
        e = fmax(fmax(fabs(M.F1 - L.F1), fabs(M.F2 + L.F2)), fabs(M.Mz + L.Mz) / s.a);
        worst_mirror = fmax(worst_mirror, e / (fN + 1e-300));
        CHECK(e <= 1e-11 * fN, "mirror broken by %g fN (case %d)", e / fN, i);
        shimmy_contact_exact(&s, -v1, -v2, -om, &M, NULL); /* reversal */
        e = fmax(fmax(fabs(M.F1 + L.F1), fabs(M.F2 + L.F2)), fabs(M.Mz + L.Mz) / s.a);
        worst_rev = fmax(worst_rev, e / (fN + 1e-300));
        CHECK(e <= 1e-11 * fN, "reversal broken by %g fN (case %d)", e / fN, i);
        if (zero_h) { /* (v1,v2,w) -> (-v1,v2,-w) gives (-F1,F2,-Mz) when h = 0 */
            shimmy_contact_exact(&s, -v1, v2, -om, &M, NULL);
            e = fmax(fmax(fabs(M.F1 + L.F1), fabs(M.F2 - L.F2)), fabs(M.Mz + L.Mz) / s.a);
            worst_mx = fmax(worst_mx, e / (fN + 1e-300));
            CHECK(e <= 1e-11 * fN, "h = 0 mirror broken by %g fN (case %d)", e / fN, i);
        }
        /* regularised, random delta: still dissipative, and never above the exact magnitude */
        s.delta = pow(10.0, 4.0 * urand() - 3.0);
        shimmy_contact_exact(&s, v1, v2, om, &M, NULL);
        CHECK(M.F1 * v1 + M.F2 * v2 + M.Mz * om <= 1e-13 * fN * q, "regularised power > 0 (case %d)", i);
        CHECK(fabs(M.F1) <= fabs(L.F1) && fabs(M.F2) <= fabs(L.F2) && fabs(M.Mz) <= fabs(L.Mz),
              "regularisation enlarged a resultant (case %d)", i);
    }
    printf("invariants on %d random cases, worst (of f N): power %.3g, homogeneity %.3g, "
           "mirror %.3g, reversal %.3g, h=0 mirror %.3g\n",
           n, worst_power, worst_hom, worst_mirror, worst_rev, worst_mx);
}

/* Dispatch of every method: it makes, evaluates, follows the spot, and agrees with the exact
 * law where all methods must (pure sliding, h = 0: F = -N (f1 v1hat, f2 v2hat), Mz = 0) and
 * stays dissipative. Loose tolerances: the fast methods' own accuracy is tested elsewhere. */
static void test_dispatch(void)
{
    const shimmy_friction_method methods[] = {SHIMMY_FRICTION_EXACT, SHIMMY_FRICTION_TABLE,
                                              SHIMMY_FRICTION_PADE, SHIMMY_FRICTION_ELLIPSOID};
    shimmy_spot s = base_spot();
    s.h = 0.0;
    for (int k = 0; k < 4; k++) {
        shimmy_friction *fr = NULL;
        shimmy_error err;
        memset(&err, 0, sizeof err);
        const int st = shimmy_friction_make(methods[k], &s, 0.7, 0.8, &fr, &err);
        CHECK(st == SHIMMY_OK && fr, "make %s: %s", shimmy_friction_method_name(methods[k]),
              err.message);
        if (st)
            continue;
        CHECK(shimmy_friction_get_method(fr) == methods[k], "get_method");
        const double tol = methods[k] == SHIMMY_FRICTION_TABLE ? 1e-3 : 1e-9;
        for (int j = 0; j < 8; j++) {
            const double ang = 0.8 * j - 3.0, sp = 0.5 + j;
            shimmy_contact_load L;
            shimmy_friction_eval(fr, &s, sp * cos(ang), sp * sin(ang), 0.0, &L);
            CHECK_NEAR(L.F1, -s.N * s.f1 * cos(ang), tol * s.f1 * s.N, "sliding F1");
            CHECK_NEAR(L.F2, -s.N * s.f2 * sin(ang), tol * s.f1 * s.N, "sliding F2");
            CHECK_NEAR(L.Mz, 0.0, tol * s.f1 * s.N * s.a, "sliding Mz (h = 0)");
            CHECK(L.N == s.N && L.My == 0.0, "N, My");
            const double v1 = 0.3 * cos(2.0 * ang), v2 = 0.2 * sin(ang), om = 4.0 * cos(ang);
            shimmy_friction_eval(fr, &s, v1, v2, om, &L);
            CHECK(L.F1 * v1 + L.F2 * v2 + L.Mz * om <= 1e-12 * s.N, "%s: power <= 0",
                  shimmy_friction_method_name(methods[k]));
        }
        shimmy_contact_load L;
        shimmy_friction_eval(fr, &s, 0.0, 0.0, 0.0, &L);
        CHECK(L.F1 == 0.0 && L.F2 == 0.0 && L.Mz == 0.0, "no friction at rest");
        shimmy_friction_delete(fr);
    }
}

/* The array call equals element calls to the bit, with strides 0 (a repeated value), 1 and 3;
 * a non-finite row, a wrong pressure or an aspect outside the table are refused by name. */
static void test_array(void)
{
    const shimmy_friction_method methods[] = {SHIMMY_FRICTION_EXACT, SHIMMY_FRICTION_TABLE,
                                              SHIMMY_FRICTION_PADE, SHIMMY_FRICTION_ELLIPSOID};
    shimmy_spot s = base_spot();
    s.delta = 0.01;
    enum { N = 40 };
    double v[3 * N], w0 = 2.5;
    for (int i = 0; i < 3 * N; i++)
        v[i] = urand() * 4.0 - 2.0;
    v[0] = v[1] = v[2] = 0.0; /* at rest */
    for (int k = 0; k < 4; k++) {
        shimmy_friction *fr = NULL;
        shimmy_error err = {0};
        const double asp = s.b / s.a;
        if (shimmy_friction_make(methods[k], &s, asp, asp, &fr, &err)) {
            CHECK(0, "make: %s", err.message);
            continue;
        }
        shimmy_contact_load out[N];
        const ptrdiff_t rows[3] = {3, 3, 3}, spun[3] = {3, 3, 0};
        CHECK(shimmy_friction_eval_array(fr, &s, N, v, v + 1, v + 2, rows, out, &err) == 0,
              "array: %s", err.message);
        int same = 1;
        for (int i = 0; i < N; i++) {
            shimmy_contact_load L;
            shimmy_friction_eval(fr, &s, v[3 * i], v[3 * i + 1], v[3 * i + 2], &L);
            same &= !memcmp(&L, &out[i], sizeof L);
        }
        CHECK(same, "%s: array == element calls", shimmy_friction_method_name(methods[k]));
        CHECK(shimmy_friction_eval_array(fr, &s, N, v, v + 1, &w0, spun, out, &err) == 0,
              "stride 0: %s", err.message);
        same = 1;
        for (int i = 0; i < N; i++) {
            shimmy_contact_load L;
            shimmy_friction_eval(fr, &s, v[3 * i], v[3 * i + 1], w0, &L);
            same &= !memcmp(&L, &out[i], sizeof L);
        }
        CHECK(same, "stride 0 == element calls");
        double bad[3 * N];
        memcpy(bad, v, sizeof bad);
        bad[3 * 17 + 1] = NAN;
        CHECK(shimmy_friction_eval_array(fr, &s, N, bad, bad + 1, bad + 2, rows, out, &err) ==
                      SHIMMY_EINVAL &&
                  strstr(err.message, "kinematics 17:"),
              "NaN row named: %s", err.message);
        shimmy_spot other = s;
        other.pressure = SHIMMY_PRESSURE_UNIFORM;
        other.exponent = 0.0;
        CHECK(shimmy_friction_eval_array(fr, &other, N, v, v + 1, v + 2, rows, out, &err) ==
                      SHIMMY_EINVAL && strstr(err.message, "prepared for 0.5"),
              "pressure mismatch: %s", err.message);
        other = s;
        other.b = 0.5 * s.a;
        const int st = shimmy_friction_eval_array(fr, &other, N, v, v + 1, v + 2, rows, out, &err);
        if (methods[k] == SHIMMY_FRICTION_TABLE)
            CHECK(st == SHIMMY_EINVAL && strstr(err.message, "b/a = 0.5"), "aspect: %s",
                  err.message);
        else
            CHECK(st == SHIMMY_OK, "other aspect with %s", shimmy_friction_method_name(methods[k]));
        other = s;
        other.N = -1.0;
        CHECK(shimmy_friction_eval_array(fr, &other, 1, v, v, v, rows, out, &err) == SHIMMY_EINVAL,
              "bad spot refused");
        CHECK(shimmy_friction_eval_array(fr, &s, 1, v, NULL, v, rows, out, &err) == SHIMMY_EINVAL &&
                  shimmy_friction_eval_array(fr, &s, 0, NULL, NULL, NULL, NULL, NULL, &err) == 0,
              "NULL arrays refused, none needed for n = 0");
        shimmy_friction_delete(fr);
    }
}

int main(void)
{
    test_names();
    test_spot_check();
    test_extreme_kinematics();
    test_law_domains();
    test_prepared();
    test_dispatch();
    test_array();
    test_regularisation();
    test_invariants(100000);
    return check_report("test_contact");
}
