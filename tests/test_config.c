/* Configuration: every kind of bad input is refused with file, line, key and expectation;
 * good input gives the values written (damping from fractions recomputed independently). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "shimmy.h"

enum { ALL = SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN | SHIMMY_NEED_TYRE };

/* RG-1's text with the line that starts with `key =` replaced by `line` (NULL: deleted).
 * Returns the 1-based line number of that key, 0 if absent. */
static int edit_rg1(const char *key, const char *line, char *out, size_t size)
{
    const char *src = shimmy_config_rg1_text();
    size_t klen = strlen(key), n = 0;
    int lineno = 0, found = 0;
    while (*src) {
        const char *eol = strchr(src, '\n');
        size_t len = eol ? (size_t)(eol - src + 1) : strlen(src);
        lineno++;
        int match = strncmp(src, key, klen) == 0 && (src[klen] == ' ' || src[klen] == '=');
        if (match && !found) {
            found = lineno;
            if (line)
                n += (size_t)snprintf(out + n, size - n, "%s\n", line);
            else
                n += (size_t)snprintf(out + n, size - n, ";\n"); /* keep line numbers */
        } else {
            n += (size_t)snprintf(out + n, size - n, "%.*s", (int)len, src);
        }
        src += len;
    }
    return found;
}

/* Load text and expect a configuration error whose message has all the given parts. */
static void expect_error(const char *text, const char *what, const char *part1, const char *part2,
                         const char *part3)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    int rc = shimmy_config_load_string(text, "case.ini", ALL, &cfg, &err);
    CHECK(rc == SHIMMY_ECONFIG, "%s: status %d (%s)", what, rc, err.message);
    CHECK(strstr(err.message, "case.ini") != NULL, "%s: no file name in '%s'", what, err.message);
    const char *parts[3] = {part1, part2, part3};
    for (int i = 0; i < 3; i++)
        if (parts[i])
            CHECK(strstr(err.message, parts[i]) != NULL, "%s: '%s' not in '%s'", what, parts[i],
                  err.message);
}

static void test_rg1_values(void)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    int rc = shimmy_config_rg1(&cfg, &err);
    CHECK(rc == SHIMMY_OK, "RG-1 loads: %s", err.message);
    CHECK_NEAR(cfg.gear.m, 150, 0, "m");
    CHECK_NEAR(cfg.gear.alpha, 5 * M_PI / 180, 1e-15, "alpha in radians");
    CHECK_NEAR(cfg.contact.spot.a, 0.08, 0, "a");
    CHECK_NEAR(cfg.contact.spot.exponent, 0.5, 0, "Hertz exponent");
    CHECK(cfg.contact.spot.pressure == SHIMMY_PRESSURE_HERTZ, "hertz");
    CHECK(cfg.contact.load == SHIMMY_LOAD_CONSTANT, "constant load by default");
    CHECK(cfg.has_contact && cfg.has_gear && cfg.has_run && cfg.has_tyre, "sections present");
    /* docs/model.md §5: 4 % of critical on each coordinate alone. */
    double ca = cos(cfg.gear.alpha), sa = sin(cfg.gear.alpha), tc = 0.30 * ca;
    double Jg = 150 * tc * tc + 7 * sa * sa + 7 * ca * ca;
    CHECK_NEAR(cfg.gear.kdx, 2 * 0.04 * sqrt(8.5e5 * 150), 1e-9, "k_dx");
    CHECK_NEAR(cfg.gear.kdy, 2 * 0.04 * sqrt(4.9e5 * (150 + 7 / (4 * ca * ca))), 1e-9, "k_dy");
    CHECK_NEAR(cfg.gear.kdg, 2 * 0.04 * sqrt(1.8e5 * Jg), 1e-9, "k_dgamma");
}

static void test_value_errors(void)
{
    char text[8192];
    struct {
        const char *key, *line, *part;
    } cases[] = {
        {"semi_axis_a", "semi_axis_a = 0", "semi_axis_a"},
        {"semi_axis_a", "semi_axis_a = -0.1", "semi_axis_a"},
        {"semi_axis_b", "semi_axis_b = 0", "semi_axis_b"},
        {"f1", "f1 = 0", "f1"},
        {"f2", "f2 = -0.5", "f2"},
        {"f1", "f1 = abc", "expected a number"},
        {"f1", "f1 = 0.6x", "f1"},
        {"f1", "f1 = nan", "f1"},
        {"normal_load", "normal_load = -1", "normal_load"},
        {"pressure", "pressure = elliptic", "one of 'uniform', 'hertz', 'power'"},
        {"method", "method = magic", "method"},
        {"mass", "mass = 0", "mass"},
        {"radius", "radius = ", "radius"},
        {"speed", "speed = 1e400", "speed"},
        {"rtol", "rtol = 1", "rtol"},
        {"speed_count", "speed_count = 2.5", "whole number"},
        {"zeta_x", "zeta_x = -0.1", "zeta_x"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        int line = edit_rg1(cases[i].key, cases[i].line, text, sizeof text);
        CHECK(line > 0, "key %s in RG-1", cases[i].key);
        char where[32];
        snprintf(where, sizeof where, "case.ini:%d:", line);
        expect_error(text, cases[i].line, where, cases[i].part, "expected");
    }
}

static void test_missing_keys(void)
{
    const char *required[] = {"pressure", "rolling_h", "normal_load", "regularisation",
                              "semi_axis_a", "semi_axis_b", "f1", "f2",
                              "mass", "J_y0", "lever_l", "alpha_deg", "t_v", "trail_e",
                              "radius", "c_x", "c_y", "c_gamma", "zeta_x", "speed", "t_end",
                              "cornering_stiffness", "relaxation_length"};
    char text[8192];
    for (size_t i = 0; i < sizeof required / sizeof *required; i++) {
        CHECK(edit_rg1(required[i], NULL, text, sizeof text) > 0, "%s in RG-1", required[i]);
        char quoted[64];
        snprintf(quoted, sizeof quoted, "has no key '%s'", required[i]);
        expect_error(text, required[i], quoted, "expected", NULL);
    }
}

static void test_structure_errors(void)
{
    char text[8192];
    int line = edit_rg1("f2", "f2 = 0.5\nfriction = 0.6", text, sizeof text);
    char where[32];
    snprintf(where, sizeof where, "case.ini:%d:", line + 1);
    expect_error(text, "unknown key", where, "unknown key 'friction'", "f1");

    line = edit_rg1("f2", "f2 = 0.5\n[brakes]\nforce = 1", text, sizeof text);
    snprintf(where, sizeof where, "case.ini:%d:", line + 2);
    expect_error(text, "unknown section", where, "unknown section [brakes]", "[contact]");

    /* an unknown section with no key is named at its header, before the next or at the end */
    line = edit_rg1("f2", "f2 = 0.5\n[brakes]\n; nothing\n[contact]", text, sizeof text);
    snprintf(where, sizeof where, "case.ini:%d:", line + 1);
    expect_error(text, "empty unknown section", where, "unknown section [brakes]", NULL);
    snprintf(text, sizeof text, "%s[brakes]\n", shimmy_config_rg1_text());
    expect_error(text, "empty unknown section at the end", "unknown section [brakes]", NULL, NULL);
    /* an empty known section is there, without its keys */
    expect_error("[contact]\n", "empty [contact]", "case.ini:1:", "has no key", NULL);

    line = edit_rg1("f2", "f2 = 0.5\nf2 = 0.4", text, sizeof text);
    snprintf(where, sizeof where, "case.ini:%d:", line + 1);
    expect_error(text, "duplicate key", where, "given twice", NULL);

    line = edit_rg1("f2", "this line has no equals sign", text, sizeof text);
    snprintf(where, sizeof where, "case.ini:%d:", line);
    expect_error(text, "unparsable line", where, "cannot parse", NULL);

    /* Cross-key rules. */
    edit_rg1("rolling_h", "rolling_h = 20", text, sizeof text); /* 20 * 0.08 = 1.6 > 1 */
    expect_error(text, "|h| a > 1", "rolling_h", "|h| a <= 1", NULL);
    edit_rg1("rolling_h", "rolling_h = -12.5", text, sizeof text); /* exactly 1: allowed */
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_load_string(text, "ok.ini", ALL, &cfg, &err) == SHIMMY_OK,
          "|h| a = 1 is allowed: %s", err.message);
    edit_rg1("pressure", "pressure = hertz\npressure_exponent = 2", text, sizeof text);
    expect_error(text, "exponent without power", "pressure_exponent", "not 'power'", NULL);
    edit_rg1("pressure", "pressure = power", text, sizeof text);
    expect_error(text, "power without exponent", "has no key 'pressure_exponent'", NULL, NULL);
    edit_rg1("pressure", "pressure = power\npressure_exponent = -1", text, sizeof text);
    expect_error(text, "negative exponent", "pressure_exponent", "expected", NULL);
    edit_rg1("zeta_x", "zeta_x = 0.04\nk_dx = 100", text, sizeof text);
    expect_error(text, "zeta and k_d", "'k_dx' and 'zeta_x'", "one of them", NULL);
    edit_rg1("f1", "f1 = 0.6\nf1_table = 0:0.5, 1e4:0.6", text, sizeof text);
    expect_error(text, "scalar and table", "'f1' and 'f1_table'", NULL, NULL);
    edit_rg1("f1", "f1_table = 0:0.5, 0:0.6", text, sizeof text);
    expect_error(text, "table x not increasing", "f1_table", "increasing", NULL);
    edit_rg1("normal_load", "normal_load = 1e4\nload = ramp\nload_initial = 0", text, sizeof text);
    expect_error(text, "ramp without rise time", "has no key 'load_rise_time'", NULL, NULL);
    edit_rg1("normal_load", "normal_load = 1e4\nload_rise_time = 0.1", text, sizeof text);
    expect_error(text, "rise time without ramp", "load_rise_time", "not 'ramp'", NULL);

    /* A mass matrix that is not positive definite: no torsional inertia at all. */
    edit_rg1("t_v", "t_v = 0", text, sizeof text);
    char text2[8192], text3[8192];
    snprintf(text2, sizeof text2, "%s", text);
    char *p = strstr(text2, "J_x0 = 7");
    CHECK(p != NULL, "J_x0 line");
    if (p) memcpy(p, "J_x0 = 0", 8);
    p = strstr(text2, "J_z0 = 7");
    CHECK(p != NULL, "J_z0 line");
    if (p) memcpy(p, "J_z0 = 0", 8);
    expect_error(text2, "singular mass matrix", "not positive definite", NULL, NULL);
    /* Strong product of inertia: J_gamma J_x0 < J_x0z0^2 in effect. */
    snprintf(text3, sizeof text3, "%s", shimmy_config_rg1_text());
    p = strstr(text3, "J_x0z0 = 0");
    CHECK(p != NULL, "J_x0z0 line");
    if (p) memcpy(p, "J_x0z0=90", 9);
    expect_error(text3, "indefinite mass matrix", "not positive definite", NULL, NULL);

    /* A missing section that the caller needs. */
    const char *only_contact = "[contact]\nsemi_axis_a = 0.08\nsemi_axis_b = 0.06\npressure = "
                               "uniform\nf1 = 0.6\nf2 = 0.6\nrolling_h = 0\nnormal_load = 1\n"
                               "regularisation = 0\n";
    CHECK(shimmy_config_load_string(only_contact, "c.ini", SHIMMY_NEED_CONTACT, &cfg, &err) ==
              SHIMMY_OK,
          "contact-only file for a contact-only caller: %s", err.message);
    CHECK(cfg.has_contact && !cfg.has_gear, "contact, no gear");
    expect_error(only_contact, "missing [gear]", "missing section [gear]", NULL, NULL);
    const char *only_gear = strstr(shimmy_config_rg1_text(), "[gear]");
    const char *contact = strstr(shimmy_config_rg1_text(), "[contact]");
    char gear[4096];
    snprintf(gear, sizeof gear, "%.*s", (int)(contact - only_gear), only_gear);
    CHECK(shimmy_config_load_string(gear, "g.ini", 0, &cfg, &err) == SHIMMY_OK &&
              !cfg.has_contact && cfg.has_gear,
          "a gear-only file has no [contact]: %s", err.message);
}

static void test_file_errors(void)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    int rc = shimmy_config_load("/nonexistent/dir/x.ini", ALL, &cfg, &err);
    CHECK(rc == SHIMMY_EIO, "missing file: %d", rc);
    CHECK(strstr(err.message, "/nonexistent/dir/x.ini") != NULL, "names the file: %s", err.message);
    /* A real file round trip: same values as from memory. */
    char path[] = "/tmp/shimmy_test_config_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0, "mkstemp");
    FILE *f = fdopen(fd, "w");
    fputs(shimmy_config_rg1_text(), f);
    fclose(f);
    shimmy_config a, b;
    CHECK(shimmy_config_load(path, ALL, &a, &err) == SHIMMY_OK, "file load: %s", err.message);
    CHECK(shimmy_config_rg1(&b, &err) == SHIMMY_OK, "rg1");
    CHECK(a.gear.kdy == b.gear.kdy && a.contact.spot.f2 == b.contact.spot.f2, "same values");
    CHECK(strcmp(a.source, path) == 0, "source recorded");
    remove(path);
}

static void test_overrides(void)
{
    shimmy_config cfg;
    shimmy_error err = {0};
    shimmy_config_rg1(&cfg, &err);
    CHECK(shimmy_config_set(&cfg, "contact.f1=0.8", &err) == SHIMMY_OK, "set f1: %s", err.message);
    CHECK(cfg.contact.spot.f1 == 0.8, "f1 now 0.8");
    double kdx = cfg.gear.kdx;
    CHECK(shimmy_config_set(&cfg, "gear.c_x=3.4e6", &err) == SHIMMY_OK, "set c_x");
    CHECK_NEAR(cfg.gear.kdx, 2 * kdx, 1e-9 * kdx, "zeta damping follows the stiffness");
    CHECK(shimmy_config_set(&cfg, "gear.k_dx=123", &err) == SHIMMY_OK, "set k_dx");
    CHECK(shimmy_config_set(&cfg, "gear.c_x=8.5e5", &err) == SHIMMY_OK, "set c_x again");
    CHECK(cfg.gear.kdx == 123, "a coefficient stays as given");
    CHECK(shimmy_config_set(&cfg, "gear.alpha_deg=10", &err) == SHIMMY_OK, "set alpha");
    CHECK_NEAR(cfg.gear.alpha, 10 * M_PI / 180, 1e-15, "alpha");

    shimmy_config before = cfg;
    const char *bad[][2] = {
        {"contact.f1=0", "f1"},
        {"contact.f1", "SECTION.KEY=VALUE"},
        {"f1=0.5", "SECTION.KEY=VALUE"},
        {"contakt.f1=0.5", "unknown section"},
        {"contact.fx=0.5", "unknown key 'fx'"},
        {"contact.rolling_h=20", "|h| a <= 1"},
        {"contact.semi_axis_a=1e-5", "expected 0.001 <= b/a <= 1000"},
        {"contact.semi_axis_b=1e-300", "expected 0.001 <= b/a <= 1000"},
        {"contact.semi_axis_a=0.0012", "the table holds 1e-4 f N for 0.05 <= b/a <= 5"},
        {"contact.pressure_exponent=2", "power"},
        {"run.speed=fast", "expected a number"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        int rc = shimmy_config_set(&cfg, bad[i][0], &err);
        CHECK(rc == SHIMMY_ECONFIG, "%s refused (%d)", bad[i][0], rc);
        CHECK(strstr(err.message, bad[i][1]) != NULL, "%s: '%s' in '%s'", bad[i][0], bad[i][1],
              err.message);
        CHECK(strstr(err.message, "override '") != NULL, "names the override: %s", err.message);
        CHECK(strstr(err.message, "--set") == NULL, "speaks of keys, not CLI flags: %s",
              err.message);
    }
    CHECK(memcmp(&before, &cfg, sizeof cfg) == 0, "failed overrides leave the config unchanged");
    CHECK(shimmy_config_set(&cfg, "contact.pressure=power", &err) == SHIMMY_OK, "to power");
    CHECK(shimmy_config_set(&cfg, "contact.pressure_exponent=2", &err) == SHIMMY_OK, "exponent");
    CHECK(cfg.contact.spot.exponent == 2, "p = 2");
    CHECK(shimmy_config_set(&cfg, "contact.pressure=uniform", &err) == SHIMMY_OK, "to uniform");
    CHECK(cfg.contact.spot.exponent == 0, "uniform fixes p = 0");

    /* a batch is checked whole: the order of its overrides does not matter */
    const char *ramp[3] = {"contact.load=ramp", "contact.load_rise_time=0.05",
                           "contact.load_initial=2000"};
    for (int first = 0; first < 3; first++) {
        shimmy_config c2 = cfg;
        const char *order[3] = {ramp[first], ramp[(first + 1) % 3], ramp[(first + 2) % 3]};
        CHECK(shimmy_config_set_all(&c2, order, 3, &err) == SHIMMY_OK, "ramp batch from %s: %s",
              order[0], err.message);
        CHECK(c2.contact.load == SHIMMY_LOAD_RAMP && c2.contact.load_rise_time == 0.05 &&
                  c2.contact.load_initial == 2000,
              "ramp batch applied");
    }
    shimmy_config c3 = cfg;
    const char *power[2] = {"contact.pressure_exponent=1.5", "contact.pressure=power"};
    CHECK(shimmy_config_set_all(&c3, power, 2, &err) == SHIMMY_OK, "exponent before power: %s",
          err.message);
    CHECK(c3.contact.spot.exponent == 1.5, "p = 1.5 kept when the profile follows");
    const char *half[1] = {"contact.load=ramp"};
    shimmy_config c4 = cfg;
    CHECK(shimmy_config_set_all(&c4, half, 1, &err) == SHIMMY_ECONFIG &&
              strstr(err.message, "load_rise_time") != NULL,
          "a ramp without its rise time is refused: %s", err.message);
    CHECK(memcmp(&c4, &cfg, sizeof cfg) == 0, "a refused batch leaves the config unchanged");
}

static void test_tables_and_loads(void)
{
    char text[8192];
    edit_rg1("normal_load",
             "normal_load = 20000\nload = ramp\nload_initial = 2000\nload_rise_time = 0.5",
             text, sizeof text);
    char text2[8192];
    snprintf(text2, sizeof text2, "%s", text);
    char t3[8192];
    /* a(N) table replacing the scalar */
    char *p = strstr(text2, "semi_axis_a = 0.08");
    CHECK(p != NULL, "a line");
    size_t pre = p ? (size_t)(p - text2) : 0;
    snprintf(t3, sizeof t3, "%.*ssemi_axis_a_table = 0:0.04, 1e4:0.08, 2e4:0.10\n%s", (int)pre,
             text2, p ? strchr(p, '\n') + 1 : "");
    shimmy_config cfg;
    shimmy_error err = {0};
    int rc = shimmy_config_load_string(t3, "t.ini", ALL, &cfg, &err);
    CHECK(rc == SHIMMY_OK, "ramp + table: %s", err.message);
    shimmy_spot s;
    shimmy_spot_at(&cfg.contact, 0.0, &s);
    CHECK_NEAR(s.N, 2000, 1e-9, "N(0)");
    CHECK_NEAR(s.a, 0.04 + 0.2 * 0.04, 1e-12, "a(2000 N)");
    shimmy_spot_at(&cfg.contact, 0.25, &s);
    CHECK_NEAR(s.N, 11000, 1e-9, "N(0.25)");
    CHECK_NEAR(s.a, 0.08 + 0.1 * 0.02, 1e-12, "a(11000 N)");
    shimmy_spot_at(&cfg.contact, 3.0, &s);
    CHECK_NEAR(s.N, 20000, 1e-9, "N after the rise");
    CHECK_NEAR(s.a, 0.10, 1e-12, "a at the last node");
    CHECK_NEAR(s.b, 0.06, 0, "b constant");
    /* |h| a is checked against the largest a of the table: 12 * 0.10 > 1 */
    CHECK(shimmy_config_set(&cfg, "contact.rolling_h=11", &err) == SHIMMY_ECONFIG,
          "h against the table's largest a");
    shimmy_table t = {.n = 1, .x = {5}, .y = {7}};
    CHECK(shimmy_table_eval(&t, -1) == 7 && shimmy_table_eval(&t, 99) == 7, "one-node table");
}

/* A table over indented continuation lines (lines hold 198 characters): all 64 pairs, in
 * order; a 65th, an indented line after a scalar and an overlong line are refused. */
static void test_long_tables(void)
{
    char tab[4096], text[16384];
    size_t n = (size_t)snprintf(tab, sizeof tab, "semi_axis_a_table = ");
    for (int i = 0; i < SHIMMY_TABLE_MAX; i++) {
        const char *sep = i == 0 ? "" : i % 8 ? ", " : ",\n    "; /* 8 pairs a line */
        n += (size_t)snprintf(tab + n, sizeof tab - n, "%s%d:%.4f", sep, 1000 * (i + 1),
                              0.05 + 0.0005 * i);
    }
    edit_rg1("semi_axis_a", tab, text, sizeof text);
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_load_string(text, "long.ini", ALL, &cfg, &err) == SHIMMY_OK,
          "table over continuation lines: %s", err.message);
    const shimmy_table *t = &cfg.contact.a_of_N;
    CHECK(t->n == SHIMMY_TABLE_MAX, "%d pairs read", t->n);
    for (int i = 0; i < t->n; i++)
        CHECK(t->x[i] == 1000.0 * (i + 1) && fabs(t->y[i] - (0.05 + 0.0005 * i)) < 1e-15,
              "pair %d: %g:%g", i, t->x[i], t->y[i]);
    /* the next key is read as usual after the table */
    CHECK_NEAR(cfg.contact.spot.b, 0.06, 0, "b after the table");

    snprintf(tab + n, sizeof tab - n, ",\n    99000:0.09");
    edit_rg1("semi_axis_a", tab, text, sizeof text);
    expect_error(text, "65 pairs", "semi_axis_a_table", "at most 64 pairs", NULL);
    edit_rg1("f1", "f1 = 0.6\n    0.7", text, sizeof text);
    expect_error(text, "continuation of a scalar", "'f1' given twice", NULL, NULL);
    char line[400];
    snprintf(line, sizeof line, "semi_axis_a = 0.08 %0*d", 250, 0);
    const int at = edit_rg1("semi_axis_a", line, text, sizeof text);
    char where[32];
    snprintf(where, sizeof where, "case.ini:%d:", at);
    expect_error(text, "overlong line", where, "longer than 198 characters", NULL);
}

/* A line holds 198 characters before its end, LF or CRLF alike, and after a byte order mark:
 * one of 198 is read, one of 199 refused with its line and the limit. */
static void test_line_limit(void)
{
    static char text[16384], file[20000];
    for (int kind = 0; kind < 3; kind++) /* LF, CRLF, a byte order mark and LF */
        for (int len = 198; len <= 199; len++) {
            char line[256];
            int n = snprintf(line, sizeof line, kind == 2 ? "; " : "semi_axis_a = 0.08 ;");
            memset(line + n, 'x', (size_t)(len - n));
            line[len] = '\0';
            int at = 1;
            if (kind == 2)
                snprintf(file, sizeof file, "\xEF\xBB\xBF%s\n%s", line, shimmy_config_rg1_text());
            else
                at = edit_rg1("semi_axis_a", line, text, sizeof text);
            for (size_t i = 0, j = 0; kind < 2 && (i == 0 || text[i - 1]); i++) {
                if (kind == 1 && text[i] == '\n')
                    file[j++] = '\r';
                file[j++] = text[i];
            }
            const char *what = kind == 0 ? "LF" : kind == 1 ? "CRLF" : "byte order mark";
            shimmy_config cfg;
            shimmy_error err = {0};
            int rc = shimmy_config_load_string(file, "case.ini", ALL, &cfg, &err);
            char where[64];
            snprintf(where, sizeof where, "case.ini:%d: line longer than 198 characters", at);
            if (len == 198)
                CHECK(rc == SHIMMY_OK && cfg.contact.spot.a == 0.08, "%s, 198 characters: %s",
                      what, err.message);
            else
                CHECK(rc == SHIMMY_ECONFIG && strstr(err.message, where) &&
                          strstr(err.message, "expected at most 198"),
                      "%s, 199 characters: '%s' in '%s'", what, where, err.message);
        }
}

/* A table's entries are pairs: an empty one (two commas in a row, a comma first or last, on one
 * line or at the end of a table over lines, in a file or an override) is refused with the key
 * and the entry; a comma that ends a line an indented line goes on from is none. */
static void test_table_entries(void)
{
    char text[8192];
    const struct {
        const char *line;
        int last; /* the line named: the table's first (0) or second (1) */
        const char *part;
    } bad[] = {
        {"semi_axis_a_table = 1000:0.05,,2000:0.06", 0, "entry 2 is empty (two commas in a row)"},
        {"semi_axis_a_table = 1000:0.05, ,2000:0.06", 0, "entry 2 is empty (two commas"},
        {"semi_axis_a_table = 1000:0.05, 2000:0.06,", 0, "entry 3 is empty (a comma after the last"},
        {"semi_axis_a_table = ,1000:0.05", 0, "entry 1 is empty (a comma before the first pair)"},
        {"semi_axis_a_table = 1000:0.05,\n    2000:0.06,", 1, "entry 3 is empty (a comma after"},
        {"semi_axis_a_table = 1000:0.05,\n    , 2000:0.06", 1, "entry 2 is empty (two commas"},
        {"semi_axis_a_table = 1000:0.05, 2000", 0, "entry 2 '2000' is no pair x:y"},
        {"semi_axis_a_table = 1000:0.05, 500:0.06", 0, "entry 2: x = 500 is not above"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        const int at = edit_rg1("semi_axis_a", bad[i].line, text, sizeof text);
        char where[64];
        snprintf(where, sizeof where, "case.ini:%d: [contact] semi_axis_a_table", at + bad[i].last);
        expect_error(text, bad[i].line, where, bad[i].part, "expected a table of at most 64");
    }
    const char *good[] = {"semi_axis_a_table = 1000:0.05,\n    2000:0.06",
                          "semi_axis_a_table = 1000:0.05\n    2000:0.06",
                          "semi_axis_a_table = 1000:0.05 , 2000:0.06"};
    for (size_t i = 0; i < sizeof good / sizeof *good; i++) {
        edit_rg1("semi_axis_a", good[i], text, sizeof text);
        shimmy_config cfg;
        shimmy_error err = {0};
        CHECK(shimmy_config_load_string(text, "case.ini", ALL, &cfg, &err) == SHIMMY_OK &&
                  cfg.contact.a_of_N.n == 2 && cfg.contact.a_of_N.y[1] == 0.06,
              "'%s': %s", good[i], err.message);
    }
    /* overrides, and a table of [strut] (the same parser) */
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == SHIMMY_OK, "RG-1: %s", err.message);
    const char *sets[] = {"contact.load_table=0:1000,,1:2000", "contact.load_table=0:1000,1:2000,",
                          "strut.orifice_table=0:1e-4,"};
    const char *parts[] = {"entry 2 is empty", "entry 3 is empty", "entry 2 is empty"};
    for (int i = 0; i < 3; i++) {
        shimmy_config trial = cfg;
        CHECK(shimmy_config_set(&trial, sets[i], &err) == SHIMMY_ECONFIG &&
                  strstr(err.message, sets[i]) && strstr(err.message, parts[i]),
              "override '%s': %s", sets[i], err.message);
    }
}

/* load = table: normal_load optional (the table's largest is the nominal load), refused never
 * silently; the run's N(t) comes from the table. */
static void test_load_table_nominal(void)
{
    char text[8192];
    edit_rg1("normal_load", "load = table\nload_table = 0:0, 0.1:8000, 0.3:12000, 1:9000", text,
             sizeof text);
    shimmy_config cfg;
    shimmy_error err = {0};
    CHECK(shimmy_config_load_string(text, "t.ini", ALL, &cfg, &err) == SHIMMY_OK,
          "load table without normal_load: %s", err.message);
    CHECK(cfg.contact.spot.N == 12000, "nominal load = the table's largest (%g)",
          cfg.contact.spot.N);
    shimmy_spot s;
    shimmy_spot_at(&cfg.contact, 0.2, &s);
    CHECK_NEAR(s.N, 10000, 1e-9, "N(0.2) from the table");
    edit_rg1("normal_load", ";", text, sizeof text);
    expect_error(text, "constant load without normal_load", "normal_load", NULL, NULL);
}

/* The registry: every key of every section by name, with a unit, and values that go round
 * through shimmy_config_get and shimmy_config_set unchanged. */
static void test_registry(void)
{
    shimmy_config cfg, back;
    shimmy_error err = {0};
    CHECK(shimmy_config_rg1(&cfg, &err) == SHIMMY_OK, "rg1");
    int n = shimmy_param_count();
    CHECK(n >= 60, "%d keys", n);
    int reals = 0;
    for (int i = 0; i < n; i++) {
        const shimmy_param *p = shimmy_param_at(i);
        char name[128];
        snprintf(name, sizeof name, "%s.%s", p->section, p->key);
        CHECK(strcmp(name, p->name) == 0, "name %s", p->name);
        CHECK(shimmy_param_find(p->name) == i, "find %s", p->name);
        CHECK(p->unit != NULL && p->description != NULL && p->description[0], "%s described",
              p->name);
        CHECK((p->type == SHIMMY_PARAM_CHOICE) == (p->choices != NULL), "%s choices", p->name);
        char value[4096], assignment[4300];
        CHECK(shimmy_config_get(&cfg, p->name, value, sizeof value, &err) == SHIMMY_OK,
              "get %s: %s", p->name, err.message);
        if (!value[0] || !strcmp(p->section, "tyre") || strstr(p->name, "pressure_exponent") ||
            strstr(p->name, "load_rise_time") || !strcmp(p->section, "landing") ||
            !strcmp(p->section, "strut") || !strcmp(p->section, "tyre_vertical") ||
            !strcmp(p->section, "nosegear") || !strcmp(p->section, "normal_form"))
            continue; /* tables not given, NaN; keys that RG-1's rules leave unused, sections
                         it has not (test_landing.c, test_nosegear_sections) */
        snprintf(assignment, sizeof assignment, "%s=%s", p->name, value);
        back = cfg;
        int rc = shimmy_config_set(&back, assignment, &err);
        CHECK(rc == SHIMMY_OK, "set back %s: %s", assignment, err.message);
        if (rc == SHIMMY_OK && p->type != SHIMMY_PARAM_TABLE) {
            double a, b;
            CHECK(shimmy_config_get_number(&cfg, p->name, &a, &err) == SHIMMY_OK &&
                      shimmy_config_get_number(&back, p->name, &b, &err) == SHIMMY_OK,
                  "numbers of %s", p->name);
            CHECK(a == b || (p->type == SHIMMY_PARAM_DEGREES && fabs(a - b) < 1e-13 * fabs(a)),
                  "%s round trip %.17g -> %.17g", p->name, a, b);
            reals += p->type == SHIMMY_PARAM_REAL;
        }
    }
    CHECK(reals >= 30, "%d real keys went round", reals);
    double v;
    CHECK(shimmy_config_get_number(&cfg, "contact.f1", &v, &err) == SHIMMY_OK && v == 0.6, "f1");
    CHECK(shimmy_config_get_number(&cfg, "gear.alpha_deg", &v, &err) == SHIMMY_OK &&
              fabs(v - 5) < 1e-13,
          "alpha in degrees %.17g", v);
    CHECK(shimmy_config_get_number(&cfg, "contact.f9", &v, &err) == SHIMMY_EINVAL &&
              strstr(err.message, "no key 'f9'"),
          "unknown key: %s", err.message);
    CHECK(shimmy_config_get_number(&cfg, "contact.load_table", &v, &err) == SHIMMY_EINVAL,
          "a table is no number");
    CHECK(!strcmp(shimmy_param_at(shimmy_param_find("gear.c_gamma"))->unit, "N m/rad"), "unit");
    /* numbers set by name: the file's checks, the value to the bit */
    shimmy_config c5 = cfg;
    double f1 = 0.1 + 0.2; /* 0.30000000000000004: the text must carry every bit */
    CHECK(shimmy_config_set_number(&c5, "contact.f1", f1, &err) == SHIMMY_OK &&
              c5.contact.spot.f1 == f1,
          "f1 set to the bit: %s", err.message);
    CHECK(shimmy_config_set_number(&c5, "gear.alpha_deg", 7.5, &err) == SHIMMY_OK &&
              fabs(c5.gear.alpha - 7.5 * M_PI / 180) < 1e-15,
          "degrees by name");
    CHECK(shimmy_config_set_number(&c5, "contact.method", 0, &err) == SHIMMY_OK &&
              c5.contact.method == SHIMMY_FRICTION_EXACT,
          "a choice by its index");
    CHECK(shimmy_config_set_number(&c5, "contact.method", 9, &err) == SHIMMY_ECONFIG,
          "a choice index out of range refused");
    CHECK(shimmy_config_set_number(&c5, "contact.f1", -1, &err) == SHIMMY_ECONFIG &&
              strstr(err.message, "f1"),
          "out of range refused: %s", err.message);
    CHECK(shimmy_config_set_number(&c5, "contact.f1", NAN, &err) == SHIMMY_ECONFIG,
          "NaN refused");
    CHECK(shimmy_config_set_number(&c5, "contact.f1_table", 1, &err) == SHIMMY_EINVAL,
          "a table refused");
    CHECK(shimmy_config_set_number(&c5, "run.speed", 55, &err) == SHIMMY_OK && c5.run.V == 55,
          "speed");
    back = cfg;
    CHECK(shimmy_config_fingerprint(&cfg) == shimmy_config_fingerprint(&back), "same fingerprint");
    CHECK(shimmy_config_set(&back, "contact.f1=0.61", &err) == SHIMMY_OK, "f1 0.61");
    CHECK(shimmy_config_fingerprint(&cfg) != shimmy_config_fingerprint(&back),
          "another fingerprint");
}

/* [nosegear] and [normal_form]: required keys, degrees, the normal form's defaults and rule,
 * and their values' round trip through shimmy_config_get and shimmy_config_set. */
static void test_nosegear_sections(void)
{
    static const char nose[] =
        "[nosegear]\ninertia_z = 100\ninertia_x = 600\ntorsional_stiffness = 3e5\n"
        "torsional_damping = 110\nlateral_stiffness = 3.24e6\nlateral_damping = 100\n"
        "tread_damping = 570\naligning_coefficient = 1\nrelaxation_length = 0.3\n"
        "slip_angle_limit_deg = 10\nstrut_length = 2.5\nradius = 0.362\ncaster = 0.16\n"
        "half_length = 0.1\nrake_deg = 14.7308\nvertical_load = 60000\nspeed = 50\n";
    shimmy_config cfg, back;
    shimmy_error err = {0};
    CHECK(shimmy_config_load_string(nose, "nose.ini", SHIMMY_NEED_NOSEGEAR, &cfg, &err) ==
              SHIMMY_OK, "nose gear: %s", err.message);
    CHECK(cfg.has_nosegear && !cfg.has_gear, "sections");
    CHECK_NEAR(cfg.nosegear.rake, 14.7308 * M_PI / 180, 1e-15, "rake in radians");
    CHECK_NEAR(cfg.nosegear.slip_angle_limit, M_PI / 18, 1e-15, "alpha_g in radians");
    int rounds = 0;
    for (int i = 0; i < shimmy_param_count(); i++) {
        const shimmy_param *p = shimmy_param_at(i);
        char value[4096], assignment[4300];
        if (strcmp(p->section, "nosegear") != 0)
            continue;
        shimmy_config_get(&cfg, p->name, value, sizeof value, &err);
        snprintf(assignment, sizeof assignment, "%s=%s", p->name, value);
        back = cfg;
        CHECK(shimmy_config_set(&back, assignment, &err) == SHIMMY_OK, "%s", err.message);
        double a = NAN, b = NAN;
        shimmy_config_get_number(&cfg, p->name, &a, &err);
        shimmy_config_get_number(&back, p->name, &b, &err);
        CHECK(fabs(a - b) <= 1e-13 * fabs(a), "%s round trip %.17g -> %.17g", p->name, a, b);
        rounds++;
    }
    CHECK(rounds == 17, "%d nose-gear keys", rounds);
    /* a key left out is an error naming it; a negative inertia is refused */
    char text[sizeof nose];
    snprintf(text, sizeof text, "%s", nose);
    char *k = strstr(text, "inertia_x");
    *k = ';';
    CHECK(shimmy_config_load_string(text, "nose.ini", 0, &back, &err) == SHIMMY_ECONFIG &&
              strstr(err.message, "inertia_x"), "missing inertia_x: %s", err.message);
    CHECK(shimmy_config_set(&cfg, "nosegear.inertia_z=-1", &err) == SHIMMY_ECONFIG, "I_z < 0");
    /* the normal form: defaults, and a subcritical cubic needs a bounding quintic */
    CHECK(shimmy_config_load_string("[normal_form]\nmu = 0.1\n", "nf.ini", 0, &cfg, &err) ==
              SHIMMY_OK && cfg.normal_form.omega == 1 && cfg.normal_form.cubic == -1 &&
              cfg.normal_form.quintic == 0, "normal form defaults: %s", err.message);
    CHECK(shimmy_config_load_string("[normal_form]\nmu = 0.1\ncubic = 1\n", "nf.ini", 0, &cfg,
                                    &err) == SHIMMY_ECONFIG && strstr(err.message, "quintic"),
          "subcritical without quintic: %s", err.message);
    CHECK(shimmy_config_load_string("[normal_form]\nomega = 1\n", "nf.ini", 0, &cfg, &err) ==
              SHIMMY_ECONFIG && strstr(err.message, "mu"), "mu required: %s", err.message);
}

int main(void)
{
    test_nosegear_sections();
    test_load_table_nominal();
    test_registry();
    test_long_tables();
    test_line_limit();
    test_table_entries();
    test_rg1_values();
    test_value_errors();
    test_missing_keys();
    test_structure_errors();
    test_file_errors();
    test_overrides();
    test_tables_and_loads();
    return check_report("test_config");
}
