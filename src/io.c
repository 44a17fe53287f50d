/* File helpers: every output goes to a temporary name and is renamed when complete, so a
 * reader never sees a half-written file. */
#define _GNU_SOURCE /* dladdr, realpath */
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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
    int n = snprintf(tmp_path, tmp_size, "%s.%ld.tmp", path, (long)getpid());
    if (n < 0 || (size_t)n >= tmp_size) {
        shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", path);
        return NULL;
    }
    FILE *f = fopen(tmp_path, "w");
    if (!f)
        shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open for writing: %s", tmp_path,
                         strerror(errno));
    return f;
}

int shimmy_file_commit(FILE *f, const char *tmp_path, const char *path, shimmy_error *err)
{
    int bad = ferror(f);
    if (fflush(f) != 0)
        bad = 1;
    if (fclose(f) != 0)
        bad = 1;
    if (bad) {
        int e = errno;
        remove(tmp_path);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: write failed: %s", path,
                                e ? strerror(e) : "stream error");
    }
    if (rename(tmp_path, path) != 0) {
        int e = errno;
        remove(tmp_path);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot rename from %s: %s", path, tmp_path,
                                strerror(e));
    }
    return SHIMMY_OK;
}

void shimmy_file_abort(FILE *f, const char *tmp_path)
{
    if (f)
        fclose(f);
    remove(tmp_path);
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

int shimmy_gnuplot(const char *script, shimmy_error *err)
{
    /* gnuplot reads the script on stdin; its messages go to our stderr, never into data on stdout. */
    FILE *p = popen("gnuplot 1>&2", "w");
    if (!p)
        return shimmy_error_set(err, SHIMMY_EIO, "cannot start gnuplot: %s", strerror(errno));
    fputs(script, p);
    int rc = pclose(p);
    if (rc == -1)
        return shimmy_error_set(err, SHIMMY_EIO, "gnuplot: %s", strerror(errno));
    if (rc != 0)
        return shimmy_error_set(err, SHIMMY_EIO,
                                "gnuplot failed (exit status %d); is gnuplot installed? "
                                "(apt-get install gnuplot-nox)",
                                WIFEXITED(rc) ? WEXITSTATUS(rc) : rc);
    return SHIMMY_OK;
}

int shimmy_gnuplot_commit(const char *script, int n, const char *const *tmp_paths,
                          const char *const *paths, shimmy_error *err)
{
    int rc = shimmy_gnuplot(script, err);
    for (int i = 0; i < n && !rc; i++)
        if (rename(tmp_paths[i], paths[i]) != 0)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot rename from %s: %s", paths[i],
                                  tmp_paths[i], strerror(errno));
    if (rc)
        for (int i = 0; i < n; i++)
            remove(tmp_paths[i]);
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
        snprintf(p->tmp[i], sizeof p->tmp[i], "%s.%ld.tmp", p->png[i], (long)getpid());
        if (shimmy_gnuplot_quote(p->q[i], sizeof p->q[i], p->tmp[i]))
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
