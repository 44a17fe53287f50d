/* Helpers shared by the subcommands: exit codes, config loading, terminal progress. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli_util.h"

int cli_exit_status(int status)
{
    if (status == SHIMMY_OK)
        return 0;
    return (status == SHIMMY_ECONFIG || status == SHIMMY_EINVAL) ? 2 : 1;
}

int cli_fail(const char *cmd, const shimmy_error *err)
{
    fprintf(stderr, "shimmy %s: %s\n", cmd, err->message);
    return cli_exit_status(err->status);
}

int cli_usage_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "shimmy %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (see 'shimmy %s --help')\n", cmd);
    va_end(ap);
    return 2;
}

int cli_check_plot_dir(const char *cmd, const char *option, const char *dir,
                       const char *instead)
{
    if (!strpbrk(dir, "\n\r"))
        return 0;
    char shown[256]; /* the name with its line breaks written \n, \r */
    size_t n = 0;
    for (const char *c = dir; *c && n + 3 < sizeof shown; c++) {
        if (*c == '\n' || *c == '\r')
            shown[n++] = '\\';
        shown[n++] = *c == '\n' ? 'n' : *c == '\r' ? 'r' : *c;
    }
    shown[n] = '\0';
    return cli_usage_error(cmd,
                           "%s '%s': the name holds a line break, which gnuplot cannot take in "
                           "a file name: expected a directory name on one line%s%s",
                           option, shown, instead ? ", or " : "", instead ? instead : "");
}

/* Drop the last component of p[0..*k) and the slashes before it (a leading '/' stays). */
static void strip_component(const char *p, size_t *k)
{
    while (*k > 0 && p[*k - 1] != '/')
        (*k)--;
    while (*k > 1 && p[*k - 1] == '/')
        (*k)--;
}

int cli_out_dir_make(cli_out_dir *d, const char *dir, shimmy_error *err)
{
    size_t k = strlen(dir);
    d->path[0] = '\0';
    d->kept = 0;
    if (k >= sizeof d->path)
        return shimmy_mkdir_p(dir, err); /* refused there, nothing made */
    memcpy(d->path, dir, k + 1);
    /* the longest prefix there already; only a level known to be missing counts as made */
    char p[sizeof d->path];
    memcpy(p, dir, k + 1);
    struct stat st;
    for (;;) {
        p[k] = '\0';
        if (k == 0 || stat(p, &st) == 0 || errno != ENOENT)
            break;
        strip_component(p, &k);
    }
    d->kept = k;
    return shimmy_mkdir_p(dir, err);
}

int cli_fail_in(const char *cmd, const shimmy_error *err, const cli_out_dir *d)
{
    char p[sizeof d->path];
    size_t k = strlen(d->path);
    memcpy(p, d->path, k + 1);
    while (k > d->kept) {
        p[k] = '\0';
        if (rmdir(p) != 0) /* not empty (or not ours to remove): it and its parents stay */
            break;
        strip_component(p, &k);
    }
    return cli_fail(cmd, err);
}

int cli_load_config(const char *path, int need, const char *const *sets, int nsets,
                    shimmy_config *cfg, shimmy_error *err)
{
    int rc = path ? shimmy_config_load(path, need, cfg, err) : shimmy_config_rg1(cfg, err);
    /* A configuration that cannot be read is bad input of the command: exit status 2. */
    if (rc == SHIMMY_EIO) {
        if (err)
            err->status = SHIMMY_ECONFIG;
        rc = SHIMMY_ECONFIG;
    }
    if (rc == SHIMMY_OK && nsets > 0) /* one batch: the order of the --set does not matter */
        rc = shimmy_config_set_all(cfg, sets, nsets, err);
    return rc;
}

void cli_command_line(char *buf, size_t size, int argc, char **argv, const char *program)
{
    size_t n = (size_t)snprintf(buf, size, "%s", program);
    for (int i = 0; i < argc && n < size; i++) {
        const char *a = argv[i];
        int quote = a[0] == '\0' || strpbrk(a, " \t'\"\\") != NULL;
        n += (size_t)snprintf(buf + n, size - n, quote ? " '%s'" : " %s", a);
    }
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *p, const char *label)
{
    p->tty = isatty(STDERR_FILENO);
    p->start = p->last = cli_now();
    p->label = label;
}

void cli_progress_update(cli_progress *p, double fraction, const char *detail)
{
    if (!p->tty)
        return;
    double now = cli_now();
    if (now - p->last < 0.1 && fraction < 1)
        return;
    p->last = now;
    double elapsed = now - p->start;
    double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    fprintf(stderr, "\r\033[K%s: %5.1f%%  %s  elapsed %.1f s, left ~%.1f s", p->label,
            100 * fraction, detail ? detail : "", elapsed, left);
    fflush(stderr);
}

void cli_progress_end(cli_progress *p)
{
    if (p->tty) {
        fprintf(stderr, "\r\033[K");
        fflush(stderr);
    }
}
