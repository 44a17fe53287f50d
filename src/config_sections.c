/* The [contact], [gear] and [run] sections: their keys and the rules across them. */
#include <math.h>
#include <stdbool.h>

#include "config_internal.h"

#define OFF(field) offsetof(shimmy_config, field)
#define NAN_INIT (0.0 / 0.0)

static const char *const pressure_names[] = {"uniform", "hertz", "power", NULL};
static const char *const method_names[] = {"exact", "table", "pade", "ellipsoid", NULL};
static const char *const load_names[] = {"constant", "ramp", "table", "landing", NULL};
static const char *const stick_names[] = {"regularised", "setvalued", NULL};

const char *shimmy_stick_name(shimmy_stick stick)
{
    return (unsigned)stick < 2u ? stick_names[stick] : NULL;
}

/* ---------------------------------------------------------------------------------------- */
/* [contact]                                                                                */

static const cfg_key contact_keys[] = {
    {"semi_axis_a", CFG_DOUBLE, OFF(contact.spot.a), 0, 10, CFG_LO_OPEN, NULL,
     "semi-axis of the spot along the heading, m", "m"},
    {"semi_axis_b", CFG_DOUBLE, OFF(contact.spot.b), 0, 10, CFG_LO_OPEN, NULL,
     "semi-axis of the spot across the heading, m", "m"},
    {"pressure", CFG_ENUM, OFF(contact.spot.pressure), 0, 0, CFG_REQUIRED, pressure_names,
     "pressure profile", ""},
    {"pressure_exponent", CFG_DOUBLE, OFF(contact.spot.exponent), 0, 50, 0, NULL,
     "exponent p of the power profile (1 - s^2)^p", ""},
    {"f1", CFG_DOUBLE, OFF(contact.spot.f1), 0, 10, CFG_LO_OPEN, NULL,
     "friction coefficient along the heading", ""},
    {"f2", CFG_DOUBLE, OFF(contact.spot.f2), 0, 10, CFG_LO_OPEN, NULL,
     "friction coefficient across the heading", ""},
    {"rolling_h", CFG_DOUBLE, OFF(contact.spot.h), -1e6, 1e6, CFG_REQUIRED, NULL,
     "rolling-friction coefficient h, 1/m, with |h| a <= 1", "1/m"},
    {"normal_load", CFG_DOUBLE, OFF(contact.spot.N), 0, 1e9, 0, NULL,
     "normal load N (final value of a ramp; with load = table or landing the spot's nominal "
     "load, by default the table's largest or the static load), N", "N"},
    {"regularisation", CFG_DOUBLE, OFF(contact.spot.delta), 0, 1e3, 0, NULL,
     "regularisation speed delta for v -> 0 (stick = regularised), m/s", "m/s"},
    {"method", CFG_ENUM, OFF(contact.method), 0, 0, 0, method_names, "friction method", ""},
    {"stick", CFG_ENUM, OFF(contact.stick), 0, 0, 0, stick_names,
     "treatment of sticking: regularised (delta) or setvalued (stick as a constraint)", ""},
    {"load", CFG_ENUM, OFF(contact.load), 0, 0, 0, load_names, "how the normal load varies", ""},
    {"load_initial", CFG_DOUBLE, OFF(contact.load_initial), 0, 1e9, 0, NULL,
     "normal load at touchdown for the ramp, N", "N"},
    {"load_rise_time", CFG_DOUBLE, OFF(contact.load_rise_time), 0, 1e3, CFG_LO_OPEN, NULL,
     "time of the linear rise of the load, s", "s"},
    {"load_table", CFG_TABLE, OFF(contact.load_table), 0, 1e9, 0, NULL,
     "normal load against time, pairs t:N (s:N)", "s:N"},
    {"semi_axis_a_table", CFG_TABLE, OFF(contact.a_of_N), 0, 10, CFG_LO_OPEN, NULL,
     "semi-axis a against load, pairs N:a (N:m)", "N:m"},
    {"semi_axis_b_table", CFG_TABLE, OFF(contact.b_of_N), 0, 10, CFG_LO_OPEN, NULL,
     "semi-axis b against load, pairs N:b (N:m)", "N:m"},
    {"f1_table", CFG_TABLE, OFF(contact.f1_of_N), 0, 10, CFG_LO_OPEN, NULL,
     "f1 against load, pairs N:f1", "N:1"},
    {"f2_table", CFG_TABLE, OFF(contact.f2_of_N), 0, 10, CFG_LO_OPEN, NULL,
     "f2 against load, pairs N:f2", "N:1"},
};

static int contact_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                          shimmy_error *err)
{
    shimmy_contact_config *c = &cfg->contact;
    int rc;
    if ((rc = cfg_scalar_or_table(sec, seen, "semi_axis_a", "semi_axis_a_table", err)) ||
        (rc = cfg_scalar_or_table(sec, seen, "semi_axis_b", "semi_axis_b_table", err)) ||
        (rc = cfg_scalar_or_table(sec, seen, "f1", "f1_table", err)) ||
        (rc = cfg_scalar_or_table(sec, seen, "f2", "f2_table", err)))
        return rc;
    /* The exponent belongs to the power profile only; uniform and Hertz fix it. */
    if (c->spot.pressure == SHIMMY_PRESSURE_POWER) {
        if (!cfg_given(sec, seen, "pressure_exponent"))
            return cfg_missing(sec, seen, "pressure_exponent", " (pressure = power)", err);
    } else {
        if (cfg_given(sec, seen, "pressure_exponent"))
            return cfg_unused(sec, seen, "pressure_exponent",
                          "is given but pressure is not 'power': expected no exponent", err);
        c->spot.exponent = c->spot.pressure == SHIMMY_PRESSURE_HERTZ ? 0.5 : 0.0;
    }
    if (!cfg_given(sec, seen, "method"))
        c->method = SHIMMY_FRICTION_TABLE;
    if (!cfg_given(sec, seen, "stick"))
        c->stick = SHIMMY_STICK_REGULARISED;
    /* setvalued never regularises; a delta given beside it stays for stick = regularised */
    if (c->stick == SHIMMY_STICK_REGULARISED && !cfg_given(sec, seen, "regularisation"))
        return cfg_missing(sec, seen, "regularisation", " (stick = regularised)", err);
    if (!cfg_given(sec, seen, "regularisation"))
        c->spot.delta = 0.0;
    if (c->stick == SHIMMY_STICK_SETVALUED && c->method == SHIMMY_FRICTION_PADE)
        return cfg_unused(sec, seen, "stick",
                          "= setvalued with method = pade: the Pade law's map of slip directions "
                          "is not one to one (docs/contact.md section 8), so its limit surface "
                          "has no gauge: expected method = exact, table or ellipsoid",
                          err);
    if (!cfg_given(sec, seen, "load"))
        c->load = SHIMMY_LOAD_CONSTANT;
    bool ramp = c->load == SHIMMY_LOAD_RAMP, table = c->load == SHIMMY_LOAD_TABLE;
    bool landing = c->load == SHIMMY_LOAD_LANDING;
    if (ramp && !cfg_given(sec, seen, "load_initial"))
        return cfg_missing(sec, seen, "load_initial", " (load = ramp)", err);
    if (ramp && !cfg_given(sec, seen, "load_rise_time"))
        return cfg_missing(sec, seen, "load_rise_time", " (load = ramp)", err);
    if (!ramp && cfg_given(sec, seen, "load_initial"))
        return cfg_unused(sec, seen, "load_initial", "is given but load is not 'ramp'", err);
    if (!ramp && cfg_given(sec, seen, "load_rise_time"))
        return cfg_unused(sec, seen, "load_rise_time", "is given but load is not 'ramp'", err);
    if (table && !cfg_given(sec, seen, "load_table"))
        return cfg_missing(sec, seen, "load_table", " (load = table)", err);
    if (!table && !landing && !cfg_given(sec, seen, "normal_load"))
        return cfg_missing(sec, seen, "normal_load", "", err);
    if (table && !cfg_given(sec, seen, "normal_load")) { /* the nominal load of `shimmy contact` */
        c->spot.N = 0.0;
        for (int i = 0; i < c->load_table.n; i++)
            c->spot.N = fmax(c->spot.N, c->load_table.y[i]);
    }
    if (landing && !cfg_given(sec, seen, "normal_load"))
        c->spot.N = NAN_INIT; /* the static load, once [landing] is read (config.c) */
    if (!table && cfg_given(sec, seen, "load_table"))
        return cfg_unused(sec, seen, "load_table", "is given but load is not 'table'", err);
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* [gear]                                                                                   */

static const cfg_key gear_keys[] = {
    {"mass", CFG_DOUBLE, OFF(gear.m), 0, 1e6, CFG_REQUIRED | CFG_LO_OPEN, NULL, "wheel mass m, kg", "kg"},
    {"J_x0", CFG_DOUBLE, OFF(gear.Jx0), 0, 1e6, CFG_REQUIRED, NULL, "wheel inertia J_x0, kg m^2", "kg m^2"},
    {"J_y0", CFG_DOUBLE, OFF(gear.Jy0), 0, 1e6, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "wheel inertia about the spin axis J_y0, kg m^2", "kg m^2"},
    {"J_z0", CFG_DOUBLE, OFF(gear.Jz0), 0, 1e6, CFG_REQUIRED, NULL, "wheel inertia J_z0, kg m^2", "kg m^2"},
    {"J_x0z0", CFG_DOUBLE, OFF(gear.Jx0z0), -1e6, 1e6, CFG_REQUIRED, NULL,
     "product of inertia J_x0z0, kg m^2", "kg m^2"},
    {"lever_l", CFG_DOUBLE, OFF(gear.l), 0, 1e3, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "lever of lateral bending l, m", "m"},
    {"alpha_deg", CFG_DEGREES, OFF(gear.alpha), -80, 80, CFG_REQUIRED, NULL,
     "inclination of the gear axis alpha, degrees", "deg"},
    {"t_v", CFG_DOUBLE, OFF(gear.tv), -100, 100, CFG_REQUIRED, NULL,
     "lateral offset of the wheel along the axle t_v, m", "m"},
    {"trail_e", CFG_DOUBLE, OFF(gear.e), -100, 100, CFG_REQUIRED, NULL,
     "trail e of the contact centre, positive forward, m", "m"},
    {"radius", CFG_DOUBLE, OFF(gear.R), 0, 100, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "rolling radius R, m", "m"},
    {"c_x", CFG_DOUBLE, OFF(gear.cx), 0, 1e15, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "longitudinal stiffness c_x, N/m", "N/m"},
    {"c_y", CFG_DOUBLE, OFF(gear.cy), 0, 1e15, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "lateral stiffness c_y, N/m", "N/m"},
    {"c_gamma", CFG_DOUBLE, OFF(gear.cg), 0, 1e15, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "torsional stiffness c_gamma, N m/rad", "N m/rad"},
    {"k_dx", CFG_DOUBLE, OFF(gear.kdx), 0, 1e12, 0, NULL, "longitudinal damping k_dx, N s/m", "N s/m"},
    {"k_dy", CFG_DOUBLE, OFF(gear.kdy), 0, 1e12, 0, NULL, "lateral damping k_dy, N s/m", "N s/m"},
    {"k_dgamma", CFG_DOUBLE, OFF(gear.kdg), 0, 1e12, 0, NULL, "torsional damping k_dgamma, N m s/rad", "N m s/rad"},
    {"zeta_x", CFG_DOUBLE, OFF(gear.zeta_x), 0, 10, 0, NULL,
     "longitudinal damping as a fraction of critical", ""},
    {"zeta_y", CFG_DOUBLE, OFF(gear.zeta_y), 0, 10, 0, NULL,
     "lateral damping as a fraction of critical", ""},
    {"zeta_gamma", CFG_DOUBLE, OFF(gear.zeta_g), 0, 10, 0, NULL,
     "torsional damping as a fraction of critical", ""},
};

static int gear_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                       shimmy_error *err)
{
    static const char *const pairs[3][2] = {
        {"k_dx", "zeta_x"}, {"k_dy", "zeta_y"}, {"k_dgamma", "zeta_gamma"}};
    for (int i = 0; i < 3; i++) {
        bool k = cfg_given(sec, seen, pairs[i][0]), z = cfg_given(sec, seen, pairs[i][1]);
        if (k && z)
            return cfg_conflict(sec, seen, pairs[i][0], pairs[i][1], err);
        if (!k && !z)
            return cfg_missing(sec, seen, pairs[i][1], " (or its coefficient form)", err);
    }
    double *zeta[3] = {&cfg->gear.zeta_x, &cfg->gear.zeta_y, &cfg->gear.zeta_g};
    for (int i = 0; i < 3; i++)
        if (cfg_given(sec, seen, pairs[i][0]))
            *zeta[i] = NAN_INIT;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* [run]                                                                                    */

static const cfg_key run_keys[] = {
    {"speed", CFG_DOUBLE, OFF(run.V), 0, 1e3, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "aircraft speed V, m/s", "m/s"},
    {"t_end", CFG_DOUBLE, OFF(run.t_end), 0, 1e4, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "end time of the run, s", "s"},
    {"rtol", CFG_DOUBLE, OFF(run.rtol), 1e-14, 1e-2, 0, NULL, "relative tolerance of CVODE", ""},
    {"atol", CFG_DOUBLE, OFF(run.atol), 1e-20, 1, CFG_LO_OPEN, NULL, "absolute tolerance of CVODE", ""},
    {"output_step", CFG_DOUBLE, OFF(run.output_step), 0, 1e3, CFG_LO_OPEN, NULL,
     "time between output rows, s", "s"},
    {"x0", CFG_DOUBLE, OFF(run.x0), -1, 1, 0, NULL, "initial longitudinal displacement, m", "m"},
    {"y0", CFG_DOUBLE, OFF(run.y0), -1, 1, 0, NULL, "initial lateral displacement, m", "m"},
    {"gamma0", CFG_DOUBLE, OFF(run.gamma0), -1, 1, 0, NULL, "initial torsion angle, rad", "rad"},
    {"x_dot0", CFG_DOUBLE, OFF(run.xdot0), -100, 100, 0, NULL, "initial rate of x, m/s", "m/s"},
    {"y_dot0", CFG_DOUBLE, OFF(run.ydot0), -100, 100, 0, NULL, "initial rate of y, m/s", "m/s"},
    {"gamma_dot0", CFG_DOUBLE, OFF(run.gammadot0), -100, 100, 0, NULL,
     "initial rate of gamma, rad/s", "rad/s"},
    {"max_step", CFG_DOUBLE, OFF(run.max_step), 0, 1e3, 0, NULL,
     "largest CVODE step, s; 0: no limit", "s"},
    {"spinup_slip", CFG_DOUBLE, OFF(run.spinup_slip), 0, 1e3, 0, NULL,
     "slip w at which spin-up counts as ended, m/s (default: max(delta, 1e-3 V) with stick = "
     "regularised, 0 with setvalued)", "m/s"},
};

static int run_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                      shimmy_error *err)
{
    /* Documented defaults of the numerical settings (docs/config.md). */
    cfg_default(sec, seen, "rtol", &cfg->run.rtol, 1e-8);
    cfg_default(sec, seen, "atol", &cfg->run.atol, 1e-10);
    cfg_default(sec, seen, "output_step", &cfg->run.output_step, 1e-3);
    if (!cfg_given(sec, seen, "spinup_slip"))
        cfg->run.spinup_slip = NAN_INIT; /* the treatment's own (sim_spinup_slip) */
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */

const cfg_section shimmy_cfg_contact = {"contact", SHIMMY_NEED_CONTACT, OFF(has_contact), contact_keys,
                                        (int)(sizeof contact_keys / sizeof *contact_keys),
                                        contact_finish};
const cfg_section shimmy_cfg_gear = {"gear", SHIMMY_NEED_GEAR, OFF(has_gear), gear_keys,
                                     (int)(sizeof gear_keys / sizeof *gear_keys), gear_finish};
const cfg_section shimmy_cfg_run = {"run", SHIMMY_NEED_RUN, OFF(has_run), run_keys,
                                    (int)(sizeof run_keys / sizeof *run_keys), run_finish};
