/* walkbench sweep — a grid of scenario variants (bifurcation diagrams). */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "sweep.h"

static void print_table(const wb_sweep_plan *plan, const wb_sweep_point *points, int n)
{
    for (int k = 0; k < plan->nvary; ++k) printf("%-16s ", plan->vary[k].key);
    printf("%-8s %-6s %-12s %-12s %s\n", "verdict", "gait", "length [m]", "period [s]", "recorded step lengths [m]");
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &points[i];
        for (int k = 0; k < plan->nvary; ++k) printf("%-16.6g ", pt->value[k]);
        printf("%-8s P%-5d %-12.6f %-12.6f",
               pt->lost ? "no-result" : pt->fell ? "fell" : pt->diverged ? "diverged" : "walks", pt->period,
               pt->nrec ? pt->step_length : NAN, pt->nrec ? pt->step_period : NAN);
        for (int r = 0; r < pt->nrec && r < 8; ++r) printf(" %.5f", pt->rec_length[r]);
        printf("%s\n", pt->nrec > 8 ? " ..." : "");
    }
}

static int sweep_and_report(const cli_command *c, const cli_args *a, wb_sweep_plan *plan_in, const char *out,
                            int json)
{
    wb_sweep_plan plan = *plan_in;
    wb_error err = {{0}};
    char work[] = "/tmp/walkbench-sweep.XXXXXX";
    if (!mkdtemp(work)) {
        fprintf(stderr, "walkbench sweep: cannot create a working directory in /tmp\n");
        return EXIT_FAIL;
    }
    plan.workdir = work;
    const int n = wb_sweep_size(&plan);
    wb_sweep_point *points = calloc((size_t)n, sizeof *points);
    int rc = points ? wb_sweep_run(&plan, points, &err) : wb_fail(&err, WB_ERR_NOMEM, "out of memory");
    rmdir(work);
    if (plan.mpi_rank != 0) { /* rank 0 has the result and reports it */
        free(points);
        return rc == WB_OK ? 0 : cli_exit(rc);
    }
    if (rc == WB_ERR_STOPPED) {
        if (a->out) cli_stopped(c, a, err.msg);
        else fprintf(stderr, "walkbench sweep: %s\n", err.msg);
        free(points);
        return cli_exit(rc);
    }
    /* points the tool lost: the outputs all the same, listing them, and
     * each on stderr */
    wb_error lost = {{0}};
    if (rc == WB_ERR_LOST) {
        lost = err;
        rc = WB_OK;
    }
    if (rc == WB_OK && out) rc = wb_sweep_write(&plan, points, out, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench sweep: %s\n", err.msg);
        free(points);
        return cli_exit(rc);
    }
    if (json) {
        cJSON *j = wb_sweep_json(&plan, points);
        char *text = j ? cJSON_Print(j) : NULL;
        if (text) puts(text);
        free(text);
        cJSON_Delete(j);
    } else {
        print_table(&plan, points, n);
    }
    for (int i = 0; lost.msg[0] && i < n; ++i) {
        if (!points[i].lost) continue;
        char values[400];
        wb_sweep_values_text(&plan, points[i].value, values, sizeof values);
        fprintf(stderr, "walkbench sweep: no result at %s: %s\n", values, points[i].why);
    }
    free(points);
    if (lost.msg[0]) {
        fprintf(stderr, "walkbench sweep: %s\n", lost.msg);
        return cli_exit(WB_ERR_LOST);
    }
    return 0;
}

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 1 || a->nvary == 0) {
        fprintf(stderr, "walkbench sweep: expected one SCENARIO and at least one --vary (see 'walkbench sweep --help')\n");
        return EXIT_INPUT;
    }
    if (a->nvary > WB_SWEEP_MAX_VARY) {
        fprintf(stderr, "walkbench sweep: at most %d --vary\n", WB_SWEEP_MAX_VARY);
        return EXIT_INPUT;
    }
    wb_sweep_plan plan = {0};
    wb_error err = {{0}};
    for (int i = 0; i < a->nvary; ++i)
        if (wb_vary_parse(a->vary[i], &plan.vary[plan.nvary++], &err) != WB_OK) {
            fprintf(stderr, "walkbench sweep: --vary %s\n", err.msg);
            return EXIT_INPUT;
        }
    plan.steps = a->steps > 0 ? (int)a->steps : 60;
    plan.discard = a->discard >= 0 ? (int)a->discard : 40;
    plan.cont = a->cont;
    plan.jobs = cli_jobs(a);
    plan.unit_timeout = cli_unit_timeout(a, CLI_UNIT_TIMEOUT);
    if (plan.discard >= plan.steps) {
        fprintf(stderr, "walkbench sweep: --discard %d must be below --steps %d\n", plan.discard, plan.steps);
        return EXIT_INPUT;
    }
    if (plan.steps - plan.discard > WB_SWEEP_MAX_RECORD) {
        fprintf(stderr, "walkbench sweep: at most %d recorded steps (--steps minus --discard)\n", WB_SWEEP_MAX_RECORD);
        return EXIT_INPUT;
    }
    if (wb_sweep_size(&plan) > 1000000) {
        fprintf(stderr, "walkbench sweep: more than 1000000 grid points\n");
        return EXIT_INPUT;
    }
    plan.engine = cli_engine(c, a);
    if (!plan.engine) return EXIT_INPUT;
    wb_desc d;
    int rc = cli_load(c, a, a->positional[0], &d);
    if (!rc) rc = cli_apply_dt(c, a, plan.engine, &d);
    if (rc) return rc;
    if (a->resume && !a->out) {
        fprintf(stderr, "walkbench sweep: --resume needs --out DIR, the folder whose progress/ it goes on from\n");
        return EXIT_INPUT;
    }
    plan.base = &d;
    plan.progress = cli_progress_shown();
    plan.out = a->out;
    plan.resume = a->resume;
    cli_stoppable();
    if (wb_sweep_mpi_begin(&plan, &err) != WB_OK) {
        fprintf(stderr, "walkbench sweep: %s\n", err.msg);
        return EXIT_INPUT;
    }
    rc = sweep_and_report(c, a, &plan, a->out, a->json);
    wb_sweep_mpi_end();
    return rc;
}

const cli_command cli_cmd_sweep = {
    .name = "sweep",
    .synopsis = "SCENARIO --vary S.K=FROM:TO:STEP",
    .about = "Walks the scenario at every point of the grid (up to 4 varied keys, FROM to TO inclusive) for\n"
             "--steps heel strikes (default 60) and records the steps after the first --discard (default\n"
             "40): step length and inter-leg angle at each heel strike, with each point's gait period,\n"
             "step length, period, speed, peak forces, and whether it fell.\n"
             "  --continue starts each point from the previous point's settled state (50 ms after its last\n"
             "  heel strike) instead of the scenario's, as a bifurcation study walks along the slope; the\n"
             "  first varied key is the direction, every combination of the others an independent chain.\n"
             "  A point that falls hands the next one the scenario's initial state.\n"
             "  --jobs: points (or chains) in parallel; the results do not depend on it.\n"
             "  --out DIR writes DIR/sweep.csv (one row per point and recorded step, the varied keys first),\n"
             "  DIR/sweep.json and the diagram DIR/sweep.png and .svg (step length at heel strike against\n"
             "  the first varied key: the paper's Figs. 13-15); --json prints sweep.json instead of a table.\n"
             "Under MPI (mpirun -n N walkbench sweep ...) the chains (or points) are split across the ranks,\n"
             "each point goes to rank 0 as it is done, and rank 0 writes one result set identical to a serial\n"
             "run's.\n"
             "  With --out, each point is journaled in DIR/progress as it finishes (rank 0 writes); SIGINT or\n"
             "  SIGTERM stops the sweep with them kept, and --resume then computes only the others, a chain\n"
             "  going on from its last journaled point's settled state: the result is the uninterrupted\n"
             "  one's (README: work that survives).\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_SETTINGS | O_DT | O_VARY | O_STEPS | O_DISCARD | O_CONTINUE | O_JOBS | O_OUT |
               O_JSON | O_RESUME | O_UNIT_TIMEOUT,
    .run = run,
};
