/* The value-spec parser shared by sweeps and stability maps (src/values.c): ranges against
 * their closed form, lists as given, and every bad spec refused with a message that quotes it
 * and says what was expected. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

static const char *text(const shimmy_values *v, int i)
{
    static char buf[SHIMMY_VALUE_MAX];
    return shimmy_values_text(v, i, buf, sizeof buf);
}

static void test_ranges(void)
{
    shimmy_values v;
    shimmy_error err = {0};
    /* 0:1:11: the ends exactly, the inner values the 15-digit rounding of i / 10 */
    CHECK(shimmy_values_parse("0:1:11", &v, &err) == SHIMMY_OK, "0:1:11: %s", err.message);
    CHECK(v.count == 11 && v.range && v.numeric && !v.list, "0:1:11: count %d", v.count);
    CHECK(v.start == 0 && v.stop == 1, "ends %g %g", v.start, v.stop);
    const char *want[] = {"0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"};
    for (int i = 0; i < 11; i++) {
        CHECK(!strcmp(text(&v, i), want[i]), "0:1:11 value %d '%s', want '%s'", i, text(&v, i),
              want[i]);
        /* the number is what the text reads back to: 0.3 is the double nearest 0.3, not
         * 3 * 0.1 = 0.30000000000000004 */
        CHECK(shimmy_values_number(&v, i) == strtod(want[i], NULL), "0:1:11 number %d = %.17g", i,
              shimmy_values_number(&v, i));
    }
    CHECK(shimmy_values_number(&v, 3) != 3 * 0.1, "rounded, not the raw product");
    CHECK(text(&v, 11)[0] == '\0' && isnan(shimmy_values_number(&v, 11)), "index past the end");
    CHECK(isnan(shimmy_values_number(&v, -1)), "negative index");
    shimmy_values_free(&v);
    CHECK(v.count == 0 && !v.list && isnan(v.start), "freed values are empty");

    /* inner values against start + (stop - start) i / (count - 1) for awkward ends, either order */
    const char *specs[] = {"0.3:0.9:25", "90:40:26", "-1e-3:2.5e-3:8", "1e6:1e6:3", " 7 : 3 : 5 "};
    for (size_t k = 0; k < sizeof specs / sizeof *specs; k++) {
        CHECK(shimmy_values_parse(specs[k], &v, &err) == SHIMMY_OK, "%s: %s", specs[k],
              err.message);
        double a = v.start, b = v.stop;
        for (int i = 0; i < v.count; i++) {
            /* the ends as given (the formula need not give b at i = count - 1) */
            int end = i == 0 || i == v.count - 1;
            double exact = end ? (i == 0 ? a : b) : a + (b - a) * i / (v.count - 1);
            double got = shimmy_values_number(&v, i);
            double tol = end ? 0 : 1e-14 * fmax(fabs(a), fabs(b));
            CHECK_NEAR(got, exact, tol, specs[k]);
            CHECK(strlen(text(&v, i)) <= 17 + 6, "%s value %d text '%s' short", specs[k], i,
                  text(&v, i));
        }
        shimmy_values_free(&v);
    }
    CHECK(shimmy_values_parse("90:40:26", &v, NULL) == SHIMMY_OK && v.count == 26 &&
              !strcmp(text(&v, 0), "90") && !strcmp(text(&v, 1), "88") &&
              !strcmp(text(&v, 25), "40"),
          "a falling range: 90, 88, ..., 40");
    shimmy_values_free(&v);
    /* one value needs start == stop */
    CHECK(shimmy_values_parse("2.5:2.5:1", &v, &err) == SHIMMY_OK && v.count == 1 &&
              shimmy_values_number(&v, 0) == 2.5,
          "2.5:2.5:1: %s", err.message);
    shimmy_values_free(&v);
    /* an end that is not short in decimal keeps every digit it needs */
    CHECK(shimmy_values_parse("0.1:0.30000000000000004:2", &v, NULL) == SHIMMY_OK &&
              shimmy_values_number(&v, 1) == 0.1 + 0.2 &&
              !strcmp(text(&v, 1), "0.30000000000000004"),
          "end 0.30000000000000004 kept: '%s'", text(&v, 1));
    shimmy_values_free(&v);
    /* ranges reaching the largest double: every value finite, monotone, ends as given (the
     * step (stop - start) i overflowed: values "inf"); and the smallest (subnormal inner
     * values read back) */
    const char *huge[] = {"1:1e308:24", "-1e308:5:5", "1.7976931348623157e308:80:5",
                          "-1.7976931348623157e308:1.7976931348623157e308:7",
                          "1.7976931348623157e308:1.7976931348623157e308:3",
                          "2.2250738585072014e-308:0:3", "4e-320:-4e-320:9"};
    for (int k = 0; k < 7; k++) {
        CHECK(shimmy_values_parse(huge[k], &v, &err) == SHIMMY_OK, "%s: %s", huge[k], err.message);
        int fine = 1;
        for (int i = 0; i < v.count; i++) {
            const double x = shimmy_values_number(&v, i);
            fine &= isfinite(x) && (i == 0 || (v.stop >= v.start ? x >= shimmy_values_number(&v, i - 1)
                                                                 : x <= shimmy_values_number(&v, i - 1)));
        }
        CHECK(fine, "%s: a value not finite or out of order ('%s')", huge[k], text(&v, 1));
        shimmy_values_free(&v);
    }
    /* a long range costs no memory per value: 10^7 values */
    CHECK(shimmy_values_parse("0:1:10000000", &v, &err) == SHIMMY_OK && v.count == 10000000 &&
              !v.list && shimmy_values_number(&v, 9999999) == 1,
          "10^7 values: %s", err.message);
    shimmy_values_free(&v);
}

static void test_lists(void)
{
    shimmy_values v;
    shimmy_error err = {0};
    CHECK(shimmy_values_parse(" 0.3, 0.6 ,0.9", &v, &err) == SHIMMY_OK, "list: %s", err.message);
    CHECK(v.count == 3 && !v.range && v.numeric && isnan(v.start), "3 numbers, not a range");
    CHECK(!strcmp(text(&v, 0), "0.3") && !strcmp(text(&v, 1), "0.6") &&
              !strcmp(text(&v, 2), "0.9"),
          "trimmed: '%s' '%s' '%s'", text(&v, 0), text(&v, 1), text(&v, 2));
    CHECK(shimmy_values_number(&v, 1) == 0.6, "0.6");
    shimmy_values_free(&v);
    /* text values are kept as given and are not numbers */
    CHECK(shimmy_values_parse("hertz,uniform,1e3", &v, &err) == SHIMMY_OK, "text: %s",
          err.message);
    CHECK(v.count == 3 && !v.numeric, "text list is not numeric");
    CHECK(!strcmp(v.list[0], "hertz") && !strcmp(text(&v, 1), "uniform"), "text values");
    CHECK(isnan(shimmy_values_number(&v, 0)) && shimmy_values_number(&v, 2) == 1000,
          "numbers where they are");
    shimmy_values_free(&v);
    /* one value; a colon together with a comma makes a list, not a range */
    CHECK(shimmy_values_parse("42", &v, NULL) == SHIMMY_OK && v.count == 1 && !v.range &&
              shimmy_values_number(&v, 0) == 42,
          "one value");
    shimmy_values_free(&v);
    CHECK(shimmy_values_parse("1:2,3", &v, NULL) == SHIMMY_OK && v.count == 2 && !v.range &&
              !strcmp(text(&v, 0), "1:2") && !v.numeric,
          "a colon in a list is text");
    shimmy_values_free(&v);
    /* a value of SHIMMY_VALUE_MAX - 1 characters fits */
    char spec[SHIMMY_VALUE_MAX + 8];
    memset(spec, 'x', SHIMMY_VALUE_MAX - 1);
    spec[SHIMMY_VALUE_MAX - 1] = '\0';
    CHECK(shimmy_values_parse(spec, &v, &err) == SHIMMY_OK &&
              strlen(text(&v, 0)) == SHIMMY_VALUE_MAX - 1,
          "longest value: %s", err.message);
    shimmy_values_free(&v);
}

static void test_bad(void)
{
    char longv[SHIMMY_VALUE_MAX + 8];
    memset(longv, 'y', SHIMMY_VALUE_MAX);
    longv[SHIMMY_VALUE_MAX] = '\0';
    const char *bad[][2] = {
        {"0.3:0.9", "2 fields"},
        {"0.3:0.9:3:4", "4 fields"},
        {"0.3:0.9:0", "count '0' is not an integer in 1..10000000"},
        {"0.3:0.9:2.5", "count '2.5'"},
        {"0.3:0.9:1e9", "count '1e9'"},
        {"0.3:0.9:-3", "count '-3'"},
        {"0.3:0.9:1", "count 1 with start != stop"},
        {"a:0.9:3", "start 'a' is not a number"},
        {"0.3:nan:3", "stop 'nan' is not a number"},
        {"1e999:2:3", "start '1e999' is not a number"},
        {":1:3", "start '' is not a number"},
        {"", "no values"},
        {"  ", "no values"},
        {"0.3,,0.5", "value 2 is empty"},
        {"0.3,", "value 2 is empty"},
        {longv, "value 1 is longer than 63 characters"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        shimmy_values v;
        shimmy_error err = {0};
        int rc = shimmy_values_parse(bad[i][0], &v, &err);
        CHECK(rc == SHIMMY_ECONFIG && err.status == SHIMMY_ECONFIG, "'%s' refused: %d", bad[i][0],
              rc);
        CHECK(strstr(err.message, bad[i][1]) != NULL, "'%s': '%s' in '%s'", bad[i][0], bad[i][1],
              err.message);
        /* the message quotes the spec (up to its length) and names no command-line option */
        char quoted[160];
        snprintf(quoted, sizeof quoted, "values '%.40s", bad[i][0]);
        CHECK(strstr(err.message, quoted) != NULL, "'%s': quoted in '%s'", bad[i][0],
              err.message);
        CHECK(strstr(err.message, "--") == NULL, "'%s': no CLI flag in '%s'", bad[i][0],
              err.message);
        CHECK(v.count == 0 && !v.list, "'%s': nothing kept", bad[i][0]);
        shimmy_values_free(&v);
    }
    shimmy_values v;
    CHECK(shimmy_values_parse(NULL, &v, NULL) == SHIMMY_EINVAL, "NULL spec");
    shimmy_values_free(NULL);
}

int main(void)
{
    test_ranges();
    test_lists();
    test_bad();
    return check_report("test_values");
}
