/* walkbench — where the scenarios are (cli/scenarios.c): the data
 * directory, a scenario argument's file, and the shipped calibrations.
 * Above the option grammar (options.h), below the commands.
 */
#ifndef WALKBENCH_CLI_SCENARIOS_H
#define WALKBENCH_CLI_SCENARIOS_H

#include <stddef.h>

#include "options.h"

/** The data directory's scenarios: DIR/share/walkbench/scenarios for
 *  DIR/bin/walkbench, else the source tree's scenarios/ (a binary in its
 *  build tree); NULL if neither exists. */
const char *cli_scenario_dir(void);

/** Makes dir the data directory's scenarios (for a program that is not
 *  DIR/bin/walkbench: the Python package names its own), before the first
 *  cli_scenario_dir. */
void cli_scenario_dir_use(const char *dir);

/** Where the scenario argument arg is, into buf: arg itself if it is a file
 *  or a path (with a '/'), else NAME or NAME.ini in cli_scenario_dir().
 *  Returns 0, or EXIT_INPUT after printing (as command c) that no such
 *  scenario exists. */
int cli_scenario_path(const char *c, const char *arg, char *buf, size_t n);

/** The calibrations a bench runs (calibrate.json files) into paths (at most
 *  max): --calibrated's files, none for `--calibrated none`, else every
 *  *.json of the data directory's calibrated/ folder (cli_scenario_dir()),
 *  in name order.  Returns how many. */
int cli_calibrations(const cli_args *a, const char **paths, int max);

#endif
