/* Helpers shared by the subcommands. */
#ifndef SHIMMY_CLI_UTIL_H
#define SHIMMY_CLI_UTIL_H

#include <stdbool.h>
#include <stddef.h>

#include "shimmy.h"

/* Exit status for a library status: 2 for bad input (config, argument), 1 otherwise. */
int cli_exit_status(int status);

/* Print "shimmy CMD: message" to stderr and return cli_exit_status(err->status). */
int cli_fail(const char *cmd, const shimmy_error *err);

/* Print a usage error for CMD to stderr and return 2. */
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Load CONFIG (or RG-1 when path is NULL) and apply the --set overrides as one batch
 * (shimmy_config_set_all: their order does not matter); the result is checked. */
int cli_load_config(const char *path, int need, const char *const *sets, int nsets,
                    shimmy_config *cfg, shimmy_error *err);

/* A directory for gnuplot's figures: one whose name holds a line break (gnuplot cannot take it
 * in a file name) is a usage error before anything is made or written, its message naming
 * option and `instead` (another way, "--no-plot"; NULL: none). 0 if fine, else the exit status
 * (2) after the message. */
int cli_check_plot_dir(const char *cmd, const char *option, const char *dir,
                       const char *instead);

/* The output directory of a command, made with its parents by cli_out_dir_make: `kept` is the
 * length of the longest prefix of path that was there before, the rest was made. */
typedef struct {
    char path[4096];
    size_t kept;
} cli_out_dir;

/* shimmy_mkdir_p(dir), remembering which levels of it were missing. Initialise d with
 * {.kept = 0} so that cli_fail_in is safe before it is called. */
int cli_out_dir_make(cli_out_dir *d, const char *dir, shimmy_error *err);

/* cli_fail after removing what cli_out_dir_make made, deepest first, each level only if it is
 * still empty: a command that fails before writing leaves no empty directory behind, and never
 * removes a directory that was there or a file written into it. */
int cli_fail_in(const char *cmd, const shimmy_error *err, const cli_out_dir *d);

/* Progress on a terminal: a line on stderr rewritten in place, only if stderr is a tty. */
typedef struct {
    bool tty;
    double start, last;
    const char *label;
} cli_progress;

/* Start progress reporting (label: "simulate", "sweep", ...). */
void cli_progress_begin(cli_progress *p, const char *label);

/* Report a fraction done with a free-form detail ("t = 0.71 s"); throttled to ~10 Hz. */
void cli_progress_update(cli_progress *p, double fraction, const char *detail);

/* Erase the progress line. */
void cli_progress_end(cli_progress *p);

/* The command line "shimmy simulate ARGS..." as one string (arguments with blanks quoted). */
void cli_command_line(char *buf, size_t size, int argc, char **argv, const char *program);

/* Wall-clock seconds (monotonic). */
double cli_now(void);

#endif
