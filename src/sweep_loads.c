/* The loads of a landing sweep (docs/landing.md): every case's spin-up, spring-back and
 * peak-vertical points in the drag-vertical plane with their convex envelope, the design loads
 * with the case that gives each, and the figure. Files appear complete (temporary, rename). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"
#include "sweep_internal.h"

enum { LOADS_KINDS = 3 };
static const char *const kind_names[LOADS_KINDS] = {"spin-up", "spring-back", "peak vertical"};

typedef struct {
    double N, D; /* vertical load, drag at the axle (forward positive), N */
    size_t c;
    int kind;
} load_point;

/* The points of the cases that ran: spin-up drag rearward, spring-back forward. */
static size_t load_points(const shimmy_sweep *s, const case_result *res, load_point *p)
{
    size_t n = 0;
    for (size_t c = 0; c < s->ncases; c++) {
        const shimmy_summary *m = &res[c].summary;
        if (res[c].status != SHIMMY_OK)
            continue;
        double N[LOADS_KINDS] = {m->N_at_spinup_drag, m->N_at_springback, m->max_N};
        double D[LOADS_KINDS] = {-m->spinup_drag, m->springback_drag, m->drag_at_max_N};
        for (int k = 0; k < LOADS_KINDS; k++)
            if (isfinite(N[k]) && isfinite(D[k]))
                p[n++] = (load_point){N[k], D[k], c, k};
    }
    return n;
}

static int by_position(const void *a, const void *b)
{
    const load_point *p = a, *q = b;
    if (p->N != q->N)
        return p->N < q->N ? -1 : 1;
    return p->D < q->D ? -1 : p->D > q->D;
}

static double cross(const load_point *o, const load_point *a, const load_point *b)
{
    return (a->N - o->N) * (b->D - o->D) - (a->D - o->D) * (b->N - o->N);
}

/* Convex hull of p (sorted in place), counter-clockwise into h (2 n + 1 slots), closed. */
static size_t envelope(load_point *p, size_t n, load_point *h)
{
    qsort(p, n, sizeof *p, by_position); /* stable enough: equal points are one corner */
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        while (k >= 2 && cross(&h[k - 2], &h[k - 1], &p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    for (size_t i = n - 1, lo = k + 1; i-- > 0;) {
        while (k >= lo && cross(&h[k - 2], &h[k - 1], &p[i]) <= 0)
            k--;
        h[k++] = p[i];
    }
    return k; /* the last point repeats the first */
}

static void case_values(FILE *f, const shimmy_sweep *s, size_t c)
{
    for (int a = 0; a < s->naxes; a++)
        fprintf(f, ",%s", shimmy_sweep_case_value(s, c, a));
}

enum { DESIGN_LOADS = 4 };
static const char *const design_names[DESIGN_LOADS] = {
    "vertical", "spin-up drag (rearward)", "spring-back drag (forward)", "side"};

/* Design load `which` of a summary: its value, the vertical load then, its time. */
static void design_load(const shimmy_summary *m, int which, double out[3])
{
    const double v[DESIGN_LOADS][3] = {{m->max_N, m->max_N, m->t_max_N},
                                       {m->spinup_drag, m->N_at_spinup_drag, m->t_spinup_drag},
                                       {m->springback_drag, m->N_at_springback, m->t_springback},
                                       {m->max_abs_Fy, m->N_at_max_Fy, m->t_max_Fy}};
    for (int i = 0; i < 3; i++)
        out[i] = v[which][i];
}

/* The case giving the largest of load `which`, or (size_t)-1. Values within 1e-6 of each
 * other (the integrator's tolerance: the vertical load does not feel the friction, but its
 * sampled peak does in the seventh digit) count as equal: the first case names them. */
static size_t largest(const shimmy_sweep *s, const case_result *res, int which)
{
    size_t best = (size_t)-1;
    double bv = -INFINITY;
    for (size_t c = 0; c < s->ncases; c++) {
        double v[3];
        design_load(&res[c].summary, which, v);
        if (res[c].status == SHIMMY_OK && isfinite(v[0]) &&
            (best == (size_t)-1 || v[0] > bv + 1e-6 * fabs(bv))) {
            bv = v[0];
            best = c;
        }
    }
    return best;
}

/* dir/design_loads.csv: the largest of each load, its vertical load and time, its case. */
static int write_design(const shimmy_sweep *s, const char *dir, const case_result *res,
                        shimmy_error *err)
{
    char path[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/design_loads.csv", dir);
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    fputs("load,value_N,vertical_N,time_s,case", f);
    for (int a = 0; a < s->naxes; a++)
        fprintf(f, ",%s", s->axis[a].key);
    fputc('\n', f);
    for (int w = 0; w < DESIGN_LOADS; w++) {
        size_t c = largest(s, res, w);
        if (c == (size_t)-1)
            continue;
        double v[3];
        design_load(&res[c].summary, w, v);
        fprintf(f, "%s", design_names[w]);
        for (int i = 0; i < 3; i++) {
            fputc(',', f);
            shimmy_fprint_double(f, v[i]);
        }
        fprintf(f, ",%zu", c);
        case_values(f, s, c);
        fputc('\n', f);
    }
    return shimmy_file_commit(f, tmp, path, err);
}

/* dir/loads.csv: every point, and whether it is a corner of the envelope. */
static int write_points(const shimmy_sweep *s, const char *dir, const load_point *p, size_t n,
                        const load_point *h, size_t nh, shimmy_error *err)
{
    char path[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/loads.csv", dir);
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    fputs("case,point,vertical_N,drag_N,envelope", f);
    for (int a = 0; a < s->naxes; a++)
        fprintf(f, ",%s", s->axis[a].key);
    fputc('\n', f);
    for (size_t i = 0; i < n; i++) {
        int corner = 0;
        for (size_t j = 0; j + 1 < nh; j++)
            corner |= h[j].c == p[i].c && h[j].kind == p[i].kind;
        fprintf(f, "%zu,%s,", p[i].c, kind_names[p[i].kind]);
        shimmy_fprint_double(f, p[i].N);
        fputc(',', f);
        shimmy_fprint_double(f, p[i].D);
        fprintf(f, ",%d", corner);
        case_values(f, s, p[i].c);
        fputc('\n', f);
    }
    return shimmy_file_commit(f, tmp, path, err);
}

/* dir/loads_envelope.png: the points by kind, the envelope, 25 % of the vertical load. */
static int plot_envelope(const char *dir, const load_point *p, size_t n, const load_point *h,
                         size_t nh, shimmy_error *err)
{
    char png[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32], qtmp[2 * sizeof tmp + 2];
    snprintf(png, sizeof png, "%s/loads_envelope.png", dir);
    if (io_temp_name(png, tmp, sizeof tmp))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", png);
    if (strpbrk(dir, "\n\r") || shimmy_gnuplot_quote(qtmp, sizeof qtmp, tmp) != SHIMMY_OK)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: a line break in the directory name", dir);
    sweep_text t = {0};
    for (int k = 0; k < LOADS_KINDS; k++) {
        sweep_text_printf(&t, "$k%d << EOD\n", k);
        for (size_t i = 0; i < n; i++)
            if (p[i].kind == k)
                sweep_text_printf(&t, "%.17g %.17g\n", 1e-3 * p[i].N, 1e-3 * p[i].D);
        sweep_text_printf(&t, "EOD\n");
    }
    sweep_text_printf(&t, "$hull << EOD\n");
    for (size_t i = 0; i < nh; i++)
        sweep_text_printf(&t, "%.17g %.17g\n", 1e-3 * h[i].N, 1e-3 * h[i].D);
    sweep_text_printf(&t,
                      "EOD\nset terminal pngcairo size 900,700 font ',10'\nset output %s\n"
                      "set title 'Landing loads at the axle: every case and their envelope'\n"
                      "set xlabel 'vertical load N, kN'\nset ylabel 'drag, kN (forward > 0)'\n"
                      "set grid\nset key outside right top\nset xrange [0:*]\n"
                      "plot $hull using 1:2 with filledcurves closed fs transparent solid 0.12 "
                      "lc rgb '#1f77b4' title 'envelope', $hull using 1:2 with lines lw 1.5 "
                      "lc rgb '#1f77b4' notitle, "
                      "$k0 using 1:2 with points pt 7 ps 1.1 lc rgb '#d62728' title 'spin-up', "
                      "$k1 using 1:2 with points pt 5 ps 1.1 lc rgb '#2ca02c' title "
                      "'spring-back', $k2 using 1:2 with points pt 9 ps 1.2 lc rgb 'black' "
                      "title 'peak vertical', 0.25 * x with lines dt 2 lc rgb 'gray40' "
                      "title '25 %% of vertical', -0.25 * x with lines dt 2 lc rgb 'gray40' "
                      "notitle\nset output\n",
                      qtmp);
    if (t.bad) {
        free(t.p);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "loads plot: out of memory");
    }
    const char *tmps[1] = {tmp}, *pngs[1] = {png};
    int rc = shimmy_gnuplot_commit(t.p, 1, tmps, pngs, err);
    free(t.p);
    return rc;
}

int sweep_write_loads(const shimmy_sweep *s, const char *dir, const case_result *res, int plots,
                      shimmy_error *err)
{
    if (s->base.contact.load != SHIMMY_LOAD_LANDING)
        return SHIMMY_OK;
    size_t cap = LOADS_KINDS * s->ncases + 1;
    load_point *p = malloc(cap * sizeof *p), *q = malloc(cap * sizeof *q);
    load_point *h = malloc((2 * cap + 2) * sizeof *h);
    if (!p || !q || !h) {
        free(p);
        free(q);
        free(h);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep loads: out of memory");
    }
    size_t n = load_points(s, res, p); /* in case order; the envelope sorts a copy */
    memcpy(q, p, n * sizeof *p);
    size_t nh = n ? envelope(q, n, h) : 0;
    free(q);
    int rc = write_design(s, dir, res, err);
    if (!rc)
        rc = write_points(s, dir, p, n, h, nh, err);
    if (!rc && plots && n)
        rc = plot_envelope(dir, p, n, h, nh, err);
    free(p);
    free(h);
    return rc;
}
