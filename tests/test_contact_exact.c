/* Exact contact engine against docs/model.md's closed forms and an independent quadrature.
 *
 * Closed forms: Contensou-Zhuravlev phi(k), m(k) for the circle (uniform and Hertz), pure spin,
 * pure sliding, My. Independent quadrature: written here from the law's definition, in polar
 * coordinates about the instantaneous centre P (P inside) or about the spot centre (P outside),
 * physical coordinates, numerical radial integrals: it shares no formula with contact_exact.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "contact_internal.h"
#include "shimmy.h"

#define PI 3.14159265358979323846

/* ---- complete elliptic integrals by the arithmetic-geometric mean (long double: the closed
 * forms below cancel, and the reference should not be the weaker side) ---- */
typedef long double ld;

static void ellip_KE(ld k, ld *K, ld *E)
{
    ld a = 1.0L, b = sqrtl((1.0L - k) * (1.0L + k)), c = k, sum = 0.5L * c * c, pw = 0.5L;
    for (int n = 0; n < 40 && fabsl(c) > 1e-20L; n++) {
        const ld an = 0.5L * (a + b);
        c = 0.5L * (a - b);
        b = sqrtl(a * b);
        a = an;
        pw *= 2.0L;
        sum += pw * c * c;
    }
    *K = 3.14159265358979323846264338327950288L / (2.0L * a);
    *E = *K * (1.0L - sum);
}

/* docs/model.md: phi(k), m(k) of the circle, isotropic, h = 0. */
static void contensou(int hertz, double kd, double *phi, double *m)
{
    const ld PIL = 3.14159265358979323846264338327950288L, k = kd, k2 = k * k;
    ld f, mm;
    if (hertz) {
        if (k == 1.0L) {
            f = 9.0L * PIL / 32.0L;
            mm = 9.0L * PIL / 128.0L;
        } else if (k < 1.0L) {
            f = 3.0L * PIL / 8.0L * (k - k * k2 / 4.0L);
            mm = 3.0L * PIL / 16.0L * (1.0L - k2 + 3.0L * k2 * k2 / 8.0L);
        } else {
            const ld as = asinl(1.0L / k), sq = sqrtl(k2 - 1.0L);
            f = 3.0L / (16.0L * k) * ((4.0L * k2 - k2 * k2) * as + (k2 + 2.0L) * sq);
            mm = 3.0L / 64.0L * ((3.0L * k2 * k2 - 8.0L * k2 + 8.0L) * as - 3.0L * (k2 - 2.0L) * sq);
        }
    } else {
        ld K, E;
        if (k == 1.0L) { /* K(1) is infinite: docs/model.md's values at k = 1 */
            f = 8.0L / (3.0L * PIL);
            mm = 8.0L / (9.0L * PIL);
        } else if (k < 1.0L) {
            ellip_KE(k, &K, &E);
            f = k > 0.0L ? 4.0L / (3.0L * PIL * k) * ((1.0L + k2) * E - (1.0L - k2) * K) : 0.0L;
            mm = 4.0L / (9.0L * PIL) * ((4.0L - 2.0L * k2) * E - (1.0L - k2) * K);
        } else {
            ellip_KE(1.0L / k, &K, &E);
            f = 4.0L / (3.0L * PIL) * ((1.0L + k2) * E - (k2 - 1.0L) * K);
            mm = 4.0L / (9.0L * PIL) *
                 ((4.0L * k - 2.0L * k2 * k) * E + ((2.0L * k2 - 3.0L) * (k2 - 1.0L) / k) * K);
        }
    }
    *phi = (double)f;
    *m = (double)mm;
}

static shimmy_spot spot_make(double a, double b, int pressure, double p, double f1, double f2,
                             double h, double N)
{
    shimmy_spot s;
    memset(&s, 0, sizeof s);
    s.a = a;
    s.b = b;
    s.pressure = (shimmy_pressure)pressure;
    s.exponent = p;
    s.f1 = f1;
    s.f2 = f2;
    s.h = h;
    s.N = N;
    s.delta = 0.0;
    return s;
}

static double worst_closed = 0.0;

static void note(double err, double *worst)
{
    if (err > *worst)
        *worst = err;
}

static void test_contensou(void)
{
    const double ks[] = {0.0, 1e-6, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999, 0.999999, 1.0,
                         1.000001, 1.001, 1.01, 1.1, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0, 100.0, 1000.0};
    const double angles[] = {0.0, 0.7, 2.0, -2.5};
    for (int hertz = 0; hertz <= 1; hertz++) {
        const double a = 0.08, N = 1e4, f = 0.55;
        shimmy_spot s = spot_make(a, a, hertz ? SHIMMY_PRESSURE_HERTZ : SHIMMY_PRESSURE_UNIFORM,
                                  hertz ? 0.5 : 0.0, f, f, 0.0, N);
        for (size_t i = 0; i < sizeof ks / sizeof *ks; i++) {
            for (size_t j = 0; j < sizeof angles / sizeof *angles; j++) {
                for (int sw = -1; sw <= 1; sw += 2) {
                    const double omega = sw * 3.0, u = ks[i] * a * fabs(omega);
                    const double v1 = u * cos(angles[j]), v2 = u * sin(angles[j]);
                    shimmy_contact_load L;
                    CHECK(shimmy_contact_exact(&s, v1, v2, omega, &L, NULL) == SHIMMY_OK, "exact");
                    double phi, m;
                    contensou(hertz, ks[i], &phi, &m);
                    const double fN = f * N;
                    const double eF1 = fabs(L.F1 + fN * phi * cos(angles[j])) / fN;
                    const double eF2 = fabs(L.F2 + fN * phi * sin(angles[j])) / fN;
                    const double eM = fabs(L.Mz + fN * a * m * sw) / (fN * a);
                    /* the uniform phi(k) form cancels as 1e-19/k at small k even in long double */
                    if (hertz || ks[i] >= 1e-3) {
                        note(eF1, &worst_closed);
                        note(eF2, &worst_closed);
                    }
                    /* docs/model.md: the k >= 1 forms of m cancel (~1e-5 at k = 1000 in double,
                     * ~1e-8 in long double): compare against f N a there. */
                    if (ks[i] <= 100.0)
                        note(eM, &worst_closed);
                    const double tolM = ks[i] <= 100.0 ? 1e-9 : 1e-6;
                    CHECK(eF1 <= 1e-9 && eF2 <= 1e-9,
                          "%s k=%g angle=%g omega=%g: F (%g, %g) vs phi=%.15g (err %g %g)",
                          hertz ? "hertz" : "uniform", ks[i], angles[j], omega, L.F1, L.F2, phi,
                          eF1, eF2);
                    CHECK(eM <= tolM, "%s k=%g angle=%g omega=%g: Mz %.15g vs m=%.15g (err %g)",
                          hertz ? "hertz" : "uniform", ks[i], angles[j], omega, L.Mz,
                          -fN * a * m * sw, eM);
                }
            }
        }
    }
}

/* ---- independent quadrature, physical coordinates in units of a ----
 * Moments m[8] as defined in contact_internal.h, straight from the law u = v/|v|. */

typedef struct {
    double A, p, v1, v2, w; /* aspect, exponent, kinematics with w = a omega */
} quad_case;

/* Legendre polynomial P_n(z), and its derivative in *dp. */
static double legendre(int n, double z, double *dp)
{
    double p0 = 1.0, p1 = z;
    for (int k = 2; k <= n; k++) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    *dp = n * (z * p1 - p0) / (z * z - 1.0);
    return p1;
}

static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), dp;
        for (int it = 0; it < 100; it++) {
            const double dz = legendre(n, z, &dp) / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        legendre(n, z, &dp);
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

static void add_point(double m[8], double xi1, double xi2, double u1, double u2, double wt)
{
    m[0] += wt * u1;
    m[1] += wt * u2;
    m[2] += wt * xi2 * u1;
    m[3] += wt * xi1 * u2;
    m[4] += wt * u1 * xi1;
    m[5] += wt * u2 * xi1;
    m[6] += wt * xi2 * u1 * xi1;
    m[7] += wt * xi1 * u2 * xi1;
}

/* P inside the ellipse: polar coordinates about P over the full circle of directions
 * (trapezoid, nt points), radial Gauss in z with r = r+ (1 - z^2). */
static void quad_about_P(const quad_case *c, int nt, int nr, double m[8])
{
    double zx[400], zw[400];
    gauss_legendre(nr, zx, zw);
    const double P1 = -c->v2 / c->w, P2 = c->v1 / c->w, A2 = c->A * c->A, sg = c->w > 0 ? 1 : -1;
    const double norm = (c->p + 1.0) / (PI * c->A);
    memset(m, 0, 8 * sizeof *m);
    const double g0 = P1 * P1 + P2 * P2 / A2 - 1.0; /* < 0 inside */
    for (int i = 0; i < nt; i++) {
        const double t = 2.0 * PI * i / nt, ct = cos(t), st = sin(t);
        const double al = ct * ct + st * st / A2, be = P1 * ct + P2 * st / A2;
        const double disc = sqrt(be * be - al * g0);
        const double rp = (-be + disc) / al, rm = (-be - disc) / al;
        const double u1 = -sg * st, u2 = sg * ct;
        for (int j = 0; j < nr; j++) {
            const double z = 0.5 * (zx[j] + 1.0), wz = 0.5 * zw[j];
            const double r = rp * (1.0 - z * z), dr = 2.0 * rp * z;
            const double one_s2 = al * (rp - r) * (r - rm);
            const double wt = norm * pow(one_s2, c->p) * r * dr * wz * (2.0 * PI / nt);
            add_point(m, P1 + r * ct, P2 + r * st, u1, u2, wt);
        }
    }
}

/* P outside (or at infinity): polar coordinates about the spot centre, rho = 1 - z^2. */
static void quad_about_centre(const quad_case *c, int nt, int nr, double m[8])
{
    double zx[400], zw[400];
    gauss_legendre(nr, zx, zw);
    const double norm = (c->p + 1.0) / (PI * c->A);
    memset(m, 0, 8 * sizeof *m);
    for (int i = 0; i < nt; i++) {
        const double t = 2.0 * PI * (i + 0.5) / nt, ct = cos(t), st = sin(t);
        for (int j = 0; j < nr; j++) {
            const double z = 0.5 * (zx[j] + 1.0), wz = 0.5 * zw[j];
            const double rho = 1.0 - z * z, drho = 2.0 * z;
            const double xi1 = rho * ct, xi2 = c->A * rho * st;
            const double s1 = c->v1 - c->w * xi2, s2 = c->v2 + c->w * xi1, sn = hypot(s1, s2);
            const double wt = norm * pow((1.0 - rho) * (1.0 + rho), c->p) * c->A * rho * drho * wz *
                              (2.0 * PI / nt);
            add_point(m, xi1, xi2, s1 / sn, s2 / sn, wt);
        }
    }
}

static double worst_quad = 0.0;

/* Exact vs quadrature for a case given by the image |Q| of P in the unit disc and its angle. */
static void compare_quad(double A, double p, double qabs, double qang, double w, int nt, int nr,
                         double tol)
{
    quad_case c = {A, p, 0, 0, w};
    /* Q = (P1, P2/A), P = (-v2/w, v1/w) */
    const double Q1 = qabs * cos(qang), Q2 = qabs * sin(qang);
    c.v2 = -Q1 * w;
    c.v1 = Q2 * A * w;
    double mq[8], me[8];
    if (qabs < 1.0)
        quad_about_P(&c, nt, nr, mq);
    else
        quad_about_centre(&c, nt, nr, mq);
    contact_shape sh;
    contact_shape_init(&sh, A, p);
    contact_moments_exact(&sh, c.v1, c.v2, w, me);
    double e = 0.0;
    for (int k = 0; k < 8; k++)
        e = fmax(e, fabs(me[k] - mq[k]));
    note(e, &worst_quad);
    CHECK(e <= tol, "quadrature: aspect %g p %g |Q| %g angle %g w %g: max moment error %.3g", A, p,
          qabs, qang, w, e);
}

static void test_quadrature(void)
{
    const double aspects[] = {0.5, 0.75, 1.0, 1.6};
    const double ps[] = {0.0, 0.5, 1.0, 2.3};
    for (int ia = 0; ia < 4; ia++) {
        for (int ip = 0; ip < 4; ip++) {
            const double A = aspects[ia], p = ps[ip];
            /* P well inside */
            compare_quad(A, p, 0.0, 0.0, 2.0, 64, 40, 1e-12);
            compare_quad(A, p, 0.45, 0.9, -1.5, 256, 40, 1e-12);
            compare_quad(A, p, 0.8, -2.2, 3.0, 1024, 60, 1e-12);
            /* P outside */
            compare_quad(A, p, 1.5, 2.7, 1.0, 1024, 120, 1e-11);
            compare_quad(A, p, 4.0, -0.4, -0.7, 512, 60, 1e-12);
        }
        /* P near the edge: along the ray the pressure is a polynomial for p = 0, 1 */
        compare_quad(aspects[ia], 0.0, 0.99, 0.3, 1.0, 4096, 40, 1e-11);
        compare_quad(aspects[ia], 1.0, 0.995, 2.0, -1.0, 4096, 40, 1e-11);
        compare_quad(aspects[ia], 0.5, 0.95, -1.0, 1.0, 2048, 200, 1e-10);
    }
}

/* Pure sliding (omega = 0) and P far away: F = -N (f1 v1hat, f2 v2hat), Mz = xbar F2,
 * My = -h N a^2/(2(p+2)), for ellipses, anisotropic f, rolling shift. */
static void test_sliding(void)
{
    const double ps[] = {0.0, 0.5, 1.0, 2.3};
    const int prs[] = {SHIMMY_PRESSURE_UNIFORM, SHIMMY_PRESSURE_HERTZ, SHIMMY_PRESSURE_POWER,
                       SHIMMY_PRESSURE_POWER};
    for (int ip = 0; ip < 4; ip++) {
        const double a = 0.08, N = 12e3, f1 = 0.6, f2 = 0.45, h = 7.0, p = ps[ip];
        shimmy_spot s = spot_make(a, 0.06, prs[ip], p, f1, f2, h, N);
        const double xbar = h * a * a / (2.0 * (p + 2.0));
        for (int j = 0; j < 12; j++) {
            const double ang = -3.0 + 0.55 * j, sp = 0.3 + 7.0 * j;
            const double v1 = sp * cos(ang), v2 = sp * sin(ang);
            /* omega = 0, then P at |Q| ~ 1e12 through the quadrature, then below threshold */
            const double omegas[] = {0.0, sp / a * 1e-12, -sp / a * 1e-12, sp / a * 1e-17};
            for (int k = 0; k < 4; k++) {
                shimmy_contact_load L;
                CHECK(shimmy_contact_exact(&s, v1, v2, omegas[k], &L, NULL) == SHIMMY_OK, "exact");
                const double F1 = -N * f1 * cos(ang), F2 = -N * f2 * sin(ang);
                const double tol = 1e-10 * f1 * N;
                CHECK_NEAR(L.F1, F1, tol, "sliding F1");
                CHECK_NEAR(L.F2, F2, tol, "sliding F2");
                CHECK_NEAR(L.Mz, xbar * F2, tol * a, "sliding Mz = xbar F2");
                note(fmax(fabs(L.F1 - F1), fabs(L.F2 - F2)) / (f1 * N), &worst_closed);
                note(fabs(L.Mz - xbar * F2) / (f1 * N * a), &worst_closed);
                CHECK_NEAR(L.N, N, 0.0, "N");
                CHECK_NEAR(L.My, -h * N * a * a / (2.0 * (p + 2.0)), 1e-15 * N * a, "My");
            }
        }
    }
}

/* P on the edge of an ellipse: the moments are continuous across it (with modulus
 * ~ eps^2 log eps for p = 0), so |Q| = 1 - 1e-12, 1, 1 + 1e-12 must agree closely. */
static void test_edge(void)
{
    const double aspects[] = {0.4, 0.75, 1.0, 2.5};
    const double ps[] = {0.0, 0.5, 1.0, 2.3};
    for (int ia = 0; ia < 4; ia++) {
        for (int ip = 0; ip < 4; ip++) {
            contact_shape sh;
            contact_shape_init(&sh, aspects[ia], ps[ip]);
            for (int j = 0; j < 5; j++) {
                const double ang = 0.4 + 1.3 * j, w = j % 2 ? 1.3 : -0.8;
                double mm[3][8];
                for (int side = -1; side <= 1; side++) {
                    const double qa = 1.0 + side * 1e-12;
                    const double Q1 = qa * cos(ang), Q2 = qa * sin(ang);
                    contact_moments_exact(&sh, Q2 * aspects[ia] * w, -Q1 * w, w, mm[side + 1]);
                }
                double e = 0.0;
                for (int k = 0; k < 8; k++)
                    e = fmax(e, fmax(fabs(mm[0][k] - mm[1][k]), fabs(mm[2][k] - mm[1][k])));
                CHECK(e <= 1e-10, "edge: aspect %g p %g angle %g: jump %.3g across |Q| = 1",
                      aspects[ia], ps[ip], ang, e);
            }
        }
    }
}

/* Elongated spots (panels graded toward u's turn) against the independent quadrature, which
 * needs many directions for them: its trapezoid converges like exp(-nt min(b/a, a/b)). */
static void test_elongated(void)
{
    const double aspects[] = {1e-2, 0.05, 0.2, 5.0, 20.0, 100.0};
    for (int ia = 0; ia < 6; ia++) {
        const double A = aspects[ia];
        compare_quad(A, 0.5, 0.0, 0.0, 2.0, 16384, 40, 1e-10 * fmax(1.0, A));
        compare_quad(A, 0.0, 0.6, 0.4, -1.0, 16384, 40, 1e-10 * fmax(1.0, A));
        compare_quad(A, 2.3, 0.3, 2.0, 1.0, 16384, 40, 1e-10 * fmax(1.0, A));
        compare_quad(A, 0.5, 2.0, 1.0, 1.0, 16384, 120, 1e-10 * fmax(1.0, A));
        compare_quad(A, 1.0, 8.0, -0.3, -2.0, 16384, 60, 1e-10 * fmax(1.0, A));
    }
}

/* The cost of one evaluation is bounded for every spot the limits allow: b/a from 1e-3 to 1e3
 * (uniform panels would need ~ 1/min(b/a, a/b) of them), any p, the centre anywhere, on the
 * edge included; the results are finite; and the two panel schemes meet at ASPECT_GRADED. */
static void test_cost(void)
{
    const double aspects[] = {1e-3, 0.01, 0.2, 0.2499999, 0.25, 1.0, 4.0000001, 100.0, 1e3};
    const double ps[] = {0.0, 0.5, 50.0};
    const double qs[] = {0.0, 0.3, 1.0 - 1e-12, 1.0, 1.0 + 1e-12, 1.5, 1e3, 1e14};
    int worst = 0, finite = 1;
    for (int ia = 0; ia < 9; ia++)
        for (int ip = 0; ip < 3; ip++) {
            contact_shape sh;
            contact_shape_init(&sh, aspects[ia], ps[ip]);
            for (int iq = 0; iq < 8; iq++)
                for (int k = 0; k < 90; k++) {
                    const double ang = PI * k / 45.0 + 1e-7, m0 = qs[iq];
                    double m[8];
                    const int n = contact_moments_exact(&sh, m0 * sin(ang) * aspects[ia],
                                                        -m0 * cos(ang), 1.0, m);
                    worst = n > worst ? n : worst;
                    for (int j = 0; j < 8; j++)
                        finite &= isfinite(m[j]);
                }
        }
    CHECK(worst <= CONTACT_EXACT_MAX_NODES, "exact: %d lines in one evaluation, bound %d", worst,
          CONTACT_EXACT_MAX_NODES);
    CHECK(finite, "exact: every moment finite");
    printf("most lines in one exact evaluation: %d\n", worst);
    /* just below and above the switch the moments agree to the schemes' accuracy, for flat
     * and peaked pressure (p = 42: the peak of H^85 asks for short panels in both), and the
     * graded panels, not symmetric about the axes, keep the mirror symmetries to rounding */
    const double pk[3] = {0.0, 0.5, 42.0};
    for (int ip = 0; ip < 3; ip++) {
        contact_shape lo, hi;
        contact_shape_init(&lo, 0.25 * (1.0 + 1e-13), pk[ip]);
        contact_shape_init(&hi, 0.25 * (1.0 - 1e-13), pk[ip]);
        double e = 0.0, mirror = 0.0;
        for (int k = 0; k < 40; k++) {
            const double ang = 0.3 + 0.157 * k, q = 0.2 + 0.05 * k, w = k % 2 ? 1.0 : -0.7;
            const double v1 = q * sin(ang) * 0.25 * w, v2 = -q * cos(ang) * w;
            double ml[8], mh[8], mm[8];
            contact_moments_exact(&lo, v1, v2, w, ml);
            contact_moments_exact(&hi, v1, v2, w, mh);
            contact_moments_exact(&hi, v1, -v2, -w, mm); /* mirror about xi1: odd in v2, w */
            for (int j = 0; j < 8; j++) {
                static const int odd[8] = {0, 1, 1, 1, 0, 1, 1, 1};
                e = fmax(e, fabs(ml[j] - mh[j]));
                mirror = fmax(mirror, fabs(mm[j] - (odd[j] ? -mh[j] : mh[j])));
            }
        }
        CHECK(e <= 1e-12, "exact: p %g: uniform and graded panels differ by %.3g at b/a = 1/4",
              pk[ip], e);
        CHECK(mirror <= 1e-13, "exact: p %g: graded panels break the mirror symmetry by %.3g",
              pk[ip], mirror);
    }
}

int main(void)
{
    test_contensou();
    test_quadrature();
    test_sliding();
    test_edge();
    test_elongated();
    test_cost();
    printf("worst error vs closed forms: %.3g of f N\n", worst_closed);
    printf("worst moment error vs independent quadrature: %.3g\n", worst_quad);
    return check_report("test_contact_exact");
}
