/* Configuration: INI files read with inih, every key checked against the schema
 * (config_sections.c, config_tyre.c, config_landing.c); checks across keys. Overrides by name
 * are config_override.c.
 *
 * Messages name the file, the line, the section and key, and what was expected. Physical
 * parameters are required; numerical settings have documented defaults (docs/config.md). */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "config_internal.h"
#include "contact_internal.h"
#include "gear_internal.h"
#include "landing_internal.h"
#include "spot_laws.h"

#define NAN_INIT (0.0 / 0.0)

/* ---------------------------------------------------------------------------------------- */
/* Loading                                                                                  */

typedef struct {
    shimmy_config *cfg;
    shimmy_error *err;
    const char *name;
    int line;
    int failed;
    cfg_seen seen[CFG_NSECTIONS];
    /* reader over text in memory, counting lines (Debian's inih gives the handler no line) */
    const char *cursor;
    int header_line; /* line of the last [section] header */
    /* a table may go on over indented lines (inih's multiline values): its text so far */
    int indented;                /* the line just read starts with a blank */
    const cfg_key *table_key;    /* the key of the last line, if a table */
    const cfg_section *table_sec; /* its section */
    int table_line;              /* the table's last line so far */
    char table_text[4096];
    int unknown_line;            /* header line of an unknown section not yet reported */
    char unknown_name[128];
} load_ctx;

/* An unknown section whose header had no key after it: an error at its header line. */
static int unknown_section_empty(load_ctx *ctx)
{
    if (!ctx->unknown_line || ctx->failed)
        return 0;
    char list[512];
    cfg_section_list(list, sizeof list);
    shimmy_error_set(ctx->err, SHIMMY_ECONFIG, "%s:%d: unknown section [%s]: expected one of %s",
                     ctx->name, ctx->unknown_line, ctx->unknown_name, list);
    ctx->failed = 1;
    return 1;
}

static char *reader(char *str, int num, void *stream)
{
    load_ctx *ctx = stream;
    if (*ctx->cursor == '\0') {
        unknown_section_empty(ctx);
        return NULL;
    }
    int i = 0;
    if (ctx->line == 0 && !strncmp(ctx->cursor, "\xEF\xBB\xBF", 3))
        ctx->cursor += 3; /* a UTF-8 byte order mark: taken here, not from line 1's buffer */
    while (i < num - 1 && ctx->cursor[0] != '\0') {
        char c = *ctx->cursor++;
        if (c == '\r' && *ctx->cursor == '\n')
            continue; /* CRLF as LF: a line holds as many characters with either end */
        str[i++] = c;
        if (c == '\n')
            break;
    }
    str[i] = '\0';
    ctx->line++;
    /* inih would take the rest of a longer line for a new line: refuse it instead. */
    if (i == num - 1 && str[i - 1] != '\n' && (*ctx->cursor != '\0' || str[i - 1] != '\r') &&
        !ctx->failed) {
        shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                         "%s:%d: line longer than %d characters: expected at most %d (a long "
                         "table goes on over indented lines)",
                         ctx->name, ctx->line, num - 2, num - 2);
        ctx->failed = 1;
        return NULL;
    }
    const char *c = str;
    while (*c == ' ' || *c == '\t')
        c++;
    if (*c == '[' && !ctx->failed) {
        ctx->header_line = ctx->line;
        /* a section is there from its header on, keys or not: an empty [contact] is a
         * section without its keys, and a misspelt empty one is no silent no-op */
        const char *end = strchr(c, ']');
        if (end) {
            char name[128];
            snprintf(name, sizeof name, "%.*s", (int)(end - c - 1), c + 1);
            const cfg_section *sec = cfg_find_section(name);
            if (!sec) {
                /* the handler names the first key of it; no key: the header, at the next */
                if (unknown_section_empty(ctx))
                    return NULL;
                snprintf(ctx->unknown_name, sizeof ctx->unknown_name, "%s", name);
                ctx->unknown_line = ctx->line;
            } else if (unknown_section_empty(ctx)) {
                return NULL;
            }
            for (int k = 0; k < CFG_NSECTIONS; k++)
                if (cfg_sections[k] == sec && ctx->seen[k].section_line == 0)
                    ctx->seen[k].section_line = ctx->line;
        }
    }
    ctx->indented = c > str && *c != '\0' && *c != '\n' && *c != '\r' && *c != ';' && *c != '#';
    return str;
}

/* An indented line after a table's line carries more of its pairs (a text too long for the
 * buffer is cut to an empty table, which fails to parse: never a silently shortened one). */
static bool table_continues(load_ctx *ctx, const cfg_key *key, const char *value)
{
    if (!ctx->indented || ctx->table_key != key)
        return false;
    size_t n = strlen(ctx->table_text); /* a line may end with its comma, or not */
    int m = snprintf(ctx->table_text + n, sizeof ctx->table_text - n,
                     n && ctx->table_text[n - 1] == ',' ? " %s" : ", %s", value);
    if (m < 0 || (size_t)m >= sizeof ctx->table_text - n)
        ctx->table_text[0] = '\0';
    ctx->table_line = ctx->line;
    return true;
}

/* Store a value, a table's text so far without the comma it may end with (an indented line
 * may go on with the pairs; table_closed refuses the comma if none does); false with what was
 * expected. */
static bool store_so_far(const cfg_key *key, const char *text, shimmy_config *cfg,
                         char *expect, size_t size)
{
    char cut[sizeof ((load_ctx *)0)->table_text];
    size_t n = strlen(text);
    const char *value = text;
    if (key->type == CFG_TABLE && n > 0 && n < sizeof cut && text[n - 1] == ',') {
        memcpy(cut, text, n - 1);
        cut[n - 1] = '\0';
        value = cut;
    }
    if (cfg_store_value(key, value, cfg))
        return true;
    cfg_value_expect(key, text, expect, size);
    return false;
}

/* The table of the last key is complete (another key follows, or the file ends): a comma after
 * its last pair that no indented line went on from is an empty entry. */
static int table_closed(load_ctx *ctx)
{
    size_t n = ctx->table_key ? strlen(ctx->table_text) : 0;
    if (ctx->failed || n == 0 || ctx->table_text[n - 1] != ',')
        return ctx->failed;
    char expect[800];
    cfg_value_expect(ctx->table_key, ctx->table_text, expect, sizeof expect);
    shimmy_error_set(ctx->err, SHIMMY_ECONFIG, "%s:%d: [%s] %s = '%.300s': %s", ctx->name,
                     ctx->table_line, ctx->table_sec->name, ctx->table_key->name,
                     ctx->table_text, expect);
    ctx->failed = 1;
    return 1;
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    load_ctx *ctx = user;
    if (ctx->failed)
        return 1;
    char list[512], expect[800];
    const cfg_section *sec = cfg_find_section(section);
    if (!sec) {
        cfg_section_list(list, sizeof list);
        shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                         "%s:%d: unknown section [%s]: expected one of %s", ctx->name, ctx->line,
                         section, list);
        ctx->failed = 1;
        return 1;
    }
    int s = 0;
    while (cfg_sections[s] != sec)
        s++;
    cfg_seen *seen = &ctx->seen[s];
    if (seen->section_line == 0)
        seen->section_line = ctx->header_line ? ctx->header_line : ctx->line;
    int k = cfg_key_index(sec, name);
    if (k < 0) {
        cfg_key_list(sec, list, sizeof list);
        shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                         "%s:%d: [%s] unknown key '%s': expected one of %s", ctx->name, ctx->line,
                         section, name, list);
        ctx->failed = 1;
        return 1;
    }
    const cfg_key *key = &sec->keys[k];
    if (seen->line[k] && table_continues(ctx, key, value)) {
        if (ctx->table_text[0] == '\0') {
            shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                             "%s:%d: [%s] %s (from line %d on): longer than %zu characters: "
                             "expected at most %d pairs in shorter numbers",
                             ctx->name, ctx->line, section, name, seen->line[k],
                             sizeof ctx->table_text - 1, SHIMMY_TABLE_MAX);
            ctx->failed = 1;
        } else if (!store_so_far(key, ctx->table_text, ctx->cfg, expect, sizeof expect)) {
            shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                             "%s:%d: [%s] %s (from line %d on) = '%.300s': %s", ctx->name,
                             ctx->line, section, name, seen->line[k], ctx->table_text, expect);
            ctx->failed = 1;
        }
        return 1;
    }
    if (seen->line[k]) {
        shimmy_error_set(ctx->err, SHIMMY_ECONFIG,
                         "%s:%d: [%s] key '%s' given twice (first at line %d): expected it once",
                         ctx->name, ctx->line, section, name, seen->line[k]);
        ctx->failed = 1;
        return 1;
    }
    if (table_closed(ctx))
        return 1;
    seen->line[k] = ctx->line;
    ctx->table_key = key->type == CFG_TABLE ? key : NULL;
    ctx->table_sec = sec;
    ctx->table_line = ctx->line;
    if (ctx->table_key)
        snprintf(ctx->table_text, sizeof ctx->table_text, "%s", value);
    if (!store_so_far(key, value, ctx->cfg, expect, sizeof expect)) {
        shimmy_error_set(ctx->err, SHIMMY_ECONFIG, "%s:%d: [%s] %s = '%s': %s", ctx->name,
                         ctx->line, section, name, value, expect);
        ctx->failed = 1;
    }
    return 1;
}

static void config_clear(shimmy_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->gear.zeta_x = cfg->gear.zeta_y = cfg->gear.zeta_g = NAN_INIT;
}

int shimmy_config_load_string(const char *text, const char *name, int need, shimmy_config *cfg,
                              shimmy_error *err)
{
    load_ctx *ctx = calloc(1, sizeof *ctx);
    if (!ctx)
        return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
    config_clear(cfg);
    snprintf(cfg->source, sizeof cfg->source, "%s", name);
    ctx->cfg = cfg;
    ctx->err = err;
    ctx->name = name;
    ctx->cursor = text;
    for (int s = 0; s < CFG_NSECTIONS; s++)
        ctx->seen[s].file = name;
    int rc = ini_parse_stream(reader, ctx, handler, ctx);
    if (rc == 0)
        table_closed(ctx); /* the file's last key */
    int status = SHIMMY_OK;
    if (ctx->failed) {
        status = SHIMMY_ECONFIG;
    } else if (rc > 0) {
        status = shimmy_error_set(err, SHIMMY_ECONFIG,
                                  "%s:%d: cannot parse this line: expected '[section]' or "
                                  "'key = value'",
                                  name, rc);
    } else if (rc < 0) {
        status = shimmy_error_set(err, SHIMMY_ENOMEM, "%s: inih could not allocate", name);
    }
    for (int s = 0; s < CFG_NSECTIONS && status == SHIMMY_OK; s++) {
        const cfg_section *sec = cfg_sections[s];
        const cfg_seen *seen = &ctx->seen[s];
        bool present = seen->section_line > 0;
        *(int *)((char *)cfg + sec->presence) = present;
        if (!present && !(need & sec->bit))
            continue;
        if (!present) {
            status = shimmy_error_set(err, SHIMMY_ECONFIG, "%s: missing section [%s]", name,
                                      sec->name);
            break;
        }
        for (int k = 0; k < sec->nkeys; k++)
            if ((sec->keys[k].flags & CFG_REQUIRED) && !seen->line[k]) {
                status = cfg_missing(sec, seen, sec->keys[k].name, "", err);
                break;
            }
        if (status == SHIMMY_OK && sec->finish)
            status = sec->finish(sec, cfg, seen, err);
    }
    free(ctx);
    if (status == SHIMMY_OK && isnan(cfg->contact.spot.N)) /* load = landing, no normal_load */
        cfg->contact.spot.N =
            cfg->has_landing && cfg->has_gear
                ? (shimmy_landing_sprung_mass(cfg) + cfg->gear.m) * LANDING_G
                : 0.0;
    if (status == SHIMMY_OK) {
        gear_resolve_damping(&cfg->gear);
        status = shimmy_config_check(cfg, need, err);
    }
    return status;
}

int shimmy_config_load(const char *path, int need, shimmy_config *cfg, shimmy_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot open: %s", path, strerror(errno));
    char *text = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            if (cap > (64u << 20)) {
                free(text);
                fclose(f);
                return shimmy_error_set(err, SHIMMY_ECONFIG,
                                        "%s: larger than 64 MiB: expected a configuration file",
                                        path);
            }
            char *grown = realloc(text, cap);
            if (!grown) {
                free(text);
                fclose(f);
                return shimmy_error_set(err, SHIMMY_ENOMEM, "out of memory");
            }
            text = grown;
        }
        size_t got = fread(text + len, 1, cap - len - 1, f);
        len += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f), e = errno;
    fclose(f);
    if (bad) {
        free(text);
        return shimmy_error_set(err, SHIMMY_EIO, "%s: cannot read: %s", path, strerror(e));
    }
    text[len] = '\0';
    if (memchr(text, '\0', len)) {
        free(text);
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: contains a NUL byte: expected a text INI file", path);
    }
    int rc = shimmy_config_load_string(text, path, need, cfg, err);
    free(text);
    return rc;
}

int shimmy_config_rg1(shimmy_config *cfg, shimmy_error *err)
{
    return shimmy_config_load_string(shimmy_config_rg1_text(), "RG-1 (examples/rg1.ini)",
                                     SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN |
                                         SHIMMY_NEED_TYRE,
                                     cfg, err);
}

/* ---------------------------------------------------------------------------------------- */
/* Cross-key checks                                                                         */

/* load = landing and the three landing sections go together; their rules across sections. */
static int landing_check(const shimmy_config *cfg, shimmy_error *err)
{
    const char *f = cfg->source;
    int landing = cfg->contact.load == SHIMMY_LOAD_LANDING && cfg->has_contact;
    const char *names[3] = {"landing", "strut", "tyre_vertical"};
    int has[3] = {cfg->has_landing, cfg->has_strut, cfg->has_tyre_vertical};
    for (int i = 0; i < 3; i++) {
        if (landing && !has[i])
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "%s: missing section [%s]: [contact] load = landing needs "
                                    "[landing], [strut] and [tyre_vertical]",
                                    f, names[i]);
        if (!landing && has[i])
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "%s: section [%s] is given but [contact] load is not "
                                    "'landing': expected load = landing with it, or no [%s]",
                                    f, names[i], names[i]);
    }
    if (!landing)
        return SHIMMY_OK;
    if (!cfg->has_gear)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: missing section [gear]: load = landing takes the unsprung "
                                "mass from [gear] mass",
                                f);
    const shimmy_strut *s = &cfg->strut;
    if (!(s->air_volume > s->air_area * s->stroke_max))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: [strut] air_volume = %g m^3: expected more than air_area * "
                                "stroke_max = %g m^3 (air left at full stroke)",
                                f, s->air_volume, s->air_area * s->stroke_max);
    for (int i = 0; i < s->orifice_table.n; i++)
        if (s->orifice_table.x[i] < 0)
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "%s: [strut] orifice_table stroke %g: expected s >= 0", f,
                                    s->orifice_table.x[i]);
    if (!(s->air_pressure > s->atmospheric_pressure))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: [strut] air_pressure = %g Pa: expected more than "
                                "atmospheric_pressure = %g Pa (absolute pressures)",
                                f, s->air_pressure, s->atmospheric_pressure);
    return SHIMMY_OK;
}

/* b/a over the run's loads within what the spot and the chosen law take. */
static int contact_aspect_check(const shimmy_config *cfg, shimmy_error *err)
{
    const shimmy_contact_config *c = &cfg->contact;
    double lo, hi;
    spot_aspect_range(c, 0, &lo, &hi);
    if (!(lo >= 1.0 / CONTACT_ASPECT_LIMIT && hi <= CONTACT_ASPECT_LIMIT))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: [contact] semi_axis_b / semi_axis_a from %g to %g: expected "
                                "%g <= b/a <= %g (a spot more elongated is a line contact)",
                                cfg->source, lo, hi, 1.0 / CONTACT_ASPECT_LIMIT,
                                CONTACT_ASPECT_LIMIT);
    double mlo, mhi;
    const char *why = contact_method_aspects(c->method, &mlo, &mhi);
    if (why && !(lo >= mlo && hi <= mhi))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "%s: [contact] method = %s with b/a from %g to %g: %s for %g <= "
                                "b/a <= %g only: expected b/a there, or method = exact",
                                cfg->source, shimmy_friction_method_name(c->method), lo, hi, why,
                                mlo, mhi);
    return SHIMMY_OK;
}

int shimmy_config_check(const shimmy_config *cfg, int need, shimmy_error *err)
{
    const char *f = cfg->source;
    const shimmy_contact_config *c = &cfg->contact;
    if (need & SHIMMY_NEED_CONTACT) {
        double am = spot_a_max(c);
        if (fabs(c->spot.h) * am > 1)
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "%s: [contact] rolling_h = %g with semi-axis a up to %g m "
                                    "gives |h| a = %g: expected |h| a <= 1 (pressure >= 0)",
                                    f, c->spot.h, am, fabs(c->spot.h) * am);
        int rc = contact_aspect_check(cfg, err);
        if (rc)
            return rc;
        if (c->load == SHIMMY_LOAD_TABLE)
            for (int i = 0; i < c->load_table.n; i++)
                if (c->load_table.x[i] < 0)
                    return shimmy_error_set(err, SHIMMY_ECONFIG,
                                            "%s: [contact] load_table time %g: expected t >= 0", f,
                                            c->load_table.x[i]);
        const shimmy_table *tabs[4] = {&c->a_of_N, &c->b_of_N, &c->f1_of_N, &c->f2_of_N};
        static const char *const names[4] = {"semi_axis_a_table", "semi_axis_b_table", "f1_table",
                                             "f2_table"};
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < tabs[j]->n; i++)
                if (tabs[j]->x[i] < 0)
                    return shimmy_error_set(err, SHIMMY_ECONFIG,
                                            "%s: [contact] %s load %g: expected N >= 0", f,
                                            names[j], tabs[j]->x[i]);
    }
    int rc = landing_check(cfg, err);
    if (rc)
        return rc;
    if ((need & SHIMMY_NEED_GEAR) && cfg->has_gear) {
        gear_model g;
        shimmy_error inner;
        if (gear_model_init(&g, &cfg->gear, &inner) != SHIMMY_OK)
            return shimmy_error_set(err, SHIMMY_ECONFIG, "%s: %s", f, inner.message);
    }
    return SHIMMY_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* The schema as documentation (docs/config.md is this output; a test keeps them equal).    */

/* A table cell: '|' escaped, or it would end the cell. */
static void markdown_cell(FILE *out, const char *text)
{
    for (; *text; text++) {
        if (*text == '|')
            fputc('\\', out);
        fputc(*text, out);
    }
}

void shimmy_config_describe(FILE *out)
{
    for (int s = 0; s < CFG_NSECTIONS; s++) {
        const cfg_section *sec = cfg_sections[s];
        fprintf(out, "### [%s]\n\n| key | expects | unit | required |\n|---|---|---|---|\n",
                sec->name);
        for (int k = 0; k < sec->nkeys; k++) {
            const cfg_key *key = &sec->keys[k];
            char expect[512];
            cfg_key_expect(key, expect, sizeof expect);
            fprintf(out, "| `%s` | ", key->name);
            markdown_cell(out, expect);
            fprintf(out, " | %s | %s |\n", key->unit[0] ? key->unit : "-",
                    (key->flags & CFG_REQUIRED) ? "yes" : "no (see the rules above)");
        }
        fputc('\n', out);
    }
}
