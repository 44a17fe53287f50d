/* shimmy fmu CONFIG [--set SECTION.KEY=VALUE]... [--out FILE] [--name ID] [--airframe A]
 *                   [--fmi 2|3]
 * The gear of CONFIG as an FMI 2.0 or 3.0 FMU, Model Exchange and Co-Simulation (docs/fmu.md). */
#include <stdio.h>
#include <string.h>

#include "cli_args.h"
#include "cli_util.h"
#include "commands.h"

static const char usage[] =
    "usage: shimmy fmu CONFIG [--set SECTION.KEY=VALUE]... [--out FILE] [--name ID]\n"
    "                  [--airframe inputs|internal] [--fmi 2|3]\n"
    "\n"
    "Writes the gear of CONFIG as an FMI 2.0 (or 3.0) FMU, Model Exchange and Co-Simulation\n"
    "for x86_64 Linux, to FILE (default ID.fmu). Every key of CONFIG (with the overrides) is a\n"
    "parameter of the FMU; docs/fmu.md lists its inputs, outputs and states.\n"
    "\n"
    "  --set S.K=V       override a key of CONFIG (repeatable; checked together)\n"
    "  --out FILE        the FMU to write (default ID.fmu)\n"
    "  --name ID         model identifier: the binary's name, a C identifier\n"
    "                    (default: CONFIG's file name made one, e.g. rg1_landing)\n"
    "  --airframe A      landing models: 'inputs' (default), the airframe's vertical\n"
    "                    motion at the attachment is an input and the strut force an\n"
    "                    output; 'internal', the FMU's own sprung mass\n"
    "  --fmi 2|3         the standard (default 2)\n";

/* CONFIG's base name without its extension, as a C identifier. */
static void identifier_of(const char *config, char *id, size_t size)
{
    const char *base = strrchr(config, '/');
    base = base ? base + 1 : config;
    size_t n = 0;
    if (!((*base >= 'A' && *base <= 'Z') || (*base >= 'a' && *base <= 'z') || *base == '_'))
        id[n++] = '_';
    for (const char *p = base; *p && *p != '.' && n + 1 < size && n < 64; p++) {
        int ok = (*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9');
        id[n++] = ok ? *p : '_';
    }
    id[n] = 0;
}

int cmd_fmu(int argc, char **argv)
{
    const char *cmd = "fmu", *config = NULL, *out = NULL, *name = NULL, *airframe = "inputs";
    cli_list sets = {.n = 0};
    int fmi = 2;
    const cli_option options[] = {
        {"--set", CLI_LIST, "SECTION.KEY=VALUE", &sets, 0, 0},
        {"--out", CLI_VALUE, "FILE", &out, 0, 0},
        {"--name", CLI_VALUE, "ID", &name, 0, 0},
        {"--airframe", CLI_VALUE, "inputs|internal", &airframe, 0, 0},
        {"--fmi", CLI_INT, "2|3", &fmi, 2, 3},
        {NULL, CLI_FLAG, NULL, NULL, 0, 0},
    };
    const cli_command c = {cmd, usage, options, "CONFIG", &config, 0};
    int rc = cli_parse(&c, argc, argv);
    if (rc != CLI_GO_ON)
        return rc;
    if (!config) {
        fprintf(stderr, "shimmy fmu: expected CONFIG, the configuration to export\n%s", usage);
        return 2;
    }
    if (strcmp(airframe, "inputs") != 0 && strcmp(airframe, "internal") != 0) {
        fprintf(stderr, "shimmy fmu: --airframe '%s': expected 'inputs' or 'internal'\n",
                airframe);
        return 2;
    }
    char id[72], path[4200];
    if (!name)
        identifier_of(config, id, sizeof id);
    if (!out) {
        snprintf(path, sizeof path, "%s.fmu", name ? name : id);
        out = path;
    }
    shimmy_config cfg;
    shimmy_error err = {0};
    int need = SHIMMY_NEED_CONTACT | SHIMMY_NEED_GEAR | SHIMMY_NEED_RUN;
    if (cli_load_config(config, need, sets.item, sets.n, &cfg, &err))
        return cli_fail(cmd, &err);
    shimmy_fmu_options opt = {name ? name : id, NULL, strcmp(airframe, "inputs") == 0, NULL, fmi};
    if (shimmy_fmu_export(&cfg, &opt, out, &err))
        return cli_fail(cmd, &err);
    printf("shimmy fmu: wrote %s (FMI %d.0, Model Exchange and Co-Simulation, %s)\n", out, fmi,
           opt.identifier);
    return 0;
}
