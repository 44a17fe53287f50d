/* Running a sweep: the cases not yet journalled, in parallel (OpenMP threads, optionally MPI
 * ranks), each finished case journalled with fsync so that a killed sweep resumes; then
 * sweep.csv in case order from the journals, the same for any number of jobs, ranks or
 * interruptions. Each case owns its state and configuration copy; the only shared data are
 * the base configuration and the prepared friction laws (read-only). */
#include <errno.h>
#include <fcntl.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "sweep_internal.h"

static int default_case(void *user, size_t index, const shimmy_config *cfg,
                        const shimmy_friction *friction, const shimmy_sim_options *options,
                        shimmy_summary *summary, shimmy_error *err)
{
    return friction ? shimmy_simulate_prepared(cfg, friction, options, summary, err)
                    : shimmy_simulate(cfg, options, summary, err);
}

/* Shared by the worker threads of one rank. */
typedef struct {
    const shimmy_sweep *s;
    const shimmy_sweep_options *opt;
    shimmy_sweep_case_fn fn;
    int fd;            /* this rank's journal, appended to */
    const char *jpath;
    volatile int stopped;
    int io_failed;
    shimmy_error io_err;
    size_t done, done_at_start, nran;
} runner;

static int stop_requested(runner *r)
{
    int st;
#pragma omp atomic read
    st = r->stopped;
    if (st)
        return 1;
    if (r->opt->should_stop && r->opt->should_stop(r->opt->stop_user)) {
#pragma omp atomic write
        r->stopped = 1;
        return 1;
    }
    return 0;
}

/* Progress hook of a running case: lets a stop request end the case early. */
static int case_progress(void *user, double t, double t_end) { return stop_requested(user); }

/* Prepared friction laws shared by the cases whose spot shape is the same: what
 * shimmy_simulate_friction reads (method, profile, semi-axes at t = 0 and the loads and tables
 * that set the aspect range). A shared law is the one the case would make: same results. */
enum { LAWS_MAX = 64 };

typedef struct {
    shimmy_config cfg; /* a case of this shape */
    shimmy_friction *law;
} law_entry;

static int table_equal(const shimmy_table *a, const shimmy_table *b)
{
    if (a->n != b->n)
        return 0;
    for (int i = 0; i < a->n; i++)
        if (a->x[i] != b->x[i] || a->y[i] != b->y[i])
            return 0;
    return 1;
}

static int same_shape(const shimmy_config *p, const shimmy_config *q)
{
    const shimmy_contact_config *a = &p->contact, *b = &q->contact;
    shimmy_spot sa, sb;
    shimmy_spot_at(a, 0.0, &sa);
    shimmy_spot_at(b, 0.0, &sb);
    return a->method == b->method && sa.pressure == sb.pressure && sa.exponent == sb.exponent &&
           sa.a == sb.a && sa.b == sb.b && a->spot.N == b->spot.N && a->load == b->load &&
           a->load_initial == b->load_initial && table_equal(&a->load_table, &b->load_table) &&
           table_equal(&a->a_of_N, &b->a_of_N) && table_equal(&a->b_of_N, &b->b_of_N);
}

/* law[k] for case todo[k]: shared where the shape repeats (NULL: the run makes its own). */
static void laws_prepare(const shimmy_sweep *s, const size_t *todo, size_t ntodo,
                         const shimmy_friction **law, law_entry *cache, int *ncache)
{
    *ncache = 0;
    for (size_t k = 0; k < ntodo; k++) {
        law[k] = NULL;
        shimmy_config cfg;
        if (shimmy_sweep_case_config(s, todo[k], &cfg, NULL) != SHIMMY_OK)
            continue;
        int j = 0;
        while (j < *ncache && !same_shape(&cache[j].cfg, &cfg))
            j++;
        if (j == *ncache) {
            if (*ncache == LAWS_MAX)
                continue;
            cache[j].cfg = cfg;
            cache[j].law = NULL;
            (*ncache)++;
            if (shimmy_simulate_friction(&cfg, &cache[j].law, NULL) != SHIMMY_OK)
                cache[j].law = NULL;
        }
        law[k] = cache[j].law;
    }
}

/* The first I/O failure of any thread is kept; it stops the sweep. */
static void io_failure(runner *r, const char *what, int errnum)
{
#pragma omp critical(sweep_journal)
    if (!r->io_failed) {
        r->io_failed = 1;
        shimmy_error_set(&r->io_err, SHIMMY_EIO, "%s: cannot %s: %s", r->jpath, what,
                         strerror(errnum));
    }
#pragma omp atomic write
    r->stopped = 1;
}

/* Run case `index` and journal it (one write of the whole line under a lock: lines never
 * interleave; then fdatasync). A case cut short by a stop is not a result: not journalled. */
static void run_one(runner *r, size_t index, const shimmy_friction *law)
{
    shimmy_config cfg;
    shimmy_summary sm;
    shimmy_error e = {0};
    sweep_summary_clear(&sm);
    shimmy_sim_options so = {.series = NULL, .progress = case_progress, .progress_user = r};
    int rc = shimmy_sweep_case_config(r->s, index, &cfg, &e);
    if (rc == SHIMMY_OK)
        rc = r->fn(r->opt->run_case_user, index, &cfg, law, &so, &sm, &e);
    if (rc == SHIMMY_EINTERRUPTED && stop_requested(r))
        return;
    if (rc != SHIMMY_OK && e.message[0] == '\0')
        snprintf(e.message, sizeof e.message, "%s", shimmy_status_string(rc));
    char line[SHIMMY_MESSAGE_MAX + 1024];
    size_t n = sweep_journal_line(line, sizeof line, index, rc, &sm,
                                  rc == SHIMMY_OK ? "" : e.message);
    int wrote, errnum = 0;
#pragma omp critical(sweep_journal)
    {
        wrote = sweep_write_all(r->fd, line, n) == 0;
        if (!wrote)
            errnum = errno;
    }
    if (!wrote) {
        io_failure(r, "append", errnum);
        return;
    }
    if (fdatasync(r->fd) != 0) {
        io_failure(r, "sync", errno);
        return;
    }
#pragma omp critical(sweep_journal)
    {
        r->done++;
        r->nran++;
        if (r->opt->progress)
            r->opt->progress(r->opt->progress_user, r->done, r->s->ncases, r->done_at_start);
    }
}

/* Run the given cases with OpenMP, journalling each to fd. */
static int run_cases(const shimmy_sweep *s, const size_t *todo, size_t ntodo, int fd,
                     const char *jpath, const shimmy_sweep_options *opt, size_t done_at_start,
                     size_t *ran, int *interrupted, shimmy_error *err)
{
    runner r = {.s = s, .opt = opt, .fn = opt->run_case ? opt->run_case : default_case,
                .fd = fd, .jpath = jpath, .done = done_at_start, .done_at_start = done_at_start};
    /* default: OMP_NUM_THREADS if set (K MPI ranks on one node), else every core */
    int jobs = opt->jobs > 0 ? opt->jobs : omp_get_max_threads();
    const shimmy_friction **law = calloc(ntodo + 1, sizeof *law);
    law_entry *cache = malloc(LAWS_MAX * sizeof *cache);
    int ncache = 0;
    if (!law) {
        free(cache);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    }
    if (cache)
        laws_prepare(s, todo, ntodo, law, cache, &ncache);
#pragma omp parallel for schedule(dynamic, 1) num_threads(jobs)
    for (long k = 0; k < (long)ntodo; k++)
        if (!stop_requested(&r))
            run_one(&r, todo[k], law[k]);
    for (int j = 0; j < ncache; j++)
        shimmy_friction_delete(cache[j].law);
    free(cache);
    free(law);
    *ran = r.nran;
    if (r.io_failed) {
        if (err)
            *err = r.io_err;
        return SHIMMY_EIO;
    }
    *interrupted = r.stopped;
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* shimmy_sweep_run: rank 0 prepares dir, every rank runs its share, rank 0 gathers.         */

typedef struct {
    const shimmy_sweep *s;
    const char *dir;
    const shimmy_sweep_options *opt;
    shimmy_sweep_report *rep;
    int rank, nranks;
    case_result *res;    /* ncases, from the journals */
    unsigned char *done; /* ncases: journalled already */
    size_t nfound;       /* how many */
    size_t *todo, ntodo; /* this rank's share */
    int lockfd, fd;
    char jpath[SWEEP_PATH_MAX];
    int interrupted;
} sweep_state;

/* Rank 0: the directory, its lock (one sweep at a time: a second would cut the first's
 * journal), the journals checked, repaired and read. */
static int prepare_dir(sweep_state *st, shimmy_error *err)
{
    const char *dir = st->dir;
    int rc = shimmy_mkdir_p(dir, err);
    char lpath[SWEEP_PATH_MAX];
    snprintf(lpath, sizeof lpath, "%s/.sweep.lock", dir);
    if (rc == SHIMMY_OK && (st->lockfd = open(lpath, O_RDWR | O_CREAT | O_CLOEXEC, 0666)) < 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open: %s", lpath, strerror(errno));
    if (rc == SHIMMY_OK && flock(st->lockfd, LOCK_EX | LOCK_NB) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO,
                              "%s is in use by another running sweep (%s is locked)", dir, lpath);
    int any = 0;
    if (rc == SHIMMY_OK)
        rc = sweep_journals_read(st->s, dir, st->opt->resume, st->res, &st->nfound, &any, st->rep,
                                 err);
    if (rc == SHIMMY_OK && any && !st->opt->resume)
        rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                              "%s holds the journal of a sweep (%s/journal.csv): resume it, or "
                              "choose another directory",
                              dir, dir);
    for (size_t c = 0; c < st->s->ncases && rc == SHIMMY_OK; c++)
        st->done[c] = (unsigned char)st->res[c].have;
    return rc;
}

/* This rank's share (every nranks-th case still to do) and its journal, open for appending. */
static int plan_share(sweep_state *st, shimmy_error *err)
{
    size_t ncases = st->s->ncases, k = 0;
    st->todo = malloc((ncases - st->nfound) / (size_t)st->nranks * sizeof *st->todo +
                      sizeof *st->todo);
    if (!st->todo)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    for (size_t c = 0; c < ncases; c++)
        if (!st->done[c] && k++ % (size_t)st->nranks == (size_t)st->rank)
            st->todo[st->ntodo++] = c;
    if (!sweep_journal_name(st->dir, st->rank, st->jpath, sizeof st->jpath))
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", st->dir);
    int rc = SHIMMY_OK;
    if (sweep_journal_headerless(st->s, st->jpath)) /* missing, or empty: a new one */
        rc = sweep_journal_create(st->s, st->jpath, err);
    if (rc == SHIMMY_OK && (st->fd = open(st->jpath, O_WRONLY | O_APPEND | O_CLOEXEC)) < 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open for appending: %s", st->jpath,
                              strerror(errno));
    return rc;
}

/* Rank 0: every journal into sweep.csv, in case order, and the plots. */
static int gather(sweep_state *st, shimmy_error *err)
{
    const shimmy_sweep *s = st->s;
    sweep_results_free(st->res, s->ncases);
    st->res = calloc(s->ncases, sizeof *st->res);
    size_t nfound = 0, dropped = st->rep->dropped_lines;
    int any;
    int rc = st->res ? sweep_journals_read(s, st->dir, 0, st->res, &nfound, &any, st->rep, err)
                     : shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    st->rep->dropped_lines = dropped; /* counted once, on the first read */
    if (rc == SHIMMY_OK && nfound < s->ncases)
        rc = shimmy_error_set(err, st->interrupted ? SHIMMY_EINTERRUPTED : SHIMMY_EIO,
                              "%s after %zu of %zu cases (journalled in %s); resuming the sweep "
                              "finishes it",
                              st->interrupted ? "interrupted" : "journals incomplete", nfound,
                              s->ncases, st->dir);
    for (size_t c = 0; c < s->ncases && rc == SHIMMY_OK; c++)
        st->rep->failed += st->res[c].status != SHIMMY_OK;
    if (rc == SHIMMY_OK)
        rc = sweep_write_csv(s, st->dir, st->res, err);
    if (rc == SHIMMY_OK && st->opt->plots)
        rc = sweep_write_plots(s, st->dir, st->res, err);
    if (rc == SHIMMY_OK)
        rc = sweep_write_loads(s, st->dir, st->res, st->opt->plots, err);
    return rc;
}

int shimmy_sweep_run(const shimmy_sweep *s, const char *dir, const shimmy_sweep_options *options,
                     shimmy_sweep_report *report, shimmy_error *err)
{
    shimmy_sweep_options opt_default = {0};
    shimmy_sweep_report rep_local;
    sweep_state st = {.s = s, .dir = dir, .opt = options ? options : &opt_default,
                      .rep = report ? report : &rep_local, .lockfd = -1, .fd = -1};
    memset(st.rep, 0, sizeof *st.rep);
    st.rep->cases = s->ncases;
    sweep_mpi_rank(st.opt, &st.rank, &st.nranks);
    int rc = sweep_mpi_available(st.opt, err);
    if (rc != SHIMMY_OK)
        return rc;
    if (strlen(dir) > SWEEP_PATH_MAX - 64)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", dir);
    if (st.opt->plots && strpbrk(dir, "\n\r")) /* found before the journals, not at the plots */
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "sweep directory '%s' holds a line break, which gnuplot cannot "
                                "take in a file name: expected one line, or no plots", dir);
    st.res = calloc(s->ncases, sizeof *st.res);
    st.done = calloc(s->ncases, 1);
    if (!st.res || !st.done)
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory for %zu cases", s->ncases);
    if (st.rank == 0 && rc == SHIMMY_OK)
        rc = prepare_dir(&st, err);
    rc = sweep_mpi_worst_status(st.opt, rc, err); /* rank 0's setup, or any rank out of memory */
    if (rc == SHIMMY_OK)
        sweep_mpi_share_done(st.opt, st.done, s->ncases, &st.nfound);
    st.rep->journalled_before = st.nfound;
    if (rc == SHIMMY_OK)
        rc = plan_share(&st, err);
    if (rc == SHIMMY_OK)
        rc = run_cases(s, st.todo, st.ntodo, st.fd, st.jpath, st.opt, st.nfound, &st.rep->run,
                       &st.interrupted, err);
    if (st.fd >= 0 && close(st.fd) != 0 && rc == SHIMMY_OK)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot close: %s", st.jpath, strerror(errno));
    rc = sweep_mpi_worst_status(st.opt, rc, err);
    if (rc == SHIMMY_OK)
        st.interrupted = sweep_mpi_any(st.opt, st.interrupted);
    if (st.rank == 0 && rc == SHIMMY_OK)
        rc = gather(&st, err);
    rc = sweep_mpi_share_status(st.opt, rc, err);
    if (st.lockfd >= 0)
        close(st.lockfd);
    sweep_results_free(st.res, s->ncases);
    free(st.done);
    free(st.todo);
    return rc;
}
