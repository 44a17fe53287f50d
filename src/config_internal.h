/* Internal: the table-driven INI schema. Each section is a list of keys with a type, a place
 * in shimmy_config, a range and a description used in messages. */
#ifndef SHIMMY_CONFIG_INTERNAL_H
#define SHIMMY_CONFIG_INTERNAL_H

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
    const char *what;           /* what the key is, with its unit */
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
    size_t presence; /* offset of its has_* flag in shimmy_config, or (size_t)-1 */
    const cfg_key *keys;
    int nkeys;
    /* Rules across keys after the section is read (required alternatives, defaults). */
    int (*finish)(const cfg_section *sec, shimmy_config *cfg, const cfg_seen *seen,
                  shimmy_error *err);
};

/* Index of `name` among a section's keys, or -1. */
int cfg_key_index(const cfg_section *sec, const char *name);

/* Describe a key's expected value ("a number > 0 (semi-axis along the heading, m)"). */
void cfg_key_expect(const cfg_key *key, char *buf, size_t size);

/* Sections defined elsewhere: [tyre] lives with the stability code. */
extern const cfg_section shimmy_cfg_tyre;

#endif
