/* walkbench bench — every engine and mode against the reference. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "engines.h"
#include "harness.h"
#include "jpool.h"
#include "scenarios.h"
#include "walkbench/report.h"

static int run(const cli_command *c, cli_args *a)
{
    const int population = (a->given & O_POPULATION) ? (int)a->population : 0;
    if (!population && (a->given & (O_SEED | O_LADDER))) {
        fprintf(stderr, "walkbench bench: --%s is for a population: add --population N\n",
                (a->given & O_SEED) ? "seed" : "ladder");
        return EXIT_INPUT;
    }
    if (population && (a->given & O_EXPORT)) {
        fprintf(stderr, "walkbench bench: --export writes the scenarios' walkers, not a population's: "
                        "leave out --population, or export a walker with 'walkbench export'\n");
        return EXIT_INPUT;
    }
    const char *const *scen;
    const int nscen = cli_scenarios(a, &scen);
    const wb_engine_ops *engines[CLI_MAX_LIST + 1];
    int ne = a->nengines ? cli_engine_list(c, a, engines)
                         : wb_bench_default_engines(population > 0, engines, CLI_MAX_LIST + 1);
    if (ne < 0) return EXIT_INPUT;
    wb_desc *descs = calloc((size_t)nscen, sizeof *descs);
    if (!descs) return EXIT_FAIL;
    for (int s = 0; s < nscen; ++s) {
        const int rc = cli_load(c, a, scen[s], &descs[s]);
        if (rc) {
            free(descs);
            return rc;
        }
    }
    struct wb_stability *stab;
    int nstab;
    if (cli_stability(c, a, &stab, &nstab)) {
        free(descs);
        return EXIT_INPUT;
    }
    const char *calib[CLI_MAX_LIST];
    const int ncalib = cli_calibrations(a, calib, CLI_MAX_LIST);
    const char *out = a->out ? a->out : population ? "population-out" : "bench-out";
    wb_bench_plan plan = {.scenarios = scen, .nscenarios = nscen, .descs = descs, .engines = engines,
                          .nengines = ne, .dts = a->ndt ? a->dt : NULL, .ndts = a->ndt,
                          .time = (a->given & O_TIME) ? a->time : population ? 10.0 : 20.0, .jobs = cli_jobs(a), .out = out,
                          .progress = cli_progress_shown(), .resume = a->resume,
                          .period_tol = (a->given & O_PERIOD_TOL) ? a->period_tol : 0.0,
                          .calibrations = calib, .ncalibrations = ncalib,
                          .unit_timeout = cli_unit_timeout(a, CLI_UNIT_TIMEOUT),
                          .population = population, .seed = (a->given & O_SEED) ? (unsigned long)a->seed : 1,
                          .ladder = a->ladder, .rank = 0, .ranks = 1, .export_dir = a->export_dir,
                          .retime = (a->given & O_RETIME) ? (int)a->retime : WB_PICK_RETIME,
                          .stability = stab, .nstability = nstab};
    wb_error err = {{0}};
    cli_stoppable();
    if (population) { /* a walker a unit: split across MPI's ranks, when under a launcher */
        if (wb_jpool_under_mpi()) plan.progress = 0;
        if (wb_jpool_mpi_begin(&plan.rank, &plan.ranks, &err) != WB_OK) {
            fprintf(stderr, "walkbench bench: %s\n", err.msg);
            free(descs);
            free(stab);
            return EXIT_INPUT;
        }
        plan.ncalibrations = 0; /* the calibrations are the scenarios' bench's */
    }
    const int rc = wb_bench_run(&plan, &err);
    if (population) wb_jpool_mpi_end();
    free(descs);
    free(stab);
    if (plan.rank != 0) return rc == WB_OK ? 0 : cli_exit(rc); /* rank 0 reports */
    if (rc == WB_ERR_STOPPED) cli_stopped(c, a, err.msg);
    else if (rc == WB_ERR_LOST)
        fprintf(stderr, "walkbench bench: %s; %s/report.md lists them\n", err.msg, out);
    else if (rc != WB_OK) fprintf(stderr, "walkbench bench: %s\n", err.msg);
    if (rc != WB_OK) return cli_exit(rc);
    if (a->json && cli_print_file(out, "results.json")) return EXIT_FAIL;
    fprintf(stderr, "walkbench bench: wrote %s/report.html, report.md, results.csv, results.json%s\n", out,
            population ? ", walkers.csv" : "");
    return 0;
}

const cli_command cli_cmd_bench = {
    .name = "bench",
    .synopsis = "[SCENARIO...]",
    .about = "Runs each scenario (a file, or an installed one by name; default: table1 and table2, the\n"
             "paper's Tables I and II, 'walkbench scenarios') on every engine and mode, each fixed-step\n"
             "engine at its documented dt and at 0.25, 0.5, 2, 5, 10 and 20 times it (or at the --dt list),\n"
             "for --time seconds (default 20), and compares every run with the reference core on the same\n"
             "scenario.  --set and --param apply to every scenario.\n"
             "Writes DIR/results.csv and DIR/results.json (one row per run: verdict, gait period, step\n"
             "length, period, speed, peak forces, double support, slip, each one's relative error from the\n"
             "reference, the native contacts' RMS distance from the law, the friction's total variation\n"
             "per step and its ratio to the reference's, wall time and real-time factor),\n"
             "plots as PNG and SVG, and DIR/report.md and a self-contained DIR/report.html ending in a\n"
             "recommendation (DIR: --out, default bench-out).  --json prints results.json.\n"
             "The recommendation, for a 1 % and a 5 % target on step length and period: of the 3 cheapest\n"
             "(engine, dt) that meet it by the bench's timing, each timed again --retime times (default 11)\n"
             "one run at a time, the cheapest by the timings' lower quartile of CPU seconds per simulated\n"
             "second; a finalist within 1.3 times the cheapest's is tied within timing noise, and of the\n"
             "tied the most accurate is chosen (docs/results.md).\n"
             "Each --calibrated calibrate.json (default: the installed calibrated/*.json, from `walkbench\n"
             "calibrate` at each native-fixed mode's default dt) also runs on every scenario, for the\n"
             "report's section \"Settings that reproduce the law\" and the recommendation's line on fixed\n"
             "settings; an engine not in the bench is left out.\n"
             "--population N benches N walkers instead, drawn by Latin hypercube (--seed S, default 1)\n"
             "around the scenarios (the slope, contact and body ranges of docs/population.md), each from\n"
             "its periodic gait on the reference, every engine at its documented dt (--ladder: and on the\n"
             "dt ladder) for --time seconds (default 10): per engine the median, 90th percentile and worst\n"
             "error and the fraction that falls, and a pick from the 90th percentile, in DIR (default\n"
             "population-out)/report.html, report.md, results.csv, results.json and walkers.csv (the\n"
             "walkers drawn and their gaits).  One walker is one journaled unit; under MPI (mpirun -n N\n"
             "walkbench bench --population ...) the walkers are split across the ranks.\n"
             "Engine runs are classified at --period-tol (default 1e-3), the reference at its scenario's\n"
             "period_tol; each class is reported with its cycle spread.\n"
             "Each run is journaled in DIR/progress as it finishes; SIGINT or SIGTERM stops the bench with\n"
             "them kept, and --resume then runs only the others (README: work that survives).\n"
             "Exit status 0 when the harness ran, whatever the walkers did; 2 for bad arguments or a bad\n"
             "scenario; 1 when an output cannot be written or a run has no result (its worker killed, or past\n"
             "--unit-timeout: the report lists it, --resume computes it); 128 + the signal when stopped.\n",
    .options = O_ENGINES | O_SET | O_PARAM | O_SETTINGS | O_DT | O_TIME | O_JOBS | O_OUT | O_JSON | O_PERIOD_TOL | O_RESUME |
               O_CALIBRATED | O_UNIT_TIMEOUT | O_POPULATION | O_SEED | O_LADDER | O_RETIME | O_EXPORT | O_STABILITY,
    .list_dt = 1,
    .run = run,
};
