/* The equations of a touchdown as CVODE integrates them: the gear of gear.c (docs/model.md §3)
 * with the contact loads of the friction engine at the spot of the spot laws, three energy
 * integrals for the balance, the analytic Jacobian, and the spin-up root; with the landing
 * model (landing.c) the vertical system under the gear, whose tyre makes N, two more energy
 * integrals and the roots of lift-off and bottoming. */
#include <math.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim_internal.h"
#include "spot_laws.h"

enum { X = SHIMMY_X, Y = SHIMMY_Y, G = SHIMMY_GAMMA, B = SHIMMY_BETA, NQ = SHIMMY_NQ };

void sim_setup_gear(sim_data *sd, const gear_model *gear, const landing_model *lm,
                    const shimmy_config *cfg, const shimmy_friction *friction)
{
    memset(sd, 0, sizeof *sd);
    sd->gear = *gear;
    sd->n = lm ? NSIM_MAX : NSIM_STATE;
    sd->landing = lm != NULL;
    if (lm)
        sd->lm = *lm;
    sd->root_spinup = 1;
    sd->contact = &cfg->contact;
    sd->friction = friction;
    sd->setvalued = cfg->contact.stick == SHIMMY_STICK_SETVALUED;
    sd->slip_eps = fmax(SIM_SLIP_EPS_ATOL * cfg->run.atol, SIM_SLIP_EPS_MIN);
    sd->spinup_slip = cfg->run.spinup_slip;
    sim_set_inputs(sd, cfg->run.V, NAN);
}

int sim_setup(sim_data *sd, const shimmy_config *cfg, const shimmy_friction *friction,
              shimmy_error *err)
{
    gear_model gear;
    landing_model lm;
    int landing = cfg->contact.load == SHIMMY_LOAD_LANDING;
    int status = gear_model_init(&gear, &cfg->gear, err);
    if (!status && landing)
        status = landing_model_init(&lm, cfg, err);
    if (!status)
        sim_setup_gear(sd, &gear, landing ? &lm : NULL, cfg, friction);
    return status;
}

void sim_set_inputs(sim_data *sd, double V, double N_input)
{
    const shimmy_contact_config *c = sd->contact;
    sd->V = V;
    sd->N_input = N_input;
    sd->spot_varies = isnan(N_input) && spot_laws_vary(c) && !sd->landing;
    if (sd->landing)
        spot_at_load(c, 0.0, &sd->spot);
    else if (isnan(N_input))
        shimmy_spot_at(c, 0.0, &sd->spot);
    else
        spot_at_load(c, N_input, &sd->spot);
    if (sd->setvalued)
        sd->spot.delta = 0.0;
    sd->delta_root = !isnan(sd->spinup_slip) ? sd->spinup_slip
                     : sd->setvalued           ? 0.0
                                               : fmax(c->spot.delta, SIM_SPINUP_SLIP_RATIO * V);
    sd->last_valid = 0;
}

void sim_spot(const sim_data *sd, double t, shimmy_spot *spot)
{
    if (sd->spot_varies) {
        shimmy_spot_at(sd->contact, t, spot);
        if (sd->setvalued)
            spot->delta = 0.0;
    } else {
        *spot = sd->spot;
    }
}

double sim_spinup_slip(const shimmy_config *cfg)
{
    if (!isnan(cfg->run.spinup_slip))
        return cfg->run.spinup_slip;
    if (cfg->contact.stick == SHIMMY_STICK_SETVALUED)
        return 0.0;
    return fmax(cfg->contact.spot.delta, SIM_SPINUP_SLIP_RATIO * cfg->run.V);
}

/* The gear of a state: the model's, with the rolling radius of the tyre's deflection. */
const gear_model *sim_gear_at(const sim_data *sd, const double *s, gear_model *tmp)
{
    if (!sd->landing)
        return &sd->gear;
    *tmp = sd->gear;
    tmp->R = landing_rolling_radius(&sd->lm, s[SIM_DELTA]);
    return tmp;
}

double sim_slip(const sim_data *sd, const double *s)
{
    gear_model tmp;
    return gear_slip(sim_gear_at(sd, s, &tmp), sd->V, s + NQ);
}

/* The spot of a state at time t: the load law's, or the tyre's load. */
void sim_spot_of_state(const sim_data *sd, double t, const double *s, shimmy_spot *spot)
{
    if (sd->landing) {
        spot_at_load(sd->contact, landing_tyre_load(&sd->lm, s[SIM_DELTA], s[SIM_DELTA_DOT]),
                     spot);
        if (sd->setvalued)
            spot->delta = 0.0;
    } else {
        sim_spot(sd, t, spot);
    }
}

/* The loads and accelerations of one state at a given spot, the spot sliding or (stick)
 * stuck. */
int sim_eval_spot(const sim_data *sd, int stick, const shimmy_spot *spot, const double *s,
                  sim_loads *l, shimmy_contact_load *sl, double qdd[NQ])
{
    const double *q = s, *qd = s + NQ;
    gear_model tmp;
    const gear_model *g = sim_gear_at(sd, s, &tmp);
    l->R = g->R;
    gear_contact_kinematics(g, sd->V, q, qd, &l->k);
    int rc;
    if (stick) { /* N and My of the spot, the wrench of the constraint */
        shimmy_friction_eval(sd->friction, spot, 0.0, 0.0, 0.0, sl);
        double Rdot = sd->landing && s[SIM_DELTA] > 0 ? -sd->lm.rfac * s[SIM_DELTA_DOT] : 0.0;
        rc = sim_stick_accelerations(g, &l->k, s, Rdot, sl, qdd);
        gear_load_from_spot(&l->k, sl, &l->load);
    } else {
        shimmy_friction_eval(sd->friction, spot, l->k.v1, l->k.v2, l->k.omega, sl);
        if (sd->setvalued) { /* inside the ball |slip| < eps, where a slip ends, the law goes
                                linearly to 0: an integrator's trial step across it sees no
                                jump */
            const double aw = spot->a * l->k.omega;
            const double speed = sqrt(l->k.v1 * l->k.v1 + l->k.v2 * l->k.v2 + aw * aw);
            if (speed < sd->slip_eps) {
                const double f = speed / sd->slip_eps;
                sl->F1 *= f;
                sl->F2 *= f;
                sl->Mz *= f;
            }
        }
        double Q[NQ];
        gear_load_from_spot(&l->k, sl, &l->load);
        gear_generalized_forces(g, &l->load, Q);
        rc = gear_accelerations(g, q, qd, Q, qdd);
    }
    if (sd->landing)
        landing_forces_at(&sd->lm, s[SIM_DELTA], s[SIM_STROKE], s[SIM_DELTA_DOT],
                          s[SIM_STROKE_DOT], hypot(l->load.Fx, l->load.Fy), &l->v);
    return rc;
}

int sim_eval(sim_data *sd, double t, const double *s, sim_loads *l, double qdd[NQ])
{
    shimmy_contact_load sl;
    if (sd->spot_varies || sd->landing)
        sim_spot_of_state(sd, t, s, &sd->spot);
    int rc = sim_eval_spot(sd, sd->stick, &sd->spot, s, l, &sl, qdd);
    sd->n_friction++;
    sd->last_t = t;
    memcpy(sd->last_s, s, (size_t)sd->n * sizeof *s);
    sd->last_spot_load = sl;
    sd->last_valid = 1;
    return rc;
}

int sim_eval_at(const sim_data *sd, double t, const double *s, sim_loads *l, double qdd[NQ])
{
    shimmy_spot spot;
    shimmy_contact_load sl;
    sim_spot_of_state(sd, t, s, &spot);
    return sim_eval_spot(sd, sd->stick, &spot, s, l, &sl, qdd);
}

/* Energy rates: work of the aircraft on the gear (-V Fx, and a driven attachment's on the
 * strut), friction dissipation (minus the
 * power of all contact loads in the runway frame, rolling resistance included), damping. */
void sim_energy_rates(const sim_data *sd, const double *s, const sim_loads *l, double *rate)
{
    const double *qd = s + NQ;
    const gear_load *load = &l->load;
    const gear_kinematics *k = &l->k;
    rate[0] = -sd->V * load->Fx;
    rate[1] = -(load->Fx * k->vcx + load->Fy * k->vcy + load->Mz * k->omega + load->My * qd[B]);
    rate[2] = gear_damping_power(&sd->gear, qd);
    if (sd->landing && sd->lm.driven) /* the airframe pushes the strut down at -v_z */
        rate[0] += l->v.Fs * (s[SIM_DELTA_DOT] + s[SIM_STROKE_DOT]);
    if (sd->landing)
        landing_dissipation(&sd->lm, &l->v, s[SIM_DELTA], s[SIM_STROKE], s[SIM_DELTA_DOT],
                            s[SIM_STROKE_DOT], &rate[SIM_E_STRUT - SIM_E_AIRCRAFT],
                            &rate[SIM_E_TYRE - SIM_E_AIRCRAFT]);
}

double sim_energy(const sim_data *sd, const double *s)
{
    double e = gear_kinetic(&sd->gear, s, s + NQ) + gear_potential(&sd->gear, s);
    if (sd->landing)
        e += landing_energy(&sd->lm, s[SIM_DELTA], s[SIM_STROKE], s[SIM_DELTA_DOT],
                            s[SIM_STROKE_DOT]);
    return e;
}

double sim_energy_residual(const sim_data *sd, const double *s, double e0)
{
    double r = sim_energy(sd, s) - s[SIM_E_AIRCRAFT] + s[SIM_E_FRICTION] + s[SIM_E_DAMPING] - e0;
    if (sd->landing)
        r += s[SIM_E_STRUT] + s[SIM_E_TYRE];
    return r;
}

/* CVODE integrates u = betad - V/R in place of betad: after spin-up u is small and its error
 * is held by atol, where an error of rtol betad would be of the order of delta in the slip. */
void sim_to_physical(const sim_data *sd, const double *cv, double *s)
{
    memcpy(s, cv, (size_t)sd->n * sizeof *s);
    s[NQ + B] += sd->spin_shift;
}

int sim_rates(sim_data *sd, double t, const double *s, double *f)
{
    sim_loads l;
    for (int i = 0; i < NQ; i++)
        f[i] = s[NQ + i];
    if (sd->landing && !landing_state_valid(&sd->lm, s[SIM_DELTA], s[SIM_STROKE]))
        return 1; /* the strut has no air left or the tyre no radius: a smaller step */
    if (sim_eval(sd, t, s, &l, f + NQ) != 0)
        return 1; /* recoverable: CVODE retries with a smaller step */
    sim_energy_rates(sd, s, &l, f + 2 * NQ);
    if (sd->landing) {
        f[SIM_DELTA] = s[SIM_DELTA_DOT];
        f[SIM_STROKE] = s[SIM_STROKE_DOT];
        f[SIM_DELTA_DOT] = l.v.dd_acc;
        f[SIM_STROKE_DOT] = l.v.ds_acc;
    }
    return 0;
}

int sim_cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_data *sd = user;
    double s[NSIM_MAX];
    sim_to_physical(sd, N_VGetArrayPointer(y), s);
    return sim_rates(sd, t, s, N_VGetArrayPointer(ydot));
}

/* Derivative of the spot-frame resultants (F1, F2, Mz) in (v1, v2, omega), by forward
 * differences of the friction law: 3 evaluations instead of CVODE's 11 rhs evaluations. */
static void friction_jacobian(sim_data *sd, const gear_kinematics *k,
                              const shimmy_contact_load *l0, double JL[3][3])
{
    const shimmy_spot *spot = &sd->spot;
    double u = sqrt(k->v1 * k->v1 + k->v2 * k->v2 + spot->a * spot->a * k->omega * k->omega);
    double base[3] = {k->v1, k->v2, k->omega}, f0[3] = {l0->F1, l0->F2, l0->Mz};
    for (int j = 0; j < 3; j++) {
        double v[3] = {base[0], base[1], base[2]};
        double step = 1e-7 * (u + spot->delta + 1e-6);
        if (j == 2)
            step /= spot->a;
        v[j] += step;
        shimmy_contact_load l;
        shimmy_friction_eval(sd->friction, spot, v[0], v[1], v[2], &l);
        sd->n_friction++;
        double f1[3] = {l.F1, l.F2, l.Mz};
        for (int i = 0; i < 3; i++)
            JL[i][j] = (f1[i] - f0[i]) / step;
    }
}

/* Loads at (t, s), reusing the rhs just computed there (CVODE evaluates f(t, y) before the
 * Jacobian); sd->spot is the spot at t afterwards. */
static int jacobian_point(sim_data *sd, double t, const double *s, sim_loads *l,
                          shimmy_contact_load *sl, double qdd[NQ])
{
    const double *q = s, *qd = s + NQ;
    if (!(sd->last_valid && sd->last_t == t &&
          memcmp(sd->last_s, s, (size_t)sd->n * sizeof *s) == 0)) {
        int rc = sim_eval(sd, t, s, l, qdd);
        *sl = sd->last_spot_load;
        return rc;
    }
    if (sd->spot_varies || sd->landing)
        sim_spot_of_state(sd, t, s, &sd->spot);
    gear_model tmp;
    const gear_model *g = sim_gear_at(sd, s, &tmp);
    l->R = g->R;
    gear_contact_kinematics(g, sd->V, q, qd, &l->k);
    *sl = sd->last_spot_load;
    gear_load_from_spot(&l->k, sl, &l->load);
    if (sd->landing)
        landing_forces_at(&sd->lm, s[SIM_DELTA], s[SIM_STROKE], s[SIM_DELTA_DOT],
                          s[SIM_STROKE_DOT], hypot(l->load.Fx, l->load.Fy), &l->v);
    double Q[NQ];
    gear_generalized_forces(g, &l->load, Q);
    return gear_accelerations(g, q, qd, Q, qdd);
}

/* Columns of the contact loads' generalised forces in (gamma, xd, yd, gd, bd); with
 * energy_rows also the rows of the aircraft's work, the friction dissipation (their rates
 * -V Fx and -(F.vc + Mz omega + My betad)) and the damping dissipation. */
static void contact_columns(const gear_model *g, const gear_kinematics *k, const gear_load *load,
                            double JL[3][3], double V, const double *qd, int energy_rows,
                            double J[NSIM_MAX][NSIM_MAX])
{
    double c = k->cos_psi, sn = k->sin_psi;
    /* d(v1, v2, omega)/d s_j and dpsi/d s_j for the columns that matter */
    int cols[5] = {G, NQ + X, NQ + Y, NQ + G, NQ + B};
    for (int n = 0; n < 5; n++) {
        int j = cols[n];
        double dvcx = 0, dvcy = 0, dom = 0, dpsi = 0;
        if (j == G)
            dpsi = g->cos_a;
        else if (j == NQ + X)
            dvcx = 1;
        else if (j == NQ + Y)
            dvcy = 1;
        else if (j == NQ + G) {
            dvcx = -g->tc;
            dvcy = g->e;
            dom = g->cos_a;
        } else
            dvcx = -g->R;
        double dv1 = c * dvcx + sn * dvcy + k->v2 * dpsi;
        double dv2 = -sn * dvcx + c * dvcy - k->v1 * dpsi;
        double dF1 = JL[0][0] * dv1 + JL[0][1] * dv2 + JL[0][2] * dom;
        double dF2 = JL[1][0] * dv1 + JL[1][1] * dv2 + JL[1][2] * dom;
        double dMz = JL[2][0] * dv1 + JL[2][1] * dv2 + JL[2][2] * dom;
        double dFx = c * dF1 - sn * dF2 - load->Fy * dpsi;
        double dFy = sn * dF1 + c * dF2 + load->Fx * dpsi;
        J[NQ + X][j] = dFx;
        J[NQ + Y][j] = dFy;
        J[NQ + G][j] = -g->tc * dFx + g->e * dFy + g->cos_a * dMz;
        J[NQ + B][j] = -g->R * dFx;
        if (energy_rows) {
            J[SIM_E_AIRCRAFT][j] = -V * dFx;
            J[SIM_E_FRICTION][j] = -(dFx * k->vcx + load->Fx * dvcx + dFy * k->vcy +
                                     load->Fy * dvcy + dMz * k->omega + load->Mz * dom +
                                     (j == NQ + B ? load->My : 0.0));
        }
    }
    if (energy_rows) {
        J[SIM_E_DAMPING][NQ + X] = 2.0 * g->kdx * qd[X];
        J[SIM_E_DAMPING][NQ + Y] = 2.0 * g->kdy * qd[Y];
        J[SIM_E_DAMPING][NQ + G] = 2.0 * g->kdg * qd[G];
    }
}

/* Stiffness, damping, velocity products h, and dM/dgamma qdd. */
static void gear_columns(const gear_model *g, const double *qd, const double qdd[NQ],
                         double J[NSIM_MAX][NSIM_MAX])
{
    J[NQ + X][X] -= g->cx;
    J[NQ + Y][Y] -= g->cy;
    J[NQ + G][G] -= g->cg;
    J[NQ + X][NQ + X] -= g->kdx;
    J[NQ + Y][NQ + Y] -= g->kdy;
    J[NQ + G][NQ + G] -= g->kdg;
    double yd = qd[Y], gd = qd[G], bd = qd[B];
    J[NQ + Y][NQ + G] += g->cyb * bd;
    J[NQ + Y][NQ + B] += g->cyb * gd;
    J[NQ + G][NQ + Y] -= g->cyb * bd;
    J[NQ + G][NQ + B] -= g->cyb * yd;
    J[NQ + B][NQ + G] -= -g->cyb * yd + 2.0 * g->sgb * gd;
    J[NQ + B][NQ + Y] -= -g->cyb * gd;
    J[NQ + Y][G] -= -g->cyb * qdd[B];
    J[NQ + B][G] -= -g->cyb * qdd[Y] + g->sgb * qdd[G];
    J[NQ + G][G] -= g->sgb * qdd[B];
}

/* Columns of the vertical states by forward differences: the gear rows through the tyre's
 * load and the rolling radius (delta, delta_dot), the vertical rows through every force law.
 * The vertical rows' dependence on the gear's states (through the bearing friction of the
 * horizontal load) is left out: a modified Newton there. */
static int landing_columns(sim_data *sd, double t, const double *s, const sim_loads *l0,
                           const double qdd0[NQ], double J[NSIM_MAX][NSIM_MAX])
{
    static const int cols[4] = {SIM_DELTA, SIM_STROKE, SIM_DELTA_DOT, SIM_STROKE_DOT};
    J[SIM_DELTA][SIM_DELTA_DOT] = 1.0;
    J[SIM_STROKE][SIM_STROKE_DOT] = 1.0;
    double Fh = hypot(l0->load.Fx, l0->load.Fy);
    for (int n = 0; n < 4; n++) {
        int j = cols[n];
        double sp[NSIM_MAX];
        memcpy(sp, s, (size_t)sd->n * sizeof *s);
        double scale = j == SIM_DELTA || j == SIM_STROKE ? 1e-3 : 1e-2;
        double h = 1e-7 * (fabs(s[j]) + scale);
        sp[j] += h;
        h = sp[j] - s[j];
        landing_forces v;
        if (j == SIM_DELTA || j == SIM_DELTA_DOT) { /* through N: friction, bearings too */
            sim_loads lp;
            double qdd[NQ];
            if (sim_eval_at(sd, t, sp, &lp, qdd) != 0)
                return 1;
            sd->n_friction++;
            for (int i = 0; i < NQ; i++)
                J[NQ + i][j] = (qdd[i] - qdd0[i]) / h;
            v = lp.v;
        } else {
            landing_forces_at(&sd->lm, sp[SIM_DELTA], sp[SIM_STROKE], sp[SIM_DELTA_DOT],
                              sp[SIM_STROKE_DOT], Fh, &v);
        }
        J[SIM_DELTA_DOT][j] = (v.dd_acc - l0->v.dd_acc) / h;
        J[SIM_STROKE_DOT][j] = (v.ds_acc - l0->v.ds_acc) / h;
    }
    return 0;
}

/* The stuck gear's Jacobian by forward differences of its rates: no friction law in them, so
 * a column costs one cheap evaluation. Energy columns zero (nothing depends on them). */
static int stick_jacobian(sim_data *sd, double t, const double *s, double J[NSIM_MAX][NSIM_MAX])
{
    double f0[NSIM_MAX], f[NSIM_MAX], sp[NSIM_MAX];
    if (sim_rates(sd, t, s, f0) != 0)
        return 1;
    for (int j = 0; j < sd->n; j++) {
        int energy = sim_is_energy(j);
        for (int i = 0; i < sd->n; i++)
            J[i][j] = 0.0;
        if (energy)
            continue;
        int position = j < NQ || j == SIM_DELTA || j == SIM_STROKE;
        memcpy(sp, s, (size_t)sd->n * sizeof *s);
        sp[j] += 1e-7 * (fabs(s[j]) + (position ? 1e-3 : 1e-2));
        double h = sp[j] - s[j];
        if (sim_rates(sd, t, sp, f) != 0)
            return 1;
        for (int i = 0; i < sd->n; i++)
            J[i][j] = (f[i] - f0[i]) / h;
    }
    return 0;
}

int sim_jacobian_dense(sim_data *sd, double t, const double *s, double J[NSIM_MAX][NSIM_MAX])
{
    if (sd->stick)
        return stick_jacobian(sd, t, s, J);
    sim_loads l;
    shimmy_contact_load sl;
    double qdd[NQ];
    for (int i = 0; i < sd->n; i++)
        for (int j = 0; j < sd->n; j++)
            J[i][j] = 0.0;
    for (int i = 0; i < NQ; i++)
        J[i][NQ + i] = 1.0;
    if (jacobian_point(sd, t, s, &l, &sl, qdd) != 0)
        return 1;
    gear_model tmp;
    const gear_model *g = sim_gear_at(sd, s, &tmp);
    double JL[3][3];
    friction_jacobian(sd, &l.k, &sl, JL);
    contact_columns(g, &l.k, &l.load, JL, sd->V, s + NQ, sd->setvalued, J);
    gear_columns(g, s + NQ, qdd, J);
    /* rows of qdd = M^-1 (d r / d s) */
    for (int j = 0; j < 2 * NQ; j++) {
        double col[NQ] = {J[NQ + X][j], J[NQ + Y][j], J[NQ + G][j], J[NQ + B][j]};
        if (gear_solve_mass(g, s[G], col) != 0)
            return 1;
        for (int i = 0; i < NQ; i++)
            J[NQ + i][j] = col[i];
    }
    if (sd->landing && landing_columns(sd, t, s, &l, qdd, J) != 0)
        return 1;
    /* the regularised law leaves the energy rows zero: they feed nothing back, so Newton
     * converges on them whatever their rows are (a modified Newton, exact on the gear rows).
     * With setvalued the power of the micro-slip while the spot spins (-V dFx/dv1 ~ 1e9 W s/m)
     * makes the lag of that modified Newton on them ~1 J a step: its rows are filled. */
    return 0;
}

int sim_cvode_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jm, void *user, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    sim_data *sd = user;
    double J[NSIM_MAX][NSIM_MAX];
    sd->n_jac++;
    double s[NSIM_MAX];
    sim_to_physical(sd, N_VGetArrayPointer(y), s);
    if (sim_jacobian_dense(sd, t, s, J) != 0)
        return 1;
    for (int i = 0; i < sd->n; i++)
        for (int j = 0; j < sd->n; j++)
            SM_ELEMENT_D(Jm, i, j) = J[i][j];
    return 0;
}
