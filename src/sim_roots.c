/* The roots a touchdown's integrator watches (sim_cvode_root), and what the set-valued
 * treatment's switches ask of a state: its slip speed, the wrench that would hold it stuck and
 * that wrench's ray through the limit surface W (contact_limit.c), and the impulse that sets
 * its slip. */
#include <math.h>
#include <string.h>

#include <nvector/nvector_serial.h>

#include "contact_internal.h"
#include "sim_internal.h"

enum { G = SHIMMY_GAMMA, NQ = SHIMMY_NQ };

double sim_slip_speed(const sim_data *sd, double t, const double *s)
{
    shimmy_spot spot;
    gear_kinematics k;
    gear_model tmp;
    sim_spot_of_state(sd, t, s, &spot);
    gear_contact_kinematics(sim_gear_at(sd, s, &tmp), sd->V, s, s + NQ, &k);
    const double aw = spot.a * k.omega;
    return sqrt(k.v1 * k.v1 + k.v2 * k.v2 + aw * aw);
}

/* The ellipsoid of the pure-slide and pure-spin limits, e(l) = |(l1/f1, l2/f2, l3/c)| in
 * W's dimensionless coordinates, is a norm; with e_min its least value on the boundary of W,
 * rho(l) <= e(l) / e_min for every wrench l. */
static double ellipsoid_gauge(const sim_data *sd, const shimmy_spot *spot, const double l[3])
{
    return sqrt(pow(l[0] / spot->f1, 2) + pow(l[1] / spot->f2, 2) + pow(l[2] / sd->bound_c, 2));
}

/* The spot's dimensionless shape, all the bound depends on, is the one it was made for. */
static int same_shape(const shimmy_spot *a, const shimmy_spot *b)
{
    return a->a == b->a && a->b == b->b && a->f1 == b->f1 && a->f2 == b->f2 && a->h == b->h &&
           a->exponent == b->exponent && a->pressure == b->pressure;
}

void sim_limit_bound_init(sim_data *sd)
{
    if (!sd->setvalued || sd->spot_varies || sd->landing || !(sd->spot.N > 0.0)) {
        sd->bound_emin = 0.0;
        return;
    }
    const shimmy_spot *spot = &sd->spot;
    if (sd->bound_emin > 0.0 && same_shape(spot, &sd->bound_spot))
        return; /* a restart with the same spot (an input of speed, say): the same bound */
    sd->bound_spot = *spot;
    double phi[3], e_min = INFINITY;
    const double spin[3] = {0.0, 0.0, 1.0};
    contact_limit_phi(sd->friction, spot, spin, phi);
    sd->bound_c = fabs(phi[2]);
    /* a Fibonacci lattice on the sphere of slip directions, its poles included */
    const double golden = 2.39996322972865332; /* pi (3 - sqrt 5) */
    for (int i = 0; i < SIM_BOUND_SAMPLES; i++) {
        const double z = 1.0 - 2.0 * i / (SIM_BOUND_SAMPLES - 1.0), r = sqrt(fmax(0.0, 1 - z * z));
        const double u[3] = {r * cos(golden * i), r * sin(golden * i), z};
        contact_limit_phi(sd->friction, spot, u, phi);
        e_min = fmin(e_min, ellipsoid_gauge(sd, spot, phi));
    }
    sd->bound_emin = SIM_BOUND_MARGIN * e_min; /* the lattice's spacing: a margin below */
}

int sim_stick_limit(sim_data *sd, double t, const double *s, double wrench[3], double *rho,
                    double u[3])
{
    shimmy_spot spot;
    sim_spot_of_state(sd, t, s, &spot);
    sim_loads l;
    shimmy_contact_load sl;
    double qdd[NQ];
    if (sim_eval_spot(sd, 1, &spot, s, &l, &sl, qdd) != 0)
        return -1;
    wrench[0] = sl.F1;
    wrench[1] = sl.F2;
    wrench[2] = sl.Mz;
    if (!(spot.N > 0.0)) {
        *rho = INFINITY;
        if (u) {
            u[0] = 1.0;
            u[1] = u[2] = 0.0;
        }
        return 1;
    }
    if (!u && sd->bound_emin > 0.0) { /* deep inside W the bound will do for a root */
        const double dl[3] = {wrench[0] / spot.N, wrench[1] / spot.N,
                              wrench[2] / (spot.N * spot.a)};
        const double bound = ellipsoid_gauge(sd, &spot, dl) / sd->bound_emin;
        if (bound <= SIM_BOUND_CHEAP) {
            *rho = bound;
            return 2;
        }
    }
    contact_limit_point p;
    if (contact_limit(sd->friction, &spot, wrench, sd->limit_warm ? sd->limit_u : NULL, &p))
        return -1;
    memcpy(sd->limit_u, p.u, sizeof p.u); /* the next call starts here */
    sd->limit_warm = 1;
    *rho = p.rho;
    if (u) {
        u[0] = p.u[0];
        u[1] = p.u[1];
        u[2] = p.u[2] / spot.a;
    }
    return 0;
}

int sim_set_slip(const sim_data *sd, double *s, const double target[3])
{
    gear_model tmp;
    const gear_model *g = sim_gear_at(sd, s, &tmp);
    gear_kinematics k;
    gear_contact_kinematics(g, sd->V, s, s + NQ, &k);
    return sim_change_slip(g, &k, s[G], s + NQ, target);
}

/* Root: the slip w falls to the spin-up threshold. While the spot still slides in spin or
 * sideways, w hovers at mm/s for tens of ms after the wheel has in effect spun up
 * (docs/model.md §3). */
int sim_cvode_root(sunrealtype t, N_Vector y, sunrealtype *gout, void *user)
{
    sim_data *sd = user;
    double s[NSIM_MAX];
    sim_to_physical(sd, N_VGetArrayPointer(y), s);
    int n = 0;
    if (sd->root_spinup && !sd->stick)
        gout[n++] = sim_slip(sd, s) - sd->delta_root;
    if (sd->setvalued && !sd->stick) {
        gout[n++] = sim_slip_speed(sd, t, s) - sd->slip_eps;
    } else if (sd->setvalued) {
        double w[3], rho;
        int rc = sim_stick_limit(sd, t, s, w, &rho, NULL);
        if (rc < 0) {
            sd->limit_failed = 1;
            return -1;
        }
        gout[n++] = rc ? -1.0 : 1.0 - rho;
    }
    if (sd->landing) {
        gout[n++] = s[SIM_DELTA];
        gout[n++] = s[SIM_STROKE] - sd->lm.smax;
    }
    return 0;
}

int sim_root_count(const sim_data *sd)
{
    return (sd->root_spinup && !sd->stick ? 1 : 0) + (sd->setvalued ? 1 : 0) +
           (sd->landing ? 2 : 0);
}

/* The slip falls to the threshold; the tyre touches or leaves; the strut reaches s_max. */
void sim_root_directions(const sim_data *sd, int *dir)
{
    int n = 0;
    if (sd->root_spinup && !sd->stick)
        dir[n++] = -1;
    if (sd->setvalued) /* the slip falls to eps; the wrench reaches the boundary of W */
        dir[n++] = -1;
    if (sd->landing) {
        dir[n++] = 0;
        dir[n++] = 1;
    }
}
