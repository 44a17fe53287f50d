/* Stick phases of the set-valued treatment of sticking (docs/model.md §2.9).
 *
 * While the spot sticks, v1 = v2 = omega = 0: three constraints on qd, v = J qd + v_V, with the
 * rows J of the contact kinematics (gear.c); the friction wrench lambda = (F1, F2, Mz) is
 * whatever keeps them, and its generalised force is J^T lambda (the kinematics the model's
 * virtual work uses, so the constraint does no work). With a0 = M^-1 (Q_My - h - D qd - K q)
 * the free accelerations and B = M^-1 J^T, lambda solves G lambda = -(J a0 + Jdot qd + k v),
 * G = J B (Delassus, positive definite); the last term pulls a drift of the slip back to zero
 * at the rate k = SIM_STICK_DRIFT_RATE. Stick lasts while lambda lies inside the limit surface W
 * (contact_limit.c); slip starts on its boundary, in the direction of the ray of lambda. */
#include <string.h>

#include "sim_internal.h"

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

/* Rows of (v1, v2, omega) in qd at the kinematics k. */
static void constraint_rows(const gear_model *g, const gear_kinematics *k, double J[3][NQ])
{
    const double c = k->cos_psi, s = k->sin_psi;
    const double dvcx[NQ] = {1.0, 0.0, -g->tc, -g->R}, dvcy[NQ] = {0.0, 1.0, g->e, 0.0};
    for (int j = 0; j < NQ; j++) {
        J[0][j] = c * dvcx[j] + s * dvcy[j];
        J[1][j] = -s * dvcx[j] + c * dvcy[j];
        J[2][j] = 0.0;
    }
    J[2][G] = g->cos_a;
}

/* B = M^-1 J^T (columns) and G = J B. */
static int delassus(const gear_model *g, double gamma, double J[3][NQ], double Bm[3][NQ],
                    double Gm[3][3])
{
    for (int i = 0; i < 3; i++) {
        memcpy(Bm[i], J[i], sizeof Bm[i]);
        if (gear_solve_mass(g, gamma, Bm[i]) != 0)
            return -1;
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int n = 0; n < NQ; n++)
                s += J[i][n] * Bm[j][n];
            Gm[i][j] = s;
        }
    return 0;
}

int sim_stick_accelerations(const gear_model *g, const gear_kinematics *k, const double *s,
                            double Rdot, shimmy_contact_load *sl, double qdd[NQ])
{
    const double *q = s, *qd = s + NQ;
    double J[3][NQ], Bm[3][NQ], Gm[3][3], h[NQ];
    constraint_rows(g, k, J);
    if (delassus(g, q[G], J, Bm, Gm) != 0)
        return -1;
    gear_velocity_terms(g, q, qd, h);
    double a0[NQ] = {-h[X] - g->kdx * qd[X] - g->cx * q[X], -h[Y] - g->kdy * qd[Y] - g->cy * q[Y],
                     -h[G] - g->kdg * qd[G] - g->cg * q[G], sl->My - h[B]};
    if (gear_solve_mass(g, q[G], a0) != 0)
        return -1;
    /* d/dt of the rows: the heading turns at omega, the radius changes at Rdot */
    const double psid = k->omega;
    const double jdot[3] = {-k->cos_psi * Rdot * qd[B] + psid * k->v2,
                            k->sin_psi * Rdot * qd[B] - psid * k->v1, 0.0};
    const double v[3] = {k->v1, k->v2, k->omega};
    double lam[3];
    for (int i = 0; i < 3; i++) {
        double ja = 0.0;
        for (int n = 0; n < NQ; n++)
            ja += J[i][n] * a0[n];
        lam[i] = -(ja + jdot[i] + SIM_STICK_DRIFT_RATE * v[i]);
    }
    if (gear_solve_spd(3, &Gm[0][0], lam) != 0)
        return -1;
    for (int n = 0; n < NQ; n++)
        qdd[n] = a0[n] + Bm[0][n] * lam[0] + Bm[1][n] * lam[1] + Bm[2][n] * lam[2];
    sl->F1 = lam[0];
    sl->F2 = lam[1];
    sl->Mz = lam[2];
    return 0;
}

int sim_change_slip(const gear_model *g, const gear_kinematics *k, double gamma, double *qd,
                    const double target[3])
{
    double J[3][NQ], Bm[3][NQ], Gm[3][3];
    constraint_rows(g, k, J);
    if (delassus(g, gamma, J, Bm, Gm) != 0)
        return -1;
    double d[3] = {target[0] - k->v1, target[1] - k->v2, target[2] - k->omega};
    if (gear_solve_spd(3, &Gm[0][0], d) != 0)
        return -1;
    /* the impulse J^T d changes qd by B d: the least kinetic energy that sets the slip */
    for (int n = 0; n < NQ; n++)
        qd[n] += Bm[0][n] * d[0] + Bm[1][n] * d[1] + Bm[2][n] * d[2];
    return 0;
}
