/* Internal: the touchdown's right-hand side and the simulation handle (not installed).
 *
 * Layers: sim_rhs.c (the equations CVODE integrates: gear.c's model with the contact loads
 * of the friction engine and the spot laws), simulation.c (model and simulation handles over
 * CVODE: reset, advance, step, inputs, save/restore), touchdown.c (the driver that samples
 * a run into a summary and a time series). */
#ifndef SHIMMY_SIM_INTERNAL_H
#define SHIMMY_SIM_INTERNAL_H

#include <stdint.h>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_types.h>

#include "gear_internal.h"
#include "landing_internal.h"

enum { NSIM_STATE = 11 }; /* q, qd, then work of the aircraft, friction and damping dissipation */
enum { SIM_E_AIRCRAFT = 8, SIM_E_FRICTION = 9, SIM_E_DAMPING = 10 };
/* A landing model goes on: tyre deflection, stroke, their rates, strut and tyre dissipation. */
enum { SIM_DELTA = 11, SIM_STROKE = 12, SIM_DELTA_DOT = 13, SIM_STROKE_DOT = 14,
       SIM_E_STRUT = 15, SIM_E_TYRE = 16, NSIM_MAX = 17 };

/* State i is one of the energy integrals (they feed nothing back into the equations). */
static inline int sim_is_energy(int i)
{
    return (i >= SIM_E_AIRCRAFT && i < NSIM_STATE) || i >= SIM_E_STRUT;
}

/* Spin-up ends when the slip w first falls to max(delta, SIM_SPINUP_SLIP_RATIO V). */
#define SIM_SPINUP_SLIP_RATIO 1e-3
/* With stick = setvalued a slip ends (the spot sticks, or the slip turns) when its speed
 * |(v1, v2, a omega)| falls to this fraction of run.atol, m/s: far below what the integrator
 * resolves, so setting the slip to 0 there moves the solution by less than its error. */
#define SIM_SLIP_EPS_ATOL 100.0
#define SIM_SLIP_EPS_MIN 1e-7

/* What the right-hand side needs: constant between restarts but for the spot scratch, the
 * counters and the cache of the last friction evaluation. */
typedef struct {
    gear_model gear;
    int n;                  /* states: NSIM_STATE, or NSIM_MAX with the landing model */
    int landing;            /* N(t) from the tyre of lm */
    landing_model lm;
    int root_spinup;        /* the spin-up root is among the roots (not yet spun up) */
    const shimmy_contact_config *contact;
    const shimmy_friction *friction;
    double V;               /* aircraft speed (an input) */
    double N_input;         /* normal load set as an input, NaN: the load law */
    shimmy_spot spot;       /* the spot now (recomputed each call when spot_varies) */
    int spot_varies;
    double delta_root;      /* slip w at which spin-up counts as ended (sim_spinup_slip) */
    double spinup_slip;     /* the configured one, NaN: the treatment's */
    int setvalued;          /* stick = setvalued: slip unregularised, stick a constraint */
    int stick;              /* the spot sticks now (setvalued) */
    double slip_eps;        /* slip speed |(v1, v2, a omega)| at which a slip ends, m/s */
    int limit_failed;       /* the inverse map of the limit surface failed in a root call */
    int limit_warm;         /* limit_u holds the last ray's direction (reset at each start, so
                               a replay repeats every call) */
    double limit_u[3];
    double bound_emin, bound_c; /* the inner bound of W (sim_limit_bound_init) */
    shimmy_spot bound_spot;     /* the spot it was made for */
    double spin_shift;      /* CVODE's state holds betad - spin_shift (V/R; 0 in tests) */
    long n_friction, n_jac; /* friction evaluations, Jacobian evaluations of the integrator */
    int last_valid;         /* last friction evaluation, reused by the Jacobian */
    double last_t, last_s[NSIM_MAX];
    shimmy_contact_load last_spot_load;
} sim_data;

/* Loads of one state: the gear's and, with the landing model, the vertical system's. */
typedef struct {
    gear_kinematics k;
    gear_load load;
    landing_forces v;
    double R; /* rolling radius */
} sim_loads;

/* Fill sd for cfg with a prepared friction law (may be NULL here; then set sd->friction). */
int sim_setup(sim_data *sd, const shimmy_config *cfg, const shimmy_friction *friction,
              shimmy_error *err);

/* The gear of a state: the model's, with the rolling radius of the tyre's deflection (tmp
 * holds it). */
const gear_model *sim_gear_at(const sim_data *sd, const double *s, gear_model *tmp);

/* The spot of a state at time t: the load law's, or the tyre's load. */
void sim_spot_of_state(const sim_data *sd, double t, const double *s, shimmy_spot *spot);

/* Loads and accelerations of a state at a spot, the spot sliding or (stick) stuck; sd
 * untouched; non-zero if M(q) or the constraint is singular. */
int sim_eval_spot(const sim_data *sd, int stick, const shimmy_spot *spot, const double *s,
                  sim_loads *l, shimmy_contact_load *sl, double qdd[SHIMMY_NQ]);

/* The same with the gear's (and the landing model's, NULL for none) constants computed
 * already (a model's). */
void sim_setup_gear(sim_data *sd, const gear_model *gear, const landing_model *lm,
                    const shimmy_config *cfg, const shimmy_friction *friction);

/* Set speed and load input: the derived constants (spot, spin-up slip, shift) follow. */
void sim_set_inputs(sim_data *sd, double V, double N_input);

/* The spot at time t (the load law or the load input). */
void sim_spot(const sim_data *sd, double t, shimmy_spot *spot);

/* Kinematics, loads and accelerations at (t, s) for the integrator (counted, cached);
 * non-zero if M(q) is not positive definite. */
int sim_eval(sim_data *sd, double t, const double *s, sim_loads *l, double qdd[SHIMMY_NQ]);

/* The same for outputs: sd untouched. */
int sim_eval_at(const sim_data *sd, double t, const double *s, sim_loads *l,
                double qdd[SHIMMY_NQ]);

/* Rates of the energy integrals (the states from SIM_E_AIRCRAFT on): work of the aircraft,
 * friction and damping dissipation, and with the landing model strut and tyre dissipation. */
void sim_energy_rates(const sim_data *sd, const double *s, const sim_loads *l, double *rate);

/* Energy residual of a physical state: the energy now, less the work done on the system,
 * plus what it dissipated, less e0 (zero to solver tolerance). */
double sim_energy_residual(const sim_data *sd, const double *s, double e0);

/* The energy that counts in the residual at a state (gear T' + U, the vertical system's). */
double sim_energy(const sim_data *sd, const double *s);

/* Slip w of a state (its rolling radius). */
double sim_slip(const sim_data *sd, const double *s);

/* Jacobian of the right-hand side at (t, s), dense, sd->n square; energy rows zero
 * (modified Newton). */
int sim_jacobian_dense(sim_data *sd, double t, const double *s, double J[NSIM_MAX][NSIM_MAX]);

/* ---- sim_stick.c: the set-valued treatment's stick phases ---- */

/* While stuck, a drift of the slip is pulled back to zero at this rate, 1/s. */
#define SIM_STICK_DRIFT_RATE 100.0

/* Accelerations and wrench (into sl->F1, F2, Mz; sl's N and My given) of the stuck spot at
 * kinematics k with the rolling radius changing at Rdot; -1 if M or G is singular. */
int sim_stick_accelerations(const gear_model *g, const gear_kinematics *k, const double *s,
                            double Rdot, shimmy_contact_load *sl, double qdd[SHIMMY_NQ]);

/* Change qd by the impulse of least kinetic energy that turns the slip (v1, v2, omega) of k
 * into target; -1 if singular. */
int sim_change_slip(const gear_model *g, const gear_kinematics *k, double gamma, double *qd,
                    const double target[3]);

/* The inner bound of W for a constant spot (bound_emin; 0 for a spot that changes): a root call
 * deep inside W costs no law evaluation. SIM_BOUND_SAMPLES slip directions, the least sample
 * lowered by SIM_BOUND_MARGIN. */
#define SIM_BOUND_SAMPLES 400
#define SIM_BOUND_MARGIN 0.97
#define SIM_BOUND_CHEAP 0.9
void sim_limit_bound_init(sim_data *sd);

/* Set the slip (v1, v2, omega) of state s to target by the impulse of least energy. */
int sim_set_slip(const sim_data *sd, double *s, const double target[3]);

/* Slip speed |(v1, v2, a omega)| of a state at t. */
double sim_slip_speed(const sim_data *sd, double t, const double *s);

/* The needed wrench of a state at t as if it stuck, and its ray through W: rho, and u the
 * slip (v1, v2, omega) of unit |(v1, v2, a omega)| on it; -1 if the inverse map failed, 1 if
 * the spot carries no load (rho infinite). With u NULL (a root) and the bound of
 * sim_limit_bound_init at most SIM_BOUND_CHEAP, rho is that bound instead (returns 2). */
int sim_stick_limit(sim_data *sd, double t, const double *s, double wrench[3], double *rho,
                    double u[3]);

/* Roots: the spin-up (while root_spinup), then with the landing model the tyre touching or
 * leaving the runway (delta = 0) and the strut reaching s_max. */
int sim_root_count(const sim_data *sd);
void sim_root_directions(const sim_data *sd, int *dir);

/* CVODE's callbacks (user data: a sim_data): right-hand side, Jacobian, the roots. */
int sim_cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user);
int sim_cvode_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1,
                  N_Vector t2, N_Vector t3);
int sim_cvode_root(sunrealtype t, N_Vector y, sunrealtype *gout, void *user);

/* Rates of a physical state at t: what CVODE integrates; non-zero where the laws do not hold
 * (no air left, no radius, M(q) not positive definite). */
int sim_rates(sim_data *sd, double t, const double *s, double *f);

/* With the attachment driven: the stroke and its rate of the attachment at t (height z set at
 * t_attach, velocity vz held) and the tyre's deflection in s. */
void sim_attach_stroke(const shimmy_sim *sim, double t, double *s);

/* The tyre is on the runway: deflected, or just touching and moving down. */
static inline int sim_on_runway(const double *s)
{
    return s[SIM_DELTA] > 0 || (s[SIM_DELTA] == 0 && s[SIM_DELTA_DOT] > 0);
}

/* Name of entry i of an outside integrator's state (shimmy_sim_ode_name) of a model with or
 * without the landing model, the attachment driven or not; NULL out of range. */
const char *sim_ode_name(int landing, int driven, int i);

/* CVODE's state to the physical one (betad = u + spin_shift). */
void sim_to_physical(const sim_data *sd, const double *cv, double *s);

/* The spin-up threshold of a configuration's run. */
double sim_spinup_slip(const shimmy_config *cfg);

/* ---- simulation.c: the handles (private to the simulation files) ---- */

enum { OP_ADVANCE = 1, OP_STEP = 2, OP_SAMPLE = 3 };

struct shimmy_model {
    shimmy_config cfg;
    gear_model gear; /* the gear's constants, computed once */
    int landing;
    landing_model lm; /* the vertical system's, with load = landing */
    const shimmy_friction *friction;
    shimmy_friction *own;
    unsigned long long fingerprint;
};

/* One integrator call sequence since the last restart (OP_SAMPLE: t_stop is the bound, step
 * the sample's time). */
typedef struct {
    int32_t kind, pad;
    double t_stop, step;
    int64_t ncalls;
} sim_op;

/* Everything of a simulation that a restart fixes, and counters carried across restarts. */
typedef struct {
    double t, s[NSIM_MAX];
    double V, N_input, t_spinup, e0;
    int32_t spun_up;
    int32_t driven;               /* the airframe moves the attachment (an input) */
    double attach_z, attach_vz, t_attach; /* its height and velocity, set at t_attach */
    double t_liftoff;             /* the tyre first left the runway (NaN: not yet) */
    int64_t liftoffs, bottomings; /* the tyre left the runway, the strut reached s_max */
    int32_t in_contact, past_stop; /* for events of an outside integrator: the tyre on the
                                      runway, the strut past s_max */
    int32_t stick, rapid;         /* setvalued: the spot sticks; switches in a row that came
                                     within SIM_CHATTER_GAP of the one before */
    int64_t stick_phases;         /* stick phases begun */
    double t_stuck, stick_time;   /* start of the stick phase now, time stuck before it */
    double t_switch;              /* the last switch between stick and slip */
    int64_t done[3];          /* steps, rhs and Jacobian evaluations of earlier integrators */
    int64_t n_friction, n_jac, n_out;
} sim_point;

struct shimmy_sim {
    const shimmy_model *model;
    sim_data sd;
    SUNContext ctx;
    void *mem;
    N_Vector y, abstol;
    SUNMatrix A;
    SUNLinearSolver LS;
    sim_point now;  /* time, state, inputs, spin-up and counters of the simulation now */
    sim_point base; /* the same at the last restart */
    sim_op *ops;
    size_t nops, cap;
    int dq_jacobian;
    int failed; /* the integrator failed: nothing but a reset or restore */
    int stale;  /* inputs or the state changed since the integrator started: restart first */
    double bound; /* the stop time CVODE was last given (INFINITY: none since the start) */
};

/* A model of cfg with a borrowed law, or (friction NULL) its own, prepared for the aspects of
 * the run's loads or (any_load) of every load (model.c). */
int model_make(const shimmy_config *cfg, const shimmy_friction *friction, int any_load,
               shimmy_model **out, shimmy_error *err);

/* Free the integrator, adding its counters to those carried across restarts. */
void integrator_free(shimmy_sim *sim);

/* Start a fresh integrator at the simulation's state now; that point becomes the base. */
int integrator_start(shimmy_sim *sim, shimmy_error *err);

/* The CVode calls of an advance to t_stop sampling at the multiples of step (0: none),
 * at most max_calls of them when max_calls >= 0 (a replay); *ncalls gets their number. */
int advance_calls(shimmy_sim *sim, double t_stop, double step, const shimmy_sampling *smp,
                  long max_calls, long *ncalls, shimmy_error *err);

/* One CVode step not past t_limit. */
int step_call(shimmy_sim *sim, double t_limit, shimmy_error *err);

/* The CVode calls of a sample at time t towards the bound (sample_at). */
int sample_calls(shimmy_sim *sim, double t, double bound, long *ncalls, shimmy_error *err);

/* Start the integrator afresh at now if inputs or the state changed, or if it is past now
 * (after samples) where a call needs it at now. */
int integrator_ready(shimmy_sim *sim, int need_at_now, shimmy_error *err);

/* The error of a CVODE failure flag at the state now. */
int sim_solver_failure(const shimmy_sim *sim, int flag, shimmy_error *err);

/* Steps, rhs and Jacobian evaluations of the integrator running now (zeros with none). */
void integrator_counters(const shimmy_sim *sim, long c[3]);

/* Give CVODE the roots of the simulation as it is now (sim_root_count). */
int roots_init(shimmy_sim *sim);

/* ---- sim_modes.c ---- */

/* Switches closer than SIM_CHATTER_GAP s to the one before, SIM_CHATTER_MAX times in a row,
 * are chattering: the run stops with an error rather than switch on for ever (a wrong decision
 * brings a seeded slip back to eps in ~1e-8 s; RG-1's shortest phase lasts 1.8e-6 s). */
#define SIM_CHATTER_GAP 1e-6
#define SIM_CHATTER_MAX 64

/* Steps between Jacobians of the slip phases of stick = setvalued; CVODE's defaults (SUNDIALS
 * 6: a Jacobian at most 51 steps old, a linear-solver setup every 20). */
#define SIM_SLIP_JAC_STEPS 2L
#define SIM_CVODE_MSBJ 51L
#define SIM_CVODE_MSBP 20L

/* CVODE's Jacobian age for the mode now with stick = setvalued (SIM_SLIP_JAC_STEPS while the
 * unregularised law slips, CVODE's defaults while stuck); the regularised law's untouched. */
int sim_jacobian_frequency(shimmy_sim *sim);

/* A root was found at t: count it, switch stick and slip, restart where needed. */
int sim_on_roots(shimmy_sim *sim, double t, shimmy_error *err);

/* Before an integrator starts (setvalued): a stick that inputs have broken ends; a slip at eps
 * or below ends as at its root. */
int sim_settle_mode(shimmy_sim *sim, shimmy_error *err);

/* Append a call to the log of calls since the base. */
int log_op(shimmy_sim *sim, int kind, double t_stop, double step, long ncalls, shimmy_error *err);

/* The error of a call on a failed simulation. */
int refuse_failed(const shimmy_sim *sim, shimmy_error *err);


/* Let CVODE build the Jacobian by difference quotients (bench/ compares); before a reset. */
void sim_use_dq_jacobian(shimmy_sim *sim, int on);

/* Energy T' + U at the last reset (the zero of the energy residual). */
double sim_initial_energy(const shimmy_sim *sim);

/* ---- touchdown.c ---- */

/* The driver behind shimmy_simulate_model; dq_jacobian as sim_use_dq_jacobian. */
int touchdown_run(const shimmy_model *model, const shimmy_sim_options *options, int dq_jacobian,
                  shimmy_summary *summary, shimmy_error *err);

/* Slow envelope (beat) period of a sampled signal y(t), NaN if there is none. */
double sim_beat_period(const double *t, const double *y, size_t n);

#endif
