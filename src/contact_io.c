/* The contact engine's files: kinematics (v1, v2, omega) read from CSV, resultants written as
 * CSV, and the classic curves of every method against a omega / u with their plots. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "format_internal.h"
#include "io_internal.h"
#include "shimmy.h"

#define CURVE_POINTS 241
enum { NMETHOD = 4, LINE_MAX_CHARS = 4095 }; /* a CSV line's characters, its end not counted */

void shimmy_kinematics_free(shimmy_kinematics *k)
{
    if (!k)
        return;
    free(k->v);
    k->v = NULL;
    k->n = k->capacity = 0;
}

static int push_row(shimmy_kinematics *k, const double x[3])
{
    if (k->n == k->capacity) {
        size_t cap = k->capacity ? 2 * k->capacity : 256;
        double *v = realloc(k->v, cap * 3 * sizeof *v);
        if (!v)
            return -1;
        k->v = v;
        k->capacity = cap;
    }
    memcpy(k->v + 3 * k->n, x, 3 * sizeof *x);
    k->n++;
    return 0;
}

/* Strip trailing CR/LF and surrounding blanks in place. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* Parse "a,b,c": three finite numbers, nothing else. */
static int parse_row(char *s, double x[3])
{
    char *p = s;
    for (int k = 0; k < 3; k++) {
        char *end;
        x[k] = strtod(p, &end);
        if (end == p || !isfinite(x[k])) /* overflow gives inf; underflow a tiny value */
            return -1;
        p = end;
        while (*p == ' ' || *p == '\t')
            p++;
        if (k < 2) {
            if (*p != ',')
                return -1;
            p++;
        }
    }
    return *p == '\0' ? 0 : -1;
}

/* The header, blanks between the names allowed. */
static int is_header(const char *s)
{
    char names[64];
    size_t j = 0;
    for (const char *c = s; *c && j + 1 < sizeof names; c++)
        if (*c != ' ' && *c != '\t')
            names[j++] = *c;
    names[j] = '\0';
    return strcmp(names, "v1,v2,omega") == 0;
}

/* One line of the file after the header: a row, a blank line, or an error. */
static int read_line(char *line, const char *name, long lineno, shimmy_kinematics *k,
                     shimmy_error *err)
{
    char *s = trim(line);
    double x[3];
    if (*s == '\0')
        return SHIMMY_OK;
    if (parse_row(s, x) != 0)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "%s line %ld: expected three finite numbers v1,v2,omega, got "
                                "'%.80s'",
                                name, lineno, s);
    if (push_row(k, x) != 0)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "%s line %ld: out of memory", name, lineno);
    return SHIMMY_OK;
}

/* One line into buf (LINE_MAX_CHARS + 3 bytes), its end kept: the bytes read, or -1 at the end
 * of the input. *nul is the column of its first NUL byte (0: none); *longer tells a line of more
 * than LINE_MAX_CHARS characters before its end, LF or CRLF alike (fgets could tell neither: a
 * NUL cuts its string, and its buffer holds one character less before a CRLF). */
static long next_line(FILE *in, char *buf, size_t *nul, int *longer)
{
    size_t n = 0;
    int c = EOF;
    *nul = 0;
    while (n < LINE_MAX_CHARS + 2 && (c = getc(in)) != EOF) {
        if (c == '\0' && !*nul)
            *nul = n + 1;
        buf[n++] = (char)c;
        if (c == '\n')
            break;
    }
    buf[n] = '\0';
    size_t end = n > 0 && buf[n - 1] == '\n' ? 1 + (n > 1 && buf[n - 2] == '\r') : 0;
    *longer = n - end > LINE_MAX_CHARS;
    return n == 0 && c == EOF ? -1 : (long)n;
}

int shimmy_kinematics_read(FILE *in, const char *name, shimmy_kinematics *k, shimmy_error *err)
{
    char buf[LINE_MAX_CHARS + 3];
    long lineno = 0;
    int header = 0, rc = SHIMMY_OK, longer;
    size_t nul;
    memset(k, 0, sizeof *k);
    while (!rc && next_line(in, buf, &nul, &longer) >= 0) {
        /* a UTF-8 byte order mark opens the file only (as the INI reader takes it) */
        char *line = ++lineno == 1 && !strncmp(buf, "\xEF\xBB\xBF", 3) ? buf + 3 : buf;
        if (nul)
            rc = shimmy_error_set(err, SHIMMY_EINVAL,
                                  "%s line %ld, column %zu: a NUL byte: expected text (%s)", name,
                                  lineno, nul, header ? "rows v1,v2,omega" : "the header");
        else if (longer)
            rc = shimmy_error_set(err, SHIMMY_EINVAL,
                                  "%s line %ld: longer than %d characters: expected shorter lines",
                                  name, lineno, LINE_MAX_CHARS);
        else if (header)
            rc = read_line(line, name, lineno, k, err);
        else if (!is_header(trim(line)))
            rc = shimmy_error_set(err, SHIMMY_EINVAL,
                                  "%s line %ld: expected the header 'v1,v2,omega', got '%.80s'",
                                  name, lineno, trim(line));
        else
            header = 1;
    }
    if (!rc && ferror(in))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot read: %s", name, strerror(errno));
    if (!rc && !header)
        rc = shimmy_error_set(err, SHIMMY_EINVAL, "%s: empty, expected the header 'v1,v2,omega'",
                              name);
    if (rc)
        shimmy_kinematics_free(k);
    return rc;
}

int shimmy_write_resultants_csv(FILE *out, const shimmy_friction *law, const shimmy_spot *spot,
                                const shimmy_kinematics *k, shimmy_error *err)
{
    char text[8 * FMT_DOUBLE_MAX + 16];
    fputs("v1,v2,omega,F1,F2,Mz,N,My\n", out);
    for (size_t i = 0; i < k->n; i++) {
        const double *x = k->v + 3 * i;
        shimmy_contact_load L;
        shimmy_friction_eval(law, spot, x[0], x[1], x[2], &L);
        const double row[8] = {x[0], x[1], x[2], L.F1, L.F2, L.Mz, L.N, L.My};
        size_t n = 0;
        for (int c = 0; c < 8; c++) {
            if (c)
                text[n++] = ',';
            n += fmt_double(row[c], text + n);
        }
        text[n++] = '\n';
        fwrite(text, 1, n, out);
    }
    if (fflush(out) != 0 || ferror(out))
        return shimmy_error_set(err, SHIMMY_EIO, "cannot write the resultants: %s",
                                strerror(errno));
    return SHIMMY_OK;
}

/* ---- curves ---- */

static int write_curves_csv(const char *path, const shimmy_spot *spot, shimmy_friction *const *fr,
                            shimmy_error *err)
{
    char tmp[4200];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    fputs("aw_over_u", f);
    for (int m = 0; m < NMETHOD; m++) {
        const char *nm = shimmy_friction_method_name((shimmy_friction_method)m);
        fprintf(f, ",F1_%s,F2_%s,Mz_%s", nm, nm, nm);
    }
    fputc('\n', f);
    const double fm = 0.5 * (spot->f1 + spot->f2), u = 1.0;
    for (int i = 0; i < CURVE_POINTS; i++) {
        const double x = pow(10.0, -2.0 + 4.0 * i / (CURVE_POINTS - 1)); /* a omega / u */
        shimmy_fprint_double(f, x);
        for (int m = 0; m < NMETHOD; m++) {
            shimmy_contact_load L;
            shimmy_friction_eval(fr[m], spot, u, 0.0, x * u / spot->a, &L);
            fputc(',', f);
            shimmy_fprint_double(f, -L.F1 / (spot->f1 * spot->N));
            fputc(',', f);
            shimmy_fprint_double(f, -L.F2 / (spot->f2 * spot->N));
            fputc(',', f);
            shimmy_fprint_double(f, -L.Mz / (fm * spot->N * spot->a));
        }
        fputc('\n', f);
    }
    return shimmy_file_commit(f, tmp, path, err);
}

/* Run gnuplot writing to png.tmp names, then rename: no half-written PNG is ever visible. */
static int plot_curves(const char *dir, const char *csv, const shimmy_spot *spot, shimmy_error *err)
{
    char png[2][4200], tmp[2][4300], q_csv[8500], q_tmp[2][8700];
    snprintf(png[0], sizeof png[0], "%s/curves.png", dir);
    snprintf(png[1], sizeof png[1], "%s/curves_error.png", dir);
    for (int i = 0; i < 2; i++) {
        if (io_temp_name(png[i], tmp[i], sizeof tmp[i]) ||
            shimmy_gnuplot_quote(q_tmp[i], sizeof q_tmp[i], tmp[i]))
            return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long for the plot script",
                                    dir);
    }
    if (shimmy_gnuplot_quote(q_csv, sizeof q_csv, csv))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long for the plot script", dir);
    const char *pressure = spot->pressure == SHIMMY_PRESSURE_UNIFORM ? "uniform"
                           : spot->pressure == SHIMMY_PRESSURE_HERTZ ? "Hertz"
                                                                     : "power";
    size_t cap = 16384 + strlen(q_csv) * 16 + strlen(q_tmp[0]) + strlen(q_tmp[1]);
    char *s = malloc(cap);
    if (!s)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    int n = snprintf(
        s, cap,
        "set terminal pngcairo size 1000,720 font ',10'\n"
        "set datafile separator ','\n"
        "set logscale x\n"
        "set grid\n"
        "set xlabel 'a omega / u'\n"
        "set output %s\n"
        "set multiplot layout 2,1 title 'spot b/a = %g, %s pressure (p = %g), h a = %g, f1 = %g, "
        "f2 = %g: sliding along the heading'\n"
        "set ylabel 'F1 / (f1 N)'\n"
        "set key top right\n"
        "plot %s u 1:2 w l lw 2 t 'exact', '' u 1:5 w l t 'table', '' u 1:8 w l t 'pade', "
        "'' u 1:11 w l t 'ellipsoid'\n"
        "set ylabel 'Mz / (f N a),  f = (f1+f2)/2'\n"
        "set key top left\n"
        "plot %s u 1:4 w l lw 2 t 'exact', '' u 1:7 w l t 'table', '' u 1:10 w l t 'pade', "
        "'' u 1:13 w l t 'ellipsoid'\n"
        "unset multiplot\n"
        "set output %s\n"
        "set logscale y\n"
        "set format y '10^{%%L}'\n"
        "set yrange [1e-12:1]\n"
        "set ylabel '|error| / (f N), |error| / (f N a)'\n"
        "set key outside right\n"
        "set title 'error of each fast method against exact'\n"
        "plot %s u 1:(abs($5-$2)+1e-300) w l lw 2 lc rgb '#1b9e77' dt 1 t 'table F1', "
        "'' u 1:(abs($7-$4)+1e-300) w l lw 2 lc rgb '#1b9e77' dt 2 t 'table Mz', "
        "'' u 1:(abs($8-$2)) w l lw 2 lc rgb '#3060c0' dt 1 t 'pade F1', "
        "'' u 1:(abs($10-$4)) w l lw 2 lc rgb '#3060c0' dt 2 t 'pade Mz', "
        "'' u 1:(abs($11-$2)) w l lw 2 lc rgb '#d95f02' dt 1 t 'ellipsoid F1', "
        "'' u 1:(abs($13-$4)) w l lw 2 lc rgb '#d95f02' dt 2 t 'ellipsoid Mz'\n"
        "unset output\n",
        q_tmp[0], spot->b / spot->a, pressure, spot->exponent, spot->h * spot->a, spot->f1,
        spot->f2, q_csv, q_csv, q_tmp[1], q_csv);
    int rc = SHIMMY_OK;
    if (n < 0 || (size_t)n >= cap)
        rc = shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long for the plot script", dir);
    const char *tmps[2] = {tmp[0], tmp[1]}, *pngs[2] = {png[0], png[1]};
    if (!rc)
        rc = shimmy_gnuplot_commit(s, 2, tmps, pngs, err);
    free(s);
    return rc;
}

int shimmy_write_contact_curves(const char *dir, const shimmy_spot *spot_cfg, shimmy_error *err)
{
    shimmy_spot spot = *spot_cfg;
    spot.delta = 0.0; /* the laws themselves */
    if (strlen(dir) > 4000)
        return shimmy_error_set(err, SHIMMY_EINVAL, "curves: directory name too long");
    if (strpbrk(dir, "\n\r")) /* found before curves.csv is written, not at the plots */
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "curves: directory '%s' holds a line break, which gnuplot cannot "
                                "take in a file name: expected one line", dir);
    int rc = shimmy_mkdir_p(dir, err);
    shimmy_friction *fr[NMETHOD] = {0};
    const double aspect = spot.b / spot.a;
    for (int m = 0; m < NMETHOD && !rc; m++)
        rc = shimmy_friction_make((shimmy_friction_method)m, &spot, aspect, aspect, &fr[m], err);
    char csv[4200];
    snprintf(csv, sizeof csv, "%s/curves.csv", dir);
    if (!rc)
        rc = write_curves_csv(csv, &spot, fr, err);
    if (!rc)
        rc = plot_curves(dir, csv, &spot, err);
    for (int m = 0; m < NMETHOD; m++)
        shimmy_friction_delete(fr[m]);
    return rc;
}
