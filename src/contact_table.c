/* Tabulated exact moments: piecewise bicubic Hermite on the sphere of directions.
 *
 * The moments are homogeneous of degree 0 in (v1, v2, aw), so they live on the unit sphere.
 * Sign flips of v1, v2, aw map the exact moments onto each other (mirrors of the spot about its
 * axes, and reversal v -> -v): moment k is odd in exactly the components listed in `parity`
 * below, even in the others, so one octant v1, v2, aw >= 0 holds everything.
 *
 * Coordinates. With w = (v1/aspect, v2, aw), r = |(w1, w2)| and z = w3, the instantaneous centre
 * lies on the spot edge iff r = z: the moments are smooth on either side of that cone but not
 * across it (their second derivative is singular there: for the circle like |1 - k|^(-1/2) with
 * Hertz pressure, log|1 - k| with uniform). The octant is cut into two pieces along it, each its
 * own grid:
 *   inner (P in the spot):   k = r/z in [0, 1], t = sqrt(1 - k)
 *   outer (P outside):       q = z/r in [0, 1], t = sqrt(1 - q)
 * t = 0 on the edge in both; the square root grades the grid toward the edge and turns the
 * singular powers of (1 - k) into smoother powers of t. The azimuth is tau = x2/(x1 + x2) in
 * [0, 1] with x = (|v1|/ls, |v2|): ls = aspect in the inner piece and on the edge (the moments
 * depend on w there), going linearly in q to 1 at pure sliding (where they depend on the
 * direction of v itself); this keeps elongated spots accurate. Both coordinates are cheap (two
 * sqrt, a few divisions) and no grid cell crosses the edge.
 *
 * On each uniform (t, tau) grid the nodes hold the exact moments and their t-, tau- and cross
 * derivatives, from fourth-order finite differences (one-sided at the grid's ends, so never
 * across the edge); a cell is the bicubic Hermite patch of its four corners.
 *
 * For a range of aspects, tables are built at aspect nodes uniform in log(aspect) and combined by
 * cubic Lagrange interpolation in log(aspect) at the same (t, tau): the edge stays at t = 0 for
 * every aspect, so the interpolation is smooth.
 */
#include <math.h>
#include <stdlib.h>

#include "contact_internal.h"

enum { NQ = 4 };
/* Spacing of aspect nodes in log(aspect). */
#define LOG_ASPECT_STEP 0.1

struct contact_table {
    double p;
    int nt, nu;       /* cells of each piece's grid in t and tau */
    int nnode;        /* (nt + 1) (nu + 1) */
    int na;           /* aspect nodes */
    double log_a0;    /* log of the first */
    double dlog;      /* spacing in log(aspect), 0 when na == 1 */
    double *aspect;   /* na values */
    double *data;     /* [na][2 pieces][nnode][NQ: f, h f_t, h f_tau, h^2 f_t_tau][8] */
};

/* Odd components of each moment: bit 0 v1, bit 1 v2, bit 2 aw (derived in docs/contact.md). */
static const unsigned parity[CONTACT_NMOMENTS] = {1u, 2u, 4u, 4u, 7u, 4u, 2u, 2u};
/* Whether a 3-bit set has an odd number of bits. */
static const int odd3[8] = {0, 1, 1, 0, 1, 0, 0, 1};

static size_t node_offset(const contact_table *tb, int ia, int piece, int i, int j)
{
    return ((((size_t)ia * 2 + (size_t)piece) * (size_t)tb->nnode) + (size_t)i * (size_t)(tb->nu + 1) +
            (size_t)j) *
           NQ * CONTACT_NMOMENTS;
}

/* Cells of the grids. 24 x 16 keeps RG-1-like spots (aspect 0.4..2.5, p <= 4) within ~5e-5 f N;
 * elongated spots need proportionally more of both, peaked pressure (large p, the moments vary
 * on a scale ~ 1/sqrt(p) near pure spin) more in t. Measured, docs/contact.md. */
static void grid_size(double aspect_min, double aspect_max, double p, int *nt, int *nu)
{
    const double e = fmax(1.0 / aspect_min, aspect_max);
    const double ge = fmax(1.0, e / 2.5), gp = fmax(1.0, sqrt((p + 1.0) / 5.0));
    *nt = (int)fmin(200.0, ceil(24.0 * fmax(ge, gp)));
    *nu = (int)fmin(128.0, ceil(16.0 * ge));
}

/* The azimuth is measured on (v1/ls, v2): ls = aspect near the edge cone (where the moments
 * depend on w), going to 1 toward pure sliding (where they depend on the direction of v). */
static double azimuth_scale(int piece, double lam, double q)
{
    return piece == 0 ? lam : 1.0 + (lam - 1.0) * q;
}

/* Point of the octant at grid coordinates (t, tau) of a piece, for aspect lam. */
static void node_direction(int piece, double t, double tau, double lam, double *v1, double *v2,
                           double *aw)
{
    const double s = 1.0 - t * t;
    double r, z;
    if (piece == 0) {
        r = s;
        z = 1.0;
    } else {
        r = 1.0;
        z = s;
    }
    /* tau = v2/(v1/ls + v2), ls = azimuth_scale; r = |(v1/lam, v2)| */
    const double ls = azimuth_scale(piece, lam, s);
    const double x1 = (1.0 - tau) * ls, x2 = tau; /* (v1, v2) up to a factor */
    const double n = sqrt(x1 * x1 / (lam * lam) + x2 * x2);
    *v1 = r * x1 / n;
    *v2 = r * x2 / n;
    *aw = z;
}

/* h * derivative at node i of f[0..n] (stride st), fourth order, one-sided near the ends. */
static double fd4(const double *f, int st, int n, int i)
{
#define F(k) f[(size_t)(k) * (size_t)st]
    if (i >= 2 && i <= n - 2)
        return (F(i - 2) - 8.0 * F(i - 1) + 8.0 * F(i + 1) - F(i + 2)) / 12.0;
    if (i == 0)
        return (-25.0 * F(0) + 48.0 * F(1) - 36.0 * F(2) + 16.0 * F(3) - 3.0 * F(4)) / 12.0;
    if (i == 1)
        return (-3.0 * F(0) - 10.0 * F(1) + 18.0 * F(2) - 6.0 * F(3) + F(4)) / 12.0;
    if (i == n - 1)
        return (3.0 * F(n) + 10.0 * F(n - 1) - 18.0 * F(n - 2) + 6.0 * F(n - 3) - F(n - 4)) / 12.0;
    return (25.0 * F(n) - 48.0 * F(n - 1) + 36.0 * F(n - 2) - 16.0 * F(n - 3) + 3.0 * F(n - 4)) /
           12.0;
#undef F
}

/* Derivatives of one piece from its node values (quantity 0 filled). */
static void piece_derivatives(double *d, int NT, int NU)
{
    const int sn = NQ * CONTACT_NMOMENTS;     /* stride between nodes */
    const int si = (NU + 1) * sn;             /* stride in t */
    for (int i = 0; i <= NT; i++)
        for (int j = 0; j <= NU; j++)
            for (int k = 0; k < CONTACT_NMOMENTS; k++) {
                double *node = d + (size_t)(i * (NU + 1) + j) * (size_t)sn;
                node[1 * CONTACT_NMOMENTS + k] = fd4(d + (size_t)j * sn + k, si, NT, i);
                node[2 * CONTACT_NMOMENTS + k] = fd4(d + (size_t)i * si + k, sn, NU, j);
            }
    for (int i = 0; i <= NT; i++)
        for (int j = 0; j <= NU; j++)
            for (int k = 0; k < CONTACT_NMOMENTS; k++) {
                double *node = d + (size_t)(i * (NU + 1) + j) * (size_t)sn;
                node[3 * CONTACT_NMOMENTS + k] =
                    fd4(d + (size_t)i * si + CONTACT_NMOMENTS + k, sn, NU, j);
            }
}

int contact_table_make(double aspect_min, double aspect_max, double p, contact_table **out,
                       shimmy_error *err)
{
    *out = NULL;
    if (!(aspect_min > 0.0) || !(aspect_max >= aspect_min) || !isfinite(aspect_max) ||
        !(p >= 0.0) || !isfinite(p))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "friction table: need 0 < aspect_min <= aspect_max and p >= 0 "
                                "(got aspects %g..%g, p = %g)",
                                aspect_min, aspect_max, p);
    /* beyond, grid_size's capped grids lose accuracy (contact_internal.h) */
    double lo, hi;
    const char *why = contact_method_aspects(SHIMMY_FRICTION_TABLE, &lo, &hi);
    if (!(aspect_min >= lo && aspect_max <= hi))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "friction table: b/a from %g to %g: %s for %g <= b/a <= %g only",
                                aspect_min, aspect_max, why, lo, hi);
    contact_table *tb = calloc(1, sizeof *tb);
    if (!tb)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "friction table: out of memory");
    const double span = log(aspect_max / aspect_min);
    tb->p = p;
    tb->log_a0 = log(aspect_min);
    if (span <= 1e-12) {
        tb->na = 1;
        tb->dlog = 0.0;
    } else {
        int n = (int)ceil(span / LOG_ASPECT_STEP) + 1;
        tb->na = n < 4 ? 4 : n;
        tb->dlog = span / (tb->na - 1);
    }
    tb->aspect = malloc((size_t)tb->na * sizeof(double));
    grid_size(aspect_min, aspect_max, p, &tb->nt, &tb->nu);
    tb->nnode = (tb->nt + 1) * (tb->nu + 1);
    tb->data = malloc((size_t)tb->na * 2 * (size_t)tb->nnode * NQ * CONTACT_NMOMENTS * sizeof(double));
    if (!tb->aspect || !tb->data) {
        const int na = tb->na;
        contact_table_delete(tb);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "friction table: out of memory (%d aspects)",
                                na);
    }
    contact_shape *shapes = malloc((size_t)tb->na * sizeof *shapes);
    if (!shapes) {
        contact_table_delete(tb);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "friction table: out of memory");
    }
    for (int ia = 0; ia < tb->na; ia++) {
        tb->aspect[ia] = tb->na == 1 ? aspect_min : exp(tb->log_a0 + ia * tb->dlog);
        contact_shape_init(&shapes[ia], tb->aspect[ia], p);
    }

    const int NT = tb->nt, NU = tb->nu, NNODE = tb->nnode;
    const long total = (long)tb->na * 2 * NNODE;
    /* a table of one aspect (RG-1: 1700 nodes, 2 ms) is built faster than threads start, and a
     * parallel region would leave idle threads spinning on the other core */
#pragma omp parallel for schedule(dynamic, 16) if (total > 4000)
    for (long idx = 0; idx < total; idx++) {
        const int ia = (int)(idx / (2 * NNODE));
        const int piece = (int)((idx / NNODE) % 2);
        const int node = (int)(idx % NNODE);
        const int i = node / (NU + 1), j = node % (NU + 1);
        double v1, v2, aw;
        node_direction(piece, (double)i / NT, (double)j / NU, tb->aspect[ia], &v1, &v2, &aw);
        contact_moments_exact(&shapes[ia], v1, v2, aw, tb->data + node_offset(tb, ia, piece, i, j));
    }
    free(shapes);
    for (int ia = 0; ia < tb->na; ia++)
        for (int piece = 0; piece < 2; piece++)
            piece_derivatives(tb->data + node_offset(tb, ia, piece, 0, 0), NT, NU);
    *out = tb;
    return SHIMMY_OK;
}

void contact_table_delete(contact_table *table)
{
    if (!table)
        return;
    free(table->aspect);
    free(table->data);
    free(table);
}

/* Cubic Hermite basis at s in [0, 1]: weights of f0, h f0', f1, h f1'. */
static void hermite(double s, double w[4])
{
    const double s2 = s * s, s3 = s2 * s;
    w[0] = 2.0 * s3 - 3.0 * s2 + 1.0;
    w[1] = s3 - 2.0 * s2 + s;
    w[2] = -2.0 * s3 + 3.0 * s2;
    w[3] = s3 - s2;
}

/* Cell index and local coordinate of x in [0, 1] on n cells (NaN goes to 0). */
static int locate(double x, int n, double *s)
{
    double g = x * n;
    if (!(g > 0.0))
        g = 0.0;
    if (g > n)
        g = n;
    int i = (int)g;
    if (i >= n)
        i = n - 1;
    *s = g - i;
    return i;
}

void contact_table_moments(const contact_table *table, double aspect, double v1, double v2,
                           double aw, double m[CONTACT_NMOMENTS])
{
    /* homogeneous of degree 0: bring extreme inputs to order one (squares below) */
    {
        const double s = fmax(fabs(v1), fmax(fabs(v2), fabs(aw)));
        if (!(s > 1e-100 && s < 1e100) && s > 0.0 && isfinite(s)) {
            v1 /= s;
            v2 /= s;
            aw /= s;
        }
    }
    /* fold into the octant */
    const unsigned neg = (v1 < 0.0 ? 1u : 0u) | (v2 < 0.0 ? 2u : 0u) | (aw < 0.0 ? 4u : 0u);
    const double x1 = fabs(v1), w1 = x1 / aspect, w2 = fabs(v2), z = fabs(aw);
    const double r = sqrt(w1 * w1 + w2 * w2);
    int piece;
    double t, ls;
    if (r <= z) {
        piece = 0;
        t = sqrt(1.0 - r / z);
        ls = aspect;
    } else {
        const double q = z / r;
        piece = 1;
        t = sqrt(1.0 - q);
        ls = azimuth_scale(1, aspect, q);
    }
    /* tau = w2/(x1/ls + w2), one division */
    const double den = x1 + w2 * ls;
    const double tau = den > 0.0 ? w2 * ls / den : 0.0;
    double st, su, wt[4], wu[4];
    const int i = locate(t, table->nt, &st), j = locate(tau, table->nu, &su);
    hermite(st, wt);
    hermite(su, wu);
    /* 16 weights: corner (a, b), quantity (value, d_t, d_tau, d_t d_tau) */
    double wq[4][NQ];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            const int c = 2 * a + b;
            wq[c][0] = wt[2 * a] * wu[2 * b];
            wq[c][1] = wt[2 * a + 1] * wu[2 * b];
            wq[c][2] = wt[2 * a] * wu[2 * b + 1];
            wq[c][3] = wt[2 * a + 1] * wu[2 * b + 1];
        }

    /* aspect weights */
    int ia0 = 0, nw = 1;
    double wa[4] = {1.0, 0.0, 0.0, 0.0};
    if (table->na > 1) {
        /* position in aspect nodes, held within half a spacing of the range (callers clamp) */
        double x = (log(aspect) - table->log_a0) / table->dlog;
        if (!(x > -0.5))
            x = -0.5;
        if (x > table->na - 0.5)
            x = table->na - 0.5;
        ia0 = (int)floor(x) - 1;
        if (ia0 > table->na - 4)
            ia0 = table->na - 4;
        if (ia0 < 0)
            ia0 = 0;
        nw = 4;
        /* cubic Lagrange weights on nodes ia0 .. ia0 + 3 */
        const double y = x - ia0, y1 = y - 1.0, y2 = y - 2.0, y3 = y - 3.0;
        wa[0] = -y1 * y2 * y3 / 6.0;
        wa[1] = y * y2 * y3 / 2.0;
        wa[2] = -y * y1 * y3 / 2.0;
        wa[3] = y * y1 * y2 / 6.0;
    }

    /* eight sums kept in registers: the 4 aspects x 4 corners x 4 quantities terms */
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0, s6 = 0, s7 = 0;
    for (int a = 0; a < nw; a++) {
        const double *n0 = table->data + node_offset(table, ia0 + a, piece, i, j);
        for (int c = 0; c < 4; c++) {
            const double *f = n0 + ((c >> 1) * (table->nu + 1) + (c & 1)) * NQ * CONTACT_NMOMENTS;
            for (int q = 0; q < NQ; q++, f += CONTACT_NMOMENTS) {
                const double w = wa[a] * wq[c][q];
                s0 += w * f[0];
                s1 += w * f[1];
                s2 += w * f[2];
                s3 += w * f[3];
                s4 += w * f[4];
                s5 += w * f[5];
                s6 += w * f[6];
                s7 += w * f[7];
            }
        }
    }
    const double acc[CONTACT_NMOMENTS] = {s0, s1, s2, s3, s4, s5, s6, s7};
    for (int k = 0; k < CONTACT_NMOMENTS; k++)
        m[k] = odd3[parity[k] & neg] ? -acc[k] : acc[k];
}
