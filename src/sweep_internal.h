/* Internal: parameter sweeps (include/shimmy.h, "Parameter sweeps"). The files, each calling
 * only into those listed after it:
 *   sweep_run.c      shimmy_sweep_run: OpenMP runner, shared friction laws, progress, stop
 *   sweep_mpi.c      sharing the cases and statuses among MPI ranks (stubs without MPI)
 *   sweep_loads.c    a landing sweep's loads: points, envelope, design loads, figure
 *   sweep_output.c   sweep.csv and the plots
 *   sweep_journal.c  journal lines, headers, reading, repair
 *   sweep_spec.c     building a sweep: varied keys, case values and configurations
 *   sweep_util.c     hashes, growing text, summary fields, results */
#ifndef SHIMMY_SWEEP_INTERNAL_H
#define SHIMMY_SWEEP_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "hash.h"
#include "shimmy.h"

#define SWEEP_KEY_MAX 128
#define SWEEP_SPEC_MAX 1024
#define SWEEP_CASES_MAX ((size_t)10000000) /* results are held in memory: ~150 B a case */
#define SWEEP_PATH_MAX 4096

typedef struct {
    char key[SWEEP_KEY_MAX];   /* "section.key" */
    char spec[SWEEP_SPEC_MAX]; /* as given, for the journal header */
    int count;
    char (*text)[SHIMMY_VALUE_MAX]; /* values as applied with shimmy_config_set */
    double *value;                  /* numeric values (NaN if a value is not a number) */
    int numeric;                    /* every value is a number: plots use them as coordinates */
} sweep_axis;

struct shimmy_sweep {
    shimmy_config base;
    char identity[64]; /* hash of the caller's identity text */
    int naxes;
    sweep_axis axis[SHIMMY_SWEEP_AXES_MAX];
    size_t ncases;
};

/* What the journals hold for one case. */
typedef struct {
    int have;
    int status;
    shimmy_summary summary;
    char *message; /* failures only */
} case_result;

/* ---- sweep_util.c ---- */

/* FNV-1a: 64 bits from h (the identity of the base), 32 bits (journal line checksums). */

/* Growing text: journal headers, gnuplot scripts. bad is set when out of memory. */
typedef struct {
    char *p;
    size_t n, cap;
    int bad;
} sweep_text;

void sweep_text_printf(sweep_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Summary field i (summary_fields.h) as stored: a double or a long. */
double *sweep_summary_double(shimmy_summary *s, int i);
long *sweep_summary_long(shimmy_summary *s, int i);
long sweep_summary_long_get(const shimmy_summary *s, int i);

/* Every double NaN, every count 0. */
void sweep_summary_clear(shimmy_summary *s);

/* Free n results and their messages (NULL is allowed). */
void sweep_results_free(case_result *results, size_t n);

/* ---- sweep_spec.c ---- */

/* Index of case `index` along `axis`: mixed radix, the last axis fastest. */
int sweep_case_digit(const shimmy_sweep *s, size_t index, int axis);

/* ---- sweep_journal.c ---- */

/* DIR/journal.csv for rank 0, DIR/journal.R.csv for rank R; 0 if the path does not fit. */
int sweep_journal_name(const char *dir, int rank, char *buf, size_t n);

/* Create a journal holding only its header, atomically and durably (temp, fsync, rename, sync
 * of the directory), removing what a run killed while it made one left. */
int sweep_journal_create(const shimmy_sweep *s, const char *path, shimmy_error *err);

/* Whether path is no journal yet: missing, or ending before its header does (0 bytes: it holds
 * no case, and sweep_journal_create writes it anew). */
int sweep_journal_headerless(const shimmy_sweep *s, const char *path);

/* One journal line with its checksum and newline into buf; returns its length. */
size_t sweep_journal_line(char *buf, size_t n, size_t index, int status,
                          const shimmy_summary *sm, const char *message);

/* write(2) until all of p is written; -1 on error (errno set). */
int sweep_write_all(int fd, const char *p, size_t n);

/* Read every journal of dir into results (first record of a case wins); `any` tells whether
 * there was one; with `repair`, cut torn tails so that appends start clean. */
int sweep_journals_read(const shimmy_sweep *s, const char *dir, int repair, case_result *results,
                        size_t *nfound, int *any, shimmy_sweep_report *rep, shimmy_error *err);

/* ---- sweep_output.c ---- */

/* dir/sweep.csv from the results of every case, in case order. */
int sweep_write_csv(const shimmy_sweep *s, const char *dir, const case_result *res,
                    shimmy_error *err);

/* dir/sweep.png (1 varied key) or dir/sweep_map.png (2 keys); nothing for more keys. */
int sweep_write_plots(const shimmy_sweep *s, const char *dir, const case_result *res,
                      shimmy_error *err);

/* ---- sweep_loads.c ---- */

/* For a landing base (load = landing): dir/loads.csv, dir/design_loads.csv and, with plots,
 * dir/loads_envelope.png; nothing for another base. */
int sweep_write_loads(const shimmy_sweep *s, const char *dir, const case_result *res, int plots,
                      shimmy_error *err);

/* ---- sweep_mpi.c (rank 0 of 1 and no-ops when not built or not asked for MPI) ---- */

/* SHIMMY_EINVAL when MPI is asked for but not built in. */
int sweep_mpi_available(const shimmy_sweep_options *opt, shimmy_error *err);

void sweep_mpi_rank(const shimmy_sweep_options *opt, int *rank, int *size);

/* Rank 0's status and message to every rank. */
int sweep_mpi_share_status(const shimmy_sweep_options *opt, int rc, shimmy_error *err);

/* Worst status of all ranks; the message of the lowest failing rank. */
int sweep_mpi_worst_status(const shimmy_sweep_options *opt, int rc, shimmy_error *err);

/* Rank 0's done flags (ncases) and count of journalled cases to every rank. */
void sweep_mpi_share_done(const shimmy_sweep_options *opt, unsigned char *done, size_t ncases,
                          size_t *nfound);

/* Largest flag over all ranks (was any rank interrupted?). */
int sweep_mpi_any(const shimmy_sweep_options *opt, int flag);

#endif
