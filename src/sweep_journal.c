/* Journals: DIR/journal.csv (rank 0) and DIR/journal.R.csv (rank R > 0). A header of lines
 * starting with '#' names the sweep; then one line per finished case:
 *   CHECKSUM index,status,the summary fields (%a or %ld),wall_seconds,message\n
 * CHECKSUM is FNV-1a 32 (8 hex digits) of the rest of the line: a torn line fails it. Hex
 * floats read back to the same bits, so a resumed sweep writes the same sweep.csv. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "io_internal.h"
#include "summary_fields.h"
#include "sweep_internal.h"

int sweep_journal_name(const char *dir, int rank, char *buf, size_t n)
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
    sweep_text t = {0};
    sweep_text_printf(&t, "# shimmy sweep journal 1\n# base %s\n", s->identity);
    for (int i = 0; i < s->naxes; i++)
        sweep_text_printf(&t, "# vary %s=%s\n", s->axis[i].key, s->axis[i].spec);
    sweep_text_printf(&t, "# cases %zu\n# columns checksum index,status", s->ncases);
    for (int i = 0; i < SUMMARY_NFIELDS; i++)
        sweep_text_printf(&t, ",%s", summary_fields[i].name);
    sweep_text_printf(&t, ",wall_seconds,message\n");
    if (t.bad) {
        free(t.p);
        return NULL;
    }
    return t.p;
}

int sweep_write_all(int fd, const char *p, size_t n)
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

int sweep_journal_create(const shimmy_sweep *s, const char *path, shimmy_error *err)
{
    char *h = header_text(s);
    if (!h)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "sweep: out of memory");
    size_t n = strlen(h);
    char tmp[SWEEP_PATH_MAX + 32];
    if (io_temp_begin(path, tmp, sizeof tmp)) { /* and what a killed run left */
        free(h);
        return shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", path);
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    int rc = SHIMMY_OK;
    if (fd < 0 || sweep_write_all(fd, h, n) != 0 || fsync(fd) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    if (fd >= 0 && close(fd) != 0 && rc == SHIMMY_OK)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot write: %s", tmp, strerror(errno));
    if (rc == SHIMMY_OK)
        rc = io_rename_durable(tmp, path, err);
    else
        io_temp_drop(tmp);
    free(h);
    return rc;
}

/* One journal line without its checksum prefix into buf; returns its length. */
static size_t journal_payload(char *buf, size_t n, size_t index, int status,
                              const shimmy_summary *sm, const char *message)
{
    size_t w = (size_t)snprintf(buf, n, "%zu,%d", index, status);
    for (int i = 0; i < SUMMARY_NFIELDS && w < n; i++)
        w += summary_fields[i].kind == SUMMARY_DOUBLE
                 ? (size_t)snprintf(buf + w, n - w, ",%a", summary_field_value(sm, i))
                 : (size_t)snprintf(buf + w, n - w, ",%ld", sweep_summary_long_get(sm, i));
    if (w < n)
        w += (size_t)snprintf(buf + w, n - w, ",%a,", sm->wall_seconds);
    for (const char *m = message ? message : ""; *m && w + 1 < n; m++)
        buf[w++] = (*m == '\n' || *m == '\r') ? ' ' : *m;
    if (w >= n)
        w = n - 1;
    buf[w] = '\0';
    return w;
}

size_t sweep_journal_line(char *buf, size_t n, size_t index, int status,
                          const shimmy_summary *sm, const char *message)
{
    size_t len = journal_payload(buf + 9, n - 10, index, status, sm, message);
    char sum[9];
    snprintf(sum, sizeof sum, "%08x", (unsigned)hash_fnv1a32(buf + 9, len));
    memcpy(buf, sum, 8);
    buf[8] = ' ';
    buf[9 + len] = '\n';
    return len + 10;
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
    sweep_summary_clear(&r->summary);
    for (int i = 0; i < SUMMARY_NFIELDS; i++) {
        if (summary_fields[i].kind == SUMMARY_DOUBLE)
            *sweep_summary_double(&r->summary, i) = strtod(p, &end);
        else
            *sweep_summary_long(&r->summary, i) = strtol(p, &end, 10);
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

/* The journal's header is this sweep's: else say which header line differs (base, a vary
 * spec or the case count). Leaves f after the header. A file that ends before its header does
 * (0 bytes: made by hand, or by a crash that kept a name and lost its data) holds no case:
 * *headerless, not an error, and no line of it is read. */
static int header_check(const shimmy_sweep *s, const char *path, FILE *f, size_t *hlen,
                        int *headerless, shimmy_error *err)
{
    char *want = header_text(s);
    if (!want)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", path);
    size_t hn = strlen(want);
    /* the header, and a little more to quote a differing line */
    char *head = malloc(hn + 301);
    size_t len = head ? fread(head, 1, hn + 300, f) : 0;
    if (head)
        head[len] = '\0';
    int rc = SHIMMY_OK;
    *headerless = head && !ferror(f) && len < hn && memcmp(head, want, len) == 0;
    if (!head)
        rc = shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", path);
    else if (ferror(f))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: read error", path);
    else if (*headerless)
        rc = SHIMMY_OK;
    else if (len < hn || memcmp(head, want, hn) != 0) {
        const char *a = head, *b = want;
        int line = 1;
        for (; *a && *b && *a == *b; a++, b++)
            line += *a == '\n';
        while (a > head && a[-1] != '\n')
            a--;
        while (b > want && b[-1] != '\n')
            b--;
        int la = (int)strcspn(a, "\n"), lb = (int)strcspn(b, "\n");
        rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                              "%s belongs to another sweep: header line %d is '%.*s', this "
                              "sweep has '%.*s' (the same base configuration and varied specs, "
                              "in the same order, are needed to resume; else use another "
                              "directory)",
                              path, line, la > 300 ? 300 : la, a, lb > 300 ? 300 : lb, b);
    } else if (fseeko(f, (off_t)hn, SEEK_SET) != 0)
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot seek: %s", path, strerror(errno));
    free(head);
    free(want);
    *hlen = hn;
    return rc;
}

/* The records after the header: take each case's first into results, count torn or corrupt
 * lines; *good_end is the offset after the last good line, *end after the last line read. */
static void records_read(const shimmy_sweep *s, FILE *f, off_t start, case_result *results,
                         size_t *nfound, shimmy_sweep_report *rep, off_t *good_end, off_t *end)
{
    char *line = NULL;
    size_t line_cap = 0;
    off_t pos = start;
    ssize_t got;
    *good_end = start;
    while ((got = getline(&line, &line_cap, f)) > 0) {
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
            hash_fnv1a32(line + 9, n - 9) != sum ||
            !journal_parse(line + 9, s->ncases, &index, &r)) {
            rep->dropped_lines++;
            continue;
        }
        *good_end = pos;
        if (results[index].have) {
            free(r.message);
        } else {
            results[index] = r;
            (*nfound)++;
        }
    }
    free(line);
    *end = pos;
}

/* Read one journal: check its header, take its cases into results; with `repair`, cut a torn
 * tail so appends start clean. Streamed line by line: a journal of millions of cases is never
 * held whole. */
static int journal_read(const shimmy_sweep *s, const char *path, int repair, case_result *results,
                        size_t *nfound, int *headerless, shimmy_sweep_report *rep,
                        shimmy_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot read: %s", path, strerror(errno));
    size_t hn = 0;
    int rc = header_check(s, path, f, &hn, headerless, err);
    off_t good_end = (off_t)hn, end = (off_t)hn;
    if (rc == SHIMMY_OK && !*headerless)
        records_read(s, f, (off_t)hn, results, nfound, rep, &good_end, &end);
    if (rc == SHIMMY_OK && ferror(f))
        rc = shimmy_error_set(err, SHIMMY_EIO, "%s: read error", path);
    fclose(f);
    if (rc == SHIMMY_OK && repair && good_end < end) {
        /* keep corrupt lines in the middle (ignored), but cut what follows the last good one */
        if (truncate(path, good_end) != 0)
            rc = shimmy_error_set(err, SHIMMY_EIO, "%s: cannot cut torn tail: %s", path,
                                  strerror(errno));
    }
    return rc;
}

int sweep_journal_headerless(const shimmy_sweep *s, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return errno == ENOENT;
    size_t hn;
    int headerless = 0;
    shimmy_error ignored;
    header_check(s, path, f, &hn, &headerless, &ignored);
    fclose(f);
    return headerless;
}

/* Ranks of the journals in dir, sorted (malloc'd into *ranks). */
static int journal_ranks(const char *dir, int **ranks, int *nr, shimmy_error *err)
{
    *ranks = NULL;
    *nr = 0;
    DIR *d = opendir(dir);
    if (!d)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot list: %s", dir, strerror(errno));
    int cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        int r = journal_rank(e->d_name);
        if (r < 0)
            continue;
        if (*nr == cap) {
            int *t = realloc(*ranks, (size_t)(cap = 2 * cap + 16) * sizeof *t);
            if (!t) {
                free(*ranks);
                *ranks = NULL;
                closedir(d);
                return shimmy_error_set(err, SHIMMY_ENOMEM, "%s: out of memory", dir);
            }
            *ranks = t;
        }
        (*ranks)[(*nr)++] = r;
    }
    closedir(d);
    int *a = *ranks;
    for (int i = 1; i < *nr; i++)
        for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
            int t = a[j];
            a[j] = a[j - 1];
            a[j - 1] = t;
        }
    return SHIMMY_OK;
}

int sweep_journals_read(const shimmy_sweep *s, const char *dir, int repair, case_result *results,
                        size_t *nfound, int *any, shimmy_sweep_report *rep, shimmy_error *err)
{
    *any = 0;
    /* fixed order (by rank) so that duplicates resolve the same way every time */
    int *ranks, nr;
    int rc = journal_ranks(dir, &ranks, &nr, err);
    for (int i = 0; i < nr && rc == SHIMMY_OK; i++) {
        char path[SWEEP_PATH_MAX];
        int headerless = 0; /* no journal yet: plan_share writes its header */
        rc = sweep_journal_name(dir, ranks[i], path, sizeof path)
                 ? journal_read(s, path, repair, results, nfound, &headerless, rep, err)
                 : shimmy_error_set(err, SHIMMY_EINVAL, "%s: path too long", dir);
        *any = *any || !headerless;
    }
    free(ranks);
    return rc;
}
