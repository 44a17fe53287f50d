/* Exact friction moments of an elliptic spot: the reference every other method is held to.
 *
 * Lengths in units of a. Map the ellipse to the unit disc, xi1 = eta1, xi2 = aspect*eta2. The
 * sliding velocity is v = w J (xi - P) = w J D (eta - Q) with w = a*omega, J the rotation by
 * +90 deg, D = diag(1, aspect), P = (-v2/w, v1/w) the instantaneous centre and Q = D^-1 P its
 * image. About Q the unit direction depends on the polar angle t alone:
 *   u(t) = sgn(w) (-aspect sin t, cos t) / sqrt(cos^2 t + aspect^2 sin^2 t).
 * Gathering the rays t and t + pi into the full line through Q (signed r: the r < 0 half has
 * -u and area |r| dr, the signs combine),
 *   int u G sigma0 dS = (p+1)/pi int_0^pi dt u(t) int_chord G(Q + r e_t) (1 - |eta|^2)^p r dr,
 * valid for Q inside, on or outside the disc. On the chord r = mu + H s with mu = -Q.e_t,
 * H = sqrt(1 - c^2), c = Q x e_t, and 1 - |eta|^2 = H^2 (1 - s^2) exactly, so the inner integral
 * is closed-form in beta0, beta2 (the contact_shape). G is expanded about the chord's midpoint
 * (|midpoint| = |c| <= 1), never about Q, so a far centre (|Q| up to 1e15) does not cancel.
 *
 * The outer integral in t is analytic and periodic but for one feature: when |Q| -> 1, H^2 has
 * complex zeros at distance ~ sqrt|1 - |Q|^2| from the real axis, at the line perpendicular to
 * OQ (inside) or at the tangent directions (outside). Composite Gauss-Legendre panels graded
 * geometrically (ratio 3) toward that angle resolve it; beyond the feature's scale the
 * integrand is O(H^(2p+1)) small, which bounds how far the grading must go. Outside, the
 * substitution sin(tau) = sin(phi)/|Q| (c = sin phi, H = cos phi exactly) removes the
 * square-root end points at the tangents.
 */
#include <math.h>

#include "contact_internal.h"

#define PI 3.14159265358979323846
#define HALF_PI 1.57079632679489661923

/* Ten-point Gauss-Legendre rule on [-1, 1], positive half (nodes, weights). */
static const double gl_x[5] = {0.14887433898163122, 0.43339539412924716, 0.67940956829902444,
                               0.86506336668898454, 0.97390652851717174};
static const double gl_w[5] = {0.29552422471475293, 0.26926671930999624, 0.21908636251598207,
                               0.14945134915058053, 0.066671344308688027};

/* Longest panel, and longest in terms of the singularity of u(t) for aspect != 1, which lies
 * at imaginary distance atanh(min(aspect, 1/aspect)) from the real t axis. */
#define PANEL_MAX (PI / 4.0)

typedef struct {
    double aspect, p, beta0, beta2;
    int ipow;          /* 2p+1 when that is a small integer, else -1 */
    double sg;         /* sign of w */
    double ct, st;     /* direction of Q (1, 0 when Q = 0) */
    double q;          /* |Q| */
    double sum[CONTACT_NMOMENTS];
} exact_ctx;

static double pow_h(const exact_ctx *x, double H)
{
    if (x->ipow > 0) {
        double r = H;
        for (int k = 1; k < x->ipow; k++)
            r *= H;
        return r;
    }
    return pow(H, 2.0 * x->p + 1.0);
}

/* One node of the outer integral: the line through Q along t = theta + tau, with
 * (ctau, stau), its offset c = |Q| sin tau, mu = -|Q| cos tau, half chord H and weight wt. */
static void accumulate(exact_ctx *x, double ctau, double stau, double c, double mu, double H,
                       double wt)
{
    const double A = x->aspect;
    const double cost = x->ct * ctau - x->st * stau;
    const double sint = x->st * ctau + x->ct * stau;
    /* unit sliding direction, physical frame */
    const double rn = x->sg / sqrt(cost * cost + A * A * sint * sint);
    const double u1 = -A * sint * rn, u2 = cost * rn;
    /* chord midpoint F = c (sin t, -cos t) */
    const double F1 = c * sint, F2 = -c * cost;
    const double H2 = H * H;
    const double hw = pow_h(x, H) * wt;
    const double b0 = x->beta0 * mu, b2 = x->beta2;
    /* inner integrals of G = 1, eta1, eta2, eta1^2, eta1 eta2 along the chord */
    const double J0 = hw * b0;
    const double J1 = hw * (F1 * b0 + H2 * cost * b2);
    const double J2 = hw * (F2 * b0 + H2 * sint * b2);
    const double J11 = hw * (F1 * F1 * b0 + H2 * (2.0 * F1 * cost + cost * cost * mu) * b2);
    const double J12 =
        hw * (F1 * F2 * b0 + H2 * (F1 * sint + F2 * cost + cost * sint * mu) * b2);
    x->sum[0] += u1 * J0;
    x->sum[1] += u2 * J0;
    x->sum[2] += A * u1 * J2;
    x->sum[3] += u2 * J1;
    x->sum[4] += u1 * J1;
    x->sum[5] += u2 * J1;
    x->sum[6] += A * u1 * J12;
    x->sum[7] += u2 * J11;
}

/* Q inside or on the disc: x = tau - pi/2 in [-pi/2, pi/2], feature at x = 0. */
static void node_inside(exact_ctx *x, double xv, double wt)
{
    const double q = x->q;
    const double sx = sin(xv), cx = cos(xv);
    /* tau = pi/2 + x: sin tau = cos x, cos tau = -sin x */
    const double c = q * cx, mu = q * sx;
    const double eps2 = (1.0 - q) * (1.0 + q);
    const double H = sqrt(eps2 + q * q * sx * sx);
    accumulate(x, -sx, cx, c, mu, H, wt);
}

/* Q outside: y = pi/2 - |phi| in [0, pi/2], phi = +-(pi/2 - y); feature at y = 0. */
static void node_outside(exact_ctx *x, double yv, double wt)
{
    const double q = x->q;
    const double H = sin(yv), cphi = cos(yv);
    const double eps2 = (q - 1.0) * (q + 1.0);
    const double amu = sqrt(eps2 + H * H); /* |mu| = |Q| cos tau */
    const double w = wt * H / amu;         /* dtau/dphi */
    for (int side = -1; side <= 1; side += 2) {
        const double c = side * cphi; /* sin phi */
        accumulate(x, amu / q, c / q, c, -amu, H, w);
    }
}

/* Panels on [0, pi/2] graded from 0: first of length d, ratio 3, none longer than lmax.
 * `inside` nodes are mirrored (x and -x); outside nodes do both sides themselves. */
static void integrate(exact_ctx *x, double d, double lmax, int inside)
{
    double lo = 0.0, hi = fmin(d, lmax);
    for (;;) {
        const double c = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
        for (int k = 0; k < 5; k++) {
            const double dx = r * gl_x[k], w = r * gl_w[k];
            if (inside) {
                node_inside(x, c + dx, w);
                node_inside(x, c - dx, w);
                node_inside(x, -(c + dx), w);
                node_inside(x, -(c - dx), w);
            } else {
                node_outside(x, c + dx, w);
                node_outside(x, c - dx, w);
            }
        }
        if (hi >= HALF_PI)
            break;
        lo = hi;
        hi = fmin(fmin(3.0 * lo, lo + lmax), HALF_PI);
        if (HALF_PI - hi < 1e-3 * lmax)
            hi = HALF_PI;
    }
}

void contact_moments_exact(const contact_shape *shape, double v1, double v2, double aw,
                           double m[CONTACT_NMOMENTS])
{
    const double A = shape->aspect, p = shape->p;
    const double vc = hypot(v1, v2);
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        m[k] = 0.0;
    if (!(vc > 0.0) && !(fabs(aw) > 0.0))
        return;
    /* Pure sliding (P at infinity), closed form; the neglected terms are O(|aw|/|v_c|). */
    if (fabs(aw) <= 1e-15 * vc) {
        const double e1 = v1 / vc, e2 = v2 / vc;
        m[0] = e1;
        m[1] = e2;
        m[7] = e2 / (2.0 * (p + 2.0)); /* int xi1^2 sigma0 dS / (N a^2) */
        return;
    }
    exact_ctx x;
    x.aspect = A;
    x.p = p;
    x.beta0 = shape->beta0;
    x.beta2 = shape->beta2;
    {
        const double twop1 = 2.0 * p + 1.0;
        x.ipow = (twop1 == floor(twop1) && twop1 <= 8.0) ? (int)twop1 : -1;
    }
    x.sg = aw > 0.0 ? 1.0 : -1.0;
    {
        const double Q1 = -v2 / aw, Q2 = v1 / (aw * A);
        x.q = hypot(Q1, Q2);
        x.ct = x.q > 0.0 ? Q1 / x.q : 1.0;
        x.st = x.q > 0.0 ? Q2 / x.q : 0.0;
    }
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        x.sum[k] = 0.0;

    /* Below d_min the integrand is O(d^(2p+1)) on an interval O(d): nothing left to resolve. */
    const double d_min = pow(1e-17, 1.0 / (2.0 * p + 2.0));
    const double amin = fmin(A, 1.0 / A);
    const double lmax = amin < 1.0 ? fmin(PANEL_MAX, atanh(amin)) : PANEL_MAX;
    const double q = x.q;
    if (q <= 1.0) {
        const double eps = sqrt((1.0 - q) * (1.0 + q));
        const double d = q > 0.0 ? asinh(eps / q) : HALF_PI;
        integrate(&x, fmax(d, d_min), lmax, 1);
    } else {
        const double eps = sqrt((q - 1.0) * (q + 1.0));
        integrate(&x, fmax(asinh(eps), d_min), lmax, 0);
    }
    const double scale = (p + 1.0) / PI; /* aspect * norm */
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        m[k] = scale * x.sum[k];
}
