/* The vertical dynamics of the landing impact (landing_internal.h, docs/landing.md): the
 * strut's air spring, orifices, end stops and bearings, the tyre's radial force, their
 * energies and dissipation. Every law here is a function of the state alone. */
#include <math.h>

#include "landing_internal.h"

/* Bearing friction follows sign(s') smoothed over this stroke rate, m/s. */
#define LANDING_BEARING_RATE 1e-3

int landing_model_init(landing_model *m, const shimmy_config *cfg, shimmy_error *err)
{
    const shimmy_strut *st = &cfg->strut;
    const shimmy_tyre_vertical *ty = &cfg->tyre_vertical;
    m->ms = shimmy_landing_sprung_mass(cfg);
    m->mu = cfg->gear.m;
    m->M = m->ms + m->mu;
    m->v_sink = shimmy_landing_sink_speed(cfg);
    m->lift = cfg->landing.lift_ratio * m->M * LANDING_G;
    m->locked = st->locked;
    m->Aa = st->air_area;
    m->pa0 = st->air_pressure;
    m->Va0 = st->air_volume;
    m->n = st->polytropic_exponent;
    m->patm = st->atmospheric_pressure;
    m->smax = st->stroke_max;
    m->oil = st->oil_density * pow(st->hydraulic_area, 3) /
             (2.0 * st->discharge_coefficient * st->discharge_coefficient);
    m->An = st->orifice_area;
    m->Anr = st->recoil_orifice_area;
    m->An_table = st->orifice_table.n ? &st->orifice_table : NULL;
    m->k_stop = st->stop_stiffness;
    m->c_stop = 2.0 * st->stop_damping_ratio * sqrt(st->stop_stiffness * m->mu);
    m->mu_b = st->bearing_friction;
    m->lb = st->bearing_lever;
    m->db = st->bearing_spacing;
    m->R0 = ty->radius;
    m->Ft_table = ty->force_table.n ? &ty->force_table : NULL;
    m->kt = m->Ft_table ? (ty->force_table.y[1] / ty->force_table.x[1]) : ty->stiffness;
    m->ct = isnan(ty->damping_ratio) ? ty->damping : 2.0 * ty->damping_ratio * sqrt(m->kt * m->mu);
    m->rfac = ty->radius_factor;
    if (!(m->ms > 0) || !(m->mu > 0) || !(m->Va0 > m->Aa * m->smax) || !(m->kt > 0))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "landing: sprung mass %g kg, unsprung %g kg, air volume %g m^3 "
                                "over A_a s_max = %g m^3, tyre stiffness %g N/m: expected "
                                "positive masses and stiffness, air left at full stroke",
                                m->ms, m->mu, m->Va0, m->Aa * m->smax, m->kt);
    /* at rest in the air the top stop holds the strut against its preload, in tension
     * m_u L / M (with lift equal to the weight, m_u g) */
    m->driven = 0;
    m->s0 = 0.0;
    if (!m->locked) {
        double Fs = -m->mu * m->lift / m->M;
        for (int i = 0; i < 8; i++)
            m->s0 = (Fs - landing_air_force(m, m->s0)) / m->k_stop;
    }
    return SHIMMY_OK;
}

double landing_air_force(const landing_model *m, double s)
{
    return m->Aa * (m->pa0 * pow(m->Va0 / (m->Va0 - m->Aa * s), m->n) - m->patm);
}

double landing_air_energy(const landing_model *m, double s)
{
    double V = m->Va0 - m->Aa * s, gas;
    if (m->n == 1.0)
        gas = m->pa0 * m->Va0 * log(m->Va0 / V);
    else
        gas = m->pa0 * pow(m->Va0, m->n) * (pow(V, 1.0 - m->n) - pow(m->Va0, 1.0 - m->n)) /
              (m->n - 1.0);
    return gas - m->patm * m->Aa * s;
}

/* The table's force beyond its last pair continues its last slope. */
double landing_tyre_force(const landing_model *m, double delta)
{
    if (!(delta > 0))
        return 0.0;
    const shimmy_table *t = m->Ft_table;
    if (!t)
        return m->kt * delta;
    int i = 1;
    while (i < t->n - 1 && delta > t->x[i])
        i++;
    double slope = (t->y[i] - t->y[i - 1]) / (t->x[i] - t->x[i - 1]);
    return t->y[i - 1] + slope * (delta - t->x[i - 1]);
}

double landing_tyre_energy(const landing_model *m, double delta)
{
    if (!(delta > 0))
        return 0.0;
    const shimmy_table *t = m->Ft_table;
    if (!t)
        return 0.5 * m->kt * delta * delta;
    double e = 0.0;
    for (int i = 1; i < t->n; i++) {
        double hi = i == t->n - 1 ? delta : fmin(delta, t->x[i]);
        if (hi <= t->x[i - 1])
            break;
        double F_hi = landing_tyre_force(m, hi);
        e += 0.5 * (t->y[i - 1] + F_hi) * (hi - t->x[i - 1]);
    }
    return e;
}

/* How far the strut is past an end stop: < 0 past the top one, > 0 past s_max, else 0. */
static double stop_penetration(const landing_model *m, double s)
{
    return s < 0 ? s : (s > m->smax ? s - m->smax : 0.0);
}

double landing_stop_energy(const landing_model *m, double s)
{
    double pen = stop_penetration(m, s);
    return 0.5 * m->k_stop * pen * pen;
}

/* N of an elastic force Ft: its damping added, never pulling, nothing off the runway. */
static double tyre_load(const landing_model *m, double delta, double Ft, double dd)
{
    return delta > 0 ? fmax(0.0, Ft + m->ct * dd) : 0.0;
}

double landing_tyre_load(const landing_model *m, double delta, double dd)
{
    return tyre_load(m, delta, landing_tyre_force(m, delta), dd);
}

int landing_state_valid(const landing_model *m, double delta, double s)
{
    return m->Va0 - m->Aa * s > 0 && landing_rolling_radius(m, delta) > 0;
}

double landing_rolling_radius(const landing_model *m, double delta)
{
    return m->R0 - m->rfac * fmax(delta, 0.0);
}

static double orifice_area(const landing_model *m, double s, double ds)
{
    if (ds < 0)
        return m->Anr;
    return m->An_table ? shimmy_table_eval(m->An_table, s) : m->An;
}

void landing_forces_at(const landing_model *m, double delta, double s, double dd, double ds,
                       double Fh, landing_forces *f)
{
    f->Ft = landing_tyre_force(m, delta);
    f->N = tyre_load(m, delta, f->Ft, dd);
    if (m->locked) {
        /* one body: the strut carries what the unsprung mass's equation needs; a driven
         * attachment does not accelerate over a step */
        f->dd_acc = m->driven ? 0.0 : (m->M * LANDING_G - m->lift - f->N) / m->M;
        f->ds_acc = 0.0;
        f->Fs = m->mu * f->dd_acc - m->mu * LANDING_G + f->N;
        f->Fair = f->Foil = f->Fstop = f->Fbear = 0.0;
        return;
    }
    f->Fair = landing_air_force(m, s);
    double A = orifice_area(m, s, ds);
    f->Foil = m->oil * ds * fabs(ds) / (A * A);
    double pen = stop_penetration(m, s), Fstop = m->k_stop * pen + m->c_stop * ds;
    f->Fstop = 0.0;
    if (pen < 0) /* the top stop pulls the masses together, never apart */
        f->Fstop = fmin(0.0, Fstop);
    else if (pen > 0) /* the bottom stop pushes them apart */
        f->Fstop = fmax(0.0, Fstop);
    f->Fbear = 0.0;
    if (m->mu_b > 0) {
        /* bearing loads of a horizontal load Fh at the axle, lever and spacing at stroke s */
        double sc = fmin(fmax(s, 0.0), m->smax);
        double lever = fmax(m->lb - sc, 0.0), spacing = m->db + sc;
        f->Fbear = m->mu_b * Fh * (2.0 * lever + spacing) / spacing *
                   tanh(ds / LANDING_BEARING_RATE);
    }
    f->Fs = f->Fair + f->Foil + f->Fstop + f->Fbear;
    f->dd_acc = (m->mu * LANDING_G + f->Fs - f->N) / m->mu;
    if (m->driven)
        f->ds_acc = -f->dd_acc;
    else
        f->ds_acc = (m->ms * LANDING_G - m->lift - f->Fs) / m->ms - f->dd_acc;
}

double landing_energy(const landing_model *m, double delta, double s, double dd, double ds)
{
    /* a driven attachment's airframe is not ours: its work enters as the aircraft's */
    double ms = m->driven ? 0.0 : m->ms, load = m->driven ? 0.0 : m->ms * LANDING_G - m->lift;
    double kinetic = 0.5 * m->mu * dd * dd + 0.5 * ms * (dd + ds) * (dd + ds);
    double gravity = -m->mu * LANDING_G * delta - load * (delta + s);
    double strut = m->locked ? 0.0 : landing_air_energy(m, s) + landing_stop_energy(m, s);
    return kinetic + gravity + strut + landing_tyre_energy(m, delta);
}

void landing_dissipation(const landing_model *m, const landing_forces *f, double delta,
                         double s, double dd, double ds, double *strut, double *tyre)
{
    /* what the strut's force does beyond its elastic parts (air, stop springs) */
    double spring = m->k_stop * stop_penetration(m, s);
    *strut = m->locked ? 0.0 : (f->Fs - f->Fair - spring) * ds;
    *tyre = delta > 0 ? (f->N - f->Ft) * dd : 0.0;
}
