/* Internal: the vertical dynamics of the landing impact (docs/landing.md): two masses, the
 * oleo-pneumatic strut between them, the tyre under the unsprung one. Not installed.
 *
 * Coordinates are the tyre deflection delta = R_0 - z_u (> 0 in contact) and the stroke
 * s = s_ref - (z_s - z_u) (> 0 in compression): both are 0 as the tyre touches.
 *     m_u delta'' = m_u g + F_s - N
 *     m_s (delta'' + s'') = m_s g - L - F_s
 * F_s = F_air(s) + F_oil(s, s') + F_stop(s, s') + F_bearing(s', F_h), the force with which the
 * compressed strut pushes the two masses apart; N = max(0, F_t(delta) + c_t delta') in contact. */
#ifndef SHIMMY_LANDING_INTERNAL_H
#define SHIMMY_LANDING_INTERNAL_H

#include "shimmy.h"

#define LANDING_G 9.80665

/* Constants of the vertical system, computed once from a configuration. */
typedef struct {
    double ms, mu, M;          /* sprung, unsprung and total mass, kg */
    double v_sink, lift;       /* sink speed, m/s; lift on the sprung mass, N */
    int locked;
    double Aa, pa0, Va0, n, patm, smax;
    double oil;                /* rho A_h^3 / (2 C_d^2): F_oil = oil s'|s'| / A_n^2 */
    double An, Anr;            /* orifice areas (An NaN: the table) */
    const shimmy_table *An_table;
    double k_stop, c_stop;
    double mu_b, lb, db;       /* bearing friction, lever and spacing at full extension */
    double R0, kt, ct, rfac;
    const shimmy_table *Ft_table; /* NULL: linear k_t */
    double s0;                 /* stroke at rest in the air on the top stop (slightly < 0) */
    int driven;                /* the attachment's motion is given: the sprung mass is the
                                  airframe's, not accelerating over a step (s'' = -delta'') */
} landing_model;

/* Forces of one vertical state. */
typedef struct {
    double N, Ft;              /* tyre load and its elastic part, N */
    double Fs, Fair, Foil, Fstop, Fbear; /* strut force and its parts, N */
    double dd_acc, ds_acc;     /* delta'' and s'' */
} landing_forces;

/* Fill the constants of cfg (load = landing); SHIMMY_EINVAL with a message if they cannot be. */
int landing_model_init(landing_model *m, const shimmy_config *cfg, shimmy_error *err);

/* Air spring force F_air(s) and its energy from s = 0. */
double landing_air_force(const landing_model *m, double s);
double landing_air_energy(const landing_model *m, double s);

/* The tyre's load N at deflection delta and its rate: max(0, F_t + c_t delta') in contact. */
double landing_tyre_load(const landing_model *m, double delta, double dd);

/* 1 while the state is one the laws hold for: air left in the strut, a positive radius. */
int landing_state_valid(const landing_model *m, double delta, double s);

/* Tyre elastic force F_t(delta) (0 out of contact) and its energy. */
double landing_tyre_force(const landing_model *m, double delta);
double landing_tyre_energy(const landing_model *m, double delta);

/* Elastic energy of the end stops at stroke s. */
double landing_stop_energy(const landing_model *m, double s);

/* Forces and accelerations at (delta, s, delta', s'), Fh the horizontal load at the axle. */
void landing_forces_at(const landing_model *m, double delta, double s, double dd, double ds,
                       double Fh, landing_forces *f);

/* Energy of the vertical system: kinetic, gravity less lift, air, stops, tyre. */
double landing_energy(const landing_model *m, double delta, double s, double dd, double ds);

/* Power dissipated in the strut (oil, stop damping, bearings) and in the tyre. */
void landing_dissipation(const landing_model *m, const landing_forces *f, double delta,
                         double s, double dd, double ds, double *strut, double *tyre);

/* Rolling radius at deflection delta. */
double landing_rolling_radius(const landing_model *m, double delta);

#endif
