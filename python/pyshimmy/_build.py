"""cffi (API mode) builder of pyshimmy._lib: the declarations of include/shimmy.h that the
package calls, compiled against the installed libshimmy found by pkg-config. They repeat the
header's, and the compiler holds them to it: cffi's generated C takes each function with the
type declared here and checks each struct's fields and size against the real header, under
-Werror, so a declaration that drifts from shimmy.h fails the build."""
import os
import re
import shlex
import subprocess

import cffi

CDEF = r"""
#define SHIMMY_VERSION_NUMBER ...
#define SHIMMY_OK ...
#define SHIMMY_EINVAL ...
#define SHIMMY_ECONFIG ...
#define SHIMMY_EIO ...
#define SHIMMY_ENOMEM ...
#define SHIMMY_ESOLVER ...
#define SHIMMY_ELAPACK ...
#define SHIMMY_EINTERRUPTED ...
#define SHIMMY_MESSAGE_MAX ...
#define SHIMMY_NSTATE ...
#define SHIMMY_NSTATE_LANDING ...
#define SHIMMY_NCOL ...
#define SHIMMY_NCOL_GEAR ...
#define SHIMMY_STAB_MAX ...
#define SHIMMY_NEED_CONTACT ...
#define SHIMMY_NEED_GEAR ...
#define SHIMMY_NEED_RUN ...
#define SHIMMY_NEED_TYRE ...
#define SHIMMY_INPUT_SPEED ...
#define SHIMMY_INPUT_NORMAL_LOAD ...
#define SHIMMY_INPUT_ATTACHMENT_Z ...
#define SHIMMY_INPUT_ATTACHMENT_VZ ...
#define SHIMMY_PARAM_REAL ...
#define SHIMMY_PARAM_DEGREES ...
#define SHIMMY_PARAM_INTEGER ...
#define SHIMMY_PARAM_CHOICE ...
#define SHIMMY_PARAM_TABLE ...
#define SHIMMY_LOAD_CONSTANT ...
#define SHIMMY_LOAD_LANDING ...

typedef int... shimmy_pressure;
typedef int... shimmy_friction_method;
typedef int... shimmy_load_kind;
typedef int... shimmy_param_type;
typedef int... shimmy_input;

const char *shimmy_version(void);
int shimmy_version_number(void);
const char *shimmy_status_string(int status);

typedef struct { int status; char message[...]; } shimmy_error;

typedef struct {
    double a, b;
    shimmy_pressure pressure;
    double exponent;
    double f1, f2;
    double h;
    double N;
    double delta;
} shimmy_spot;

typedef struct { double F1, F2, Mz, N, My; } shimmy_contact_load;
typedef struct shimmy_friction shimmy_friction;

const char *shimmy_friction_method_name(shimmy_friction_method method);
int shimmy_friction_method_parse(const char *name, shimmy_friction_method *method);
int shimmy_spot_check(const shimmy_spot *spot, shimmy_error *err);
int shimmy_friction_make(shimmy_friction_method method, const shimmy_spot *spot, double aspect_min,
                         double aspect_max, shimmy_friction **out, shimmy_error *err);
void shimmy_friction_delete(shimmy_friction *friction);
void shimmy_friction_eval(const shimmy_friction *friction, const shimmy_spot *spot, double v1,
                          double v2, double omega, shimmy_contact_load *out);
typedef struct { double rho; double v1, v2, omega; int iterations; } shimmy_limit;
int shimmy_friction_limit(const shimmy_friction *friction, const shimmy_spot *spot, double F1,
                          double F2, double Mz, shimmy_limit *out, shimmy_error *err);
int shimmy_friction_eval_array(const shimmy_friction *friction, const shimmy_spot *spot, size_t n,
                               const double *v1, const double *v2, const double *omega,
                               const ptrdiff_t stride[3], shimmy_contact_load *out,
                               shimmy_error *err);
int shimmy_contact_exact(const shimmy_spot *spot, double v1, double v2, double omega,
                         shimmy_contact_load *out, shimmy_error *err);
int shimmy_write_contact_curves(const char *dir, const shimmy_spot *spot, shimmy_error *err);

typedef struct { shimmy_spot spot; shimmy_friction_method method; shimmy_load_kind load; ...; }
    shimmy_contact_config;
typedef struct {
    shimmy_contact_config contact;
    int has_contact, has_gear, has_run, has_tyre;
    int has_nosegear, has_normal_form;
    char source[...];
    ...;
} shimmy_config;

int shimmy_config_load(const char *path, int need, shimmy_config *cfg, shimmy_error *err);
int shimmy_config_load_string(const char *text, const char *name, int need, shimmy_config *cfg,
                              shimmy_error *err);
int shimmy_config_rg1(shimmy_config *cfg, shimmy_error *err);
const char *shimmy_config_rg1_text(void);
int shimmy_config_set_all(shimmy_config *cfg, const char *const *assignments, int n,
                          shimmy_error *err);
int shimmy_config_check(const shimmy_config *cfg, int need, shimmy_error *err);

typedef struct {
    const char *name;
    const char *section, *key;
    shimmy_param_type type;
    const char *unit;
    const char *description;
    double min, max;
    int min_excluded, max_excluded;
    int required;
    const char *const *choices;
} shimmy_param;

int shimmy_param_count(void);
const shimmy_param *shimmy_param_at(int index);
int shimmy_param_find(const char *name);
int shimmy_config_get(const shimmy_config *cfg, const char *name, char *buf, size_t size,
                      shimmy_error *err);
int shimmy_config_get_number(const shimmy_config *cfg, const char *name, double *value,
                             shimmy_error *err);
unsigned long long shimmy_config_fingerprint(const shimmy_config *cfg);

void shimmy_spot_at(const shimmy_contact_config *contact, double t, shimmy_spot *spot);

typedef struct {
    double spinup_time;
    double max_abs_nx_g, t_max_nx, max_abs_nx_after_spinup_g;
    double max_abs_ny_g, t_max_ny, max_abs_ny_after_spinup_g;
    double max_abs_x, max_abs_y, max_abs_gamma;
    double beat_period_y;
    double energy_error;
    double max_N, t_max_N, drag_at_max_N;
    double spinup_drag, t_spinup_drag, N_at_spinup_drag;
    double springback_drag, t_springback, N_at_springback;
    double max_abs_Fy, t_max_Fy, N_at_max_Fy;
    double drag_ratio;
    double max_stroke, t_max_stroke, max_tyre_deflection, max_strut_force;
    double strut_efficiency;
    double max_n_z, t_max_n_z;
    double t_liftoff;
    long liftoffs, bottomings;
    long stick_phases;
    double stick_time;
    long rhs_evaluations, steps;
    long jacobian_evaluations;
    long friction_evaluations;
    double wall_seconds;
} shimmy_summary;

const char *shimmy_column_name(int column);
int shimmy_column_index(const char *name);
typedef struct { size_t rows, capacity; int columns; double *data; } shimmy_timeseries;
void shimmy_timeseries_free(shimmy_timeseries *ts);
typedef int (*shimmy_progress_fn)(void *user, double t, double t_end);
typedef struct {
    shimmy_timeseries *series;
    shimmy_progress_fn progress;
    void *progress_user;
} shimmy_sim_options;

int shimmy_simulate(const shimmy_config *cfg, const shimmy_sim_options *options,
                    shimmy_summary *summary, shimmy_error *err);

typedef struct shimmy_model shimmy_model;
typedef struct shimmy_sim shimmy_sim;
int shimmy_model_make(const shimmy_config *cfg, shimmy_model **out, shimmy_error *err);
void shimmy_model_delete(shimmy_model *model);
int shimmy_sim_make(const shimmy_model *model, shimmy_sim **out, shimmy_error *err);
void shimmy_sim_delete(shimmy_sim *sim);
int shimmy_sim_reset(shimmy_sim *sim, shimmy_error *err);
int shimmy_sim_reset_state(shimmy_sim *sim, double t, const double *state, shimmy_error *err);
typedef int (*shimmy_sample_fn)(void *user, shimmy_sim *sim);
typedef struct { double step; shimmy_sample_fn sample; void *user; } shimmy_sampling;
int shimmy_sim_advance(shimmy_sim *sim, double t_stop, const shimmy_sampling *sampling,
                       shimmy_error *err);
int shimmy_sim_step(shimmy_sim *sim, double t_limit, shimmy_error *err);
double shimmy_sim_time(const shimmy_sim *sim);
void shimmy_sim_state(const shimmy_sim *sim, double *state);
int shimmy_sim_state_count(const shimmy_sim *sim);
int shimmy_sim_column_count(const shimmy_sim *sim);
int shimmy_sim_outputs(shimmy_sim *sim, double *row, shimmy_error *err);
int shimmy_sim_output(shimmy_sim *sim, const char *name, double *value, shimmy_error *err);
double shimmy_sim_spinup_time(const shimmy_sim *sim);
int shimmy_sim_set_input(shimmy_sim *sim, shimmy_input input, double value, shimmy_error *err);
double shimmy_sim_input(const shimmy_sim *sim, shimmy_input input);
int shimmy_sim_set_attachment(shimmy_sim *sim, double z, double vz, shimmy_error *err);
int shimmy_sim_driven(const shimmy_sim *sim);
int shimmy_sim_sample_at(shimmy_sim *sim, double t, double t_bound, shimmy_error *err);
long shimmy_sim_liftoffs(const shimmy_sim *sim);
int shimmy_sim_sticks(const shimmy_sim *sim);
long shimmy_sim_stick_phases(const shimmy_sim *sim);
double shimmy_sim_stick_time(const shimmy_sim *sim);
long shimmy_sim_bottomings(const shimmy_sim *sim);
int shimmy_sim_ode_count(const shimmy_sim *sim);
const char *shimmy_sim_ode_name(const shimmy_sim *sim, int i);
void shimmy_sim_ode_state(const shimmy_sim *sim, double *x);
int shimmy_sim_set_view(shimmy_sim *sim, double t, const double *x, shimmy_error *err);
int shimmy_sim_rates(shimmy_sim *sim, double *xdot, shimmy_error *err);
int shimmy_sim_event_count(const shimmy_sim *sim);
int shimmy_sim_event_indicators(shimmy_sim *sim, double *g, shimmy_error *err);
int shimmy_sim_event_update(shimmy_sim *sim, int *changed, shimmy_error *err);
typedef struct {
    const char *identifier;
    const char *model_name;
    int airframe_inputs;
    const char *binary;
    int fmi_version;
} shimmy_fmu_options;
const char *shimmy_fmu_binary(void);
int shimmy_fmu_export(const shimmy_config *cfg, const shimmy_fmu_options *options,
                      const char *path, shimmy_error *err);
typedef struct { long steps, rhs_evaluations, jacobian_evaluations, friction_evaluations; }
    shimmy_sim_counters;
void shimmy_sim_get_counters(const shimmy_sim *sim, shimmy_sim_counters *out);
size_t shimmy_sim_state_size(const shimmy_sim *sim);
int shimmy_sim_save(const shimmy_sim *sim, void *buf, size_t size, size_t *written,
                    shimmy_error *err);
int shimmy_sim_restore(shimmy_sim *sim, const void *buf, size_t size, shimmy_error *err);

int shimmy_write_timeseries_csv(const char *path, const shimmy_timeseries *ts, shimmy_error *err);
int shimmy_write_summary_json(const char *path, const shimmy_summary *summary,
                              const shimmy_config *cfg, const char *command, shimmy_error *err);
int shimmy_write_touchdown_plots(const char *dir, const char *csv_path, double spinup_time,
                                 const char *title, shimmy_error *err);
int shimmy_write_landing_plots(const char *dir, const char *csv_path,
                               const shimmy_summary *summary, const char *title,
                               shimmy_error *err);
int shimmy_mkdir_p(const char *path, shimmy_error *err);

typedef struct {
    int count;
    int range;
    double start, stop;
    int numeric;
    char **list;
} shimmy_values;
int shimmy_values_parse(const char *spec, shimmy_values *out, shimmy_error *err);
void shimmy_values_free(shimmy_values *values);

typedef struct shimmy_sweep shimmy_sweep;
int shimmy_sweep_create(const shimmy_config *base, const char *identity, shimmy_sweep **out,
                        shimmy_error *err);
void shimmy_sweep_free(shimmy_sweep *sweep);
int shimmy_sweep_vary(shimmy_sweep *sweep, const char *spec, shimmy_error *err);
size_t shimmy_sweep_case_count(const shimmy_sweep *sweep);
typedef int (*shimmy_sweep_case_fn)(void *user, size_t index, const shimmy_config *cfg,
                                    const shimmy_friction *friction,
                                    const shimmy_sim_options *options, shimmy_summary *summary,
                                    shimmy_error *err);
typedef void (*shimmy_sweep_progress_fn)(void *user, size_t done, size_t total,
                                         size_t done_at_start);
typedef struct {
    int jobs;
    int resume;
    int plots;
    int mpi;
    shimmy_sweep_case_fn run_case;
    void *run_case_user;
    shimmy_sweep_progress_fn progress;
    void *progress_user;
    int (*should_stop)(void *user);
    void *stop_user;
} shimmy_sweep_options;
typedef struct {
    size_t cases;
    size_t journalled_before;
    size_t run;
    size_t failed;
    size_t dropped_lines;
} shimmy_sweep_report;
int shimmy_sweep_run(const shimmy_sweep *sweep, const char *dir, const shimmy_sweep_options *options,
                     shimmy_sweep_report *report, shimmy_error *err);

const char *shimmy_mode_name(int mode);
typedef struct { double re, im; double frequency_hz; double damping_ratio; int mode; } shimmy_eigen;
typedef struct { double speed; double frequency_hz; int destabilising; int mode; } shimmy_critical;
typedef struct {
    int nspeeds, nstates;
    double *speeds;
    shimmy_eigen *eigen;
    double max_real_part;
    double speed_of_max;
    int stable;
    int ncritical;
    shimmy_critical *critical;
} shimmy_stability;
int shimmy_stability_check(const shimmy_config *cfg, shimmy_error *err);
int shimmy_stability_eigen(const shimmy_config *cfg, double V, shimmy_eigen out[],
                           int *n, shimmy_error *err);
int shimmy_stability_analyse(const shimmy_config *cfg, double speed_min, double speed_max,
                             int count, shimmy_stability *res, shimmy_error *err);
void shimmy_stability_free(shimmy_stability *res);
typedef struct {
    char key[...];
    int nvalues;
    double *values;
    shimmy_stability *res;
} shimmy_stability_map;
typedef int (*shimmy_stability_map_progress_fn)(void *user, int done, int total);
int shimmy_stability_map_compute(const shimmy_config *cfg, const char *spec, double speed_min,
                                 double speed_max, int count,
                                 shimmy_stability_map_progress_fn progress, void *progress_user,
                                 shimmy_stability_map *map, shimmy_error *err);
void shimmy_stability_map_free(shimmy_stability_map *map);
int shimmy_write_stability_files(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err);
int shimmy_write_stability_plots(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err);

/* the bifurcation analysis (its value given: the arrays below are sized by it, and the
 * compiler checks it against the header's) */
#define SHIMMY_FIELD_MAX 8
#define SHIMMY_FIELD_CLASSICAL ...
#define SHIMMY_FIELD_FRICTION ...
#define SHIMMY_FIELD_NOSEGEAR ...
#define SHIMMY_FIELD_NORMAL_FORM ...
#define SHIMMY_BRANCH_EQUILIBRIA ...
#define SHIMMY_BRANCH_CYCLES ...
#define SHIMMY_BRANCH_HOPF ...
#define SHIMMY_BRANCH_FOLD ...
#define SHIMMY_POINT_REGULAR ...
#define SHIMMY_POINT_BP ...
#define SHIMMY_POINT_LP ...
#define SHIMMY_POINT_HB ...
#define SHIMMY_POINT_UZ ...
#define SHIMMY_POINT_LPC ...
#define SHIMMY_POINT_BPC ...
#define SHIMMY_POINT_PD ...
#define SHIMMY_POINT_TR ...
#define SHIMMY_POINT_EP ...
#define SHIMMY_POINT_MX ...
const char *shimmy_field_model_name(int model);
int shimmy_field_model_parse(const char *name, int *model, shimmy_error *err);
const char *shimmy_branch_kind_name(int kind);
const char *shimmy_point_type_name(int type);
typedef struct {
    int branch;
    int label;
    int type;
    int stable;
    double par[2];
    double period;
    double norm;
    double state[SHIMMY_FIELD_MAX];
    double amplitude[SHIMMY_FIELD_MAX];
    double multiplier_re[SHIMMY_FIELD_MAX], multiplier_im[SHIMMY_FIELD_MAX];
} shimmy_bif_point;
typedef struct {
    int kind;
    int from_point;
    size_t first, count;
    int ended;
    char message[256];
} shimmy_bif_branch;
typedef struct {
    int model, n;
    char state_names[SHIMMY_FIELD_MAX][24];
    char param[2][64];
    double range[2][2];
    size_t npoints, nbranches;
    shimmy_bif_point *points;
    shimmy_bif_branch *branches;
    double auto_seconds;
    int grid_n1, grid_n2;
    double *grid_p1, *grid_p2, *grid_max_real;
} shimmy_bifurcation;
typedef int (*shimmy_bif_progress_fn)(void *user, int done, int total);
typedef struct {
    int model;
    char param[2][64];
    double start[2], stop[2];
    int cycles;
    int max_hopf;
    int ntst, ncol, nmx, itmx, itnw, nwtn, iad;
    double ds, dsmin, dsmax, epsl, epsu, epss;
    double max_period;
    int nat;
    double at[8];
    double timeout;
    shimmy_bif_progress_fn progress;
    void *progress_user;
} shimmy_bif_options;
void shimmy_bif_options_default(shimmy_bif_options *opt);
int shimmy_bif_options_set(shimmy_bif_options *opt, const char *assignment, shimmy_error *err);
int shimmy_bifurcation_run(const char *config_path, const char *const *sets, int nsets,
                           const shimmy_bif_options *opt, shimmy_bifurcation *out,
                           shimmy_error *err);
void shimmy_bifurcation_free(shimmy_bifurcation *res);
const char *shimmy_auto_program(void);
int shimmy_write_bifurcation_files(const char *dir, const shimmy_bifurcation *res,
                                   const char *config, const char *command, shimmy_error *err);
int shimmy_write_bifurcation_plots(const char *dir, const shimmy_bifurcation *res,
                                   const char *title, shimmy_error *err);

/* the package's own C (below): Ctrl-C during long calls, samples collected without Python */
int pyshimmy_interrupt_begin(void);
int pyshimmy_interrupt_end(void);
int pyshimmy_should_stop(void *user);
int pyshimmy_progress_stop(void *user, double t, double t_end);
int pyshimmy_map_progress_stop(void *user, int done, int total);
typedef struct { double *rows; size_t n, max; int status; int poll; } pyshimmy_samples;
int pyshimmy_collect(void *user, shimmy_sim *sim);

extern "Python" void pyshimmy_sweep_progress(void *user, size_t done, size_t total,
                                             size_t done_at_start);
"""

HERE = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(HERE, "_helpers.c"), encoding="utf-8") as f:
    SOURCE = f.read()

# cffi checks the structs against the header but calls functions through their declared
# parameter types (an int declared for a double would convert silently): take each function's
# address as a pointer of the type declared here, an error under -Werror if they differ.
_PROTOTYPE = re.compile(r"^(?!typedef|extern)([A-Za-z_][\w \t\*]*?[\s\*])(\w+)\(([^;]*)\);",
                        re.MULTILINE)


def prototype_checks(cdef):
    lines = ["static void pyshimmy_check_prototypes(void) __attribute__((unused));",
             "static void pyshimmy_check_prototypes(void)", "{"]
    for k, (ret, name, params) in enumerate(_PROTOTYPE.findall(cdef)):
        params = " ".join(params.split())
        lines.append("    %s(*p%d)(%s) = %s;" % (ret.strip() + " ", k, params, name))
        lines.append("    (void)p%d;" % k)
    lines.append("}")
    return "\n".join(lines) + "\n"


SOURCE += prototype_checks(CDEF)


def pkg_config(*args):
    """Flags from pkg-config for the installed libshimmy (PKG_CONFIG_PATH chooses which)."""
    try:
        out = subprocess.run(["pkg-config", *args, "shimmy"], check=True, text=True,
                             capture_output=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise SystemExit("pyshimmy: pkg-config cannot find libshimmy (install it, or set "
                         "PKG_CONFIG_PATH to its lib/pkgconfig): %s" % e)
    return shlex.split(out)


def make_builder():
    cflags = pkg_config("--cflags")
    libs = pkg_config("--libs")
    libdir = pkg_config("--variable=libdir")[0]
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    ffi.set_source(
        "pyshimmy._lib", SOURCE,
        include_dirs=[f[2:] for f in cflags if f.startswith("-I")],
        library_dirs=[f[2:] for f in libs if f.startswith("-L")],
        libraries=[f[2:] for f in libs if f.startswith("-l")],
        runtime_library_dirs=[os.path.realpath(libdir)],
        extra_compile_args=["-std=c17", "-Wall", "-Wextra", "-Werror", "-Wno-unused-parameter",
                            "-D_XOPEN_SOURCE=700"])
    return ffi


ffibuilder = make_builder()

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
