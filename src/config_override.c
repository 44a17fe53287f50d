/* Overrides of a configuration by name ("section.key=value"): the same checks as a file's
 * keys, a batch applied whole and then checked, so that the order of its assignments does not
 * matter (split from config.c, the loader). */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "config_internal.h"
#include "format_internal.h"
#include "gear_internal.h"

#define NAN_INIT (0.0 / 0.0)

/* What an override batch changed, for the rules checked after the whole batch. */
typedef struct {
    bool exponent; /* pressure_exponent was set */
    bool stick;    /* contact.stick was set */
    bool force_table; /* tyre_vertical.force_table was set */
} override_notes;

/* Split "section.key=value" in buf; NULL key on a malformed assignment. */
static void split_assignment(char *buf, const char **section, const char **key, char **value)
{
    char *eq = strchr(buf, '='), *dot = strchr(buf, '.');
    *key = NULL;
    if (!eq || !dot || dot > eq)
        return;
    *eq = '\0';
    *dot = '\0';
    *section = buf;
    *key = dot + 1;
    *value = eq + 1;
    while (**value == ' ')
        (*value)++;
}

/* Keep the alternatives of a quantity consistent: the key set last wins. */
static void override_alternatives(shimmy_config *cfg, const char *section, const char *key,
                                  override_notes *notes)
{
    shimmy_gear *g = &cfg->gear;
    shimmy_contact_config *c = &cfg->contact;
    if (!strcmp(section, "gear")) {
        if (!strcmp(key, "k_dx")) g->zeta_x = NAN_INIT;
        if (!strcmp(key, "k_dy")) g->zeta_y = NAN_INIT;
        if (!strcmp(key, "k_dgamma")) g->zeta_g = NAN_INIT;
    } else if (!strcmp(section, "strut")) {
        if (!strcmp(key, "orifice_area")) cfg->strut.orifice_table.n = 0;
        if (!strcmp(key, "orifice_table")) cfg->strut.orifice_area = NAN_INIT;
    } else if (!strcmp(section, "tyre_vertical")) {
        if (!strcmp(key, "stiffness")) cfg->tyre_vertical.force_table.n = 0;
        if (!strcmp(key, "force_table")) {
            cfg->tyre_vertical.stiffness = NAN_INIT;
            notes->force_table = true;
        }
        if (!strcmp(key, "damping")) cfg->tyre_vertical.damping_ratio = NAN_INIT;
    } else if (!strcmp(section, "contact")) {
        if (!strcmp(key, "semi_axis_a")) c->a_of_N.n = 0;
        if (!strcmp(key, "semi_axis_b")) c->b_of_N.n = 0;
        if (!strcmp(key, "f1")) c->f1_of_N.n = 0;
        if (!strcmp(key, "f2")) c->f2_of_N.n = 0;
        if (!strcmp(key, "pressure") && c->spot.pressure != SHIMMY_PRESSURE_POWER && !notes->exponent)
            c->spot.exponent = c->spot.pressure == SHIMMY_PRESSURE_HERTZ ? 0.5 : 0.0;
        if (!strcmp(key, "pressure_exponent"))
            notes->exponent = true;
        if (!strcmp(key, "stick"))
            notes->stick = true;
    }
}

/* Apply one assignment to cfg (value checks only). */
static int override_one(shimmy_config *cfg, const char *assignment, override_notes *notes,
                        shimmy_error *err)
{
    char buf[4200];
    size_t len = strlen(assignment);
    if (len >= sizeof buf)
        return shimmy_error_set(err, SHIMMY_ECONFIG, "override '%.60s...': too long", assignment);
    memcpy(buf, assignment, len + 1);
    const char *section = NULL, *key = NULL;
    char *value = NULL;
    split_assignment(buf, &section, &key, &value);
    if (!key)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "override '%s': expected SECTION.KEY=VALUE (for example "
                                "contact.f1=0.8)",
                                assignment);
    char list[512];
    const cfg_section *sec = cfg_find_section(section);
    if (!sec) {
        cfg_section_list(list, sizeof list);
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "override '%s': unknown section [%s]: expected one of %s",
                                assignment, section, list);
    }
    int k = cfg_key_index(sec, key);
    if (k < 0) {
        cfg_key_list(sec, list, sizeof list);
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "override '%s': [%s] unknown key '%s': expected one of %s",
                                assignment, section, key, list);
    }
    if (!cfg_store_value(&sec->keys[k], value, cfg)) {
        char expect[800];
        cfg_value_expect(&sec->keys[k], value, expect, sizeof expect);
        return shimmy_error_set(err, SHIMMY_ECONFIG, "override '%s': [%s] %s = '%s': %s",
                                assignment, section, key, value, expect);
    }
    override_alternatives(cfg, section, key, notes);
    return SHIMMY_OK;
}

/* Rules of the finished batch that a file's section rules would have caught. */
static int override_rules(const shimmy_config *cfg, const override_notes *notes,
                          shimmy_error *err)
{
    const shimmy_contact_config *c = &cfg->contact;
    if (notes->exponent && c->spot.pressure != SHIMMY_PRESSURE_POWER)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "contact.pressure_exponent is set but pressure is not 'power': "
                                "expected contact.pressure=power with it");
    /* a load kind needs its own keys: never run on a silent zero rise time or table */
    if (c->load == SHIMMY_LOAD_RAMP && !(c->load_rise_time > 0))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "contact.load = ramp has no load_rise_time: expected "
                                "contact.load_rise_time and contact.load_initial with it");
    if (c->load == SHIMMY_LOAD_TABLE && c->load_table.n == 0)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "contact.load = table has no load_table: expected "
                                "contact.load_table with it");
    /* the regularised law needs its delta: a file without one was written for setvalued */
    if (notes->stick && c->stick == SHIMMY_STICK_REGULARISED && !(c->spot.delta > 0))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "contact.stick = regularised has no regularisation (delta = 0): "
                                "expected contact.regularisation > 0 with it");
    if (c->stick == SHIMMY_STICK_SETVALUED && c->method == SHIMMY_FRICTION_PADE)
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "contact.stick = setvalued with method = pade: the Pade law's map "
                                "of slip directions is not one to one (docs/contact.md section "
                                "8), so its limit surface has no gauge: expected method = exact, "
                                "table or ellipsoid");
    /* the file's [tyre_vertical] rules, for a table set here */
    if (notes->force_table) {
        int rc = cfg_force_table_rules(&cfg->tyre_vertical.force_table,
                                       "tyre_vertical.force_table", err);
        if (rc)
            return rc;
    }
    if (cfg->has_landing && cfg->landing.weight == SHIMMY_WEIGHT_TAKEOFF &&
        isnan(cfg->landing.takeoff_mass))
        return shimmy_error_set(err, SHIMMY_ECONFIG,
                                "landing.weight = takeoff has no takeoff_mass: expected "
                                "landing.takeoff_mass with it");
    return SHIMMY_OK;
}

int shimmy_config_set_all(shimmy_config *cfg, const char *const *assignments, int n,
                          shimmy_error *err)
{
    shimmy_config trial = *cfg;
    override_notes notes = {false};
    for (int i = 0; i < n; i++) {
        int rc = override_one(&trial, assignments[i], &notes, err);
        if (rc)
            return rc;
    }
    int rc = override_rules(&trial, &notes, err);
    int need = SHIMMY_NEED_CONTACT | (trial.has_gear ? SHIMMY_NEED_GEAR : 0) |
               (trial.has_run ? SHIMMY_NEED_RUN : 0) | (trial.has_tyre ? SHIMMY_NEED_TYRE : 0);
    gear_resolve_damping(&trial.gear); /* a fraction of critical follows stiffness and inertia */
    if (!rc)
        rc = shimmy_config_check(&trial, need, err);
    if (rc != SHIMMY_OK) {
        char inner[SHIMMY_MESSAGE_MAX];
        snprintf(inner, sizeof inner, "%s", err ? err->message : "");
        if (n == 1)
            return shimmy_error_set(err, rc, "override '%s': %s", assignments[0], inner);
        return shimmy_error_set(err, rc, "after the overrides: %s", inner);
    }
    *cfg = trial;
    return SHIMMY_OK;
}

int shimmy_config_set(shimmy_config *cfg, const char *assignment, shimmy_error *err)
{
    return shimmy_config_set_all(cfg, &assignment, 1, err);
}

int shimmy_config_set_number(shimmy_config *cfg, const char *name, double value,
                             shimmy_error *err)
{
    int i = shimmy_param_find(name);
    if (i < 0)
        return cfg_unknown_param(name, err);
    const shimmy_param *p = shimmy_param_at(i);
    char assignment[160], text[FMT_DOUBLE_MAX];
    if (p->type == SHIMMY_PARAM_TABLE)
        return shimmy_error_set(err, SHIMMY_EINVAL,
                                "parameter '%s' is a table: expected shimmy_config_set", name);
    if (p->type == SHIMMY_PARAM_CHOICE) {
        int k = 0;
        while (p->choices[k])
            k++;
        if (!(value >= 0 && value < k && value == floor(value)))
            return shimmy_error_set(err, SHIMMY_ECONFIG,
                                    "parameter '%s' = %g: expected a choice index 0..%d", name,
                                    value, k - 1);
        snprintf(assignment, sizeof assignment, "%s=%s", name, p->choices[(int)value]);
    } else {
        fmt_double(value, text); /* reads back to value: the file's checks see the number */
        snprintf(assignment, sizeof assignment, "%s=%s", name, text);
    }
    return shimmy_config_set(cfg, assignment, err);
}
