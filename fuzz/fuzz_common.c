/* Helpers shared by the harnesses: oracle failures, temporary files. */
#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_common.h"

static void remove_tmpdir(void);

void fuzz_fail(const char *fmt, ...)
{
    remove_tmpdir(); /* abort() runs no atexit handler */
    va_list ap;
    va_start(ap, fmt);
    fputs("\n*** shimmy fuzz oracle: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs("\n", stderr);
    va_end(ap);
    abort();
}

void fuzz_check_error(const char *what, int rc, const shimmy_error *err)
{
    if (rc < SHIMMY_EINVAL || rc > SHIMMY_EINTERRUPTED)
        fuzz_fail("%s: status %d is no shimmy_status", what, rc);
    if (err->status != rc)
        fuzz_fail("%s: returned %d but the error holds status %d ('%s')", what, rc, err->status,
                  err->message);
    if (memchr(err->message, '\0', sizeof err->message) == NULL)
        fuzz_fail("%s: message not NUL-terminated", what);
    if (err->message[0] == '\0')
        fuzz_fail("%s: status %d (%s) with an empty message", what, rc,
                  shimmy_status_string(rc));
}

char *fuzz_strndup(const uint8_t *data, size_t n)
{
    char *s = malloc(n + 1);
    if (!s)
        fuzz_fail("out of memory copying %zu bytes", n);
    if (n)
        memcpy(s, data, n);
    s[n] = '\0';
    return s;
}

static char tmpdir[4096];

void fuzz_clean_tmpdir(void)
{
    if (!tmpdir[0])
        return;
    DIR *d = opendir(tmpdir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char p[sizeof tmpdir + 256];
        snprintf(p, sizeof p, "%s/%s", tmpdir, e->d_name);
        unlink(p);
    }
    closedir(d);
}

static void remove_tmpdir(void)
{
    fuzz_clean_tmpdir();
    if (tmpdir[0])
        rmdir(tmpdir);
}

const char *fuzz_tmpdir(void)
{
    if (tmpdir[0])
        return tmpdir;
    const char *base = getenv("TMPDIR");
    if (!base || !base[0])
        base = "/tmp";
    int w = snprintf(tmpdir, sizeof tmpdir, "%s/shimmy-fuzz-XXXXXX", base);
    if (w < 0 || (size_t)w >= sizeof tmpdir || !mkdtemp(tmpdir))
        fuzz_fail("cannot make a temporary directory under %s", base);
    atexit(remove_tmpdir);
    return tmpdir;
}

void fuzz_path(char *buf, size_t size, const char *name)
{
    int w = snprintf(buf, size, "%s/%s", fuzz_tmpdir(), name);
    if (w < 0 || (size_t)w >= size)
        fuzz_fail("path %s/%s too long", fuzz_tmpdir(), name);
}

void fuzz_write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0)
        fuzz_fail("cannot write %s", path);
}
