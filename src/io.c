/* File helpers: every output goes to a temporary name (io_temp_name), is synced, checked
 * (gnuplot's PNGs: whole), renamed when complete and its directory synced, so a reader never
 * sees a half-written file, nor one emptied by a power loss; gnuplot runs as a tracked child. */
#define _GNU_SOURCE /* dladdr, realpath, pipe2 */
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <signal.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io_internal.h"
#include "plot_internal.h"
#include "shimmy.h"

int io_write_text(const char *path, char *text, shimmy_error *err)
{
    if (!text)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory printing JSON");
    char tmp[4200];
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f) {
        free(text);
        return err ? err->status : SHIMMY_EIO;
    }
    fputs(text, f);
    fputc('\n', f);
    free(text);
    return shimmy_file_commit(f, tmp, path, err);
}

/* path as found: copied, or made absolute (the caller may run it in another directory). */
static const char *take_path(const char *path, int absolute, char *found, size_t size)
{
    char real[PATH_MAX];
    if (absolute && realpath(path, real))
        path = real;
    if (strlen(path) >= size)
        return NULL;
    memcpy(found, path, strlen(path) + 1);
    return found;
}

const char *io_companion(const void *anchor, const char *env, const char *const rel[3],
                         const char *install, int mode, int absolute, char *found, size_t size)
{
    const char *given = getenv(env);
    if (given && *given)
        return given;
    /* where an install put it relative to libshimmy.so (or to a program linked statically),
     * which holds wherever the prefix went; or beside the library in a build tree */
    Dl_info info;
    if (dladdr(anchor, &info) && info.dli_fname) {
        char dir[4096], path[4400];
        snprintf(dir, sizeof dir, "%s", info.dli_fname);
        /* a program run through PATH is named without its directory: the kernel knows it */
        ssize_t n = strchr(dir, '/') ? -1 : readlink("/proc/self/exe", dir, sizeof dir - 1);
        if (n > 0)
            dir[n] = 0;
        char *slash = strrchr(dir, '/');
        if (slash)
            *slash = 0;
        for (int i = 0; slash && i < 3; i++) {
            snprintf(path, sizeof path, "%s/%s", dir, rel[i]);
            if (access(path, mode) == 0)
                return take_path(path, absolute, found, size);
        }
    }
    if (*install && access(install, mode) == 0)
        return take_path(install, absolute, found, size);
    return NULL;
}

FILE *shimmy_file_begin(const char *path, char *tmp_path, size_t tmp_size, shimmy_error *err)
{
    /* pid in the name: parallel writers of the same path never share a temporary. */
    if (io_temp_begin(path, tmp_path, tmp_size) != 0) {
        shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", path);
        return NULL;
    }
    FILE *f = fopen(tmp_path, "w");
    if (!f) {
        int e = errno;
        io_untrack_temp(tmp_path);
        shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open for writing: %s", tmp_path,
                         strerror(e));
    }
    return f;
}

int io_fsync_fd(int fd)
{
    if (fsync(fd) == 0 || errno == EINVAL || errno == ENOTSUP)
        return 0;
    return errno;
}

int io_sync_dir(const char *path)
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *(slash == dir ? slash + 1 : slash) = 0;
    int fd = open(slash ? dir : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return 0; /* not ours to sync (no read permission): the rename stands */
    int e = io_fsync_fd(fd);
    close(fd);
    return e;
}

int io_rename_durable(const char *tmp, const char *path, shimmy_error *err)
{
    if (rename(tmp, path) != 0) {
        int e = errno;
        io_temp_drop(tmp);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot rename from %s: %s", path, tmp,
                                strerror(e));
    }
    io_untrack_temp(tmp);
    int e = io_sync_dir(path);
    if (e)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot sync its directory: %s", path,
                                strerror(e));
    return SHIMMY_OK;
}

int shimmy_file_commit(FILE *f, const char *tmp_path, const char *path, shimmy_error *err)
{
    int bad = ferror(f), e = bad ? errno : 0;
    if (fflush(f) != 0)
        bad = 1, e = errno;
    if (!bad && (e = io_fsync_fd(fileno(f))) != 0) /* the data on disk before the name */
        bad = 1;
    if (fclose(f) != 0 && !bad)
        bad = 1, e = errno;
    if (bad) {
        io_temp_drop(tmp_path);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: write failed: %s", path,
                                e ? strerror(e) : "stream error");
    }
    return io_rename_durable(tmp_path, path, err);
}

void shimmy_file_abort(FILE *f, const char *tmp_path)
{
    if (f)
        fclose(f);
    io_temp_drop(tmp_path);
}

int shimmy_mkdir_p(const char *path, shimmy_error *err)
{
    char buf[4096];
    size_t len = strlen(path);
    if (len == 0 || len >= sizeof buf)
        return shimmy_error_set(err, SHIMMY_EINVAL, "bad directory name '%s'", path);
    memcpy(buf, path, len + 1);
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] == '/' || buf[i] == '\0') {
            char c = buf[i];
            buf[i] = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot create directory: %s", buf,
                                        strerror(errno));
            buf[i] = c;
        }
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        return shimmy_error_set(err, SHIMMY_EIO, "%s: not a directory", path);
    return SHIMMY_OK;
}

/* name as found in $PATH (an executable regular file) into buf, or NULL. */
static const char *find_program(const char *name, char *buf, size_t size)
{
    const char *p = getenv("PATH");
    if (!p || !*p)
        p = "/usr/local/bin:/usr/bin:/bin";
    for (;;) {
        const char *colon = strchr(p, ':');
        int len = colon ? (int)(colon - p) : (int)strlen(p), n;
        n = snprintf(buf, size, "%.*s%s%s", len, p, len ? "/" : "", name); /* "": here */
        struct stat st;
        if (n > 0 && (size_t)n < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
            access(buf, X_OK) == 0)
            return buf;
        if (!colon)
            return NULL;
        p = colon + 1;
    }
}

extern char **environ;

/* gnuplot reading the pipe's end in, its stdout our stderr (never into data on stdout);
 * tracked (shimmy_cleanup stops it). Its pid, or -1. */
static pid_t start_gnuplot(const char *program, int in)
{
    pid_t pid = io_fork_tracked();
    if (pid == 0) { /* async-signal-safe calls only until exec */
        char *const argv[] = {(char *)"gnuplot", NULL};
        if (in == 0 ? fcntl(0, F_SETFD, 0) != 0 : dup2(in, 0) != 0)
            _exit(126);
        if (dup2(2, 1) != 1)
            _exit(126);
        execve(program, argv, environ);
        _exit(127);
    }
    return pid;
}

/* Write s to fd with SIGPIPE blocked in this thread (a SIGPIPE it raises consumed): 0, or
 * the errno of the failure (EPIPE: the reader stopped). */
static int write_script(int fd, const char *s)
{
    sigset_t pipe_set, old, pending;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
    int was_pending = sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1, e = 0;
    for (size_t n = strlen(s); n > 0 && !e;) {
        ssize_t k = write(fd, s, n);
        if (k < 0 && errno != EINTR)
            e = errno;
        else if (k > 0)
            s += k, n -= (size_t)k;
    }
    if (e == EPIPE && !was_pending) {
        const struct timespec now = {0, 0};
        while (sigtimedwait(&pipe_set, NULL, &now) < 0 && errno == EINTR)
            ;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return e;
}

/* Wait for pid to end, then reap it (io_reap_child). 0, or an errno. */
static int wait_child(pid_t pid, int *status)
{
    siginfo_t si;
    while (waitid(P_PID, (id_t)pid, &si, WEXITED | WNOWAIT) != 0 && errno == EINTR)
        ;
    return io_reap_child(pid, status);
}

int shimmy_gnuplot(const char *script, shimmy_error *err)
{
    char program[4096];
    int fds[2], status = 0;
    if (!find_program("gnuplot", program, sizeof program))
        return shimmy_error_set(err, SHIMMY_EIO, "cannot start gnuplot: not found in PATH; is "
                                "gnuplot installed? (apt-get install gnuplot-nox)");
    if (pipe2(fds, O_CLOEXEC) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "cannot start gnuplot: %s", strerror(errno));
    pid_t pid = start_gnuplot(program, fds[0]);
    int e = pid < 0 ? errno : 0;
    close(fds[0]);
    if (pid < 0) {
        close(fds[1]);
        return shimmy_error_set(err, SHIMMY_EIO, "cannot start gnuplot: %s", strerror(e));
    }
    int werr = write_script(fds[1], script);
    close(fds[1]);
    if ((e = wait_child(pid, &status)) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "gnuplot: %s", strerror(e));
    if (WIFSIGNALED(status))
        return shimmy_error_set(err, SHIMMY_EIO, "gnuplot killed by signal %d", WTERMSIG(status));
    if (WEXITSTATUS(status) >= 126)
        return shimmy_error_set(err, SHIMMY_EIO, "cannot run %s (exit status %d)", program,
                                WEXITSTATUS(status));
    if (WEXITSTATUS(status) != 0)
        return shimmy_error_set(err, SHIMMY_EIO, "gnuplot failed (exit status %d; its messages "
                                "above)", WEXITSTATUS(status));
    if (werr)
        return shimmy_error_set(err, SHIMMY_EIO, "gnuplot stopped reading its script: %s",
                                strerror(werr));
    return SHIMMY_OK;
}

static uint32_t be32(const unsigned char *b)
{
    return (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3];
}

int io_png_complete(int fd)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char b[12];
    struct stat st;
    if (fstat(fd, &st) != 0 || pread(fd, b, 8, 0) != 8 || memcmp(b, sig, 8) != 0)
        return 0;
    /* chunk by chunk (length, type, data, CRC) to the IEND chunk, which ends the file */
    for (off_t pos = 8; pos + 12 <= st.st_size;) {
        if (pread(fd, b, 12, pos) != 12 || be32(b) > 0x7fffffffu)
            return 0;
        if (memcmp(b + 4, "IEND", 4) == 0)
            return pos + 12 == st.st_size && memcmp(b, iend, 12) == 0;
        pos += 12 + (off_t)be32(b);
    }
    return 0;
}

/* A figure gnuplot wrote to tmp for path: whole (a PNG checked), then synced. */
static int finish_figure(const char *tmp, const char *path, shimmy_error *err)
{
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: gnuplot did not write %s: %s", path, tmp,
                                strerror(errno));
    size_t n = strlen(path);
    int whole = n < 4 || strcmp(path + n - 4, ".png") != 0 || io_png_complete(fd);
    int e = whole ? io_fsync_fd(fd) : 0;
    close(fd);
    if (!whole)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: incomplete PNG: disk full?", path);
    if (e)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot sync: %s", path, strerror(e));
    return SHIMMY_OK;
}

int shimmy_gnuplot_commit(const char *script, int n, const char *const *tmp_paths,
                          const char *const *paths, shimmy_error *err)
{
    for (int i = 0; i < n; i++)
        io_temp_claim(paths[i], tmp_paths[i]);
    /* gnuplot does not tell a failed write: every figure checked before any is renamed */
    int rc = shimmy_gnuplot(script, err);
    for (int i = 0; i < n && !rc; i++)
        rc = finish_figure(tmp_paths[i], paths[i], err);
    for (int i = 0; i < n && !rc; i++)
        rc = io_rename_durable(tmp_paths[i], paths[i], err);
    for (int i = 0; i < n && rc; i++)
        io_temp_drop(tmp_paths[i]);
    return rc;
}

int plot_pair_init(plot_pair *p, const char *dir, const char *const names[2],
                   const char *title, const char *const what[2], const char *csv_path,
                   shimmy_error *err)
{
    for (int i = 0; i < 2; i++) {
        char t[1200];
        snprintf(t, sizeof t, "%s: %s", title, what[i]);
        if (shimmy_gnuplot_quote(p->qt[i], sizeof p->qt[i], t))
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "plots: title '%.80s' holds a line break: expected one line",
                                    title);
        int n = snprintf(p->png[i], sizeof p->png[i], "%s/%s", dir, names[i]);
        if (n < 0 || (size_t)n >= sizeof p->png[i])
            return shimmy_error_set(err, SHIMMY_EINVAL,
                                    "plots: directory name too long: %.80s...", dir);
        if (io_temp_name(p->png[i], p->tmp[i], sizeof p->tmp[i]) ||
            shimmy_gnuplot_quote(p->q[i], sizeof p->q[i], p->tmp[i]))
            return shimmy_error_set(err, SHIMMY_EINVAL, "plots: path too long: %.80s...", dir);
    }
    if (shimmy_gnuplot_quote(p->qcsv, sizeof p->qcsv, csv_path))
        return shimmy_error_set(err, SHIMMY_EINVAL, "plots: path too long: %.80s...", csv_path);
    return SHIMMY_OK;
}

int plot_pair_commit(const plot_pair *p, const char *script, shimmy_error *err)
{
    const char *tmps[2] = {p->tmp[0], p->tmp[1]}, *pngs[2] = {p->png[0], p->png[1]};
    return shimmy_gnuplot_commit(script, 2, tmps, pngs, err);
}

int shimmy_gnuplot_quote(char *dst, size_t size, const char *s)
{
    size_t j = 0;
    if (size < 3) {
        if (size)
            dst[0] = '\0';
        return SHIMMY_EINVAL;
    }
    dst[j++] = '\'';
    for (; *s; s++) {
        if (*s == '\n' || *s == '\r' || j + (*s == '\'' ? 2 : 1) + 2 > size) {
            dst[0] = '\0';
            return SHIMMY_EINVAL;
        }
        if (*s == '\'')
            dst[j++] = '\'';
        dst[j++] = *s;
    }
    dst[j++] = '\'';
    dst[j] = '\0';
    return SHIMMY_OK;
}

int shimmy_fprint_double(FILE *f, double x)
{
    if (isnan(x))
        return fputs("nan", f);
    if (isinf(x))
        return fputs(x > 0 ? "inf" : "-inf", f);
    return fprintf(f, "%.17g", x);
}
