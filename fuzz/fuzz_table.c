/* Fuzz the configuration's table parser ("x:y, x:y, ...": src/config_schema.c, reached through
 * cfg_store_value as files and --set do) and the value-spec parser of sweeps and stability maps
 * ("start:stop:count" or "v1,v2,...": src/values.c, shimmy_values_parse).
 *
 * Input: one selector byte, then the text.
 *   selector bit 3 clear: a table; bits 0-2 pick the schema's table key (every CFG_TABLE key
 *                         of every section, in schema order, modulo their number)
 *   selector bit 3 set:   a value spec
 * Oracle, tables: accepted means 1..SHIMMY_TABLE_MAX pairs, x finite and strictly increasing, y
 * in the key's range; the table written back (cfg_format_value) parses to the same bits;
 * shimmy_table_eval is each y at its x, held outside, finite and between the neighbouring ys
 * inside. Value specs: success or ECONFIG/EINVAL with a message; count >= 1; every value's text
 * shorter than SHIMMY_VALUE_MAX; a range's ends read back exactly, its values finite and within
 * its ends; shimmy_values_number agrees with `numeric`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_internal.h"
#include "fuzz_common.h"

enum { MAX_KEYS = 32 };

static const cfg_key *table_keys[MAX_KEYS];
static const char *table_names[MAX_KEYS];
static int ntable;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    for (int s = 0; s < CFG_NSECTIONS; s++)
        for (int k = 0; k < cfg_sections[s]->nkeys; k++)
            if (cfg_sections[s]->keys[k].type == CFG_TABLE && ntable < MAX_KEYS) {
                table_keys[ntable] = &cfg_sections[s]->keys[k];
                table_names[ntable++] = cfg_sections[s]->keys[k].name;
            }
    if (ntable == 0)
        fuzz_fail("the schema has no table key");
    return 0;
}

static const shimmy_table *table_of(const cfg_key *key, const shimmy_config *cfg)
{
    return (const shimmy_table *)((const char *)cfg + key->offset);
}

static void check_eval(const char *name, const shimmy_table *t)
{
    double lo_y = INFINITY, hi_y = -INFINITY;
    for (int i = 0; i < t->n; i++) {
        lo_y = fmin(lo_y, t->y[i]);
        hi_y = fmax(hi_y, t->y[i]);
    }
    const double below = nextafter(t->x[0], -INFINITY), above = nextafter(t->x[t->n - 1], INFINITY);
    if (shimmy_table_eval(t, below) != t->y[0] || shimmy_table_eval(t, -INFINITY) != t->y[0])
        fuzz_fail("%s: not held at y[0] = %g below x[0] = %g", name, t->y[0], t->x[0]);
    if (shimmy_table_eval(t, above) != t->y[t->n - 1] ||
        shimmy_table_eval(t, INFINITY) != t->y[t->n - 1])
        fuzz_fail("%s: not held at its last y above its last x", name);
    for (int i = 0; i < t->n; i++) {
        double y = shimmy_table_eval(t, t->x[i]);
        double tol = 4 * 2.220446049250313e-16 * fmax(fabs(lo_y), fabs(hi_y));
        if (!(fabs(y - t->y[i]) <= tol))
            fuzz_fail("%s: value %.17g at node x[%d] = %.17g, the table says %.17g", name, y, i,
                      t->x[i], t->y[i]);
        if (i + 1 == t->n)
            break;
        /* inside a segment: finite, between its ends */
        const double xs[3] = {t->x[i] + 0.5 * (t->x[i + 1] - t->x[i]),
                              0.5 * t->x[i] + 0.5 * t->x[i + 1], nextafter(t->x[i + 1], -INFINITY)};
        const double a = fmin(t->y[i], t->y[i + 1]) - tol, b = fmax(t->y[i], t->y[i + 1]) + tol;
        for (int k = 0; k < 3; k++) {
            if (!(xs[k] > t->x[i] && xs[k] < t->x[i + 1]))
                continue;
            double v = shimmy_table_eval(t, xs[k]);
            if (!(v >= a && v <= b))
                fuzz_fail("%s: value %.17g at x = %.17g, between the pairs %.17g:%.17g and "
                          "%.17g:%.17g",
                          name, v, xs[k], t->x[i], t->y[i], t->x[i + 1], t->y[i + 1]);
        }
    }
}

static void fuzz_one_table(const cfg_key *key, const char *name, const char *text)
{
    shimmy_config *cfg = calloc(1, sizeof *cfg), *back = calloc(1, sizeof *back);
    if (!cfg || !back)
        fuzz_fail("out of memory");
    if (cfg_store_value(key, text, cfg)) {
        const shimmy_table *t = table_of(key, cfg);
        if (t->n < 1 || t->n > SHIMMY_TABLE_MAX)
            fuzz_fail("%s: accepted with %d pairs", name, t->n);
        for (int i = 0; i < t->n; i++) {
            if (!isfinite(t->x[i]) || (i > 0 && !(t->x[i] > t->x[i - 1])))
                fuzz_fail("%s: accepted x[%d] = %g after %g", name, i, t->x[i],
                          i ? t->x[i - 1] : NAN);
            if (!cfg_in_range(key, t->y[i]))
                fuzz_fail("%s: accepted y[%d] = %g outside its range", name, i, t->y[i]);
        }
        char buf[16384];
        cfg_format_value(key, cfg, buf, sizeof buf);
        if (!cfg_store_value(key, buf, back))
            fuzz_fail("%s: its own text '%.200s' does not parse", name, buf);
        const shimmy_table *u = table_of(key, back);
        if (u->n != t->n || memcmp(u->x, t->x, (size_t)t->n * sizeof *t->x) != 0 ||
            memcmp(u->y, t->y, (size_t)t->n * sizeof *t->y) != 0)
            fuzz_fail("%s: '%.200s' reads back as another table", name, buf);
        check_eval(name, t);
    }
    free(cfg);
    free(back);
}

static void fuzz_values(const char *spec)
{
    shimmy_values v;
    shimmy_error err = {0};
    int rc = shimmy_values_parse(spec, &v, &err);
    if (rc) {
        fuzz_check_error("shimmy_values_parse", rc, &err);
        if (v.count != 0 || v.list != NULL)
            fuzz_fail("shimmy_values_parse failed but left %d values", v.count);
        return;
    }
    if (v.count < 1 || v.count > SHIMMY_VALUES_MAX)
        fuzz_fail("values '%.100s': count %d", spec, v.count);
    if (v.range && (!v.numeric || !isfinite(v.start) || !isfinite(v.stop)))
        fuzz_fail("values '%.100s': a range with ends %g, %g (numeric %d)", spec, v.start, v.stop,
                  v.numeric);
    /* the ends, a few values after the start and before the end, the middle */
    int idx[9] = {0, 1, 2, v.count / 2, v.count - 3, v.count - 2, v.count - 1, -1, v.count};
    for (int k = 0; k < 9; k++) {
        int i = idx[k];
        char buf[SHIMMY_VALUE_MAX + 8];
        memset(buf, 'x', sizeof buf);
        shimmy_values_text(&v, i, buf, SHIMMY_VALUE_MAX);
        size_t len = strnlen(buf, SHIMMY_VALUE_MAX);
        if (len >= SHIMMY_VALUE_MAX)
            fuzz_fail("values '%.100s': value %d's text is not NUL-terminated within %d chars",
                      spec, i, SHIMMY_VALUE_MAX);
        double x = shimmy_values_number(&v, i);
        if (i < 0 || i >= v.count) {
            if (len != 0 || !isnan(x))
                fuzz_fail("values '%.100s': value %d of %d exists", spec, i, v.count);
            continue;
        }
        if (len == 0)
            fuzz_fail("values '%.100s': value %d is empty", spec, i);
        if (v.numeric && !isfinite(x))
            fuzz_fail("values '%.100s': numeric, but value %d '%s' is %g", spec, i, buf, x);
        if (v.range) {
            if (i == 0 && x != v.start)
                fuzz_fail("values '%.100s': start %.17g reads back as %.17g", spec, v.start, x);
            if (i == v.count - 1 && x != v.stop)
                fuzz_fail("values '%.100s': stop %.17g reads back as %.17g", spec, v.stop, x);
            double lo = fmin(v.start, v.stop), hi = fmax(v.start, v.stop);
            double tol = 1e-14 * fmax(fabs(lo), fabs(hi));
            if (!(x >= lo - tol && x <= hi + tol))
                fuzz_fail("values '%.100s': value %d = %.17g outside [%.17g, %.17g]", spec, i, x,
                          lo, hi);
        }
    }
    shimmy_values_free(&v);
    if (v.count != 0 || v.list != NULL)
        fuzz_fail("shimmy_values_free left the struct filled");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned sel = data[0];
    char *text = fuzz_strndup(data + 1, size - 1);
    if (sel & 8)
        fuzz_values(text);
    else
        fuzz_one_table(table_keys[(sel & 7) % ntable], table_names[(sel & 7) % ntable], text);
    free(text);
    return 0;
}
