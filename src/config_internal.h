/* Internal: the table-driven INI schema. Each section is a list of keys with a type, a place
 * in shimmy_config, a range and a description used in messages. */
#ifndef SHIMMY_CONFIG_INTERNAL_H
#define SHIMMY_CONFIG_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>

#include "shimmy.h"

typedef enum {
    CFG_DOUBLE, /* a finite number in [lo, hi] (bounds open with the flags) */
    CFG_DEGREES, /* a number of degrees, stored in radians */
    CFG_INT,    /* a whole number in [lo, hi] */
    CFG_ENUM,   /* one of `choices`, stored as its index (int) */
    CFG_TABLE   /* pairs "x:y, x:y, ..." with x strictly increasing (shimmy_table) */
} cfg_type;

enum {
    CFG_REQUIRED = 1, /* must be given (else: unless a section rule says otherwise) */
    CFG_LO_OPEN = 2,  /* value > lo rather than >= lo */
    CFG_HI_OPEN = 4   /* value < hi rather than <= hi */
};

typedef struct {
    const char *name;
    cfg_type type;
    size_t offset; /* in shimmy_config */
    double lo, hi;
    unsigned flags;
    const char *const *choices; /* CFG_ENUM: NULL-terminated names */
    const char *what;           /* what the key is, with its unit (messages, docs/config.md) */
    const char *unit;           /* the unit alone, as files write the value ("" for none) */
} cfg_key;

/* Where each key of a section was given: line number, 0 if absent. */
typedef struct {
    const char *file;
    int line[64];
    int section_line;
} cfg_seen;

typedef struct cfg_section cfg_section;

struct cfg_section {
    const char *name;
    int bit;         /* SHIMMY_NEED_* */
    size_t presence; /* offset of its has_* flag in shimmy_config */
    const cfg_key *keys;
    int nkeys;
    /* Rules across keys after the section is read (required alternatives, defaults). */
    int (*finish)(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                  shimmy_error *err);
};

/* ---- config_schema.c: keys and rules (the leaf every section file uses) ---- */

/* Index of `name` among a section's keys, or -1. */
int cfg_key_index(const cfg_section *sec, const char *name);

/* Describe a key's expected value ("a number > 0 (semi-axis along the heading, m)"). */
void cfg_key_expect(const cfg_key *key, char *buf, size_t size);

/* A finite value within the key's range. */
bool cfg_in_range(const cfg_key *key, double v);

/* A whole string as a number (blanks after it allowed); false if it is none. */
bool cfg_parse_number(const char *s, double *out);

/* Parse `value` into the key's place in cfg; false if it is not what the key expects. */
bool cfg_store_value(const cfg_key *key, const char *value, shimmy_config *cfg);

/* After cfg_store_value refused `value`: "expected ..." as cfg_key_expect gives it, for a table
 * preceded by its first bad entry ("entry 3 is empty (two commas in a row): expected ..."). */
void cfg_value_expect(const cfg_key *key, const char *value, char *buf, size_t size);

/* Write the key's value in cfg as a file would give it ("" for a table not given, NaN). */
void cfg_format_value(const cfg_key *key, const shimmy_config *cfg, char *buf, size_t size);

/* Rules of a section's finish: a required key missing, two alternatives both given, a key
 * given that is not used, whether a key was given, exactly one of a scalar and its table. */
int cfg_missing(const cfg_section *sec, const cfg_seen *seen, const char *key, const char *why,
                shimmy_error *err);
int cfg_conflict(const cfg_section *sec, const cfg_seen *seen, const char *k1, const char *k2,
                 shimmy_error *err);
int cfg_unused(const cfg_section *sec, const cfg_seen *seen, const char *key, const char *why,
               shimmy_error *err);
bool cfg_given(const cfg_section *sec, const cfg_seen *seen, const char *key);
int cfg_scalar_or_table(const cfg_section *sec, const cfg_seen *seen, const char *scalar,
                        const char *table, shimmy_error *err);
/* A double key left out takes its documented default (docs/config.md). */
void cfg_default(const cfg_section *sec, const cfg_seen *seen, const char *key, double *place,
                 double value);
/* Exactly one of two alternatives given (why: the missing message's note on k1). */
int cfg_exactly_one(const cfg_section *sec, const cfg_seen *seen, const char *k1, const char *k2,
                    const char *why, shimmy_error *err);

/* ---- the sections (config_sections.c, config_tyre.c, config_landing.c, config_nosegear.c) ---- */

extern const cfg_section shimmy_cfg_contact, shimmy_cfg_gear, shimmy_cfg_run, shimmy_cfg_tyre;
extern const cfg_section shimmy_cfg_landing, shimmy_cfg_strut, shimmy_cfg_tyre_vertical;
extern const cfg_section shimmy_cfg_nosegear, shimmy_cfg_normal_form;

/* ---- config_registry.c: every section and key by name ---- */

enum { CFG_NSECTIONS = 9 };

/* The sections in file order. */
extern const cfg_section *const cfg_sections[CFG_NSECTIONS];

/* A section by name, or NULL. */
const cfg_section *cfg_find_section(const char *name);

/* The error for a name that is no "section.key" of the schema. */
int cfg_unknown_param(const char *name, shimmy_error *err);

/* "[contact], [gear], ..." and "semi_axis_a, semi_axis_b, ..." for messages. */
void cfg_section_list(char *buf, size_t size);
void cfg_key_list(const cfg_section *sec, char *buf, size_t size);

/* [tyre_vertical] force_table's rules (at least two pairs from 0:0, the force rising);
 * where names it in the message (config_landing.c). */
int cfg_force_table_rules(const shimmy_table *f, const char *where, shimmy_error *err);

#endif
