/* Closed-form friction laws: first-order Pade (Zhuravlev-Kireenkov) and ellipsoidal limit surface.
 *
 * Both produce the eight moments of contact_internal.h (lengths in units of a, z = |a omega|,
 * u = |v_c|). The Pade law is built moment by moment so that each matches the exact moment in two
 * limits: near pure spin (u -> 0, value and slope) and near pure sliding (u -> inf, value and
 * first-order term in z/u). With the spot constants (integrals of sigma0/N over the spot, rho
 * the polar radius about the centre, c, s = cos, sin of the polar angle):
 *
 *   S11 = int xi1^2/rho^3   S22 = int xi2^2/rho^3        slopes of m0, m1 at pure spin
 *   T1  = int xi1^2/rho     T2  = int xi2^2/rho          pure-spin torque split (m3, -m2)
 *   I11 = int xi1^2         I22 = int xi2^2              pure-sliding torque and rolling arm
 *   K12 = int xi1^2 xi2^2/rho^3                           slopes of m6, m7 at pure spin
 *   L4  = int c^2 (c^2 - 2 s^2)/rho                       second-order m4 at pure spin
 *   J   = int xi1^2 xi2^2                                 second-order m6 at pure sliding
 *
 * the law is (see docs/contact.md):
 *   m0 = v1/(u + z/S11)                m1 = v2/(u + z/S22)
 *   m2 = -aw W2/(z + C u)              m3 = m5 = aw W1/(z + C u),  C = (T1+T2) u^2/Q,
 *        Q = I11 v1^2 + I22 v2^2, shares W = (1 - B) (T2, T1) + B (T1+T2) (I22 v2^2, I11 v1^2)/Q,
 *        B = C u/(z + C u): the pure-spin split blended into the pure-sliding one
 *   m4 = -v1 v2 aw (I11 u + L4 z)/(u^2 + z^2)^2
 *   m6 = v2 aw^2 (K12 z + J (u^2 - 3 v1^2)/u)/(u^2 + z^2)^2
 *   m7 = v2/(u/I11 + z/K12)
 * For the circle with isotropic f and h = 0 it is exactly the law of docs/model.md (b = 1/S11,
 * m0 = T1 + T2, c = (T1 + T2)/I11): W1 + W2 = T1 + T2 always. In pure sliding it gives
 * Mz = xbar F2 exactly. The denominators (u^2 + z^2)^2 (rather than u^4 + z^4, same limits) keep
 * the rolling parts small enough mid-range that friction power stays <= 0 (tested) and halve
 * their error.
 *
 * Radial integrals are Beta functions (beta0, beta2 of the shape); angular ones are complete
 * elliptic integrals K, E of the ellipse (arithmetic-geometric mean), or, for aspects within 2.5 %
 * of 1 where their formulas cancel, the midpoint rule (exponentially convergent there).
 */
#include <float.h>
#include <math.h>

#include "contact_internal.h"

#define PI 3.14159265358979323846

/* Points of the angular midpoint rule on [0, pi/2]. The integrands are even about both ends
 * and their nearest complex singularity lies at distance d = atanh(min(aspect, 1/aspect)), so
 * the rule's error is about exp(-4 n d): n = 7/d keeps it near 1e-12. */
static int angular_points(double aspect)
{
    const double e = aspect < 1.0 ? aspect : 1.0 / aspect, d = atanh(e);
    if (!(d > 7.0 / 399.0)) /* at most 400 points; NaN too, before any conversion to int */
        return 400;
    return 1 + (int)ceil(7.0 / d);
}

/* K(m), E(m) by the arithmetic-geometric mean, sqrt(1 - m) = lam > 0 (m < 0 allowed). */
static void elliptic_KE(double lam, double m, double *K, double *E)
{
    double a = 1.0, b = lam, sum = m, w = 1.0;
    for (int it = 0; it < 40; it++) {
        const double c = 0.5 * (a - b), an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
        w *= 2.0;
        sum += w * c * c;
        if (fabs(c) <= 1e-16 * a)
            break;
    }
    *K = 0.5 * PI / a;
    *E = *K * (1.0 - 0.5 * sum);
}

/* The laws are homogeneous of degree 0: bring extreme inputs to order one so that the cubes and
 * fourth powers below neither overflow nor underflow. */
static void normalise(double *v1, double *v2, double *aw)
{
    const double s = fmax(fabs(*v1), fmax(fabs(*v2), fabs(*aw)));
    if (s > 1e-60 && s < 1e60)
        return;
    *v1 /= s;
    *v2 /= s;
    *aw /= s;
}

void contact_law_constants_init(contact_shape *shape)
{
    contact_law_constants *k = &shape->law;
    const double lam = shape->aspect, p = shape->p;
    /* angular integrals over [0, pi/2] of c^2 R, s^2 R, c^2 (c^2 - 2 s^2) R, c^2 R^3, s^2 R^3,
     * c^2 s^2 R^3 with R(phi) the spot's polar radius; closed form for the circle */
    double A1, A2, A4, B1, B2, B12;
    const double m = 1.0 - lam * lam;
    if (lam == 1.0) {
        A1 = A2 = B1 = B2 = 0.25 * PI;
        A4 = B12 = PI / 16.0;
    } else if (fabs(m) > 0.05) {
        /* complete elliptic integrals of parameter m: with psi = pi/2 - phi the spot's polar
         * radius is R = lam/Delta, Delta^2 = 1 - m sin^2 psi; the quotients by m cancel only
         * mildly for |m| > 0.05 (below, the quadrature is cheap and used instead) */
        double K, E;
        elliptic_KE(lam, m, &K, &E);
        const double I0 = K, I2 = (K - E) / m;
        const double I4 = ((2.0 + m) * K - 2.0 * (1.0 + m) * E) / (3.0 * m * m);
        const double J0 = E / (1.0 - m), J2 = (J0 - K) / m, J4 = (J2 - I2) / m;
        const double l3 = lam * lam * lam;
        A1 = lam * I2;
        A2 = lam * (I0 - I2);
        A4 = lam * (3.0 * I4 - 2.0 * I2);
        B1 = l3 * J2;
        B2 = l3 * (J0 - J2);
        B12 = l3 * (J2 - J4);
    } else {
        A1 = A2 = A4 = B1 = B2 = B12 = 0.0;
        const int n = angular_points(lam);
        const double dphi = 0.5 * PI / n, il2 = 1.0 / (lam * lam);
        const double cd = cos(dphi), sd = sin(dphi);
        double c = cos(0.5 * dphi), s = sin(0.5 * dphi);
        for (int i = 0; i < n; i++) {
            const double c2 = c * c, s2 = s * s;
            const double r1 = 1.0 / sqrt(c2 + s2 * il2);
            const double r3 = r1 * r1 * r1;
            A1 += c2 * r1;
            A2 += s2 * r1;
            A4 += c2 * (c2 - 2.0 * s2) * r1;
            B1 += c2 * r3;
            B2 += s2 * r3;
            B12 += c2 * s2 * r3;
            const double cn = c * cd - s * sd; /* rotate by dphi */
            s = s * cd + c * sd;
            c = cn;
        }
        A1 *= dphi;
        A2 *= dphi;
        A4 *= dphi;
        B1 *= dphi;
        B2 *= dphi;
        B12 *= dphi;
    }
    /* 4 quadrants, radial factors R beta0/2 and R^3 beta2/2, sigma0/N = norm (1 - s^2)^p */
    const double c0 = 2.0 * shape->norm * shape->beta0;
    const double c2 = 2.0 * shape->norm * shape->beta2;
    k->S11 = c0 * A1;
    k->S22 = c0 * A2;
    k->L4 = c0 * A4;
    k->T1 = c2 * B1;
    k->T2 = c2 * B2;
    k->K12 = c2 * B12;
    k->I11 = 1.0 / (2.0 * (p + 2.0));
    k->I22 = lam * lam / (2.0 * (p + 2.0));
    k->J = lam * lam / (4.0 * (p + 2.0) * (p + 3.0));
}

void contact_pade_moments(const contact_shape *shape, double v1, double v2, double aw,
                          double m[CONTACT_NMOMENTS])
{
    const contact_law_constants k = shape->law;
    normalise(&v1, &v2, &aw);
    const double u2 = v1 * v1 + v2 * v2, u = sqrt(u2), z = fabs(aw);
    const double Tt = k.T1 + k.T2;
    /* u^3 / (I11 v1^2 + I22 v2^2) and its split, in the direction (c, s) of v so that a slip
     * far smaller than the spin (u^2 underflowing) does not make 0/0 */
    const double uh = u2 >= DBL_MIN ? u : hypot(v1, v2);
    const double c = uh > 0.0 ? v1 / uh : 0.0, sn = uh > 0.0 ? v2 / uh : 0.0;
    const double Qd = k.I11 * c * c + k.I22 * sn * sn;
    const double Cu = uh > 0.0 ? Tt * uh / Qd : 0.0;
    /* torque shares of m2, m3: pure-spin split (T2, T1) blended into the pure-sliding one */
    const double beta = Cu / (z + Cu);
    const double g2 = uh > 0.0 ? Tt * k.I22 * sn * sn / Qd : 0.0, g1 = Tt - g2;
    const double d = 1.0 / (z + Cu);
    const double q4 = (u2 + z * z) * (u2 + z * z);
    m[0] = v1 / (u + z / k.S11);
    m[1] = v2 / (u + z / k.S22);
    m[2] = -aw * d * ((1.0 - beta) * k.T2 + beta * g2);
    m[3] = aw * d * ((1.0 - beta) * k.T1 + beta * g1);
    m[4] = -v1 * v2 * aw * (k.I11 * u + k.L4 * z) / q4;
    m[5] = m[3]; /* the same integral as m3 */
    m[6] = v2 * aw * aw * (k.K12 * z + k.J * uh * (1.0 - 3.0 * c * c)) / q4;
    m[7] = v2 / (u / k.I11 + z / k.K12);
}

/* Ellipsoidal limit surface with rho = T1 + T2 (exact pure-spin torque per f N a), the torque
 * shared between m2 and m3 as in pure spin, and the rolling arm of pure sliding in m7. */
void contact_ellipsoid_moments(const contact_shape *shape, double v1, double v2, double aw,
                               double m[CONTACT_NMOMENTS])
{
    const contact_law_constants k = shape->law;
    const double rho = k.T1 + k.T2;
    normalise(&v1, &v2, &aw);
    const double d = 1.0 / sqrt(v1 * v1 + v2 * v2 + rho * rho * aw * aw);
    m[0] = v1 * d;
    m[1] = v2 * d;
    m[2] = -k.T2 * rho * aw * d;
    m[3] = k.T1 * rho * aw * d;
    m[4] = 0.0;
    m[5] = m[3];
    m[6] = 0.0;
    m[7] = k.I11 * v2 * d;
}
