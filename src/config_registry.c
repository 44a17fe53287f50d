/* The parameter registry: every configuration key by its name "section.key", with its type,
 * unit, range and description, readable from and writable to a configuration. The CLI's
 * `shimmy keys`, summary.json's effective configuration and the bindings all read this. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "config_internal.h"
#include "hash.h"

const cfg_section *const cfg_sections[CFG_NSECTIONS] = {
    &shimmy_cfg_contact, &shimmy_cfg_gear,  &shimmy_cfg_run,          &shimmy_cfg_tyre,
    &shimmy_cfg_landing, &shimmy_cfg_strut, &shimmy_cfg_tyre_vertical, &shimmy_cfg_nosegear,
    &shimmy_cfg_normal_form};

const cfg_section *cfg_find_section(const char *name)
{
    for (int i = 0; i < CFG_NSECTIONS; i++)
        if (strcmp(cfg_sections[i]->name, name) == 0)
            return cfg_sections[i];
    return NULL;
}

void cfg_section_list(char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < CFG_NSECTIONS && n < size; i++)
        n += (size_t)snprintf(buf + n, size - n, "%s[%s]", i ? ", " : "", cfg_sections[i]->name);
}

void cfg_key_list(const cfg_section *sec, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < sec->nkeys && n < size; i++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", i ? ", " : "", sec->keys[i].name);
}

/* ---- the public view of the schema, built once ---- */

enum { PARAM_MAX = 160 };

static struct {
    shimmy_param param[PARAM_MAX];
    const cfg_key *key[PARAM_MAX];
    char name[PARAM_MAX][64];
    int n;
} registry;
static pthread_once_t registry_once = PTHREAD_ONCE_INIT;

static void registry_build(void)
{
    static const shimmy_param_type types[] = {
        [CFG_DOUBLE] = SHIMMY_PARAM_REAL, [CFG_DEGREES] = SHIMMY_PARAM_DEGREES,
        [CFG_INT] = SHIMMY_PARAM_INTEGER, [CFG_ENUM] = SHIMMY_PARAM_CHOICE,
        [CFG_TABLE] = SHIMMY_PARAM_TABLE};
    for (int s = 0; s < CFG_NSECTIONS; s++)
        for (int k = 0; k < cfg_sections[s]->nkeys && registry.n < PARAM_MAX; k++) {
            const cfg_key *key = &cfg_sections[s]->keys[k];
            int i = registry.n++;
            shimmy_param *p = &registry.param[i];
            snprintf(registry.name[i], sizeof registry.name[i], "%s.%s", cfg_sections[s]->name,
                     key->name);
            registry.key[i] = key;
            p->name = registry.name[i];
            p->section = cfg_sections[s]->name;
            p->key = key->name;
            p->type = types[key->type];
            p->unit = key->unit;
            p->description = key->what;
            p->min = key->lo;
            p->max = key->hi;
            p->min_excluded = (key->flags & CFG_LO_OPEN) != 0;
            p->max_excluded = (key->flags & CFG_HI_OPEN) != 0;
            p->required = (key->flags & CFG_REQUIRED) != 0;
            p->choices = key->choices;
        }
}

int shimmy_param_count(void)
{
    pthread_once(&registry_once, registry_build);
    return registry.n;
}

const shimmy_param *shimmy_param_at(int index)
{
    pthread_once(&registry_once, registry_build);
    return index >= 0 && index < registry.n ? &registry.param[index] : NULL;
}

int shimmy_param_find(const char *name)
{
    pthread_once(&registry_once, registry_build);
    for (int i = 0; i < registry.n; i++)
        if (strcmp(registry.name[i], name) == 0)
            return i;
    return -1;
}

int cfg_unknown_param(const char *name, shimmy_error *err)
{
    char list[512];
    const char *dot = strchr(name, '.');
    char section[64];
    snprintf(section, sizeof section, "%.*s", dot ? (int)(dot - name) : 0, name);
    const cfg_section *sec = dot ? cfg_find_section(section) : NULL;
    if (!sec) {
        cfg_section_list(list, sizeof list);
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "parameter '%s': expected SECTION.KEY with a section of %s", name,
                                list);
    }
    cfg_key_list(sec, list, sizeof list);
    return shimmy_error_set(err, SHIMMY_EINVAL, "parameter '%s': [%s] has no key '%s': expected "
                            "one of %s", name, section, dot + 1, list);
}

int shimmy_config_get(const shimmy_config *cfg, const char *name, char *buf, size_t size,
                      shimmy_error *err)
{
    int i = shimmy_param_find(name);
    if (i < 0)
        return cfg_unknown_param(name, err);
    if (!buf || size == 0)
        return shimmy_error_set(err, SHIMMY_EINVAL, "parameter '%s': no buffer", name);
    cfg_format_value(registry.key[i], cfg, buf, size);
    return SHIMMY_OK;
}

int shimmy_config_get_number(const shimmy_config *cfg, const char *name, double *value,
                             shimmy_error *err)
{
    int i = shimmy_param_find(name);
    if (i < 0)
        return cfg_unknown_param(name, err);
    const cfg_key *key = registry.key[i];
    const char *base = (const char *)cfg + key->offset;
    switch (key->type) {
    case CFG_DOUBLE:
        *value = *(const double *)base;
        return SHIMMY_OK;
    case CFG_DEGREES:
        *value = *(const double *)base * (180.0 / M_PI);
        return SHIMMY_OK;
    case CFG_INT:
    case CFG_ENUM:
        *value = *(const int *)base;
        return SHIMMY_OK;
    case CFG_TABLE:
    default:
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "parameter '%s' is a table: expected shimmy_config_get", name);
    }
}

/* FNV-1a over "name=value\n" of every key: the same for equal configurations, whatever
 * the padding bytes of the struct hold. */
unsigned long long shimmy_config_fingerprint(const shimmy_config *cfg)
{
    uint64_t h = HASH_FNV64_BASIS;
    char value[4096];
    for (int i = 0; i < shimmy_param_count(); i++) {
        cfg_format_value(registry.key[i], cfg, value, sizeof value);
        h = hash_fnv1a64(registry.name[i], strlen(registry.name[i]), h);
        h = hash_fnv1a64("=", 1, h);
        h = hash_fnv1a64(value, strlen(value), h);
        h = hash_fnv1a64("\n", 1, h);
    }
    return h;
}
