/* The gear: mass matrix, velocity products, contact kinematics and generalised forces
 * (docs/model.md §3; paper eqs. 1-6, 9). Derivation in docs/model.md. */
#include <math.h>

#include "gear_internal.h"

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

double gear_inertia_gamma(const shimmy_gear *gear)
{
    double ca = cos(gear->alpha), sa = sin(gear->alpha), tc = gear->tv * ca;
    return gear->m * tc * tc + gear->Jx0 * sa * sa + gear->Jz0 * ca * ca -
           2.0 * gear->Jx0z0 * sa * ca;
}

double gear_mass_lateral(const shimmy_gear *gear)
{
    double ca = cos(gear->alpha);
    return gear->m + gear->Jx0 / (gear->l * gear->l * ca * ca);
}

/* Fractions of critical on each coordinate alone (docs/model.md §5): the coefficient follows
 * the stiffness and the inertia that coordinate moves by itself. */
void gear_resolve_damping(shimmy_gear *g)
{
    double Jg = gear_inertia_gamma(g);
    if (!isnan(g->zeta_x)) g->kdx = 2 * g->zeta_x * sqrt(g->cx * g->m);
    if (!isnan(g->zeta_y)) g->kdy = 2 * g->zeta_y * sqrt(g->cy * gear_mass_lateral(g));
    if (!isnan(g->zeta_g) && Jg > 0) g->kdg = 2 * g->zeta_g * sqrt(g->cg * Jg);
}

/* Cholesky factor L of a symmetric n x n M (row-major, n <= 4); 0, or the order of the first
 * leading minor that is not positive. */
static int cholesky(int n, const double *M, double L[NQ][NQ])
{
    for (int j = 0; j < n; j++) {
        double d = M[j * n + j];
        for (int k = 0; k < j; k++)
            d -= L[j][k] * L[j][k];
        if (!(d > 0.0))
            return j + 1;
        L[j][j] = sqrt(d);
        for (int i = j + 1; i < n; i++) {
            double s = M[i * n + j];
            for (int k = 0; k < j; k++)
                s -= L[i][k] * L[j][k];
            L[i][j] = s / L[j][j];
        }
    }
    return 0;
}

static void gear_constants(gear_model *g, const shimmy_gear *gear)
{
    double ca = cos(gear->alpha), sa = sin(gear->alpha);
    double tc = gear->tv * ca;
    g->cos_a = ca;
    g->sin_a = sa;
    g->tc = tc;
    g->e = gear->e;
    g->R = gear->R;
    /* eq. 2: m/2 (xd - tc gd)^2 + m/2 yd^2 + Jx0/2 wx^2 + Jz0/2 wz^2 + Jx0z0 wx wz + Jy0/2 wy^2 */
    g->Mxx = gear->m;
    g->Mxg = -gear->m * tc;
    g->Myy = gear_mass_lateral(gear);
    g->Myg = (gear->Jx0z0 - gear->Jx0 * sa / ca) / gear->l;
    g->Mgg = gear_inertia_gamma(gear);
    g->Mbb = gear->Jy0;
    g->cyb = gear->Jy0 / gear->l;
    g->sgb = 0.5 * gear->Jy0 * sin(2.0 * gear->alpha);
    g->cx = gear->cx;
    g->cy = gear->cy;
    g->cg = gear->cg;
    g->kdx = gear->kdx;
    g->kdy = gear->kdy;
    g->kdg = gear->kdg;
}

int gear_model_init(gear_model *g, const shimmy_gear *gear, shimmy_error *err)
{
    gear_constants(g, gear);
    double q0[NQ] = {0, 0, 0, 0}, M[NQ * NQ], L[NQ][NQ];
    gear_mass(g, q0, M);
    int minor = gear->l > 0 ? cholesky(NQ, M, L) : 1;
    if (minor)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "[gear] the mass matrix is not positive definite (leading minor "
                                "%d fails; M_xx = %g, M_yy = %g, J_gamma = %g, M_beta = %g, "
                                "M_x,gamma = %g, coupling (J_x0z0 - J_x0 tan alpha)/l = %g): "
                                "expected inertias of a real wheel (check mass, J_x0, J_z0, "
                                "J_x0z0, lever_l, t_v, alpha)",
                                minor, g->Mxx, g->Myy, g->Mgg, g->Mbb, g->Mxg, g->Myg);
    return SHIMMY_OK;
}

void gear_mass(const gear_model *g, const double q[NQ], double M[NQ * NQ])
{
    double gam = q[G];
    for (int i = 0; i < NQ * NQ; i++)
        M[i] = 0.0;
    M[X * NQ + X] = g->Mxx;
    M[X * NQ + G] = M[G * NQ + X] = g->Mxg;
    M[Y * NQ + Y] = g->Myy;
    M[Y * NQ + G] = M[G * NQ + Y] = g->Myg;
    M[Y * NQ + B] = M[B * NQ + Y] = -g->cyb * gam;
    M[G * NQ + G] = g->Mgg;
    M[G * NQ + B] = M[B * NQ + G] = g->sgb * gam;
    M[B * NQ + B] = g->Mbb;
}

/* h = Mdot qd - dT'/dq; only M_yb and M_gb depend on q, through gamma alone. */
void gear_velocity_terms(const gear_model *g, const double q[NQ], const double qd[NQ],
                         double h[NQ])
{
    (void)q;
    double yd = qd[Y], gd = qd[G], bd = qd[B];
    h[X] = 0.0;
    h[Y] = -g->cyb * gd * bd;
    h[G] = g->cyb * yd * bd;
    h[B] = -g->cyb * gd * yd + g->sgb * gd * gd;
}

double gear_kinetic(const gear_model *g, const double q[NQ], const double qd[NQ])
{
    double M[NQ * NQ], T = 0.0;
    gear_mass(g, q, M);
    for (int i = 0; i < NQ; i++)
        for (int j = 0; j < NQ; j++)
            T += qd[i] * M[i * NQ + j] * qd[j];
    return 0.5 * T;
}

double gear_potential(const gear_model *g, const double q[NQ])
{
    return 0.5 * (g->cx * q[X] * q[X] + g->cy * q[Y] * q[Y] + g->cg * q[G] * q[G]);
}

double gear_damping_power(const gear_model *g, const double qd[NQ])
{
    return g->kdx * qd[X] * qd[X] + g->kdy * qd[Y] * qd[Y] + g->kdg * qd[G] * qd[G];
}

double gear_slip(const gear_model *g, double V, const double qd[NQ])
{
    return V + qd[X] - g->tc * qd[G] - g->R * qd[B];
}

void gear_contact_kinematics(const gear_model *g, double V, const double q[NQ],
                             const double qd[NQ], gear_kinematics *k)
{
    k->psi = q[G] * g->cos_a;
    k->omega = qd[G] * g->cos_a;
    k->vcx = gear_slip(g, V, qd);
    k->vcy = qd[Y] + g->e * qd[G];
    double c = cos(k->psi), s = sin(k->psi);
    k->cos_psi = c;
    k->sin_psi = s;
    k->v1 = c * k->vcx + s * k->vcy;
    k->v2 = -s * k->vcx + c * k->vcy;
}

void gear_load_from_spot(const gear_kinematics *k, const shimmy_contact_load *spot_load,
                         gear_load *load)
{
    const double c = k->cos_psi, s = k->sin_psi;
    load->Fx = c * spot_load->F1 - s * spot_load->F2;
    load->Fy = s * spot_load->F1 + c * spot_load->F2;
    load->Mz = spot_load->Mz;
    load->My = spot_load->My;
    load->N = spot_load->N;
}

/* Virtual work F.(delta v_c) + Mz delta omega + My delta beta on the kinematics above. */
void gear_generalized_forces(const gear_model *g, const gear_load *load, double Q[NQ])
{
    Q[X] = load->Fx;
    Q[Y] = load->Fy;
    Q[G] = -g->tc * load->Fx + g->e * load->Fy + load->Mz * g->cos_a;
    Q[B] = -g->R * load->Fx + load->My;
}

int gear_solve_spd(int n, const double *M, double *b)
{
    double L[NQ][NQ];
    if (n < 1 || n > NQ || cholesky(n, M, L))
        return -1;
    for (int i = 0; i < n; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= L[i][k] * b[k];
        b[i] = s / L[i][i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int k = i + 1; k < n; k++)
            s -= L[k][i] * b[k];
        b[i] = s / L[i][i];
    }
    return 0;
}

int gear_solve4(const double M[NQ * NQ], double b[NQ])
{
    return gear_solve_spd(NQ, M, b);
}

/* M(gamma) has zeros at (x, y) and (x, beta): eliminate x through row x and beta through row
 * beta, leaving a 2x2 system in (y, gamma) whose matrix is a Schur complement of M. */
int gear_solve_mass(const gear_model *g, double gamma, double b[NQ])
{
    double c = g->cyb * gamma, s = g->sgb * gamma, J = g->Mbb, tc = g->tc;
    double a11 = g->Myy - c * c / J;
    double a12 = g->Myg + c * s / J;
    double a22 = g->Mgg - g->Mxx * tc * tc - s * s / J;
    double r1 = b[Y] + c * b[B] / J;
    double r2 = b[G] + tc * b[X] - s * b[B] / J;
    double det = a11 * a22 - a12 * a12;
    if (!(g->Mxx > 0.0) || !(J > 0.0) || !(a11 > 0.0) || !(det > 0.0))
        return -1;
    double yy = (a22 * r1 - a12 * r2) / det;
    double gg = (a11 * r2 - a12 * r1) / det;
    b[X] = b[X] / g->Mxx + tc * gg;
    b[B] = (b[B] + c * yy - s * gg) / J;
    b[Y] = yy;
    b[G] = gg;
    return 0;
}

int gear_accelerations(const gear_model *g, const double q[NQ], const double qd[NQ],
                       const double Q[NQ], double qdd[NQ])
{
    double h[NQ];
    gear_velocity_terms(g, q, qd, h);
    qdd[X] = Q[X] - h[X] - g->kdx * qd[X] - g->cx * q[X];
    qdd[Y] = Q[Y] - h[Y] - g->kdy * qd[Y] - g->cy * q[Y];
    qdd[G] = Q[G] - h[G] - g->kdg * qd[G] - g->cg * q[G];
    qdd[B] = Q[B] - h[B];
    return gear_solve_mass(g, q[G], qdd);
}
