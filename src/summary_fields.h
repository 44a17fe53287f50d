/* The fields of shimmy_summary that summary.json, the sweep journal and sweep.csv hold, in
 * this order (wall_seconds apart: it differs from run to run). One table for all three. */
#ifndef SHIMMY_SUMMARY_FIELDS_H
#define SHIMMY_SUMMARY_FIELDS_H

#include <stddef.h>

#include "shimmy.h"

typedef enum { SUMMARY_DOUBLE, SUMMARY_LONG } summary_kind;

static const struct {
    const char *name;
    size_t offset;
    summary_kind kind;
} summary_fields[] = {
    {"spinup_time", offsetof(shimmy_summary, spinup_time), SUMMARY_DOUBLE},
    {"max_abs_nx_g", offsetof(shimmy_summary, max_abs_nx_g), SUMMARY_DOUBLE},
    {"t_max_nx", offsetof(shimmy_summary, t_max_nx), SUMMARY_DOUBLE},
    {"max_abs_nx_after_spinup_g", offsetof(shimmy_summary, max_abs_nx_after_spinup_g),
     SUMMARY_DOUBLE},
    {"max_abs_ny_g", offsetof(shimmy_summary, max_abs_ny_g), SUMMARY_DOUBLE},
    {"t_max_ny", offsetof(shimmy_summary, t_max_ny), SUMMARY_DOUBLE},
    {"max_abs_ny_after_spinup_g", offsetof(shimmy_summary, max_abs_ny_after_spinup_g),
     SUMMARY_DOUBLE},
    {"max_abs_x", offsetof(shimmy_summary, max_abs_x), SUMMARY_DOUBLE},
    {"max_abs_y", offsetof(shimmy_summary, max_abs_y), SUMMARY_DOUBLE},
    {"max_abs_gamma", offsetof(shimmy_summary, max_abs_gamma), SUMMARY_DOUBLE},
    {"beat_period_y", offsetof(shimmy_summary, beat_period_y), SUMMARY_DOUBLE},
    {"energy_error", offsetof(shimmy_summary, energy_error), SUMMARY_DOUBLE},
#define F(name) {#name, offsetof(shimmy_summary, name), SUMMARY_DOUBLE}
    F(max_N), F(t_max_N), F(drag_at_max_N), F(spinup_drag), F(t_spinup_drag), F(N_at_spinup_drag),
    F(springback_drag), F(t_springback), F(N_at_springback), F(max_abs_Fy), F(t_max_Fy),
    F(N_at_max_Fy), F(drag_ratio), F(max_stroke), F(t_max_stroke), F(max_tyre_deflection),
    F(max_strut_force), F(strut_efficiency), F(max_n_z), F(t_max_n_z), F(t_liftoff),
#undef F
    {"liftoffs", offsetof(shimmy_summary, liftoffs), SUMMARY_LONG},
    {"bottomings", offsetof(shimmy_summary, bottomings), SUMMARY_LONG},
    {"stick_phases", offsetof(shimmy_summary, stick_phases), SUMMARY_LONG},
    {"stick_time", offsetof(shimmy_summary, stick_time), SUMMARY_DOUBLE},
    {"rhs_evaluations", offsetof(shimmy_summary, rhs_evaluations), SUMMARY_LONG},
    {"steps", offsetof(shimmy_summary, steps), SUMMARY_LONG},
    {"jacobian_evaluations", offsetof(shimmy_summary, jacobian_evaluations), SUMMARY_LONG},
    {"friction_evaluations", offsetof(shimmy_summary, friction_evaluations), SUMMARY_LONG},
};
enum { SUMMARY_NFIELDS = (int)(sizeof summary_fields / sizeof summary_fields[0]) };

/* Field i of s as a double (a count converted). */
static inline double summary_field_value(const shimmy_summary *s, int i)
{
    const char *p = (const char *)s + summary_fields[i].offset;
    return summary_fields[i].kind == SUMMARY_DOUBLE ? *(const double *)p
                                                    : (double)*(const long *)p;
}

#endif
