/* The tabulated friction law against the exact reference: the sign symmetries the table folds
 * by (checked on the exact moments themselves), its error over >= 1e5 random directions (uniform
 * on the sphere and crowded about the spot-edge cone and the poles), the symmetry and
 * homogeneity of the interpolant, interpolation in aspect, and bad arguments. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "random.h"
#include "contact_internal.h"

#define PI 3.14159265358979323846

static unsigned long long rng = 0x2545F4914F6CDD1DULL;

/* Odd components of each moment (bit 0 v1, bit 1 v2, bit 2 aw); see src/contact_table.c. */
static const unsigned parity[CONTACT_NMOMENTS] = {1u, 2u, 4u, 4u, 7u, 4u, 2u, 2u};

static double flip_sign(int k, unsigned flip)
{
    const unsigned odd = parity[k] & flip;
    return ((odd & 1u) ^ ((odd >> 1) & 1u) ^ ((odd >> 2) & 1u)) ? -1.0 : 1.0;
}

/* A random direction: a third uniform, a third within ~2% of the edge cone r = z, a third near
 * the pure-spin and pure-sliding poles. */
static void direction(double aspect, int it, double *v1, double *v2, double *aw)
{
    *v1 = random_normal(&rng);
    *v2 = random_normal(&rng);
    *aw = random_normal(&rng);
    const double r = hypot(*v1 / aspect, *v2);
    switch (it % 3) {
    case 1:
        *aw = copysign(r * (1.0 + 0.02 * random_normal(&rng)), *aw);
        break;
    case 2:
        if (it % 2)
            *aw = copysign(r * exp(6.0 * random_uniform(&rng)), *aw);
        else
            *aw = copysign(r * exp(-6.0 * random_uniform(&rng)), *aw);
        break;
    default:
        break;
    }
}

/* Worst error over n directions, in units of f N, of F1, F2 and Mz/a for friction tensor
 * (f1, f2) and rolling shift h a = +-ha (the moments' combinations that the resultants use). */
static double table_error(const contact_table *tb, double aspect, double p, double f1, double f2,
                          double ha, int n, double where[3])
{
    contact_shape sh;
    contact_shape_init(&sh, aspect, p);
    const double fmax_ = fmax(f1, f2);
    double worst = 0;
    for (int it = 0; it < n; it++) {
        double v1, v2, aw, m[CONTACT_NMOMENTS], me[CONTACT_NMOMENTS], d[CONTACT_NMOMENTS];
        direction(aspect, it, &v1, &v2, &aw);
        contact_table_moments(tb, aspect, v1, v2, aw, m);
        contact_moments_exact(&sh, v1, v2, aw, me);
        for (int k = 0; k < CONTACT_NMOMENTS; k++)
            d[k] = m[k] - me[k];
        for (int hs = -1; hs <= 1; hs += 2) {
            const double e1 = f1 * fabs(d[0] + hs * ha * d[4]);
            const double e2 = f2 * fabs(d[1] + hs * ha * d[5]);
            const double e3 = fabs(f1 * (d[2] + hs * ha * d[6]) - f2 * (d[3] + hs * ha * d[7]));
            const double e = fmax(e1, fmax(e2, e3)) / fmax_;
            if (e > worst) {
                worst = e;
                where[0] = v1;
                where[1] = v2;
                where[2] = aw;
            }
        }
    }
    return worst;
}

int main(void)
{
    /* the symmetries, on the exact moments (the table relies on them) */
    {
        contact_shape sh;
        contact_shape_init(&sh, 0.75, 0.5);
        double worst = 0;
        for (int it = 0; it < 2000; it++) {
            double v1 = random_normal(&rng), v2 = random_normal(&rng), aw = random_normal(&rng), m[8], mf[8];
            const unsigned flip = 1u + (unsigned)(it % 7);
            contact_moments_exact(&sh, v1, v2, aw, m);
            contact_moments_exact(&sh, flip & 1u ? -v1 : v1, flip & 2u ? -v2 : v2,
                                  flip & 4u ? -aw : aw, mf);
            for (int k = 0; k < CONTACT_NMOMENTS; k++)
                worst = fmax(worst, fabs(mf[k] - flip_sign(k, flip) * m[k]));
        }
        CHECK(worst <= 1e-13, "exact moments break the sign symmetries by %.3g", worst);
    }

    /* RG-1's spot (Hertz, b/a = 0.75, f = 0.6/0.5, h a = 0.4): 1e5 directions */
    contact_table *tb = NULL;
    shimmy_error err = {0};
    CHECK(contact_table_make(0.75, 0.75, 0.5, &tb, &err) == SHIMMY_OK, "make: %s", err.message);
    if (tb) {
        double where[3] = {0};
        const double e = table_error(tb, 0.75, 0.5, 0.6, 0.5, 0.4, 100000, where);
        printf("RG-1 spot: worst table error %.3g f N at (v1, v2, aw) = (%.4g, %.4g, %.4g)\n", e,
               where[0], where[1], where[2]);
        CHECK(e <= 1e-4, "RG-1 table error %.3g f N > 1e-4", e);

        /* the interpolant keeps the symmetries exactly and is homogeneous of degree 0 */
        double worst_sym = 0, worst_hom = 0;
        for (int it = 0; it < 20000; it++) {
            double v1, v2, aw, m[8], mf[8], ms[8];
            direction(0.75, it, &v1, &v2, &aw);
            const unsigned flip = (unsigned)(it % 8);
            contact_table_moments(tb, 0.75, v1, v2, aw, m);
            contact_table_moments(tb, 0.75, flip & 1u ? -v1 : v1, flip & 2u ? -v2 : v2,
                                  flip & 4u ? -aw : aw, mf);
            const double sc = (it % 3 == 0) ? 1e3 : (it % 3 == 1) ? 1e-250 : 1e250;
            contact_table_moments(tb, 0.75, sc * v1, sc * v2, sc * aw, ms);
            for (int k = 0; k < CONTACT_NMOMENTS; k++) {
                worst_sym = fmax(worst_sym, fabs(mf[k] - flip_sign(k, flip) * m[k]));
                worst_hom = fmax(worst_hom, fabs(ms[k] - m[k]));
            }
        }
        CHECK(worst_sym == 0.0, "table breaks the sign symmetries by %.3g", worst_sym);
        CHECK(worst_hom <= 1e-13, "table not homogeneous of degree 0 (%.3g)", worst_hom);

        /* continuity across the edge cone: both pieces meet there */
        double worst_jump = 0;
        for (int it = 0; it < 200; it++) {
            const double al = 0.5 * PI * it / 199.0;
            const double w1 = cos(al), w2 = sin(al);
            double mi[8], mo[8];
            contact_table_moments(tb, 0.75, 0.75 * w1, w2, 1.0 + 1e-12, mi);
            contact_table_moments(tb, 0.75, 0.75 * w1, w2, 1.0 - 1e-12, mo);
            for (int k = 0; k < CONTACT_NMOMENTS; k++)
                worst_jump = fmax(worst_jump, fabs(mi[k] - mo[k]));
        }
        CHECK(worst_jump <= 1e-9, "table jumps by %.3g across the edge cone", worst_jump);
    }
    contact_table_delete(tb);
    tb = NULL;

    /* uniform circle, and the power family on an aspect range (interpolated in aspect) */
    CHECK(contact_table_make(1.0, 1.0, 0.0, &tb, &err) == SHIMMY_OK, "make: %s", err.message);
    if (tb) {
        double where[3];
        const double e = table_error(tb, 1.0, 0.0, 1.0, 1.0, 1.0, 30000, where);
        printf("uniform circle: worst table error %.3g f N\n", e);
        CHECK(e <= 1e-4, "uniform circle table error %.3g f N > 1e-4", e);
    }
    contact_table_delete(tb);
    tb = NULL;
    CHECK(contact_table_make(0.6, 0.9, 2.0, &tb, &err) == SHIMMY_OK, "make: %s", err.message);
    if (tb) {
        const double aspects[4] = {0.6, 0.66, 0.7777, 0.9};
        for (int i = 0; i < 4; i++) {
            double where[3];
            const double e = table_error(tb, aspects[i], 2.0, 0.6, 0.5, 0.4, 10000, where);
            printf("p = 2, aspect %g of [0.6, 0.9]: worst table error %.3g f N\n", aspects[i], e);
            CHECK(e <= 1e-4, "p = 2 aspect %g table error %.3g f N > 1e-4", aspects[i], e);
        }
    }
    contact_table_delete(tb);
    tb = NULL;

    /* elongated spots (the grid grows with elongation), to the limits the table takes, and
     * peaked pressure (grows with p) */
    const double extra[4][2] = {{0.25, 0.0}, {1.0, 20.0}, {5.0, 0.5}, {0.05, 0.5}};
    for (int c = 0; c < 4; c++) {
        CHECK(contact_table_make(extra[c][0], extra[c][0], extra[c][1], &tb, &err) == SHIMMY_OK,
              "make: %s", err.message);
        if (tb) {
            double where[3];
            const double e =
                table_error(tb, extra[c][0], extra[c][1], 0.6, 0.5, 0.4, 10000, where);
            printf("aspect %g, p = %g: worst table error %.3g f N\n", extra[c][0], extra[c][1], e);
            CHECK(e <= 1e-4, "aspect %g p %g table error %.3g f N > 1e-4", extra[c][0],
                  extra[c][1], e);
        }
        contact_table_delete(tb);
        tb = NULL;
    }

    /* bad arguments: a clear error, no table */
    CHECK(contact_table_make(0.0, 1.0, 0.5, &tb, &err) == SHIMMY_EINVAL && tb == NULL,
          "aspect_min = 0 accepted");
    CHECK(contact_table_make(0.9, 0.8, 0.5, &tb, &err) == SHIMMY_EINVAL && tb == NULL,
          "aspect_max < aspect_min accepted");
    CHECK(contact_table_make(1.0, 1.0, -1.0, &tb, &err) == SHIMMY_EINVAL && tb == NULL,
          "p < 0 accepted");
    CHECK(contact_table_make(1.0, 1.0, NAN, &tb, &err) == SHIMMY_EINVAL && tb == NULL,
          "p = NaN accepted");
    /* beyond its limits the capped grids are not accurate: refused, the limits named */
    CHECK(contact_table_make(0.5, 5.01, 0.5, &tb, &err) == SHIMMY_EINVAL && tb == NULL &&
              strstr(err.message, "0.05 <= b/a <= 5"),
          "b/a up to 5.01 accepted (%s)", err.message);
    CHECK(contact_table_make(0.0499, 1.0, 0.5, &tb, &err) == SHIMMY_EINVAL && tb == NULL,
          "b/a down to 0.0499 accepted");
    contact_table_delete(NULL);
    return check_report("test_contact_table");
}
