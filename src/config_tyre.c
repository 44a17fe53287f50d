/* [tyre]: the classical elastic tyre of the non-holonomic shimmy models (docs/model.md §6). */
#include <math.h>
#include <stdbool.h>

#include "config_internal.h"

#define OFF(field) offsetof(shimmy_config, field)

static const char *const tyre_models[] = {"schlippe", "keldysh", NULL};
static const char *const lock_names[] = {"none", "x", "y", "xy", NULL};

static const cfg_key tyre_keys[] = {
    {"model", CFG_ENUM, OFF(tyre.model), 0, 0, 0, tyre_models, "classical tyre model", ""},
    {"cornering_stiffness", CFG_DOUBLE, OFF(tyre.cornering_stiffness), 0, 1e12,
     CFG_REQUIRED | CFG_LO_OPEN, NULL, "cornering stiffness, N/rad", "N/rad"},
    {"relaxation_length", CFG_DOUBLE, OFF(tyre.relaxation_length), 0, 100,
     CFG_REQUIRED | CFG_LO_OPEN, NULL, "relaxation length, m", "m"},
    {"aligning_stiffness", CFG_DOUBLE, OFF(tyre.aligning_stiffness), -1e12, 1e12, CFG_REQUIRED,
     NULL, "aligning stiffness, N m/rad", "N m/rad"},
    {"half_length", CFG_DOUBLE, OFF(tyre.half_length), 0, 10, CFG_REQUIRED, NULL,
     "contact half-length, m", "m"},
    {"damping", CFG_DOUBLE, OFF(tyre.damping), 0, 1e12, CFG_REQUIRED, NULL,
     "tyre lateral damping, N s/m", "N s/m"},
    {"tread_damping", CFG_DOUBLE, OFF(tyre.tread_damping), 0, 1e12, 0, NULL,
     "tread-width torsional damping kappa, M_z = -kappa omega / V, N m^2 s/rad", "N m^2 s/rad"},
    {"twist_coefficient", CFG_DOUBLE, OFF(tyre.twist_coefficient), 0, 1e6, CFG_LO_OPEN, NULL,
     "Keldysh's twist coefficient beta, 1/m (model = keldysh only)", "1/m"},
    {"locked", CFG_ENUM, OFF(tyre.locked), 0, 0, 0, lock_names,
     "gear coordinates held rigid in the stability analysis", ""},
    {"speed_min", CFG_DOUBLE, OFF(tyre.speed_min), 0, 1e4, CFG_LO_OPEN, NULL,
     "lowest speed of the stability analysis, m/s", "m/s"},
    {"speed_max", CFG_DOUBLE, OFF(tyre.speed_max), 0, 1e4, CFG_LO_OPEN, NULL,
     "highest speed of the stability analysis, m/s", "m/s"},
    {"speed_count", CFG_INT, OFF(tyre.speed_count), 2, 1e6, 0, NULL,
     "number of speeds in that range", ""},
    {"side_force_limit", CFG_DOUBLE, OFF(tyre.side_force_limit), 0, 1e12, CFG_LO_OPEN, NULL,
     "saturation F_s of the elastic side force, F_s tanh(C_F lambda / (sigma F_s)), in the "
     "nonlinear model of the bifurcation analysis (default: none, linear), N", "N"},
};

static int tyre_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                       shimmy_error *err)
{
    shimmy_tyre *t = &cfg->tyre;
    /* Documented defaults (docs/stability.md): von Schlippe, no tread damping, nothing locked,
     * 1..100 m/s in 400 steps. */
    if (!seen->line[cfg_key_index(sec, "model")])
        t->model = SHIMMY_TYRE_SCHLIPPE;
    cfg_default(sec, seen, "tread_damping", &t->tread_damping, 0);
    if (!seen->line[cfg_key_index(sec, "locked")])
        t->locked = SHIMMY_LOCK_NONE;
    int twist_line = seen->line[cfg_key_index(sec, "twist_coefficient")];
    if (t->model == SHIMMY_TYRE_KELDYSH && !twist_line)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: [tyre] missing key 'twist_coefficient' (model = keldysh): "
                                "expected a number > 0 (Keldysh's twist coefficient beta, 1/m)",
                                seen->file, seen->section_line);
    if (t->model != SHIMMY_TYRE_KELDYSH && twist_line)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: [tyre] key 'twist_coefficient' is given but model is not "
                                "'keldysh': expected no twist coefficient",
                                seen->file, twist_line);
    if (!twist_line)
        t->twist_coefficient = NAN;
    cfg_default(sec, seen, "speed_min", &t->speed_min, 1);
    cfg_default(sec, seen, "speed_max", &t->speed_max, 100);
    cfg_default(sec, seen, "side_force_limit", &t->side_force_limit, NAN);
    if (!seen->line[cfg_key_index(sec, "speed_count")])
        t->speed_count = 400;
    if (!(t->speed_max > t->speed_min))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: [tyre] speed_max = %g: expected more than speed_min = %g",
                                seen->file, seen->section_line, t->speed_max, t->speed_min);
    return SHIMMY_OK;
}

const cfg_section shimmy_cfg_tyre = {"tyre", SHIMMY_NEED_TYRE, OFF(has_tyre), tyre_keys,
                                     (int)(sizeof tyre_keys / sizeof *tyre_keys), tyre_finish};
