/* Fuzz the sweep journal reader (src/sweep_journal.c: sweep_journals_read, what
 * `shimmy sweep --resume` reads back) and sweep.csv written from what it read.
 *
 * The sweep is fixed: RG-1 with --set run.t_end=0.02, --vary run.speed=60:80:3 and --vary
 * contact.f1=0.5,0.7 (6 cases), the identity the CLI gives it, so that
 *   shimmy sweep examples/rg1.ini --set run.t_end=0.02 --vary run.speed=60:80:3 \
 *       --vary contact.f1=0.5,0.7 --out DIR
 * writes journals this harness reads (fuzz/corpus/fuzz_journal/ holds one, made so).
 *
 * Input: one flag byte, then the bytes of the journal(s).
 *   flags bits 0-1: 0 the bytes are the whole DIR/journal.csv;
 *                   1 the sweep's header, then the bytes;
 *                   2 the header, then each input line with its checksum put in front;
 *                   3 as 2, the lines after the first empty one going to DIR/journal.2.csv
 *                     (itself with the header)
 *   flags bit 2:    repair (the resume's read: cut a torn tail)
 * Oracle: success, or a status with a non-empty message; every case found has a status in
 * 0..1000 and a message if it failed; no more cases found than the sweep has; none found and
 * no line dropped when the read saw no journal (files that end before their header); without
 * repair the files are untouched; after a repair a second read finds the same records and cuts
 * nothing; with every case found, sweep.csv is written or fails with a message. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_common.h"
#include "hash.h"
#include "sweep_internal.h"

static shimmy_sweep *sweep;
static char *header;
static size_t header_len;
static char dir[4096], journal0[4200], journal2[4200];

static void free_sweep(void)
{
    shimmy_sweep_free(sweep);
    free(header);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    shimmy_config base;
    shimmy_error err = {0};
    const char *set = "run.t_end=0.02";
    if (shimmy_config_rg1(&base, &err) != SHIMMY_OK || shimmy_config_set(&base, set, &err))
        fuzz_fail("RG-1: %s", err.message);
    /* the CLI's identity: the bytes of CONFIG, then "\n--set " and each override */
    const char *text = shimmy_config_rg1_text();
    size_t n = strlen(text);
    char *identity = malloc(n + strlen(set) + 8);
    if (!identity)
        fuzz_fail("out of memory");
    memcpy(identity, text, n);
    snprintf(identity + n, strlen(set) + 8, "\n--set %s", set);
    if (shimmy_sweep_create(&base, identity, &sweep, &err) ||
        shimmy_sweep_vary(sweep, "run.speed=60:80:3", &err) ||
        shimmy_sweep_vary(sweep, "contact.f1=0.5,0.7", &err))
        fuzz_fail("sweep: %s", err.message);
    free(identity);
    snprintf(dir, sizeof dir, "%s", fuzz_tmpdir());
    fuzz_path(journal0, sizeof journal0, "journal.csv");
    fuzz_path(journal2, sizeof journal2, "journal.2.csv");
    /* the header as the library writes it */
    if (sweep_journal_create(sweep, journal0, &err))
        fuzz_fail("journal header: %s", err.message);
    FILE *f = fopen(journal0, "rb");
    if (!f)
        fuzz_fail("cannot read %s", journal0);
    header = malloc(1 << 16);
    if (!header)
        fuzz_fail("out of memory");
    header_len = fread(header, 1, (1 << 16) - 1, f);
    fclose(f);
    header[header_len] = '\0';
    atexit(free_sweep);
    return 0;
}

/* Append text to a growing buffer. */
typedef struct {
    char *p;
    size_t n, cap;
} buffer;

static void put(buffer *b, const void *data, size_t n)
{
    if (b->n + n + 1 > b->cap) {
        b->cap = 2 * (b->n + n + 1);
        b->p = realloc(b->p, b->cap);
        if (!b->p)
            fuzz_fail("out of memory");
    }
    if (n)
        memcpy(b->p + b->n, data, n);
    b->n += n;
}

/* The header, then each line of data with its checksum in front; at the first empty line, if
 * `split`, the rest goes to *second (with its own header). */
static void checksummed(const uint8_t *data, size_t size, int split, buffer *first,
                        buffer *second)
{
    buffer *b = first;
    put(first, header, header_len);
    size_t i = 0;
    while (i < size) {
        const uint8_t *nl = memchr(data + i, '\n', size - i);
        size_t len = nl ? (size_t)(nl - (data + i)) : size - i;
        if (split && len == 0 && b == first && second) {
            b = second;
            put(second, header, header_len);
            i += 1;
            continue;
        }
        char sum[16];
        snprintf(sum, sizeof sum, "%08x ", (unsigned)hash_fnv1a32(data + i, len));
        put(b, sum, 9);
        put(b, data + i, len + (nl ? 1 : 0)); /* no newline at the end: a torn line */
        i += len + (nl ? 1 : 0);
    }
}

static long long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}

/* Read the journals; check what a read may give. */
static int read_journals(int repair, case_result **out, size_t *nfound,
                         shimmy_sweep_report *rep)
{
    const size_t ncases = shimmy_sweep_case_count(sweep);
    case_result *res = calloc(ncases, sizeof *res);
    if (!res)
        fuzz_fail("out of memory");
    memset(rep, 0, sizeof *rep);
    *nfound = 0;
    int any = -1;
    shimmy_error err = {0};
    int rc = sweep_journals_read(sweep, dir, repair, res, nfound, &any, rep, &err);
    if (rc)
        fuzz_check_error("sweep_journals_read", rc, &err);
    /* a journal that ends before its header is none (no case; its header is written later) */
    if (any != 0 && any != 1)
        fuzz_fail("sweep_journals_read: any = %d", any);
    if (!any && (*nfound != 0 || rep->dropped_lines != 0))
        fuzz_fail("sweep_journals_read: no journal, but %zu cases and %zu bad lines", *nfound,
                  rep->dropped_lines);
    size_t have = 0;
    for (size_t i = 0; i < ncases; i++) {
        if (!res[i].have) {
            if (res[i].message)
                fuzz_fail("case %zu not found but has a message", i);
            continue;
        }
        have++;
        if (res[i].status < 0 || res[i].status > 1000)
            fuzz_fail("case %zu: status %d outside 0..1000", i, res[i].status);
        if ((res[i].status != SHIMMY_OK) != (res[i].message != NULL))
            fuzz_fail("case %zu: status %d with%s a message", i, res[i].status,
                      res[i].message ? "" : "out");
        if (res[i].message && !res[i].message[0])
            fuzz_fail("case %zu: status %d with an empty message", i, res[i].status);
    }
    if (have != *nfound || *nfound > ncases)
        fuzz_fail("sweep_journals_read: nfound %zu, %zu cases found of %zu", *nfound, have,
                  ncases);
    *out = res;
    return rc;
}

static int same_results(const case_result *a, const case_result *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (a[i].have != b[i].have || a[i].status != b[i].status)
            return 0;
        if (a[i].have && memcmp(&a[i].summary, &b[i].summary, sizeof a[i].summary) != 0)
            return 0;
        if ((a[i].message == NULL) != (b[i].message == NULL) ||
            (a[i].message && strcmp(a[i].message, b[i].message) != 0))
            return 0;
    }
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned flags = data[0], mode = flags & 3;
    const int repair = (flags & 4) != 0;
    data++;
    size--;
    fuzz_clean_tmpdir();
    buffer first = {0}, second = {0};
    if (mode == 0) {
        put(&first, data, size);
    } else if (mode == 1) {
        put(&first, header, header_len);
        put(&first, data, size);
    } else {
        checksummed(data, size, mode == 3, &first, &second);
    }
    fuzz_write_file(journal0, first.p, first.n);
    if (second.p)
        fuzz_write_file(journal2, second.p, second.n);
    const long long size0 = file_size(journal0), size2 = file_size(journal2);

    const size_t ncases = shimmy_sweep_case_count(sweep);
    case_result *res = NULL;
    size_t nfound;
    shimmy_sweep_report rep;
    int rc = read_journals(repair, &res, &nfound, &rep);
    if (!repair && (file_size(journal0) != size0 || file_size(journal2) != size2))
        fuzz_fail("a read without repair changed the journals");
    if (rc == SHIMMY_OK && repair) {
        /* the repaired files read back the same, and need no more repair */
        const long long cut0 = file_size(journal0), cut2 = file_size(journal2);
        case_result *again = NULL;
        size_t nfound2;
        shimmy_sweep_report rep2;
        int rc2 = read_journals(1, &again, &nfound2, &rep2);
        if (rc2 != SHIMMY_OK)
            fuzz_fail("a repaired journal fails to read: status %d", rc2);
        if (nfound2 != nfound || !same_results(res, again, ncases))
            fuzz_fail("a repaired journal reads back other records (%zu found, then %zu)", nfound,
                      nfound2);
        if (rep2.dropped_lines > rep.dropped_lines)
            fuzz_fail("a repaired journal has more bad lines (%zu, then %zu)", rep.dropped_lines,
                      rep2.dropped_lines);
        if (file_size(journal0) != cut0 || file_size(journal2) != cut2)
            fuzz_fail("a repaired journal was cut again (%lld -> %lld bytes)", cut0,
                      file_size(journal0));
        sweep_results_free(again, ncases);
    }
    if (rc == SHIMMY_OK && nfound == ncases) { /* what a finished resume writes */
        shimmy_error err = {0};
        int w = sweep_write_csv(sweep, dir, res, &err);
        if (w)
            fuzz_check_error("sweep_write_csv", w, &err);
    }
    sweep_results_free(res, ncases);
    free(first.p);
    free(second.p);
    return 0;
}
