/* What the FMI 2.0 and FMI 3.0 importers of the tests share (tests/fmi_common.h). */
#include "fmi_common.h"

#include <dlfcn.h>
#include <errno.h>
#include <ftw.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <minizip/unzip.h>

/* ---- strings, numbers --------------------------------------------------------------------- */

char *fmi_strdup(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void fmi_seterr(char *err, size_t errsize, const char *fmt, ...)
{
    if (!err || !errsize)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errsize, fmt, ap);
    va_end(ap);
}

int fmi_is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

int fmi_read_double(const char *s, double *out)
{
    if (!s)
        return -1;
    char *end;
    double v = strtod(s, &end);
    if (end == s)
        return -1;
    while (fmi_is_space(*end))
        end++;
    if (*end)
        return -1;
    *out = v;
    return 0;
}

int fmi_read_ll(const char *s, long long *out)
{
    if (!s)
        return -1;
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 10);
    if (end == s || errno)
        return -1;
    while (fmi_is_space(*end))
        end++;
    if (*end)
        return -1;
    *out = v;
    return 0;
}

int fmi_read_ull(const char *s, unsigned long long *out)
{
    if (!s)
        return -1;
    while (fmi_is_space(*s))
        s++;
    if (*s == '-')
        return -1;
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (end == s || errno)
        return -1;
    while (fmi_is_space(*end))
        end++;
    if (*end)
        return -1;
    *out = v;
    return 0;
}

int fmi_read_bool(const char *s)
{
    if (!s)
        return -1;
    if (!strcmp(s, "true") || !strcmp(s, "1"))
        return 1;
    if (!strcmp(s, "false") || !strcmp(s, "0"))
        return 0;
    return -1;
}

int fmi_c_identifier(const char *s)
{
    if (!s || !(*s == '_' || (*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z')))
        return 0;
    for (s++; *s; s++)
        if (!(*s == '_' || (*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z')
              || (*s >= '0' && *s <= '9')))
            return 0;
    return 1;
}

int fmi_lookup(const char *s, const char *const *names, int n, int absent, int bad)
{
    if (!s)
        return absent;
    for (int i = 0; i < n; i++)
        if (!strcmp(s, names[i]))
            return i;
    return bad;
}

/* ---- XML ------------------------------------------------------------------------------------ */

char *fmi_xml_attr(xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)name);
    if (!v)
        return NULL;
    char *s = fmi_strdup((const char *)v);
    xmlFree(v);
    return s;
}

int fmi_xml_is(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

size_t fmi_xml_count(xmlNode *parent, const char *name)
{
    size_t k = 0;
    for (xmlNode *c = parent->children; c; c = c->next)
        k += fmi_xml_is(c, name);
    return k;
}

xmlDoc *fmi_xml_read(const char *path, const char *xml, size_t len, char *err, size_t errsize)
{
    const int options = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING;
    fmi_seterr(err, errsize, "%s", "");
    if (!path && len > INT_MAX) {
        fmi_seterr(err, errsize, "description too large");
        return NULL;
    }
    xmlDoc *doc = path ? xmlReadFile(path, NULL, options)
                       : xmlReadMemory(xml, (int)len, "modelDescription.xml", NULL, options);
    if (!doc) {
        const xmlError *e = xmlGetLastError();
        fmi_seterr(err, errsize, "modelDescription.xml is not well-formed XML: %s",
                   e && e->message ? e->message : "?");
    }
    return doc;
}

/* ---- the report of broken rules -------------------------------------------------------------- */

void fmi_problem(fmi_findings *f, const char *fmt, ...)
{
    f->count++;
    if (!f->buf || f->size < 2 || f->len + 1 >= f->size)
        return;
    if (f->len) {
        int k = snprintf(f->buf + f->len, f->size - f->len, "; ");
        f->len = k > 0 && f->len + (size_t)k < f->size ? f->len + (size_t)k : f->size - 1;
    }
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(f->buf + f->len, f->size - f->len, fmt, ap);
    va_end(ap);
    f->len = k > 0 && f->len + (size_t)k < f->size ? f->len + (size_t)k : f->size - 1;
}

/* ---- files, libraries ------------------------------------------------------------------------ */

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path) ? -1 : 0;
}

void fmi_remove_tree(const char *dir)
{
    if (dir)
        nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* Creates every directory on the way to (not including) the last component of path. */
static int make_parents(char *path)
{
    for (char *p = strchr(path + 1, '/'); p; p = strchr(p + 1, '/')) {
        *p = '\0';
        int rc = mkdir(path, 0700);
        int e = errno;
        *p = '/';
        if (rc && e != EEXIST)
            return -1;
    }
    return 0;
}

/* An archive member's name is relative and has no ".." component. */
static int member_ok(const char *name)
{
    if (!name[0] || name[0] == '/' || strchr(name, '\\'))
        return 0;
    for (const char *p = name; *p;) {
        size_t len = strcspn(p, "/");
        if (len == 2 && p[0] == '.' && p[1] == '.')
            return 0;
        p += len;
        if (*p == '/')
            p++;
    }
    return 1;
}

static int extract_current(unzFile z, const char *path, char *buf, unsigned bufsize)
{
    FILE *out = fopen(path, "wb");
    if (!out)
        return -1;
    if (unzOpenCurrentFile(z) != UNZ_OK) {
        fclose(out);
        return -1;
    }
    int n, failed = 0;
    while ((n = unzReadCurrentFile(z, buf, bufsize)) > 0)
        failed |= fwrite(buf, 1, (size_t)n, out) != (size_t)n;
    failed |= n < 0;
    failed |= unzCloseCurrentFile(z) != UNZ_OK; /* the CRC */
    failed |= fclose(out) != 0;
    return failed ? -1 : 0;
}

/* The current member of z into dir (a directory, or a file and the directories on its way). */
static int extract_member(unzFile z, const char *zip, const char *dir, const char *name,
                          char *buf, unsigned bufsize, char *err, size_t errsize)
{
    if (!member_ok(name)) {
        fmi_seterr(err, errsize, "%s: member \"%s\" would leave the directory", zip, name);
        return -1;
    }
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    if (!path)
        return -1;
    snprintf(path, n, "%s/%s", dir, name);
    size_t len = strlen(path);
    int is_dir = path[len - 1] == '/', rc = 0;
    if (make_parents(path)
        || (is_dir ? (mkdir(path, 0700) && errno != EEXIST)
                   : extract_current(z, path, buf, bufsize))) {
        fmi_seterr(err, errsize, "%s: cannot extract %s", zip, name);
        rc = -1;
    }
    free(path);
    return rc;
}

static int unpack(const char *zip, const char *dir, char *err, size_t errsize)
{
    unzFile z = unzOpen64(zip);
    if (!z) {
        fmi_seterr(err, errsize, "%s: not a zip archive (or unreadable)", zip);
        return -1;
    }
    unz_global_info64 gi;
    const unsigned bufsize = 1u << 16;
    char *buf = malloc(bufsize);
    int rc = buf && unzGetGlobalInfo64(z, &gi) == UNZ_OK ? 0 : -1;
    if (rc)
        fmi_seterr(err, errsize, "%s: cannot read the zip directory", zip);
    for (ZPOS64_T k = 0; !rc && k < gi.number_entry; k++) {
        char name[1024];
        unz_file_info64 fi;
        if ((k && unzGoToNextFile(z) != UNZ_OK)
            || unzGetCurrentFileInfo64(z, &fi, name, sizeof name, NULL, 0, NULL, 0) != UNZ_OK) {
            fmi_seterr(err, errsize, "%s: entry %llu unreadable", zip, (unsigned long long)k + 1);
            rc = -1;
            break;
        }
        rc = extract_member(z, zip, dir, name, buf, bufsize, err, errsize);
    }
    unzClose(z);
    free(buf);
    return rc;
}

int fmi_unpack_temp(const char *zip, const char *prefix, char **dir, char *err, size_t errsize)
{
    *dir = NULL;
    const char *tmp = getenv("TMPDIR");
    char templ[PATH_MAX], real[PATH_MAX];
    snprintf(templ, sizeof templ, "%s/%s.XXXXXX", tmp && *tmp ? tmp : "/tmp", prefix);
    if (!mkdtemp(templ)) {
        fmi_seterr(err, errsize, "cannot make a temporary directory: %s", strerror(errno));
        return -1;
    }
    if (!realpath(templ, real)) {
        fmi_seterr(err, errsize, "realpath %s: %s", templ, strerror(errno));
        fmi_remove_tree(templ);
        return -1;
    }
    *dir = fmi_strdup(real);
    if (!*dir || unpack(zip, *dir, err, errsize)) {
        if (err && errsize && !err[0])
            fmi_seterr(err, errsize, "%s: out of memory", zip);
        fmi_remove_tree(real);
        free(*dir);
        *dir = NULL;
        return -1;
    }
    return 0;
}

void *fmi_dlopen(const char *path, char *err, size_t errsize)
{
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        const char *e = dlerror();
        fmi_seterr(err, errsize, "dlopen: %s", e ? e : path);
    }
    return lib;
}

/* ---- the log --------------------------------------------------------------------------------- */

void fmi_log_note(fmi_log *log, int status, int is_error, const char *category,
                  const char *message)
{
    log->count++;
    log->errors += is_error != 0;
    log->last_status = status;
    snprintf(log->last_category, sizeof log->last_category, "%s", category ? category : "");
    snprintf(log->last, sizeof log->last, "%s", message ? message : "(null message)");
}

void fmi_log_reset(fmi_log *log)
{
    int echo = log->echo;
    memset(log, 0, sizeof *log);
    log->echo = echo;
}
