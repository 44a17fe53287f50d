/* Files and plots of a classical stability analysis and its map (docs/stability.md): every
 * file is written under a temporary name and renamed; gnuplot writes a temporary PNG that is
 * renamed when it succeeded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "io_internal.h"
#include "shimmy.h"

static int join(char *buf, size_t size, const char *dir, const char *name, shimmy_error *err)
{
    int n = snprintf(buf, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s/%s: path too long", dir, name);
    return SHIMMY_OK;
}

static const char *direction(const shimmy_critical *c)
{
    return c->destabilising ? "destabilising" : "stabilising";
}

static int write_eigenvalues(const char *path, const shimmy_stability *r, shimmy_error *err)
{
    char tmp[4200];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err->status;
    fputs("speed,branch,real,imag,frequency_hz,damping_ratio,mode\n", f);
    for (int i = 0; i < r->nspeeds; i++)
        for (int j = 0; j < r->nstates; j++) {
            const shimmy_eigen *e = &r->eigen[(size_t)i * r->nstates + j];
            shimmy_fprint_double(f, r->speeds[i]);
            fprintf(f, ",%d,", j);
            shimmy_fprint_double(f, e->re);
            fputc(',', f);
            shimmy_fprint_double(f, e->im);
            fputc(',', f);
            shimmy_fprint_double(f, e->frequency_hz);
            fputc(',', f);
            shimmy_fprint_double(f, e->damping_ratio);
            fprintf(f, ",%s\n", shimmy_mode_name(e->mode));
        }
    return shimmy_file_commit(f, tmp, path, err);
}

static cJSON *critical_json(const shimmy_critical *c)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "speed", c->speed);
    cJSON_AddNumberToObject(o, "frequency_hz", c->frequency_hz);
    cJSON_AddStringToObject(o, "direction", direction(c));
    cJSON_AddStringToObject(o, "mode", shimmy_mode_name(c->mode));
    return o;
}

static void map_json(cJSON *root, const shimmy_stability_map *map)
{
    cJSON *m = cJSON_AddObjectToObject(root, "map");
    cJSON_AddStringToObject(m, "key", map->key);
    cJSON *vals = cJSON_AddArrayToObject(m, "values");
    for (int v = 0; v < map->nvalues; v++) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "value", map->values[v]);
        cJSON_AddBoolToObject(o, "stable", map->res[v].stable);
        cJSON_AddNumberToObject(o, "max_real_part", map->res[v].max_real_part);
        cJSON *c = cJSON_AddArrayToObject(o, "critical_speeds");
        for (int k = 0; k < map->res[v].ncritical; k++)
            cJSON_AddItemToArray(c, critical_json(&map->res[v].critical[k]));
        cJSON_AddItemToArray(vals, o);
    }
}

static int write_json(const char *path, const shimmy_config *cfg, const shimmy_stability *r,
                      const shimmy_stability_map *map, shimmy_error *err)
{
    static const char *const models[] = {"schlippe", "keldysh"};
    static const char *const locks[] = {"none", "x", "y", "xy"};
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "config", cfg->source);
    cJSON_AddStringToObject(root, "tyre_model", models[cfg->tyre.model]);
    cJSON_AddStringToObject(root, "locked", locks[cfg->tyre.locked]);
    cJSON *range = cJSON_AddArrayToObject(root, "speed_range");
    cJSON_AddItemToArray(range, cJSON_CreateNumber(r->speeds[0]));
    cJSON_AddItemToArray(range, cJSON_CreateNumber(r->speeds[r->nspeeds - 1]));
    cJSON_AddItemToArray(range, cJSON_CreateNumber(r->nspeeds));
    cJSON_AddBoolToObject(root, "stable", r->stable);
    cJSON_AddNumberToObject(root, "max_real_part", r->max_real_part);
    cJSON_AddNumberToObject(root, "speed_of_max_real_part", r->speed_of_max);
    cJSON *crit = cJSON_AddArrayToObject(root, "critical_speeds");
    for (int k = 0; k < r->ncritical; k++)
        cJSON_AddItemToArray(crit, critical_json(&r->critical[k]));
    if (map)
        map_json(root, map);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return io_write_text(path, text, err);
}

/* Grid of the map: value, speed, largest real part at that speed, stable there. */
static int write_map_grid(const char *dir, const shimmy_stability_map *map, shimmy_error *err)
{
    char path[4200], tmp[4300];
    int rc = join(path, sizeof path, dir, "stability_map.csv", err);
    FILE *f = rc ? NULL : shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err->status;
    fputs("value,speed,max_real_part,stable\n", f);
    for (int v = 0; v < map->nvalues; v++) {
        const shimmy_stability *r = &map->res[v];
        for (int i = 0; i < r->nspeeds; i++) {
            double mx = -INFINITY;
            for (int j = 0; j < r->nstates; j++)
                mx = fmax(mx, r->eigen[(size_t)i * r->nstates + j].re);
            shimmy_fprint_double(f, map->values[v]);
            fputc(',', f);
            shimmy_fprint_double(f, r->speeds[i]);
            fputc(',', f);
            shimmy_fprint_double(f, mx);
            fprintf(f, ",%d\n", mx > 1e-10 * fmax(1.0, fabs(mx)) ? 0 : 1);
        }
    }
    return shimmy_file_commit(f, tmp, path, err);
}

/* Boundary of the map: every crossing of every value. */
static int write_map_boundary(const char *dir, const shimmy_stability_map *map,
                              shimmy_error *err)
{
    char path[4200], tmp[4300];
    int rc = join(path, sizeof path, dir, "stability_boundary.csv", err);
    FILE *f = rc ? NULL : shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err->status;
    fputs("value,speed,frequency_hz,direction,mode\n", f);
    for (int v = 0; v < map->nvalues; v++)
        for (int k = 0; k < map->res[v].ncritical; k++) {
            const shimmy_critical *c = &map->res[v].critical[k];
            shimmy_fprint_double(f, map->values[v]);
            fputc(',', f);
            shimmy_fprint_double(f, c->speed);
            fputc(',', f);
            shimmy_fprint_double(f, c->frequency_hz);
            fprintf(f, ",%s,%s\n", direction(c), shimmy_mode_name(c->mode));
        }
    return shimmy_file_commit(f, tmp, path, err);
}

/* Nothing to write: an analysis without speeds, or a map without values. */
static int empty(const shimmy_stability *res, const shimmy_stability_map *map)
{
    return !res->nspeeds || (map && !map->nvalues);
}

int shimmy_write_stability_files(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err)
{
    shimmy_error local;
    if (!err)
        err = &local;
    if (empty(res, map))
        return shimmy_error_set(err, SHIMMY_EINVAL, "stability files: empty analysis or map");
    char path[4200];
    int rc;
    if ((rc = join(path, sizeof path, dir, "eigenvalues.csv", err)) ||
        (rc = write_eigenvalues(path, res, err)) ||
        (rc = join(path, sizeof path, dir, "stability.json", err)) ||
        (rc = write_json(path, cfg, res, map, err)))
        return rc;
    if (map && ((rc = write_map_grid(dir, map, err)) || (rc = write_map_boundary(dir, map, err))))
        return rc;
    return SHIMMY_OK;
}

/* The gnuplot script of the root locus (malloc'd), or NULL with err set. */
static char *root_locus_script(const char *qtmp, const char *qcsv, const shimmy_config *cfg,
                               const shimmy_stability *r, shimmy_error *err)
{
    /* Real roots of the fast tyre lag would flatten the plot: scale to the oscillating ones. */
    double lo = 0, hi = 0;
    for (size_t k = 0; k < (size_t)r->nspeeds * (size_t)r->nstates; k++)
        if (r->eigen[k].im != 0) {
            lo = fmin(lo, r->eigen[k].re);
            hi = fmax(hi, r->eigen[k].re);
        }
    double pad = 0.08 * (hi - lo + 1e-9);
    size_t cap = 16384 + 200 * (size_t)r->ncritical;
    char qsrc[1100] = "";
    if (shimmy_gnuplot_quote(qsrc, sizeof qsrc, cfg->source)) {
        shimmy_error_set(err, SHIMMY_EINVAL, "%.200s: name too long for the plot script",
                         cfg->source);
        return NULL;
    }
    char *s = malloc(cap);
    if (!s) {
        shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
        return NULL;
    }
    size_t n = (size_t)snprintf(
        s, cap,
        "set terminal pngcairo size 900,900 font ',10' noenhanced\n"
        "set output %s\n"
        "set datafile separator ','\n"
        "set multiplot layout 2,1 title 'classical stability (%s tyre): '.%s\n"
        "set grid\nset key outside right\n"
        "set xlabel 'speed V, m/s'\nset ylabel 'real part, 1/s'\n"
        "set yrange [%.6g:%.6g]\n",
        qtmp, cfg->tyre.model == SHIMMY_TYRE_KELDYSH ? "Keldysh" : "von Schlippe", qsrc,
        lo - pad, hi + pad);
    for (int k = 0; k < r->ncritical && n < cap; k++)
        n += (size_t)snprintf(s + n, cap - n,
                              "set arrow from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 "
                              "lc rgb 'black'\n",
                              r->critical[k].speed, r->critical[k].speed);
    if (n < cap)
        n += (size_t)snprintf(
            s + n, cap - n,
            "modes = 'x y gamma tyre'\ncolours = '#1f77b4 #2ca02c #d62728 #ff7f0e'\n"
            "plot 0 notitle lc rgb 'black', for [i=1:4] %s using 1:"
            "(strcol(7) eq word(modes, i) ? $3 : NaN) with points pt 7 ps 0.35 "
            "lc rgb word(colours, i) title word(modes, i)\n"
            "set yrange [*:*]\nset ylabel 'frequency, Hz'\n"
            "plot for [i=1:4] %s using 1:(strcol(7) eq word(modes, i) && $4 > 0 ? $5 : NaN) "
            "with points pt 7 ps 0.35 lc rgb word(colours, i) title word(modes, i)\n"
            "unset multiplot\nset output\n",
            qcsv, qcsv);
    if (n >= cap) {
        free(s);
        shimmy_error_set(err, SHIMMY_EINVAL, "plot script too long");
        return NULL;
    }
    return s;
}

static int plot_root_locus(const char *dir, const shimmy_config *cfg, const shimmy_stability *r,
                           shimmy_error *err)
{
    char csv[4200], png[4200], tmp[4300];
    int rc;
    if ((rc = join(csv, sizeof csv, dir, "eigenvalues.csv", err)) ||
        (rc = join(png, sizeof png, dir, "root_locus.png", err)))
        return rc;
    if (io_temp_name(png, tmp, sizeof tmp))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", png);
    char qcsv[8600] = "", qtmp[8700] = "";
    if (shimmy_gnuplot_quote(qcsv, sizeof qcsv, csv) ||
        shimmy_gnuplot_quote(qtmp, sizeof qtmp, tmp))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long for the plot script", dir);
    char *s = root_locus_script(qtmp, qcsv, cfg, r, err);
    if (!s)
        return err->status;
    const char *tmps[1] = {tmp}, *pngs[1] = {png};
    rc = shimmy_gnuplot_commit(s, 1, tmps, pngs, err);
    free(s);
    return rc;
}

static int plot_map(const char *dir, const shimmy_stability_map *map, shimmy_error *err)
{
    char grid[4200], bnd[4200], png[4200], tmp[4300];
    int rc;
    if ((rc = join(grid, sizeof grid, dir, "stability_map.csv", err)) ||
        (rc = join(bnd, sizeof bnd, dir, "stability_boundary.csv", err)) ||
        (rc = join(png, sizeof png, dir, "stability_map.png", err)))
        return rc;
    if (io_temp_name(png, tmp, sizeof tmp))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", png);
    char qg[8600] = "", qb[8600] = "", qt[8700] = "", qk[600] = "";
    if (shimmy_gnuplot_quote(qg, sizeof qg, grid) || shimmy_gnuplot_quote(qb, sizeof qb, bnd) ||
        shimmy_gnuplot_quote(qt, sizeof qt, tmp) || shimmy_gnuplot_quote(qk, sizeof qk, map->key))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path or key too long for the plot script",
                                dir);
    /* each grid point a cell: half the speed step by half the smallest value step */
    const shimmy_stability *r0 = &map->res[0];
    double hx = 0.5 * (r0->speeds[r0->nspeeds - 1] - r0->speeds[0]) / (r0->nspeeds - 1);
    double hy = INFINITY;
    for (int i = 0; i < map->nvalues; i++)
        for (int j = 0; j < map->nvalues; j++)
            if (map->values[i] != map->values[j])
                hy = fmin(hy, 0.5 * fabs(map->values[i] - map->values[j]));
    if (!isfinite(hy))
        hy = 0.5;
    char s[40000];
    int n = snprintf(s, sizeof s,
                     "set terminal pngcairo size 900,650 font ',10' noenhanced\n"
                     "set output %s\n"
                     "set datafile separator ','\n"
                     "set title 'classical stability map: green stable, red unstable, "
                     "black the boundary (crossings)'\n"
                     "set xlabel 'speed V, m/s'\nset ylabel %s\nset grid\nset key outside right\n"
                     "set style fill solid noborder\n"
                     "plot %s using 2:($4 == 1 ? $1 : NaN):(%.9g):(%.9g) with boxxyerror "
                     "lc rgb '#a0d8a0' title 'stable', "
                     "%s using 2:($4 == 0 ? $1 : NaN):(%.9g):(%.9g) with boxxyerror "
                     "lc rgb '#f0a0a0' title 'unstable', "
                     "%s using 2:1 with points pt 7 ps 0.8 lc rgb 'black' title 'critical speed'\n"
                     "set output\n",
                     qt, qk, qg, hx, hy, qg, hx, hy, qb);
    if (n < 0 || (size_t)n >= sizeof s)
        return shimmy_error_set(err, SHIMMY_EINVAL, "plot script too long");
    const char *tmps[1] = {tmp}, *pngs[1] = {png};
    return shimmy_gnuplot_commit(s, 1, tmps, pngs, err);
}

int shimmy_write_stability_plots(const char *dir, const shimmy_config *cfg,
                                 const shimmy_stability *res, const shimmy_stability_map *map,
                                 shimmy_error *err)
{
    shimmy_error local;
    if (!err)
        err = &local;
    if (empty(res, map))
        return shimmy_error_set(err, SHIMMY_EINVAL, "stability plots: empty analysis or map");
    int rc = plot_root_locus(dir, cfg, res, err);
    if (rc == SHIMMY_OK && map)
        rc = plot_map(dir, map, err);
    return rc;
}
