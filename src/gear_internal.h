/* Internal interface of the gear model (docs/model.md §3; paper eqs. 1-6, 9). Not installed.
 *
 * Written as M(q) qdd + h(q, qd) + D qd + K q = Q with q = (x, y, gamma, beta):
 * M is the mass matrix of T' = 1/2 qd^T M(q) qd (T less its fourth-order terms), constant
 * but for M_yb = -J_y0 gamma / l and M_gb = 1/2 J_y0 sin(2 alpha) gamma; h holds the
 * gyroscopic and Coriolis products of Lagrange's equations of T'. docs/model.md derives it.
 */
#ifndef SHIMMY_GEAR_INTERNAL_H
#define SHIMMY_GEAR_INTERNAL_H

#include "shimmy.h"

/* Constants of the gear, computed once from shimmy_gear. */
typedef struct {
    double cos_a, sin_a;         /* inclination alpha of the gear axis */
    double tc, e, R;             /* lever arms: t_c = t_v cos alpha, trail, rolling radius */
    double Mxx, Mxg, Myy, Myg, Mgg, Mbb; /* constant entries of M(q) */
    double cyb;                  /* J_y0 / l: M_yb = -cyb gamma */
    double sgb;                  /* J_y0 sin(2 alpha) / 2: M_gb = sgb gamma */
    double cx, cy, cg;           /* stiffness K = diag(cx, cy, cg, 0) */
    double kdx, kdy, kdg;        /* damping D = diag(kdx, kdy, kdg, 0) */
} gear_model;

/* Contact kinematics of one state (docs/model.md §3, paper eq. 9 linear in q). */
typedef struct {
    double psi;      /* heading of the wheel, gamma cos alpha */
    double cos_psi, sin_psi; /* its rotation, kept: the loads turn back by the same angle */
    double vcx, vcy; /* contact-centre velocity relative to the runway, aircraft frame */
    double v1, v2;   /* the same in the spot frame (turned by -psi) */
    double omega;    /* spin about the vertical, gammadot cos alpha */
} gear_kinematics;

/* Contact loads on the wheel turned into the aircraft frame. */
typedef struct {
    double Fx, Fy, Mz, My, N;
} gear_load;

/* J_gamma = M_gamma,gamma = m t_c^2 + J_x0 sin^2 alpha + J_z0 cos^2 alpha - 2 J_x0z0 sin alpha cos alpha. */
double gear_inertia_gamma(const shimmy_gear *gear);

/* M_yy = m + J_x0 / (l^2 cos^2 alpha): the inertia of y alone. */
double gear_mass_lateral(const shimmy_gear *gear);

/* Damping coefficients from the fractions of critical that are given (not NaN). */
void gear_resolve_damping(shimmy_gear *gear);

/* Fill the constants; SHIMMY_EINVAL (with a message) if M(0) is not positive definite. */
int gear_model_init(gear_model *g, const shimmy_gear *gear, shimmy_error *err);

/* Mass matrix M(q), row-major 4x4. */
void gear_mass(const gear_model *g, const double q[SHIMMY_NQ], double M[SHIMMY_NQ * SHIMMY_NQ]);

/* Velocity products h(q, qd) of Lagrange's equations of T'. */
void gear_velocity_terms(const gear_model *g, const double q[SHIMMY_NQ],
                         const double qd[SHIMMY_NQ], double h[SHIMMY_NQ]);

/* T' = 1/2 qd^T M(q) qd, U = 1/2 q^T K q, damping power qd^T D qd (>= 0). */
double gear_kinetic(const gear_model *g, const double q[SHIMMY_NQ], const double qd[SHIMMY_NQ]);
double gear_potential(const gear_model *g, const double q[SHIMMY_NQ]);
double gear_damping_power(const gear_model *g, const double qd[SHIMMY_NQ]);

/* Slip w = v_cx = V + xd - t_c gammad - R betad. */
double gear_slip(const gear_model *g, double V, const double qd[SHIMMY_NQ]);

/* Contact kinematics at speed V. */
void gear_contact_kinematics(const gear_model *g, double V, const double q[SHIMMY_NQ],
                             const double qd[SHIMMY_NQ], gear_kinematics *k);

/* Turn spot-frame resultants by +psi into the aircraft frame. */
void gear_load_from_spot(const gear_kinematics *k, const shimmy_contact_load *spot_load,
                         gear_load *load);

/* Generalised forces of the contact loads: virtual work on the kinematics above. */
void gear_generalized_forces(const gear_model *g, const gear_load *load, double Q[SHIMMY_NQ]);

/* Solve M(q) qdd = Q - h - D qd - K q (Cholesky of the 4x4 M). Returns 0, or -1 if M(q) is
 * not positive definite at this q (gamma too large for the truncated T'). */
int gear_accelerations(const gear_model *g, const double q[SHIMMY_NQ], const double qd[SHIMMY_NQ],
                       const double Q[SHIMMY_NQ], double qdd[SHIMMY_NQ]);

/* Solve M(q) x = b in place using the structure of M (it depends on gamma alone); -1 if M is
 * not positive definite there. */
int gear_solve_mass(const gear_model *g, double gamma, double b[SHIMMY_NQ]);

/* Solve M x = b in place for a symmetric positive definite 4x4 M (row-major). -1 if not SPD. */
int gear_solve4(const double M[SHIMMY_NQ * SHIMMY_NQ], double b[SHIMMY_NQ]);

/* The same for any n <= 4 (the stuck contact's 3 x 3 Delassus matrix too). */
int gear_solve_spd(int n, const double *M, double *b);

#endif
