/* Subcommands of the shimmy CLI: each returns the process exit status
 * (0 ok, 2 bad input or configuration, 1 any other failure). */
#ifndef SHIMMY_COMMANDS_H
#define SHIMMY_COMMANDS_H

int cmd_contact(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_stability(int argc, char **argv);
int cmd_assess(int argc, char **argv);
int cmd_fmu(int argc, char **argv);
int cmd_bifurcation(int argc, char **argv);

#endif
