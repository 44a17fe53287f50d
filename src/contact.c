/* Contact spot and dry friction: validation, method dispatch, regularisation (docs/model.md §2).
 *
 * Every method yields the eight dimensionless moments of contact_internal.h; this file turns
 * them into resultants (friction tensor, load, size and rolling shift enter exactly) and
 * regularises. Regularisation is the same for every method and acts on the resultants: with
 * q = sqrt(v1^2 + v2^2 + (a omega)^2) the homogeneous F and Mz are multiplied by
 * q / sqrt(q^2 + delta^2), q == 0 gives no friction. It keeps the direction of the exact law
 * (so friction still never does positive work) and only softens the jump at rest. N and My do
 * not depend on the kinematics.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact_internal.h"

#define PI 3.14159265358979323846

struct shimmy_friction {
    shimmy_friction_method method;
    double p;                       /* pressure exponent it was prepared for */
    double aspect_min, aspect_max;  /* range of b/a */
    contact_shape shape;            /* for p and the aspect of the spot it was made for */
    contact_table *table;           /* SHIMMY_FRICTION_TABLE only */
};

static int imax(int a, int b) { return a > b ? a : b; }

static const char *const method_names[] = {"exact", "table", "pade", "ellipsoid"};

const char *shimmy_friction_method_name(shimmy_friction_method method)
{
    if ((int)method < 0 || (int)method >= (int)(sizeof method_names / sizeof *method_names))
        return NULL;
    return method_names[method];
}

int shimmy_friction_method_parse(const char *name, shimmy_friction_method *method)
{
    for (int k = 0; k < (int)(sizeof method_names / sizeof *method_names); k++) {
        if (name && !strcmp(name, method_names[k])) {
            *method = (shimmy_friction_method)k;
            return SHIMMY_OK;
        }
    }
    return SHIMMY_EINVAL;
}

int shimmy_spot_check(const shimmy_spot *s, shimmy_error *err)
{
    /* Written as !(x > 0) so that NaN fails too. */
    if (!(s->a > 0.0) || !isfinite(s->a))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: a = %g: expected a finite semi-axis > 0 m",
                                s->a);
    if (!(s->b > 0.0) || !isfinite(s->b))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: b = %g: expected a finite semi-axis > 0 m",
                                s->b);
    if (!(s->b / s->a >= 1.0 / CONTACT_ASPECT_LIMIT) || !(s->b / s->a <= CONTACT_ASPECT_LIMIT))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: b/a = %g/%g = %g: expected %g <= b/a <= %g (a spot more "
                                "elongated is a line contact)",
                                s->b, s->a, s->b / s->a, 1.0 / CONTACT_ASPECT_LIMIT,
                                CONTACT_ASPECT_LIMIT);
    if (!(s->f1 > 0.0) || !isfinite(s->f1))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: f1 = %g: expected a finite friction coefficient > 0",
                                s->f1);
    if (!(s->f2 > 0.0) || !isfinite(s->f2))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: f2 = %g: expected a finite friction coefficient > 0",
                                s->f2);
    if (!(s->N >= 0.0) || !isfinite(s->N))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: N = %g: expected a finite normal load >= 0 N",
                                s->N);
    if (!isfinite(s->h) || !(fabs(s->h) * s->a <= 1.0))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: h = %g 1/m with a = %g m gives |h| a = %g: expected |h| a <= 1 "
                                "(pressure >= 0 on the spot)",
                                s->h, s->a, fabs(s->h) * s->a);
    if (!(s->delta >= 0.0) || !isfinite(s->delta))
        return shimmy_error_set(err, SHIMMY_EINVAL, "spot: delta = %g: expected a finite regularisation speed >= 0 m/s",
                                s->delta);
    /* the resultants are at most ~ f N max(a, b, 1) (|Mz| <= f N |xi|, My <= N a) */
    if (!isfinite(4.0 * fmax(s->f1, s->f2) * s->N * fmax(1.0, fmax(s->a, s->b))))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: f N a = %g x %g x %g overflows: expected finite resultants",
                                fmax(s->f1, s->f2), s->N, fmax(s->a, s->b));
    switch (s->pressure) {
    case SHIMMY_PRESSURE_UNIFORM:
        if (s->exponent != 0.0)
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "spot: exponent = %g with uniform pressure: expected 0", s->exponent);
        break;
    case SHIMMY_PRESSURE_HERTZ:
        if (s->exponent != 0.5)
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "spot: exponent = %g with Hertz pressure: expected 0.5", s->exponent);
        break;
    case SHIMMY_PRESSURE_POWER:
        if (!(s->exponent >= 0.0) || !(s->exponent <= 50.0))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "spot: exponent = %g: expected a pressure exponent p in [0, 50]",
                                    s->exponent);
        break;
    default:
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: pressure = %d: expected uniform (0), hertz (1) or power (2)",
                                (int)s->pressure);
    }
    return SHIMMY_OK;
}

/* The kinematics (v1, v2, aw = a omega) as the laws take them: divided by 2^k when the largest
 * component is beyond 2^+-500, so that no square overflows or underflows (exact; the moments
 * depend on the direction alone). Returns k. */
static int kinematics(const shimmy_spot *spot, double *v1, double *v2, double omega, double *aw)
{
    /* the usual case, on the hot path: no scaling, a few compares */
    const double aw0 = spot->a * omega;
    const double big = fmax(fmax(fabs(*v1), fabs(*v2)), fabs(aw0));
    if (big == 0.0 || (big >= 0x1p-500 && big < 0x1p501)) {
        *aw = aw0;
        return 0;
    }
    int k = INT_MIN;
    const double c[3] = {*v1, *v2, omega};
    for (int i = 0; i < 3; i++)
        if (c[i] != 0.0)
            k = imax(k, ilogb(c[i]) + (i == 2 ? ilogb(spot->a) : 0));
    if (k == INT_MIN || (k >= -500 && k <= 500)) {
        *aw = spot->a * omega;
        return 0;
    }
    *v1 = ldexp(*v1, -k);
    *v2 = ldexp(*v2, -k);
    /* a omega itself may overflow (then a 2^-k omega cannot) */
    *aw = isfinite(aw0) ? ldexp(aw0, -k) : ldexp(spot->a, -k) * omega;
    return k;
}

/* The regularisation of the file comment for kinematics scaled by 2^-k; returns 0 when there
 * is no motion at all. */
static int regularise(const shimmy_spot *spot, double v1, double v2, double aw, int k,
                      shimmy_contact_load *out)
{
    const double q = sqrt(v1 * v1 + v2 * v2 + aw * aw);
    if (!(q > 0.0)) {
        out->F1 = out->F2 = out->Mz = 0.0;
        return 0;
    }
    if (spot->delta > 0.0) {
        /* q / sqrt(q^2 + delta^2), in the scaled q when k != 0 */
        const double s = k == 0 ? q / sqrt(q * q + spot->delta * spot->delta)
                                : 1.0 / hypot(1.0, ldexp(spot->delta / q, -k));
        out->F1 *= s;
        out->F2 *= s;
        out->Mz *= s;
    }
    return 1;
}

static void no_friction(const shimmy_spot *spot, shimmy_contact_load *out)
{
    static const double zero[CONTACT_NMOMENTS] = {0};
    contact_load_from_moments(spot, zero, out);
}

int shimmy_contact_exact(const shimmy_spot *spot, double v1, double v2, double omega,
                         shimmy_contact_load *out, shimmy_error *err)
{
    int status = shimmy_spot_check(spot, err);
    if (status)
        return status;
    if (!isfinite(v1) || !isfinite(v2) || !isfinite(omega))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "contact: kinematics (v1, v2, omega) = (%g, %g, %g): expected finite values",
                                v1, v2, omega);
    double aw;
    const int k = kinematics(spot, &v1, &v2, omega, &aw);
    if (v1 == 0.0 && v2 == 0.0 && aw == 0.0) {
        no_friction(spot, out);
        return SHIMMY_OK;
    }
    contact_shape shape;
    double m[CONTACT_NMOMENTS];
    contact_shape_init(&shape, spot->b / spot->a, spot->exponent);
    contact_moments_exact(&shape, v1, v2, aw, m);
    contact_load_from_moments(spot, m, out);
    regularise(spot, v1, v2, aw, k, out);
    return SHIMMY_OK;
}

int shimmy_friction_make(shimmy_friction_method method, const shimmy_spot *spot, double aspect_min,
                         double aspect_max, shimmy_friction **out, shimmy_error *err)
{
    *out = NULL;
    int status = shimmy_spot_check(spot, err);
    if (status)
        return status;
    if (!shimmy_friction_method_name(method))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "friction: method = %d: expected exact, table, pade or ellipsoid",
                                (int)method);
    if (!(aspect_min > 0.0) || !isfinite(aspect_min) || !(aspect_max >= aspect_min) ||
        !isfinite(aspect_max))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "friction: aspect range [%g, %g]: expected 0 < aspect_min <= aspect_max",
                                aspect_min, aspect_max);
    status = contact_check_aspects(method, fmin(aspect_min, spot->b / spot->a),
                                   fmax(aspect_max, spot->b / spot->a), err);
    if (status)
        return status;
    shimmy_friction *fr = calloc(1, sizeof *fr);
    if (!fr)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "friction: out of memory");
    fr->method = method;
    fr->p = spot->exponent;
    fr->aspect_min = aspect_min;
    fr->aspect_max = aspect_max;
    contact_shape_init(&fr->shape, spot->b / spot->a, fr->p);
    if (method == SHIMMY_FRICTION_TABLE) {
        status = contact_table_make(aspect_min, aspect_max, fr->p, &fr->table, err);
        if (status) {
            free(fr);
            return status;
        }
    }
    *out = fr;
    return SHIMMY_OK;
}

void shimmy_friction_delete(shimmy_friction *friction)
{
    if (!friction)
        return;
    contact_table_delete(friction->table);
    free(friction);
}

shimmy_friction_method shimmy_friction_get_method(const shimmy_friction *friction)
{
    return friction->method;
}

/* The prepared law fixes the pressure exponent; the spot gives size, load, f, h and delta.
 * Aspects outside the prepared range are held at its ends for the table (callers size the
 * range from their a(N), b(N) tables). */
void shimmy_friction_eval(const shimmy_friction *friction, const shimmy_spot *spot, double v1,
                          double v2, double omega, shimmy_contact_load *out)
{
    double aw;
    const int k = kinematics(spot, &v1, &v2, omega, &aw);
    if (v1 == 0.0 && v2 == 0.0 && aw == 0.0) {
        no_friction(spot, out);
        return;
    }
    double m[CONTACT_NMOMENTS];
    const double aspect = spot->b / spot->a;
    /* the prepared shape serves as it is unless a(N), b(N) moved the aspect; evaluations
     * then use a local one and leave the shared law untouched (thread-safe) */
    const contact_shape *shape = &friction->shape;
    contact_shape moved;
    if (aspect != shape->aspect && friction->method != SHIMMY_FRICTION_TABLE) {
        moved = *shape;
        moved.aspect = aspect;
        moved.norm = (moved.p + 1.0) / (PI * aspect);
        if (friction->method != SHIMMY_FRICTION_EXACT)
            contact_law_constants_init(&moved);
        shape = &moved;
    }
    switch (friction->method) {
    case SHIMMY_FRICTION_TABLE: {
        const double asp = fmin(fmax(aspect, friction->aspect_min), friction->aspect_max);
        contact_table_moments(friction->table, asp, v1, v2, aw, m);
        break;
    }
    case SHIMMY_FRICTION_PADE:
        contact_pade_moments(shape, v1, v2, aw, m);
        break;
    case SHIMMY_FRICTION_ELLIPSOID:
        contact_ellipsoid_moments(shape, v1, v2, aw, m);
        break;
    case SHIMMY_FRICTION_EXACT:
    default:
        contact_moments_exact(shape, v1, v2, aw, m);
        break;
    }
    contact_load_from_moments(spot, m, out);
    regularise(spot, v1, v2, aw, k, out);
}

int contact_check_aspects(shimmy_friction_method method, double lo, double hi,
                          shimmy_error *err)
{
    double mlo, mhi;
    const char *why = contact_method_aspects(method, &mlo, &mhi);
    if (lo >= mlo && hi <= mhi)
        return SHIMMY_OK;
    return shimmy_error_set(err, SHIMMY_EINVAL,
                            "friction: method = %s with b/a from %g to %g: %s for %g <= b/a <= %g "
                            "only: expected b/a there, or method = exact (%g <= b/a <= %g)",
                            method_names[method], lo, hi, why ? why : "it is made", mlo, mhi,
                            1.0 / CONTACT_ASPECT_LIMIT, CONTACT_ASPECT_LIMIT);
}

int contact_check_law(const shimmy_friction *friction, const shimmy_spot *spot,
                      shimmy_error *err)
{
    int status = shimmy_spot_check(spot, err);
    if (status)
        return status;
    if (spot->exponent != friction->p)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: pressure exponent %g: the %s law was prepared for %g",
                                spot->exponent, method_names[friction->method], friction->p);
    const double aspect = spot->b / spot->a;
    int rc = contact_check_aspects(friction->method, aspect, aspect, err);
    if (rc)
        return rc;
    /* the table is only exact inside the aspects it was built for: no silent clamp here */
    if (friction->method == SHIMMY_FRICTION_TABLE &&
        !(aspect >= friction->aspect_min && aspect <= friction->aspect_max))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "spot: b/a = %g: the table law was prepared for b/a in [%g, %g]",
                                aspect, friction->aspect_min, friction->aspect_max);
    return SHIMMY_OK;
}

int shimmy_friction_eval_array(const shimmy_friction *friction, const shimmy_spot *spot, size_t n,
                               const double *v1, const double *v2, const double *omega,
                               const ptrdiff_t stride[3], shimmy_contact_load *out,
                               shimmy_error *err)
{
    if (!friction || !spot || (n > 0 && (!v1 || !v2 || !omega || !stride || !out)))
        return shimmy_error_set(err, SHIMMY_EINVAL, "friction array: a NULL argument");
    int status = contact_check_law(friction, spot, err);
    if (status)
        return status;
    for (size_t i = 0; i < n; i++) {
        const double x = v1[(ptrdiff_t)i * stride[0]], y = v2[(ptrdiff_t)i * stride[1]],
                     w = omega[(ptrdiff_t)i * stride[2]];
        if (!isfinite(x) || !isfinite(y) || !isfinite(w))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "kinematics %zu: (v1, v2, omega) = (%g, %g, %g): expected "
                                    "finite values",
                                    i, x, y, w);
        shimmy_friction_eval(friction, spot, x, y, w, &out[i]);
    }
    return SHIMMY_OK;
}
