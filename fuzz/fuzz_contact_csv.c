/* Fuzz the contact kinematics CSV reader (src/contact_io.c: shimmy_kinematics_read, what
 * `shimmy contact` reads on stdin) and the resultants writer behind it.
 *
 * Input: the CSV bytes as they would come on stdin.
 * Oracle: success or a status with a non-empty message; on success every row is three finite
 * numbers, and the resultants CSV (RG-1's spot, its table law, as `shimmy contact` would use)
 * has the header and one line per row whose numbers read back to the bit to the row and to
 * shimmy_friction_eval's resultants. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

static shimmy_spot spot;
static shimmy_friction *law;

static void free_law(void) { shimmy_friction_delete(law); }

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    shimmy_config cfg;
    shimmy_error err = {0};
    if (shimmy_config_rg1(&cfg, &err) != SHIMMY_OK)
        fuzz_fail("RG-1: %s", err.message);
    shimmy_contact_config nominal = cfg.contact;
    nominal.load = SHIMMY_LOAD_CONSTANT;
    shimmy_spot_at(&nominal, 0.0, &spot);
    const double aspect = spot.b / spot.a;
    if (shimmy_friction_make(cfg.contact.method, &spot, aspect, aspect, &law, &err) != SHIMMY_OK)
        fuzz_fail("RG-1 friction: %s", err.message);
    atexit(free_law);
    return 0;
}

/* Next number of a resultants line, which must equal want to the bit. */
static const char *expect_number(const char *p, double want, size_t row, int col, int last)
{
    char *end;
    double got = strtod(p, &end);
    if (end == p)
        fuzz_fail("resultants row %zu column %d: no number at '%.40s'", row, col, p);
    if (memcmp(&got, &want, sizeof got) != 0 && !(isnan(got) && isnan(want)))
        fuzz_fail("resultants row %zu column %d: wrote %.17g, reads back %.17g", row, col, want,
                  got);
    if (*end != (last ? '\n' : ','))
        fuzz_fail("resultants row %zu column %d: '%c' after the number", row, col, *end);
    return end + 1;
}

static void check_output(const shimmy_kinematics *k)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&buf, &len);
    if (!out)
        fuzz_fail("open_memstream failed");
    shimmy_error err = {0};
    int rc = shimmy_write_resultants_csv(out, law, &spot, k, &err);
    if (fclose(out) != 0)
        fuzz_fail("open_memstream: cannot close");
    if (rc) {
        fuzz_check_error("shimmy_write_resultants_csv", rc, &err);
        free(buf);
        return;
    }
    static const char header[] = "v1,v2,omega,F1,F2,Mz,N,My\n";
    if (len < sizeof header - 1 || memcmp(buf, header, sizeof header - 1) != 0)
        fuzz_fail("resultants: header is not '%s'", "v1,v2,omega,F1,F2,Mz,N,My");
    const char *p = buf + sizeof header - 1;
    for (size_t i = 0; i < k->n; i++) {
        const double *x = k->v + 3 * i;
        shimmy_contact_load L;
        shimmy_friction_eval(law, &spot, x[0], x[1], x[2], &L);
        const double row[8] = {x[0], x[1], x[2], L.F1, L.F2, L.Mz, L.N, L.My};
        for (int c = 0; c < 8; c++) {
            if (c >= 3 && !isfinite(row[c]))
                fuzz_fail("row %zu (%.17g, %.17g, %.17g): resultant %d is %g", i, x[0], x[1],
                          x[2], c - 3, row[c]);
            p = expect_number(p, row[c], i, c, c == 7);
        }
    }
    if (p != buf + len)
        fuzz_fail("resultants: %zu bytes after the last of %zu rows", (size_t)(buf + len - p),
                  k->n);
    free(buf);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* fmemopen refuses an empty buffer: a copy with one spare byte, read for `size` bytes */
    char *copy = fuzz_strndup(data, size);
    FILE *in = size ? fmemopen(copy, size, "r") : fopen("/dev/null", "r");
    if (!in)
        fuzz_fail("cannot open the input as a stream");
    shimmy_kinematics k;
    memset(&k, 0xA5, sizeof k); /* the reader must set every field */
    shimmy_error err = {0};
    int rc = shimmy_kinematics_read(in, "stdin", &k, &err);
    fclose(in);
    if (rc) {
        fuzz_check_error("shimmy_kinematics_read", rc, &err);
    } else {
        size_t lines = 1;
        for (size_t i = 0; i < size; i++)
            lines += data[i] == '\n';
        if (k.n > lines || (k.n > 0 && !k.v) || k.n > k.capacity)
            fuzz_fail("%zu rows (capacity %zu) from %zu lines", k.n, k.capacity, lines);
        for (size_t i = 0; i < 3 * k.n; i++)
            if (!isfinite(k.v[i]))
                fuzz_fail("row %zu: value %g is not finite", i / 3, k.v[i]);
        check_output(&k);
    }
    shimmy_kinematics_free(&k); /* must be safe after an error too */
    free(copy);
    return 0;
}
