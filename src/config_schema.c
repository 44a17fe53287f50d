/* The configuration schema's building blocks: what a key expects, how a value is parsed and
 * stored, and the rules across keys (one of two alternatives, a key that is not used). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_internal.h"
#include "format_internal.h"

int cfg_key_index(const cfg_section *sec, const char *name)
{
    for (int i = 0; i < sec->nkeys; i++)
        if (strcmp(sec->keys[i].name, name) == 0)
            return i;
    return -1;
}

void cfg_key_expect(const cfg_key *key, char *buf, size_t size)
{
    switch (key->type) {
    case CFG_ENUM: {
        size_t n = (size_t)snprintf(buf, size, "one of");
        for (int i = 0; key->choices[i] && n < size; i++)
            n += (size_t)snprintf(buf + n, size - n, "%s '%s'", i ? "," : "", key->choices[i]);
        if (n < size)
            snprintf(buf + n, size - n, " (%s)", key->what);
        return;
    }
    case CFG_TABLE:
        snprintf(buf, size,
                 "a table of at most %d pairs x:y separated by commas, x increasing, y %s %g (%s)",
                 SHIMMY_TABLE_MAX, key->flags & CFG_LO_OPEN ? ">" : ">=", key->lo, key->what);
        return;
    default:
        snprintf(buf, size, "%s from %g%s to %g%s (%s)",
                 key->type == CFG_INT ? "a whole number" : "a number", key->lo,
                 key->flags & CFG_LO_OPEN ? " (excluded)" : "", key->hi,
                 key->flags & CFG_HI_OPEN ? " (excluded)" : "", key->what);
    }
}

bool cfg_in_range(const cfg_key *key, double v)
{
    if (!isfinite(v))
        return false;
    if ((key->flags & CFG_LO_OPEN) ? !(v > key->lo) : !(v >= key->lo))
        return false;
    if ((key->flags & CFG_HI_OPEN) ? !(v < key->hi) : !(v <= key->hi))
        return false;
    return true;
}

bool cfg_parse_number(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    /* ERANGE on underflow still gives the nearest value; only overflow is out of reach */
    if (end == s || (errno == ERANGE && isinf(v)))
        return false;
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0')
        return false;
    *out = v;
    return true;
}

/* What is wrong, into why (when not NULL); false. */
static bool table_refuse(char *why, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static bool table_refuse(char *why, size_t size, const char *fmt, ...)
{
    if (why) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, size, fmt, ap);
        va_end(ap);
    }
    return false;
}

/* Pairs "x:y, x:y, ...", each entry a pair: an empty one (",," or a comma at the end) is
 * refused like any other bad entry. False at the first bad entry, what is wrong in why. */
static bool parse_table(const cfg_key *key, const char *s, shimmy_table *t, char *why,
                        size_t size)
{
    char buf[4096];
    size_t len = strlen(s);
    t->n = 0;
    if (len >= sizeof buf)
        return table_refuse(why, size, "longer than %zu characters", sizeof buf - 1);
    memcpy(buf, s, len + 1);
    for (char *p = buf, *next; p; p = next) {
        const int i = t->n + 1;
        next = strchr(p, ',');
        if (next)
            *next++ = '\0';
        p += strspn(p, " \t");
        char *colon = strchr(p, ':');
        double x, y;
        if (*p == '\0')
            return table_refuse(why, size, "entry %d is empty%s", i,
                                !next ? (i > 1 ? " (a comma after the last pair)" : "")
                                : i > 1 ? " (two commas in a row)"
                                        : " (a comma before the first pair)");
        if (t->n >= SHIMMY_TABLE_MAX)
            return table_refuse(why, size, "more than %d pairs", SHIMMY_TABLE_MAX);
        if (!colon)
            return table_refuse(why, size, "entry %d '%s' is no pair x:y", i, p);
        *colon = '\0';
        if (!cfg_parse_number(p, &x) || !isfinite(x) || !cfg_parse_number(colon + 1, &y))
            return table_refuse(why, size, "entry %d '%s:%s' is no pair of numbers", i, p,
                                colon + 1);
        if (t->n > 0 && !(x > t->x[t->n - 1]))
            return table_refuse(why, size, "entry %d: x = %g is not above the x before it", i, x);
        if (!cfg_in_range(key, y))
            return table_refuse(why, size, "entry %d: y = %g is out of range", i, y);
        t->x[t->n] = x;
        t->y[t->n] = y;
        t->n++;
    }
    return true;
}

void cfg_value_expect(const cfg_key *key, const char *value, char *buf, size_t size)
{
    char why[256] = "", expect[512];
    shimmy_table scratch;
    if (key->type == CFG_TABLE)
        parse_table(key, value, &scratch, why, sizeof why);
    cfg_key_expect(key, expect, sizeof expect);
    snprintf(buf, size, "%s%sexpected %s", why, why[0] ? ": " : "", expect);
}

/* Parse `value` into the key's place in cfg. */
bool cfg_store_value(const cfg_key *key, const char *value, shimmy_config *cfg)
{
    char *base = (char *)cfg + key->offset;
    double v;
    switch (key->type) {
    case CFG_DOUBLE:
    case CFG_DEGREES:
        if (!cfg_parse_number(value, &v) || !cfg_in_range(key, v))
            return false;
        *(double *)base = key->type == CFG_DEGREES ? v * (M_PI / 180.0) : v;
        return true;
    case CFG_INT:
        if (!cfg_parse_number(value, &v) || !cfg_in_range(key, v) || v != floor(v))
            return false;
        *(int *)base = (int)v;
        return true;
    case CFG_ENUM:
        for (int i = 0; key->choices[i]; i++)
            if (strcmp(value, key->choices[i]) == 0) {
                *(int *)base = i;
                return true;
            }
        return false;
    case CFG_TABLE:
        return parse_table(key, value, (shimmy_table *)base, NULL, 0);
    }
    return false;
}

int cfg_missing(const cfg_section *sec, const cfg_seen *seen, const char *key,
                   const char *why, shimmy_error *err)
{
    int k = cfg_key_index(sec, key);
    char expect[256];
    cfg_key_expect(&sec->keys[k], expect, sizeof expect);
    if (seen->section_line > 0)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s:%d: section [%s] has no key '%s'%s: expected %s", seen->file,
                                seen->section_line, sec->name, key, why, expect);
    return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: missing section [%s] (key '%s'%s: %s)",
                            seen->file, sec->name, key, why, expect);
}

int cfg_conflict(const cfg_section *sec, const cfg_seen *seen, const char *k1, const char *k2,
                    shimmy_error *err)
{
    int line = seen->line[cfg_key_index(sec, k2)];
    return shimmy_error_set(err, SHIMMY_ECONFIG,
                            "%s:%d: [%s] '%s' and '%s' are both given: expected one of them",
                            seen->file, line, sec->name, k1, k2);
}

int cfg_unused(const cfg_section *sec, const cfg_seen *seen, const char *key, const char *why,
                  shimmy_error *err)
{
    int line = seen->line[cfg_key_index(sec, key)];
    return shimmy_error_set(err, SHIMMY_ECONFIG, "%s:%d: [%s] key '%s' %s", seen->file, line,
                            sec->name, key, why);
}

bool cfg_given(const cfg_section *sec, const cfg_seen *seen, const char *key)
{
    return seen->line[cfg_key_index(sec, key)] > 0;
}

void cfg_default(const cfg_section *sec, const cfg_seen *seen, const char *key, double *place,
                 double value)
{
    if (!cfg_given(sec, seen, key))
        *place = value;
}

int cfg_exactly_one(const cfg_section *sec, const cfg_seen *seen, const char *k1, const char *k2,
                    const char *why, shimmy_error *err)
{
    bool a = cfg_given(sec, seen, k1), b = cfg_given(sec, seen, k2);
    if (a && b)
        return cfg_conflict(sec, seen, k1, k2, err);
    if (!a && !b)
        return cfg_missing(sec, seen, k1, why, err);
    return SHIMMY_OK;
}

/* A scalar or its table against load: exactly one of them. */
int cfg_scalar_or_table(const cfg_section *sec, const cfg_seen *seen, const char *scalar,
                           const char *table, shimmy_error *err)
{
    return cfg_exactly_one(sec, seen, scalar, table, " (or its table against load)", err);
}


void cfg_format_value(const cfg_key *key, const shimmy_config *cfg, char *buf, size_t size)
{
    const char *base = (const char *)cfg + key->offset;
    double v;
    buf[0] = '\0';
    switch (key->type) {
    case CFG_DOUBLE:
        v = *(const double *)base;
        if (!isnan(v) && size >= 32)
            fmt_double(v, buf); /* the shortest text that reads back to v */
        return;
    case CFG_DEGREES: /* stored in radians: 15 digits give back the degrees a file wrote */
        snprintf(buf, size, "%.15g", *(const double *)base * (180.0 / M_PI));
        return;
    case CFG_INT:
        snprintf(buf, size, "%d", *(const int *)base);
        return;
    case CFG_ENUM: {
        int k = 0, index = *(const int *)base;
        while (key->choices[k] && k < index)
            k++;
        if (index >= 0 && key->choices[k]) /* a struct filled by hand may hold any int */
            snprintf(buf, size, "%s", key->choices[k]);
        return;
    }
    case CFG_TABLE: {
        const shimmy_table *t = (const shimmy_table *)base;
        size_t n = 0;
        for (int i = 0; i < t->n && n + 70 < size; i++) {
            char x[32], y[32];
            fmt_double(t->x[i], x);
            fmt_double(t->y[i], y);
            n += (size_t)snprintf(buf + n, size - n, "%s%s:%s", i ? ", " : "", x, y);
        }
        return;
    }
    }
}
