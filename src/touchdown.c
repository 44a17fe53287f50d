/* A touchdown run: the driver over the simulation (simulation.c) that samples it every
 * output_step into the time series, tracks the peaks, the loads at the axle, the energy
 * balance and the beat of y, and fills the summary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_internal.h"

#define SIM_MAX_ROWS 1e7

/* ---- peaks: running maxima of |value| refined by a parabola through three samples ---- */

typedef struct {
    double t[3], v[3], c[3]; /* c: a companion value (the vertical load at a drag peak) */
    int n;
    double max_abs, t_max, c_at_max;
} peak_tracker;

static void peak_init(peak_tracker *p)
{
    p->n = 0;
    p->max_abs = 0.0;
    p->t_max = NAN;
    p->c_at_max = NAN;
}

static void peak_add2(peak_tracker *p, double t, double v, double comp)
{
    p->t[0] = p->t[1];
    p->v[0] = p->v[1];
    p->c[0] = p->c[1];
    p->t[1] = p->t[2];
    p->v[1] = p->v[2];
    p->c[1] = p->c[2];
    p->t[2] = t;
    p->v[2] = v;
    p->c[2] = comp;
    if (p->n < 3)
        p->n++;
    if (fabs(v) > p->max_abs || isnan(p->t_max)) {
        p->max_abs = fabs(v);
        p->t_max = t;
        p->c_at_max = comp;
    }
    if (p->n < 3)
        return;
    double a = fabs(p->v[0]), b = fabs(p->v[1]), c = fabs(p->v[2]);
    int same = (p->v[0] > 0) == (p->v[1] > 0) && (p->v[1] > 0) == (p->v[2] > 0);
    double h = p->t[2] - p->t[1];
    if (same && b >= a && b >= c && fabs((p->t[1] - p->t[0]) - h) <= 1e-9 * h) {
        double curv = a - 2.0 * b + c;
        if (curv < 0.0) {
            double off = 0.5 * (a - c) / curv; /* vertex offset in steps, from the middle */
            if (fabs(off) <= 0.5) {
                double peak = b - 0.25 * (a - c) * off;
                if (peak > p->max_abs) {
                    p->max_abs = peak;
                    p->t_max = p->t[1] + off * h;
                    /* the companion on the parabola through its three samples */
                    p->c_at_max = p->c[1] + 0.5 * off * (p->c[2] - p->c[0]) +
                                  0.5 * off * off * (p->c[0] - 2.0 * p->c[1] + p->c[2]);
                }
            }
        }
    }
}

static void peak_add(peak_tracker *p, double t, double v)
{
    peak_add2(p, t, v, 0.0);
}

/* Turning points of v with hysteresis thr (a zig-zag): indices into idx, the first sample
 * excluded (it is no turn). Returns their number. */
static size_t zigzag(const double *v, size_t n, double thr, size_t *idx)
{
    int dir = 0;
    size_t imax = 0, imin = 0, ext = 0, nturn = 0;
    for (size_t i = 1; i < n; i++) {
        size_t turn = (size_t)-1;
        if (dir == 0) {
            if (v[i] > v[imax])
                imax = i;
            if (v[i] < v[imin])
                imin = i;
            if (v[imax] - v[i] > thr) {
                turn = imax;
                dir = -1;
                ext = i;
            } else if (v[i] - v[imin] > thr) {
                turn = imin;
                dir = 1;
                ext = i;
            }
        } else if (dir == 1) {
            if (v[i] > v[ext])
                ext = i;
            else if (v[ext] - v[i] > thr) {
                turn = ext;
                dir = -1;
                ext = i;
            }
        } else {
            if (v[i] < v[ext])
                ext = i;
            else if (v[i] - v[ext] > thr) {
                turn = ext;
                dir = 1;
                ext = i;
            }
        }
        if (turn != (size_t)-1 && turn > 0)
            idx[nturn++] = turn;
    }
    return nturn;
}

/* Smallest and largest of v[0..n-1], n >= 1. */
static void value_range(const double *v, size_t n, double *lo, double *hi)
{
    *lo = *hi = v[0];
    for (size_t i = 1; i < n; i++) {
        *lo = fmin(*lo, v[i]);
        *hi = fmax(*hi, v[i]);
    }
}

/* Slow envelope period of y: the swings of y larger than 5 % of its range give half-cycle
 * amplitudes; the turning points of that envelope, with a hysteresis of a quarter of its
 * range, give the period as twice their mean spacing. NaN with fewer than two turns or an
 * envelope that varies by less than 20 %. */
double sim_beat_period(const double *t, const double *y, size_t n)
{
    if (n < 5)
        return NAN;
    double lo, hi;
    value_range(y, n, &lo, &hi);
    if (!(hi > lo))
        return NAN;
    size_t *ext = malloc(n * sizeof *ext), *turn = malloc(n * sizeof *turn);
    double *at = malloc(n * sizeof *at), *av = malloc(n * sizeof *av);
    double period = NAN;
    if (!ext || !turn || !at || !av)
        goto out;
    size_t ne = zigzag(y, n, 0.05 * (hi - lo), ext), na = 0;
    for (size_t k = 1; k < ne; k++) {
        at[na] = t[ext[k]];
        av[na] = 0.5 * fabs(y[ext[k]] - y[ext[k - 1]]);
        na++;
    }
    if (na < 5)
        goto out;
    double alo, ahi;
    value_range(av, na, &alo, &ahi);
    if (!(ahi - alo > 0.2 * ahi))
        goto out;
    size_t nt = zigzag(av, na, 0.25 * (ahi - alo), turn);
    if (nt >= 2)
        period = 2.0 * (at[turn[nt - 1]] - at[turn[0]]) / (double)(nt - 1);
out:
    free(ext);
    free(turn);
    free(at);
    free(av);
    return period;
}

/* ---- the run ---- */

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Rows are SHIMMY_NCOL wide in memory whatever the model: capacity is reused across runs. */
static int store_row(shimmy_timeseries *ts, const double *row, shimmy_error *err)
{
    if (ts->rows == ts->capacity) {
        size_t cap = ts->capacity ? 2 * ts->capacity : 1024;
        double *d = realloc(ts->data, cap * SHIMMY_NCOL * sizeof *d);
        if (!d)
            return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory storing the time series");
        ts->data = d;
        ts->capacity = cap;
    }
    size_t w = (size_t)ts->columns;
    memcpy(ts->data + ts->rows * w, row, w * sizeof *row);
    ts->rows++;
    return SHIMMY_OK;
}

/* What the samples of a run gather. */
typedef struct {
    const shimmy_sim_options *opt;
    double t_end;
    peak_tracker nx, ny, nx_after, ny_after, x, y, g;
    peak_tracker N, drag, springback, Fy;                /* loads at the axle */
    peak_tracker stroke, delta, Fs, nz;                  /* the landing model's */
    double Fs_to_smax, work_at_smax;                     /* for the strut's efficiency */
    int landing;
    double e_scale, e_resid;
    double *tbuf, *ybuf;
    size_t nbuf;
    double next_progress;
    int status;              /* a sample's own failure (it stops the advance) */
    shimmy_error sample_err; /* and its message */
} run_samples;

static int on_sample(void *user, shimmy_sim *sim)
{
    run_samples *r = user;
    double row[SHIMMY_NCOL];
    r->status = shimmy_sim_outputs(sim, row, &r->sample_err);
    if (r->status)
        return 1;
    double t = row[SHIMMY_COL_T], nx = row[SHIMMY_COL_NX], ny = row[SHIMMY_COL_NY];
    double TU = row[SHIMMY_COL_KINETIC] + row[SHIMMY_COL_POTENTIAL];
    r->e_scale = fmax(r->e_scale, fmax(TU, fmax(fabs(row[SHIMMY_COL_WORK_AIRCRAFT]),
                                                row[SHIMMY_COL_FRICTION_DISSIPATION])));
    r->e_resid = fmax(r->e_resid, fabs(row[SHIMMY_COL_ENERGY_RESIDUAL]));
    peak_add(&r->nx, t, nx);
    peak_add(&r->ny, t, ny);
    peak_add(&r->x, t, row[SHIMMY_COL_X]);
    peak_add(&r->y, t, row[SHIMMY_COL_Y]);
    peak_add(&r->g, t, row[SHIMMY_COL_GAMMA]);
    double N = row[SHIMMY_COL_N], Fx = row[SHIMMY_COL_AXLE_DRAG];
    peak_add2(&r->N, t, N, Fx);
    peak_add2(&r->Fy, t, row[SHIMMY_COL_AXLE_SIDE], N);
    if (!isnan(shimmy_sim_spinup_time(sim))) {
        peak_add(&r->nx_after, t, nx);
        peak_add(&r->ny_after, t, ny);
        peak_add2(&r->springback, t, fmax(Fx, 0.0), N);
    } else {
        peak_add2(&r->drag, t, fmax(-Fx, 0.0), N);
    }
    if (r->landing) {
        double s = row[SHIMMY_COL_STROKE], Fs = row[SHIMMY_COL_STRUT_FORCE];
        r->e_scale = fmax(r->e_scale, row[SHIMMY_COL_STRUT_DISSIPATION] +
                                          row[SHIMMY_COL_TYRE_DISSIPATION]);
        double smax_before = r->stroke.max_abs;
        peak_add(&r->stroke, t, fmax(s, 0.0));
        peak_add(&r->delta, t, fmax(row[SHIMMY_COL_DELTA], 0.0));
        peak_add(&r->Fs, t, fmax(Fs, 0.0));
        peak_add(&r->nz, t, fmax(row[SHIMMY_COL_NZ], 0.0)); /* the largest, not the top-out dip */
        if (s >= smax_before) { /* still compressing to the largest stroke so far */
            const landing_model *m = &sim->sd.lm;
            r->Fs_to_smax = fmax(r->Fs_to_smax, Fs);
            r->work_at_smax = landing_air_energy(m, s) + landing_stop_energy(m, s) +
                              sim->now.s[SIM_E_STRUT] - landing_air_energy(m, m->s0) -
                              landing_stop_energy(m, m->s0);
        }
    }
    r->tbuf[r->nbuf] = t;
    r->ybuf[r->nbuf] = row[SHIMMY_COL_Y];
    r->nbuf++;
    if (r->opt->series && (r->status = store_row(r->opt->series, row, &r->sample_err)) != 0)
        return 1;
    if (r->opt->progress && t >= r->next_progress) {
        r->next_progress = t + 0.01 * r->t_end;
        if (r->opt->progress(r->opt->progress_user, t, r->t_end)) {
            r->status = shimmy_error_set(&r->sample_err, SHIMMY_EINTERRUPTED,
                                         "run stopped at t = %.6g s", t);
            return 1;
        }
    }
    return 0;
}

/* The first sample failed (M(q) not positive definite at t = 0): let CVODE meet it too, and
 * report it in its words if it fails. */
static int first_sample_failed(shimmy_sim *sim, const shimmy_run *run, int status,
                               shimmy_error *err)
{
    shimmy_error cv;
    if (shimmy_sim_advance(sim, fmin(run->output_step, run->t_end), NULL, &cv) != SHIMMY_OK) {
        if (err)
            *err = cv;
        return cv.status;
    }
    return status;
}

static void summary_fill(const run_samples *r, const shimmy_sim *sim, shimmy_summary *sum)
{
    int spun_up = !isnan(shimmy_sim_spinup_time(sim));
    sum->spinup_time = shimmy_sim_spinup_time(sim);
    sum->max_abs_nx_g = r->nx.max_abs;
    sum->t_max_nx = r->nx.t_max;
    sum->max_abs_ny_g = r->ny.max_abs;
    sum->t_max_ny = r->ny.t_max;
    sum->max_abs_nx_after_spinup_g = spun_up ? r->nx_after.max_abs : NAN;
    sum->max_abs_ny_after_spinup_g = spun_up ? r->ny_after.max_abs : NAN;
    sum->max_abs_x = r->x.max_abs;
    sum->max_abs_y = r->y.max_abs;
    sum->max_abs_gamma = r->g.max_abs;
    sum->beat_period_y = sim_beat_period(r->tbuf, r->ybuf, r->nbuf); /* the whole run, as fig. 2 */
    sum->max_N = r->N.max_abs;
    sum->t_max_N = r->N.t_max;
    sum->drag_at_max_N = r->N.c_at_max;
    sum->spinup_drag = r->drag.n ? r->drag.max_abs : NAN;
    sum->t_spinup_drag = r->drag.n ? r->drag.t_max : NAN;
    sum->N_at_spinup_drag = r->drag.n ? r->drag.c_at_max : NAN;
    sum->springback_drag = spun_up && r->springback.n ? r->springback.max_abs : NAN;
    sum->t_springback = spun_up && r->springback.n ? r->springback.t_max : NAN;
    sum->N_at_springback = spun_up && r->springback.n ? r->springback.c_at_max : NAN;
    sum->max_abs_Fy = r->Fy.max_abs;
    sum->t_max_Fy = r->Fy.t_max;
    sum->N_at_max_Fy = r->Fy.c_at_max;
    double drag = fmax(r->drag.max_abs, spun_up ? r->springback.max_abs : 0.0);
    sum->drag_ratio = r->N.max_abs > 0 ? drag / r->N.max_abs : NAN;
    sum->max_stroke = sum->t_max_stroke = sum->max_tyre_deflection = sum->max_strut_force = NAN;
    sum->strut_efficiency = sum->max_n_z = sum->t_max_n_z = sum->t_liftoff = NAN;
    sum->liftoffs = sum->bottomings = 0;
    if (r->landing) {
        sum->max_stroke = r->stroke.max_abs;
        sum->t_max_stroke = r->stroke.t_max;
        sum->max_tyre_deflection = r->delta.max_abs;
        sum->max_strut_force = r->Fs.max_abs;
        double denom = r->Fs_to_smax * r->stroke.max_abs;
        sum->strut_efficiency = denom > 0 ? r->work_at_smax / denom : NAN;
        sum->max_n_z = r->nz.max_abs;
        sum->t_max_n_z = r->nz.t_max;
        sum->t_liftoff = sim->now.t_liftoff;
        sum->liftoffs = (long)sim->now.liftoffs;
        sum->bottomings = (long)sim->now.bottomings;
    }
    sum->stick_phases = shimmy_sim_stick_phases(sim);
    sum->stick_time = shimmy_sim_stick_time(sim);
    sum->energy_error = r->e_scale > 0 ? r->e_resid / r->e_scale : 0.0;
    shimmy_sim_counters c;
    shimmy_sim_get_counters(sim, &c);
    sum->steps = c.steps;
    sum->rhs_evaluations = c.rhs_evaluations;
    sum->jacobian_evaluations = c.jacobian_evaluations;
    sum->friction_evaluations = c.friction_evaluations;
}

int touchdown_run(const shimmy_model *model, const shimmy_sim_options *options, int dq_jacobian,
                  shimmy_summary *summary, shimmy_error *err)
{
    double wall0 = now_seconds();
    static const shimmy_sim_options no_options;
    const shimmy_config *cfg = shimmy_model_config(model);
    const shimmy_run *run = &cfg->run;
    /* rows are buffered: bound their number before converting it to size_t */
    if (!(run->t_end / run->output_step <= SIM_MAX_ROWS))
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "%s: [run] t_end = %g s with output_step = %g s gives %.3g output "
                                "rows: expected at most %g (raise run.output_step or lower "
                                "run.t_end)",
                                cfg->source[0] ? cfg->source : "the configuration", run->t_end,
                                run->output_step, run->t_end / run->output_step,
                                (double)SIM_MAX_ROWS);
    run_samples r;
    memset(&r, 0, sizeof r);
    r.opt = options ? options : &no_options;
    r.t_end = run->t_end;
    peak_init(&r.nx);
    peak_init(&r.ny);
    peak_init(&r.nx_after);
    peak_init(&r.ny_after);
    peak_init(&r.x);
    peak_init(&r.y);
    peak_init(&r.g);
    peak_tracker *loads[] = {&r.N, &r.drag, &r.springback, &r.Fy, &r.stroke, &r.delta, &r.Fs, &r.nz};
    for (size_t i = 0; i < sizeof loads / sizeof *loads; i++)
        peak_init(loads[i]);
    r.landing = model->landing;
    if (r.opt->series) {
        r.opt->series->rows = 0; /* the rows of this run only; capacity is reused */
        r.opt->series->columns = model->landing ? SHIMMY_NCOL : SHIMMY_NCOL_GEAR;
    }
    size_t nout = (size_t)ceil(run->t_end / run->output_step - 1e-9);
    r.tbuf = malloc((nout + 2) * sizeof *r.tbuf);
    r.ybuf = malloc((nout + 2) * sizeof *r.ybuf);
    shimmy_sim *sim = NULL;
    int status = r.tbuf && r.ybuf ? SHIMMY_OK
                                  : shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    if (!status)
        status = shimmy_sim_make(model, &sim, err);
    if (!status && dq_jacobian) {
        sim_use_dq_jacobian(sim, 1);
        status = shimmy_sim_reset(sim, err);
    }
    if (!status) {
        r.e_scale = fabs(sim_initial_energy(sim));
        if (on_sample(&r, sim)) {
            if (err)
                *err = r.sample_err;
            status = r.status == SHIMMY_ESOLVER ? first_sample_failed(sim, run, r.status, err)
                                                : r.status;
        }
    }
    if (!status) {
        shimmy_sampling sampling = {run->output_step, on_sample, &r};
        status = shimmy_sim_advance(sim, run->t_end, &sampling, err);
        if (status == SHIMMY_EINTERRUPTED && r.status) { /* the sample's own failure */
            status = r.status;
            if (err)
                *err = r.sample_err;
        }
    }
    if (!status && summary) {
        summary_fill(&r, sim, summary);
        summary->wall_seconds = now_seconds() - wall0;
    }
    shimmy_sim_delete(sim);
    free(r.tbuf);
    free(r.ybuf);
    return status;
}

int shimmy_simulate_model(const shimmy_model *model, const shimmy_sim_options *options,
                          shimmy_summary *summary, shimmy_error *err)
{
    return touchdown_run(model, options, 0, summary, err);
}

int shimmy_simulate_prepared(const shimmy_config *cfg, const shimmy_friction *friction,
                             const shimmy_sim_options *options, shimmy_summary *summary,
                             shimmy_error *err)
{
    if (!friction)
        return shimmy_error_set(err, SHIMMY_EINVAL, "simulate: no prepared friction law");
    shimmy_model *model = NULL;
    int status = shimmy_model_make_with_friction(cfg, friction, &model, err);
    if (!status)
        status = touchdown_run(model, options, 0, summary, err);
    shimmy_model_delete(model);
    return status;
}

int shimmy_simulate(const shimmy_config *cfg, const shimmy_sim_options *options,
                    shimmy_summary *summary, shimmy_error *err)
{
    shimmy_model *model = NULL; /* the law for the loads of this run alone */
    int status = model_make(cfg, NULL, 0, &model, err);
    if (!status)
        status = touchdown_run(model, options, 0, summary, err);
    shimmy_model_delete(model);
    return status;
}
