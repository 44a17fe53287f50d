/* The time-series columns: name, unit, meaning (frames and signs of docs/outputs.md). */
#include <stddef.h>

#include "columns.h"
#include "shimmy.h"

typedef struct {
    const char *name, *unit, *description;
} column_info;

static const column_info columns[SHIMMY_NCOL] = {
    {"t", "s", "time since touchdown"},
    {"x", "m", "longitudinal displacement of the wheel centre, + forward"},
    {"y", "m", "lateral displacement of the wheel centre, + left"},
    {"gamma", "rad", "torsion about the gear axis, + turns the wheel left"},
    {"beta_dot", "rad/s", "spin rate of the wheel, + forward rolling"},
    {"w", "m/s", "slip: forward velocity of the wheel's material point at the contact centre"},
    {"n_x", "g", "forward acceleration of the wheel centre"},
    {"n_y", "g", "lateral acceleration of the wheel centre, + left"},
    {"F_x", "N", "friction force on the wheel, aircraft x (< 0: drag)"},
    {"F_y", "N", "friction force on the wheel, aircraft y, + left"},
    {"M_z", "N m", "friction torque on the wheel about the vertical, + turning it left"},
    {"N", "N", "normal reaction on the wheel, + up"},
    {"M_y", "N m", "rolling-friction torque about the axle"},
    {"x_dot", "m/s", "rate of x"},
    {"y_dot", "m/s", "rate of y"},
    {"gamma_dot", "rad/s", "rate of gamma"},
    {"kinetic", "J", "kinetic energy of the gear and wheel"},
    {"potential", "J", "elastic energy of the gear's springs"},
    {"work_aircraft", "J", "work done by the aircraft on the gear"},
    {"friction_dissipation", "J", "heat of sliding, spin and rolling resistance"},
    {"damping_dissipation", "J", "heat in the gear's dampers"},
    {"energy_residual", "J", "energy balance residual (0 but for integration error)"},
    {"axle_drag", "N", "fore-aft load the gear carries at the axle, + forward"},
    {"axle_side", "N", "side load the gear carries at the axle, + left"},
    {"axle_torque", "N m", "torsion the gear carries about its axis"},
    {"delta", "m", "tyre deflection, > 0 in contact"},
    {"delta_dot", "m/s", "rate of delta, + axle moving down"},
    {"stroke", "m", "strut stroke, + in compression"},
    {"stroke_dot", "m/s", "rate of the stroke, + compressing"},
    {"strut_force", "N", "strut force: air, oil, stops, bearings, + pushing apart"},
    {"air_force", "N", "air spring force"},
    {"oil_force", "N", "orifice (oil) force"},
    {"stop_force", "N", "end-stop force, < 0 on the top stop"},
    {"bearing_force", "N", "bearing friction force"},
    {"n_z", "g", "sprung-mass load factor (F_s + L)/(m_s g)"},
    {"rolling_radius", "m", "rolling radius of the deflected tyre"},
    {"strut_dissipation", "J", "heat in the strut"},
    {"tyre_dissipation", "J", "heat in the tyre"},
};

const char *shimmy_column_name(int column)
{
    return column >= 0 && column < SHIMMY_NCOL ? columns[column].name : NULL;
}

const char *column_unit(int column)
{
    return column >= 0 && column < SHIMMY_NCOL ? columns[column].unit : NULL;
}

const char *column_description(int column)
{
    return column >= 0 && column < SHIMMY_NCOL ? columns[column].description : NULL;
}
