/* Internal: the two figures of one run, drawn by one gnuplot script from one CSV (io.c). */
#ifndef SHIMMY_PLOT_INTERNAL_H
#define SHIMMY_PLOT_INTERNAL_H

#include "shimmy.h"

/* Their files dir/name, the temporaries gnuplot writes, and the texts the script quotes. */
typedef struct {
    char png[2][4096], tmp[2][4200];
    char q[2][8500];  /* the temporaries, quoted */
    char qt[2][2500]; /* "title: what", quoted */
    char qcsv[8500];  /* the CSV, quoted */
} plot_pair;

/* Fill p; SHIMMY_EINVAL with a message for a title with a line break or a path too long. */
int plot_pair_init(plot_pair *p, const char *dir, const char *const names[2],
                   const char *title, const char *const what[2], const char *csv_path,
                   shimmy_error *err);

/* Run script and rename both figures onto their names (shimmy_gnuplot_commit). */
int plot_pair_commit(const plot_pair *p, const char *script, shimmy_error *err);

#endif
