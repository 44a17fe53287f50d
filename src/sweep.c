/* Parameter sweeps: the product of varied keys, cases run in parallel (OpenMP, optionally MPI
 * ranks), each finished case journalled with fsync so that a killed sweep resumes, and
 * sweep.csv written in case order from the journals, so that it is the same for any number of
 * jobs, ranks or interruptions. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <omp.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef SHIMMY_HAVE_MPI
#include <mpi.h>
#endif

#include "shimmy.h"
#include "summary_fields.h"

#define SWEEP_VALUE_MAX 64
#define SWEEP_KEY_MAX 128
#define SWEEP_SPEC_MAX 1024
#define SWEEP_CASES_MAX ((size_t)10000000) /* results are held in memory: ~150 B a case */
#define SWEEP_PATH_MAX 4096

typedef struct {
    char key[SWEEP_KEY_MAX];   /* "section.key" */
    char spec[SWEEP_SPEC_MAX]; /* as given, for the journal header */
    int count;
    char (*text)[SWEEP_VALUE_MAX]; /* values as applied with shimmy_config_set */
    double *value;                 /* numeric values (NaN if a value is not a number) */
    int numeric;                   /* every value is a number: plots use them as coordinates */
} sweep_axis;

struct shimmy_sweep {
    shimmy_config base;
    char identity[64]; /* hash of the caller's identity text */
    int naxes;
    sweep_axis axis[SHIMMY_SWEEP_AXES_MAX];
    size_t ncases;
};

/* Summary fields in the journal and sweep.csv: summary_fields.h (not wall_seconds in sweep.csv:
 * it would break bit-identity). */
static double *summary_double(shimmy_summary *s, int i)
{
    return (double *)((char *)s + summary_fields[i].offset);
}

static long *summary_long(shimmy_summary *s, int i)
{
    return (long *)((char *)s + summary_fields[i].offset);
}

static long summary_long_get(const shimmy_summary *s, int i)
{
    return *(const long *)((const char *)s + summary_fields[i].offset);
}

static void summary_clear(shimmy_summary *s)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < SUMMARY_NFIELDS; i++)
        if (summary_fields[i].kind == SUMMARY_DOUBLE)
            *summary_double(s, i) = NAN;
    s->wall_seconds = NAN;
}

/* FNV-1a: journal line checksums and the identity of the base. */
static uint64_t fnv1a64(const void *data, size_t n, uint64_t h)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

static uint32_t fnv1a32(const char *p, size_t n)
{
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)p[i];
        h *= 16777619u;
    }
    return h;
}

/* Growing text: journal headers, gnuplot scripts. */
typedef struct {
    char *p;
    size_t n, cap;
    int bad;
} text_buf;

static void tb_printf(text_buf *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void tb_printf(text_buf *t, const char *fmt, ...)
{
    if (t->bad)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int w = vsnprintf(t->p ? t->p + t->n : NULL, t->p ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        if (w < 0) {
            t->bad = 1;
            return;
        }
        if (t->p && t->n + (size_t)w < t->cap) {
            t->n += (size_t)w;
            return;
        }
        size_t cap = 2 * t->cap + (size_t)w + 4096;
        char *q = realloc(t->p, cap);
        if (!q) {
            t->bad = 1;
            return;
        }
        t->p = q;
        t->cap = cap;
    }
}

/* ---------------------------------------------------------------------------------------- */
/* Building a sweep                                                                         */

int shimmy_sweep_create(const shimmy_config *base, const char *identity, shimmy_sweep **out,
                        shimmy_error *err)
{
    *out = NULL;
    if (!base)
        return shimmy_error_set(err, SHIMMY_EINVAL, "sweep: no base configuration");
    shimmy_sweep *s = calloc(1, sizeof *s);
    if (!s)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    s->base = *base;
    s->ncases = 1;
    const char *id = identity ? identity : "";
    snprintf(s->identity, sizeof s->identity, "fnv1a64=%016llx,bytes=%zu",
             (unsigned long long)fnv1a64(id, strlen(id), 0xcbf29ce484222325ULL), strlen(id));
    *out = s;
    return SHIMMY_OK;
}

void shimmy_sweep_free(shimmy_sweep *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->naxes; i++) {
        free(s->axis[i].text);
        free(s->axis[i].value);
    }
    free(s);
}

size_t shimmy_sweep_case_count(const shimmy_sweep *s) { return s->ncases; }
int shimmy_sweep_axis_count(const shimmy_sweep *s) { return s->naxes; }

const char *shimmy_sweep_axis_name(const shimmy_sweep *s, int axis)
{
    return axis >= 0 && axis < s->naxes ? s->axis[axis].key : NULL;
}

/* Index of case `index` along `axis`: mixed radix, the last axis fastest. */
static int case_digit(const shimmy_sweep *s, size_t index, int axis)
{
    for (int i = s->naxes - 1; i > axis; i--)
        index /= (size_t)s->axis[i].count;
    return (int)(index % (size_t)s->axis[axis].count);
}

const char *shimmy_sweep_case_value(const shimmy_sweep *s, size_t index, int axis)
{
    if (axis < 0 || axis >= s->naxes || index >= s->ncases)
        return NULL;
    return s->axis[axis].text[case_digit(s, index, axis)];
}

/* A whole-string finite number. */
static int parse_number(const char *t, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(t, &end);
    return end != t && *end == '\0' && errno == 0 && isfinite(*x);
}

/* Shortest text that reads back to x exactly (no exponent for ordinary magnitudes). */
static void format_exact(char *buf, size_t n, double x)
{
    int plain = fabs(x) >= 1e-4 && fabs(x) < 1e15;
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, n, "%.*g", digits, x);
        if (strtod(buf, NULL) == x && (!plain || !strchr(buf, 'e')))
            return;
    }
    snprintf(buf, n, "%.17g", x);
}

static char *trim(char *t)
{
    while (*t == ' ' || *t == '\t')
        t++;
    size_t n = strlen(t);
    while (n > 0 && (t[n - 1] == ' ' || t[n - 1] == '\t'))
        t[--n] = '\0';
    return t;
}

/* Fill the axis's value texts from SPEC: start:stop:count or a comma list. */
static int parse_values(const char *vary, char *spec, sweep_axis *ax, shimmy_error *err)
{
    const char *expect = "expected start:stop:count (count >= 2 evenly spaced values, ends "
                         "included) or a comma list v1,v2,...";
    if (*trim(spec) == '\0')
        return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': no values: %s", vary, expect);
    if (strchr(spec, ':') && !strchr(spec, ',')) {
        char *part[4] = {NULL};
        int np = 0;
        for (char *p = spec; np < 4;) {
            part[np++] = p;
            char *c = strchr(p, ':');
            if (!c)
                break;
            *c = '\0';
            p = c + 1;
        }
        double start, stop, cnt;
        if (np != 3)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': %d fields: %s", vary, np,
                                    expect);
        if (!parse_number(trim(part[0]), &start))
            return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': start '%s' is not a number: %s",
                                    vary, part[0], expect);
        if (!parse_number(trim(part[1]), &stop))
            return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': stop '%s' is not a number: %s",
                                    vary, part[1], expect);
        if (!parse_number(trim(part[2]), &cnt) || cnt != floor(cnt) || cnt < 1 || cnt > 1e7)
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "--vary '%s': count '%s' is not an integer in 1..10000000: %s",
                                    vary, part[2], expect);
        if (cnt == 1 && start != stop)
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "--vary '%s': count 1 with start != stop: expected count >= 2",
                                    vary);
        ax->count = (int)cnt;
        ax->text = calloc((size_t)ax->count, sizeof *ax->text);
        if (!ax->text)
            return shimmy_error_set(err, SHIMMY_ENOMEM, "--vary '%s': out of memory", vary);
        /* ends as given; inside, start + (stop - start) i / (count - 1) rounded to 15
         * significant digits: 0:1:11 gives 0.3, not 0.30000000000000004 */
        for (int i = 0; i < ax->count; i++) {
            if (i == 0 || i == ax->count - 1)
                format_exact(ax->text[i], SWEEP_VALUE_MAX, i == 0 ? start : stop);
            else
                snprintf(ax->text[i], SWEEP_VALUE_MAX, "%.15g",
                         start + (stop - start) * i / (ax->count - 1));
        }
        return SHIMMY_OK;
    }
    int n = 1;
    for (const char *p = spec; *p; p++)
        n += *p == ',';
    ax->count = n;
    ax->text = calloc((size_t)n, sizeof *ax->text);
    if (!ax->text)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "--vary '%s': out of memory", vary);
    char *p = spec;
    for (int i = 0; i < n; i++) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        char *t = trim(p);
        if (*t == '\0')
            return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': value %d is empty: %s", vary,
                                    i + 1, expect);
        if (strlen(t) >= SWEEP_VALUE_MAX)
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "--vary '%s': value %d is longer than %d characters", vary,
                                    i + 1, SWEEP_VALUE_MAX - 1);
        snprintf(ax->text[i], SWEEP_VALUE_MAX, "%s", t);
        p = c ? c + 1 : p + strlen(p);
    }
    return SHIMMY_OK;
}

int shimmy_sweep_vary(shimmy_sweep *s, const char *vary, shimmy_error *err)
{
    if (s->naxes >= SHIMMY_SWEEP_AXES_MAX)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': at most %d varied keys", vary,
                                SHIMMY_SWEEP_AXES_MAX);
    char buf[SWEEP_SPEC_MAX + SWEEP_KEY_MAX];
    if (strlen(vary) >= sizeof buf)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%.60s...': too long", vary);
    snprintf(buf, sizeof buf, "%s", vary);
    char *eq = strchr(buf, '=');
    char *dot = strchr(buf, '.');
    if (!eq || !dot || dot > eq)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "--vary '%s': expected SECTION.KEY=SPEC (for example "
                                "contact.f1=0.3:0.9:7 or contact.f1=0.3,0.6)",
                                vary);
    *eq = '\0';
    const char *key = trim(buf);
    if (strlen(key) >= SWEEP_KEY_MAX || strlen(eq + 1) >= SWEEP_SPEC_MAX)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%.60s...': too long", vary);
    for (int i = 0; i < s->naxes; i++)
        if (!strcmp(s->axis[i].key, key))
            return shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': %s is varied twice", vary,
                                    key);
    sweep_axis ax;
    memset(&ax, 0, sizeof ax);
    snprintf(ax.key, sizeof ax.key, "%s", key);
    snprintf(ax.spec, sizeof ax.spec, "%s", eq + 1);
    int rc = parse_values(vary, eq + 1, &ax, err);
    if (rc == SHIMMY_OK && s->ncases > SWEEP_CASES_MAX / (size_t)ax.count)
        rc = shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': more than %zu cases in all", vary,
                              SWEEP_CASES_MAX);
    if (rc == SHIMMY_OK && !(ax.value = malloc((size_t)ax.count * sizeof *ax.value)))
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "--vary '%s': out of memory", vary);
    /* Each value alone on the base: a wrong key or value is bad input, found before any run. */
    ax.numeric = 1;
    for (int i = 0; rc == SHIMMY_OK && i < ax.count; i++) {
        char assign[SWEEP_KEY_MAX + SWEEP_VALUE_MAX + 2];
        snprintf(assign, sizeof assign, "%s=%s", ax.key, ax.text[i]);
        shimmy_config trial = s->base;
        shimmy_error inner = {0};
        if (shimmy_config_set(&trial, assign, &inner) != SHIMMY_OK)
            rc = shimmy_error_set(err, SHIMMY_ECONFIG, "--vary '%s': value '%s': %s", vary,
                                  ax.text[i], inner.message);
        if (!parse_number(ax.text[i], &ax.value[i])) {
            ax.value[i] = NAN;
            ax.numeric = 0;
        }
    }
    if (rc != SHIMMY_OK) {
        free(ax.text);
        free(ax.value);
        return rc;
    }
    s->axis[s->naxes++] = ax;
    s->ncases *= (size_t)ax.count;
    return SHIMMY_OK;
}

int shimmy_sweep_case_config(const shimmy_sweep *s, size_t index, shimmy_config *cfg,
                             shimmy_error *err)
{
    if (index >= s->ncases)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "sweep: case index %zu out of range (%zu cases)", index,
                                s->ncases);
    *cfg = s->base;
    /* shimmy_config_set checks every intermediate state; a pair like (a, h) may be valid only
     * together, so apply what can be applied until nothing changes. */
    int pending[SHIMMY_SWEEP_AXES_MAX], np = s->naxes;
    for (int i = 0; i < np; i++)
        pending[i] = i;
    shimmy_error last = {0};
    while (np > 0) {
        int kept = 0;
        for (int j = 0; j < np; j++) {
            const sweep_axis *ax = &s->axis[pending[j]];
            char assign[SWEEP_KEY_MAX + SWEEP_VALUE_MAX + 2];
            snprintf(assign, sizeof assign, "%s=%s", ax->key,
                     ax->text[case_digit(s, index, pending[j])]);
            if (shimmy_config_set(cfg, assign, &last) != SHIMMY_OK)
                pending[kept++] = pending[j];
        }
        if (kept == np)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "%s", last.message);
        np = kept;
    }
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* Journals: DIR/journal.csv (rank 0) and DIR/journal.R.csv (rank R > 0). A header of lines
 * starting with '#' names the sweep; then one line per finished case:
 *   CHECKSUM index,status,the summary fields (%a or %ld),wall_seconds,message\n
 * CHECKSUM is FNV-1a 32 (8 hex digits) of the rest of the line: a torn line fails it.     */

typedef struct {
    int have;
    int status;
    shimmy_summary summary;
    char *message; /* failures only */
} case_result;

static int journal_name(const char *dir, int rank, char *buf, size_t n)
{
    int w = rank == 0 ? snprintf(buf, n, "%s/journal.csv", dir)
                      : snprintf(buf, n, "%s/journal.%d.csv", dir, rank);
    return w > 0 && (size_t)w < n;
}

/* Rank of a journal file name, -1 if the name is not a journal's. */
static int journal_rank(const char *name)
{
    if (!strcmp(name, "journal.csv"))
        return 0;
    if (strncmp(name, "journal.", 8) != 0)
        return -1;
    const char *p = name + 8;
    char *end;
    long r = strtol(p, &end, 10);
    if (end == p || *p == '0' || r <= 0 || r > 1000000 || strcmp(end, ".csv") != 0)
        return -1;
    return (int)r;
}

/* The header of a journal (malloc'd; NULL when out of memory). */
static char *header_text(const shimmy_sweep *s)
{
    text_buf t = {0};
    tb_printf(&t, "# shimmy sweep journal 1\n# base %s\n", s->identity);
    for (int i = 0; i < s->naxes; i++)
        tb_printf(&t, "# vary %s=%s\n", s->axis[i].key, s->axis[i].spec);
    tb_printf(&t, "# cases %zu\n# columns checksum index,status", s->ncases);
    for (int i = 0; i < SUMMARY_NFIELDS; i++)
        tb_printf(&t, ",%s", summary_fields[i].name);
    tb_printf(&t, ",wall_seconds,message\n");
    if (t.bad) {
        free(t.p);
        return NULL;
    }
    return t.p;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static void fsync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* Create a journal holding only its header, atomically (temp, fsync, rename). */
static int journal_create(const shimmy_sweep *s, const char *dir, const char *path,
                          shimmy_error *err)
{
    char *h = header_text(s);
    if (!h)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    size_t n = strlen(h);
    char tmp[SWEEP_PATH_MAX + 32];
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid());
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    int rc = SHIMMY_OK;
    if (fd < 0 || write_all(fd, h, n) != 0 || fsync(fd) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    if (fd >= 0 && close(fd) != 0 && rc == SHIMMY_OK)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    if (rc == SHIMMY_OK && rename(tmp, path) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot rename from %s: %s", path, tmp,
                              strerror(errno));
    if (rc != SHIMMY_OK)
        remove(tmp);
    else
        fsync_dir(dir);
    free(h);
    return rc;
}

/* Format one journal line (without checksum prefix) into buf; returns its length. */
static size_t journal_payload(char *buf, size_t n, size_t index, int status,
                              const shimmy_summary *sm, const char *message)
{
    size_t w = (size_t)snprintf(buf, n, "%zu,%d", index, status);
    for (int i = 0; i < SUMMARY_NFIELDS && w < n; i++)
        w += summary_fields[i].kind == SUMMARY_DOUBLE
                 ? (size_t)snprintf(buf + w, n - w, ",%a", summary_field_value(sm, i))
                 : (size_t)snprintf(buf + w, n - w, ",%ld", summary_long_get(sm, i));
    if (w < n)
        w += (size_t)snprintf(buf + w, n - w, ",%a,", sm->wall_seconds);
    for (const char *m = message ? message : ""; *m && w + 1 < n; m++)
        buf[w++] = (*m == '\n' || *m == '\r') ? ' ' : *m;
    if (w >= n)
        w = n - 1;
    buf[w] = '\0';
    return w;
}

/* Parse a journal line (payload after the checksum); 0 if it is not well formed. */
static int journal_parse(const char *p, size_t ncases, size_t *index, case_result *r)
{
    char *end;
    errno = 0;
    unsigned long long idx = strtoull(p, &end, 10);
    if (end == p || *end != ',' || errno || idx >= ncases)
        return 0;
    p = end + 1;
    long st = strtol(p, &end, 10);
    if (end == p || *end != ',' || st < 0 || st > 1000)
        return 0;
    p = end + 1;
    summary_clear(&r->summary);
    for (int i = 0; i < SUMMARY_NFIELDS; i++) {
        if (summary_fields[i].kind == SUMMARY_DOUBLE)
            *summary_double(&r->summary, i) = strtod(p, &end);
        else
            *summary_long(&r->summary, i) = strtol(p, &end, 10);
        if (end == p || *end != ',')
            return 0;
        p = end + 1;
    }
    r->summary.wall_seconds = strtod(p, &end);
    if (end == p || *end != ',')
        return 0;
    p = end + 1;
    *index = (size_t)idx;
    r->status = (int)st;
    r->message = NULL;
    if (st != SHIMMY_OK) {
        r->message = strdup(*p ? p : shimmy_status_string((int)st));
        if (!r->message)
            return 0;
    }
    r->have = 1;
    return 1;
}

/* Read one journal: check its header, take its cases into results (first record of a case
 * wins), count torn or corrupt lines; with `repair`, cut a torn tail so appends start clean.
 * Streamed line by line: a journal of millions of cases is never held whole. */
static int journal_read(const shimmy_sweep *s, const char *path, int repair, case_result *results,
                        size_t *nfound, shimmy_sweep_report *rep, shimmy_error *err)
{
    char *want = header_text(s);
    if (!want)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", path);
    size_t hn = strlen(want);
    FILE *f = fopen(path, "rb");
    if (!f) {
        free(want);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot read: %s", path, strerror(errno));
    }
    /* the header, and a little more to quote a differing line */
    char *head = malloc(hn + 301);
    size_t len = head ? fread(head, 1, hn + 300, f) : 0;
    if (head)
        head[len] = '\0';
    int rc = SHIMMY_OK;
    if (!head)
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", path);
    else if (ferror(f))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: read error", path);
    else if (len < hn || memcmp(head, want, hn) != 0) {
        /* Say which header line differs: base, a vary spec or the case count. */
        const char *a = head, *b = want;
        int line = 1;
        while (*a && *b && *a == *b) {
            if (*a == '\n')
                line++;
            a++;
            b++;
        }
        while (a > head && a[-1] != '\n')
            a--;
        while (b > want && b[-1] != '\n')
            b--;
        int la = (int)strcspn(a, "\n"), lb = (int)strcspn(b, "\n");
        rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                              "%s belongs to another sweep: header line %d is '%.*s', this "
                              "sweep has '%.*s' (same CONFIG file content and --vary specs, "
                              "in the same order, are needed to resume; else use another --out)",
                              path, line, la > 300 ? 300 : la, a, lb > 300 ? 300 : lb, b);
    } else if (fseeko(f, (off_t)hn, SEEK_SET) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot seek: %s", path, strerror(errno));
    free(head);
    free(want);
    char *line = NULL;
    size_t line_cap = 0;
    off_t pos = (off_t)hn, good_end = (off_t)hn;
    ssize_t got;
    while (rc == SHIMMY_OK && (got = getline(&line, &line_cap, f)) > 0) {
        size_t n = (size_t)got;
        pos += (off_t)n;
        if (line[n - 1] != '\n') { /* torn last line: killed mid-write */
            rep->dropped_lines++;
            break;
        }
        line[--n] = '\0';
        unsigned sum = 0;
        size_t index;
        case_result r;
        memset(&r, 0, sizeof r);
        if (n < 10 || line[8] != ' ' || sscanf(line, "%8x", &sum) != 1 ||
            fnv1a32(line + 9, n - 9) != sum || !journal_parse(line + 9, s->ncases, &index, &r)) {
            rep->dropped_lines++;
            continue;
        }
        good_end = pos;
        if (results[index].have) {
            free(r.message);
        } else {
            results[index] = r;
            (*nfound)++;
        }
    }
    free(line);
    if (rc == SHIMMY_OK && ferror(f))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: read error", path);
    fclose(f);
    if (rc == SHIMMY_OK && repair && good_end < pos) {
        /* keep corrupt lines in the middle (ignored), but cut what follows the last good one */
        if (truncate(path, good_end) != 0)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot cut torn tail: %s", path,
                                  strerror(errno));
    }
    return rc;
}

/* Read every journal of dir into results. `any` tells whether there was one. */
static int journals_read(const shimmy_sweep *s, const char *dir, int repair, case_result *results,
                         size_t *nfound, int *any, shimmy_sweep_report *rep, shimmy_error *err)
{
    *any = 0;
    DIR *d = opendir(dir);
    if (!d)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot list: %s", dir, strerror(errno));
    /* fixed order (by rank) so that duplicates resolve the same way every time */
    int *ranks = NULL, nr = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        int r = journal_rank(e->d_name);
        if (r < 0)
            continue;
        if (nr == cap) {
            int *t = realloc(ranks, (size_t)(cap = 2 * cap + 16) * sizeof *t);
            if (!t) {
                free(ranks);
                closedir(d);
                return shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", dir);
            }
            ranks = t;
        }
        ranks[nr++] = r;
    }
    closedir(d);
    for (int i = 1; i < nr; i++)
        for (int j = i; j > 0 && ranks[j - 1] > ranks[j]; j--) {
            int t = ranks[j];
            ranks[j] = ranks[j - 1];
            ranks[j - 1] = t;
        }
    int rc = SHIMMY_OK;
    for (int i = 0; i < nr && rc == SHIMMY_OK; i++) {
        char path[SWEEP_PATH_MAX];
        *any = 1;
        rc = journal_name(dir, ranks[i], path, sizeof path)
                 ? journal_read(s, path, repair, results, nfound, rep, err)
                 : shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", dir);
    }
    free(ranks);
    return rc;
}

static void results_free(case_result *results, size_t n)
{
    if (!results)
        return;
    for (size_t i = 0; i < n; i++)
        free(results[i].message);
    free(results);
}

/* ---------------------------------------------------------------------------------------- */
/* sweep.csv and plots                                                                      */

static void csv_quoted(FILE *f, const char *t)
{
    fputc('"', f);
    for (; *t; t++) {
        if (*t == '"')
            fputc('"', f);
        fputc(*t == '\n' || *t == '\r' ? ' ' : *t, f);
    }
    fputc('"', f);
}

static void csv_cell(FILE *f, const char *t)
{
    if (strpbrk(t, ",\"\n\r"))
        csv_quoted(f, t);
    else
        fputs(t, f);
}

static int write_csv(const shimmy_sweep *s, const char *dir, const case_result *res,
                     shimmy_error *err)
{
    char path[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/sweep.csv", dir);
    FILE *f = shimmy_file_begin(path, tmp, sizeof tmp, err);
    if (!f)
        return err ? err->status : SHIMMY_EIO;
    fputs("case", f);
    for (int a = 0; a < s->naxes; a++) {
        fputc(',', f);
        csv_cell(f, s->axis[a].key);
    }
    for (int i = 0; i < SUMMARY_NFIELDS; i++)
        fprintf(f, ",%s", summary_fields[i].name);
    fputs(",status\n", f);
    for (size_t c = 0; c < s->ncases; c++) {
        const case_result *r = &res[c];
        fprintf(f, "%zu", c);
        for (int a = 0; a < s->naxes; a++) {
            fputc(',', f);
            csv_cell(f, shimmy_sweep_case_value(s, c, a));
        }
        int ok = r->status == SHIMMY_OK;
        for (int i = 0; i < SUMMARY_NFIELDS; i++) {
            if (!ok)
                fputs(",nan", f);
            else if (summary_fields[i].kind == SUMMARY_DOUBLE) {
                fputc(',', f);
                shimmy_fprint_double(f, summary_field_value(&r->summary, i));
            } else
                fprintf(f, ",%ld", summary_long_get(&r->summary, i));
        }
        if (ok)
            fputs(",ok\n", f);
        else {
            fputc(',', f);
            char st[SHIMMY_MESSAGE_MAX + 64];
            snprintf(st, sizeof st, "%s: %s", shimmy_status_string(r->status),
                     r->message ? r->message : "");
            csv_quoted(f, st);
            fputc('\n', f);
        }
    }
    return shimmy_file_commit(f, tmp, path, err);
}

static void tb_value(text_buf *t, double x)
{
    if (isfinite(x))
        tb_printf(t, " %.17g", x);
    else
        tb_printf(t, " nan");
}

/* Value i of a case, NaN for a failed case. */
static double result_value(const case_result *r, int i)
{
    return r->status == SHIMMY_OK ? summary_field_value(&r->summary, i) : NAN;
}

/* Range of panel i: an explicit one for a constant value (gnuplot warns on an empty range),
 * an empty panel with a note when no case has a finite value (returns 0: nothing to plot). */
static int plot_range(text_buf *t, const shimmy_sweep *s, const case_result *res, int i,
                      char axis)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t c = 0; c < s->ncases; c++) {
        double v = result_value(&res[c], i);
        if (isfinite(v)) {
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
    }
    const char *r = axis == 'y' ? "yrange" : "cbrange";
    if (!(lo <= hi) && axis == 'c') {
        tb_printf(t, "set multiplot next\n"); /* no finite value: an empty place */
        return 0;
    }
    if (!(lo <= hi)) {
        tb_printf(t, "set label 1 'no finite value' at graph 0.5, 0.5 center\n"
                     "set xrange [0:1]\nset yrange [0:1]\nplot -1 notitle\nunset label 1\n"
                     "set autoscale x\nset autoscale y\n");
        return 0;
    }
    if (lo == hi) {
        double d = lo != 0 ? 0.05 * fabs(lo) : 1;
        tb_printf(t, "set %s [%.17g:%.17g]\n", r, lo - d, hi + d);
    } else {
        tb_printf(t, "set autoscale %s\n", axis == 'y' ? "y" : "cb");
    }
    return 1;
}

/* Values evenly spaced and increasing: a heat map's pixels can sit at the values. */
static int evenly_spaced(const sweep_axis *ax)
{
    if (ax->count < 2)
        return 1;
    double d = (ax->value[ax->count - 1] - ax->value[0]) / (ax->count - 1);
    if (!(d > 0))
        return 0;
    for (int k = 1; k < ax->count; k++)
        if (fabs(ax->value[k] - ax->value[k - 1] - d) > 1e-6 * d)
            return 0;
    return 1;
}

/* A 1-D sweep: one PNG of panels, each summary value against the varied key. A 2-D sweep: one
 * PNG of heat maps over the two keys. Files appear complete (gnuplot writes temp names). */
static int write_plots(const shimmy_sweep *s, const char *dir, const case_result *res,
                       shimmy_error *err)
{
    if (s->naxes < 1 || s->naxes > 2)
        return SHIMMY_OK;
    char png[SWEEP_PATH_MAX], tmp[SWEEP_PATH_MAX + 32], qtmp[2 * sizeof tmp + 2];
    snprintf(png, sizeof png, "%s/%s", dir, s->naxes == 1 ? "sweep.png" : "sweep_map.png");
    snprintf(tmp, sizeof tmp, "%s.%ld.tmp", png, (long)getpid());
    if (strpbrk(dir, "\n\r") || shimmy_gnuplot_quote(qtmp, sizeof qtmp, tmp) != SHIMMY_OK)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "%s: a line break in the directory name; no plots", dir);
    int as_coordinate[2] = {0, 0};
    for (int a = 0; a < s->naxes; a++)
        as_coordinate[a] = s->axis[a].numeric && (s->naxes == 1 || evenly_spaced(&s->axis[a]));
    text_buf t = {0};
    tb_printf(&t, "set datafile missing 'nan'\n$d << EOD\n");
    for (size_t c = 0; c < s->ncases; c++) {
        for (int a = 0; a < s->naxes; a++) {
            int k = case_digit(s, c, a);
            tb_value(&t, as_coordinate[a] ? s->axis[a].value[k] : (double)k);
        }
        for (int i = 0; i < SUMMARY_NFIELDS; i++)
            tb_value(&t, result_value(&res[c], i));
        tb_printf(&t, "\n");
    }
    tb_printf(&t, "EOD\n");
    int first = s->naxes + 1, rows = (SUMMARY_NFIELDS + 3) / 4;
    /* tic labels where the values cannot be coordinates (text, or uneven for a map) */
    for (int a = 0; a < s->naxes; a++)
        if (!as_coordinate[a]) {
            tb_printf(&t, "set %ctics noenhanced (", a == 0 ? 'x' : 'y');
            for (int k = 0; k < s->axis[a].count; k++) {
                char label[2 * SWEEP_VALUE_MAX + 2];
                shimmy_gnuplot_quote(label, sizeof label, s->axis[a].text[k]);
                tb_printf(&t, "%s%s %d", k ? ", " : "", label, k);
            }
            tb_printf(&t, ")\n");
        }
    if (s->naxes == 1) {
        tb_printf(&t, "set terminal pngcairo size 1600,%d font ',9'\nset output %s\n",
                  300 * rows, qtmp);
        tb_printf(&t, "set multiplot layout %d,4 title 'sweep over %s' noenhanced\nset grid\n",
                  rows, s->axis[0].key);
        for (int i = 0; i < SUMMARY_NFIELDS; i++) {
            const char *name = summary_fields[i].name;
            tb_printf(&t, "set title '%s' noenhanced\nset xlabel '%s' noenhanced\n", name,
                      s->axis[0].key);
            if (plot_range(&t, s, res, i, 'y'))
                tb_printf(&t, "plot $d using 1:%d with linespoints pt 7 ps 0.6 notitle\n",
                          first + i);
        }
    } else {
        tb_printf(&t, "set terminal pngcairo size 1800,%d font ',9'\nset output %s\n",
                  370 * rows, qtmp);
        tb_printf(&t, "set multiplot layout %d,4 title 'sweep over %s and %s' noenhanced\n",
                  rows, s->axis[0].key, s->axis[1].key);
        /* a filled box per case (a missing value leaves its box empty, the grid stays) */
        double half[2];
        for (int a = 0; a < 2; a++) {
            const sweep_axis *ax = &s->axis[a];
            double lo = as_coordinate[a] ? ax->value[0] : 0;
            double hi = as_coordinate[a] ? ax->value[ax->count - 1] : ax->count - 1;
            half[a] = ax->count > 1 && hi > lo ? 0.5 * (hi - lo) / (ax->count - 1) : 0.5;
            tb_printf(&t, "set %crange [%.17g:%.17g]\n", a == 0 ? 'x' : 'y', lo - half[a],
                      hi + half[a]);
        }
        tb_printf(&t, "set palette rgb 33,13,10\n");
        for (int i = 0; i < SUMMARY_NFIELDS; i++) {
            const char *name = summary_fields[i].name;
            tb_printf(&t, "set title '%s' noenhanced\nset xlabel '%s' noenhanced\n"
                          "set ylabel '%s' noenhanced\n",
                      name, s->axis[0].key, s->axis[1].key);
            if (plot_range(&t, s, res, i, 'c'))
                tb_printf(&t,
                          "plot $d using 1:2:(%.17g):(%.17g):%d with boxxyerror fs solid 1.0 "
                          "noborder lc palette notitle\n",
                          half[0], half[1], first + i);
        }
    }
    tb_printf(&t, "unset multiplot\n");
    tb_printf(&t, "set output\n");
    if (t.bad) {
        free(t.p);
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep plots: out of memory");
    }
    const char *tmps[1] = {tmp}, *pngs[1] = {png};
    int rc = shimmy_gnuplot_commit(t.p, 1, tmps, pngs, err);
    free(t.p);
    return rc;
}

/* ---------------------------------------------------------------------------------------- */
/* Running                                                                                  */

static int default_case(void *user, size_t index, const shimmy_config *cfg,
                        const shimmy_friction *friction, const shimmy_sim_options *options,
                        shimmy_summary *summary, shimmy_error *err)
{
    return friction ? shimmy_simulate_prepared(cfg, friction, options, summary, err)
                    : shimmy_simulate(cfg, options, summary, err);
}

typedef struct {
    const shimmy_sweep_options *opt;
    volatile int *stopped;
} stop_ctx;

static int stop_requested(const shimmy_sweep_options *opt, volatile int *stopped)
{
    int st;
#pragma omp atomic read
    st = *stopped;
    if (st)
        return 1;
    if (opt->should_stop && opt->should_stop(opt->stop_user)) {
#pragma omp atomic write
        *stopped = 1;
        return 1;
    }
    return 0;
}

/* Progress hook of a running case: lets a stop request end the case early. */
static int case_progress(void *user, double t, double t_end)
{
    stop_ctx *c = user;
    return stop_requested(c->opt, c->stopped);
}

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

/* Run the given cases with OpenMP, journalling each to fd. */
static int run_cases(const shimmy_sweep *s, const size_t *todo, size_t ntodo, int fd,
                     const char *jpath, const shimmy_sweep_options *opt, size_t done_at_start,
                     size_t *ran, int *interrupted, shimmy_error *err)
{
    shimmy_sweep_case_fn fn = opt->run_case ? opt->run_case : default_case;
    /* default: OMP_NUM_THREADS if set (K MPI ranks on one node), else every core */
    int jobs = opt->jobs > 0 ? opt->jobs : omp_get_max_threads();
    volatile int stopped = 0;
    int io_failed = 0;
    size_t done = done_at_start, nran = 0;
    shimmy_error io_err = {0};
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
    for (long k = 0; k < (long)ntodo; k++) {
        if (stop_requested(opt, &stopped))
            continue;
        size_t index = todo[k];
        shimmy_config cfg;
        shimmy_summary sm;
        shimmy_error e = {0};
        summary_clear(&sm);
        stop_ctx ctx = {opt, &stopped};
        shimmy_sim_options so = {.series = NULL, .progress = case_progress, .progress_user = &ctx};
        int rc = shimmy_sweep_case_config(s, index, &cfg, &e);
        if (rc == SHIMMY_OK)
            rc = fn(opt->run_case_user, index, &cfg, law[k], &so, &sm, &e);
        if (rc == SHIMMY_EINTERRUPTED && stop_requested(opt, &stopped))
            continue; /* cut short by the stop: not a result, run again on resume */
        if (rc != SHIMMY_OK && e.message[0] == '\0')
            snprintf(e.message, sizeof e.message, "%s", shimmy_status_string(rc));
        char line[SHIMMY_MESSAGE_MAX + 1024];
        size_t n = journal_payload(line + 9, sizeof line - 10, index, rc, &sm,
                                   rc == SHIMMY_OK ? "" : e.message);
        char sum[9];
        snprintf(sum, sizeof sum, "%08x", (unsigned)fnv1a32(line + 9, n));
        memcpy(line, sum, 8);
        line[8] = ' ';
        line[9 + n] = '\n';
        int wrote;
        /* one write() of the whole line under a lock: lines never interleave */
#pragma omp critical(sweep_journal)
        {
            wrote = write_all(fd, line, n + 10) == 0;
            if (!wrote && !io_failed) {
                io_failed = 1;
                shimmy_error_set(&io_err, SHIMMY_EIO, "%s: cannot append: %s", jpath,
                                 strerror(errno));
            }
        }
        if (wrote && fdatasync(fd) != 0) {
#pragma omp critical(sweep_journal)
            if (!io_failed) {
                io_failed = 1;
                shimmy_error_set(&io_err, SHIMMY_EIO, "%s: cannot sync: %s", jpath,
                                 strerror(errno));
            }
            wrote = 0;
        }
        if (!wrote) {
#pragma omp atomic write
            stopped = 1;
            continue;
        }
#pragma omp critical(sweep_journal)
        {
            done++;
            nran++;
            if (opt->progress)
                opt->progress(opt->progress_user, done, s->ncases, done_at_start);
        }
    }
    for (int j = 0; j < ncache; j++)
        shimmy_friction_delete(cache[j].law);
    free(cache);
    free(law);
    *ran = nran;
    if (io_failed) {
        if (err)
            *err = io_err;
        return SHIMMY_EIO;
    }
    *interrupted = stopped;
    return SHIMMY_OK;
}

/* Rank and size: 0 and 1 without MPI. */
static void mpi_rank(const shimmy_sweep_options *opt, int *rank, int *size)
{
    *rank = 0;
    *size = 1;
#ifdef SHIMMY_HAVE_MPI
    if (opt->mpi) {
        MPI_Comm_rank(MPI_COMM_WORLD, rank);
        MPI_Comm_size(MPI_COMM_WORLD, size);
    }
#endif
}

#ifdef SHIMMY_HAVE_MPI
/* Status and message of rank `root` to every rank. */
static int mpi_bcast_status(int root, int rc, shimmy_error *err)
{
    struct {
        int rc;
        char msg[SHIMMY_MESSAGE_MAX];
    } b;
    b.rc = rc;
    snprintf(b.msg, sizeof b.msg, "%s", rc != SHIMMY_OK && err ? err->message : "");
    MPI_Bcast(&b, (int)sizeof b, MPI_BYTE, root, MPI_COMM_WORLD);
    if (b.rc != SHIMMY_OK)
        shimmy_error_set(err, b.rc, "%s", b.msg);
    return b.rc;
}
#endif

/* Rank 0's status and message to every rank (no-op without MPI). */
static int mpi_share_status(const shimmy_sweep_options *opt, int rc, shimmy_error *err)
{
#ifdef SHIMMY_HAVE_MPI
    if (opt->mpi)
        return mpi_bcast_status(0, rc, err);
#endif
    return rc;
}

/* Worst status of all ranks; the message of the lowest failing rank. */
static int mpi_worst_status(const shimmy_sweep_options *opt, int rc, shimmy_error *err)
{
#ifdef SHIMMY_HAVE_MPI
    if (opt->mpi) {
        int rank;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        int mine = rc != SHIMMY_OK ? rank : 1 << 30, first;
        MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
        if (first == 1 << 30)
            return SHIMMY_OK;
        return mpi_bcast_status(first, rc, err);
    }
#endif
    return rc;
}

int shimmy_sweep_run(const shimmy_sweep *s, const char *dir, const shimmy_sweep_options *options,
                     shimmy_sweep_report *report, shimmy_error *err)
{
    shimmy_sweep_options opt_default = {0};
    const shimmy_sweep_options *opt = options ? options : &opt_default;
    shimmy_sweep_report rep_local;
    shimmy_sweep_report *rep = report ? report : &rep_local;
    memset(rep, 0, sizeof *rep);
    rep->cases = s->ncases;
    int rank, nranks;
    mpi_rank(opt, &rank, &nranks);
#ifndef SHIMMY_HAVE_MPI
    if (opt->mpi)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "sweep: MPI asked for, but shimmy was built without it "
                                "(configure with -DSHIMMY_MPI=ON)");
#endif
    if (strlen(dir) > SWEEP_PATH_MAX - 64)
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", dir);
    case_result *res = calloc(s->ncases, sizeof *res);
    unsigned char *done = calloc(s->ncases, 1);
    size_t *todo = NULL;
    int fd = -1;
    int rc = res && done ? SHIMMY_OK
                         : shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory for %zu cases",
                                            s->ncases);
    size_t nfound = 0;
    /* Rank 0 prepares dir: checks and repairs the journals, learns what is done. */
    int lockfd = -1;
    if (rank == 0 && rc == SHIMMY_OK) {
        rc = shimmy_mkdir_p(dir, err);
        /* one sweep at a time in dir: a second one would cut the first's journal */
        char lpath[SWEEP_PATH_MAX];
        snprintf(lpath, sizeof lpath, "%s/.sweep.lock", dir);
        if (rc == SHIMMY_OK && (lockfd = open(lpath, O_RDWR | O_CREAT | O_CLOEXEC, 0666)) < 0)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open: %s", lpath, strerror(errno));
        if (rc == SHIMMY_OK && flock(lockfd, LOCK_EX | LOCK_NB) != 0)
            rc = shimmy_error_set(err, SHIMMY_EIO,
                                  "%s is in use by another running sweep (%s is locked)", dir,
                                  lpath);
        int any = 0;
        if (rc == SHIMMY_OK)
            rc = journals_read(s, dir, opt->resume, res, &nfound, &any, rep, err);
        if (rc == SHIMMY_OK && any && !opt->resume)
            rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                                  "%s holds the journal of a sweep (%s/journal.csv): pass --resume "
                                  "to continue it, or choose another --out",
                                  dir, dir);
        for (size_t c = 0; c < s->ncases && rc == SHIMMY_OK; c++)
            done[c] = (unsigned char)res[c].have;
    }
    rc = mpi_worst_status(opt, rc, err); /* rank 0's setup, or any rank out of memory */
#ifdef SHIMMY_HAVE_MPI
    if (opt->mpi && rc == SHIMMY_OK) {
        for (size_t off = 0; off < s->ncases; off += 1 << 30) {
            size_t n = s->ncases - off < (size_t)1 << 30 ? s->ncases - off : (size_t)1 << 30;
            MPI_Bcast(done + off, (int)n, MPI_UNSIGNED_CHAR, 0, MPI_COMM_WORLD);
        }
        MPI_Bcast(&nfound, (int)sizeof nfound, MPI_BYTE, 0, MPI_COMM_WORLD);
    }
#endif
    rep->journalled_before = nfound;
    /* This rank's share: every nranks-th case still to do. */
    size_t ntodo = 0;
    char jpath[SWEEP_PATH_MAX];
    if (rc == SHIMMY_OK) {
        todo = malloc((s->ncases - nfound) / (size_t)nranks * sizeof *todo + sizeof *todo);
        if (!todo)
            rc = shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
        size_t k = 0;
        for (size_t c = 0; c < s->ncases && rc == SHIMMY_OK; c++)
            if (!done[c] && k++ % (size_t)nranks == (size_t)rank)
                todo[ntodo++] = c;
        if (rc == SHIMMY_OK && !journal_name(dir, rank, jpath, sizeof jpath))
            rc = shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", dir);
        if (rc == SHIMMY_OK && access(jpath, F_OK) != 0)
            rc = journal_create(s, dir, jpath, err);
        if (rc == SHIMMY_OK && (fd = open(jpath, O_WRONLY | O_APPEND | O_CLOEXEC)) < 0)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open for appending: %s", jpath,
                                  strerror(errno));
    }
    int interrupted = 0;
    if (rc == SHIMMY_OK)
        rc = run_cases(s, todo, ntodo, fd, jpath, opt, nfound, &rep->run, &interrupted, err);
    if (fd >= 0 && close(fd) != 0 && rc == SHIMMY_OK)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot close: %s", jpath, strerror(errno));
    rc = mpi_worst_status(opt, rc, err);
#ifdef SHIMMY_HAVE_MPI
    if (opt->mpi && rc == SHIMMY_OK) {
        int any_int;
        MPI_Allreduce(&interrupted, &any_int, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        interrupted = any_int;
    }
#endif
    /* Rank 0 gathers every journal into sweep.csv, in case order. */
    if (rank == 0 && rc == SHIMMY_OK) {
        results_free(res, s->ncases);
        res = calloc(s->ncases, sizeof *res);
        nfound = 0;
        size_t dropped = rep->dropped_lines;
        int any;
        rc = res ? journals_read(s, dir, 0, res, &nfound, &any, rep, err)
                 : shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
        rep->dropped_lines = dropped; /* counted once, on the first read */
        if (rc == SHIMMY_OK && nfound < s->ncases)
            rc = shimmy_error_set(err, interrupted ? SHIMMY_EINTERRUPTED : SHIMMY_EIO,
                                  "%s after %zu of %zu cases (journalled in %s); run again with "
                                  "--resume to finish",
                                  interrupted ? "interrupted" : "journals incomplete", nfound,
                                  s->ncases, dir);
        for (size_t c = 0; c < s->ncases && rc == SHIMMY_OK; c++)
            rep->failed += res[c].status != SHIMMY_OK;
        if (rc == SHIMMY_OK)
            rc = write_csv(s, dir, res, err);
        if (rc == SHIMMY_OK && opt->plots)
            rc = write_plots(s, dir, res, err);
    }
    rc = mpi_share_status(opt, rc, err);
    if (lockfd >= 0)
        close(lockfd);
    results_free(res, s->ncases);
    free(done);
    free(todo);
    return rc;
}
