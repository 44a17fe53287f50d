/* shimmy: touchdown shimmy of main landing gears with multi-component anisotropic dry friction.
 *
 * One public header. Conventions are those of docs/model.md: SI units, forces and torques on
 * the wheel from the runway, spot frame (xi1 along the heading, xi2 to its left).
 *
 * Style: the model (a shimmy_config, a prepared shimmy_friction) is read-only while a run goes;
 * each run owns its state. Every call that can fail returns an int status (shimmy_status) and,
 * where an error sink is given, a message saying what, where and what was expected.
 */
#ifndef SHIMMY_H
#define SHIMMY_H

#include <stddef.h>
#include <stdio.h>

/* libshimmy.so is built with -fvisibility=hidden: what this header declares is its API. */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ============================================================================================
 * Version (the one place it is set: CMakeLists.txt reads the three numbers from here)
 *
 * A program built against this header but run with another libshimmy.so can catch the skew:
 *     if (shimmy_version_number() != SHIMMY_VERSION_NUMBER) { ... refuse to run ... }
 * The shared library's soname changes with SHIMMY_VERSION_MAJOR.
 * ========================================================================================== */

#define SHIMMY_VERSION_MAJOR 0
#define SHIMMY_VERSION_MINOR 2
#define SHIMMY_VERSION_PATCH 0

/* MAJOR * 10000 + MINOR * 100 + PATCH: 0.2.0 is 200. */
#define SHIMMY_VERSION_NUMBER \
    (SHIMMY_VERSION_MAJOR * 10000 + SHIMMY_VERSION_MINOR * 100 + SHIMMY_VERSION_PATCH)

#define SHIMMY_VERSION_STR_(x) #x
#define SHIMMY_VERSION_XSTR_(x) SHIMMY_VERSION_STR_(x)
/* "MAJOR.MINOR.PATCH", made from the numbers above. */
#define SHIMMY_VERSION_STRING                                                                \
    SHIMMY_VERSION_XSTR_(SHIMMY_VERSION_MAJOR)                                                 \
    "." SHIMMY_VERSION_XSTR_(SHIMMY_VERSION_MINOR) "." SHIMMY_VERSION_XSTR_(SHIMMY_VERSION_PATCH)

/* The version of the library linked at run time, "MAJOR.MINOR.PATCH". */
const char *shimmy_version(void);

/* The same as MAJOR * 10000 + MINOR * 100 + PATCH: compare with SHIMMY_VERSION_NUMBER. */
int shimmy_version_number(void);

/* ============================================================================================
 * Status and errors
 * ========================================================================================== */

typedef enum {
    SHIMMY_OK = 0,
    SHIMMY_EINVAL = 1,      /* an argument out of its domain */
    SHIMMY_ECONFIG = 2,     /* a configuration file or override is wrong */
    SHIMMY_EIO = 3,         /* a file could not be read or written */
    SHIMMY_ENOMEM = 4,      /* out of memory */
    SHIMMY_ESOLVER = 5,     /* the time integrator failed */
    SHIMMY_ELAPACK = 6,     /* an eigenvalue computation failed */
    SHIMMY_EINTERRUPTED = 7 /* stopped by a signal or a callback */
} shimmy_status;

/* Human-readable name of a status code. */
const char *shimmy_status_string(int status);

#define SHIMMY_MESSAGE_MAX 1024

/* Where a failing call leaves its message; callers may pass NULL to discard it. */
typedef struct {
    int status;
    char message[SHIMMY_MESSAGE_MAX];
} shimmy_error;

/* Set err (if not NULL) to status and a printf-formatted message; returns status. */
int shimmy_error_set(shimmy_error *err, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* ============================================================================================
 * Contact spot and dry friction (docs/model.md §2; paper eqs. 7-19)
 * ========================================================================================== */

typedef enum {
    SHIMMY_PRESSURE_UNIFORM = 0, /* sigma0 = N/(pi a b) */
    SHIMMY_PRESSURE_HERTZ = 1,   /* sigma0 ~ (1 - s^2)^(1/2) */
    SHIMMY_PRESSURE_POWER = 2    /* sigma0 ~ (1 - s^2)^p */
} shimmy_pressure;

typedef enum {
    SHIMMY_FRICTION_EXACT = 0,    /* the reference: integrals over the spot, to round-off */
    SHIMMY_FRICTION_TABLE = 1,    /* exact values tabulated on the sphere of directions */
    SHIMMY_FRICTION_PADE = 2,     /* first-order Zhuravlev-Kireenkov laws, extended */
    SHIMMY_FRICTION_ELLIPSOID = 3 /* ellipsoidal limit surface, as multibody engines use */
} shimmy_friction_method;

/* The spot at one instant: shape, pressure profile, friction tensor and load. */
typedef struct {
    double a, b;              /* semi-axes along the heading and across it, m */
    shimmy_pressure pressure; /* pressure profile sigma0 */
    double exponent;          /* p of sigma0 ~ (1-s^2)^p: 0 uniform, 0.5 Hertz, any p >= 0 power */
    double f1, f2;            /* principal values of the friction tensor (eq. 12) */
    double h;                 /* rolling-friction coefficient, 1/m: sigma = sigma0 (1 + h xi1) (eq. 13) */
    double N;                 /* normal load, N */
    double delta;             /* regularisation speed for v -> 0, m/s (0: none) */
} shimmy_spot;

/* Resultants on the wheel in the spot frame. */
typedef struct {
    double F1, F2; /* friction force, N */
    double Mz;     /* friction torque about the vertical through the spot centre, N m */
    double N;      /* normal reaction (eq. 14), N */
    double My;     /* rolling-friction torque (eq. 15), N m */
} shimmy_contact_load;

/* A friction law prepared for one pressure profile and a range of aspect ratios b/a
 * (tables, moments). Read-only once made: evaluations from many threads are safe. */
typedef struct shimmy_friction shimmy_friction;

/* Name of a method ("exact", "table", "pade", "ellipsoid"); NULL for an unknown code. */
const char *shimmy_friction_method_name(shimmy_friction_method method);

/* Parse a method name; returns SHIMMY_EINVAL for an unknown name. */
int shimmy_friction_method_parse(const char *name, shimmy_friction_method *method);

/* Check a spot against docs/model.md's domain (a, b > 0, f > 0, |h| a <= 1, N >= 0, p >= 0, delta >= 0). */
int shimmy_spot_check(const shimmy_spot *spot, shimmy_error *err);

/* Prepare `method` for spots shaped like `spot`, with b/a anywhere in [aspect_min, aspect_max]. */
int shimmy_friction_make(shimmy_friction_method method, const shimmy_spot *spot, double aspect_min,
                         double aspect_max, shimmy_friction **out, shimmy_error *err);

/* Free a prepared friction law (NULL is allowed). */
void shimmy_friction_delete(shimmy_friction *friction);

/* Method a prepared law was made for. */
shimmy_friction_method shimmy_friction_get_method(const shimmy_friction *friction);

/* Resultants for spot kinematics (v1, v2) of the contact centre and spin omega, spot frame. */
void shimmy_friction_eval(const shimmy_friction *friction, const shimmy_spot *spot, double v1,
                          double v2, double omega, shimmy_contact_load *out);

/* Resultants of n kinematics at once: row i is (v1[i s0], v2[i s1], omega[i s2]) with the
 * strides s = stride[0..2] counted in doubles (0 repeats one value); out[i] gets its resultants,
 * equal to the bit to shimmy_friction_eval's. The spot is checked against the law (its pressure
 * exponent, for the table its b/a in the prepared range) and every row must be finite:
 * SHIMMY_EINVAL names the first row that is not (out is filled up to it). */
int shimmy_friction_eval_array(const shimmy_friction *friction, const shimmy_spot *spot, size_t n,
                               const double *v1, const double *v2, const double *omega,
                               const ptrdiff_t stride[3], shimmy_contact_load *out,
                               shimmy_error *err);

/* Where a wrench stands against the spot's limit surface W, the set of wrenches it carries
 * while it sticks (docs/contact.md): rho <= 1 inside W, 1 on its boundary; (v1, v2, omega),
 * with v1^2 + v2^2 + (a omega)^2 = 1, is the slip whose unregularised resultants are the
 * wrench divided by rho: the direction a slip starts in when the wrench reaches the boundary. */
typedef struct {
    double rho;
    double v1, v2, omega;
    int iterations; /* Newton iterations of the inverse map */
} shimmy_limit;

/* The gauge of wrench (F1, F2, Mz) for a loaded spot (N > 0, checked against the law as by
 * shimmy_friction_eval_array; delta is ignored) and the slip direction on its ray;
 * SHIMMY_ESOLVER if the inverse map did not converge. */
int shimmy_friction_limit(const shimmy_friction *friction, const shimmy_spot *spot, double F1,
                          double F2, double Mz, shimmy_limit *out, shimmy_error *err);

/* One-shot exact resultants (no preparation kept); for tests and tools. */
int shimmy_contact_exact(const shimmy_spot *spot, double v1, double v2, double omega,
                         shimmy_contact_load *out, shimmy_error *err);

/* Kinematics of a spot, row by row: v[3 i .. 3 i + 2] = (v1, v2, omega) of row i. */
typedef struct {
    size_t n, capacity;
    double *v;
} shimmy_kinematics;

/* Read CSV with the header "v1,v2,omega" and rows of three finite numbers (blank lines
 * skipped); errors name `name` and the line. Fills k (free with shimmy_kinematics_free). */
int shimmy_kinematics_read(FILE *in, const char *name, shimmy_kinematics *k, shimmy_error *err);

/* Free the rows of k (the struct itself is the caller's). */
void shimmy_kinematics_free(shimmy_kinematics *k);

/* Write "v1,v2,omega,F1,F2,Mz,N,My" and a row of resultants for each row of k (numbers read
 * back to the bit). */
int shimmy_write_resultants_csv(FILE *out, const shimmy_friction *law, const shimmy_spot *spot,
                                const shimmy_kinematics *k, shimmy_error *err);

/* dir/curves.csv, dir/curves.png and dir/curves_error.png: F1/(f1 N), F2/(f2 N) and
 * Mz/(f N a) of every method against a omega / u for sliding along the heading (no
 * regularisation), and each fast method's error against the exact one. */
int shimmy_write_contact_curves(const char *dir, const shimmy_spot *spot, shimmy_error *err);

/* ============================================================================================
 * Configuration (INI files, read with inih)
 * ========================================================================================== */

#define SHIMMY_TABLE_MAX 64

/* A piecewise-linear table y(x), x strictly increasing; n == 0 means "not given". */
typedef struct {
    int n;
    double x[SHIMMY_TABLE_MAX];
    double y[SHIMMY_TABLE_MAX];
} shimmy_table;

/* Value of a table at x, held constant outside its range. */
double shimmy_table_eval(const shimmy_table *table, double x);

typedef enum {
    SHIMMY_LOAD_CONSTANT = 0, /* N = normal_load (the paper) */
    SHIMMY_LOAD_RAMP = 1,     /* N goes linearly from load_initial to normal_load over load_rise_time */
    SHIMMY_LOAD_TABLE = 2,    /* N(t) from load_table */
    SHIMMY_LOAD_LANDING = 3   /* N(t) from the tyre of the landing impact ([landing], [strut],
                                 [tyre_vertical]; docs/landing.md) */
} shimmy_load_kind;

/* How the law treats sticking, where it is set-valued (docs/model.md §2, "Sticking"). */
typedef enum {
    SHIMMY_STICK_REGULARISED = 0, /* |v| -> sqrt(|v|^2 + delta^2): one smooth ODE throughout */
    SHIMMY_STICK_SETVALUED = 1    /* slip with the law itself; stick as a constraint whose
                                     wrench stays inside the limit surface (shimmy_friction_limit) */
} shimmy_stick;

/* Name of a treatment ("regularised", "setvalued"); NULL for an unknown code. */
const char *shimmy_stick_name(shimmy_stick stick);

/* [contact]: the spot, its friction, the normal load and how they vary. */
typedef struct {
    shimmy_spot spot;               /* values at the nominal load (and constants) */
    shimmy_friction_method method;  /* friction method of simulations; default table */
    shimmy_stick stick;             /* treatment of sticking; default regularised */
    shimmy_load_kind load;          /* how N varies with time */
    double load_initial;            /* N at t = 0 for the ramp */
    double load_rise_time;          /* s, for the ramp */
    shimmy_table load_table;        /* N(t), for SHIMMY_LOAD_TABLE */
    shimmy_table a_of_N, b_of_N;    /* semi-axes against load (n == 0: constant) */
    shimmy_table f1_of_N, f2_of_N;  /* friction coefficients against load (n == 0: constant) */
} shimmy_contact_config;

/* [gear]: docs/model.md §3. Damping is stored as coefficients whatever the file gave. */
typedef struct {
    double m;                 /* wheel mass, kg */
    double Jx0, Jy0, Jz0, Jx0z0; /* wheel inertias, kg m^2 (Jy0: spin axis) */
    double l;                 /* lever of lateral bending, m */
    double alpha;             /* inclination of the gear axis, rad (file: degrees, key alpha_deg) */
    double tv;                /* lateral offset of the wheel along the axle, m */
    double e;                 /* trail of the contact centre, m, positive forward */
    double R;                 /* rolling radius, m */
    double cx, cy, cg;        /* stiffnesses N/m, N/m, N m/rad */
    double kdx, kdy, kdg;     /* viscous damping N s/m, N s/m, N m s/rad */
    double zeta_x, zeta_y, zeta_g; /* damping as fractions of critical, NaN if given as kd */
} shimmy_gear;

/* [run]: the touchdown run. */
typedef struct {
    double V;                 /* aircraft speed, m/s */
    double t_end;             /* s */
    double rtol, atol;        /* CVODE tolerances */
    double output_step;       /* s between output rows */
    double x0, y0, gamma0;    /* initial disturbances, m, m, rad */
    double xdot0, ydot0, gammadot0; /* their rates */
    double max_step;          /* s, 0: CVODE chooses */
    double spinup_slip;       /* slip w at which spin-up counts as ended, m/s; NaN: the
                                 treatment's (max(delta, 1e-3 V) regularised, 0 setvalued) */
} shimmy_run;

typedef enum {
    SHIMMY_TYRE_SCHLIPPE = 0, /* first-order relaxation (straight tangent) */
    SHIMMY_TYRE_KELDYSH = 1   /* Keldysh: lateral deflection and twist */
} shimmy_tyre_model;

/* Gear coordinates held rigid in the linear stability analysis (Somieski's caster: xy). */
typedef enum {
    SHIMMY_LOCK_NONE = 0,
    SHIMMY_LOCK_X = 1,
    SHIMMY_LOCK_Y = 2,
    SHIMMY_LOCK_XY = 3 /* bit set: 1 locks x, 2 locks y */
} shimmy_lock;

/* [tyre]: the classical elastic tyre of the non-holonomic models (docs/model.md §6).
 * Signs (docs/stability.md): F_y = C_F lambda / sigma (+ damping lambda_dot) on the wheel,
 * M_z = -C_M lambda / sigma (schlippe) or C_M phi (keldysh), C_M > 0 aligning. */
typedef struct {
    shimmy_tyre_model model;
    double cornering_stiffness;  /* C_F, N/rad */
    double relaxation_length;    /* sigma, m */
    double aligning_stiffness;   /* C_M, N m/rad, > 0 turns the wheel into its velocity */
    double half_length;          /* contact half-length a, m: schlippe's leading edge */
    double damping;              /* tyre lateral damping, N s/m: F_y += damping * lambda_dot */
    double tread_damping;        /* kappa, N m^2 s/rad: M_z += -kappa omega / V (tread width) */
    double twist_coefficient;    /* Keldysh's beta, 1/m (NaN: not given; keldysh only) */
    shimmy_lock locked;          /* gear coordinates held rigid in the analysis */
    double speed_min, speed_max; /* speed range of the stability analysis, m/s */
    int speed_count;             /* points in that range */
    double side_force_limit;     /* F_s, N: the elastic side force saturates as F_s tanh(C_F
                                    lambda / (sigma F_s)) in the nonlinear model (bifurcation);
                                    NaN: none, linear */
} shimmy_tyre;

/* [nosegear]: the nose-gear benchmark of nonlinear shimmy (docs/bifurcation.md; Thota,
 * Krauskopf and Lowenberg 2009): torsion psi, lateral bending delta, tyre deflection lambda. */
typedef struct {
    double inertia_z;            /* I_z, torsional inertia about the strut, kg m^2 */
    double inertia_x;            /* I_x, lateral bending inertia, kg m^2 */
    double torsional_stiffness;  /* k_psi, N m/rad */
    double torsional_damping;    /* c_psi, N m s/rad */
    double lateral_stiffness;    /* k_delta, N m/rad */
    double lateral_damping;      /* c_delta, N m s/rad */
    double tread_damping;        /* kappa, N m^2/rad: M_z += -kappa cos(phi) psi_dot / V */
    double aligning_coefficient; /* c_M_alpha of the aligning torque, m */
    double relaxation_length;    /* sigma, m */
    double slip_angle_limit;     /* alpha_g, rad (given in degrees): M_z is 0 beyond it */
    double strut_length;         /* L_g, m */
    double radius;               /* R, m */
    double caster;               /* e, m */
    double half_length;          /* a, contact half-length, m */
    double rake;                 /* phi, rad (given in degrees) */
    double vertical_load;        /* F_z, N */
    double speed;                /* V, m/s */
} shimmy_nosegear;

/* [normal_form]: the Hopf normal form r' = mu r + a r^3 + b r^5, theta' = omega, a textbook
 * case with closed forms (docs/bifurcation.md). */
typedef struct {
    double mu, omega, cubic, quintic;
} shimmy_normal_form;

/* Which CS 25.473 condition a landing run takes: its sprung mass and sink speed. */
typedef enum {
    SHIMMY_WEIGHT_LANDING = 0, /* design landing weight at landing_sink_speed (3.05 m/s) */
    SHIMMY_WEIGHT_TAKEOFF = 1  /* design take-off weight at takeoff_sink_speed (1.83 m/s) */
} shimmy_landing_weight;

/* [landing]: the aircraft above this wheel at touchdown (docs/landing.md). */
typedef struct {
    shimmy_landing_weight weight;
    double landing_mass;        /* sprung mass m_s at design landing weight (this wheel's share), kg */
    double landing_sink_speed;  /* m/s */
    double takeoff_mass;        /* sprung mass at design take-off weight, kg (NaN: not given) */
    double takeoff_sink_speed;  /* m/s */
    double lift_ratio;          /* lift L = lift_ratio (m_s + m_u) g on the sprung mass */
} shimmy_landing;

/* [strut]: the oleo-pneumatic shock absorber (docs/landing.md). Stroke s >= 0 in compression. */
typedef struct {
    int locked;                 /* 1: rigid at s = 0 (tests, rigid gears) */
    double stroke_max;          /* s_max, m */
    double air_area;            /* A_a, m^2 */
    double air_pressure;        /* p_a0, absolute at full extension, Pa */
    double air_volume;          /* V_a0 at full extension, m^3 */
    double polytropic_exponent; /* n */
    double atmospheric_pressure; /* p_atm, Pa */
    double oil_density;         /* rho, kg/m^3 */
    double hydraulic_area;      /* A_h, m^2 */
    double orifice_area;        /* A_n of compression, m^2 (NaN with a metering pin table) */
    shimmy_table orifice_table; /* A_n against stroke (metering pin), s:A_n */
    double recoil_orifice_area; /* A_n,r of extension, m^2 */
    double discharge_coefficient; /* C_d */
    double stop_stiffness;      /* end stops, N/m */
    double stop_damping_ratio;  /* end stops' damping, fraction of critical on the unsprung mass */
    double bearing_friction;    /* mu_b of the sliding bearings (0: none) */
    double bearing_lever;       /* axle to lower bearing at full extension, m */
    double bearing_spacing;     /* lower to upper bearing at full extension, m */
} shimmy_strut;

/* [tyre_vertical]: the tyre's radial force and rolling radius (docs/landing.md). */
typedef struct {
    double radius;              /* unloaded radius R_0, m */
    double stiffness;           /* k_t, N/m (NaN with a force table) */
    shimmy_table force_table;   /* F_t against deflection, m:N, from 0:0 */
    double damping;             /* c_t, N s/m */
    double damping_ratio;       /* c_t as a fraction of critical on the unsprung mass (NaN if
                                   damping given) */
    double radius_factor;       /* rolling radius R = R_0 - radius_factor delta */
} shimmy_tyre_vertical;

/* A whole configuration: what one file describes. Plain data, freely copied. */
typedef struct {
    shimmy_contact_config contact;
    shimmy_gear gear;
    shimmy_run run;
    shimmy_tyre tyre;
    shimmy_landing landing;
    shimmy_strut strut;
    shimmy_tyre_vertical tyre_vertical;
    shimmy_nosegear nosegear;
    shimmy_normal_form normal_form;
    int has_contact, has_gear, has_run, has_tyre; /* which sections the file had */
    int has_landing, has_strut, has_tyre_vertical;
    int has_nosegear, has_normal_form;
    char source[512];                /* the file it came from, for messages */
} shimmy_config;

/* What a caller requires of a file: a bit set of sections. */
enum {
    SHIMMY_NEED_CONTACT = 1,
    SHIMMY_NEED_GEAR = 2,
    SHIMMY_NEED_RUN = 4,
    SHIMMY_NEED_TYRE = 8,
    SHIMMY_NEED_LANDING = 16, /* [landing], [strut] and [tyre_vertical] */
    SHIMMY_NEED_NOSEGEAR = 32,
    SHIMMY_NEED_NORMAL_FORM = 64
};

/* Sprung mass and sink speed of a landing configuration's CS 25.473 condition. */
double shimmy_landing_sprung_mass(const shimmy_config *cfg);
double shimmy_landing_sink_speed(const shimmy_config *cfg);

/* Read an INI file into cfg, checking every key; `need` lists the sections that must be there. */
int shimmy_config_load(const char *path, int need, shimmy_config *cfg, shimmy_error *err);

/* Same, from text in memory; `name` stands for the file in messages. */
int shimmy_config_load_string(const char *text, const char *name, int need, shimmy_config *cfg,
                              shimmy_error *err);

/* The reference gear RG-1 (examples/rg1.ini, compiled in). */
int shimmy_config_rg1(shimmy_config *cfg, shimmy_error *err);

/* The text of examples/rg1.ini as compiled in. */
const char *shimmy_config_rg1_text(void);

/* Override one key, "section.key=value", with the file's validation. */
int shimmy_config_set(shimmy_config *cfg, const char *assignment, shimmy_error *err);

/* Apply n overrides as one batch: each value checked as it comes, the rules across keys
 * (a ramp needs its rise time, ...) and shimmy_config_check once at the end, so their order
 * does not matter. cfg is unchanged on error. */
int shimmy_config_set_all(shimmy_config *cfg, const char *const *assignments, int n,
                          shimmy_error *err);

/* Write the schema (every section and key, what it expects, defaults) as Markdown tables. */
void shimmy_config_describe(FILE *out);

/* Check cross-key consistency (mass matrix positive definite, tables, ranges) after overrides. */
int shimmy_config_check(const shimmy_config *cfg, int need, shimmy_error *err);

/* ============================================================================================
 * Parameter registry: every configuration key by name ("section.key"), one table for the
 * files, `shimmy keys`, summary.json, the bindings and the FMU's variables
 * ========================================================================================== */

typedef enum {
    SHIMMY_PARAM_REAL = 0,    /* a number */
    SHIMMY_PARAM_DEGREES = 1, /* a number of degrees (stored in radians in shimmy_config) */
    SHIMMY_PARAM_INTEGER = 2, /* a whole number */
    SHIMMY_PARAM_CHOICE = 3,  /* one of `choices` */
    SHIMMY_PARAM_TABLE = 4    /* pairs "x:y, x:y, ..." with x increasing */
} shimmy_param_type;

/* One key of the schema. */
typedef struct {
    const char *name;           /* "section.key" */
    const char *section, *key;
    shimmy_param_type type;
    const char *unit;           /* unit of the value as files write it ("" for none; tables "x:y") */
    const char *description;    /* what the key is (the text of messages and docs/config.md) */
    double min, max;            /* range of the value (of y for tables) */
    int min_excluded, max_excluded;
    int required;               /* must be given in its section (other rules: docs/config.md) */
    const char *const *choices; /* SHIMMY_PARAM_CHOICE: NULL-terminated names */
} shimmy_param;

/* Number of keys. */
int shimmy_param_count(void);

/* Key `index` (0 .. count-1), NULL out of range. */
const shimmy_param *shimmy_param_at(int index);

/* Index of "section.key", -1 if there is no such key. */
int shimmy_param_find(const char *name);

/* The value of a key as a file would write it ("" for a table not given or a NaN). */
int shimmy_config_get(const shimmy_config *cfg, const char *name, char *buf, size_t size,
                      shimmy_error *err);

/* The value of a number key (degrees in degrees, a choice as its index); tables refused. */
int shimmy_config_get_number(const shimmy_config *cfg, const char *name, double *value,
                             shimmy_error *err);

/* Set a number key (degrees in degrees, a choice by its index) with the checks of
 * shimmy_config_set; tables refused. */
int shimmy_config_set_number(shimmy_config *cfg, const char *name, double value,
                             shimmy_error *err);

/* A hash of every key's value: equal for equal configurations. */
unsigned long long shimmy_config_fingerprint(const shimmy_config *cfg);

/* ============================================================================================
 * Gear model (docs/model.md §3; paper eqs. 1-6, 9)
 * ========================================================================================== */

/* State vector layout: q = (x, y, gamma, beta), then qdot; a landing model adds the tyre
 * deflection delta, the stroke s and their rates (SHIMMY_NSTATE_LANDING values). */
enum { SHIMMY_NQ = 4, SHIMMY_NSTATE = 8, SHIMMY_NSTATE_LANDING = 12 };
enum { SHIMMY_X = 0, SHIMMY_Y = 1, SHIMMY_GAMMA = 2, SHIMMY_BETA = 3 };
enum { SHIMMY_DELTA = 8, SHIMMY_STROKE = 9, SHIMMY_DELTA_DOT = 10, SHIMMY_STROKE_DOT = 11 };

/* ============================================================================================
 * Spot and load laws (docs/model.md §3): N(t), and a, b, f1, f2 against N
 * ========================================================================================== */

/* Spot at time t for a configuration: load, semi-axes and friction from the tables. */
void shimmy_spot_at(const shimmy_contact_config *contact, double t, shimmy_spot *spot);

/* ============================================================================================
 * Touchdown simulation (CVODE)
 * ========================================================================================== */

/* Scalar results of one touchdown: what summary.json holds. NaN where undefined. */
typedef struct {
    double spinup_time;                 /* first time slip w falls to max(delta, 1e-3 V), s
                                           (docs/model.md; NaN: not within t_end) */
    double max_abs_nx_g, t_max_nx, max_abs_nx_after_spinup_g;
    double max_abs_ny_g, t_max_ny, max_abs_ny_after_spinup_g;
    double max_abs_x, max_abs_y, max_abs_gamma;
    double beat_period_y;               /* slow envelope period of y, s (NaN: none) */
    double energy_error;                /* max |energy balance residual| / energy scale */
    /* loads at the axle (docs/landing.md): the vertical load N, and the drag and side loads the
     * gear carries there (its elastic and damping forces, axle_drag and axle_side) */
    double max_N, t_max_N, drag_at_max_N; /* largest vertical load, N, its time, the axle drag then */
    double spinup_drag, t_spinup_drag, N_at_spinup_drag; /* largest rearward drag before spin-up */
    double springback_drag, t_springback, N_at_springback; /* largest forward drag after it */
    double max_abs_Fy, t_max_Fy, N_at_max_Fy; /* largest side load at the axle */
    double drag_ratio;                  /* max(spin-up drag, spring-back) / max_N (25.479: 0.25) */
    /* the landing model only (NaN, counts 0, with a given load) */
    double max_stroke, t_max_stroke, max_tyre_deflection, max_strut_force;
    double strut_efficiency;            /* integral of F_s ds to the largest stroke / (max F_s max s) */
    double max_n_z, t_max_n_z;          /* sprung-mass load factor (F_s + L) / (m_s g) */
    double t_liftoff;                   /* first time the tyre left the runway, s */
    long liftoffs, bottomings;          /* times the tyre left the runway, the strut hit s_max */
    long stick_phases;                  /* stick = setvalued: stick phases begun (0 otherwise) */
    double stick_time;                  /* their total time, s */
    long rhs_evaluations, steps;
    long jacobian_evaluations;          /* Jacobians built (analytic or by CVODE) */
    long friction_evaluations;          /* calls of shimmy_friction_eval, all purposes */
    double wall_seconds;
} shimmy_summary;

/* Columns of the time series, in this order. */
enum {
    SHIMMY_COL_T = 0, SHIMMY_COL_X, SHIMMY_COL_Y, SHIMMY_COL_GAMMA, SHIMMY_COL_BETA_DOT,
    SHIMMY_COL_W, SHIMMY_COL_NX, SHIMMY_COL_NY, SHIMMY_COL_FX, SHIMMY_COL_FY, SHIMMY_COL_MZ,
    SHIMMY_COL_N, SHIMMY_COL_MY, SHIMMY_COL_XDOT, SHIMMY_COL_YDOT, SHIMMY_COL_GAMMA_DOT,
    SHIMMY_COL_KINETIC, SHIMMY_COL_POTENTIAL, SHIMMY_COL_WORK_AIRCRAFT,
    SHIMMY_COL_FRICTION_DISSIPATION, SHIMMY_COL_DAMPING_DISSIPATION, SHIMMY_COL_ENERGY_RESIDUAL,
    SHIMMY_COL_AXLE_DRAG, SHIMMY_COL_AXLE_SIDE, SHIMMY_COL_AXLE_TORQUE, /* loads the gear carries */
    SHIMMY_NCOL_GEAR, /* the columns of every run; a landing run adds those below */
    SHIMMY_COL_DELTA = SHIMMY_NCOL_GEAR, SHIMMY_COL_DELTA_DOT, SHIMMY_COL_STROKE,
    SHIMMY_COL_STROKE_DOT, SHIMMY_COL_STRUT_FORCE, SHIMMY_COL_AIR_FORCE, SHIMMY_COL_OIL_FORCE,
    SHIMMY_COL_STOP_FORCE, SHIMMY_COL_BEARING_FORCE, SHIMMY_COL_NZ, SHIMMY_COL_ROLLING_RADIUS,
    SHIMMY_COL_STRUT_DISSIPATION, SHIMMY_COL_TYRE_DISSIPATION,
    SHIMMY_NCOL
};

/* Name of a time-series column (CSV header). */
const char *shimmy_column_name(int column);

/* Rows of a time series, row-major, `columns` doubles a row (SHIMMY_NCOL_GEAR, or SHIMMY_NCOL
 * for a landing run: the first `columns` of shimmy_column_name). */
typedef struct {
    size_t rows, capacity;
    int columns;
    double *data;
} shimmy_timeseries;

/* Free the rows of a time series (the struct itself is the caller's). */
void shimmy_timeseries_free(shimmy_timeseries *ts);

/* Called now and then during a run with the time reached; return non-zero to stop the run. */
typedef int (*shimmy_progress_fn)(void *user, double t, double t_end);

/* Options of one run that are not part of the model. */
typedef struct {
    shimmy_timeseries *series;   /* rows of the run, replacing any it held (NULL: summary only) */
    shimmy_progress_fn progress; /* NULL: none */
    void *progress_user;
} shimmy_sim_options;

/* Prepare the friction law a run of cfg needs (cfg's method, the aspects its loads reach);
 * free with shimmy_friction_delete. Share it among runs of the same spot shape. */
int shimmy_simulate_friction(const shimmy_config *cfg, shimmy_friction **out, shimmy_error *err);

/* ============================================================================================
 * The model and the simulation: a steppable touchdown (docs/simulation.md)
 *
 * A model is read-only once made: the configuration, the gear's constants and the prepared
 * friction law. Any number of simulations (threads) share one model; each simulation owns
 * all that changes: time, q, q_dot, integrator memory, the spin-up flag, inputs, counters.
 * ========================================================================================== */

typedef struct shimmy_model shimmy_model;
typedef struct shimmy_sim shimmy_sim;

/* Make a model of cfg (checked; its friction law prepared for every load an input may set,
 * where shimmy_simulate prepares it for the loads of its run: with a(N), b(N) tables the two
 * differ within the table law's accuracy). */
int shimmy_model_make(const shimmy_config *cfg, shimmy_model **out, shimmy_error *err);

/* The same with a law from shimmy_simulate_friction, borrowed: it must outlive the model. */
int shimmy_model_make_with_friction(const shimmy_config *cfg, const shimmy_friction *friction,
                                    shimmy_model **out, shimmy_error *err);

/* Free a model (NULL is allowed); free its simulations first. */
void shimmy_model_delete(shimmy_model *model);

/* The configuration a model was made of. */
const shimmy_config *shimmy_model_config(const shimmy_model *model);

/* Make a simulation of a model, at its touchdown state (shimmy_sim_reset). */
int shimmy_sim_make(const shimmy_model *model, shimmy_sim **out, shimmy_error *err);

/* Free a simulation (NULL is allowed). */
void shimmy_sim_delete(shimmy_sim *sim);

/* Back to the touchdown state of the model's [run]: t = 0, the wheel not turning, the given
 * disturbances, the model's speed and load law; counters and energies at zero. */
int shimmy_sim_reset(shimmy_sim *sim, shimmy_error *err);

/* Back to a given state at time t: state = (x, y, gamma, beta, x_dot, y_dot, gamma_dot,
 * beta_dot) and for a landing model (delta, s, delta_dot, s_dot) (shimmy_sim_state_count
 * values); inputs back to the model's; spun up if the slip is already at the spin-up
 * threshold. */
int shimmy_sim_reset_state(shimmy_sim *sim, double t, const double *state, shimmy_error *err);

/* Called at each sample of shimmy_sim_advance with the simulation at that time; return
 * non-zero to stop (the advance then returns SHIMMY_EINTERRUPTED). */
typedef int (*shimmy_sample_fn)(void *user, shimmy_sim *sim);

/* Samples of an advance: at every multiple of step in (t, t_stop), and at t_stop. */
typedef struct {
    double step;             /* s, > 0 */
    shimmy_sample_fn sample; /* NULL: none */
    void *user;
} shimmy_sampling;

/* Integrate to t_stop (>= the current time; the integrator stops exactly there). sampling
 * may be NULL. Samples are interpolated; the trajectory does not depend on them but through
 * CVODE's first step after a (re)start, which it sizes from the first output time. */
int shimmy_sim_advance(shimmy_sim *sim, double t_stop, const shimmy_sampling *sampling,
                       shimmy_error *err);

/* Take one internal step of the integrator, not past t_limit. */
int shimmy_sim_step(shimmy_sim *sim, double t_limit, shimmy_error *err);

/* Current time, s. */
double shimmy_sim_time(const shimmy_sim *sim);

/* Current state (shimmy_sim_state_count values, the order of shimmy_sim_reset_state). */
void shimmy_sim_state(const shimmy_sim *sim, double *state);

/* Values of the state: SHIMMY_NSTATE, or SHIMMY_NSTATE_LANDING for a landing model. */
int shimmy_sim_state_count(const shimmy_sim *sim);

/* Time-series columns of the model: SHIMMY_NCOL_GEAR, or SHIMMY_NCOL for a landing model. */
int shimmy_sim_column_count(const shimmy_sim *sim);

/* Every time-series column at the current time (shimmy_sim_column_count values in the order of
 * shimmy_column_name; a buffer of SHIMMY_NCOL always suffices). */
int shimmy_sim_outputs(shimmy_sim *sim, double *row, shimmy_error *err);

/* One output by its column name ("n_y", "F_x", ...; a landing column of a given-load model is
 * refused). */
int shimmy_sim_output(shimmy_sim *sim, const char *name, double *value, shimmy_error *err);

/* Index of a column name, -1 if there is none. */
int shimmy_column_index(const char *name);

/* When the wheel spun up (the slip reached the threshold of docs/model.md §3), NaN if not yet. */
double shimmy_sim_spinup_time(const shimmy_sim *sim);

/* Inputs that may change between steps; a change holds from the current time on and the
 * integrator starts afresh there (at the next advance, step or sample). */
typedef enum {
    SHIMMY_INPUT_SPEED = 0,       /* aircraft speed V, m/s, > 0 */
    SHIMMY_INPUT_NORMAL_LOAD = 1, /* normal load N, N, >= 0; NaN: the model's load law again
                                     (refused by a landing model: its tyre makes N) */
    SHIMMY_INPUT_ATTACHMENT_Z = 2, /* landing model: height of the gear's attachment above its
                                      height at touchdown, m, + up (docs/fmu.md) */
    SHIMMY_INPUT_ATTACHMENT_VZ = 3 /* its vertical velocity, m/s, + up (-v_sink at touchdown) */
} shimmy_input;

/* Set an input from the current time on. Setting the attachment's height or velocity hands
 * the sprung mass to the caller's airframe (shimmy_sim_set_attachment). */
int shimmy_sim_set_input(shimmy_sim *sim, shimmy_input input, double value, shimmy_error *err);

/* The value an input has now (the load law's value at the current time if not set; the
 * attachment's height and velocity from the state, NaN for a given-load model). */
double shimmy_sim_input(const shimmy_sim *sim, shimmy_input input);

/* Drive the landing model's attachment from now on: height z (m, + up, 0 at touchdown) and
 * velocity vz (m/s), held at that velocity until the next input; the stroke follows and the
 * strut force acts on the caller's airframe. NaN, NaN: the model's own sprung mass again. */
int shimmy_sim_set_attachment(shimmy_sim *sim, double z, double vz, shimmy_error *err);

/* 1 while the caller drives the attachment. */
int shimmy_sim_driven(const shimmy_sim *sim);

/* Integrate on towards t_bound (INFINITY: no bound) and show the state at t (now <= t <=
 * t_bound), interpolated: the integrator may run past t. Calls with the same bound take the
 * steps of one shimmy_sim_advance to it and show its samples at the same times, so that a
 * co-simulation's communication points leave the trajectory alone. An advance or a step after
 * a sample starts the integrator afresh at the sample. */
int shimmy_sim_sample_at(shimmy_sim *sim, double t, double t_bound, shimmy_error *err);

/* Times the tyre left the runway, the strut reached s_max (landing model; 0 otherwise). */
long shimmy_sim_liftoffs(const shimmy_sim *sim);

/* With stick = setvalued: 1 while the spot sticks, else 0; the stick phases begun so far and
 * their total time, s (0 with the regularised law). */
int shimmy_sim_sticks(const shimmy_sim *sim);
long shimmy_sim_stick_phases(const shimmy_sim *sim);
double shimmy_sim_stick_time(const shimmy_sim *sim);
long shimmy_sim_bottomings(const shimmy_sim *sim);

/* Work counters since the last reset. */
typedef struct {
    long steps, rhs_evaluations, jacobian_evaluations, friction_evaluations;
} shimmy_sim_counters;

/* Read the counters. */
void shimmy_sim_get_counters(const shimmy_sim *sim, shimmy_sim_counters *out);

/* Bytes shimmy_sim_save writes for the simulation as it is now. */
size_t shimmy_sim_state_size(const shimmy_sim *sim);

/* Save the complete state into buf (size >= shimmy_sim_state_size); *written gets the size. */
int shimmy_sim_save(const shimmy_sim *sim, void *buf, size_t size, size_t *written,
                    shimmy_error *err);

/* Restore a saved state into a simulation of the same model (or of an equal configuration):
 * advancing from it is bit-identical to advancing the saved simulation. Costs as much as the
 * integration since the last restart (reset or input change) that it replays. */
int shimmy_sim_restore(shimmy_sim *sim, const void *buf, size_t size, shimmy_error *err);

/* ============================================================================================
 * The equations for an outside integrator (Model Exchange; docs/simulation.md)
 *
 * The simulation's view (t, x) is set by the caller; rates, outputs and event indicators are
 * those of the view. x: x, y, gamma, beta, their rates (beta_dot physical), the work of the
 * aircraft, friction and damping dissipation, and for a landing model delta, stroke,
 * delta_dot, stroke_dot, strut and tyre dissipation, less the stroke and its rate while the
 * attachment is driven. An advance after a view starts the integrator afresh there. The view
 * needs the smooth law: with stick = setvalued set_view, rates and the event calls answer
 * SHIMMY_EINVAL.
 * ========================================================================================== */

/* Entries of x (11, 17, or 15 with the attachment driven). */
int shimmy_sim_ode_count(const shimmy_sim *sim);

/* Name of entry i of x (the column name where there is one), NULL out of range. */
const char *shimmy_sim_ode_name(const shimmy_sim *sim, int i);

/* x now. */
void shimmy_sim_ode_state(const shimmy_sim *sim, double *x);

/* Set the view to (t, x) (finite values; t may go back). */
int shimmy_sim_set_view(shimmy_sim *sim, double t, const double *x, shimmy_error *err);

/* dx/dt at the view; SHIMMY_ESOLVER where the laws do not hold (no air left in the strut, M(q)
 * not positive definite). */
int shimmy_sim_rates(shimmy_sim *sim, double *xdot, shimmy_error *err);

/* Event indicators: 1, or 3 for a landing model. */
int shimmy_sim_event_count(const shimmy_sim *sim);

/* Their values at the view: w - w_spin-up (spin-up ends where it falls through 0), and for a
 * landing model delta (the tyre touches or leaves) and s - s_max (the strut bottoms). */
int shimmy_sim_event_indicators(shimmy_sim *sim, double *g, shimmy_error *err);

/* At an event: take the view's discrete changes (spin-up, lift-off, bottoming counts);
 * *changed (may be NULL) is 1 if one happened. */
int shimmy_sim_event_update(shimmy_sim *sim, int *changed, shimmy_error *err);

/* ============================================================================================
 * FMU export (docs/fmu.md): the gear as an FMI 2.0 or 3.0 Functional Mock-up Unit, Model
 * Exchange and Co-Simulation, for x86_64 Linux
 * ========================================================================================== */

/* Options of an export. */
typedef struct {
    const char *identifier; /* modelIdentifier and the binary's name (a C identifier); NULL:
                               "shimmy_gear" */
    const char *model_name; /* modelName; NULL: the identifier */
    int airframe_inputs;    /* landing model: the attachment's motion as inputs (1), or the
                               FMU's own sprung mass (0) */
    const char *binary;     /* the FMU binary to pack; NULL: shimmy_fmu_binary() */
    int fmi_version;        /* the standard: 2 (0 too) or 3 */
} shimmy_fmu_options;

/* Path of the FMU binary (shimmy_fmi2.so, the FMI 2.0 and 3.0 functions) built with this
 * library: $SHIMMY_FMU_BINARY, else the installed one (or the build tree's); NULL if none. */
const char *shimmy_fmu_binary(void);

/* Write the modelDescription.xml of cfg's FMU. */
int shimmy_fmu_write_description(FILE *out, const shimmy_config *cfg,
                                 const shimmy_fmu_options *options, shimmy_error *err);

/* Write cfg's FMU to path (a zip: modelDescription.xml, binaries/linux64/ID.so or for FMI 3.0
 * binaries/x86_64-linux/ID.so, resources/, documentation/), under a temporary name until it
 * is complete and synced. */
int shimmy_fmu_export(const shimmy_config *cfg, const shimmy_fmu_options *options,
                      const char *path, shimmy_error *err);

/* ============================================================================================
 * Touchdown runs: the driver over the simulation that fills the summary and the time series
 * ========================================================================================== */

/* Run one touchdown of cfg; fills summary (and options->series). Thread-safe. options may
 * be NULL (summary only). */
int shimmy_simulate(const shimmy_config *cfg, const shimmy_sim_options *options,
                    shimmy_summary *summary, shimmy_error *err);

/* Same with a law from shimmy_simulate_friction made for cfg's method, pressure and aspects
 * (sweeps: prepare the table once, share it among runs and threads). */
int shimmy_simulate_prepared(const shimmy_config *cfg, const shimmy_friction *friction,
                             const shimmy_sim_options *options, shimmy_summary *summary,
                             shimmy_error *err);

/* Same for a model made already (shared by runs and threads). */
int shimmy_simulate_model(const shimmy_model *model, const shimmy_sim_options *options,
                          shimmy_summary *summary, shimmy_error *err);

/* ============================================================================================
 * Parameter sweeps: products of overrides, run in parallel, journalled, resumable
 * ========================================================================================== */

/* Value specs, shared by sweeps and stability maps: "start:stop:count" (count evenly spaced
 * numbers, either order, both ends exactly as given, the inner ones start + (stop - start) i /
 * (count - 1) rounded to 15 significant digits: 0:1:11 gives 0.3, not 0.30000000000000004;
 * count 1 only when start == stop) or a comma list "v1,v2,..." of any values (blanks around
 * each trimmed; a list may hold text such as "hertz,uniform"). A spec with ':' and no ','
 * is a range. */

#define SHIMMY_VALUE_MAX 64          /* characters of one value's text, with its NUL */
#define SHIMMY_VALUES_MAX 10000000   /* values of one spec at most */

typedef struct {
    int count;          /* number of values */
    int range;          /* 1: given as start:stop:count */
    double start, stop; /* a range's ends (NaN for a list) */
    int numeric;        /* every value is a finite number (always for a range) */
    char **list;        /* a list's values as given, trimmed (NULL for a range) */
} shimmy_values;

/* Parse spec into *out (free with shimmy_values_free; *out is empty on failure). Bad input is
 * SHIMMY_ECONFIG with a message quoting the spec and saying what was expected. */
int shimmy_values_parse(const char *spec, shimmy_values *out, shimmy_error *err);

/* Free what shimmy_values_parse allocated; the struct is left empty (NULL is allowed). */
void shimmy_values_free(shimmy_values *values);

/* Text of value i (0 <= i < count) into buf (SHIMMY_VALUE_MAX bytes suffice); returns buf.
 * This is the text to give shimmy_config_set: it reads back to shimmy_values_number. */
const char *shimmy_values_text(const shimmy_values *values, int i, char *buf, size_t size);

/* Value i as a number; NaN when it is not a finite number (text in a list). */
double shimmy_values_number(const shimmy_values *values, int i);

/* A sweep: a base configuration and varied keys; case i is the i-th element of the product of
 * the value lists, the last varied key fastest. Read-only once built (cases run in parallel). */
typedef struct shimmy_sweep shimmy_sweep;

#define SHIMMY_SWEEP_AXES_MAX 8

/* Start a sweep over base; identity (e.g. the bytes of the base file) tells journals apart. */
int shimmy_sweep_create(const shimmy_config *base, const char *identity, shimmy_sweep **out,
                        shimmy_error *err);

/* Free a sweep (NULL is allowed). */
void shimmy_sweep_free(shimmy_sweep *sweep);

/* Add a varied key: "section.key=SPEC", SPEC as for shimmy_values_parse ("start:stop:count"
 * or "v1,v2,..."). Every value is checked on the base configuration. */
int shimmy_sweep_vary(shimmy_sweep *sweep, const char *spec, shimmy_error *err);

/* Number of cases (product of the value counts; 1 with no varied key). */
size_t shimmy_sweep_case_count(const shimmy_sweep *sweep);

/* Number of varied keys, the name ("section.key") of one, and its value in case `index`. */
int shimmy_sweep_axis_count(const shimmy_sweep *sweep);
const char *shimmy_sweep_axis_name(const shimmy_sweep *sweep, int axis);
const char *shimmy_sweep_case_value(const shimmy_sweep *sweep, size_t index, int axis);

/* The configuration of case `index`: the base with that case's overrides, checked. */
int shimmy_sweep_case_config(const shimmy_sweep *sweep, size_t index, shimmy_config *cfg,
                             shimmy_error *err);

/* Runs one case; shimmy_simulate_prepared by default. friction: a law prepared for cfg's spot
 * shape, shared among cases (NULL: none). Tests inject failing, slow or fake cases here. */
typedef int (*shimmy_sweep_case_fn)(void *user, size_t index, const shimmy_config *cfg,
                                    const shimmy_friction *friction,
                                    const shimmy_sim_options *options, shimmy_summary *summary,
                                    shimmy_error *err);

/* Called after each journalled case (from a worker thread, serialised). */
typedef void (*shimmy_sweep_progress_fn)(void *user, size_t done, size_t total,
                                         size_t done_at_start);

typedef struct {
    int jobs;                          /* OpenMP threads; <= 0: OMP_NUM_THREADS, else all cores */
    int resume;                        /* continue the journals in dir (else dir must hold none) */
    int plots;                         /* gnuplot PNGs beside sweep.csv */
    int mpi;                           /* share cases among MPI ranks (MPI initialised by caller) */
    shimmy_sweep_case_fn run_case;     /* NULL: shimmy_simulate_prepared */
    void *run_case_user;
    shimmy_sweep_progress_fn progress; /* NULL: none */
    void *progress_user;
    int (*should_stop)(void *user);    /* non-zero: start no new case, return SHIMMY_EINTERRUPTED;
                                          called from every worker thread: must be thread-safe */
    void *stop_user;
} shimmy_sweep_options;

/* What a sweep did. */
typedef struct {
    size_t cases;             /* all cases of the sweep */
    size_t journalled_before; /* found in the journals at start (resume) */
    size_t run;               /* run and journalled now (this rank) */
    size_t failed;            /* cases of sweep.csv whose status is not ok */
    size_t dropped_lines;     /* torn or corrupt journal lines ignored */
} shimmy_sweep_report;

/* Run the cases not yet journalled in dir, journal each as it ends (fsync), then write
 * dir/sweep.csv in case order from the journals, and plots for 1 or 2 varied keys. */
int shimmy_sweep_run(const shimmy_sweep *sweep, const char *dir, const shimmy_sweep_options *options,
                     shimmy_sweep_report *report, shimmy_error *err);

/* ============================================================================================
 * Classical shimmy stability (docs/model.md §6; docs/stability.md)
 *
 * The gear of section 3 linearised about steady rolling at speed V (beta_dot = V/R, wheel
 * rolling without longitudinal slip), with the classical tyre of [tyre] instead of friction.
 * State z = (q, q_dot, tyre) with q the unlocked ones of (x, y, gamma); z_dot = A(V) z.
 * ========================================================================================== */

enum { SHIMMY_STAB_MAX = 8 }; /* states of the linear model at most */

/* Dominant coordinate of a mode (share of its energy). */
typedef enum {
    SHIMMY_MODE_X = 0,
    SHIMMY_MODE_Y = 1,
    SHIMMY_MODE_GAMMA = 2,
    SHIMMY_MODE_TYRE = 3
} shimmy_mode;

/* "x", "y", "gamma", "tyre"; NULL for an unknown code. */
const char *shimmy_mode_name(int mode);

/* One eigenvalue of A(V). */
typedef struct {
    double re, im;        /* 1/s */
    double frequency_hz;  /* |im| / (2 pi) */
    double damping_ratio; /* -re / |lambda| (1 for a real decaying root) */
    int mode;             /* shimmy_mode */
} shimmy_eigen;

/* A crossing of the imaginary axis by a branch of eigenvalues (a conjugate pair counts once). */
typedef struct {
    double speed;        /* m/s, located to 1e-6 */
    double frequency_hz; /* of the crossing eigenvalue at that speed (0: a real root) */
    int destabilising;   /* 1: the real part turns positive as speed rises; 0: negative */
    int mode;            /* shimmy_mode of the branch at the crossing */
} shimmy_critical;

/* Result over a speed range. Branches are tracked: eigen[i * nstates + j] follows branch j. */
typedef struct {
    int nspeeds, nstates;
    double *speeds;           /* nspeeds */
    shimmy_eigen *eigen;      /* nspeeds * nstates */
    double max_real_part;     /* largest real part over the grid and the refined maxima, 1/s */
    double speed_of_max;      /* where it is, m/s */
    int stable;               /* 1 when no real part is positive anywhere in the range */
    int ncritical;
    shimmy_critical *critical; /* ncritical, by speed */
} shimmy_stability;

/* Check the [tyre] and [gear] parts that the analysis uses (also after --set overrides). */
int shimmy_stability_check(const shimmy_config *cfg, shimmy_error *err);

/* Eigenvalues of A(V) at one speed, sorted by decreasing real part; *n gets the count. */
int shimmy_stability_eigen(const shimmy_config *cfg, double V, shimmy_eigen out[SHIMMY_STAB_MAX],
                           int *n, shimmy_error *err);

/* Analyse speeds V_i = linspace(speed_min, speed_max, count) and every crossing between them.
 * Fills *res (free with shimmy_stability_free). */
int shimmy_stability_analyse(const shimmy_config *cfg, double speed_min, double speed_max,
                             int count, shimmy_stability *res, shimmy_error *err);

/* Free what an analysis allocated (the struct itself is the caller's). */
void shimmy_stability_free(shimmy_stability *res);

/* A stability map: the analysis over the same speeds repeated for each value of one key. */
enum { SHIMMY_STABILITY_MAP_MAX = 10000 }; /* values of a map at most */

typedef struct {
    char key[128];         /* "section.key" */
    int nvalues;
    double *values;        /* nvalues: the values as applied */
    shimmy_stability *res; /* nvalues: res[v] is the analysis with key = values[v] */
} shimmy_stability_map;

/* Called after each value of a map; return non-zero to stop (SHIMMY_EINTERRUPTED). */
typedef int (*shimmy_stability_map_progress_fn)(void *user, int done, int total);

/* Map cfg over "section.key=SPEC" (SPEC as for shimmy_values_parse, numbers only), each value
 * applied with shimmy_config_set and checked with shimmy_stability_check before any analysis,
 * then shimmy_stability_analyse(speed_min, speed_max, count) for each. Fills *map (free with
 * shimmy_stability_map_free; zeroed on failure). progress may be NULL. */
int shimmy_stability_map_compute(const shimmy_config *cfg, const char *spec, double speed_min,
                                 double speed_max, int count,
                                 shimmy_stability_map_progress_fn progress, void *progress_user,
                                 shimmy_stability_map *map, shimmy_error *err);

/* Free what a map allocated (the struct itself is the caller's). */
void shimmy_stability_map_free(shimmy_stability_map *map);

/* The files of an analysis of cfg (docs/stability.md): dir/eigenvalues.csv,
 * dir/stability.json and, with a map (else NULL), dir/stability_map.csv and
 * dir/stability_boundary.csv. dir must exist. */
int shimmy_write_stability_files(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err);

/* dir/root_locus.png from dir/eigenvalues.csv and, with a map, dir/stability_map.png from
 * the map's files: shimmy_write_stability_files first. Needs gnuplot. */
int shimmy_write_stability_plots(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err);

/* ============================================================================================
 * Smooth vector fields for nonlinear analysis (docs/bifurcation.md)
 *
 * u' = f(u; p1, p2) with p1, p2 two configuration keys ("section.key"). The models:
 * classical (the gear of [gear] with the [tyre] of the stability analysis and a saturating side
 * force), friction (the gear rolling on its spot with the regularised law, constant load),
 * nosegear ([nosegear]) and normal_form ([normal_form]). A field owns its copy of the
 * configuration and a workspace: one field per thread.
 * ========================================================================================== */

enum { SHIMMY_FIELD_MAX = 8 }; /* states of a field at most */

typedef enum {
    SHIMMY_FIELD_CLASSICAL = 0,
    SHIMMY_FIELD_FRICTION = 1,
    SHIMMY_FIELD_NOSEGEAR = 2,
    SHIMMY_FIELD_NORMAL_FORM = 3
} shimmy_field_model;

/* "classical", "friction", "nosegear", "normal_form"; NULL for an unknown code. */
const char *shimmy_field_model_name(int model);

/* The model named name (one of the above) into *model; SHIMMY_EINVAL otherwise. */
int shimmy_field_model_parse(const char *name, int *model, shimmy_error *err);

/* The model a configuration describes when none is named: nosegear or normal_form by their
 * sections, classical for [gear] + [tyre] without [contact], friction for [gear] + [contact]
 * without [tyre]; SHIMMY_EINVAL (naming the choice) when it is ambiguous or none fits. */
int shimmy_field_model_infer(const shimmy_config *cfg, int *model, shimmy_error *err);

typedef struct shimmy_field shimmy_field;

/* Make the field of cfg's model with parameters p1 and p2 (p2 may be NULL): each a key the
 * model depends on (friction: run.speed and contact.normal_load are inputs; any other key of
 * [contact] or [gear] makes the touchdown model again at each change, which costs more). */
int shimmy_field_make(const shimmy_config *cfg, int model, const char *p1, const char *p2,
                      shimmy_field **out, shimmy_error *err);

/* Free a field (NULL is allowed). */
void shimmy_field_delete(shimmy_field *field);

/* Number of states n (<= SHIMMY_FIELD_MAX). */
int shimmy_field_dimension(const shimmy_field *field);

/* Name of state i ("psi", "y_dot", ...), NULL out of range. */
const char *shimmy_field_state_name(const shimmy_field *field, int i);

/* The parameters' values in the configuration the field was made of (par[1]: 0 without p2;
 * run.speed of a classical model without [run]: [tyre] speed_min). */
void shimmy_field_parameters(const shimmy_field *field, double par[2]);

/* du = f(u; par); SHIMMY_EINVAL where par is outside its key's range, SHIMMY_ESOLVER where
 * the laws do not hold. */
int shimmy_field_rates(shimmy_field *field, const double *u, const double par[2], double *du,
                       shimmy_error *err);

/* Jacobian df/du at (u, par), row-major n x n: analytic where the model has one, else central
 * differences. */
int shimmy_field_jacobian(shimmy_field *field, const double *u, const double par[2], double *J,
                          shimmy_error *err);

/* The steady state at par (straight rolling), by Newton from the model's own guess; u gets it. */
int shimmy_field_equilibrium(shimmy_field *field, const double par[2], double *u,
                             shimmy_error *err);

/* Eigenvalues of the Jacobian at (u, par), sorted by decreasing real part (n values). */
int shimmy_field_eigen(shimmy_field *field, const double *u, const double par[2], double *re,
                       double *im, shimmy_error *err);

/* A long direct simulation (CVODE) from u0: settle, then measure the orbit it settled on. */
typedef struct {
    double t_settle; /* s integrated before measuring, > 0 */
    int cycles;      /* cycles measured after that, >= 2 */
    double rtol, atol;
    int component;   /* the state whose upward crossings of its mean mark the cycles */
} shimmy_settle_options;

typedef struct {
    int periodic;    /* 1: the last cycles repeat (drift below 1e-6); 0: decayed or not periodic */
    double period;   /* s, the last cycle's (NaN if none) */
    double minimum[SHIMMY_FIELD_MAX], maximum[SHIMMY_FIELD_MAX]; /* over the last cycle, exact
                                                                   extrema (roots of u_i') */
    double amplitude[SHIMMY_FIELD_MAX]; /* (maximum - minimum) / 2 */
    double drift;    /* largest relative change of period and amplitudes, last two cycles */
    double t_end;    /* s, where the measurement ended */
    double u_end[SHIMMY_FIELD_MAX];
} shimmy_settled;

/* Options with their defaults: t_settle 60 s, 4 cycles, rtol 1e-10, atol 1e-12, component 0. */
void shimmy_settle_options_default(shimmy_settle_options *opt);

/* Integrate from u0 at par and measure the settled motion into *out. */
int shimmy_field_settle(shimmy_field *field, const double par[2], const double *u0,
                        const shimmy_settle_options *opt, shimmy_settled *out, shimmy_error *err);

/* ============================================================================================
 * Bifurcation analysis by numerical continuation with AUTO-07p (docs/bifurcation.md)
 *
 * Equilibria along p1 with their stability, Hopf, fold and branch points; periodic orbits from
 * each Hopf point with period, amplitudes, Floquet multipliers, folds, period doublings and
 * torus bifurcations; with p2, the Hopf and fold points continued in (p1, p2). AUTO runs as a
 * separate program (shimmy-auto) in a private temporary directory per analysis.
 * ========================================================================================== */

/* Kinds of branch. */
typedef enum {
    SHIMMY_BRANCH_EQUILIBRIA = 1, /* steady states along p1 */
    SHIMMY_BRANCH_CYCLES = 2,     /* periodic orbits along p1 */
    SHIMMY_BRANCH_HOPF = 3,       /* Hopf points in (p1, p2) */
    SHIMMY_BRANCH_FOLD = 4        /* folds of equilibria in (p1, p2) */
} shimmy_branch_kind;

/* "equilibria", "cycles", "hopf_curve", "fold_curve"; NULL for an unknown code. */
const char *shimmy_branch_kind_name(int kind);

/* Special points (AUTO's codes): 0 none, BP 1, LP 2, HB 3, UZ -4, LP of cycles 5, BP of cycles
 * 6, PD 7, TR 8, EP 9, MX -9, and the codimension-two points of the curves (BT, GH, ZH, CP). */
typedef enum {
    SHIMMY_POINT_REGULAR = 0,
    SHIMMY_POINT_BP = 1,
    SHIMMY_POINT_LP = 2,
    SHIMMY_POINT_HB = 3,
    SHIMMY_POINT_UZ = -4,
    SHIMMY_POINT_LPC = 5,
    SHIMMY_POINT_BPC = 6,
    SHIMMY_POINT_PD = 7,
    SHIMMY_POINT_TR = 8,
    SHIMMY_POINT_EP = 9,
    SHIMMY_POINT_MX = -9
} shimmy_point_type;

/* "HB", "LP", ... ("" for a regular point, "??" for a code not listed). */
const char *shimmy_point_type_name(int type);

/* One point of a branch. */
typedef struct {
    int branch;       /* index into shimmy_bifurcation.branches */
    int label;        /* AUTO's label of the point in its run */
    int type;         /* shimmy_point_type (or a codimension-two code) */
    int stable;       /* 1 stable, 0 unstable, -1 not known (the curves) */
    double par[2];    /* p1, p2 */
    double period;    /* cycles and Hopf points: s (NaN otherwise) */
    double norm;      /* AUTO's L2 norm of the solution */
    double state[SHIMMY_FIELD_MAX];     /* equilibria: u; cycles: the mean over the orbit */
    double amplitude[SHIMMY_FIELD_MAX]; /* cycles: (max - min) / 2 of each state; 0 otherwise */
    double multiplier_re[SHIMMY_FIELD_MAX], multiplier_im[SHIMMY_FIELD_MAX];
                      /* equilibria: eigenvalues of the Jacobian (1/s); cycles: Floquet
                         multipliers (AUTO's, 6 digits); NaN where not known */
} shimmy_bif_point;

/* One branch: a run of AUTO. */
typedef struct {
    int kind;         /* shimmy_branch_kind */
    int from_point;   /* index of the point it starts from (-1: the start equilibrium) */
    size_t first, count; /* its points are points[first .. first + count - 1] */
    int ended;        /* 1: reached its bound or its end point; 0: stopped early (see message) */
    char message[256]; /* why it stopped early ("" if it did not) */
} shimmy_bif_branch;

/* The result. */
typedef struct {
    int model, n;
    char state_names[SHIMMY_FIELD_MAX][24];
    char param[2][64];              /* p1, p2 ("" without p2) */
    double range[2][2];             /* p1 from start to stop, p2 from low to high */
    size_t npoints, nbranches;
    shimmy_bif_point *points;
    shimmy_bif_branch *branches;
    double auto_seconds;            /* wall time of the AUTO runs */
    /* with p2: the steady state's stability on a grid over p1's range x p2's bounds, computed
     * directly (Newton, eigenvalues): max_real[i * grid_n2 + j], 1/s, at (grid_p1[i], grid_p2[j]);
     * NaN where no steady state was found */
    int grid_n1, grid_n2;
    double *grid_p1, *grid_p2, *grid_max_real;
} shimmy_bifurcation;

/* Progress: called after each AUTO run (done of at most total runs). */
typedef int (*shimmy_bif_progress_fn)(void *user, int done, int total);

/* What to compute, and AUTO's constants. */
typedef struct {
    int model;               /* shimmy_field_model, or -1: shimmy_field_model_infer */
    char param[2][64];       /* p1, p2 ("" for none) */
    double start[2], stop[2]; /* p1's range; p2's bounds for the curves */
    int cycles;              /* 1: continue the periodic orbits from each Hopf point */
    int max_hopf;            /* at most this many Hopf points continued (cycles, curves) */
    /* AUTO's constants (docs/bifurcation.md): mesh, steps, tolerances, bounds */
    int ntst, ncol, nmx, itmx, itnw, nwtn, iad;
    double ds, dsmin, dsmax, epsl, epsu, epss;
    double max_period;       /* a cycle branch stops beyond this period, s */
    int nat;                 /* points put at these values of p1 on every branch along p1 */
    double at[8];            /*   (type UZ), e.g. for a cycle's amplitude at a given speed */
    double timeout;          /* s of wall time per AUTO run before it is stopped */
    shimmy_bif_progress_fn progress;
    void *progress_user;
} shimmy_bif_options;

/* Defaults: model -1, cycles 1, max_hopf 4, NTST 40, NCOL 4, NMX 400, ITMX 15, ITNW 7, NWTN 3,
 * IAD 3, DS 1e-3 of the range, DSMIN 1e-7 and DSMAX 5e-2 of it, EPSL 1e-9, EPSU 1e-9,
 * EPSS 1e-7, max_period 1e3 s, timeout 600 s, no points "at". */
void shimmy_bif_options_default(shimmy_bif_options *opt);

/* Set one AUTO constant by its AUTO name, "NTST=60" (NTST, NCOL, NMX, ITMX, ITNW, NWTN, IAD,
 * DS, DSMIN, DSMAX, EPSL, EPSU, EPSS; DS, DSMIN, DSMAX as fractions of p1's range). */
int shimmy_bif_options_set(shimmy_bif_options *opt, const char *assignment, shimmy_error *err);

/* Run the analysis of the configuration at config_path (NULL: RG-1) with the overrides sets
 * (as shimmy_config_set takes them). The AUTO program loads the same configuration, so that
 * its field is the caller's to the last digit. Fills *out (free with shimmy_bifurcation_free;
 * zeroed on failure). A branch that stops early is kept with its message, not an error. */
int shimmy_bifurcation_run(const char *config_path, const char *const *sets, int nsets,
                           const shimmy_bif_options *opt, shimmy_bifurcation *out,
                           shimmy_error *err);

/* Free what an analysis allocated. */
void shimmy_bifurcation_free(shimmy_bifurcation *res);

/* The program that runs AUTO (shimmy-auto): $SHIMMY_AUTO_PROGRAM, beside the library, or where
 * it was installed; NULL if none is found. */
const char *shimmy_auto_program(void);

/* dir/bifurcation.csv (every point), dir/bifurcation.json (the special points, the branches
 * and their messages, the run: config names the file, command may be NULL) and, with p2,
 * dir/bifurcation_grid.csv (the stability grid); dir must exist. */
int shimmy_write_bifurcation_files(const char *dir, const shimmy_bifurcation *res,
                                   const char *config, const char *command, shimmy_error *err);

/* dir/bifurcation.png (amplitude of each state's cycles and the equilibria against p1, stable
 * solid, unstable dashed, special points marked) and, with p2, dir/bifurcation_2p.png (the
 * curves in (p1, p2) with the stable and unstable regions). Needs gnuplot. */
int shimmy_write_bifurcation_plots(const char *dir, const shimmy_bifurcation *res,
                                   const char *title, shimmy_error *err);

/* ============================================================================================
 * Output: CSV, JSON, plots. Every file is written to a temporary name and renamed.
 * ========================================================================================== */

/* Write a time series as CSV with a header row. */
int shimmy_write_timeseries_csv(const char *path, const shimmy_timeseries *ts, shimmy_error *err);

/* Write a summary as JSON (cJSON), null for NaN; with cfg, a "run" object: the file, the
 * shimmy version, the command (may be NULL) and the effective configuration (every key of
 * every section cfg has, after all overrides; docs/outputs.md). */
int shimmy_write_summary_json(const char *path, const shimmy_summary *summary,
                              const shimmy_config *cfg, const char *command, shimmy_error *err);

/* Plots of a touchdown written by shimmy_write_timeseries_csv to csv_path: dir/touchdown.png
 * (x, y, gamma in degrees, slip w against t: the paper's fig. 2) and dir/accelerations.png
 * (n_x, n_y in g: fig. 3), spin-up end marked when spinup_time is not NaN; title names the
 * case (NULL: "Touchdown"). Needs gnuplot. */
int shimmy_write_touchdown_plots(const char *dir, const char *csv_path, double spinup_time,
                                 const char *title, shimmy_error *err);

/* Figures of a landing run (load = landing) written to csv_path: dir/loads.png (N, F_x, F_y
 * against t, the peak vertical load, the spin-up drag and the spring-back marked) and
 * dir/strut.png (stroke and tyre deflection, strut force with its air and oil parts, n_z).
 * Needs gnuplot. */
int shimmy_write_landing_plots(const char *dir, const char *csv_path,
                               const shimmy_summary *summary, const char *title,
                               shimmy_error *err);

/* Open the temporary `path`.PID.tmp (PID ours; tmp_path gets the name) for writing; pair with
 * shimmy_file_commit or shimmy_file_abort. First removes the `path`.PID.tmp that runs no longer
 * alive left (exactly that pattern, a PID that kill(PID, 0) finds no process for); registers
 * the temporary for shimmy_cleanup. */
FILE *shimmy_file_begin(const char *path, char *tmp_path, size_t tmp_size, shimmy_error *err);

/* Flush, fsync and close the temporary file, rename it onto path and fsync path's directory
 * (the name is durable); on any failure remove it (SHIMMY_EIO, the message naming path). */
int shimmy_file_commit(FILE *f, const char *tmp_path, const char *path, shimmy_error *err);

/* Close and remove the temporary file. */
void shimmy_file_abort(FILE *f, const char *tmp_path);

/* Undo what the library has under way in this process: kill (SIGKILL) and reap the helper
 * programs it runs (gnuplot, AUTO), remove its temporary files and AUTO's private
 * directories. Async-signal-safe: call it from your own SIGINT/SIGTERM handler, then end the
 * process (the outputs it interrupted fail if the process goes on). */
void shimmy_cleanup(void);

/* Install handlers of SIGINT, SIGTERM and SIGHUP that call shimmy_cleanup, restore the
 * default action and raise the signal again (the process dies of it, as its exit status
 * tells). A signal ignored at the call (nohup, a background job) stays ignored; handlers
 * installed later replace these. SHIMMY_EIO if sigaction fails. The shimmy CLI calls it. */
int shimmy_cleanup_on_signals(shimmy_error *err);

/* Create a directory (and parents) if missing. */
int shimmy_mkdir_p(const char *path, shimmy_error *err);

/* Run gnuplot (found in PATH, its stdout our stderr) on a script written to its stdin; the
 * script's outputs are written by gnuplot itself. SHIMMY_EIO if it cannot start, fails, or
 * stops reading (no SIGPIPE reaches the caller). shimmy_cleanup stops it. */
int shimmy_gnuplot(const char *script, shimmy_error *err);

/* Run gnuplot on a script that writes tmp_paths[0..n-1]; if gnuplot succeeded and every file
 * is whole (a .png: the signature and its final IEND chunk; gnuplot does not tell a failed
 * write), fsync and rename each onto paths[i] and fsync the directory, else remove them all
 * (SHIMMY_EIO, "incomplete PNG: disk full?"): no half-drawn PNG is ever visible under its
 * name. Dead runs' paths[i].PID.tmp are removed first, as shimmy_file_begin does. */
int shimmy_gnuplot_commit(const char *script, int n, const char *const *tmp_paths,
                          const char *const *paths, shimmy_error *err);

/* Write s into dst as a gnuplot single-quoted string ('' stands for a quote); SHIMMY_EINVAL
 * (dst empty) if it does not fit in size or holds a line break (it would end the command). */
int shimmy_gnuplot_quote(char *dst, size_t size, const char *s);

/* Print a double so that it reads back to the same value (%.17g, "nan" as given). */
int shimmy_fprint_double(FILE *f, double x);

#ifdef __cplusplus
}
#endif

#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#endif /* SHIMMY_H */
