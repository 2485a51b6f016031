/* walkbench — the subcommands (cli/cmd_*.c), each one cli_command that
 * the dispatcher (cli/main.c) runs by name.
 */
#ifndef WALKBENCH_CLI_COMMANDS_H
#define WALKBENCH_CLI_COMMANDS_H

#include "options.h"

extern const cli_command cli_cmd_run, cli_cmd_bench, cli_cmd_sweep, cli_cmd_fixedpoint,
    cli_cmd_paper, cli_cmd_engines, cli_cmd_keys, cli_cmd_dump, cli_cmd_scenarios, cli_cmd_calibrate,
    cli_cmd_export;

#endif
