/* walkbench paper — every study of the paper, claim by claim. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "paper.h"
#include "scenarios.h"
#include "walkbench/report.h"

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 0) {
        fprintf(stderr, "walkbench paper: takes no SCENARIO (it runs the paper's own)\n");
        return EXIT_INPUT;
    }
    const char *out = a->out ? a->out : "paper-out";
    /* the paper's own scenarios, installed (cli_scenario_dir), from any directory */
    const char *dir = cli_scenario_dir();
    if (!dir) {
        fprintf(stderr, "walkbench paper: no installed scenarios were found (it runs table1, table2 and garcia)\n");
        return EXIT_INPUT;
    }
    /* --param: checked against the engines on the paper's own Table I */
    char table1[4200];
    snprintf(table1, sizeof table1, "%s/table1.ini", dir);
    wb_desc d;
    const int lrc = cli_load(c, a, table1, &d);
    if (lrc) return lrc;
    wb_paper_plan plan = {.scenario_dir = dir, .out = out, .jobs = cli_jobs(a),
                          .progress = cli_progress_shown(), .settings = d.settings, .nsettings = d.nsettings,
                          .resume = a->resume, .unit_timeout = cli_unit_timeout(a, CLI_UNIT_TIMEOUT)};
    struct wb_stability *stab;
    if (cli_stability(c, a, &stab, &plan.nstability)) return EXIT_INPUT;
    plan.stability = stab;
    const char *quick = getenv("WALKBENCH_PAPER_QUICK");
    plan.quick = quick && *quick && strcmp(quick, "0") != 0;
    wb_error err = {{0}};
    cli_stoppable();
    const int rc = wb_paper_run(&plan, &err);
    free(stab);
    if (rc == WB_ERR_STOPPED) cli_stopped(c, a, err.msg);
    else if (rc != WB_OK) fprintf(stderr, "walkbench paper: %s\n", err.msg);
    if (rc != WB_OK) return cli_exit(rc);
    if (a->json && cli_print_file(out, "paper.json")) return EXIT_FAIL;
    fprintf(stderr, "walkbench paper: wrote %s/paper.md, paper.html and paper.json\n", out);
    return 0;
}

const cli_command cli_cmd_paper = {
    .name = "paper",
    .synopsis = "",
    .about = "Runs every study of Qi, Wang & Li (2010) on the reference core from the installed scenarios\n"
             "table1, table2 and garcia ('walkbench scenarios') -- stiffness and damping (Figs. 8-11),\n"
             "friction pairs (Fig. 12), slope diagrams for four k, three c and three friction pairs\n"
             "(Figs. 13-15), Table IV -- with fixed points, Floquet multipliers and continuation sweeps;\n"
             "checks the headline claims on every forced engine; compares the stiff-contact limit with\n"
             "Garcia et al.'s rigid simplest walker; and writes DIR/paper.md, DIR/paper.html and\n"
             "DIR/paper.json (--out, default paper-out) with the plots and, for each claim of docs/model.md\n"
             "section 9, the numbers and whether it holds.  Nothing in the model is adjusted to agree.\n"
             "--jobs runs the independent studies in worker processes; the report is the same for any\n"
             "number.  --param sets an engine parameter in every study (e.g. reference.rtol).  --json\n"
             "prints paper.json.  Each expensive study is journaled in DIR/progress as it finishes;\n"
             "SIGINT or SIGTERM stops the paper with them kept, and --resume then runs only the others.\n"
             "With WALKBENCH_PAPER_QUICK=1 in the environment it is a smoke test of a few seconds (for\n"
             "tests): of the pooled studies only the first stiffness's slope diagram and the reference's\n"
             "headline runs; the claims that need the others are not measured, and the report says so.\n",
    .options = O_PARAM | O_SETTINGS | O_JOBS | O_OUT | O_JSON | O_RESUME | O_UNIT_TIMEOUT | O_STABILITY,
    .run = run,
};
