/* shimmy sweep CONFIG --vary S.K=SPEC... --out DIR [--jobs N] [--resume] [--no-plot]:
 * parameter studies over touchdowns (the engine: src/sweep_*.c, docs/studies.md). */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef SHIMMY_HAVE_MPI
#include <mpi.h>
#endif

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"

static volatile sig_atomic_t sweep_signal;

/* The first signal stops the sweep gracefully; a second kills, its temporaries and plotting
 * child cleaned up first (shimmy_cleanup is async-signal-safe). */
static void on_signal(int sig)
{
    if (!sweep_signal) {
        sweep_signal = sig;
        return;
    }
    shimmy_cleanup();
    signal(sig, SIG_DFL);
    raise(sig); /* delivered, by the default action, when this handler returns */
}

static int sweep_should_stop(void *user) { return sweep_signal != 0; }

typedef struct {
    cli_progress bar;
    double t0;
} sweep_progress;

static void sweep_report_progress(void *user, size_t done, size_t total, size_t done_at_start)
{
    sweep_progress *p = user;
    double dt = cli_now() - p->t0;
    double rate = dt > 0 ? (double)(done - done_at_start) / dt : 0;
    char detail[160];
    snprintf(detail, sizeof detail, "%zu/%zu cases, %.3g cases/s", done, total, rate);
    /* the fraction of this run (not of the sweep), so that the time left holds on --resume */
    size_t todo = total - done_at_start;
    cli_progress_update(&p->bar, todo ? (double)(done - done_at_start) / (double)todo : 1,
                        detail);
}

static const char usage[] =
    "usage: shimmy sweep CONFIG --vary SECTION.KEY=SPEC [--vary ...] --out DIR\n"
    "                    [--jobs N] [--resume] [--set SECTION.KEY=VALUE]... [--no-plot]\n"
    "\n"
    "  SPEC            start:stop:count (evenly spaced, ends included) or v1,v2,...;\n"
    "                  several --vary make the full product, the last varying fastest\n"
    "  --out DIR       DIR/sweep.csv (one row per case, in case order), DIR/journal*.csv,\n"
    "                  DIR/sweep.png (1 varied key) or DIR/sweep_map.png (2 keys);\n"
    "                  for a landing (load = landing) also DIR/loads.csv,\n"
    "                  DIR/design_loads.csv and DIR/loads_envelope.png\n"
    "  --jobs N        cases in parallel (OpenMP); default: OMP_NUM_THREADS, else all\n"
    "                  cores\n"
    "  --resume        continue a sweep killed or interrupted in DIR\n"
    "  --set S.K=V     override of CONFIG before the sweep (part of its identity)\n"
    "  --no-plot       no gnuplot PNGs\n"
    "\n"
    "Results are the same to the bit for any N, any number of MPI ranks, and any\n"
    "interruption followed by --resume.\n";

/* The bytes of CONFIG and the --set list: the identity a journal is checked against. */
static char *identity_text(const char *path, const char *const *sets, int nsets)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *t = malloc(cap);
    size_t got;
    while (t && (got = fread(t + n, 1, cap - n - 1, f)) > 0) {
        n += got;
        if (cap - n < 2) {
            char *u = realloc(t, 2 * cap);
            if (!u) {
                free(t);
                t = NULL;
                break;
            }
            t = u;
            cap *= 2;
        }
    }
    if (ferror(f)) { /* a partial identity would not match a resumed sweep's */
        free(t);
        t = NULL;
    }
    fclose(f);
    for (int i = 0; t && i < nsets; i++) {
        size_t m = strlen(sets[i]);
        char *u = realloc(t, n + m + 8);
        if (!u) {
            free(t);
            return NULL;
        }
        t = u;
        memcpy(t + n, "\n--set ", 7);
        memcpy(t + n + 7, sets[i], m);
        n += m + 7;
    }
    if (t)
        t[n] = '\0';
    return t;
}

/* Launched by mpirun (Open MPI, MPICH, PMIx)? Then share the cases among the ranks. */
static int launched_by_mpi(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

/* The sweep of CONFIG (+ --set) over the --vary specs. */
static int build_sweep(const char *config, const cli_list *sets, const cli_list *vary,
                       char **identity, shimmy_sweep **sweep, shimmy_error *err)
{
    shimmy_config base;
    int rc = cli_load_config(config, SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,
                             sets->item, sets->n, &base, err);
    if (rc == SHIMMY_OK && !(*identity = identity_text(config, sets->item, sets->n)))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot read: %s", config, strerror(errno));
    if (rc == SHIMMY_OK)
        rc = shimmy_sweep_create(&base, *identity, sweep, err);
    for (int i = 0; rc == SHIMMY_OK && i < vary->n; i++)
        rc = shimmy_sweep_vary(*sweep, vary->item[i], err);
    return rc;
}

/* The journal lines a resume ignored, and what became of their cases, as far as it is known: a
 * line that fails its checksum names no case for sure, so only a finished sweep tells that every
 * case without a good record (theirs among them, unless another line held it) was run again. */
static void report_dropped(const shimmy_sweep_report *rep, int rc)
{
    const size_t missing = rep->cases - rep->journalled_before;
    fprintf(stderr, "shimmy sweep: %zu torn or corrupt journal line(s) ignored; ",
            rep->dropped_lines);
    if (rc == SHIMMY_OK && missing > 0)
        fprintf(stderr, "the %zu case(s) without a good record were run (again, for those a "
                        "torn or corrupt line held)\n", missing);
    else if (rc == SHIMMY_OK)
        fprintf(stderr, "every case had a good record, so none was run again\n");
    else if (rep->run > 0)
        fprintf(stderr, "%zu case(s) without a good record were run before the sweep stopped; "
                        "the rest run on --resume\n", rep->run);
    else
        fprintf(stderr, "no case was run again (the cases without a good record run on "
                        "--resume)\n");
}

/* Run it with SIGINT/SIGTERM handled: running cases stop, finished ones are journalled; a
 * second signal kills. Prints the outcome (rank 0); returns the exit status. */
static int run_sweep(const shimmy_sweep *sweep, const char *out, int jobs, int resume,
                     int plots, int rank, int use_mpi)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    sweep_progress prog;
    cli_progress_begin(&prog.bar, "sweep");
    prog.bar.tty = prog.bar.tty && rank == 0;
    prog.t0 = cli_now();
    shimmy_sweep_options opt = {
        .jobs = jobs, /* 0: OMP_NUM_THREADS, else all cores (shimmy_sweep_run) */
        .resume = resume,
        .plots = plots,
        .mpi = use_mpi,
        .progress = sweep_report_progress,
        .progress_user = &prog,
        .should_stop = sweep_should_stop,
    };
    shimmy_sweep_report rep;
    shimmy_error err = {0};
    int rc = shimmy_sweep_run(sweep, out, &opt, &rep, &err);
    cli_progress_end(&prog.bar);
    if (rank != 0)
        return cli_exit_status(rc);
    if (rep.dropped_lines > 0)
        report_dropped(&rep, rc);
    if (rc == SHIMMY_EINTERRUPTED) {
        fprintf(stderr, "shimmy sweep: %s: run again with --resume to finish\n", err.message);
        return cli_exit_status(rc);
    }
    if (rc == SHIMMY_ECONFIG) { /* the journals in DIR: another sweep's, or no --resume */
        fprintf(stderr, "shimmy sweep: %s (see --resume and --out)\n", err.message);
        return cli_exit_status(rc);
    }
    if (rc != SHIMMY_OK)
        return cli_fail("sweep", &err);
    printf("sweep: %zu cases (%zu from the journal, %zu run%s), %zu failed; %s/sweep.csv\n",
           rep.cases, rep.journalled_before, rep.run, use_mpi ? " on rank 0" : "", rep.failed,
           out);
    return 0;
}

static int sweep_main(int argc, char **argv, int rank, int use_mpi)
{
    const char *cmd = "sweep", *config = NULL, *out = NULL;
    int jobs = 0, resume = 0, no_plot = 0;
    cli_list vary = {.n = 0}, sets = {.n = 0};
    const cli_option options[] = {
        {"--vary", CLI_LIST, "SECTION.KEY=SPEC", &vary, 0, 0},
        {"--out", CLI_VALUE, "DIR", &out, 0, 0},
        {"--jobs", CLI_INT, "N", &jobs, 1, 4096},
        {"--resume", CLI_FLAG, NULL, &resume, 0, 0},
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {"--no-plot", CLI_FLAG, NULL, &no_plot, 0, 0},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, usage, options, "CONFIG", &config, rank != 0};
    int status = cli_parse(&c, argc, argv);
    if (status != CLI_GO_ON)
        return status;
    if (!config)
        return rank == 0 ? cli_usage_error(cmd, "CONFIG missing (for example examples/rg1.ini)")
                         : 2;
    if (!out)
        return rank == 0 ? cli_usage_error(cmd, "--out DIR missing") : 2;
    if (!no_plot && strpbrk(out, "\n\r")) /* before any journal is written */
        return rank == 0 ? cli_check_plot_dir(cmd, "--out", out, "--no-plot") : 2;
    if (vary.n == 0)
        return rank == 0 ? cli_usage_error(cmd, "no --vary SECTION.KEY=SPEC given") : 2;
    shimmy_sweep *sweep = NULL;
    char *identity = NULL;
    shimmy_error err = {0};
    if (build_sweep(config, &sets, &vary, &identity, &sweep, &err) != SHIMMY_OK)
        status = rank == 0 ? cli_fail(cmd, &err) : cli_exit_status(err.status);
    else
        status = run_sweep(sweep, out, jobs, resume, !no_plot, rank, use_mpi);
    shimmy_sweep_free(sweep);
    free(identity);
    return status;
}

int cmd_sweep(int argc, char **argv)
{
    int use_mpi = 0, rank = 0;
#ifdef SHIMMY_HAVE_MPI
    if (launched_by_mpi()) {
        int provided;
        if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
            fprintf(stderr, "shimmy sweep: MPI_Init_thread failed\n");
            return 1;
        }
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        use_mpi = 1;
    }
#else
    const char *size = getenv("OMPI_COMM_WORLD_SIZE") ? getenv("OMPI_COMM_WORLD_SIZE")
                                                       : getenv("PMI_SIZE");
    if (launched_by_mpi() && size && atoi(size) > 1) {
        fprintf(stderr, "shimmy sweep: started by mpirun, but built without MPI (configure with "
                        "-DSHIMMY_MPI=ON); every rank would run the whole sweep\n");
        return 2;
    }
#endif
    int status = sweep_main(argc, argv, rank, use_mpi);
#ifdef SHIMMY_HAVE_MPI
    if (use_mpi)
        MPI_Finalize();
#endif
    return status;
}
