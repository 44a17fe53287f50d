/* Measures of a periodic orbit as AUTO's collocation gives it: on each of NTST mesh intervals
 * the solution is the polynomial of degree NCOL through NCOL + 1 stored points, so its mean and
 * its extrema are taken from those polynomials, not from the stored points alone. */
#include <math.h>
#include <string.h>

#include "bifurcation_internal.h"

/* Value of state i's polynomial on interval j at time t. */
static double poly(const double *rows, int n, int ncol, int j, int i, double t)
{
    const double *r0 = rows + (size_t)j * ncol * (n + 1);
    double s = 0;
    for (int a = 0; a <= ncol; a++) {
        double ta = r0[a * (n + 1)], l = 1;
        for (int b = 0; b <= ncol; b++)
            if (b != a)
                l *= (t - r0[b * (n + 1)]) / (ta - r0[b * (n + 1)]);
        s += l * r0[a * (n + 1) + 1 + i];
    }
    return s;
}

/* The largest of sign * state i on interval j: a scan, then golden sections. */
static double interval_extreme(const double *rows, int n, int ncol, int j, int i, double sign)
{
    const double *r0 = rows + (size_t)j * ncol * (n + 1);
    double t0 = r0[0], t1 = r0[ncol * (n + 1)], h = (t1 - t0) / 32, best = -INFINITY, tb = t0;
    for (int k = 0; k <= 32; k++) {
        double t = t0 + k * h, v = sign * poly(rows, n, ncol, j, i, t);
        if (v > best)
            best = v, tb = t;
    }
    double a = fmax(t0, tb - h), b = fmin(t1, tb + h), g = (sqrt(5.0) - 1) / 2;
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = sign * poly(rows, n, ncol, j, i, c), fd = sign * poly(rows, n, ncol, j, i, d);
    for (int it = 0; it < 60 && b - a > 1e-15 * (1 + fabs(b)); it++) {
        if (fc > fd) {
            b = d, d = c, fd = fc;
            c = b - g * (b - a);
            fc = sign * poly(rows, n, ncol, j, i, c);
        } else {
            a = c, c = d, fc = fd;
            d = a + g * (b - a);
            fd = sign * poly(rows, n, ncol, j, i, d);
        }
    }
    return fmax(best, fmax(fc, fd));
}

/* The extreme of sign * state i over the orbit: the intervals around the stored extreme. */
static double orbit_extreme(const double *rows, int ntpl, int n, int ntst, int ncol, int i,
                            double sign)
{
    int k = 0;
    for (int r = 1; r < ntpl; r++)
        if (sign * rows[r * (n + 1) + 1 + i] > sign * rows[k * (n + 1) + 1 + i])
            k = r;
    double best = sign * rows[k * (n + 1) + 1 + i];
    int j = k / ncol;
    int cand[4] = {j - 1, j, j + 1, -1}, nc = 3;
    if (k == 0 || k == ntpl - 1) /* periodic: the first and last intervals meet */
        cand[nc++] = k == 0 ? ntst - 1 : 0;
    for (int c = 0; c < nc; c++)
        if (cand[c] >= 0 && cand[c] < ntst)
            best = fmax(best, interval_extreme(rows, n, ncol, cand[c], i, sign));
    return sign * best;
}

void orbit_measure(const double *rows, int ntpl, int n, int ntst, int ncol, double *mean,
                   double *amplitude)
{
    /* 4-point Gauss-Legendre on each interval: exact for the polynomials (NCOL <= 7) */
    static const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                0.8611363115940526};
    static const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                0.3478548451374538};
    if (ntst * ncol + 1 != ntpl || ncol < 1 || ncol > 7) {
        for (int i = 0; i < n; i++)
            mean[i] = amplitude[i] = NAN;
        return;
    }
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int j = 0; j < ntst; j++) {
            const double *r0 = rows + (size_t)j * ncol * (n + 1);
            double t0 = r0[0], t1 = r0[ncol * (n + 1)], hm = (t1 - t0) / 2, tm = (t1 + t0) / 2;
            for (int q = 0; q < 4; q++)
                s += hm * w[q] * poly(rows, n, ncol, j, i, tm + hm * x[q]);
        }
        double span = rows[(size_t)(ntpl - 1) * (n + 1)] - rows[0];
        mean[i] = s / span;
        double hi = orbit_extreme(rows, ntpl, n, ntst, ncol, i, 1);
        double lo = orbit_extreme(rows, ntpl, n, ntst, ncol, i, -1);
        amplitude[i] = (hi - lo) / 2;
    }
}
