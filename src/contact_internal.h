/* Internal interface of the contact friction engine (not installed).
 *
 * Every friction method reduces to eight dimensionless moments of one spot shape. With
 * u(xi) = v(xi)/|v(xi)| the unit sliding direction (docs/model.md §2), sigma0 the pressure
 * at h = 0 with integral N, and lengths in units of a:
 *
 *   m[0] = int u1 sigma0 dS / N            m[4] = int u1 (xi1/a) sigma0 dS / N
 *   m[1] = int u2 sigma0 dS / N            m[5] = int u2 (xi1/a) sigma0 dS / N
 *   m[2] = int (xi2/a) u1 sigma0 dS / N    m[6] = int (xi2/a) u1 (xi1/a) sigma0 dS / N
 *   m[3] = int (xi1/a) u2 sigma0 dS / N    m[7] = int (xi1/a) u2 (xi1/a) sigma0 dS / N
 *
 * so that with sigma = sigma0 (1 + h xi1) (eq. 13) and f = diag(f1, f2) (eq. 12):
 *   F1 = -f1 N (m0 + h a m4),  F2 = -f2 N (m1 + h a m5),
 *   Mz =  f1 N a (m2 + h a m6) - f2 N a (m3 + h a m7).
 * The moments depend only on the aspect b/a, the exponent p and the direction of (v1, v2, a omega):
 * anisotropy, load, size and rolling shift enter afterwards, exactly.
 */
#ifndef SHIMMY_CONTACT_INTERNAL_H
#define SHIMMY_CONTACT_INTERNAL_H

#include "shimmy.h"

enum { CONTACT_NMOMENTS = 8 };

/* Spot constants of the closed-form laws (contact_laws.c explains each): integrals of
 * sigma0/N over the spot in units of a. They cost an elliptic integral or a quadrature, so a
 * shape holds them once made rather than each evaluation recomputing them. */
typedef struct {
    double S11, S22, T1, T2, I11, I22, K12, L4, J;
} contact_law_constants;

/* A spot shape in units of a: ellipse of semi-axes 1 and aspect, pressure (1 - s^2)^p. */
typedef struct {
    double aspect;   /* b/a */
    double p;        /* pressure exponent */
    double beta0;    /* int_{-1}^{1} (1 - u^2)^p du */
    double beta2;    /* int_{-1}^{1} u^2 (1 - u^2)^p du */
    double norm;     /* (p + 1)/(pi aspect): sigma0/N in units of a */
    contact_law_constants law; /* for contact_pade_moments, contact_ellipsoid_moments */
} contact_shape;

/* Fill a shape for aspect b/a and exponent p (the law constants included). */
void contact_shape_init(contact_shape *shape, double aspect, double p);

/* Fill shape->law from its aspect, p, beta0, beta2 and norm. */
void contact_law_constants_init(contact_shape *shape);

/* Exact moments for kinematics (v1, v2, aw = a*omega), not all zero; returns the number of
 * lines through the centre it summed (its cost, at most CONTACT_EXACT_MAX_NODES). Each
 * component should be within 2^+-500 of the largest (contact.c scales them). */
int contact_moments_exact(const contact_shape *shape, double v1, double v2, double aw,
                          double m[CONTACT_NMOMENTS]);

/* The bounds every spot is held to: b/a within [1/ASPECT_LIMIT, ASPECT_LIMIT] (beyond, a line
 * contact). */
#define CONTACT_ASPECT_LIMIT 1000.0

/* The b/a a method takes, and why (NULL: any the spot allows): the table where its capped
 * grids hold 1e-4 f N (tests/test_contact_table.c: 2e-5 at 0.05, 9e-5 at 5, 2e-4 at 10), the
 * Pade law where it dissipates (measured for 0.3 <= b/a <= 18; not at 0.25 nor 20). */
const char *contact_method_aspects(shimmy_friction_method method, double *lo, double *hi);

/* SHIMMY_EINVAL, naming the range and the reason, unless method takes b/a in [lo, hi]. */
int contact_check_aspects(shimmy_friction_method method, double lo, double hi,
                          shimmy_error *err);
/* The most lines through Q one exact evaluation sums, for any spot the limits allow. */
#define CONTACT_EXACT_MAX_NODES 1000

/* Resultants from moments for an actual spot (applies f, N, a, h; adds N and My). */
void contact_load_from_moments(const shimmy_spot *spot, const double m[CONTACT_NMOMENTS],
                               shimmy_contact_load *out);

/* ---- fast methods (contact_table.c, contact_laws.c) ---- */

typedef struct contact_table contact_table;

/* Tabulate exact moments on the sphere of directions for aspects in [aspect_min, aspect_max]. */
int contact_table_make(double aspect_min, double aspect_max, double p, contact_table **out,
                       shimmy_error *err);

/* Free a table (NULL allowed). */
void contact_table_delete(contact_table *table);

/* Interpolated moments at aspect (within the table's range) for (v1, v2, aw), not all zero. */
void contact_table_moments(const contact_table *table, double aspect, double v1, double v2,
                           double aw, double m[CONTACT_NMOMENTS]);

/* First-order Pade law moments (circle law of docs/model.md, extended; see docs/contact.md). */
void contact_pade_moments(const contact_shape *shape, double v1, double v2, double aw,
                          double m[CONTACT_NMOMENTS]);

/* Ellipsoidal limit-surface moments (docs/model.md; MuJoCo's elliptic cone, Leine-Glocker). */
void contact_ellipsoid_moments(const contact_shape *shape, double v1, double v2, double aw,
                               double m[CONTACT_NMOMENTS]);

/* A spot checked against a prepared law: the domain, the law's pressure exponent, for the
 * table its b/a inside the prepared range (contact.c). */
int contact_check_law(const shimmy_friction *friction, const shimmy_spot *spot,
                      shimmy_error *err);

/* ---- the limit surface W (contact_limit.c) ---- */

/* The ray of a wrench through W: gauge rho (rho <= 1 inside W) and the unit direction u of
 * (v1, v2, a omega) whose resultants phi(u) are parallel to it (rho phi(u) = the wrench). */
typedef struct {
    double rho, u[3];
    int iterations; /* Newton iterations it took */
} contact_limit_point;

/* Dimensionless resultants phi = (F1 / N, F2 / N, Mz / (N a)) of slip direction u (spot with
 * N > 0; its delta should be 0). */
void contact_limit_phi(const shimmy_friction *friction, const shimmy_spot *spot,
                       const double u[3], double phi[3]);

/* The ray of wrench (F1, F2, Mz) of a spot with N > 0 and delta = 0, Newton's method from
 * start (a unit u; NULL or failing: from the ellipsoid's guess); -1 if it failed. */
int contact_limit(const shimmy_friction *friction, const shimmy_spot *spot,
                  const double wrench[3], const double *start, contact_limit_point *out);

#endif
