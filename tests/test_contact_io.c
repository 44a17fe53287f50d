/* The contact engine's files: kinematics read from CSV (every malformed row refused with its
 * line), resultants written so that they read back to the bit and equal shimmy_friction_eval. */
#define _GNU_SOURCE /* fmemopen */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

static int read_text(const char *text, shimmy_kinematics *k, shimmy_error *err)
{
    FILE *f = fmemopen((void *)text, strlen(text), "r");
    int rc = shimmy_kinematics_read(f, "in.csv", k, err);
    fclose(f);
    return rc;
}

static void test_read(void)
{
    shimmy_kinematics k;
    shimmy_error err = {0};
    CHECK(read_text(" v1 , v2 ,omega\r\n1,2,3\r\n\n-0.5, 1e-310 ,7\n4,5,6", &k, &err) == 0,
          "good file: %s", err.message);
    CHECK(k.n == 3, "three rows (%zu)", k.n);
    CHECK(k.n == 3 && k.v[0] == 1 && k.v[2] == 3 && k.v[5] == 7 && k.v[3] == -0.5 && k.v[4] == 1e-310 &&
              k.v[8] == 6,
          "values as written");
    shimmy_kinematics_free(&k);
    CHECK(k.v == NULL && k.n == 0, "freed");
    const struct {
        const char *text;
        const char *part;
    } bad[] = {
        {"", "empty"},
        {"x,y,z\n1,2,3\n", "line 1: expected the header"},
        {"v1,v2,omega\n1,2\n", "line 2"},
        {"v1,v2,omega\n1,2,3\n\n1,2,3,4\n", "line 4"},
        {"v1,v2,omega\n1,abc,3\n", "line 2"},
        {"v1,v2,omega\n1,2,nan\n", "line 2"},
        {"v1,v2,omega\n1,2,1e999\n", "line 2"},
        {"v1,v2,omega\n1;2;3\n", "line 2"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        int rc = read_text(bad[i].text, &k, &err);
        CHECK(rc == SHIMMY_EINVAL, "case %zu refused (%d)", i, rc);
        CHECK(strstr(err.message, "in.csv") && strstr(err.message, bad[i].part),
              "case %zu: '%s' in '%s'", i, bad[i].part, err.message);
        CHECK(k.v == NULL && k.n == 0, "case %zu: nothing kept", i);
    }
    char *longline = malloc(6000);
    snprintf(longline, 6000, "v1,v2,omega\n1,2,");
    size_t n = strlen(longline);
    memset(longline + n, '1', 5000);
    snprintf(longline + n + 5000, 6000 - n - 5000, "\n");
    CHECK(read_text(longline, &k, &err) == SHIMMY_EINVAL && strstr(err.message, "line 2") &&
              strstr(err.message, "longer"),
          "long line: %s", err.message);
    free(longline);
}

/* n bytes of text (NULs allowed) read as in.csv. */
static int read_bytes(const char *text, size_t n, shimmy_kinematics *k, shimmy_error *err)
{
    FILE *f = fmemopen((void *)text, n, "r");
    int rc = shimmy_kinematics_read(f, "in.csv", k, err);
    fclose(f);
    return rc;
}

/* A NUL byte is named with its line and column, not as a long line; a UTF-8 byte order mark is
 * taken at the start of the file only; a line holds 4095 characters, LF or CRLF alike. */
static void test_read_bytes(void)
{
    shimmy_kinematics k;
    shimmy_error err = {0};
    static const char nul_row[] = "v1,v2,omega\n1,2,3\n1,\0002,3\n";
    CHECK(read_bytes(nul_row, sizeof nul_row - 1, &k, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "in.csv line 3, column 3: a NUL byte") &&
              !strstr(err.message, "longer"),
          "NUL in a row: %s", err.message);
    static const char nul_head[] = "v1,v2\000,omega\n1,2,3\n";
    CHECK(read_bytes(nul_head, sizeof nul_head - 1, &k, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "in.csv line 1, column 6: a NUL byte"),
          "NUL in the header: %s", err.message);
    CHECK(read_text("\xEF\xBB\xBFv1,v2,omega\r\n1,2,3\r\n", &k, &err) == SHIMMY_OK && k.n == 1 &&
              k.v[2] == 3,
          "byte order mark at the start: %s", err.message);
    shimmy_kinematics_free(&k);
    CHECK(read_text("v1,v2,omega\n\xEF\xBB\xBF" "1,2,3\n", &k, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "line 2"),
          "byte order mark after the start refused: %s", err.message);
    /* rows padded with blanks to exactly 4095 characters, then one more, with either end */
    enum { LIMIT = 4095 };
    char *text = malloc(LIMIT + 64);
    for (int crlf = 0; crlf < 2; crlf++)
        for (int extra = 0; extra < 2; extra++) {
            const char *end = crlf ? "\r\n" : "\n";
            int n = snprintf(text, LIMIT + 64, "v1,v2,omega%s1,2,3", end);
            const int start = n - 5; /* the row's first character */
            memset(text + n, ' ', (size_t)(LIMIT + extra - 5));
            n += LIMIT + extra - 5;
            snprintf(text + n, (size_t)(LIMIT + 64 - n), "%s4,5,6%s", end, end);
            CHECK(n - start == LIMIT + extra, "row of %d characters", n - start);
            int rc = read_text(text, &k, &err);
            if (extra)
                CHECK(rc == SHIMMY_EINVAL && strstr(err.message, "in.csv line 2: longer than 4095"),
                      "%s row of 4096 characters refused: %s", crlf ? "CRLF" : "LF", err.message);
            else
                CHECK(rc == SHIMMY_OK && k.n == 2 && k.v[5] == 6,
                      "%s row of 4095 characters read: %s", crlf ? "CRLF" : "LF", err.message);
            shimmy_kinematics_free(&k);
        }
    free(text);
}

static void test_write(void)
{
    shimmy_spot spot = {0.08, 0.06, SHIMMY_PRESSURE_HERTZ, 0.5, 0.6, 0.5, 5, 10000, 1e-4};
    shimmy_friction *law = NULL;
    shimmy_error err = {0};
    CHECK(shimmy_friction_make(SHIMMY_FRICTION_EXACT, &spot, 0.75, 0.75, &law, &err) == 0, "law");
    double rows[4 * 3] = {70, 0, 0, 0.3, -0.1, 2.5, 0, 0, 0, -1e-3, 1e-7, 1e3};
    shimmy_kinematics k = {4, 4, rows};
    char *buf = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&buf, &size);
    CHECK(shimmy_write_resultants_csv(f, law, &spot, &k, &err) == 0, "write: %s", err.message);
    fclose(f);
    CHECK(strncmp(buf, "v1,v2,omega,F1,F2,Mz,N,My\n", 26) == 0, "header");
    char *p = strchr(buf, '\n') + 1;
    for (int i = 0; i < 4; i++) {
        double v[8];
        for (int c = 0; c < 8; c++) {
            v[c] = strtod(p, &p);
            p++; /* ',' or '\n' */
        }
        shimmy_contact_load L;
        shimmy_friction_eval(law, &spot, rows[3 * i], rows[3 * i + 1], rows[3 * i + 2], &L);
        CHECK(v[0] == rows[3 * i] && v[1] == rows[3 * i + 1] && v[2] == rows[3 * i + 2],
              "row %d kinematics read back", i);
        CHECK(v[3] == L.F1 && v[4] == L.F2 && v[5] == L.Mz && v[6] == L.N && v[7] == L.My,
              "row %d resultants read back to the bit", i);
    }
    free(buf);
    shimmy_friction_delete(law);
}

int main(void)
{
    test_read();
    test_read_bytes();
    test_write();
    return check_report("test_contact_io");
}
