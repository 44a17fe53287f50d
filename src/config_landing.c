/* The sections of the landing impact (docs/landing.md): [landing] (the aircraft above the
 * wheel), [strut] (the shock absorber), [tyre_vertical] (the tyre's radial force). */
#include <math.h>
#include <stdbool.h>

#include "config_internal.h"

#define OFF(field) offsetof(shimmy_config, field)

static const char *const weight_names[] = {"landing", "takeoff", NULL};
static const char *const yes_no[] = {"no", "yes", NULL};

/* ---------------------------------------------------------------------------------------- */
/* [landing]                                                                                */

static const cfg_key landing_keys[] = {
    {"weight", CFG_ENUM, OFF(landing.weight), 0, 0, 0, weight_names,
     "CS 25.473 condition: design landing or take-off weight", ""},
    {"landing_mass", CFG_DOUBLE, OFF(landing.landing_mass), 0, 1e8, CFG_REQUIRED | CFG_LO_OPEN,
     NULL, "sprung mass m_s on this wheel at the design landing weight, kg", "kg"},
    {"landing_sink_speed", CFG_DOUBLE, OFF(landing.landing_sink_speed), 0, 20, 0, NULL,
     "sink speed at the design landing weight, m/s (default 3.05)", "m/s"},
    {"takeoff_mass", CFG_DOUBLE, OFF(landing.takeoff_mass), 0, 1e8, CFG_LO_OPEN, NULL,
     "sprung mass on this wheel at the design take-off weight, kg", "kg"},
    {"takeoff_sink_speed", CFG_DOUBLE, OFF(landing.takeoff_sink_speed), 0, 20, 0, NULL,
     "sink speed at the design take-off weight, m/s (default 1.83)", "m/s"},
    {"lift_ratio", CFG_DOUBLE, OFF(landing.lift_ratio), 0, 2, 0, NULL,
     "wing lift as a fraction of the weight (m_s + m_u) g (default 1)", ""},
};

static int landing_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                          shimmy_error *err)
{
    shimmy_landing *l = &cfg->landing;
    if (!cfg_given(sec, seen, "weight"))
        l->weight = SHIMMY_WEIGHT_LANDING;
    cfg_default(sec, seen, "landing_sink_speed", &l->landing_sink_speed, 3.05);
    cfg_default(sec, seen, "takeoff_sink_speed", &l->takeoff_sink_speed, 1.83);
    cfg_default(sec, seen, "lift_ratio", &l->lift_ratio, 1.0);
    if (!cfg_given(sec, seen, "takeoff_mass")) {
        if (l->weight == SHIMMY_WEIGHT_TAKEOFF)
            return cfg_missing(sec, seen, "takeoff_mass", " (weight = takeoff)", err);
        l->takeoff_mass = NAN;
    }
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* [strut]                                                                                  */

static const cfg_key strut_keys[] = {
    {"locked", CFG_ENUM, OFF(strut.locked), 0, 0, 0, yes_no,
     "strut held rigid at full extension", ""},
    {"stroke_max", CFG_DOUBLE, OFF(strut.stroke_max), 0, 10, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "largest stroke s_max, m", "m"},
    {"air_area", CFG_DOUBLE, OFF(strut.air_area), 0, 10, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "air piston area A_a, m^2", "m^2"},
    {"air_pressure", CFG_DOUBLE, OFF(strut.air_pressure), 0, 1e9, CFG_REQUIRED | CFG_LO_OPEN,
     NULL, "air pressure p_a0 at full extension, absolute, Pa", "Pa"},
    {"air_volume", CFG_DOUBLE, OFF(strut.air_volume), 0, 100, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "air volume V_a0 at full extension, m^3", "m^3"},
    {"polytropic_exponent", CFG_DOUBLE, OFF(strut.polytropic_exponent), 1, 1.67, CFG_REQUIRED,
     NULL, "polytropic exponent n of the air", ""},
    {"atmospheric_pressure", CFG_DOUBLE, OFF(strut.atmospheric_pressure), 0, 1e7, 0, NULL,
     "atmospheric pressure p_atm, Pa (default 101325)", "Pa"},
    {"oil_density", CFG_DOUBLE, OFF(strut.oil_density), 0, 1e5, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "oil density rho, kg/m^3", "kg/m^3"},
    {"hydraulic_area", CFG_DOUBLE, OFF(strut.hydraulic_area), 0, 10, CFG_REQUIRED | CFG_LO_OPEN,
     NULL, "hydraulic area A_h that pushes oil through the orifice, m^2", "m^2"},
    {"orifice_area", CFG_DOUBLE, OFF(strut.orifice_area), 0, 10, CFG_LO_OPEN, NULL,
     "orifice area A_n in compression, m^2", "m^2"},
    {"orifice_table", CFG_TABLE, OFF(strut.orifice_table), 0, 10, CFG_LO_OPEN, NULL,
     "orifice area against stroke (metering pin), pairs s:A_n (m:m^2)", "m:m^2"},
    {"recoil_orifice_area", CFG_DOUBLE, OFF(strut.recoil_orifice_area), 0, 10,
     CFG_REQUIRED | CFG_LO_OPEN, NULL, "orifice area A_n,r in extension (recoil), m^2", "m^2"},
    {"discharge_coefficient", CFG_DOUBLE, OFF(strut.discharge_coefficient), 0, 1,
     CFG_REQUIRED | CFG_LO_OPEN, NULL, "discharge coefficient C_d of the orifices", ""},
    {"stop_stiffness", CFG_DOUBLE, OFF(strut.stop_stiffness), 0, 1e13, CFG_LO_OPEN, NULL,
     "stiffness of the end stops at s = 0 and s_max, N/m (default 1e9)", "N/m"},
    {"stop_damping_ratio", CFG_DOUBLE, OFF(strut.stop_damping_ratio), 0, 10, 0, NULL,
     "damping of the end stops, fraction of critical on the unsprung mass (default 0.5)", ""},
    {"bearing_friction", CFG_DOUBLE, OFF(strut.bearing_friction), 0, 1, 0, NULL,
     "friction coefficient mu_b of the sliding bearings (default 0: none)", ""},
    {"bearing_lever", CFG_DOUBLE, OFF(strut.bearing_lever), 0, 100, 0, NULL,
     "axle to lower bearing at full extension, m", "m"},
    {"bearing_spacing", CFG_DOUBLE, OFF(strut.bearing_spacing), 0, 100, CFG_LO_OPEN, NULL,
     "lower to upper bearing at full extension, m", "m"},
};

static int strut_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                        shimmy_error *err)
{
    shimmy_strut *s = &cfg->strut;
    int rc = SHIMMY_OK;
    if (!cfg_given(sec, seen, "locked"))
        s->locked = 0;
    cfg_default(sec, seen, "atmospheric_pressure", &s->atmospheric_pressure, 101325.0);
    cfg_default(sec, seen, "stop_stiffness", &s->stop_stiffness, 1e9);
    cfg_default(sec, seen, "stop_damping_ratio", &s->stop_damping_ratio, 0.5);
    cfg_default(sec, seen, "bearing_friction", &s->bearing_friction, 0.0);
    if ((rc = cfg_exactly_one(sec, seen, "orifice_area", "orifice_table", " (or orifice_table)",
                              err)))
        return rc;
    if (cfg_given(sec, seen, "orifice_table"))
        s->orifice_area = NAN;
    if (s->bearing_friction > 0) {
        if (!cfg_given(sec, seen, "bearing_lever"))
            return cfg_missing(sec, seen, "bearing_lever", " (bearing_friction > 0)", err);
        if (!cfg_given(sec, seen, "bearing_spacing"))
            return cfg_missing(sec, seen, "bearing_spacing", " (bearing_friction > 0)", err);
    } else {
        if (cfg_given(sec, seen, "bearing_lever"))
            return cfg_unused(sec, seen, "bearing_lever",
                              "is given but bearing_friction is 0: expected no lever", err);
        if (cfg_given(sec, seen, "bearing_spacing"))
            return cfg_unused(sec, seen, "bearing_spacing",
                              "is given but bearing_friction is 0: expected no spacing", err);
        s->bearing_lever = 0.0;
        s->bearing_spacing = 1.0;
    }
    /* config.c checks it again after overrides; here the file's line can be named */
    if (!(s->air_pressure > s->atmospheric_pressure))
        rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                              "%s:%d: [strut] air_pressure = %g Pa: expected more than "
                              "atmospheric_pressure = %g Pa (absolute pressures)",
                              seen->file, seen->line[cfg_key_index(sec, "air_pressure")],
                              s->air_pressure, s->atmospheric_pressure);
    return rc;
}

/* ---------------------------------------------------------------------------------------- */
/* [tyre_vertical]                                                                          */

static const cfg_key tyre_vertical_keys[] = {
    {"radius", CFG_DOUBLE, OFF(tyre_vertical.radius), 0, 100, CFG_REQUIRED | CFG_LO_OPEN, NULL,
     "unloaded tyre radius R_0, m", "m"},
    {"stiffness", CFG_DOUBLE, OFF(tyre_vertical.stiffness), 0, 1e12, CFG_LO_OPEN, NULL,
     "radial stiffness k_t, N/m", "N/m"},
    {"force_table", CFG_TABLE, OFF(tyre_vertical.force_table), 0, 1e10, 0, NULL,
     "radial force against deflection, pairs delta:F from 0:0, F increasing (m:N)", "m:N"},
    {"damping", CFG_DOUBLE, OFF(tyre_vertical.damping), 0, 1e10, 0, NULL,
     "radial damping c_t, N s/m", "N s/m"},
    {"damping_ratio", CFG_DOUBLE, OFF(tyre_vertical.damping_ratio), 0, 10, 0, NULL,
     "radial damping as a fraction of critical on the unsprung mass", ""},
    {"radius_factor", CFG_DOUBLE, OFF(tyre_vertical.radius_factor), 0, 1, 0, NULL,
     "rolling radius R = R_0 - radius_factor delta (default 1)", ""},
};

int cfg_force_table_rules(const shimmy_table *f, const char *where, shimmy_error *err)
{
    if (f->n < 2 || f->x[0] != 0.0 || f->y[0] != 0.0)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: expected at least two pairs, the first 0:0", where);
    for (int i = 1; i < f->n; i++)
        if (!(f->y[i] > f->y[i - 1]))
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "%s pair %d (%g:%g): expected the force to rise with "
                                    "deflection",
                                    where, i + 1, f->x[i], f->y[i]);
    return SHIMMY_OK;
}

static int tyre_vertical_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                                shimmy_error *err)
{
    shimmy_tyre_vertical *t = &cfg->tyre_vertical;
    int rc;
    if ((rc = cfg_exactly_one(sec, seen, "stiffness", "force_table", " (or force_table)", err)) ||
        (rc = cfg_exactly_one(sec, seen, "damping_ratio", "damping", " (or damping)", err)))
        return rc;
    if (cfg_given(sec, seen, "force_table")) {
        char where[4200];
        snprintf(where, sizeof where, "%s:%d: [tyre_vertical] force_table", seen->file,
                 seen->line[cfg_key_index(sec, "force_table")]);
        if ((rc = cfg_force_table_rules(&t->force_table, where, err)))
            return rc;
        t->stiffness = NAN;
    }
    if (cfg_given(sec, seen, "damping"))
        t->damping_ratio = NAN;
    cfg_default(sec, seen, "radius_factor", &t->radius_factor, 1.0);
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */

const cfg_section shimmy_cfg_landing = {"landing", SHIMMY_NEED_LANDING, OFF(has_landing),
                                        landing_keys,
                                        (int)(sizeof landing_keys / sizeof *landing_keys),
                                        landing_finish};
const cfg_section shimmy_cfg_strut = {"strut", SHIMMY_NEED_LANDING, OFF(has_strut), strut_keys,
                                      (int)(sizeof strut_keys / sizeof *strut_keys),
                                      strut_finish};
const cfg_section shimmy_cfg_tyre_vertical = {
    "tyre_vertical", SHIMMY_NEED_LANDING, OFF(has_tyre_vertical), tyre_vertical_keys,
    (int)(sizeof tyre_vertical_keys / sizeof *tyre_vertical_keys), tyre_vertical_finish};

double shimmy_landing_sprung_mass(const shimmy_config *cfg)
{
    return cfg->landing.weight == SHIMMY_WEIGHT_TAKEOFF ? cfg->landing.takeoff_mass
                                                        : cfg->landing.landing_mass;
}

double shimmy_landing_sink_speed(const shimmy_config *cfg)
{
    return cfg->landing.weight == SHIMMY_WEIGHT_TAKEOFF ? cfg->landing.takeoff_sink_speed
                                                        : cfg->landing.landing_sink_speed;
}
