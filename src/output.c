/* Touchdown outputs: the time series as CSV, the summary as JSON (cJSON), and the plots of
 * the paper's figs. 2 and 3 (gnuplot). Every file goes to a temporary name, then is renamed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "format_internal.h"
#include "io_internal.h"
#include "plot_internal.h"
#include "shimmy.h"
#include "summary_fields.h"

void shimmy_timeseries_free(shimmy_timeseries *ts)
{
    if (!ts)
        return;
    free(ts->data);
    ts->data = NULL;
    ts->rows = ts->capacity = 0;
}

int shimmy_write_timeseries_csv(const char *path, const shimmy_timeseries *ts, shimmy_error *err)
{
    char tmp[4096];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    const int ncol = ts->columns == SHIMMY_NCOL ? SHIMMY_NCOL : SHIMMY_NCOL_GEAR;
    for (int c = 0; c < ncol; c++)
        fprintf(f, "%s%s", c ? "," : "", shimmy_column_name(c));
    fputc('\n', f);
    /* rows are formatted into a block and written by the block: printf's exact conversion
     * and stdio's per-call locking were most of a touchdown's run time */
    char block[1 << 15];
    const size_t row_max = SHIMMY_NCOL * (FMT_DOUBLE_MAX + 1);
    size_t used = 0;
    int ok = 1; /* on a short write the stream's error flag is set: the commit reports it */
    for (size_t r = 0; r < ts->rows && ok; r++) {
        if (sizeof block - used < row_max) {
            ok = fwrite(block, 1, used, f) == used;
            used = 0;
        }
        const double *row = ts->data + r * (size_t)ncol;
        for (int c = 0; c < ncol; c++) {
            if (c)
                block[used++] = ',';
            used += fmt_double(row[c], block + used);
        }
        block[used++] = '\n';
    }
    if (ok)
        fwrite(block, 1, used, f);
    return shimmy_file_commit(f, tmp, path, err);
}

/* Numbers exactly: cJSON prints 15 digits when they read back to within about an ulp, so a
 * number of summary.json could differ in its last bit from the run's. */
static void add_number(cJSON *o, const char *key, double v)
{
    char text[40];
    if (isfinite(v)) {
        fmt_double(v, text);
        cJSON_AddRawToObject(o, key, text);
    } else {
        cJSON_AddNullToObject(o, key);
    }
}

/* The value of one key as JSON: numbers as numbers (degrees in degrees), names and tables
 * as the text a file would give, null for a table not given or a NaN. */
static void add_param(cJSON *o, const shimmy_config *cfg, const shimmy_param *p)
{
    char text[4096];
    double v;
    shimmy_config_get(cfg, p->name, text, sizeof text, NULL);
    if (p->type == SHIMMY_PARAM_CHOICE)
        cJSON_AddStringToObject(o, p->key, text);
    else if (p->type == SHIMMY_PARAM_TABLE)
        text[0] ? (void)cJSON_AddStringToObject(o, p->key, text)
                : (void)cJSON_AddNullToObject(o, p->key);
    else if (shimmy_config_get_number(cfg, p->name, &v, NULL) == SHIMMY_OK)
        add_number(o, p->key, v);
}

/* Every key of every section the configuration has, after all overrides. */
static void add_effective(cJSON *run, const shimmy_config *cfg)
{
    cJSON *eff = cJSON_AddObjectToObject(run, "effective");
    cJSON *sec = NULL;
    const char *name = "";
    for (int i = 0; eff && i < shimmy_param_count(); i++) {
        const shimmy_param *p = shimmy_param_at(i);
        if ((!strcmp(p->section, "gear") && !cfg->has_gear) ||
            (!strcmp(p->section, "run") && !cfg->has_run) ||
            (!strcmp(p->section, "tyre") && !cfg->has_tyre) ||
            (!strcmp(p->section, "nosegear") && !cfg->has_nosegear) ||
            (!strcmp(p->section, "normal_form") && !cfg->has_normal_form))
            continue;
        if (strcmp(p->section, name) != 0) {
            name = p->section;
            sec = cJSON_AddObjectToObject(eff, name);
        }
        if (sec)
            add_param(sec, cfg, p);
    }
}

int shimmy_write_summary_json(const char *path, const shimmy_summary *s, const shimmy_config *cfg,
                              const char *command, shimmy_error *err)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    for (int i = 0; i < SUMMARY_NFIELDS; i++) /* counts are finite: numbers, never null */
        add_number(o, summary_fields[i].name, summary_field_value(s, i));
    add_number(o, "wall_seconds", s->wall_seconds);
    if (cfg) {
        cJSON *run = cJSON_AddObjectToObject(o, "run");
        if (run) {
            const char *m = shimmy_friction_method_name(cfg->contact.method);
            cJSON_AddStringToObject(run, "config", cfg->source);
            cJSON_AddStringToObject(run, "method", m ? m : "?");
            add_number(run, "speed", cfg->run.V);
            add_number(run, "t_end", cfg->run.t_end);
            add_number(run, "rtol", cfg->run.rtol);
            add_number(run, "atol", cfg->run.atol);
            add_number(run, "regularisation", cfg->contact.spot.delta);
            cJSON_AddStringToObject(run, "shimmy_version", shimmy_version());
            if (command)
                cJSON_AddStringToObject(run, "command", command);
            else
                cJSON_AddNullToObject(run, "command");
            add_effective(run, cfg);
        }
    }
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    return io_write_text(path, text, err);
}

/* gnuplot writes each figure to a temporary name; renamed only when gnuplot succeeded. */
int shimmy_write_touchdown_plots(const char *dir, const char *csv_path, double spinup_time,
                                 const char *title, shimmy_error *err)
{
    static const char *const names[2] = {"touchdown.png", "accelerations.png"};
    static const char *const what[2] = {"translations, torsion and slip (cf. paper fig. 2)",
                                        "wheel accelerations (cf. paper fig. 3)"};
    plot_pair pp;
    int rc = plot_pair_init(&pp, dir, names, title ? title : "Touchdown", what, csv_path, err);
    if (rc)
        return rc;
    const char *q1 = pp.q[0], *q2 = pp.q[1], *qt1 = pp.qt[0], *qt2 = pp.qt[1], *qcsv = pp.qcsv;
    char mark[256] = "";
    if (isfinite(spinup_time))
        snprintf(mark, sizeof mark,
                 "set arrow 1 from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 lc rgb 'gray40'\n",
                 spinup_time, spinup_time);
    size_t cap = 8192 + 6 * strlen(qcsv) + strlen(q1) + strlen(q2) + strlen(qt1) + strlen(qt2);
    char *script = malloc(cap);
    if (!script)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    snprintf(script, cap,
             "set datafile separator ','\n"
             "set key autotitle columnhead\n"
             "set terminal pngcairo size 1000,1000 font ',10'\n"
             "set output %s\n"
             "%s"
             "set multiplot layout 4,1 title %s noenhanced\n"
             "set grid\n"
             "unset key\n"
             "set ylabel 'x, mm'\n"
             "plot %s using 1:($2*1000) with lines lw 1.2 lc rgb '#1f77b4'\n"
             "set ylabel 'y, mm'\n"
             "plot %s using 1:($3*1000) with lines lw 1.2 lc rgb '#d62728'\n"
             "set ylabel 'gamma, deg'\n"
             "plot %s using 1:($4*180/pi) with lines lw 1.2 lc rgb '#2ca02c'\n"
             "set ylabel 'slip w, m/s'\n"
             "set xlabel 't, s'\n"
             "plot %s using 1:6 with lines lw 1.2 lc rgb '#9467bd'\n"
             "unset multiplot\n"
             "set terminal pngcairo size 1000,600 font ',10'\n"
             "set output %s\n"
             "set multiplot layout 2,1 title %s noenhanced\n"
             "set xlabel ''\n"
             "set ylabel 'n_x, g'\n"
             "plot %s using 1:7 with lines lw 1.2 lc rgb '#1f77b4'\n"
             "set ylabel 'n_y, g'\n"
             "set xlabel 't, s'\n"
             "plot %s using 1:8 with lines lw 1.2 lc rgb '#d62728'\n"
             "unset multiplot\n"
             "set output\n",
             q1, mark, qt1, qcsv, qcsv, qcsv, qcsv, q2, qt2, qcsv, qcsv);
    int status = plot_pair_commit(&pp, script, err);
    free(script);
    return status;
}
