/* The figures of a landing run (docs/landing.md): the loads at the axle with spin-up and
 * spring-back marked, and the strut and tyre. gnuplot writes temporaries, renamed on success. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"
#include "shimmy.h"

/* A point label at (t, value in kN) of a load peak, if it exists. */
static void peak_label(char *buf, size_t size, int tag, const char *what, double t, double kN)
{
    buf[0] = '\0';
    if (isfinite(t) && isfinite(kN))
        snprintf(buf, size,
                 "set label %d at %.9g, %.9g '%s %.1f kN' point pt 7 ps 1.2 lc rgb 'black' "
                 "offset 1, 0.6\n",
                 tag, t, kN, what, fabs(kN));
}

/* The gnuplot script of both figures (malloc'd; NULL when out of memory). */
static char *landing_script(const shimmy_summary *sum, const char *q1, const char *q2,
                            const char *qt1, const char *qt2, const char *qcsv)
{
    char spin[256] = "", peakN[256], drag[256], back[256];
    if (isfinite(sum->spinup_time))
        snprintf(spin, sizeof spin,
                 "set arrow 1 from %.9g, graph 0 to %.9g, graph 1 nohead dt 2 lc rgb 'gray40'\n",
                 sum->spinup_time, sum->spinup_time);
    peak_label(peakN, sizeof peakN, 1, "peak", sum->t_max_N, 1e-3 * sum->max_N);
    peak_label(drag, sizeof drag, 2, "spin-up", sum->t_spinup_drag, -1e-3 * sum->spinup_drag);
    peak_label(back, sizeof back, 3, "spring-back", sum->t_springback,
               1e-3 * sum->springback_drag);
    /* gnuplot's columns count from 1 */
    const int cN = SHIMMY_COL_N + 1, cFx = SHIMMY_COL_FX + 1, cFy = SHIMMY_COL_FY + 1;
    const int cD = SHIMMY_COL_AXLE_DRAG + 1, cS = SHIMMY_COL_AXLE_SIDE + 1;
    const int cd = SHIMMY_COL_DELTA + 1, cs = SHIMMY_COL_STROKE + 1;
    const int cFs = SHIMMY_COL_STRUT_FORCE + 1, cair = SHIMMY_COL_AIR_FORCE + 1;
    const int coil = SHIMMY_COL_OIL_FORCE + 1, cnz = SHIMMY_COL_NZ + 1;
    size_t cap = 12288 + 10 * strlen(qcsv) + strlen(q1) + strlen(q2) + strlen(qt1) + strlen(qt2);
    char *script = malloc(cap);
    if (!script)
        return NULL;
    snprintf(script, cap,
             "set datafile separator ','\n"
             "set terminal pngcairo size 1000,900 font ',10'\n"
             "set output %s\n"
             "set multiplot layout 3,1 title %s noenhanced\n"
             "set grid\n"
             "set lmargin 12\n"
             "unset key\n"
             "%s"
             "%s"
             "set ylabel 'vertical N, kN'\n"
             "plot %s every ::1 using 1:($%d/1000) with lines lw 1.4 lc rgb '#1f77b4'\n"
             "unset label 1\n"
             "%s%s"
             "set key bottom right\n"
             "set ylabel 'drag, kN (< 0 rearward)'\n"
             "plot %s every ::1 using 1:($%d/1000) with lines lw 1.6 lc rgb '#d62728' "
             "title 'at the axle', '' every ::1 using 1:($%d/1000) with lines lw 0.8 "
             "lc rgb 'gray50' title 'friction F_x at the spot'\n"
             "unset label 2\n"
             "unset label 3\n"
             "set ylabel 'side, kN'\n"
             "set xlabel 't, s (dashed: spin-up)'\n"
             "plot %s every ::1 using 1:($%d/1000) with lines lw 1.6 lc rgb '#2ca02c' "
             "title 'at the axle', '' every ::1 using 1:($%d/1000) with lines lw 0.8 "
             "lc rgb 'gray50' title 'friction F_y at the spot'\n"
             "unset key\n"
             "unset multiplot\n"
             "unset arrow 1\n"
             "set terminal pngcairo size 1000,900 font ',10'\n"
             "set output %s\n"
             "set multiplot layout 3,1 title %s noenhanced\n"
             "%s"
             "set xlabel ''\n"
             "set key top right\n"
             "set ylabel 'mm'\n"
             "plot %s every ::1 using 1:($%d*1000) with lines lw 1.4 lc rgb '#1f77b4' "
             "title 'stroke s', '' every ::1 using 1:($%d > 0 ? $%d*1000 : 0) with lines "
             "lw 1.4 lc rgb '#ff7f0e' title 'tyre deflection (0 off the runway)'\n"
             "set ylabel 'kN'\n"
             "plot %s every ::1 using 1:($%d/1000) with lines lw 1.6 lc rgb 'black' "
             "title 'strut F_s', '' every ::1 using 1:($%d/1000) with lines lw 1.2 "
             "lc rgb '#1f77b4' title 'air', '' every ::1 using 1:($%d/1000) with lines lw 1.2 "
             "lc rgb '#d62728' title 'oil'\n"
             "unset key\n"
             "set ylabel 'sprung-mass n_z'\n"
             "set xlabel 't, s'\n"
             "plot %s every ::1 using 1:%d with lines lw 1.4 lc rgb '#9467bd'\n"
             "unset multiplot\n"
             "set output\n",
             q1, qt1, spin, peakN, qcsv, cN, drag, back, qcsv, cD, cFx, qcsv, cS, cFy, q2, qt2,
             spin, qcsv, cs, cd, cd, qcsv, cFs, cair, coil, qcsv, cnz);
    return script;
}

int shimmy_write_landing_plots(const char *dir, const char *csv_path, const shimmy_summary *sum,
                               const char *title, shimmy_error *err)
{
    static const char *const names[2] = {"loads.png", "strut.png"};
    static const char *const what[2] = {"loads at the axle", "shock strut and tyre"};
    plot_pair pp;
    int rc = plot_pair_init(&pp, dir, names, title ? title : "Landing", what, csv_path, err);
    if (rc)
        return rc;
    char *script = landing_script(sum, pp.q[0], pp.q[1], pp.qt[0], pp.qt[1], pp.qcsv);
    if (!script)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    int status = plot_pair_commit(&pp, script, err);
    free(script);
    return status;
}
