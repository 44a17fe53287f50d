/* The file helpers (src/io.c, src/io_cleanup.c): the PNG completeness check, the temporary
 * names and which stale ones a run removes, the registry's slots and shimmy_cleanup, the
 * commit paths (synced; every failure removes the temporary), and gnuplot run as a child:
 * a cut-off figure, a failing or early-ending gnuplot are errors that leave nothing. */
#define _GNU_SOURCE /* mkdtemp, setenv */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "io_internal.h"
#include "shimmy.h"

static char dir[64];

static const char *at(const char *name)
{
    static char path[8][2048];
    static int k;
    k = (k + 1) % 8;
    if ((size_t)snprintf(path[k], sizeof path[k], "%s/%.1900s", dir, name) >= sizeof path[k])
        path[k][0] = 0;
    return path[k];
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

static void put(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(data, 1, n, f);
        fclose(f);
    }
}

/* A child that ended and was reaped: its pid names no process (until reused). */
static pid_t dead_pid(void)
{
    pid_t p = fork();
    if (p == 0)
        _exit(0);
    waitpid(p, NULL, 0);
    return p;
}

/* ---- the PNG check ---- */

static const unsigned char png[] = {
    0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',                                   /* signature */
    0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0, 0, 1, 0, 0, 0, 1, 8, 0, 0, 0, 0, 1, 2, 3, 4, /* IHDR */
    0, 0, 0, 3, 'I', 'D', 'A', 'T', 9, 9, 9, 5, 6, 7, 8,                              /* IDAT */
    0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};                          /* IEND */

static int png_check(const void *data, size_t n)
{
    const char *p = at("check.png");
    put(p, data, n);
    int fd = open(p, O_RDONLY);
    int whole = io_png_complete(fd);
    close(fd);
    unlink(p);
    return whole;
}

static void test_png(void)
{
    unsigned char b[sizeof png + 16];
    CHECK(png_check(png, sizeof png) == 1, "a whole PNG is whole");
    int cut = 0;
    for (size_t n = 0; n < sizeof png; n++)
        cut += png_check(png, n) == 0;
    CHECK(cut == (int)sizeof png, "every cut of it is incomplete (%d of %zu)", cut, sizeof png);
    memcpy(b, png, sizeof png);
    memcpy(b + sizeof png, "garbage", 7);
    CHECK(png_check(b, sizeof png + 7) == 0, "bytes after IEND: refused");
    memcpy(b + sizeof png, png + 8, 12); /* another chunk after IEND's place */
    CHECK(png_check(b, sizeof png + 12) == 0, "a chunk after IEND: refused");
    memcpy(b, png, sizeof png);
    b[0] = 0x88;
    CHECK(png_check(b, sizeof png) == 0, "a wrong signature: refused");
    memcpy(b, png, sizeof png);
    b[sizeof png - 1] ^= 1;
    CHECK(png_check(b, sizeof png) == 0, "IEND's CRC wrong: refused");
    memcpy(b, png, sizeof png);
    b[8 + 3] = 200; /* IHDR longer than the file */
    CHECK(png_check(b, sizeof png) == 0, "a chunk running past the end: refused");
    /* a file that is IEND's 12 bytes at the end but cut within a chunk before */
    unsigned char c[8 + 12 + 12];
    memcpy(c, png, 8);
    memcpy(c + 8, png + 8, 8); /* IHDR's length (13) and type, then IEND's bytes as its data */
    memcpy(c + 16, png + sizeof png - 12, 12);
    memcpy(c + 28, "\0\0\0\0", 4);
    CHECK(png_check(c, sizeof c) == 0, "IEND's bytes inside a cut chunk: refused");
    CHECK(io_png_complete(-1) == 0, "no file: not whole");
}

/* ---- names, and stale temporaries ---- */

static void test_names(void)
{
    char t[64], want[64];
    snprintf(want, sizeof want, "a/b.png.%ld.tmp", (long)getpid());
    CHECK(io_temp_name("a/b.png", t, sizeof t) == 0 && strcmp(t, want) == 0, "%s", t);
    CHECK(io_temp_name("a/b.png", t, 8) == -1, "too long: -1");
    CHECK(io_stale_pid("b.png.123.tmp", "b.png") == 123, "FINAL.PID.tmp");
    const char *no[] = {"b.png.tmp",     "b.png..tmp",     "b.png.0123.tmp", "b.png.12x.tmp",
                        "b.png.-12.tmp", "b.png.123.tmpx", "xb.png.123.tmp", "b.png.123",
                        "b.png",         "c.png.123.tmp",  "b.png.1234567890.tmp"};
    for (size_t i = 0; i < sizeof no / sizeof *no; i++)
        CHECK(io_stale_pid(no[i], "b.png") == -1, "%s is not b.png's temporary", no[i]);
    CHECK(io_stale_pid("b.png.7.tmp", "") == -1, "an empty name has none");
    CHECK(io_pid_dead(getpid()) == 0 && io_pid_dead(1) == 0, "we and init are alive");
    CHECK(io_pid_dead(99999999) == 1, "a pid above pid_max is dead");
    CHECK(io_pid_dead(0) == 0 && io_pid_dead(-5) == 0, "0 and negatives are no pid");
}

static void test_stale(void)
{
    pid_t live = fork();
    if (live == 0) {
        pause();
        _exit(0);
    }
    long dead = (long)dead_pid(), self = (long)getpid();
    char name[16][96];
    int n = 0, gone = 0;
    snprintf(name[n++], 96, "out.csv.%ld.tmp", dead);
    snprintf(name[n++], 96, "out.csv.%d.tmp", 99999999);
    gone = n;
    snprintf(name[n++], 96, "out.csv.%ld.tmp", self);
    snprintf(name[n++], 96, "out.csv.%ld.tmp", (long)live);
    snprintf(name[n++], 96, "out.csv.tmp");
    snprintf(name[n++], 96, "out.csv.0%ld.tmp", dead);
    snprintf(name[n++], 96, "out.csv.%ld.tmp.x", dead);
    snprintf(name[n++], 96, "other.csv.%ld.tmp", dead);
    snprintf(name[n++], 96, "xout.csv.%ld.tmp", dead);
    for (int i = 0; i < n; i++)
        put(at(name[i]), "x", 1);
    CHECK(io_remove_stale(at("out.csv")) == gone, "the dead runs' two removed");
    for (int i = 0; i < n; i++)
        CHECK(exists(at(name[i])) == (i >= gone), "%s %s", name[i],
              i >= gone ? "kept" : "removed");
    for (int i = gone; i < n; i++)
        unlink(at(name[i]));
    /* shimmy_file_begin does it for its name */
    put(at(name[0]), "x", 1);
    char tmp[600];
    shimmy_error err = {0};
    FILE *f = shimmy_file_begin(at("out.csv"), tmp, sizeof tmp, &err);
    CHECK(f && !exists(at(name[0])), "shimmy_file_begin removed %s", name[0]);
    shimmy_file_abort(f, tmp);
    CHECK(!exists(tmp), "abort removed the temporary");
    CHECK(io_remove_stale("") == 0 && io_remove_stale("/nonexistent/x") == 0, "nothing to do");
    kill(live, SIGKILL);
    waitpid(live, NULL, 0);
}

/* ---- the registry ---- */

/* Every temporary slot free (what commit and abort must leave): fill them, then free them. */
static int temp_slots_free(void)
{
    char p[64];
    int n = 0;
    for (int i = 0; i < IO_TEMP_SLOTS + 1; i++) {
        snprintf(p, sizeof p, "/nonexistent/slot%d", i);
        n += io_track_temp(p) == 0;
    }
    for (int i = 0; i < IO_TEMP_SLOTS + 1; i++) {
        snprintf(p, sizeof p, "/nonexistent/slot%d", i);
        io_untrack_temp(p);
    }
    return n == IO_TEMP_SLOTS;
}

static int child_slots_free(void)
{
    int n = 0;
    for (int i = 0; i < IO_CHILD_SLOTS + 1; i++)
        n += io_track_child(99999000 + i) == 0;
    for (int i = 0; i < IO_CHILD_SLOTS + 1; i++)
        io_untrack_child(99999000 + i);
    return n == IO_CHILD_SLOTS;
}

static void test_registry(void)
{
    CHECK(temp_slots_free(), "%d temporary slots, one more refused", IO_TEMP_SLOTS);
    CHECK(temp_slots_free(), "untracking freed them all");
    CHECK(child_slots_free(), "%d child slots, one more refused", IO_CHILD_SLOTS);
    char longer[IO_SLOT_PATH + 8];
    memset(longer, 'a', sizeof longer - 1);
    longer[sizeof longer - 1] = 0;
    CHECK(io_track_temp(longer) == -1 && io_track_dir(longer) == -1, "a path too long: -1");
    CHECK(io_track_child(0) == -1 && io_track_child(-3) == -1, "no pid: -1");
    io_untrack_temp("/never/tracked"); /* nothing */
    io_untrack_child(12345);

    /* shimmy_cleanup: the children killed and reaped, the files and directories removed */
    put(at("a.tmp"), "x", 1);
    put(at("b.tmp"), "x", 1);
    put(at("untracked.tmp"), "x", 1);
    mkdir(at("auto"), 0700);
    mkdir(at("auto/eq"), 0700);
    mkdir(at("auto/eq/deeper"), 0700);
    put(at("auto/fort.2"), "x", 1);
    put(at("auto/eq/fort.7"), "x", 1);
    put(at("auto/eq/deeper/f"), "x", 1);
    CHECK(io_track_temp(at("a.tmp")) == 0 && io_track_temp(at("b.tmp")) == 0, "tracked");
    CHECK(io_track_dir(at("auto")) == 0, "directory tracked");
    pid_t child = io_fork_tracked();
    if (child == 0) {
        pause();
        _exit(0);
    }
    CHECK(child > 0, "io_fork_tracked: %s", strerror(errno));
    /* a fork's copy of the registry is not its own: its shimmy_cleanup does nothing */
    pid_t copy = fork();
    if (copy == 0) {
        shimmy_cleanup();
        _exit(exists(at("a.tmp")) && exists(at("auto/fort.2")) && kill(child, 0) == 0 ? 0 : 1);
    }
    int st = -1;
    waitpid(copy, &st, 0);
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0, "a forked process's cleanup left ours alone");
    io_untrack_temp(at("b.tmp")); /* committed meanwhile: no longer the library's */
    errno = 1234;
    shimmy_cleanup();
    CHECK(errno == 1234, "errno kept");
    CHECK(!exists(at("a.tmp")) && exists(at("b.tmp")) && exists(at("untracked.tmp")),
          "the tracked temporary removed, the others not");
    CHECK(!exists(at("auto")), "the tracked directory removed, three levels");
    errno = 0;
    CHECK(waitpid(child, NULL, WNOHANG) == -1 && errno == ECHILD, "the child killed and reaped");
    shimmy_cleanup(); /* again: nothing left to do */
    CHECK(temp_slots_free() && child_slots_free(), "cleanup freed its slots");
    unlink(at("b.tmp"));
    unlink(at("untracked.tmp"));
    CHECK(io_remove_tree(at("nothing")) == 0, "removing what is not there: done");
    put(at("plain"), "x", 1);
    CHECK(io_remove_tree(at("plain")) == 0 && !exists(at("plain")), "a file: removed");
}

static void test_dead_dirs(void)
{
    long dead = (long)dead_pid();
    char name[6][96];
    snprintf(name[0], 96, "shimmy-auto-%ld-aB3xYz", dead);
    snprintf(name[1], 96, "shimmy-auto-%ld-aB3xYz", (long)getpid());
    snprintf(name[2], 96, "shimmy-auto-aB3xYz");
    snprintf(name[3], 96, "shimmy-auto-%ld-aB3xY", dead);
    snprintf(name[4], 96, "shimmy-auto-%ld-aB3x.z", dead);
    snprintf(name[5], 96, "shimmy-auto-%ld-aB3xYz", 1L);
    for (int i = 0; i < 6; i++)
        mkdir(at(name[i]), 0700);
    char sub[160];
    snprintf(sub, sizeof sub, "%s/eq", name[0]);
    mkdir(at(sub), 0700);
    snprintf(sub, sizeof sub, "%s/eq/fort.7", name[0]);
    put(at(sub), "x", 1);
    char file[96];
    snprintf(file, sizeof file, "shimmy-auto-%ld-qqqqqq", dead);
    put(at(file), "x", 1); /* not a directory */
    CHECK(io_remove_dead_dirs(dir, "shimmy-auto-") == 1, "one dead run's directory removed");
    CHECK(!exists(at(name[0])), "%s removed", name[0]);
    for (int i = 1; i < 6; i++) {
        CHECK(exists(at(name[i])), "%s kept", name[i]);
        rmdir(at(name[i]));
    }
    CHECK(exists(at(file)), "a file of that name kept");
    unlink(at(file));
}

/* ---- commit ---- */

static void test_commit(void)
{
    char tmp[600];
    shimmy_error err = {0};
    FILE *f = shimmy_file_begin(at("ok.csv"), tmp, sizeof tmp, &err);
    CHECK(f != NULL, "begin: %s", err.message);
    fputs("a,b\n1,2\n", f);
    CHECK(shimmy_file_commit(f, tmp, at("ok.csv"), &err) == 0, "commit: %s", err.message);
    CHECK(exists(at("ok.csv")) && !exists(tmp), "renamed");
    unlink(at("ok.csv"));

    /* the disk full (a file size limit, SIGXFSZ ignored: EFBIG) */
    struct rlimit old, small = {16384, 16384};
    getrlimit(RLIMIT_FSIZE, &old);
    small.rlim_max = old.rlim_max;
    signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &small);
    f = shimmy_file_begin(at("big.csv"), tmp, sizeof tmp, &err);
    for (int i = 0; f && i < 4096; i++)
        fputs("0123456789abcdef\n", f);
    int rc = f ? shimmy_file_commit(f, tmp, at("big.csv"), &err) : -1;
    setrlimit(RLIMIT_FSIZE, &old);
    CHECK(rc == SHIMMY_EIO && strstr(err.message, "big.csv") && strstr(err.message, "large"),
          "past the limit: %d %s", rc, err.message);
    CHECK(!exists(at("big.csv")) && !exists(tmp), "nothing left");

    /* the rename refused: onto a directory that is not empty */
    mkdir(at("taken"), 0700);
    put(at("taken/x"), "x", 1);
    f = shimmy_file_begin(at("taken"), tmp, sizeof tmp, &err);
    if (f)
        fputs("x\n", f);
    rc = f ? shimmy_file_commit(f, tmp, at("taken"), &err) : -1;
    CHECK(rc == SHIMMY_EIO && strstr(err.message, "cannot rename"), "%d %s", rc, err.message);
    CHECK(!exists(tmp), "the temporary removed");
    unlink(at("taken/x"));
    rmdir(at("taken"));
    /* no directory to open the temporary in */
    CHECK(shimmy_file_begin(at("none/x.csv"), tmp, sizeof tmp, &err) == NULL &&
              err.status == SHIMMY_EIO,
          "begin in a missing directory: %s", err.message);
    CHECK(shimmy_file_begin(at("x.csv"), tmp, 10, &err) == NULL && err.status == SHIMMY_EINVAL,
          "a temporary name too long for its buffer");

    int fds[2];
    CHECK(pipe(fds) == 0 && io_fsync_fd(fds[0]) == 0, "a pipe cannot be synced: nothing to do");
    close(fds[0]);
    close(fds[1]);
    CHECK(io_fsync_fd(-1) == EBADF, "a bad descriptor: EBADF");
    CHECK(io_sync_dir(at("x")) == 0 && io_sync_dir("x") == 0 && io_sync_dir("/x") == 0,
          "the directory of a path synced");
    put(at("r.tmp"), "x", 1);
    CHECK(io_rename_durable(at("r.tmp"), at("r"), &err) == 0 && exists(at("r")), "%s",
          err.message);
    unlink(at("r"));
    CHECK(io_rename_durable(at("r.tmp"), at("r"), &err) == SHIMMY_EIO, "no temporary: an error");
    CHECK(temp_slots_free(), "commit, abort and failures untracked their temporaries");
}

/* ---- gnuplot ---- */

static int run_plot(const char *script, int n, const char *const names[], shimmy_error *err)
{
    char tmp[2][600];
    const char *tmps[2], *paths[2];
    for (int i = 0; i < n; i++) {
        paths[i] = at(names[i]);
        io_temp_name(paths[i], tmp[i], sizeof tmp[i]);
        tmps[i] = tmp[i];
    }
    char s[4096];
    snprintf(s, sizeof s, script, tmps[0], n > 1 ? tmps[1] : "");
    int rc = shimmy_gnuplot_commit(s, n, tmps, paths, err);
    for (int i = 0; i < n; i++)
        CHECK(!exists(tmps[i]), "%s left", tmps[i]);
    return rc;
}

static int png_file_whole(const char *path)
{
    int fd = open(path, O_RDONLY), whole = io_png_complete(fd);
    if (fd >= 0)
        close(fd);
    return whole;
}

#define FIGURE "set terminal pngcairo size 400,300\nset output '%s'\nplot sin(x)\nset output\n"

static void test_gnuplot(void)
{
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        printf("SKIP: gnuplot not installed, its checks not run\n");
        return;
    }
    shimmy_error err = {0};
    const char *one[1] = {"fig.png"}, *two[2] = {"a.png", "b.png"};
    char stale[96];
    snprintf(stale, sizeof stale, "fig.png.%ld.tmp", (long)dead_pid());
    put(at(stale), "x", 1);
    CHECK(run_plot(FIGURE, 1, one, &err) == 0, "a figure: %s", err.message);
    CHECK(png_file_whole(at("fig.png")), "fig.png whole");
    CHECK(!exists(at(stale)), "the dead run's %s removed", stale);
    unlink(at("fig.png"));

    /* not a PNG where one was promised */
    CHECK(run_plot("set print '%s'\nprint 'text'\n", 1, one, &err) == SHIMMY_EIO &&
              strstr(err.message, "fig.png: incomplete PNG: disk full?"),
          "text for a PNG: %s", err.message);
    CHECK(!exists(at("fig.png")), "not renamed");

    /* the disk full under gnuplot (which does not tell): cut off, refused, both removed */
    struct rlimit old, small = {8192, 8192};
    getrlimit(RLIMIT_FSIZE, &old);
    small.rlim_max = old.rlim_max;
    signal(SIGXFSZ, SIG_IGN);
    setrlimit(RLIMIT_FSIZE, &small);
    int rc = run_plot(FIGURE "set terminal pngcairo size 160,120\nset output '%s'\nplot x\n"
                             "set output\n",
                      2, two, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    CHECK(rc == SHIMMY_EIO && strstr(err.message, "a.png: incomplete PNG"), "cut off: %s",
          err.message);
    CHECK(!exists(at("a.png")) && !exists(at("b.png")), "neither renamed (b.png was whole)");

    /* gnuplot fails */
    CHECK(run_plot("set output '%s'\nexit status 3\n", 1, one, &err) == SHIMMY_EIO &&
              strstr(err.message, "exit status 3"),
          "exit 3: %s", err.message);
    CHECK(!exists(at("fig.png")), "not renamed");

    /* gnuplot stops reading: an error, not our death by SIGPIPE */
    size_t big = 4 << 20;
    char *s = malloc(big + 64);
    strcpy(s, "exit\n");
    memset(s + 5, '#', big);
    s[5 + big] = 0;
    CHECK(shimmy_gnuplot(s, &err) == SHIMMY_EIO && strstr(err.message, "stopped reading"),
          "gnuplot gone early: %s", err.message);
    free(s);
    sigset_t pending;
    sigpending(&pending);
    CHECK(!sigismember(&pending, SIGPIPE), "no SIGPIPE left pending");

    /* no gnuplot in PATH */
    char *path = strdup(getenv("PATH") ? getenv("PATH") : "");
    setenv("PATH", "/nonexistent", 1);
    CHECK(shimmy_gnuplot("", &err) == SHIMMY_EIO && strstr(err.message, "not found in PATH"),
          "%s", err.message);
    setenv("PATH", path, 1);
    free(path);
    CHECK(temp_slots_free() && child_slots_free(), "gnuplot's runs left no slot taken");
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/test_io.XXXXXX");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_png();
    test_names();
    test_stale();
    test_registry();
    test_dead_dirs();
    test_commit();
    test_gnuplot();
    rmdir(dir);
    CHECK(!exists(dir), "every file of the test removed");
    return check_report("test_io");
}
