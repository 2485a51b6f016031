/* walkbench paper — every study of the paper, claim by claim. */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "options.h"
#include "paper.h"
#include "walkbench/report.h"

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 0) {
        fprintf(stderr, "walkbench paper: takes no SCENARIO (it runs the paper's own)\n");
        return EXIT_INPUT;
    }
    const char *out = a->out ? a->out : "paper-out";
    /* --param: checked against the engines on the paper's own Table I */
    wb_desc d;
    const int lrc = cli_load(c, a, "scenarios/table1.ini", &d);
    if (lrc) return lrc;
    wb_paper_plan plan = {.scenario_dir = "scenarios", .out = out, .jobs = cli_jobs(a),
                          .progress = isatty(STDERR_FILENO), .settings = d.settings, .nsettings = d.nsettings};
    wb_error err = {{0}};
    const int rc = wb_paper_run(&plan, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench paper: %s\n", err.msg);
        return cli_exit(rc);
    }
    if (a->json && cli_print_file(out, "paper.json")) return EXIT_FAIL;
    fprintf(stderr, "walkbench paper: wrote %s/paper.md, paper.html and paper.json\n", out);
    return 0;
}

const cli_command cli_cmd_paper = {
    .name = "paper",
    .synopsis = "",
    .about = "Runs every study of Qi, Wang & Li (2010) on the reference core from the scenarios in\n"
             "scenarios/ -- stiffness and damping (Figs. 8-11), friction pairs (Fig. 12), slope diagrams\n"
             "for four k, three c and three friction pairs (Figs. 13-15), Table IV -- with fixed points,\n"
             "Floquet multipliers and continuation sweeps; checks the headline claims on every forced\n"
             "engine; compares the stiff-contact limit with Garcia et al.'s rigid simplest walker\n"
             "(scenarios/garcia.ini); and writes DIR/paper.md, DIR/paper.html and DIR/paper.json\n"
             "(--out, default paper-out) with the plots and, for each claim of MODEL.md section 9, the\n"
             "numbers and whether it holds.  Nothing in the model is adjusted to agree.  --jobs runs the\n"
             "independent studies in worker processes; the report is the same for any number.\n"
             "--param sets an engine parameter in every study (e.g. reference.rtol).  --json prints paper.json.\n",
    .options = O_PARAM | O_SETTINGS | O_JOBS | O_OUT | O_JSON,
    .run = run,
};
