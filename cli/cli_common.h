/* walkbench — what the subcommands share (cli/cli_common.c): a scenario
 * loaded with --set, --settings and --param applied, the engine and its
 * --dt, the default scenarios, the worker count, what they print (a
 * progress bar, JSON, a stopped command's resume line) and the exit
 * status.  Above the option grammar (options.h) and the scenarios' lookup
 * (scenarios.h), below the commands.
 */
#ifndef WALKBENCH_CLI_COMMON_H
#define WALKBENCH_CLI_COMMON_H

#include "options.h"
#include "walkbench/desc.h"
#include "walkbench/engine.h"

/** Loads SCENARIO (a file, or an installed scenario by name: cli_scenario_path)
 *  with --set, adds the --settings files' settings and then --param (a later
 *  one wins), and checks every engine setting
 *  against the registry (an unknown engine or key, a bad value: named with
 *  its origin).  Returns 0 or EXIT_INPUT after printing the message. */
int cli_load(const cli_command *c, const cli_args *a, const char *path, wb_desc *d);

/** The --engine (default: the reference), or NULL after printing why. */
const wb_engine_ops *cli_engine(const cli_command *c, const cli_args *a);

/** The reference, then each --engines mode once, in their order, into out
 *  (room for CLI_MAX_LIST + 1); returns how many (1 + those named: none
 *  named, just the reference), or -1 after printing an unknown name. */
int cli_engine_list(const cli_command *c, const cli_args *a, const wb_engine_ops **out);

/** --stability FILE's records into *out (malloc'ed; NULL and 0 without the
 *  option).  0, or EXIT_INPUT after printing why (the file named). */
struct wb_stability;
int cli_stability(const cli_command *c, const cli_args *a, struct wb_stability **out, int *n);

/** Applies --dt (one value) to engine e in d.  0 or EXIT_INPUT. */
int cli_apply_dt(const cli_command *c, const cli_args *a, const wb_engine_ops *e, wb_desc *d);

/** The SCENARIO arguments into *paths, or the paper's Tables I and II (the
 *  installed scenarios table1 and table2, by name) when there are none;
 *  returns how many. */
int cli_scenarios(const cli_args *a, const char *const **paths);

/** --jobs, or the number of cores. */
int cli_jobs(const cli_args *a);

/** The default of --unit-timeout [s]: 44 times the longest unit measured
 *  (a default bench's slowest run, bullet-mb-forced at 2.5e-5: 13.7 s on
 *  a busy 2-core host; the whole of `walkbench paper` takes 42 s), so
 *  that only a unit that would never end reaches it (docs/resume.md). */
#define CLI_UNIT_TIMEOUT 600.0
/** The same for `walkbench stability`, whose unit is an engine's whole
 *  study: 20 times the longest measured (ode-implicit at 5e-4, 550 s on a
 *  busy 2-core host). */
#define CLI_STABILITY_UNIT_TIMEOUT 11000.0

/** --unit-timeout [s], or the command's default (0: no limit). */
double cli_unit_timeout(const cli_args *a, double dflt);

/** Whether to draw progress on stderr: when it is a terminal, and not
 *  embedded. */
int cli_progress_shown(void);

/** Embedded in another program (the Python package): no progress drawn. */
void cli_set_embedded(int on);

/** A progress bar on stderr (a wb_progress_fn). */
void cli_progress(void *user, double fraction);

struct cJSON;
/** Prints j as cJSON prints it, and a newline, on stdout (--json). */
void cli_print_json(const struct cJSON *j);

/** Copies dir/name to stdout (--json of a command that wrote it).  0, or
 *  -1 after printing why. */
int cli_print_file(const char *dir, const char *name);

/** Exit status for a library return code (a stop: 128 + the signal). */
int cli_exit(int rc);

/** Makes SIGINT and SIGTERM stop a long command cleanly (support/stop.h). */
void cli_stoppable(void);

/** After a command stopped (WB_ERR_STOPPED, err.msg saying what is kept):
 *  prints it and the command line that resumes it. */
void cli_stopped(const cli_command *c, const cli_args *a, const char *msg);

#endif
