/* Fuzz the INI configuration loader and the --set overrides (src/config*.c).
 *
 * Input: one flag byte, then the INI text up to the first NUL byte, then override lines
 * SECTION.KEY=VALUE separated by newlines (empty lines skipped), applied as the CLI's --set
 * does (cli/cli_util.c: shimmy_config_set_all, one batch).
 *   flags bits 0-2: the sections required (`need`, the CLI commands' sets and a few more)
 *   flags bit 3:    load from a file (shimmy_config_load) rather than from memory
 *   flags bit 4:    also apply the overrides one by one (shimmy_config_set)
 * Oracle: every call succeeds or fails with a status and a non-empty message; a failing batch
 * leaves the configuration unchanged; a loaded configuration passes shimmy_config_check, every
 * key reads back, and a configuration with [contact], [gear] and [run] makes a model and a
 * simulation whose outputs at touchdown are finite. ASan/UBSan/LSan watch the rest. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

enum { MAX_SETS = 32 };

static const int needs[8] = {
    0,
    SHIMMY_NEED_CONTACT,                                        /* shimmy contact */
    SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN,  /* simulate, sweep, fmu */
    SHIMMY_NEED_GEAR | SHIMMY_NEED_TYRE,                        /* stability */
    SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN | SHIMMY_NEED_TYRE, /* assess */
    SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN | SHIMMY_NEED_LANDING,
    SHIMMY_NEED_NOSEGEAR,
    SHIMMY_NEED_NORMAL_FORM,
};

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    fuzz_tmpdir();
    return 0;
}

/* Every key of the schema reads back from a loaded configuration. */
static void read_every_key(const shimmy_config *cfg)
{
    int n = shimmy_param_count();
    for (int i = 0; i < n; i++) {
        const shimmy_param *p = shimmy_param_at(i);
        if (!p || !p->name)
            fuzz_fail("shimmy_param_at(%d) of %d is NULL", i, n);
        char buf[8192];
        shimmy_error err = {0};
        int rc = shimmy_config_get(cfg, p->name, buf, sizeof buf, &err);
        if (rc)
            fuzz_check_error(p->name, rc, &err);
        else if (!memchr(buf, '\0', sizeof buf))
            fuzz_fail("shimmy_config_get(%s): text not NUL-terminated", p->name);
        if (p->type == SHIMMY_PARAM_TABLE)
            continue;
        double v;
        rc = shimmy_config_get_number(cfg, p->name, &v, &err);
        if (rc)
            fuzz_check_error(p->name, rc, &err);
    }
    (void)shimmy_config_fingerprint(cfg);
}

/* A configuration that loaded must be usable: a model, a simulation, its outputs at t = 0. */
static void use_config(const shimmy_config *cfg)
{
    read_every_key(cfg);
    shimmy_error err = {0};
    if (cfg->has_tyre) {
        int rc = shimmy_stability_check(cfg, &err);
        if (rc)
            fuzz_check_error("shimmy_stability_check", rc, &err);
    }
    if (!(cfg->has_contact && cfg->has_gear && cfg->has_run))
        return;
    shimmy_model *model = NULL;
    int rc = shimmy_model_make(cfg, &model, &err);
    if (rc) {
        fuzz_check_error("shimmy_model_make", rc, &err);
        if (model)
            fuzz_fail("shimmy_model_make failed (%s) but returned a model", err.message);
        return;
    }
    shimmy_sim *sim = NULL;
    rc = shimmy_sim_make(model, &sim, &err);
    if (rc) {
        fuzz_check_error("shimmy_sim_make", rc, &err);
    } else {
        double row[SHIMMY_NCOL];
        rc = shimmy_sim_outputs(sim, row, &err);
        if (rc)
            fuzz_check_error("shimmy_sim_outputs", rc, &err);
        else
            for (int c = 0; c < shimmy_sim_column_count(sim); c++)
                if (!isfinite(row[c]))
                    fuzz_fail("accepted configuration: output %s at touchdown is %g",
                              shimmy_column_name(c), row[c]);
    }
    shimmy_sim_delete(sim);
    shimmy_model_delete(model);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    const unsigned flags = data[0];
    const int need = needs[flags & 7];
    data++;
    size--;
    const uint8_t *nul = memchr(data, '\0', size);
    const size_t ini_len = nul ? (size_t)(nul - data) : size;
    char *text = fuzz_strndup(data, ini_len);
    char *rest = nul ? fuzz_strndup(nul + 1, size - ini_len - 1) : fuzz_strndup(data, 0);

    /* the overrides: non-empty lines */
    const char *sets[MAX_SETS];
    int nsets = 0;
    for (char *line = rest; line && *line && nsets < MAX_SETS;) {
        char *nl = strchr(line, '\n');
        if (nl)
            *nl = '\0';
        if (*line)
            sets[nsets++] = line;
        line = nl ? nl + 1 : NULL;
    }

    shimmy_config *cfg = malloc(sizeof *cfg), *before = malloc(sizeof *before);
    if (!cfg || !before)
        fuzz_fail("out of memory");
    shimmy_error err = {0};
    int rc;
    if (flags & 8) {
        char path[4200];
        fuzz_path(path, sizeof path, "config.ini");
        fuzz_write_file(path, text, ini_len);
        rc = shimmy_config_load(path, need, cfg, &err);
    } else {
        rc = shimmy_config_load_string(text, "fuzz.ini", need, cfg, &err);
    }
    if (rc) {
        fuzz_check_error("shimmy_config_load", rc, &err);
        goto done;
    }
    if (!memchr(cfg->source, '\0', sizeof cfg->source))
        fuzz_fail("cfg->source not NUL-terminated");
    rc = shimmy_config_check(cfg, need, &err);
    if (rc)
        fuzz_fail("a loaded configuration fails shimmy_config_check: %s", err.message);

    if (flags & 16) { /* one by one: each either applies or leaves cfg as it was */
        shimmy_config *seq = malloc(sizeof *seq);
        if (!seq)
            fuzz_fail("out of memory");
        memcpy(seq, cfg, sizeof *seq);
        for (int i = 0; i < nsets; i++) {
            memcpy(before, seq, sizeof *seq);
            rc = shimmy_config_set(seq, sets[i], &err);
            if (rc) {
                fuzz_check_error("shimmy_config_set", rc, &err);
                if (memcmp(seq, before, sizeof *seq) != 0)
                    fuzz_fail("shimmy_config_set('%s') failed (%s) but changed the configuration",
                              sets[i], err.message);
            }
        }
        free(seq);
    }
    if (nsets > 0) {
        memcpy(before, cfg, sizeof *cfg);
        rc = shimmy_config_set_all(cfg, sets, nsets, &err);
        if (rc) {
            fuzz_check_error("shimmy_config_set_all", rc, &err);
            if (memcmp(cfg, before, sizeof *cfg) != 0)
                fuzz_fail("shimmy_config_set_all failed (%s) but changed the configuration",
                          err.message);
        }
    }
    use_config(cfg);
done:
    free(cfg);
    free(before);
    free(text);
    free(rest);
    return 0;
}
