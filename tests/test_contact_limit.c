/* The limit surface W of a spot (src/contact_limit.c): the inverse of the law on the sphere of
 * slip directions (round trips from the ellipsoid's, a warm and a far-side start), the closed
 * forms of docs/model.md §2 on the boundary (pure spin of circles, pure sliding of ellipses with
 * and without the rolling shift), homogeneity, convexity of W and maximum dissipation for
 * isotropic friction, what holds and what does not for Kozlov's tensor law, the Pade law's
 * folded surface, Newton's iterations, and shimmy_friction_limit's checks of its arguments.
 * The figures the tolerances come from are printed and quoted beside each (RelWithDebInfo,
 * x86-64, gcc 12). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "random.h"
#include "contact_internal.h"

#define PI 3.14159265358979323846

static unsigned long long rng = 0xD1B54A32D192ED03ULL;

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double dist3(const double a[3], const double b[3])
{
    const double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrt(dot3(d, d));
}

static void unit3(double v[3])
{
    const double n = sqrt(dot3(v, v));
    for (int i = 0; i < 3; i++)
        v[i] /= n;
}

/* A direction uniform on the sphere. */
static void random_unit(double u[3])
{
    do {
        for (int i = 0; i < 3; i++)
            u[i] = random_normal(&rng);
    } while (dot3(u, u) < 1e-20);
    unit3(u);
}

/* u turned by exactly `angle` radians towards a random tangent direction. */
static void turned(const double u[3], double angle, double out[3])
{
    double t[3];
    do {
        random_unit(t);
        const double d = dot3(t, u);
        for (int i = 0; i < 3; i++)
            t[i] -= d * u[i];
    } while (dot3(t, t) < 1e-6);
    unit3(t);
    for (int i = 0; i < 3; i++)
        out[i] = cos(angle) * u[i] + sin(angle) * t[i];
}

/* A slip direction (v1, v2, a omega) for sample `it`: uniform for it % 4 == 0; within ~1 % of
 * the cone where the instantaneous centre crosses the spot's edge, hypot(v1 a/b, v2) = |a
 * omega|, for 1; close to pure spin for 2 and to pure sliding for 3 (down to ~3e-4 rad). */
static void slip_direction(double aspect, int it, double u[3])
{
    random_unit(u);
    switch (it % 4) {
    case 1:
        u[2] = copysign(hypot(u[0] / aspect, u[1]) * (1.0 + 0.01 * random_normal(&rng)), u[2]);
        break;
    case 2: {
        const double s = exp(-8.0 * random_uniform(&rng));
        u[0] *= s;
        u[1] *= s;
        break;
    }
    case 3:
        u[2] *= exp(-8.0 * random_uniform(&rng));
        break;
    default:
        break;
    }
    unit3(u);
}

/* A slip direction within ~5 % of the edge cone, mostly along the heading (|v2| small): where
 * the limit surface of a strongly anisotropic spot bends inwards. */
static void edge_band(double aspect, double u[3])
{
    random_unit(u);
    u[1] *= 0.3;
    u[2] = copysign(hypot(u[0] / aspect, u[1]) * (1.0 + 0.05 * random_normal(&rng)), u[2]);
    unit3(u);
}

/* The wrench s Phi(u) of the spot, in N, N, N m. */
static void wrench_of(const shimmy_friction *fr, const shimmy_spot *spot, const double u[3],
                      double s, double w[3])
{
    double phi[3];
    contact_limit_phi(fr, spot, u, phi);
    w[0] = s * spot->N * phi[0];
    w[1] = s * spot->N * phi[1];
    w[2] = s * spot->N * spot->a * phi[2];
}

/* A wrench of random direction in the dimensionless coordinates, of size `size` there. */
static void random_wrench(const shimmy_spot *spot, double size, double w[3])
{
    double d[3];
    random_unit(d);
    w[0] = size * d[0] * spot->N;
    w[1] = size * d[1] * spot->N;
    w[2] = size * d[2] * spot->N * spot->a;
}

/* How far phi(u) is off the ray of w: |l x phi| / (|l| |phi|) in the dimensionless
 * coordinates, and (side) the cosine of their angle, > 0 on the ray's side. */
static double off_ray(const shimmy_friction *fr, const shimmy_spot *spot, const double w[3],
                      const double u[3], double *side)
{
    const double l[3] = {w[0] / spot->N, w[1] / spot->N, w[2] / (spot->N * spot->a)};
    double phi[3];
    contact_limit_phi(fr, spot, u, phi);
    const double c[3] = {l[1] * phi[2] - l[2] * phi[1], l[2] * phi[0] - l[0] * phi[2],
                         l[0] * phi[1] - l[1] * phi[0]};
    const double n = sqrt(dot3(l, l) * dot3(phi, phi));
    *side = dot3(l, phi) / n;
    return sqrt(dot3(c, c)) / n;
}

static shimmy_friction *make(shimmy_friction_method method, const shimmy_spot *spot,
                             const char *name)
{
    shimmy_friction *fr = NULL;
    shimmy_error err = {0};
    const double aspect = spot->b / spot->a;
    CHECK(shimmy_friction_make(method, spot, aspect, aspect, &fr, &err) == SHIMMY_OK,
          "%s: make: %s", name, err.message);
    return fr;
}

/* ---- the spots ---- */

static shimmy_spot rg1(void) /* docs/model.md §5: Hertz, b/a = 0.75, h a = 0.4 */
{
    return (shimmy_spot){.a = 0.08, .b = 0.06, .pressure = SHIMMY_PRESSURE_HERTZ,
                         .exponent = 0.5, .f1 = 0.6, .f2 = 0.5, .h = 5.0, .N = 1e4,
                         .delta = 0.0};
}

static shimmy_spot hertz_circle(void) /* isotropic, no rolling shift */
{
    return (shimmy_spot){.a = 0.08, .b = 0.08, .pressure = SHIMMY_PRESSURE_HERTZ,
                         .exponent = 0.5, .f1 = 0.6, .f2 = 0.6, .h = 0.0, .N = 1e4,
                         .delta = 0.0};
}

static shimmy_spot uniform_long(void) /* b/a = 0.4, h a = 0.8, f2 > f1 */
{
    return (shimmy_spot){.a = 0.1, .b = 0.04, .pressure = SHIMMY_PRESSURE_UNIFORM,
                         .exponent = 0.0, .f1 = 0.5, .f2 = 0.7, .h = 8.0, .N = 5e3,
                         .delta = 0.0};
}

static shimmy_spot power2(void) /* p = 2, b/a = 1.25, h a = -0.32 */
{
    return (shimmy_spot){.a = 0.08, .b = 0.1, .pressure = SHIMMY_PRESSURE_POWER,
                         .exponent = 2.0, .f1 = 0.6, .f2 = 0.5, .h = -4.0, .N = 2e4,
                         .delta = 0.0};
}

/* ---- 1. round trips: wrench s Phi(u0) -> (rho, u) = (s, u0) ---- */

typedef struct {
    double rho, u; /* worst |rho - s| and |u - u0| */
    int failed;    /* contact_limit returned -1 */
} worst_t;

static void worst_add(worst_t *w, int rc, const contact_limit_point *p, double s,
                      const double u0[3])
{
    if (rc) {
        w->failed++;
        return;
    }
    w->rho = fmax(w->rho, fabs(p->rho - s));
    w->u = fmax(w->u, dist3(p->u, u0));
}

static void check_round_trip(shimmy_friction_method method, const shimmy_spot *spot,
                             const char *spot_name, int n, double tol_rho, double tol_u)
{
    char name[128];
    snprintf(name, sizeof name, "round trip, %s, %s", shimmy_friction_method_name(method),
             spot_name);
    shimmy_friction *fr = make(method, spot, name);
    if (!fr)
        return;
    worst_t cold = {0}, warm = {0}, far = {0};
    int same = 0; /* far-side starts that ended bit for bit where the ellipsoid's start did */
    for (int it = 0; it < n; it++) {
        double u0[3], w[3], start[3];
        slip_direction(spot->b / spot->a, it, u0);
        const double s = 0.2 + 1.3 * random_uniform(&rng);
        wrench_of(fr, spot, u0, s, w);
        contact_limit_point p;
        int rc = contact_limit(fr, spot, w, NULL, &p);
        worst_add(&cold, rc, &p, s, u0);
        const contact_limit_point pc = p;
        turned(u0, 0.05, start);
        rc = contact_limit(fr, spot, w, start, &p);
        worst_add(&warm, rc, &p, s, u0);
        const double opposite[3] = {-u0[0], -u0[1], -u0[2]};
        rc = contact_limit(fr, spot, w, opposite, &p);
        worst_add(&far, rc, &p, s, u0);
        same += p.rho == pc.rho && p.u[0] == pc.u[0] && p.u[1] == pc.u[1] &&
                p.u[2] == pc.u[2] && p.iterations == pc.iterations;
    }
    printf("%s (%d wrenches): worst |rho - s| / |u - u0|: ellipsoid start %.2e / %.2e, "
           "warm %.2e / %.2e, far side %.2e / %.2e (%d of those fell back on the ellipsoid's)\n",
           name, n, cold.rho, cold.u, warm.rho, warm.u, far.rho, far.u, same);
    CHECK(cold.failed == 0 && warm.failed == 0 && far.failed == 0,
          "%s: no ray found for %d, %d, %d wrenches (ellipsoid, warm, far start)", name,
          cold.failed, warm.failed, far.failed);
    CHECK(cold.rho <= tol_rho && cold.u <= tol_u, "%s, ellipsoid start: rho off %.3g, u off %.3g",
          name, cold.rho, cold.u);
    CHECK(warm.rho <= tol_rho && warm.u <= tol_u, "%s, warm start: rho off %.3g, u off %.3g",
          name, warm.rho, warm.u);
    CHECK(far.rho <= tol_rho && far.u <= tol_u, "%s, far-side start: rho off %.3g, u off %.3g",
          name, far.rho, far.u);
    shimmy_friction_delete(fr);
}

/* ---- 2. closed forms on the boundary ---- */

/* Circle, isotropic, h = 0, pure torque M: rho = |M| / (m0 f N a) (m0 = 3 pi/16 Hertz, 2/3
 * uniform) and pure spin u = (0, 0, -sign M); through shimmy_friction_limit too, whose
 * omega is u3 / a. */
static void check_pure_spin(shimmy_friction_method method, shimmy_pressure pressure, double p,
                            double m0, double tol)
{
    shimmy_spot spot = hertz_circle();
    spot.pressure = pressure;
    spot.exponent = p;
    char name[96];
    snprintf(name, sizeof name, "pure spin, %s, p = %g circle", shimmy_friction_method_name(method),
             p);
    shimmy_friction *fr = make(method, &spot, name);
    if (!fr)
        return;
    double worst_rho = 0, worst_u = 0;
    const double Ms[4] = {250.0, -250.0, 31.7, -612.0};
    for (int k = 0; k < 4; k++) {
        const double w[3] = {0.0, 0.0, Ms[k]};
        contact_limit_point pt;
        const int rc = contact_limit(fr, &spot, w, NULL, &pt);
        CHECK(rc == 0, "%s: M = %g: no ray", name, Ms[k]);
        const double want = fabs(Ms[k]) / (m0 * spot.f1 * spot.N * spot.a);
        const double u0[3] = {0.0, 0.0, Ms[k] > 0 ? -1.0 : 1.0};
        worst_rho = fmax(worst_rho, fabs(pt.rho - want) / want);
        worst_u = fmax(worst_u, dist3(pt.u, u0));
        shimmy_limit L;
        shimmy_error err = {0};
        CHECK(shimmy_friction_limit(fr, &spot, 0.0, 0.0, Ms[k], &L, &err) == SHIMMY_OK, "%s: %s",
              name, err.message);
        worst_rho = fmax(worst_rho, fabs(L.rho - want) / want);
        worst_u = fmax(worst_u, fabs(L.v1) + fabs(L.v2) + fabs(L.omega * spot.a - u0[2]));
    }
    printf("%s: relative rho error %.2e, direction error %.2e\n", name, worst_rho, worst_u);
    /* measured 2.3e-16 for both laws (the pole is a node of the table; the ellipsoid start
       is pure spin already) */
    CHECK(worst_rho <= tol, "%s: rho off the closed form by %.3g (relative)", name, worst_rho);
    CHECK(worst_u <= 1e-14, "%s: not pure spin (%.3g)", name, worst_u);
    shimmy_friction_delete(fr);
}

/* Ellipse, h = 0, a pure force along theta: its ray is pure sliding, |F| = N / sqrt(cos^2/f1^2
 * + sin^2/f2^2) on the boundary and u ~ -(cos/f1, sin/f2, 0). */
static void check_pure_force(shimmy_friction_method method, shimmy_spot spot,
                             const char *spot_name, double tol_rho, double tol_u)
{
    spot.h = 0.0;
    char name[128];
    snprintf(name, sizeof name, "pure force, %s, %s with h = 0",
             shimmy_friction_method_name(method), spot_name);
    shimmy_friction *fr = make(method, &spot, name);
    if (!fr)
        return;
    double worst_rho = 0, worst_u = 0;
    for (int k = 0; k < 24; k++) {
        const double th = 2.0 * PI * (k + 0.37) / 24.0, c = cos(th), s = sin(th);
        const double F = 0.3 * spot.N * (1.0 + k % 5);
        const double w[3] = {F * c, F * s, 0.0};
        contact_limit_point pt;
        const int rc = contact_limit(fr, &spot, w, NULL, &pt);
        CHECK(rc == 0, "%s: theta = %g: no ray", name, th);
        const double D = sqrt(c * c / (spot.f1 * spot.f1) + s * s / (spot.f2 * spot.f2));
        const double want = F * D / spot.N;
        double u0[3] = {-c / spot.f1, -s / spot.f2, 0.0};
        unit3(u0);
        worst_rho = fmax(worst_rho, fabs(pt.rho - want) / want);
        worst_u = fmax(worst_u, dist3(pt.u, u0));
    }
    printf("%s: relative rho error %.2e, direction error %.2e\n", name, worst_rho, worst_u);
    CHECK(worst_rho <= tol_rho, "%s: rho off the closed form by %.3g (relative)", name,
          worst_rho);
    CHECK(worst_u <= tol_u, "%s: slip direction off the closed form by %.3g", name, worst_u);
    shimmy_friction_delete(fr);
}

/* Pure sliding u0 with the rolling shift: Phi(u0) has F = -N (f1 u1, f2 u2) and Mz = xbar F2,
 * xbar = h a^2 / (2 (p + 2)), and maps back to u0 with rho = 1. */
static void check_pure_slide(shimmy_friction_method method, shimmy_spot spot,
                             const char *spot_name, double tol_w, double tol_rho, double tol_u)
{
    char name[128];
    snprintf(name, sizeof name, "pure slide, %s, %s", shimmy_friction_method_name(method),
             spot_name);
    shimmy_friction *fr = make(method, &spot, name);
    if (!fr)
        return;
    const double xbar = spot.h * spot.a * spot.a / (2.0 * (spot.exponent + 2.0));
    double worst_w = 0, worst_rho = 0, worst_u = 0, smallest_mz = INFINITY;
    for (int k = 0; k < 16; k++) {
        const double al = 2.0 * PI * (k + 0.21) / 16.0;
        const double u0[3] = {cos(al), sin(al), 0.0};
        double w[3];
        wrench_of(fr, &spot, u0, 1.0, w);
        const double F1 = -spot.N * spot.f1 * u0[0], F2 = -spot.N * spot.f2 * u0[1];
        worst_w = fmax(worst_w, fmax(fabs(w[0] - F1), fabs(w[1] - F2)) / spot.N);
        worst_w = fmax(worst_w, fabs(w[2] - xbar * F2) / (spot.N * spot.a));
        smallest_mz = fmin(smallest_mz, fabs(w[2]) / (spot.N * spot.a));
        contact_limit_point pt;
        const int rc = contact_limit(fr, &spot, w, NULL, &pt);
        CHECK(rc == 0, "%s: alpha = %g: no ray", name, al);
        worst_rho = fmax(worst_rho, fabs(pt.rho - 1.0));
        worst_u = fmax(worst_u, dist3(pt.u, u0));
    }
    printf("%s: wrench off F = -N f u, Mz = xbar F2 by %.2e N per N, rho error %.2e, direction "
           "error %.2e\n",
           name, worst_w, worst_rho, worst_u);
    CHECK(worst_w <= tol_w, "%s: pure-sliding wrench off its closed form by %.3g (per N)", name,
          worst_w);
    CHECK(smallest_mz > 1e-3, "%s: the rolling shift gives every slide a torque (%.3g)", name,
          smallest_mz);
    CHECK(worst_rho <= tol_rho, "%s: rho = 1 missed by %.3g", name, worst_rho);
    CHECK(worst_u <= tol_u, "%s: ray not the pure slide (%.3g)", name, worst_u);
    shimmy_friction_delete(fr);
}

/* ---- 3. homogeneity and the zero wrench ---- */

static void check_homogeneity(shimmy_friction_method method, const shimmy_spot *spot,
                              const char *spot_name, int n)
{
    char name[128];
    snprintf(name, sizeof name, "homogeneity, %s, %s", shimmy_friction_method_name(method),
             spot_name);
    shimmy_friction *fr = make(method, spot, name);
    if (!fr)
        return;
    const double cs[5] = {1e-3, 0.37, 2.0, 7.9, 1e4};
    double worst_rho = 0, worst_u = 0;
    int failed = 0;
    for (int it = 0; it < n; it++) {
        double w[3];
        random_wrench(spot, 0.5, w);
        contact_limit_point p0;
        if (contact_limit(fr, spot, w, NULL, &p0)) {
            failed++;
            continue;
        }
        for (int k = 0; k < 5; k++) {
            const double wc[3] = {cs[k] * w[0], cs[k] * w[1], cs[k] * w[2]};
            contact_limit_point p;
            if (contact_limit(fr, spot, wc, NULL, &p)) {
                failed++;
                continue;
            }
            worst_rho = fmax(worst_rho, fabs(p.rho / (cs[k] * p0.rho) - 1.0));
            worst_u = fmax(worst_u, dist3(p.u, p0.u));
        }
    }
    printf("%s: rho(c w) / (c rho(w)) - 1 up to %.2e, u moved by %.2e\n", name, worst_rho,
           worst_u);
    CHECK(failed == 0, "%s: no ray for %d wrenches", name, failed);
    /* measured 6e-15 and 5e-13 (the round trip's accuracy: lh is rounded differently) */
    CHECK(worst_rho <= 1e-13, "%s: rho not homogeneous of degree 1 (%.3g)", name, worst_rho);
    CHECK(worst_u <= 1e-10, "%s: direction depends on the wrench's size (%.3g)", name, worst_u);
    const double zero[3] = {0.0, 0.0, 0.0};
    contact_limit_point p = {.rho = -1.0};
    CHECK(contact_limit(fr, spot, zero, NULL, &p) == 0 && p.rho == 0.0,
          "%s: zero wrench: rho %g", name, p.rho);
    CHECK(fabs(dot3(p.u, p.u) - 1.0) <= 1e-15, "%s: zero wrench: u not a unit vector", name);
    shimmy_limit L = {.rho = -1.0};
    shimmy_error err = {0};
    CHECK(shimmy_friction_limit(fr, spot, 0.0, 0.0, 0.0, &L, &err) == SHIMMY_OK && L.rho == 0.0,
          "%s: zero wrench through shimmy_friction_limit: rho %g (%s)", name, L.rho, err.message);
    shimmy_friction_delete(fr);
}

/* ---- 4. convexity, maximum dissipation, uniqueness ---- */

typedef struct {
    double far, near;    /* max rho - 1 of midpoints: independent pairs, pairs 0.02 rad apart */
    int outside;         /* midpoints with rho > 1 + tol */
    double dissipation;  /* max -u1 . (phi(u2) - phi(u1)): <= 0 is maximum dissipation */
    int failed;          /* no ray */
    double where[3];     /* the midpoint furthest outside */
} convexity_t;

/* Midpoints of n pairs of boundary points Phi(u1), Phi(u2): half independent, half 0.02 rad
 * apart on the sphere (there curvature alone keeps the midpoint inside: rho - 1 ~ -1e-5);
 * u1 from slip_direction for half the pairs, from edge_band for the other half. */
static convexity_t midpoints(const shimmy_friction *fr, const shimmy_spot *spot, int n,
                             double tol)
{
    convexity_t c = {.far = -1.0, .near = -1.0, .dissipation = -INFINITY};
    double most = -1.0;
    for (int it = 0; it < n; it++) {
        double u1[3], u2[3], w1[3], w2[3];
        if ((it / 2) % 2)
            edge_band(spot->b / spot->a, u1);
        else
            slip_direction(spot->b / spot->a, it / 4, u1);
        if (it % 2)
            turned(u1, 0.02, u2);
        else
            random_unit(u2);
        wrench_of(fr, spot, u1, 1.0, w1);
        wrench_of(fr, spot, u2, 1.0, w2);
        const double d[3] = {(w2[0] - w1[0]) / spot->N, (w2[1] - w1[1]) / spot->N,
                             (w2[2] - w1[2]) / (spot->N * spot->a)};
        c.dissipation = fmax(c.dissipation, -dot3(u1, d));
        const double wm[3] = {0.5 * (w1[0] + w2[0]), 0.5 * (w1[1] + w2[1]),
                              0.5 * (w1[2] + w2[2])};
        contact_limit_point p;
        if (contact_limit(fr, spot, wm, NULL, &p)) {
            c.failed++;
            continue;
        }
        if (it % 2)
            c.near = fmax(c.near, p.rho - 1.0);
        else
            c.far = fmax(c.far, p.rho - 1.0);
        if (p.rho > 1.0 + tol)
            c.outside++;
        if (p.rho - 1.0 > most) {
            most = p.rho - 1.0;
            memcpy(c.where, wm, sizeof wm);
        }
    }
    return c;
}

/* The rays of wrench w from `starts` random starts against the ray from the ellipsoid's
 * start: worst distance between rays found (each satisfies the ray condition, or
 * contact_limit would have failed), and their gauges' spread. */
static double spread_of(const shimmy_friction *fr, const shimmy_spot *spot, const double w[3],
                        int starts, double *rho_spread, int *failed)
{
    contact_limit_point p0;
    if (contact_limit(fr, spot, w, NULL, &p0)) {
        (*failed)++;
        return 0.0;
    }
    double worst = 0;
    for (int k = 0; k < starts; k++) {
        double st[3];
        random_unit(st);
        contact_limit_point p;
        if (contact_limit(fr, spot, w, st, &p)) {
            (*failed)++;
            continue;
        }
        worst = fmax(worst, dist3(p.u, p0.u));
        *rho_spread = fmax(*rho_spread, fabs(p.rho - p0.rho));
    }
    return worst;
}

static double multistart_spread(const shimmy_friction *fr, const shimmy_spot *spot, int n,
                                int starts, double *rho_spread, int *failed)
{
    double worst = 0;
    *rho_spread = 0;
    *failed = 0;
    for (int it = 0; it < n; it++) {
        double w[3];
        random_wrench(spot, 0.5, w);
        worst = fmax(worst, spread_of(fr, spot, w, starts, rho_spread, failed));
    }
    return worst;
}

/* Isotropic f: Phi = -grad D, D the dissipation rate, so W is convex and the slip direction
 * is its outward normal: u1 . (phi(u2) - phi(u1)) >= 0 for every pair (maximum dissipation).
 * tol_mid bounds the midpoints' rho - 1, tol_diss the dissipation inequality's violation. */
static void check_isotropic(shimmy_friction_method method, const shimmy_spot *spot,
                            const char *spot_name, int n, double tol_mid, double tol_diss)
{
    char name[128];
    snprintf(name, sizeof name, "convexity, %s, %s", shimmy_friction_method_name(method),
             spot_name);
    shimmy_friction *fr = make(method, spot, name);
    if (!fr)
        return;
    const convexity_t c = midpoints(fr, spot, n, tol_mid);
    double rs;
    int failed;
    const double spread = multistart_spread(fr, spot, n / 20, 10, &rs, &failed);
    printf("%s: %d midpoints: max rho - 1 %.2e (pairs 0.02 rad apart %.2e), %d outside; "
           "max dissipation violated by %.2e; rays from 10 starts %d times: spread %.2e\n",
           name, n, c.far, c.near, c.outside, c.dissipation, n / 20, spread);
    CHECK(c.failed == 0 && failed == 0, "%s: no ray for %d + %d wrenches", name, c.failed,
          failed);
    CHECK(c.outside == 0, "%s: %d of %d midpoints of boundary points outside W (worst rho - 1 "
          "%.3g)", name, c.outside, n, fmax(c.far, c.near));
    CHECK(c.near < 0.0, "%s: nearby boundary points' midpoints not strictly inside (%.3g)", name,
          c.near);
    CHECK(c.dissipation <= tol_diss, "%s: slip direction not normal to W: maximum dissipation "
          "violated by %.3g", name, c.dissipation);
    CHECK(spread <= 1e-10, "%s: rays from different starts differ by %.3g", name, spread);
    shimmy_friction_delete(fr);
}

/* Kozlov's tensor law, f1 != f2: not of gradient form. On RG-1 (f1/f2 = 1.2) W is still
 * convex as far as midpoints show, the inverse is unique, but the slip direction is not the
 * normal of W (maximum dissipation fails, by ~1e-3 of N). On a strongly anisotropic spot
 * (f1/f2 = 9) W is not convex: midpoints of boundary points lie outside it, on rays whose
 * inverse is unique, so the gauge there is unambiguous. */
static void check_anisotropic(shimmy_friction_method method, int n)
{
    const shimmy_spot spot = rg1();
    char name[128];
    snprintf(name, sizeof name, "anisotropic, %s, RG-1", shimmy_friction_method_name(method));
    shimmy_friction *fr = make(method, &spot, name);
    if (!fr)
        return;
    const convexity_t c = midpoints(fr, &spot, n, 1e-9);
    double rs;
    int failed;
    const double spread = multistart_spread(fr, &spot, n / 20, 10, &rs, &failed);
    printf("%s: %d midpoints: max rho - 1 %.2e (pairs 0.02 rad apart %.2e), %d outside; "
           "max dissipation violated by %.2e; rays from 10 starts %d times: spread %.2e\n",
           name, n, c.far, c.near, c.outside, c.dissipation, n / 20, spread);
    CHECK(c.failed == 0 && failed == 0, "%s: no ray for %d + %d wrenches", name, c.failed,
          failed);
    CHECK(c.outside == 0, "%s: %d of %d midpoints outside W (worst rho - 1 %.3g)", name,
          c.outside, n, fmax(c.far, c.near));
    CHECK(spread <= 1e-10 && rs <= 1e-10, "%s: rays from different starts differ by %.3g "
          "(gauges by %.3g)", name, spread, rs);
    /* measured 8e-4 (exact, 2000 pairs), 1.8e-3 (table, 6000 pairs) */
    CHECK(c.dissipation > 1e-4, "%s: maximum dissipation holds (%.3g): the tensor law would "
          "be associated", name, c.dissipation);
    shimmy_friction_delete(fr);

    shimmy_spot strong = spot;
    strong.f1 = 0.9;
    strong.f2 = 0.1;
    snprintf(name, sizeof name, "anisotropic, %s, RG-1 with f1 = 0.9, f2 = 0.1",
             shimmy_friction_method_name(method));
    fr = make(method, &strong, name);
    if (!fr)
        return;
    const convexity_t cs = midpoints(fr, &strong, n, 1e-6);
    double srs = 0;
    int sfailed = 0;
    const double sspread = spread_of(fr, &strong, cs.where, 40, &srs, &sfailed);
    printf("%s: %d midpoints: max rho - 1 %.2e (pairs 0.02 rad apart %.2e), %d beyond "
           "rho = 1 + 1e-6; the worst one's ray from 40 starts: spread %.2e (gauge %.2e)\n",
           name, n, cs.far, cs.near, cs.outside, sspread, srs);
    /* measured: 10 % (exact, 2000 pairs) and 11 % (table, 6000) of the midpoints beyond
       1 + 1e-6, the worst at rho - 1 = 3e-3 and 6e-3 */
    CHECK(cs.outside >= n / 100 && fmax(cs.far, cs.near) > 1e-3,
          "%s: %d midpoints outside W (worst rho - 1 %.3g): W convex after all?", name,
          cs.outside, fmax(cs.far, cs.near));
    CHECK(sfailed == 0 && sspread <= 1e-10 && srs <= 1e-10,
          "%s: the outside midpoint's ray is not unique (spread %.3g, gauge %.3g, %d failed)",
          name, sspread, srs, sfailed);
    shimmy_friction_delete(fr);
}

/* ---- 5. the Pade law: a folded surface ---- */

/* For the Pade law Phi/|Phi| is not one-to-one on RG-1's spot: wrenches Phi(u0) (rho = 1 by
 * u0) whose ray from the ellipsoid start is another direction u1, with phi(u1) on the same
 * ray, same side, and a different gauge. Both rays are checked here independently of the
 * solver's convergence test. Also prints the midpoint test (W not convex). */
static void check_pade_folds(int n)
{
    const shimmy_spot spot = rg1();
    shimmy_friction *fr = make(SHIMMY_FRICTION_PADE, &spot, "pade, RG-1");
    if (!fr)
        return;
    int two = 0, failed = 0;
    double worst = 0, worst_off = 0, rho_min = INFINITY, rho_max = -INFINITY;
    for (int it = 0; it < n; it++) {
        double u0[3], w[3];
        random_unit(u0);
        wrench_of(fr, &spot, u0, 1.0, w);
        contact_limit_point p;
        if (contact_limit(fr, &spot, w, NULL, &p)) {
            failed++;
            continue;
        }
        const double d = dist3(p.u, u0);
        worst = fmax(worst, d);
        if (d <= 1e-2)
            continue;
        double side0, side1;
        const double off0 = off_ray(fr, &spot, w, u0, &side0);
        const double off1 = off_ray(fr, &spot, w, p.u, &side1);
        worst_off = fmax(worst_off, fmax(off0, off1));
        if (off0 <= 1e-10 && off1 <= 1e-10 && side0 > 0.99 && side1 > 0.99 &&
            fabs(p.rho - 1.0) > 1e-3) {
            two++;
            rho_min = fmin(rho_min, p.rho);
            rho_max = fmax(rho_max, p.rho);
        }
    }
    const convexity_t c = midpoints(fr, &spot, n, 1e-6);
    printf("pade, RG-1: %d of %d wrenches Phi(u0) with a second ray u1 (|u1 - u0| up to %.3f, "
           "both off the ray by <= %.1e, gauge of u1 in [%.4f, %.4f] against 1 for u0); %d "
           "failed; midpoints: %d of %d beyond rho = 1 + 1e-6 (worst %.3f)\n",
           two, n, worst, worst_off, rho_min, rho_max, failed, c.outside, n,
           fmax(c.far, c.near));
    /* measured: 35 of 5000 (0.7 %), |u1 - u0| up to 0.098, gauges 1.009 .. 1.078 */
    CHECK(two >= 3, "pade, RG-1: only %d wrenches with two rays found in %d (was 0.7 %%)", two,
          n);
    CHECK(failed == 0, "pade, RG-1: no ray for %d wrenches", failed);
    shimmy_friction_delete(fr);
}

/* ---- 6. shimmy_friction_limit: arguments and outputs ---- */

static void check_limit_errors(void)
{
    const shimmy_spot spot = rg1();
    shimmy_friction *fr = make(SHIMMY_FRICTION_TABLE, &spot, "errors");
    if (!fr)
        return;
    struct {
        shimmy_spot spot;
        double F1, F2, Mz;
        const char *names; /* what the message must name */
        const char *what;
    } bad[6];
    for (int k = 0; k < 6; k++) {
        bad[k].spot = spot;
        bad[k].F1 = 1000.0;
        bad[k].F2 = -500.0;
        bad[k].Mz = 20.0;
    }
    bad[0].spot.N = 0.0;
    bad[0].names = "N = 0";
    bad[0].what = "unloaded spot";
    bad[1].F1 = NAN;
    bad[1].names = "wrench";
    bad[1].what = "NaN force";
    bad[2].Mz = INFINITY;
    bad[2].names = "finite";
    bad[2].what = "infinite torque";
    bad[3].spot.h = 20.0; /* h a = 1.6 */
    bad[3].names = "|h| a";
    bad[3].what = "h a > 1";
    bad[4].spot.a = -0.08;
    bad[4].names = "a = -0.08";
    bad[4].what = "negative a";
    bad[5].spot.f2 = NAN;
    bad[5].names = "f2";
    bad[5].what = "NaN f2";
    for (int k = 0; k < 6; k++) {
        shimmy_error err = {0};
        shimmy_limit L;
        const int rc =
            shimmy_friction_limit(fr, &bad[k].spot, bad[k].F1, bad[k].F2, bad[k].Mz, &L, &err);
        CHECK(rc == SHIMMY_EINVAL && err.status == SHIMMY_EINVAL, "%s: status %d", bad[k].what,
              rc);
        CHECK(err.message[0] != '\0' && strstr(err.message, bad[k].names),
              "%s: message '%s' does not name '%s'", bad[k].what, err.message, bad[k].names);
        CHECK(shimmy_friction_limit(fr, &bad[k].spot, bad[k].F1, bad[k].F2, bad[k].Mz, &L,
                                    NULL) == SHIMMY_EINVAL,
              "%s: status without an error record", bad[k].what);
    }
    {
        shimmy_error err = {0};
        shimmy_limit L;
        shimmy_friction_limit(fr, &bad[2].spot, 1.0, 2.0, -INFINITY, &L, &err);
        CHECK(strstr(err.message, "limit surface") != NULL, "message '%s' says where",
              err.message);
    }

    /* good calls: the contact_limit ray, v1^2 + v2^2 + (a omega)^2 = 1, delta ignored */
    shimmy_spot soft = spot;
    soft.delta = 0.05;
    double worst_norm = 0, worst_same = 0;
    int mismatched = 0;
    for (int it = 0; it < 200; it++) {
        double w[3];
        random_wrench(&spot, 0.3 + random_uniform(&rng), w);
        contact_limit_point p;
        shimmy_limit L, Ls;
        shimmy_error err = {0};
        CHECK(contact_limit(fr, &spot, w, NULL, &p) == 0, "limit: no ray");
        CHECK(shimmy_friction_limit(fr, &spot, w[0], w[1], w[2], &L, &err) == SHIMMY_OK,
              "limit: %s", err.message);
        CHECK(shimmy_friction_limit(fr, &soft, w[0], w[1], w[2], &Ls, &err) == SHIMMY_OK,
              "limit, delta > 0: %s", err.message);
        worst_norm = fmax(worst_norm, fabs(L.v1 * L.v1 + L.v2 * L.v2 +
                                           (spot.a * L.omega) * (spot.a * L.omega) - 1.0));
        worst_same = fmax(worst_same, fabs(L.rho - p.rho) + fabs(L.v1 - p.u[0]) +
                                          fabs(L.v2 - p.u[1]) + fabs(L.omega * spot.a - p.u[2]));
        if (L.rho != Ls.rho || L.v1 != Ls.v1 || L.v2 != Ls.v2 || L.omega != Ls.omega ||
            L.iterations != Ls.iterations || L.iterations != p.iterations)
            mismatched++;
    }
    CHECK(worst_norm <= 1e-15, "limit: (v1, v2, a omega) not a unit vector (%.3g)", worst_norm);
    CHECK(worst_same <= 1e-15, "limit: not contact_limit's ray (%.3g)", worst_same);
    CHECK(mismatched == 0, "limit: %d results changed with delta (W is the sharp law's)",
          mismatched);
    shimmy_friction_delete(fr);
}

/* ---- 7. Newton's iterations from the ellipsoid's start ---- */

static void check_iterations(int n)
{
    const shimmy_spot spot = rg1();
    shimmy_friction *fr = make(SHIMMY_FRICTION_TABLE, &spot, "iterations");
    if (!fr)
        return;
    long sum[2] = {0, 0};
    int most[2] = {0, 0}, failed = 0;
    for (int it = 0; it < n; it++) {
        for (int kind = 0; kind < 2; kind++) {
            double w[3];
            if (kind == 0) { /* wrench directions uniform in (F1/N, F2/N, Mz/(N a)) */
                random_wrench(&spot, 0.4, w);
            } else { /* rays of slip directions uniform on the sphere */
                double u[3];
                random_unit(u);
                wrench_of(fr, &spot, u, 0.7, w);
            }
            contact_limit_point p;
            if (contact_limit(fr, &spot, w, NULL, &p)) {
                failed++;
                continue;
            }
            sum[kind] += p.iterations;
            if (p.iterations > most[kind])
                most[kind] = p.iterations;
        }
    }
    printf("iterations, table, RG-1, ellipsoid start, %d wrenches each: uniform wrench "
           "directions mean %.2f max %d; rays of uniform slip directions mean %.2f max %d\n",
           n, (double)sum[0] / n, most[0], (double)sum[1] / n, most[1]);
    CHECK(failed == 0, "iterations: no ray for %d wrenches", failed);
    /* measured: means 3.8 and 3.8, max 6 and 6 */
    CHECK(most[0] <= 12 && most[1] <= 12, "iterations: up to %d and %d Newton steps", most[0],
          most[1]);
    CHECK((double)sum[0] / n <= 6.0 && (double)sum[1] / n <= 6.0, "iterations: means %.3g, %.3g",
          (double)sum[0] / n, (double)sum[1] / n);
    shimmy_friction_delete(fr);
}

int main(void)
{
    const clock_t t0 = clock();
    const shimmy_spot s_rg1 = rg1(), s_circle = hertz_circle(), s_long = uniform_long(),
                      s_pow = power2();

    /* 1. Measured worst |rho - s|: 1.0e-13 (table), 1.0e-13 (exact); |u - u0|: 1.6e-12
       (table), 2.1e-12 (exact), both on the uniform b/a 0.4 spot; 0.5e-12 and less on the
       others. Every far-side start falls back on the ellipsoid's. */
    check_round_trip(SHIMMY_FRICTION_TABLE, &s_rg1, "RG-1", 3000, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_TABLE, &s_circle, "Hertz circle", 3000, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_TABLE, &s_long, "uniform b/a 0.4", 3000, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_TABLE, &s_pow, "p = 2", 3000, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_EXACT, &s_rg1, "RG-1", 600, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_EXACT, &s_circle, "Hertz circle", 600, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_EXACT, &s_long, "uniform b/a 0.4", 600, 1e-11, 1e-10);
    check_round_trip(SHIMMY_FRICTION_EXACT, &s_pow, "p = 2", 600, 1e-11, 1e-10);

    /* 2. The table is exact at pure spin (a node) but not in pure sliding: measured 8.5e-6
       (relative rho) and 7.2e-6 (direction) on pure forces, 3.6e-6 N per N on the wrench */
    check_pure_spin(SHIMMY_FRICTION_EXACT, SHIMMY_PRESSURE_HERTZ, 0.5, 3.0 * PI / 16.0, 1e-13);
    check_pure_spin(SHIMMY_FRICTION_TABLE, SHIMMY_PRESSURE_HERTZ, 0.5, 3.0 * PI / 16.0, 1e-13);
    check_pure_spin(SHIMMY_FRICTION_EXACT, SHIMMY_PRESSURE_UNIFORM, 0.0, 2.0 / 3.0, 1e-13);
    check_pure_spin(SHIMMY_FRICTION_TABLE, SHIMMY_PRESSURE_UNIFORM, 0.0, 2.0 / 3.0, 1e-13);
    check_pure_force(SHIMMY_FRICTION_EXACT, s_rg1, "RG-1", 1e-13, 1e-12);
    check_pure_force(SHIMMY_FRICTION_TABLE, s_rg1, "RG-1", 3e-5, 3e-5);
    check_pure_force(SHIMMY_FRICTION_EXACT, s_long, "uniform b/a 0.4", 1e-13, 1e-12);
    check_pure_force(SHIMMY_FRICTION_TABLE, s_long, "uniform b/a 0.4", 3e-5, 3e-5);
    check_pure_slide(SHIMMY_FRICTION_EXACT, s_rg1, "RG-1", 1e-14, 1e-12, 1e-11);
    check_pure_slide(SHIMMY_FRICTION_TABLE, s_rg1, "RG-1", 2e-5, 1e-12, 1e-11);
    check_pure_slide(SHIMMY_FRICTION_EXACT, s_long, "uniform b/a 0.4", 1e-14, 1e-12, 1e-11);
    check_pure_slide(SHIMMY_FRICTION_EXACT, s_pow, "p = 2", 1e-14, 1e-12, 1e-11);
    check_pure_slide(SHIMMY_FRICTION_TABLE, s_pow, "p = 2", 2e-5, 1e-12, 1e-11);

    /* 3 */
    check_homogeneity(SHIMMY_FRICTION_TABLE, &s_rg1, "RG-1", 300);
    check_homogeneity(SHIMMY_FRICTION_EXACT, &s_pow, "p = 2", 60);

    /* 4. Isotropic: measured max -u1 . (phi(u2) - phi(u1)) = -2.4e-5 (circle) and -1.4e-5
       (RG-1 shape), both laws: no violation of maximum dissipation, the pairs 0.02 rad apart
       keeping a margin; no midpoint outside, rho - 1 <= -5.7e-6 for those pairs */
    shimmy_spot iso = s_rg1;
    iso.f2 = iso.f1;
    check_isotropic(SHIMMY_FRICTION_EXACT, &s_circle, "Hertz circle", 1000, 1e-10, 1e-12);
    check_isotropic(SHIMMY_FRICTION_EXACT, &iso, "RG-1 with f2 = f1", 1000, 1e-10, 1e-12);
    check_isotropic(SHIMMY_FRICTION_TABLE, &s_circle, "Hertz circle", 6000, 1e-9, 1e-7);
    check_isotropic(SHIMMY_FRICTION_TABLE, &iso, "RG-1 with f2 = f1", 6000, 1e-9, 1e-7);
    check_anisotropic(SHIMMY_FRICTION_EXACT, 2000);
    check_anisotropic(SHIMMY_FRICTION_TABLE, 6000);

    /* 5 */
    check_pade_folds(5000);

    /* 6, 7 */
    check_limit_errors();
    check_iterations(5000);

    printf("run time %.2f s\n", (double)(clock() - t0) / CLOCKS_PER_SEC);
    return check_report("test_contact_limit");
}
