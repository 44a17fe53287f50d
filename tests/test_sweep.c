/* Parameter sweeps: value specs and their errors, case order, overrides, the journal (torn and
 * corrupt lines, foreign journals), stop and SIGKILL followed by resume, bit-identity for any
 * number of jobs, failing cases, and a real touchdown against a direct run. Fake cases are
 * injected through shimmy_sweep_options.run_case. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "slurp.h"
#include "shimmy.h"

static char root[256];

static void sleep_ms(double ms)
{
    struct timespec ts = {(time_t)(ms / 1000), (long)(fmod(ms, 1000) * 1e6)};
    nanosleep(&ts, NULL);
}

static int same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *ta = slurp(a, &na), *tb = slurp(b, &nb);
    int same = ta && tb && na == nb && memcmp(ta, tb, na) == 0;
    free(ta);
    free(tb);
    return same;
}

static void dir_path(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", root, name);
}

/* A fake touchdown: every summary value a smooth function of the case's overrides, so that a
 * wrong override or a row out of order shows. Fails on cases whose f1 is 0.45. */
typedef struct {
    double slow_ms;  /* sleep per case */
    int fail_f1_045; /* fail when f1 == 0.45 */
} fake_opts;

static int fake_case(void *user, size_t index, const shimmy_config *cfg,
                     const shimmy_friction *friction, const shimmy_sim_options *options,
                     shimmy_summary *s, shimmy_error *err)
{
    const fake_opts *fo = user;
    double f1 = cfg->contact.spot.f1, h = cfg->contact.spot.h, V = cfg->run.V;
    if (fo && fo->slow_ms > 0) {
        for (int k = 0; k < 10; k++) {
            sleep_ms(fo->slow_ms / 10);
            if (options->progress && options->progress(options->progress_user, k, 10))
                return shimmy_error_set(err, SHIMMY_EINTERRUPTED, "stopped at %d", k);
        }
    }
    if (fo && fo->fail_f1_045 && f1 == 0.45)
        return shimmy_error_set(err, SHIMMY_ESOLVER, "fake failure, \"f1\" = %g\nsecond line", f1);
    s->spinup_time = sin(f1) + h / 3.0;
    s->max_abs_nx_g = exp(-h) * f1 + V * 1e-3;
    s->t_max_nx = 1.0 / 3.0 + index;
    s->max_abs_nx_after_spinup_g = f1 * f1;
    s->max_abs_ny_g = h * f1 / 7.0;
    s->t_max_ny = sqrt(2.0) * f1;
    s->max_abs_ny_after_spinup_g = cos(h);
    s->max_abs_x = 1e-3 * f1;
    s->max_abs_y = 1e-4 * h;
    s->max_abs_gamma = NAN;
    s->beat_period_y = index % 2 ? NAN : 0.7;
    s->energy_error = 1e-12 * (double)(index + 1);
    s->rhs_evaluations = (long)(1000 * f1) + (long)index;
    s->steps = (long)index * 3;
    s->wall_seconds = 0;
    return SHIMMY_OK;
}

static shimmy_sweep *make_sweep(const char *identity, const char *v1, const char *v2)
{
    shimmy_config base;
    shimmy_error err = {0};
    if (shimmy_config_rg1(&base, &err) != SHIMMY_OK) {
        fprintf(stderr, "rg1: %s\n", err.message);
        return NULL;
    }
    shimmy_sweep *s = NULL;
    if (shimmy_sweep_create(&base, identity, &s, &err) != SHIMMY_OK)
        return NULL;
    if ((v1 && shimmy_sweep_vary(s, v1, &err) != SHIMMY_OK) ||
        (v2 && shimmy_sweep_vary(s, v2, &err) != SHIMMY_OK)) {
        fprintf(stderr, "vary: %s\n", err.message);
        shimmy_sweep_free(s);
        return NULL;
    }
    return s;
}

static void test_specs(void)
{
    shimmy_sweep *s = make_sweep("id", "contact.rolling_h=0:12:7", "contact.f1=0.3, 0.6,0.9");
    CHECK(s != NULL, "sweep built");
    if (!s)
        return;
    CHECK(shimmy_sweep_case_count(s) == 21, "7 x 3 cases, got %zu", shimmy_sweep_case_count(s));
    CHECK(shimmy_sweep_axis_count(s) == 2, "two axes");
    CHECK(!strcmp(shimmy_sweep_axis_name(s, 0), "contact.rolling_h"), "axis name");
    /* last key fastest: case 3 * i + j has h index i, f1 index j */
    const char *h_want[7] = {"0", "2", "4", "6", "8", "10", "12"};
    const char *f_want[3] = {"0.3", "0.6", "0.9"};
    for (size_t c = 0; c < 21; c++) {
        CHECK(!strcmp(shimmy_sweep_case_value(s, c, 0), h_want[c / 3]), "case %zu h %s", c,
              shimmy_sweep_case_value(s, c, 0));
        CHECK(!strcmp(shimmy_sweep_case_value(s, c, 1), f_want[c % 3]), "case %zu f1 %s", c,
              shimmy_sweep_case_value(s, c, 1));
        shimmy_config cfg;
        shimmy_error err = {0};
        CHECK(shimmy_sweep_case_config(s, c, &cfg, &err) == SHIMMY_OK, "case %zu: %s", c,
              err.message);
        CHECK(cfg.contact.spot.h == 2.0 * (double)(c / 3), "case %zu h = %g", c, cfg.contact.spot.h);
        CHECK(cfg.contact.spot.f1 == strtod(f_want[c % 3], NULL), "case %zu f1", c);
        CHECK(cfg.contact.spot.f2 == 0.5, "f2 untouched");
    }
    CHECK(shimmy_sweep_case_value(s, 21, 0) == NULL, "index out of range");
    shimmy_sweep_free(s);

    /* range values are the closest doubles to start + (stop - start) i / (count - 1) */
    s = make_sweep("id", "run.speed=40:90:11", NULL);
    CHECK(s && shimmy_sweep_case_count(s) == 11, "11 speeds");
    for (size_t c = 0; s && c < 11; c++) {
        shimmy_config cfg;
        shimmy_sweep_case_config(s, c, &cfg, NULL);
        CHECK(cfg.run.V == 40.0 + 5.0 * (double)c, "speed %zu = %.17g", c, cfg.run.V);
    }
    shimmy_sweep_free(s);
    s = make_sweep("id", "contact.f1=0.3:0.9:7", NULL);
    for (size_t c = 0; s && c < 7; c++) {
        shimmy_config cfg;
        shimmy_sweep_case_config(s, c, &cfg, NULL);
        char txt[32];
        snprintf(txt, sizeof txt, "%.15g", 0.3 + (0.9 - 0.3) * (double)c / 6.0);
        double want = strtod(txt, NULL);
        CHECK(fabs(want - (0.3 + 0.1 * (double)c)) < 1e-15, "f1 %zu near 0.3 + 0.1 i", c);
        CHECK(cfg.contact.spot.f1 == want, "f1 %zu = %.17g want %.17g", c, cfg.contact.spot.f1, want);
    }
    shimmy_sweep_free(s);

    /* bad specs: each is bad input (SHIMMY_ECONFIG) with a message naming the spec */
    const char *bad[] = {"contact.f1=0.3:0.9",     "contact.f1=0.3:0.9:0",   "contact.f1=a:0.9:3",
                         "contact.f1=0.3:0.9:2.5", "contact.f1=",            "contact.f1=0.3,,0.5",
                         "contactf1=0.3",          "contact.nokey=1,2",      "contact.f1=-1,0.5",
                         "contact.f1=0.3:0.9:3:4", "contact.f1=0.3:0.9:1",   "nosuch.f1=1",
                         "contact.f1",             "contact.f1=0.3:0.9:1e9", "run.speed=40:nan:3"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        shimmy_config base;
        shimmy_config_rg1(&base, NULL);
        shimmy_sweep *t = NULL;
        shimmy_error err = {0};
        shimmy_sweep_create(&base, "id", &t, NULL);
        int rc = shimmy_sweep_vary(t, bad[i], &err);
        CHECK(rc == SHIMMY_ECONFIG, "'%s' gives %d (%s)", bad[i], rc, err.message);
        CHECK(strstr(err.message, "vary ") != NULL, "'%s': message '%s'", bad[i], err.message);
        CHECK(shimmy_sweep_case_count(t) == 1, "a refused spec adds no axis");
        shimmy_sweep_free(t);
    }
    /* the same key twice */
    s = make_sweep("id", "contact.f1=0.3,0.4", NULL);
    shimmy_error err = {0};
    CHECK(s && shimmy_sweep_vary(s, "contact.f1=0.5", &err) == SHIMMY_ECONFIG, "key twice");
    shimmy_sweep_free(s);
}

static size_t journal_lines(const char *dir)
{
    size_t n = 0;
    char path[512];
    for (int r = 0; r < 4; r++) {
        if (r == 0)
            snprintf(path, sizeof path, "%s/journal.csv", dir);
        else
            snprintf(path, sizeof path, "%s/journal.%d.csv", dir, r);
        char *t = slurp(path, NULL);
        if (!t)
            continue;
        for (char *p = t; *p;) {
            char *nl = strchr(p, '\n');
            if (*p != '#')
                n++;
            if (!nl)
                break;
            p = nl + 1;
        }
        free(t);
    }
    return n;
}

/* sweep.csv holds rows 0..n-1 in order, each once. */
static int rows_in_order(const char *csv, size_t n)
{
    char *t = slurp(csv, NULL);
    if (!t)
        return 0;
    size_t row = 0;
    char *p = strchr(t, '\n');
    while (p && p[1]) {
        p++;
        if (strtoul(p, NULL, 10) != row)
            break;
        row++;
        p = strchr(p, '\n');
    }
    free(t);
    return row == n;
}

static int run(const shimmy_sweep *s, const char *dir, int jobs, int resume, fake_opts *fo,
               int (*stop)(void *), void *stop_user, shimmy_sweep_report *rep, shimmy_error *err)
{
    shimmy_sweep_options opt = {.jobs = jobs, .resume = resume, .plots = 0,
                                .run_case = fake_case, .run_case_user = fo,
                                .should_stop = stop, .stop_user = stop_user};
    return shimmy_sweep_run(s, dir, &opt, rep, err);
}

static int stop_after(void *user)
{
    /* stop once the journal holds a few cases (count read from the progress hook) */
    volatile size_t *done = user;
    return *done >= 5;
}

static void count_progress(void *user, size_t done, size_t total, size_t at_start)
{
    *(volatile size_t *)user = done - at_start;
}

static void test_runs(void)
{
    shimmy_sweep *s = make_sweep("base A", "contact.rolling_h=0:12:4", "contact.f1=0.3:0.6:5");
    CHECK(s != NULL, "sweep");
    if (!s)
        return;
    size_t n = shimmy_sweep_case_count(s);
    char d1[300], d2[300], d3[300], d4[300], c1[320], c2[320], c3[320], c4[320];
    dir_path(d1, sizeof d1, "jobs1");
    dir_path(d2, sizeof d2, "jobs2");
    dir_path(d3, sizeof d3, "stopped");
    dir_path(d4, sizeof d4, "killed");
    snprintf(c1, sizeof c1, "%s/sweep.csv", d1);
    snprintf(c2, sizeof c2, "%s/sweep.csv", d2);
    snprintf(c3, sizeof c3, "%s/sweep.csv", d3);
    snprintf(c4, sizeof c4, "%s/sweep.csv", d4);
    fake_opts fo = {0, 1};
    shimmy_error err = {0};
    shimmy_sweep_report rep;

    /* SIGKILL in the middle (first, before this process starts OpenMP threads: fork-safe) */
    fake_opts slow = {10, 1};
    pid_t pid = fork();
    if (pid == 0) {
        run(s, d4, 2, 0, &slow, NULL, NULL, NULL, NULL);
        _exit(0);
    }
    /* kill once a few cases are journalled: the middle of the sweep */
    for (int k = 0; k < 5000 && journal_lines(d4) < 3; k++)
        sleep_ms(1);
    kill(pid, SIGKILL);
    int wst;
    waitpid(pid, &wst, 0);
    CHECK(WIFSIGNALED(wst), "child killed");
    size_t before = journal_lines(d4);
    CHECK(before >= 3 && before < n, "killed in the middle: %zu of %zu journalled", before, n);
    /* a line torn by the kill (no newline) and a corrupt one: both ignored */
    char jp[400];
    snprintf(jp, sizeof jp, "%s/journal.csv", d4);
    FILE *f = fopen(jp, "a");
    fputs("0badc0de 7,0,0x1p+0,", f);
    fclose(f);

    CHECK(run(s, d1, 1, 0, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "jobs 1: %s", err.message);
    CHECK(rep.cases == n && rep.run == n && rep.journalled_before == 0, "report %zu %zu", rep.cases,
          rep.run);
    CHECK(rep.failed == 4, "f1 = 0.45 fails for 4 values of h: %zu", rep.failed);
    CHECK(run(s, d2, 2, 0, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "jobs 2: %s", err.message);
    CHECK(same_file(c1, c2), "sweep.csv identical for 1 and 2 jobs");
    CHECK(rows_in_order(c1, n), "rows in case order");
    CHECK(journal_lines(d1) == n, "one journal line per case");

    /* a failing case: its row, status with the reason, quoted; NaN values */
    char *t = slurp(c1, NULL);
    CHECK(t && strstr(t, ",0.45,nan,nan,") != NULL, "failed row has nan values");
    CHECK(t && strstr(t, "\"time integration failed: fake failure, \"\"f1\"\" = 0.45 second line\"") != NULL,
          "status column quotes the reason");
    CHECK(t && strstr(t, "case,contact.rolling_h,contact.f1,spinup_time,") == t, "header");
    CHECK(t && !strstr(t, "wall_seconds"), "no wall_seconds in sweep.csv");
    /* an independent value: row of h = 8, f1 = 0.375 has spinup_time sin(0.375) + 8/3 */
    char want[128];
    snprintf(want, sizeof want, "\n11,8,0.375,%.17g,", sin(0.375) + 8.0 / 3.0);
    CHECK(t && strstr(t, want) != NULL, "row 11 holds the fake's value");
    free(t);

    /* not --resume on a directory with a journal: refused */
    CHECK(run(s, d1, 1, 0, &fo, NULL, NULL, &rep, &err) == SHIMMY_ECONFIG, "journal present");
    CHECK(strstr(err.message, "resume") != NULL, "message: %s", err.message);
    /* --resume of a complete sweep: nothing run, same file */
    CHECK(run(s, d1, 2, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "resume complete");
    CHECK(rep.run == 0 && rep.journalled_before == n, "nothing rerun: %zu", rep.run);
    CHECK(same_file(c1, c2), "same sweep.csv");

    /* a foreign journal: other base, other spec, other order */
    shimmy_sweep *other = make_sweep("base B", "contact.rolling_h=0:12:4", "contact.f1=0.3:0.6:5");
    CHECK(run(other, d1, 1, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_ECONFIG, "other base");
    CHECK(strstr(err.message, "another sweep") && strstr(err.message, "# base"), "says base: %s",
          err.message);
    shimmy_sweep_free(other);
    other = make_sweep("base A", "contact.rolling_h=0:12:5", "contact.f1=0.3:0.6:5");
    CHECK(run(other, d1, 1, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_ECONFIG, "other spec");
    CHECK(strstr(err.message, "# vary contact.rolling_h=0:12:4") != NULL, "says vary: %s",
          err.message);
    shimmy_sweep_free(other);
    other = make_sweep("base A", "contact.f1=0.3:0.6:5", "contact.rolling_h=0:12:4");
    CHECK(run(other, d1, 1, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_ECONFIG, "other order");
    shimmy_sweep_free(other);

    /* stop request (SIGINT's path): slow cases, running ones cut short and not journalled */
    volatile size_t done = 0;
    shimmy_sweep_options opt = {.jobs = 2, .plots = 0, .run_case = fake_case,
                                .run_case_user = &slow, .progress = count_progress,
                                .progress_user = (void *)&done, .should_stop = stop_after,
                                .stop_user = (void *)&done};
    int rc = shimmy_sweep_run(s, d3, &opt, &rep, &err);
    CHECK(rc == SHIMMY_EINTERRUPTED, "stopped: %d %s", rc, err.message);
    CHECK(strstr(err.message, "resuming") != NULL, "says how to continue: %s", err.message);
    CHECK(access(c3, F_OK) != 0, "no sweep.csv after a stop");
    size_t part = journal_lines(d3);
    CHECK(part >= 5 && part < n, "journalled %zu (>= 5, < %zu)", part, n);
    CHECK(run(s, d3, 2, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "resume: %s", err.message);
    CHECK(rep.journalled_before == part && rep.run == n - part, "resume ran the rest: %zu + %zu",
          rep.journalled_before, rep.run);
    CHECK(same_file(c1, c3), "stopped + resumed = uninterrupted");
    CHECK(journal_lines(d3) == n, "each case once in the journal");

    /* after SIGKILL: resume drops the torn line and finishes */
    CHECK(run(s, d4, 2, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "resume after kill: %s",
          err.message);
    CHECK(rep.dropped_lines >= 1, "torn line dropped: %zu", rep.dropped_lines);
    CHECK(rep.journalled_before == before, "journalled before kill %zu, found %zu", before,
          rep.journalled_before);
    CHECK(same_file(c1, c4), "killed + resumed = uninterrupted");
    CHECK(journal_lines(d4) == n, "torn tail cut, each case once: %zu", journal_lines(d4));

    /* a corrupt line in the middle of a journal: ignored, its case run again */
    t = slurp(jp, NULL);
    char *line = t ? strstr(t, "\n# columns") : NULL;
    line = line ? strchr(line + 1, '\n') : NULL;
    if (line) {
        line[3] ^= 1; /* a checksum digit of the first record */
        f = fopen(jp, "w");
        fputs(t, f);
        fclose(f);
    }
    free(t);
    remove(c4);
    CHECK(run(s, d4, 1, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "resume corrupt: %s",
          err.message);
    CHECK(rep.dropped_lines == 1 && rep.run == 1, "one line dropped (%zu), one case rerun (%zu)",
          rep.dropped_lines, rep.run);
    CHECK(same_file(c1, c4), "same sweep.csv after the repair");

    /* a tail of NUL bytes (a crash before the data reached the disk): cut, nothing rerun */
    struct stat st0, st1;
    CHECK(stat(jp, &st0) == 0, "journal %s", jp);
    f = fopen(jp, "ab");
    fwrite("\0\0\0\0\0\0\0\0\0\0\0\0", 1, 12, f);
    fclose(f);
    remove(c4);
    CHECK(run(s, d4, 2, 1, &fo, NULL, NULL, &rep, &err) == SHIMMY_OK, "resume NUL tail: %s",
          err.message);
    CHECK(rep.dropped_lines == 2 && rep.run == 0,
          "the corrupt line kept and the NUL tail dropped (%zu), nothing rerun (%zu)",
          rep.dropped_lines, rep.run);
    CHECK(stat(jp, &st1) == 0 && st1.st_size == st0.st_size, "NUL tail cut: %lld -> %lld bytes",
          (long long)st0.st_size, (long long)st1.st_size);
    CHECK(same_file(c1, c4), "same sweep.csv after the NUL tail");
    shimmy_sweep_free(s);
}

/* An empty journal (0 bytes, or the first bytes of its header only) holds no case: with or
 * without resume it is taken as none and written anew, never "another sweep"; a directory name
 * with a line break is refused before any journal when plots are asked for. */
static void test_empty_journals(void)
{
    shimmy_sweep *s = make_sweep("base E", "contact.f1=0.3:0.6:3", NULL);
    CHECK(s != NULL, "sweep");
    if (!s)
        return;
    fake_opts fo = {0, 0};
    shimmy_error err = {0};
    shimmy_sweep_report rep;
    for (int resume = 0; resume < 2; resume++)
        for (int bytes = 0; bytes <= 10; bytes += 10) {
            char d[300], jp[320], name[16];
            snprintf(name, sizeof name, "empty_%d_%d", resume, bytes);
            dir_path(d, sizeof d, name);
            shimmy_mkdir_p(d, NULL);
            snprintf(jp, sizeof jp, "%s/journal.csv", d);
            FILE *f = fopen(jp, "w");
            fwrite("# shimmy sweep journal 1\n", 1, (size_t)bytes, f); /* a prefix of it */
            fclose(f);
            int rc = run(s, d, 1, resume, &fo, NULL, NULL, &rep, &err);
            CHECK(rc == SHIMMY_OK && rep.journalled_before == 0 && rep.run == 3,
                  "journal of %d bytes, resume %d: %d %s (run %zu)", bytes, resume, rc,
                  err.message, rep.run);
            CHECK(journal_lines(d) == 3, "journal of %d bytes, resume %d: written anew (%zu)",
                  bytes, resume, journal_lines(d));
            char *t = slurp(jp, NULL);
            CHECK(t && !strncmp(t, "# shimmy sweep journal 1\n# base ", 32), "header: %.40s",
                  t ? t : "(none)");
            free(t);
        }
    char d[300];
    dir_path(d, sizeof d, "line\nbreak");
    shimmy_sweep_options opt = {.jobs = 1, .plots = 1, .run_case = fake_case, .run_case_user = &fo};
    CHECK(shimmy_sweep_run(s, d, &opt, &rep, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "holds a line break") && access(d, F_OK) != 0,
          "line break with plots: refused before anything is made: %s", err.message);
    shimmy_sweep_free(s);
}

/* Pairs of values that are valid alone but not together become failing cases. */
static void test_failing_combination(void)
{
    shimmy_sweep *s = make_sweep("id", "contact.semi_axis_a=0.08,0.1", "contact.rolling_h=5,12");
    CHECK(s != NULL, "sweep");
    if (!s)
        return;
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_sweep_case_config(s, 3, &cfg, &err) == SHIMMY_ECONFIG, "|h| a = 1.2 refused");
    CHECK(shimmy_sweep_case_config(s, 2, &cfg, &err) == SHIMMY_OK, "|h| a = 0.5 fine");
    char d[300], c[320];
    dir_path(d, sizeof d, "combination");
    snprintf(c, sizeof c, "%s/sweep.csv", d);
    shimmy_sweep_report rep;
    CHECK(run(s, d, 2, 0, NULL, NULL, NULL, &rep, &err) == SHIMMY_OK, "runs: %s", err.message);
    CHECK(rep.failed == 1, "one failed case: %zu", rep.failed);
    char *t = slurp(c, NULL);
    CHECK(t && strstr(t, "\n3,0.1,12,nan,") && strstr(t, "configuration error"), "row 3: %s", t);
    free(t);
    shimmy_sweep_free(s);
}

/* The real touchdown: the sweep's values are those of a direct shimmy_simulate, to the bit. */
static void test_real(void)
{
    /* two spot shapes (b): each shares its own prepared law, and gives a direct run's bits */
    shimmy_sweep *s = make_sweep("rg1", "contact.rolling_h=0,10", "contact.semi_axis_b=0.05,0.06");
    if (!s)
        return;
    char d[300], c[320];
    dir_path(d, sizeof d, "real");
    snprintf(c, sizeof c, "%s/sweep.csv", d);
    shimmy_sweep_options opt = {.jobs = 2, .plots = 1};
    shimmy_sweep_report rep;
    shimmy_error err = {0};
    int rc = shimmy_sweep_run(s, d, &opt, &rep, &err);
    CHECK(rc == SHIMMY_OK, "real sweep: %s", err.message);
    char *t = slurp(c, NULL);
    for (size_t k = 0; t && k < 4; k++) {
        shimmy_config cfg;
        shimmy_summary sm;
        shimmy_sweep_case_config(s, k, &cfg, NULL);
        CHECK(shimmy_simulate(&cfg, NULL, &sm, &err) == SHIMMY_OK, "direct: %s", err.message);
        char want[256];
        snprintf(want, sizeof want, "\n%zu,%s,%s,%.17g,%.17g,", k, k / 2 ? "10" : "0",
                 k % 2 ? "0.06" : "0.05", sm.spinup_time, sm.max_abs_nx_g);
        CHECK(strstr(t, want) != NULL, "case %zu as a direct run: %s", k, want);
        char mid[512], tail[512];
        snprintf(mid, sizeof mid, ",%.17g,%.17g,%.17g,%.17g,", sm.max_abs_gamma,
                 sm.beat_period_y, sm.energy_error, sm.max_N);
        if (isnan(sm.beat_period_y))
            snprintf(mid, sizeof mid, ",%.17g,nan,%.17g,%.17g,", sm.max_abs_gamma,
                     sm.energy_error, sm.max_N);
        CHECK(strstr(t, mid) != NULL, "case %zu: %s", k, mid);
        /* a given load: no lift-off, no bottoming */
        snprintf(tail, sizeof tail, ",0,0,%ld,%ld,%ld,%ld,ok\n", sm.rhs_evaluations, sm.steps,
                 sm.jacobian_evaluations, sm.friction_evaluations);
        CHECK(strstr(t, tail) != NULL, "case %zu tail %s", k, tail);
    }
    free(t);
    char png[320];
    snprintf(png, sizeof png, "%s/sweep_map.png", d);
    struct stat st;
    CHECK(stat(png, &st) == 0 && st.st_size > 1000, "2-D heat map written");
    shimmy_sweep_free(s);
}

int main(void)
{
    snprintf(root, sizeof root, "/tmp/test_sweep.%ld", (long)getpid());
    shimmy_mkdir_p(root, NULL);
    test_specs();
    test_runs();
    test_empty_journals();
    test_failing_combination();
    test_real();
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", root);
    return check_report("test_sweep");
}
