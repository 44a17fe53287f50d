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
 *
 * Cost. Near-round spots use uniform panels inside u's analyticity strip and the peak of
 * H^(2p+1); elongated ones (min(b/a, a/b) < ASPECT_GRADED) panels graded toward u's turn too,
 * so the cost no longer grows with the aspect: at most 880 lines through Q for any b/a in
 * [1e-3, 1e3], any p <= 50 and any Q (tests/test_contact_exact.c holds it under
 * CONTACT_EXACT_MAX_NODES).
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
/* Below this min(b/a, a/b) the panels are graded toward u's turn instead (see below). */
#define ASPECT_GRADED 0.25
/* Panel length times sqrt(2p+1) for peaked pressure (uniform panels). */
#define PEAK_PANELS 1.6

typedef struct {
    double aspect, p, beta0, beta2;
    int ipow;          /* 2p+1 when that is a small integer, else -1 */
    double sg;         /* sign of w */
    double ct, st;     /* direction of Q (1, 0 when Q = 0) */
    double q;          /* |Q| */
    double sum[CONTACT_NMOMENTS];
    int nodes;         /* lines through Q summed (accumulate calls) */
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
    x->nodes++;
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

/* One Gauss-Legendre panel [lo, hi]: inside nodes, mirrored to [-hi, -lo] too if asked;
 * outside nodes do both sides themselves. */
static void panel(exact_ctx *x, double lo, double hi, int inside, int mirrored)
{
    const double c = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
    for (int k = 0; k < 5; k++) {
        const double dx = r * gl_x[k], w = r * gl_w[k];
        if (inside) {
            node_inside(x, c + dx, w);
            node_inside(x, c - dx, w);
            if (mirrored) {
                node_inside(x, -(c + dx), w);
                node_inside(x, -(c - dx), w);
            }
        } else {
            node_outside(x, c + dx, w);
            node_outside(x, c - dx, w);
        }
    }
}

/* Panels on [0, pi/2] graded from 0: first of length d, ratio 3, none longer than lmax.
 * `inside` nodes are mirrored (x and -x); outside nodes do both sides themselves. */
static void integrate(exact_ctx *x, double d, double lmax, int inside)
{
    double lo = 0.0, hi = fmin(d, lmax);
    for (;;) {
        panel(x, lo, hi, inside, 1);
        if (hi >= HALF_PI)
            break;
        lo = hi;
        hi = fmin(fmin(3.0 * lo, lo + lmax), HALF_PI);
        if (HALF_PI - hi < 1e-3 * lmax)
            hi = HALF_PI;
    }
}

/* ---- elongated spots: panels graded toward every feature ----
 * For b/a far from 1 the direction u(t) turns within |t - t0| ~ min(b/a, a/b) of one angle t0
 * per half turn (sin t0 = 0 for b > a, cos t0 = 0 for b < a). Uniform panels short enough for
 * that would cost ~ 1/min(b/a, a/b); panels graded geometrically toward t0 (and toward the
 * edge feature above) cost ~ log of it, and nothing finer than FEATURE_MIN is resolved: a
 * feature that narrow moves the moments by its width, below rounding. */

#define FEATURE_MIN 1e-13
/* Longest graded panel: u varies like 1/|t - t0| away from its turn, and H^(2p+1) is peaked
 * for large p; 0.1 holds both to rounding (3e-15 on the moments up to p = 50). */
#define GRADED_PANEL_MAX 0.1
#define MAX_FEATURES 4

/* A point the panels are graded toward: the first panel beside it is `scale` long, the next
 * ones `growth` times longer than the one before. */
typedef struct {
    double at, scale, growth;
} feature;

/* Length of the panel starting at x: the shortest any feature asks for, none past one ahead. */
static double panel_length(double x, const feature *f, int nf, double lmax)
{
    double len = lmax;
    for (int j = 0; j < nf; j++) {
        const double s = f[j].scale, g = f[j].growth, dist = f[j].at - x;
        if (dist > 1e-2 * s) { /* ahead: shrink toward it, end on it */
            double l = fmax(s, dist * (g - 1.0) / g);
            if (l > dist - 0.5 * s)
                l = dist;
            len = fmin(len, l);
        } else { /* beside or behind: grow away from it */
            len = fmin(len, fmax(s, (g - 1.0) * fabs(dist)));
        }
    }
    return len;
}

/* Gauss-Legendre panels over [lo, hi] graded toward the features; nodes_inside/outside. */
static void integrate_graded(exact_ctx *x, double lo, double hi, const feature *f, int nf,
                             int inside)
{
    double a = lo;
    /* every panel is >= FEATURE_MIN long, so this ends; the cap only guards the arithmetic */
    for (int panels = 0; a < hi && panels < 4096; panels++) {
        double b = a + panel_length(a, f, nf, GRADED_PANEL_MAX);
        if (b > hi || hi - b < 1e-3 * GRADED_PANEL_MAX)
            b = hi;
        panel(x, a, b, inside, 0);
        a = b;
    }
}

/* The angle t0 (mod pi) where u(t) turns, and the width of the turn. */
static double turn_angle(double aspect, double *width)
{
    *width = fmax(fmin(aspect, 1.0 / aspect), FEATURE_MIN);
    return aspect > 1.0 ? 0.0 : HALF_PI;
}

/* Q inside: x in [-pi/2, pi/2] with t = theta + pi/2 + x; the edge feature at x = 0. */
static void graded_inside(exact_ctx *x, double d)
{
    double w;
    const double t0 = turn_angle(x->aspect, &w), theta = atan2(x->st, x->ct);
    const double x0 = remainder(t0 - theta - HALF_PI, PI);
    const feature f[MAX_FEATURES] = {
        {0.0, d, 3.0}, {x0 - PI, w, 2.0}, {x0, w, 2.0}, {x0 + PI, w, 2.0}};
    integrate_graded(x, -HALF_PI, HALF_PI, f, 4, 1);
}

/* Q outside: y in [0, pi/2], sin tau = +-cos(y)/|Q| on the two sides; the tangent at y = 0. */
static void graded_outside(exact_ctx *x, double d)
{
    double w;
    const double t0 = turn_angle(x->aspect, &w), theta = atan2(x->st, x->ct), q = x->q;
    const double tau0 = remainder(t0 - theta, PI), s = fabs(sin(tau0)) * q;
    feature f[2] = {{0.0, d, 3.0}, {0.0, 0.0, 2.0}};
    int nf = 1;
    if (s <= 1.0) { /* the turn lies on the lines through Q that cross the spot */
        const double y0 = acos(s), ct = cos(tau0);
        /* dy/dtau = |Q| cos(tau) / sin(y); quadratic in y near the tangent (y0 -> 0) */
        const double wy = fmin(w * q * ct / fmax(sin(y0), 1e-300), sqrt(2.0 * w * q * ct));
        f[1].at = y0;
        f[1].scale = fmin(fmax(wy, FEATURE_MIN), PANEL_MAX);
        nf = 2;
    }
    integrate_graded(x, 0.0, HALF_PI, f, nf, 0);
}

int contact_moments_exact(const contact_shape *shape, double v1, double v2, double aw,
                          double m[CONTACT_NMOMENTS])
{
    const double A = shape->aspect, p = shape->p;
    const double vc = hypot(v1, v2);
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        m[k] = 0.0;
    if (!(vc > 0.0) && !(fabs(aw) > 0.0))
        return 0;
    /* Pure sliding (P at infinity), closed form; the neglected terms are O(|aw|/|v_c|). */
    if (fabs(aw) <= 1e-15 * vc) {
        const double e1 = v1 / vc, e2 = v2 / vc;
        m[0] = e1;
        m[1] = e2;
        m[7] = e2 / (2.0 * (p + 2.0)); /* int xi1^2 sigma0 dS / (N a^2) */
        return 0;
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
    x.nodes = 0;

    /* Below d_min the integrand is O(d^(2p+1)) on an interval O(d): nothing left to resolve. */
    const double d_min = pow(1e-17, 1.0 / (2.0 * p + 2.0));
    const double amin = fmin(A, 1.0 / A);
    /* within u's analyticity strip, and within the width ~ 1/sqrt(2p+1) of the peak of
     * H^(2p+1) (p > 1.58 only: p <= 1 keeps pi/4) */
    const double lmax = fmin(fmin(PANEL_MAX, amin < 1.0 ? atanh(amin) : PANEL_MAX),
                             PEAK_PANELS / sqrt(2.0 * p + 1.0));
    const double q = x.q;
    /* near-round spots: uniform panels within u's analyticity strip; elongated: graded */
    const int graded = amin < ASPECT_GRADED;
    if (q <= 1.0) {
        const double eps = sqrt((1.0 - q) * (1.0 + q));
        const double d = fmax(q > 0.0 ? asinh(eps / q) : HALF_PI, d_min);
        if (graded)
            graded_inside(&x, d);
        else
            integrate(&x, d, lmax, 1);
    } else {
        const double eps = sqrt((q - 1.0) * (q + 1.0));
        const double d = fmax(asinh(eps), d_min);
        if (graded)
            graded_outside(&x, d);
        else
            integrate(&x, d, lmax, 0);
    }
    const double scale = (p + 1.0) / PI; /* aspect * norm */
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        m[k] = scale * x.sum[k];
    return x.nodes;
}
