/* The limit surface W of a spot (docs/contact.md, "The limit surface"): the set of friction
 * wrenches (F1, F2, Mz) the spot carries while it sticks, and the inverse of the law on it.
 *
 * The resultants of a sliding spot depend only on the direction u of (v1, v2, a omega), so
 * Phi(u) maps the unit sphere onto a closed surface, the boundary of W. In the dimensionless
 * coordinates phi = (F1 / N, F2 / N, Mz / (N a)) a wrench l lies on the ray of phi(u) when
 * phi(u) is parallel to l with phi(u) . l > 0; its gauge is rho = |l| / |phi(u)| (W is rho <= 1,
 * the surface rho = 1) and u is the direction a slip starting from l takes. The ray of l is
 * found by Newton's method on the sphere: two unknowns (a step in the plane tangent at u), two
 * equations (the components of phi(u) across l), the Jacobian by differences. It starts where
 * the ellipsoid of the same pure-sliding and pure-spin limits would put u (the outward normal
 * of the ellipsoid at l), which the measured iterations (docs/contact.md) show is within the
 * basin for the spots of the project. */
#include <math.h>
#include <string.h>

#include "contact_internal.h"

#define LIMIT_MAX_ITER 40
#define LIMIT_TOL 1e-13     /* |component of phi across l| / |phi| at convergence */
#define LIMIT_FD_STEP 1e-7  /* difference step on the sphere, radians */
#define LIMIT_MAX_TURN 0.5  /* largest Newton step on the sphere, radians */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void unit3(double v[3])
{
    double n = sqrt(dot3(v, v));
    v[0] /= n;
    v[1] /= n;
    v[2] /= n;
}

/* Two unit vectors completing n (unit) to an orthonormal basis. */
static void complete_basis(const double n[3], double e1[3], double e2[3])
{
    double t[3] = {0, 0, 0};
    int k = fabs(n[0]) <= fabs(n[1]) ? (fabs(n[0]) <= fabs(n[2]) ? 0 : 2)
                                     : (fabs(n[1]) <= fabs(n[2]) ? 1 : 2);
    t[k] = 1.0;
    double d = dot3(t, n);
    for (int i = 0; i < 3; i++)
        e1[i] = t[i] - d * n[i];
    unit3(e1);
    e2[0] = n[1] * e1[2] - n[2] * e1[1];
    e2[1] = n[2] * e1[0] - n[0] * e1[2];
    e2[2] = n[0] * e1[1] - n[1] * e1[0];
}

void contact_limit_phi(const shimmy_friction *friction, const shimmy_spot *spot,
                       const double u[3], double phi[3])
{
    shimmy_contact_load l;
    shimmy_friction_eval(friction, spot, u[0], u[1], u[2] / spot->a, &l);
    phi[0] = l.F1 / spot->N;
    phi[1] = l.F2 / spot->N;
    phi[2] = l.Mz / (spot->N * spot->a);
}

/* Components of phi(u) across the ray: r = (p1 . phi, p2 . phi). */
static void across(const shimmy_friction *fr, const shimmy_spot *spot, const double u[3],
                   const double p1[3], const double p2[3], double r[2], double phi[3])
{
    contact_limit_phi(fr, spot, u, phi);
    r[0] = dot3(p1, phi);
    r[1] = dot3(p2, phi);
}

static void turn(const double u[3], const double e1[3], const double e2[3], double d1, double d2,
                 double out[3])
{
    for (int i = 0; i < 3; i++)
        out[i] = u[i] + d1 * e1[i] + d2 * e2[i];
    unit3(out);
}

/* Newton from u on the ray of lh (unit); 0 when converged with phi on the ray's side, -1 when
 * it converged on the opposite ray or failed. *iterations counts every iteration. */
static int newton(const shimmy_friction *fr, const shimmy_spot *spot, const double lh[3],
                  double u[3], double phi[3], int *iterations)
{
    double p1[3], p2[3], r[2];
    complete_basis(lh, p1, p2);
    across(fr, spot, u, p1, p2, r, phi);
    for (int it = 0; it < LIMIT_MAX_ITER; it++) {
        double size = sqrt(dot3(phi, phi));
        /* converged: on the ray, or on the opposite one (then the caller starts elsewhere) */
        if (hypot(r[0], r[1]) <= LIMIT_TOL * size) {
            *iterations += it;
            return dot3(phi, lh) > 0.0 ? 0 : -1;
        }
        double e1[3], e2[3], J[2][2], ut[3], rt[2], pt[3];
        complete_basis(u, e1, e2);
        for (int k = 0; k < 2; k++) {
            turn(u, e1, e2, k == 0 ? LIMIT_FD_STEP : 0.0, k == 1 ? LIMIT_FD_STEP : 0.0, ut);
            across(fr, spot, ut, p1, p2, rt, pt);
            J[0][k] = (rt[0] - r[0]) / LIMIT_FD_STEP;
            J[1][k] = (rt[1] - r[1]) / LIMIT_FD_STEP;
        }
        double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
        if (!(fabs(det) > 0.0) || !isfinite(det)) {
            *iterations += it + 1;
            return -1;
        }
        double d1 = -(J[1][1] * r[0] - J[0][1] * r[1]) / det;
        double d2 = -(J[0][0] * r[1] - J[1][0] * r[0]) / det;
        double len = hypot(d1, d2);
        if (len > LIMIT_MAX_TURN) {
            d1 *= LIMIT_MAX_TURN / len;
            d2 *= LIMIT_MAX_TURN / len;
        }
        turn(u, e1, e2, d1, d2, u);
        across(fr, spot, u, p1, p2, r, phi);
    }
    *iterations += LIMIT_MAX_ITER;
    return -1;
}

int contact_limit(const shimmy_friction *friction, const shimmy_spot *spot,
                  const double wrench[3], const double *start, contact_limit_point *out)
{
    const double l[3] = {wrench[0] / spot->N, wrench[1] / spot->N,
                         wrench[2] / (spot->N * spot->a)};
    const double size = sqrt(dot3(l, l));
    out->iterations = 0;
    if (!(size > 0.0)) { /* no wrench: deep inside (u is that of a pure slide, arbitrary) */
        out->rho = 0.0;
        out->u[0] = 1.0;
        out->u[1] = out->u[2] = 0.0;
        return 0;
    }
    const double lh[3] = {l[0] / size, l[1] / size, l[2] / size};
    double u[3], phi[3];
    int rc = -1;
    if (start) { /* the caller's guess: the ray of a wrench close by */
        memcpy(u, start, sizeof u);
        rc = newton(friction, spot, lh, u, phi, &out->iterations);
    }
    if (rc) { /* the ellipsoid through the pure-sliding and pure-spin limits: its outward
                 normal at lh */
        const double spin[3] = {0.0, 0.0, 1.0};
        double ps[3];
        contact_limit_phi(friction, spot, spin, ps);
        const double c = fabs(ps[2]);
        u[0] = -lh[0] / (spot->f1 * spot->f1);
        u[1] = -lh[1] / (spot->f2 * spot->f2);
        u[2] = -lh[2] / (c * c);
        unit3(u);
        rc = newton(friction, spot, lh, u, phi, &out->iterations);
    }
    /* a start on the far side converges to the opposite ray; go round once from the other */
    for (int k = 0; rc && k < 6; k++) {
        double v[3] = {0, 0, 0};
        v[k / 2] = k % 2 ? 1.0 : -1.0;
        u[0] = v[0];
        u[1] = v[1];
        u[2] = v[2];
        rc = newton(friction, spot, lh, u, phi, &out->iterations);
    }
    if (rc)
        return -1;
    out->rho = size / sqrt(dot3(phi, phi));
    out->u[0] = u[0];
    out->u[1] = u[1];
    out->u[2] = u[2];
    return 0;
}

int shimmy_friction_limit(const shimmy_friction *friction, const shimmy_spot *spot, double F1,
                          double F2, double Mz, shimmy_limit *out, shimmy_error *err)
{
    int status = contact_check_law(friction, spot, err);
    if (status)
        return status;
    if (!(spot->N > 0.0))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "limit surface: N = %g: expected a loaded spot (N > 0)", spot->N);
    if (!isfinite(F1) || !isfinite(F2) || !isfinite(Mz))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "limit surface: wrench (%g, %g, %g): expected finite values", F1,
                                F2, Mz);
    shimmy_spot s = *spot;
    s.delta = 0.0; /* W is the unregularised law's */
    const double w[3] = {F1, F2, Mz};
    contact_limit_point p;
    if (contact_limit(friction, &s, w, NULL, &p))
        return shimmy_error_set(err, SHIMMY_ESOLVER,
                                "limit surface: no direction found whose resultants are parallel "
                                "to (%g N, %g N, %g N m) within %d Newton iterations",
                                F1, F2, Mz, LIMIT_MAX_ITER);
    out->rho = p.rho;
    out->v1 = p.u[0];
    out->v2 = p.u[1];
    out->omega = p.u[2] / s.a;
    out->iterations = p.iterations;
    return SHIMMY_OK;
}
