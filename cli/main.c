/* shimmy: command-line front end. Each subcommand lives in cli/cmd_*.c. */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "shimmy.h"

static void usage(FILE *f)
{
    fputs("usage: shimmy COMMAND [ARGS]\n"
          "\n"
          "commands:\n"
          "  simulate [CONFIG] [--set S.K=V]... [--out DIR] [--no-plot]\n"
          "                      touchdown of a gear (RG-1 without CONFIG)\n"
          "  contact CONFIG [--method M] | --curves DIR\n"
          "                      friction resultants of a spot (CSV on stdin/stdout)\n"
          "  sweep CONFIG --vary S.K=SPEC... --out DIR [--jobs N] [--resume]\n"
          "                      parameter study over touchdowns\n"
          "  stability [CONFIG] [--speed A:B:N] [--map S.K=SPEC] [--out DIR]\n"
          "                      classical shimmy stability (non-holonomic tyre)\n"
          "  assess [CONFIG]     classical verdict and friction touchdown side by side\n"
          "  bifurcation [CONFIG] --param S.K=A:B [--param2 S.K=L:H] [--out DIR]\n"
          "                      limit cycles and bifurcations by continuation (AUTO-07p)\n"
          "  fmu CONFIG [--out FILE] [--airframe inputs|internal]\n"
          "                      the gear as an FMI 2.0 FMU (Model Exchange, Co-Simulation)\n"
          "  keys                every configuration key and what it expects (Markdown)\n"
          "\n"
          "'shimmy COMMAND --help' for a command's options; '--opt value' and '--opt=value'\n"
          "are the same everywhere.\n"
          "Exit status: 0 ok, 2 bad input or configuration, 1 any other failure.\n",
          f);
}

int main(int argc, char **argv)
{
    /* SIGINT, SIGTERM, SIGHUP: gnuplot and AUTO stopped, temporaries removed, then the signal */
    shimmy_error err = {0};
    if (shimmy_cleanup_on_signals(&err) != SHIMMY_OK)
        fprintf(stderr, "shimmy: warning: %s\n", err.message);
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "keys")) {
        shimmy_config_describe(stdout);
        if (fflush(stdout) != 0 || ferror(stdout)) {
            fprintf(stderr, "shimmy keys: cannot write stdout\n");
            return 1;
        }
        return 0;
    }
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "version")) {
        printf("shimmy %s\n", shimmy_version());
        return 0;
    }
    if (!strcmp(cmd, "contact")) return cmd_contact(argc - 1, argv + 1);
    if (!strcmp(cmd, "simulate")) return cmd_simulate(argc - 1, argv + 1);
    if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 1, argv + 1);
    if (!strcmp(cmd, "stability")) return cmd_stability(argc - 1, argv + 1);
    if (!strcmp(cmd, "assess")) return cmd_assess(argc - 1, argv + 1);
    if (!strcmp(cmd, "fmu")) return cmd_fmu(argc - 1, argv + 1);
    if (!strcmp(cmd, "bifurcation")) return cmd_bifurcation(argc - 1, argv + 1);
    fprintf(stderr, "shimmy: unknown command '%s'\n", cmd);
    usage(stderr);
    return 2;
}
