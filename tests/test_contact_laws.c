/* Pade and ellipsoid laws: docs/model.md's circle formulas, the limits the Pade law is built to
 * match (held against the exact reference, an independent computation), power never positive,
 * symmetry and homogeneity. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "random.h"
#include "contact_internal.h"

#define PI 3.14159265358979323846

typedef void (*law_fn)(const contact_shape *, double, double, double, double *);

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;

/* Circle, isotropic, h = 0: F = -fN v/(u + b|aw|), Mz = -m0 fNa aw/(|aw| + c u) (docs/model.md). */
static void check_pade_circle(double p, double b, double m0, double c, const char *name)
{
    contact_shape sh;
    contact_shape_init(&sh, 1.0, p);
    double worst_f = 0, worst_m = 0;
    for (int it = 0; it < 20000; it++) {
        const double s = exp(4.0 * random_normal(&rng));
        const double v1 = random_normal(&rng) * s, v2 = random_normal(&rng) * s;
        const double aw = random_normal(&rng);
        double m[CONTACT_NMOMENTS];
        contact_pade_moments(&sh, v1, v2, aw, m);
        const double u = hypot(v1, v2);
        worst_f = fmax(worst_f, fabs(m[0] - v1 / (u + b * fabs(aw))));
        worst_f = fmax(worst_f, fabs(m[1] - v2 / (u + b * fabs(aw))));
        worst_m = fmax(worst_m, fabs((m[2] - m[3]) + m0 * aw / (fabs(aw) + c * u)));
    }
    CHECK(worst_f <= 1e-14, "%s: Pade force off docs/model.md's by %.3g", name, worst_f);
    CHECK(worst_m <= 1e-14, "%s: Pade torque off docs/model.md's by %.3g", name, worst_m);
}

/* Circle, isotropic: F = -fN v/sqrt(u^2 + rho^2 aw^2), Mz = -fNa rho^2 aw/sqrt(...), rho = m0. */
static void check_ellipsoid_circle(double p, double rho, const char *name)
{
    contact_shape sh;
    contact_shape_init(&sh, 1.0, p);
    double worst = 0;
    for (int it = 0; it < 20000; it++) {
        const double v1 = random_normal(&rng), v2 = random_normal(&rng), aw = random_normal(&rng);
        double m[CONTACT_NMOMENTS];
        contact_ellipsoid_moments(&sh, v1, v2, aw, m);
        const double d = sqrt(v1 * v1 + v2 * v2 + rho * rho * aw * aw);
        worst = fmax(worst, fabs(m[0] - v1 / d));
        worst = fmax(worst, fabs(m[1] - v2 / d));
        worst = fmax(worst, fabs((m[2] - m[3]) + rho * rho * aw / d));
    }
    CHECK(worst <= 1e-14, "%s: ellipsoid off its formula by %.3g", name, worst);
}

/* The limits the Pade law matches, against the exact moments of the same shape. */
static void check_pade_limits(double aspect, double p, const char *name)
{
    contact_shape sh;
    contact_shape_init(&sh, aspect, p);
    double mp[CONTACT_NMOMENTS], me[CONTACT_NMOMENTS];
    for (int sg = -1; sg <= 1; sg += 2) {
        /* pure spin: values */
        contact_pade_moments(&sh, 0.0, 0.0, sg * 1.0, mp);
        contact_moments_exact(&sh, 0.0, 0.0, sg * 1.0, me);
        for (int k = 0; k < CONTACT_NMOMENTS; k++)
            CHECK_NEAR(mp[k], me[k], 1e-10, name);
    }
    for (int it = 0; it < 12; it++) {
        const double al = 2.0 * PI * (it + 0.3) / 12.0, c = cos(al), s = sin(al);
        /* near pure spin: slopes of m0, m1, m6, m7 (next terms O(eps^2)) */
        const double eps = 1e-6;
        contact_pade_moments(&sh, eps * c, eps * s, 1.0, mp);
        contact_moments_exact(&sh, eps * c, eps * s, 1.0, me);
        const int lin[4] = {0, 1, 6, 7};
        for (int k = 0; k < 4; k++)
            CHECK_NEAR(mp[lin[k]] / eps, me[lin[k]] / eps, 1e-5, name);
        /* a slip whose square underflows (2.4e-162 against the spin: the law's ratio u^3/Q
         * was 0/0) still gives the pure-spin limit plus its slope */
        contact_pade_moments(&sh, 2.4e-162 * c, 2.4e-162 * s, 1.0, mp);
        contact_pade_moments(&sh, 0.0, 0.0, 1.0, me);
        for (int k = 0; k < CONTACT_NMOMENTS; k++)
            CHECK(isfinite(mp[k]) && fabs(mp[k] - me[k]) <= 1e-15, "%s: m%d = %g at a slip of "
                  "2.4e-162 against %g at pure spin", name, k, mp[k], me[k]);
        /* m4 is second order there: compare m4/eps^2 */
        const double e4 = 1e-4, e2 = 1e-3;
        contact_pade_moments(&sh, e4 * c, e4 * s, 1.0, mp);
        contact_moments_exact(&sh, e4 * c, e4 * s, 1.0, me);
        CHECK_NEAR(mp[4] / (e4 * e4), me[4] / (e4 * e4), 1e-4, name);
        /* pure sliding: values, exactly */
        contact_pade_moments(&sh, c, s, 0.0, mp);
        contact_moments_exact(&sh, c, s, 0.0, me);
        for (int k = 0; k < CONTACT_NMOMENTS; k++)
            CHECK_NEAR(mp[k], me[k], 1e-14, name);
        /* near pure sliding: first order of the torques m2, m3 (= m5) and m4; second order
         * of m6 */
        contact_pade_moments(&sh, c, s, eps, mp);
        contact_moments_exact(&sh, c, s, eps, me);
        CHECK_NEAR(mp[2] / eps, me[2] / eps, 1e-5, name);
        CHECK_NEAR(mp[3] / eps, me[3] / eps, 1e-5, name);
        CHECK_NEAR(mp[5] / eps, me[5] / eps, 1e-5, name);
        CHECK_NEAR(mp[4] / eps, me[4] / eps, 1e-5, name);
        contact_pade_moments(&sh, c, s, e2, mp);
        contact_moments_exact(&sh, c, s, e2, me);
        CHECK_NEAR(mp[6] / (e2 * e2), me[6] / (e2 * e2), 1e-3, name);
    }
}

/* Pure sliding with anisotropy and rolling shift: Mz = xbar F2, xbar = h a^2/(2(p+2)). */
static void check_rolling_arm(law_fn law, double aspect, double p, const char *name)
{
    contact_shape sh;
    contact_shape_init(&sh, aspect, p);
    shimmy_spot spot = {.a = 0.08, .b = 0.08 * aspect, .pressure = SHIMMY_PRESSURE_POWER,
                        .exponent = p, .f1 = 0.6, .f2 = 0.5, .h = 5.0, .N = 1e4, .delta = 0};
    const double xbar = spot.h * spot.a * spot.a / (2.0 * (p + 2.0));
    for (int it = 0; it < 16; it++) {
        const double al = 2.0 * PI * (it + 0.1) / 16.0;
        double m[CONTACT_NMOMENTS];
        law(&sh, 3.0 * cos(al), 3.0 * sin(al), 0.0, m);
        shimmy_contact_load L;
        contact_load_from_moments(&spot, m, &L);
        CHECK_NEAR(L.Mz, xbar * L.F2, 1e-12 * spot.N * spot.a, name);
        CHECK_NEAR(L.F1, -spot.f1 * spot.N * cos(al), 1e-9, name);
        CHECK_NEAR(L.F2, -spot.f2 * spot.N * sin(al), 1e-9, name);
    }
}

/* Friction never does positive work: the f1 and f2 parts of the power are each <= 0, for
 * every |h a| <= 1 (so for any friction tensor). Also parity and homogeneity. */
static void check_invariants(law_fn law, double aspect, double p, const char *name)
{
    contact_shape sh;
    contact_shape_init(&sh, aspect, p);
    double worst_power = 0, worst_sym = 0, worst_hom = 0;
    static const unsigned parity[CONTACT_NMOMENTS] = {1u, 2u, 4u, 4u, 7u, 4u, 2u, 2u};
    for (int it = 0; it < 40000; it++) {
        const double s = exp(3.0 * random_normal(&rng));
        const double v1 = random_normal(&rng) * s, v2 = random_normal(&rng) * s;
        const double aw = random_normal(&rng);
        double m[CONTACT_NMOMENTS], mf[CONTACT_NMOMENTS], ms[CONTACT_NMOMENTS];
        law(&sh, v1, v2, aw, m);
        const double q = sqrt(v1 * v1 + v2 * v2 + aw * aw);
        for (int hs = -1; hs <= 1; hs++) {
            const double A1 = m[0] * v1 - m[2] * aw + hs * (m[4] * v1 - m[6] * aw);
            const double A2 = m[1] * v2 + m[3] * aw + hs * (m[5] * v2 + m[7] * aw);
            worst_power = fmax(worst_power, fmax(-A1, -A2) / q);
        }
        const unsigned flip = (unsigned)(it % 8);
        law(&sh, flip & 1u ? -v1 : v1, flip & 2u ? -v2 : v2, flip & 4u ? -aw : aw, mf);
        const double sc = (it % 3 == 0) ? 7.3 : (it % 3 == 1) ? 1e-250 : 1e250;
        law(&sh, sc * v1, sc * v2, sc * aw, ms);
        for (int k = 0; k < CONTACT_NMOMENTS; k++) {
            const unsigned odd = parity[k] & flip;
            const double sg = ((odd & 1u) ^ ((odd >> 1) & 1u) ^ ((odd >> 2) & 1u)) ? -1.0 : 1.0;
            worst_sym = fmax(worst_sym, fabs(mf[k] - sg * m[k]));
            worst_hom = fmax(worst_hom, fabs(ms[k] - m[k]));
        }
    }
    CHECK(worst_power <= 1e-15, "%s: positive friction power %.3g", name, worst_power);
    CHECK(worst_sym <= 1e-14, "%s: parity broken by %.3g", name, worst_sym);
    CHECK(worst_hom <= 1e-14, "%s: not homogeneous of degree 0 (%.3g)", name, worst_hom);
}

/* The published error of the Pade law: a third of f N, not more (docs/model.md), over directions. */
static double worst_error(law_fn law, double aspect, double p)
{
    contact_shape sh;
    contact_shape_init(&sh, aspect, p);
    double worst = 0;
    for (int it = 0; it < 5000; it++) {
        const double v1 = random_normal(&rng), v2 = random_normal(&rng), aw = random_normal(&rng);
        double m[CONTACT_NMOMENTS], me[CONTACT_NMOMENTS];
        law(&sh, v1, v2, aw, m);
        contact_moments_exact(&sh, v1, v2, aw, me);
        for (int k = 0; k < 4; k++)
            worst = fmax(worst, fabs(m[k] - me[k]));
    }
    return worst;
}

/* A law prepared for one aspect, evaluated on a spot whose a(N), b(N) moved it: its spot
 * constants are kept for the prepared aspect only, so they must follow the spot. Pure spin
 * against the exact resultants of the moved spot (both laws are exact there, rolling shift
 * included); any direction against the law of a shape made for the moved aspect. */
static void check_moved_aspect(shimmy_friction_method method, const char *name)
{
    shimmy_spot spot = {.a = 0.08, .b = 0.06, .pressure = SHIMMY_PRESSURE_HERTZ,
                        .exponent = 0.5, .f1 = 0.6, .f2 = 0.5, .h = 5.0, .N = 1e4, .delta = 0.0};
    shimmy_friction *fr = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_friction_make(method, &spot, 0.4, 1.0, &fr, &err) == SHIMMY_OK, "%s: make: %s",
          name, err.message);
    if (!fr)
        return;
    shimmy_spot moved = spot;
    moved.b = 0.036; /* aspect 0.45 */
    shimmy_contact_load L, Le;
    shimmy_friction_eval(fr, &moved, 0.0, 0.0, -3.0, &L);
    CHECK(shimmy_contact_exact(&moved, 0.0, 0.0, -3.0, &Le, &err) == SHIMMY_OK, "%s: exact", name);
    const double fN = spot.f1 * spot.N;
    CHECK_NEAR(L.F1, Le.F1, 1e-9 * fN, name);
    CHECK_NEAR(L.F2, Le.F2, 1e-9 * fN, name);
    CHECK_NEAR(L.Mz, Le.Mz, 1e-9 * fN * spot.a, name);
    CHECK(fabs(Le.F2) > 1e-3 * fN, "%s: the rolling shift gives pure spin a side force", name);

    contact_shape sh;
    contact_shape_init(&sh, moved.b / moved.a, moved.exponent);
    double m[CONTACT_NMOMENTS];
    const double v1 = 0.7, v2 = -0.2, omega = 4.0;
    if (method == SHIMMY_FRICTION_PADE)
        contact_pade_moments(&sh, v1, v2, moved.a * omega, m);
    else
        contact_ellipsoid_moments(&sh, v1, v2, moved.a * omega, m);
    contact_load_from_moments(&moved, m, &Le);
    shimmy_friction_eval(fr, &moved, v1, v2, omega, &L);
    CHECK_NEAR(L.F1, Le.F1, 1e-12 * fN, name);
    CHECK_NEAR(L.F2, Le.F2, 1e-12 * fN, name);
    CHECK_NEAR(L.Mz, Le.Mz, 1e-12 * fN * spot.a, name);
    shimmy_friction_delete(fr);
}

int main(void)
{
    check_moved_aspect(SHIMMY_FRICTION_PADE, "pade, aspect moved by the load");
    check_moved_aspect(SHIMMY_FRICTION_ELLIPSOID, "ellipsoid, aspect moved by the load");

    check_pade_circle(0.0, 1.0, 2.0 / 3.0, 8.0 / 3.0, "pade uniform circle");
    check_pade_circle(0.5, 8.0 / (3.0 * PI), 3.0 * PI / 16.0, 15.0 * PI / 16.0,
                      "pade Hertz circle");
    check_ellipsoid_circle(0.0, 2.0 / 3.0, "ellipsoid uniform circle");
    check_ellipsoid_circle(0.5, 3.0 * PI / 16.0, "ellipsoid Hertz circle");

    check_pade_limits(1.0, 0.0, "pade limits uniform circle");
    check_pade_limits(1.0, 0.5, "pade limits Hertz circle");
    check_pade_limits(0.75, 0.5, "pade limits RG-1 spot");
    check_pade_limits(1.6, 2.0, "pade limits p = 2, aspect 1.6");
    check_pade_limits(0.3, 1.0, "pade limits p = 1, aspect 0.3");
    /* near-circles: the constants come from the quadrature, not the elliptic integrals */
    check_pade_limits(0.98, 0.5, "pade limits Hertz, aspect 0.98");
    check_pade_limits(1.03, 0.0, "pade limits uniform, aspect 1.03");

    /* ellipsoid: exact pure-spin torque on any spot */
    {
        contact_shape sh;
        contact_shape_init(&sh, 0.75, 0.5);
        double m[CONTACT_NMOMENTS], me[CONTACT_NMOMENTS];
        contact_ellipsoid_moments(&sh, 0.0, 0.0, 1.0, m);
        contact_moments_exact(&sh, 0.0, 0.0, 1.0, me);
        CHECK_NEAR(m[2] - m[3], me[2] - me[3], 1e-10, "ellipsoid pure-spin torque");
    }

    const double shapes[4][2] = {{1.0, 0.0}, {0.75, 0.5}, {1.6, 2.0}, {0.3, 1.0}};
    for (int s = 0; s < 4; s++) {
        char name[96];
        snprintf(name, sizeof name, "pade aspect %g p %g", shapes[s][0], shapes[s][1]);
        check_rolling_arm(contact_pade_moments, shapes[s][0], shapes[s][1], name);
        check_invariants(contact_pade_moments, shapes[s][0], shapes[s][1], name);
        snprintf(name, sizeof name, "ellipsoid aspect %g p %g", shapes[s][0], shapes[s][1]);
        check_rolling_arm(contact_ellipsoid_moments, shapes[s][0], shapes[s][1], name);
        check_invariants(contact_ellipsoid_moments, shapes[s][0], shapes[s][1], name);
    }

    const double ep = worst_error(contact_pade_moments, 1.0, 0.5);
    const double ee = worst_error(contact_ellipsoid_moments, 1.0, 0.5);
    printf("Hertz circle, worst moment error over 5000 directions: pade %.3f, ellipsoid %.3f\n",
           ep, ee);
    CHECK(ep > 0.05 && ep < 0.4, "pade error %.3g: docs/model.md says up to about a third", ep);
    CHECK(ee < ep, "ellipsoid (%.3g) expected closer than pade (%.3g) mid-range", ee, ep);
    return check_report("test_contact_laws");
}
