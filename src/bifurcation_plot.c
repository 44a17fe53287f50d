/* Figures of a bifurcation analysis (docs/bifurcation.md), drawn by gnuplot from the files
 * that shimmy_write_bifurcation_files wrote. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"
#include "shimmy.h"

enum { SCRIPT_MAX = 65536, PANELS_MAX = 4 };

typedef struct {
    char *s;
    size_t n;
    int overflow;
} script;

static void add(script *sc, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void add(script *sc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = sc->n < SCRIPT_MAX ? vsnprintf(sc->s + sc->n, SCRIPT_MAX - sc->n, fmt, ap) : -1;
    va_end(ap);
    if (k < 0 || sc->n + (size_t)k >= SCRIPT_MAX)
        sc->overflow = 1;
    else
        sc->n += (size_t)k;
}

/* Run the script (gnuplot draws tmp, renamed onto png) and free it. */
static int draw(script *sc, const char *tmp, const char *png, shimmy_error *err)
{
    int rc = SHIMMY_OK;
    if (sc->overflow) {
        rc = shimmy_error_set(err, SHIMMY_EINVAL, "bifurcation plot: script too long");
    } else {
        const char *tmps[1] = {tmp}, *pngs[1] = {png};
        rc = shimmy_gnuplot_commit(sc->s, 1, tmps, pngs, err);
    }
    free(sc->s);
    return rc;
}

/* The states drawn: the coordinates (not their rates), at most PANELS_MAX. */
static int panels(const shimmy_bifurcation *r, int which[PANELS_MAX])
{
    int np = 0;
    for (int i = 0; i < r->n && np < PANELS_MAX; i++) {
        size_t len = strlen(r->state_names[i]);
        if (len < 4 || strcmp(r->state_names[i] + len - 4, "_dot") != 0)
            which[np++] = i;
    }
    return np;
}

/* The curve of branch b, stable or not, in one panel: what = "S" (a steady state's value),
 * "S+A" or "S-A" (a cycle's extremes), "R" (the largest real part), "T" (the period). */
static void curve(script *sc, const char *q, size_t b, int stable, const char *what,
                  const char *lc, const char *title, int *first)
{
    /* the unstable style runs through the whole branch, the stable one over it: no gap where
     * the stability changes between two points */
    add(sc, "%s%s every ::1 using 5:(($1 == %zu && ($4 == 1 || %d == 0)) ? %s : NaN) with lines "
            "lw 2 dt %d lc rgb '%s' title '%s'",
        *first ? "" : ", ", q, b, stable, what, stable ? 1 : 2, lc, title);
    *first = 0;
}

/* The panel's y range from the values it draws, padded (a constant would be an empty range). */
static void y_range(script *sc, const shimmy_bifurcation *r, int state, char mode)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < r->npoints; k++) {
        const shimmy_bif_point *p = &r->points[k];
        int kind = r->branches[p->branch].kind, cyc = kind == SHIMMY_BRANCH_CYCLES;
        double v[2] = {NAN, NAN};
        if (kind > SHIMMY_BRANCH_CYCLES)
            continue;
        if (mode == 'T')
            v[0] = cyc ? p->period : NAN;
        else if (mode == 'R')
            v[0] = cyc ? NAN : p->multiplier_re[0];
        else
            v[0] = p->state[state] + p->amplitude[state], v[1] = p->state[state] - p->amplitude[state];
        for (int j = 0; j < 2; j++)
            if (isfinite(v[j]))
                lo = fmin(lo, v[j]), hi = fmax(hi, v[j]);
    }
    if (!(hi >= lo))
        lo = -1, hi = 1;
    double pad = fmax(0.05 * (hi - lo), 1e-3 * fmax(fabs(hi), fabs(lo)) + 1e-300);
    add(sc, "set yrange [%.9g:%.9g]\n", lo - pad, hi + pad);
}

/* One panel over p1: every branch, stable solid and unstable dashed, special points marked.
 * S, A, R are the columns of the state, its amplitude and the largest real part. */
static void panel(script *sc, const shimmy_bifurcation *r, const char *q, const char *ylabel,
                  char mode)
{
    add(sc, "set ylabel '%s'\nplot ", ylabel);
    int first = 1, titled_eq = 0, titled_cy = 0;
    for (size_t b = 0; b < r->nbranches; b++) {
        int kind = r->branches[b].kind, cyc = kind == SHIMMY_BRANCH_CYCLES;
        if (kind > SHIMMY_BRANCH_CYCLES || (mode == 'T' && !cyc) || (mode == 'R' && cyc))
            continue;
        for (int st = 0; st <= 1; st++) {
            int *titled = cyc ? &titled_cy : &titled_eq;
            const char *t = *titled & (1 << st) ? "" : cyc ? (st ? "cycles, stable" : "unstable")
                                                       : (st ? "steady states, stable"
                                                             : "unstable");
            *titled |= 1 << st;
            const char *lc = cyc ? "#1f77b4" : "black";
            if (mode == 'T' || mode == 'R')
                curve(sc, q, b, st, mode == 'T' ? "column(T)" : "column(R)", lc, t, &first);
            else if (!cyc)
                curve(sc, q, b, st, "column(S)", lc, t, &first);
            else {
                curve(sc, q, b, st, "column(S) + column(A)", lc, t, &first);
                curve(sc, q, b, st, "column(S) - column(A)", lc, "", &first);
            }
        }
    }
    static const char *const marks[][3] = {{"HB", "7", "#d62728"}, {"LP", "9", "#2ca02c"},
                                           {"PD", "5", "#9467bd"}, {"TR", "13", "#ff7f0e"},
                                           {"BP", "4", "#8c564b"}};
    const char *y = mode == 'T' ? "column(T)" : mode == 'R' ? "column(R)" : "column(S)";
    for (int m = 0; m < 5; m++)
        add(sc, "%s%s every ::1 using 5:((strcol(3) eq '%s' && (strcol(2) eq 'cycles' || "
                "strcol(2) eq 'equilibria')) ? %s%s : NaN) with points pt %s ps 1.4 "
                "lc rgb '%s' title '%s'",
            first ? "" : ", ", q, marks[m][0], y,
            mode == 0 ? " + (strcol(2) eq 'cycles' ? column(A) : 0)" : "", marks[m][1],
            marks[m][2], marks[m][0]),
            first = 0;
    add(sc, "\nunset key\n"); /* the first panel's key serves all */
}

static int plot_branches(const char *dir, const shimmy_bifurcation *r, const char *title,
                         shimmy_error *err)
{
    char csv[4200], png[4200], tmp[4300], qc[8600], qt[8700], qtitle[600];
    snprintf(csv, sizeof csv, "%s/bifurcation.csv", dir);
    snprintf(png, sizeof png, "%s/bifurcation.png", dir);
    if (io_temp_name(png, tmp, sizeof tmp) || shimmy_gnuplot_quote(qc, sizeof qc, csv) ||
        shimmy_gnuplot_quote(qt, sizeof qt, tmp) ||
        shimmy_gnuplot_quote(qtitle, sizeof qtitle, title))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path or title too long for the plot",
                                dir);
    int which[PANELS_MAX], np = panels(r, which), cycles = 0;
    for (size_t b = 0; b < r->nbranches; b++)
        cycles += r->branches[b].kind == SHIMMY_BRANCH_CYCLES;
    int rows = np + 1 + (cycles > 0);
    script sc = {malloc(SCRIPT_MAX), 0, 0};
    if (!sc.s)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    add(&sc, "set terminal pngcairo size 1000,%d font ',10' noenhanced\nset output %s\n"
             "set datafile separator ','\nset multiplot layout %d,1 title %s\n"
             "set grid\nset key outside right\nset xlabel '%s'\nset xrange [%.9g:%.9g]\n"
             "set lmargin at screen 0.12\nset rmargin at screen 0.78\nset format y '%%.4g'\n",
        250 * rows + 60, qt, rows, qtitle, r->param[0],
        fmin(r->range[0][0], r->range[0][1]), fmax(r->range[0][0], r->range[0][1]));
    for (int k = 0; k < np; k++) {
        char label[96];
        snprintf(label, sizeof label, "%s (cycles: extremes)", r->state_names[which[k]]);
        add(&sc, "S = %d\nA = %d\n", 9 + which[k], 9 + r->n + which[k]);
        y_range(&sc, r, which[k], 0);
        panel(&sc, r, qc, label, 0);
    }
    add(&sc, "R = %d\nT = 7\n", 9 + 2 * r->n);
    y_range(&sc, r, 0, 'R');
    panel(&sc, r, qc, "largest real part of the eigenvalues, 1/s", 'R');
    if (cycles) {
        y_range(&sc, r, 0, 'T');
        panel(&sc, r, qc, "period of the cycles, s", 'T');
    }
    add(&sc, "unset multiplot\nset output\n");
    return draw(&sc, tmp, png, err);
}

static int plot_plane(const char *dir, const shimmy_bifurcation *r, const char *title,
                      shimmy_error *err)
{
    char csv[4200], grid[4200], png[4200], tmp[4300], qc[8600], qg[8600], qt[8700], qtitle[600];
    snprintf(csv, sizeof csv, "%s/bifurcation.csv", dir);
    snprintf(grid, sizeof grid, "%s/bifurcation_grid.csv", dir);
    snprintf(png, sizeof png, "%s/bifurcation_2p.png", dir);
    if (io_temp_name(png, tmp, sizeof tmp) || shimmy_gnuplot_quote(qc, sizeof qc, csv) ||
        shimmy_gnuplot_quote(qg, sizeof qg, grid) ||
        shimmy_gnuplot_quote(qt, sizeof qt, tmp) || shimmy_gnuplot_quote(qtitle, sizeof qtitle,
                                                                          title))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path or title too long for the plot",
                                dir);
    double hx = 0.5 * fabs(r->grid_p1[r->grid_n1 - 1] - r->grid_p1[0]) / (r->grid_n1 - 1);
    double hy = 0.5 * fabs(r->grid_p2[r->grid_n2 - 1] - r->grid_p2[0]) / (r->grid_n2 - 1);
    script sc = {malloc(SCRIPT_MAX), 0, 0};
    if (!sc.s)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    add(&sc, "set terminal pngcairo size 1000,700 font ',10' noenhanced\nset output %s\n"
             "set datafile separator ','\nset title %s\nset grid\nset key outside right\n"
             "set xlabel '%s'\nset ylabel '%s'\nset style fill solid noborder\n"
             "set xrange [%.9g:%.9g]\nset yrange [%.9g:%.9g]\n"
             "plot %s every ::1 using 1:($4 == 1 ? $2 : NaN):(%.9g):(%.9g) with boxxyerror "
             "lc rgb '#a0d8a0' title 'steady state stable', "
             "%s every ::1 using 1:($4 == 0 ? $2 : NaN):(%.9g):(%.9g) with boxxyerror "
             "lc rgb '#f0a0a0' title 'unstable'",
        qt, qtitle, r->param[0], r->param[1], fmin(r->grid_p1[0], r->grid_p1[r->grid_n1 - 1]),
        fmax(r->grid_p1[0], r->grid_p1[r->grid_n1 - 1]), r->grid_p2[0],
        r->grid_p2[r->grid_n2 - 1], qg, hx, hy, qg, hx, hy);
    int first_hopf = 1, first_fold = 1;
    for (size_t b = 0; b < r->nbranches; b++) {
        int kind = r->branches[b].kind, hopf = kind == SHIMMY_BRANCH_HOPF;
        if (kind != SHIMMY_BRANCH_HOPF && kind != SHIMMY_BRANCH_FOLD)
            continue;
        int *first = hopf ? &first_hopf : &first_fold;
        add(&sc, ", %s every ::1 using 5:($1 == %zu ? $6 : NaN) with lines lw 2 lc rgb '%s' "
                 "title '%s'",
            qc, b, hopf ? "black" : "#1f77b4", *first ? (hopf ? "Hopf points" : "folds") : "");
        *first = 0;
    }
    add(&sc, ", %s every ::1 using 5:((strcol(2) eq 'hopf_curve' || strcol(2) eq 'fold_curve') "
             "&& strcol(3) ne '' && strcol(3) ne 'EP' && strcol(3) ne 'UZ' && strcol(3) ne '?\?' ? "
             "$6 : NaN):3 with labels point pt 7 ps 1.2 lc rgb '#d62728' offset 1,1 "
             "title 'codimension two'\nset output\n", qc);
    return draw(&sc, tmp, png, err);
}

int shimmy_write_bifurcation_plots(const char *dir, const shimmy_bifurcation *res,
                                   const char *title, shimmy_error *err)
{
    shimmy_error local;
    if (!err)
        err = &local;
    if (!res->nbranches)
        return shimmy_error_set(err, SHIMMY_EINVAL, "bifurcation plots: an empty analysis");
    char t[256];
    snprintf(t, sizeof t, "%s", title ? title : "");
    if (!title)
        snprintf(t, sizeof t, "bifurcation diagram: %s model", shimmy_field_model_name(res->model));
    int rc = plot_branches(dir, res, t, err);
    if (!rc && res->grid_n1 > 0)
        rc = plot_plane(dir, res, t, err);
    return rc;
}
