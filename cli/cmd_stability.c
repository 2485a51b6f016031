/* walkbench stability — the gait's stability in each engine: Floquet
 * multipliers with their uncertainties, the walk back from a push, and the
 * period-doubling slope (studies/stability.h). */
#include <stdio.h>
#include <stdlib.h>

#include "cli_common.h"
#include "commands.h"
#include "engines.h"
#include "scenarios.h"
#include "stability.h"

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 0) {
        fprintf(stderr, "walkbench stability: takes no SCENARIO (it studies Tables I and II)\n");
        return EXIT_INPUT;
    }
    const wb_engine_ops *engines[CLI_MAX_LIST + 1];
    int ne = cli_engine_list(c, a, engines);
    if (ne < 0) return EXIT_INPUT;
    if (!a->nengines) /* every mode */
        for (int i = 0; wb_engine_at(i) && ne < CLI_MAX_LIST + 1; ++i)
            if (wb_engine_at(i) != engines[0]) engines[ne++] = wb_engine_at(i);
    const char *const *scen;
    cli_scenarios(a, &scen); /* no SCENARIO: the paper's Tables I and II */
    wb_desc t1, t2;
    int lrc = cli_load(c, a, scen[0], &t1);
    if (!lrc) lrc = cli_load(c, a, scen[1], &t2);
    if (lrc) return lrc;
    const char *out = a->out ? a->out : "stability-out";
    const wb_stability_plan plan = {.t1 = &t1, .t2 = &t2, .engines = engines, .nengines = ne,
                                    .dt = a->ndt ? a->dt[0] : 0.0, .jobs = cli_jobs(a), .out = out,
                                    .resume = a->resume, .progress = cli_progress_shown(),
                                    .unit_timeout = cli_unit_timeout(a, CLI_STABILITY_UNIT_TIMEOUT)};
    wb_error err = {{0}};
    cli_stoppable();
    const int rc = wb_stability_run(&plan, &err);
    if (rc == WB_ERR_STOPPED) cli_stopped(c, a, err.msg);
    else if (rc != WB_OK) fprintf(stderr, "walkbench stability: %s\n", err.msg);
    if (rc != WB_OK && rc != WB_ERR_LOST) return cli_exit(rc);
    if (a->json && cli_print_file(out, "stability.json")) return EXIT_FAIL;
    fprintf(stderr, "walkbench stability: wrote %s/stability.md, stability.html and stability.json\n", out);
    return rc == WB_OK ? 0 : cli_exit(rc);
}

const cli_command cli_cmd_stability = {
    .name = "stability",
    .synopsis = "",
    .about = "Measures the gait's stability in each engine (--engines, default every mode), each at its\n"
             "documented dt (or --dt): Table I's period-one gait and Table II's period-two gait as fixed\n"
             "points of the engine's own step-to-step map, the dominant Floquet multiplier with its standard\n"
             "uncertainty (walkbench fixedpoint), the walk back from four pushes (the decay per step by\n"
             "Prony's method, fixedpoint --push), and Table I's period-doubling slope, continued along the\n"
             "slope by 0.005 from the scenario's and located by bisection to the precision the engine's map\n"
             "allows.  Writes DIR/stability.md, .html and .json (--out, default stability-out); the bench\n"
             "and the paper add its table to their reports with --stability DIR/stability.json.  Each\n"
             "engine is a unit of work journaled in DIR/progress (--resume); --jobs runs engines in\n"
             "parallel.  An engine's study takes minutes (docs/studies.md).\n",
    .options = O_ENGINES | O_SET | O_PARAM | O_SETTINGS | O_DT | O_JOBS | O_OUT | O_JSON | O_RESUME | O_UNIT_TIMEOUT,
    .run = run,
};
