/* sweep.csv and the plots of a sweep, from the results gathered from the journals. Every file
 * appears complete: written under a temporary name and renamed (gnuplot writes its own). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io_internal.h"
#include "summary_fields.h"
#include "sweep_internal.h"

static void csv_quoted(FILE *f, const char *t)
{
    fputc('"', f);
    for (; *t; t++) {
        if (*t == '"')
            fputc('"', f);
        fputc(*t == '\n' || *t == '\r' ? ' ' : *t, f);
    }
    fputc('"', f);
}

static void csv_cell(FILE *f, const char *t)
{
    if (strpbrk(t, ",\"\n\r"))
        csv_quoted(f, t);
    else
        fputs(t, f);
}

/* One row: case, the varied values, the summary (nan for a failed case), the status. */
static void csv_row(FILE *f, const shimmy_sweep *s, size_t c, const case_result *r)
{
    fprintf(f, "%zu", c);
    for (int a = 0; a < s->naxes; a++) {
        fputc(',', f);
        csv_cell(f, shimmy_sweep_case_value(s, c, a));
    }
    int ok = r->status == SHIMMY_OK;
    for (int i = 0; i < SUMMARY_NFIELDS; i++) {
        if (!ok)
            fputs(",nan", f);
        else if (summary_fields[i].kind == SUMMARY_DOUBLE) {
            fputc(',', f);
            shimmy_fprint_double(f, summary_field_value(&r->summary, i));
        } else
            fprintf(f, ",%ld", sweep_summary_long_get(&r->summary, i));
    }
    if (ok) {
        fputs(",ok\n", f);
        return;
    }
    fputc(',', f);
    char st[SHIMMY_MESSAGE_MAX + 64];
    snprintf(st, sizeof st, "%s: %s", shimmy_status_string(r->status),
             r->message ? r->message : "");
    csv_quoted(f, st);
    fputc('\n', f);
}

int sweep_write_csv(const shimmy_sweep *s, const char *dir, const case_result *res,
                    shimmy_error *err)
{
    char path[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    fputs("case", f);
    for (int a = 0; a < s->naxes; a++) {
        fputc(',', f);
        csv_cell(f, s->axis[a].key);
    }
    for (int i = 0; i < SUMMARY_NFIELDS; i++)
        fprintf(f, ",%s", summary_fields[i].name);
    fputs(",status\n", f);
    for (size_t c = 0; c < s->ncases; c++)
        csv_row(f, s, c, &res[c]);
    return shimmy_file_commit(f, tmp, path, err);
}

static void text_value(sweep_text *t, double x)
{
    if (isfinite(x))
        sweep_text_printf(t, " %.17g", x);
    else
        sweep_text_printf(t, " nan");
}

/* Value i of a case, NaN for a failed case. */
static double result_value(const case_result *r, int i)
{
    return r->status == SHIMMY_OK ? summary_field_value(&r->summary, i) : NAN;
}

/* Range of panel i: an explicit one for a constant value (gnuplot warns on an empty range),
 * an empty panel with a note when no case has a finite value (returns 0: nothing to plot). */
static int plot_range(sweep_text *t, const shimmy_sweep *s, const case_result *res, int i,
                      char axis)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t c = 0; c < s->ncases; c++) {
        double v = result_value(&res[c], i);
        if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
    }
    const char *r = axis == 'y' ? "yrange" : "cbrange";
    if (!(lo <= hi) && axis == 'c') {
        sweep_text_printf(t, "set multiplot next\n"); /* no finite value: an empty place */
        return 0;
    }
    if (!(lo <= hi)) {
        sweep_text_printf(t, "set label 1 'no finite value' at graph 0.5, 0.5 center\n"
                             "set xrange [0:1]\nset yrange [0:1]\nplot -1 notitle\nunset label 1\n"
                             "set autoscale x\nset autoscale y\n");
        return 0;
    }
    if (lo == hi) {
        double d = lo != 0 ? 0.05 * fabs(lo) : 1;
        sweep_text_printf(t, "set %s [%.17g:%.17g]\n", r, lo - d, hi + d);
    } else {
        sweep_text_printf(t, "set autoscale %s\n", axis == 'y' ? "y" : "cb");
    }
    return 1;
}

/* Values evenly spaced and increasing: a heat map's pixels can sit at the values. */
static int evenly_spaced(const sweep_axis *ax)
{
    if (ax->count < 2)
        return 1;
    double d = (ax->value[ax->count - 1] - ax->value[0]) / (ax->count - 1);
    if (!(d > 0))
        return 0;
    for (int k = 1; k < ax->count; k++)
        if (fabs(ax->value[k] - ax->value[k - 1] - d) > 1e-6 * d)
            return 0;
    return 1;
}

/* The data block: a row per case, the coordinates (or indices) then the summary values; and
 * tic labels where the values cannot be coordinates (text, or uneven for a map). */
static void plot_data(sweep_text *t, const shimmy_sweep *s, const case_result *res,
                      const int *as_coordinate)
{
    sweep_text_printf(t, "set datafile missing 'nan'\n$d << EOD\n");
    for (size_t c = 0; c < s->ncases; c++) {
        for (int a = 0; a < s->naxes; a++) {
            int k = sweep_case_digit(s, c, a);
            text_value(t, as_coordinate[a] ? s->axis[a].value[k] : (double)k);
        }
        for (int i = 0; i < SUMMARY_NFIELDS; i++)
            text_value(t, result_value(&res[c], i));
        sweep_text_printf(t, "\n");
    }
    sweep_text_printf(t, "EOD\n");
    for (int a = 0; a < s->naxes; a++)
        if (!as_coordinate[a]) {
            sweep_text_printf(t, "set %ctics noenhanced (", a == 0 ? 'x' : 'y');
            for (int k = 0; k < s->axis[a].count; k++) {
                char label[2 * SHIMMY_VALUE_MAX + 2];
                shimmy_gnuplot_quote(label, sizeof label, s->axis[a].text[k]);
                sweep_text_printf(t, "%s%s %d", k ? ", " : "", label, k);
            }
            sweep_text_printf(t, ")\n");
        }
}

/* The summary fields with a finite value in some case (a given load's sweep has no landing
 * values): their indices into shown, their number returned. */
static int shown_fields(const shimmy_sweep *s, const case_result *res, int *shown)
{
    int n = 0;
    for (int i = 0; i < SUMMARY_NFIELDS; i++) {
        int any = 0;
        for (size_t c = 0; c < s->ncases && !any; c++)
            any = isfinite(result_value(&res[c], i));
        if (any || i == 0)
            shown[n++] = i;
    }
    return n;
}

/* 1 varied key: a panel per summary value against the key. */
static void plot_lines(sweep_text *t, const shimmy_sweep *s, const case_result *res,
                       const char *qtmp)
{
    int shown[SUMMARY_NFIELDS], nshown = shown_fields(s, res, shown);
    int first = s->naxes + 1, rows = (nshown + 3) / 4;
    sweep_text_printf(t, "set terminal pngcairo size 1600,%d font ',9'\nset output %s\n",
                      300 * rows, qtmp);
    sweep_text_printf(t, "set multiplot layout %d,4 title 'sweep over %s' noenhanced\nset grid\n",
                      rows, s->axis[0].key);
    for (int j = 0; j < nshown; j++) {
        int i = shown[j];
        sweep_text_printf(t, "set title '%s' noenhanced\nset xlabel '%s' noenhanced\n",
                          summary_fields[i].name, s->axis[0].key);
        if (plot_range(t, s, res, i, 'y'))
            sweep_text_printf(t, "plot $d using 1:%d with linespoints pt 7 ps 0.6 notitle\n",
                              first + i);
    }
}

/* 2 varied keys: a heat map per summary value, a filled box per case (a missing value leaves
 * its box empty, the grid stays). */
static void plot_maps(sweep_text *t, const shimmy_sweep *s, const case_result *res,
                      const char *qtmp, const int *as_coordinate)
{
    int shown[SUMMARY_NFIELDS], nshown = shown_fields(s, res, shown);
    int first = s->naxes + 1, rows = (nshown + 3) / 4;
    sweep_text_printf(t, "set terminal pngcairo size 1800,%d font ',9'\nset output %s\n",
                      370 * rows, qtmp);
    sweep_text_printf(t, "set multiplot layout %d,4 title 'sweep over %s and %s' noenhanced\n",
                      rows, s->axis[0].key, s->axis[1].key);
    double half[2];
    for (int a = 0; a < 2; a++) {
        const sweep_axis *ax = &s->axis[a];
        double lo = as_coordinate[a] ? ax->value[0] : 0;
        double hi = as_coordinate[a] ? ax->value[ax->count - 1] : ax->count - 1;
        half[a] = ax->count > 1 && hi > lo ? 0.5 * (hi - lo) / (ax->count - 1) : 0.5;
        sweep_text_printf(t, "set %crange [%.17g:%.17g]\n", a == 0 ? 'x' : 'y', lo - half[a],
                          hi + half[a]);
    }
    sweep_text_printf(t, "set palette rgb 33,13,10\n");
    for (int j = 0; j < nshown; j++) {
        int i = shown[j];
        sweep_text_printf(t, "set title '%s' noenhanced\nset xlabel '%s' noenhanced\n"
                             "set ylabel '%s' noenhanced\n",
                          summary_fields[i].name, s->axis[0].key, s->axis[1].key);
        if (plot_range(t, s, res, i, 'c'))
            sweep_text_printf(t,
                              "plot $d using 1:2:(%.17g):(%.17g):%d with boxxyerror fs solid 1.0 "
                              "noborder lc palette notitle\n",
                              half[0], half[1], first + i);
    }
}

int sweep_write_plots(const shimmy_sweep *s, const char *dir, const case_result *res,
                      shimmy_error *err)
{
    if (s->naxes < 1 || s->naxes > 2)
        return SHIMMY_OK;
    char png[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32], qtmp[2 * sizeof tmp + 2];
    snprintf(png, sizeof png, "%s/%s", dir, s->naxes == 1 ? "sweep.png" : "sweep_map.png");
    if (io_temp_name(png, tmp, sizeof tmp))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", png);
    if (strpbrk(dir, "\n\r") || shimmy_gnuplot_quote(qtmp, sizeof qtmp, tmp) != SHIMMY_OK)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "%s: a line break in the directory name; no plots", dir);
    int as_coordinate[2] = {0, 0};
    for (int a = 0; a < s->naxes; a++)
        as_coordinate[a] = s->axis[a].numeric && (s->naxes == 1 || evenly_spaced(&s->axis[a]));
    sweep_text t = {0};
    plot_data(&t, s, res, as_coordinate);
    if (s->naxes == 1)
        plot_lines(&t, s, res, qtmp);
    else
        plot_maps(&t, s, res, qtmp, as_coordinate);
    sweep_text_printf(&t, "unset multiplot\n");
    sweep_text_printf(&t, "set output\n");
    if (t.bad) {
        free(t.p);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep plots: out of memory");
    }
    const char *tmps[1] = {tmp}, *pngs[1] = {png};
    int rc = shimmy_gnuplot_commit(t.p, 1, tmps, pngs, err);
    free(t.p);
    return rc;
}
