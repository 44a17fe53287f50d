/* Value specs: "start:stop:count" or "v1,v2,...", one parser for sweeps and stability maps
 * (include/shimmy.h, "Value specs"). A range is kept as its ends and count; each value's text
 * is made when asked, so a long range costs no memory. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shimmy.h"

static const char *const expect = "expected start:stop:count (count evenly spaced values, ends "
                                  "included) or a comma list v1,v2,...";

/* A whole-string finite number. */
static int parse_number(const char *t, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(t, &end);
    /* an underflow (a subnormal, or 0) is a number; an overflow is not */
    return end != t && *end == '\0' && (errno == 0 || (errno == ERANGE && fabs(*x) < DBL_MIN)) &&
           isfinite(*x);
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

/* start:stop:count; buf is a writable copy of spec. */
static int parse_range(const char *spec, char *buf, shimmy_values *v, shimmy_error *err)
{
    char *part[3] = {NULL};
    int np = 0;
    for (char *p = buf;;) {
        if (np < 3)
            part[np] = p;
        np++;
        char *c = strchr(p, ':');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    double start, stop, cnt;
    if (np != 3)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "values '%s': %d fields: %s", spec, np,
                                expect);
    if (!parse_number(trim(part[0]), &start))
        return shimmy_error_set(err, SHIMMY_ECONFIG, "values '%s': start '%s' is not a number: %s",
                                spec, part[0], expect);
    if (!parse_number(trim(part[1]), &stop))
        return shimmy_error_set(err, SHIMMY_ECONFIG, "values '%s': stop '%s' is not a number: %s",
                                spec, part[1], expect);
    if (!parse_number(trim(part[2]), &cnt) || cnt != floor(cnt) || cnt < 1 ||
        cnt > SHIMMY_VALUES_MAX)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "values '%s': count '%s' is not an integer in 1..%d: %s", spec,
                                part[2], SHIMMY_VALUES_MAX, expect);
    if (cnt == 1 && start != stop)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "values '%s': count 1 with start != stop: expected count >= 2",
                                spec);
    v->range = 1;
    v->numeric = 1;
    v->start = start;
    v->stop = stop;
    v->count = (int)cnt;
    return SHIMMY_OK;
}

/* Inner value i of a range, in 15 digits (as sweeps always named them). */
static void range_text(const shimmy_values *v, int i, char *buf, size_t size)
{
    double x = v->start + (v->stop - v->start) * i / (v->count - 1);
    /* ends near the largest double: (stop - start) i overflows; weigh the ends instead */
    if (!isfinite(x)) {
        const double t = (double)i / (v->count - 1);
        x = v->start * (1.0 - t) + v->stop * t;
    }
    snprintf(buf, size, "%.15g", x);
    if (!isfinite(strtod(buf, NULL))) /* 15 digits rounded past the largest double */
        format_exact(buf, size, x);
}

/* v1,v2,...: one allocation, the pointers followed by the trimmed texts. */
static int parse_list(const char *spec, shimmy_values *v, shimmy_error *err)
{
    size_t n = 1, len = strlen(spec);
    for (const char *p = spec; *p; p++)
        n += *p == ',';
    if (n > SHIMMY_VALUES_MAX)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "values '%.60s...': more than %d values",
                                spec, SHIMMY_VALUES_MAX);
    char **list = malloc(n * sizeof *list + len + 1);
    if (!list)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "values: out of memory");
    char *text = (char *)(list + n);
    memcpy(text, spec, len + 1);
    char *p = text;
    v->numeric = 1;
    for (size_t i = 0; i < n; i++) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        char *t = trim(p);
        double x;
        int rc = SHIMMY_OK;
        if (*t == '\0')
            rc = shimmy_error_set(err, SHIMMY_ECONFIG, "values '%s': value %zu is empty: %s",
                                  spec, i + 1, expect);
        else if (strlen(t) >= SHIMMY_VALUE_MAX)
            rc = shimmy_error_set(err, SHIMMY_ECONFIG,
                                  "values '%s': value %zu is longer than %d characters", spec,
                                  i + 1, SHIMMY_VALUE_MAX - 1);
        if (rc != SHIMMY_OK) {
            free(list);
            return rc;
        }
        v->numeric = v->numeric && parse_number(t, &x);
        list[i] = t;
        p = c ? c + 1 : p + strlen(p);
    }
    v->list = list;
    v->count = (int)n;
    return SHIMMY_OK;
}

int shimmy_values_parse(const char *spec, shimmy_values *out, shimmy_error *err)
{
    memset(out, 0, sizeof *out);
    out->start = out->stop = NAN;
    if (!spec)
        return shimmy_error_set(err, SHIMMY_EINVAL, "values: no spec");
    char *buf = strdup(spec);
    if (!buf)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "values: out of memory");
    int rc;
    if (*trim(buf) == '\0')
        rc = shimmy_error_set(err, SHIMMY_ECONFIG, "values '%s': no values: %s", spec, expect);
    else if (strchr(spec, ':') && !strchr(spec, ','))
        rc = parse_range(spec, buf, out, err);
    else
        rc = parse_list(spec, out, err);
    free(buf);
    if (rc != SHIMMY_OK) {
        memset(out, 0, sizeof *out);
        out->start = out->stop = NAN;
    }
    return rc;
}

void shimmy_values_free(shimmy_values *v)
{
    if (!v)
        return;
    free(v->list);
    memset(v, 0, sizeof *v);
    v->start = v->stop = NAN;
}

const char *shimmy_values_text(const shimmy_values *v, int i, char *buf, size_t size)
{
    if (size == 0)
        return buf;
    if (i < 0 || i >= v->count)
        buf[0] = '\0';
    else if (!v->range)
        snprintf(buf, size, "%s", v->list[i]);
    else if (i == 0 || i == v->count - 1)
        format_exact(buf, size, i == 0 ? v->start : v->stop); /* the ends as given */
    else
        range_text(v, i, buf, size);
    return buf;
}

double shimmy_values_number(const shimmy_values *v, int i)
{
    char buf[SHIMMY_VALUE_MAX];
    double x;
    if (i < 0 || i >= v->count || !parse_number(shimmy_values_text(v, i, buf, sizeof buf), &x))
        return NAN;
    return x;
}
