/* [nosegear] and [normal_form]: the models of the bifurcation analysis that are not the gear of
 * [gear] (docs/bifurcation.md). */
#include <math.h>
#include <stdbool.h>

#include "config_internal.h"

#define OFF(field) offsetof(shimmy_config, field)
#define POSITIVE(key, field, hi, what, unit)                                                   \
    {key, CFG_DOUBLE, OFF(nosegear.field), 0, hi, CFG_REQUIRED | CFG_LO_OPEN, NULL, what, unit}

static const cfg_key nosegear_keys[] = {
    POSITIVE("inertia_z", inertia_z, 1e9, "torsional inertia I_z about the strut, kg m^2",
             "kg m^2"),
    POSITIVE("inertia_x", inertia_x, 1e9, "lateral bending inertia I_x, kg m^2", "kg m^2"),
    POSITIVE("torsional_stiffness", torsional_stiffness, 1e12, "torsional stiffness k_psi, N m/rad",
             "N m/rad"),
    {"torsional_damping", CFG_DOUBLE, OFF(nosegear.torsional_damping), 0, 1e12, CFG_REQUIRED,
     NULL, "torsional damping c_psi, N m s/rad", "N m s/rad"},
    POSITIVE("lateral_stiffness", lateral_stiffness, 1e12,
             "lateral bending stiffness k_delta, N m/rad", "N m/rad"),
    {"lateral_damping", CFG_DOUBLE, OFF(nosegear.lateral_damping), 0, 1e12, CFG_REQUIRED, NULL,
     "lateral bending damping c_delta, N m s/rad", "N m s/rad"},
    {"tread_damping", CFG_DOUBLE, OFF(nosegear.tread_damping), 0, 1e12, CFG_REQUIRED, NULL,
     "tread-width damping kappa, M_z += -kappa cos(phi) psi_dot / V, N m^2/rad", "N m^2/rad"},
    {"aligning_coefficient", CFG_DOUBLE, OFF(nosegear.aligning_coefficient), 0, 100,
     CFG_REQUIRED, NULL, "aligning-torque coefficient c_M_alpha, m", "m"},
    POSITIVE("relaxation_length", relaxation_length, 100, "relaxation length sigma, m", "m"),
    {"slip_angle_limit_deg", CFG_DEGREES, OFF(nosegear.slip_angle_limit), 0, 90,
     CFG_REQUIRED | CFG_LO_OPEN, NULL, "slip angle alpha_g beyond which M_z is 0, degrees",
     "deg"},
    POSITIVE("strut_length", strut_length, 100, "strut length L_g, m", "m"),
    POSITIVE("radius", radius, 100, "wheel radius R, m", "m"),
    {"caster", CFG_DOUBLE, OFF(nosegear.caster), -100, 100, CFG_REQUIRED, NULL,
     "mechanical caster (trail) e, m", "m"},
    {"half_length", CFG_DOUBLE, OFF(nosegear.half_length), 0, 100, CFG_REQUIRED, NULL,
     "contact half-length a, m", "m"},
    {"rake_deg", CFG_DEGREES, OFF(nosegear.rake), -80, 80, CFG_REQUIRED, NULL,
     "rake angle phi of the strut, degrees", "deg"},
    {"vertical_load", CFG_DOUBLE, OFF(nosegear.vertical_load), 0, 1e9, CFG_REQUIRED, NULL,
     "vertical load F_z on the tyre, N", "N"},
    POSITIVE("speed", speed, 1e4, "forward speed V, m/s", "m/s"),
};

static int nosegear_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                           shimmy_error *err)
{
    const shimmy_nosegear *ng = &cfg->nosegear;
    /* e_eff = e cos(phi) + (R + e sin(phi)) tan(phi) is the lever of the side force */
    double e_eff = ng->caster * cos(ng->rake) + (ng->radius + ng->caster * sin(ng->rake)) *
                                                    tan(ng->rake);
    if (!isfinite(e_eff))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: [%s] caster, radius and rake_deg give no finite "
                                "effective caster: expected |rake_deg| < 80",
                                seen->file, seen->section_line, sec->name);
    return SHIMMY_OK;
}

const cfg_section shimmy_cfg_nosegear = {"nosegear", SHIMMY_NEED_NOSEGEAR, OFF(has_nosegear),
                                         nosegear_keys,
                                         (int)(sizeof nosegear_keys / sizeof *nosegear_keys),
                                         nosegear_finish};

static const cfg_key normal_form_keys[] = {
    {"mu", CFG_DOUBLE, OFF(normal_form.mu), -1e6, 1e6, CFG_REQUIRED, NULL,
     "linear growth rate mu, 1/s", "1/s"},
    {"omega", CFG_DOUBLE, OFF(normal_form.omega), 0, 1e6, CFG_LO_OPEN, NULL,
     "angular frequency omega, rad/s", "rad/s"},
    {"cubic", CFG_DOUBLE, OFF(normal_form.cubic), -1e6, 1e6, 0, NULL,
     "cubic coefficient a of r' = mu r + a r^3 + b r^5 (a < 0: supercritical)", "1/s"},
    {"quintic", CFG_DOUBLE, OFF(normal_form.quintic), -1e6, 0, 0, NULL,
     "quintic coefficient b <= 0 (bounds the cycles of a subcritical a > 0)", "1/s"},
};

static int normal_form_finish(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                              shimmy_error *err)
{
    shimmy_normal_form *nf = &cfg->normal_form;
    /* Documented defaults (docs/bifurcation.md): omega 1, a = -1, b = 0. */
    cfg_default(sec, seen, "omega", &nf->omega, 1);
    cfg_default(sec, seen, "cubic", &nf->cubic, -1);
    cfg_default(sec, seen, "quintic", &nf->quintic, 0);
    if (nf->cubic > 0 && !(nf->quintic < 0))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: [normal_form] cubic = %g > 0 with quintic = %g: expected "
                                "quintic < 0, or the cycles grow without bound",
                                seen->file, seen->section_line, nf->cubic, nf->quintic);
    return SHIMMY_OK;
}

const cfg_section shimmy_cfg_normal_form = {
    "normal_form", SHIMMY_NEED_NORMAL_FORM, OFF(has_normal_form), normal_form_keys,
    (int)(sizeof normal_form_keys / sizeof *normal_form_keys), normal_form_finish};
