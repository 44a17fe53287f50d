/* A spot shape in units of a (ellipse of aspect b/a, pressure (1 - s^2)^p), and the resultants
 * of an actual spot from the eight dimensionless moments (contact_internal.h): the leaf that
 * every friction method uses. */
#include <math.h>

#include "contact_internal.h"

#define PI 3.14159265358979323846

void contact_shape_init(contact_shape *shape, double aspect, double p)
{
    shape->aspect = aspect;
    shape->p = p;
    /* beta0 = B(1/2, p+1); by recurrence from p = 0 or 1/2 where 2p is a modest integer. */
    double beta0;
    const double twop = 2.0 * p;
    if (twop == floor(twop) && twop <= 100.0) {
        const int n = (int)twop;
        double pk = (n % 2) ? 0.5 : 0.0;
        beta0 = (n % 2) ? PI / 2.0 : 2.0;
        while (pk + 0.5 < p) {
            pk += 1.0;
            beta0 *= 2.0 * pk / (2.0 * pk + 1.0); /* B(1/2, p+1) = B(1/2, p) 2p/(2p+1) */
        }
    } else {
        beta0 = exp(lgamma(0.5) + lgamma(p + 1.0) - lgamma(p + 1.5));
    }
    shape->beta0 = beta0;
    shape->beta2 = beta0 / (2.0 * p + 3.0);
    shape->norm = (p + 1.0) / (PI * aspect);
    contact_law_constants_init(shape);
}

void contact_load_from_moments(const shimmy_spot *spot, const double m[CONTACT_NMOMENTS],
                               shimmy_contact_load *out)
{
    const double N = spot->N, a = spot->a, ha = spot->h * spot->a;
    out->F1 = -spot->f1 * N * (m[0] + ha * m[4]);
    out->F2 = -spot->f2 * N * (m[1] + ha * m[5]);
    out->Mz = spot->f1 * N * a * (m[2] + ha * m[6]) - spot->f2 * N * a * (m[3] + ha * m[7]);
    out->N = N;
    out->My = -spot->h * N * a * a / (2.0 * (spot->exponent + 2.0)); /* eq. 15 */
}

const char *contact_method_aspects(shimmy_friction_method method, double *lo, double *hi)
{
    *lo = 1.0 / CONTACT_ASPECT_LIMIT;
    *hi = CONTACT_ASPECT_LIMIT;
    if (method == SHIMMY_FRICTION_TABLE) {
        *lo = 0.05;
        *hi = 5.0;
        return "the table holds 1e-4 f N";
    }
    if (method == SHIMMY_FRICTION_PADE) {
        *lo = 0.4;
        *hi = 10.0;
        return "the Pade law dissipates";
    }
    return NULL;
}
