/* walkbench — the subcommands (cli/cmd_*.c), each one cli_command that
 * the dispatcher (cli/dispatch.c) runs by name.
 */
#ifndef WALKBENCH_CLI_COMMANDS_H
#define WALKBENCH_CLI_COMMANDS_H

#include "options.h"

extern const cli_command cli_cmd_run, cli_cmd_bench, cli_cmd_sweep, cli_cmd_fixedpoint,
    cli_cmd_paper, cli_cmd_engines, cli_cmd_keys, cli_cmd_dump, cli_cmd_scenarios, cli_cmd_calibrate,
    cli_cmd_export, cli_cmd_stability;

/** Runs the command line argv[0..argc) ("walkbench COMMAND ARGS...": argv[0]
 *  is not read) as the program does, printing on stdout and stderr; returns
 *  its exit status (options.h: 0, EXIT_INPUT, EXIT_FAIL, 128 + a signal). */
int cli_main(int argc, char **argv);

#endif
