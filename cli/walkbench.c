/* walkbench — the command-line tool. */
#include <cjson/cJSON.h>
#include <errno.h>
#include <getopt.h>
#include <mpi.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "continuation.h"
#include "engines.h"
#include "harness.h"
#include "fixedpoint.h"
#include "paper.h"
#include "sweep.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

#define EXIT_INPUT 2 /* bad arguments or scenario */
#define EXIT_FAIL 1  /* the tool itself failed (I/O, engine construction) */

static void usage_main(FILE *f)
{
    fprintf(f,
            "usage: walkbench COMMAND [ARGS]\n"
            "\n"
            "A planar passive-dynamic walker (Qi, Wang & Li, Robotica 2010) built in\n"
            "several physics engines, its foot contact forced to the paper's law.\n"
            "\n"
            "commands:\n"
            "  run SCENARIO [options]   simulate one scenario on one engine; 'run --help'\n"
            "  bench [SCENARIO...]      run every engine and mode against the reference and\n"
            "                           write a report; 'bench --help'\n"
            "  paper [--out DIR]        every study of the paper, claim by claim; 'paper --help'\n"
            "  fixedpoint SCENARIO      the periodic gait as a fixed point of the step-to-step\n"
            "                           map, its Floquet multipliers and their continuation;\n"
            "                           'fixedpoint --help'\n"
            "  sweep SCENARIO --vary S.K=FROM:TO:STEP ...\n"
            "                           walk a grid of variants, record the settled steps\n"
            "                           (bifurcation diagrams); 'sweep --help'\n"
            "  engines                  list the engines with their default time step\n"
            "  keys                     list every scenario section and key with its unit\n"
            "  help                     this text\n"
            "\n"
            "Exit status: 0 when the simulation ran (whether the walker walked, fell or\n"
            "diverged: that is the result), 2 for bad arguments or a bad scenario (the\n"
            "message names file, line and key; nothing is written), 1 when the tool\n"
            "itself failed (an output could not be written).\n");
}

static void usage_run(FILE *f)
{
    fprintf(f,
            "usage: walkbench run SCENARIO [--engine NAME] [--set SECTION.KEY=VALUE]...\n"
            "                     [--time T | --steps N] [--dt H] [--stepper NAME] [--iterations N]\n"
            "                     [--out DIR] [--json]\n"
            "\n"
            "  --engine NAME   engine to run (default: reference); see 'walkbench engines'\n"
            "  --set S.K=V     override one scenario key, e.g. --set model.gamma=0.015\n"
            "                  (repeatable; applied after the file, validated the same way)\n"
            "  --time T        simulated time limit [s] (default: the scenario's [run] time)\n"
            "  --steps N       stop after N heel strikes (default: the scenario's [run] steps)\n"
            "  --dt H          fixed time step [s] of a fixed-step engine (default: the\n"
            "                  engine's documented one; not for the adaptive reference)\n"
            "  --stepper NAME  an ODE engine's stepper: world (dWorldStep, default) or\n"
            "                  quick (dWorldQuickStep)\n"
            "  --iterations N  iterations of an iterative constraint solver (Bullet: 20 by\n"
            "                  default; ODE's quick stepper: 100)\n"
            "  --out DIR       write DIR/trajectory.csv (t, q, qdot, N and f per foot,\n"
            "                  roles, events), DIR/steps.csv and DIR/summary.json, each\n"
            "                  atomically; DIR is created if missing\n"
            "  --json          print the result as one JSON object instead of a summary\n"
            "\n"
            "The result: whether and why the walker fell, heel strikes, the gait period\n"
            "(1, 2, 4, 8 steps; 0 = aperiodic), and over the last full gait cycle the mean\n"
            "step length [m], step period [s], speed [m/s], peak normal and friction force\n"
            "[N], double-support time [s] and slip; with the wall time and the engine's\n"
            "statistics.  A progress bar is drawn on stderr when it is a terminal.\n"
            "\n"
            "Scenario keys:\n");
    wb_scenario_print_keys(f);
}

/* ---- progress bar -------------------------------------------------------- */

static void progress(void *user, double frac)
{
    (void)user;
    const int width = 40, n = (int)(frac * width + 0.5);
    fprintf(stderr, "\r[");
    for (int i = 0; i < width; ++i) fputc(i < n ? '#' : ' ', stderr);
    fprintf(stderr, "] %3.0f%%", 100.0 * frac);
    if (frac >= 1.0) fprintf(stderr, "\n");
    fflush(stderr);
}

/* ---- run ------------------------------------------------------------------ */

typedef struct sink {
    wb_atomic traj;
    int open;
} sink;

static void on_sample(void *user, const wb_sample *s)
{
    sink *k = user;
    if (k->open) wb_sample_csv_row(k->traj.f, s);
}

static void print_summary(const wb_desc *d, const wb_result *r)
{
    const wb_gait_summary *s = &r->summary;
    printf("walkbench: %s on %s\n", d->name, r->engine);
    if (r->diverged)
        printf("  DIVERGED: %s\n", r->diverge_reason);
    if (r->fell)
        printf("  FELL at t = %.4f s: %s\n", r->fall_time, r->fall_reason);
    printf("  simulated %.3f s: %d heel strikes, %d complete steps, ", r->sim_time,
           r->strikes, r->gait.nsteps);
    if (s->period)
        printf("period-%d gait\n", s->period);
    else
        printf("no periodic gait found (tolerance %g)\n", d->run.period_tol);
    if (s->cycle_steps > 0) {
        printf("  over the last %d step%s:\n", s->cycle_steps, s->cycle_steps > 1 ? "s" : "");
        printf("    step length    %.6f m      step period  %.6f s\n", s->step_length, s->step_period);
        printf("    speed          %.6f m/s    hip speed    %.6f m/s\n", s->speed, s->hip_speed);
        printf("    peak normal    %.3f N      peak friction %.3f N\n", s->peak_normal, s->peak_friction);
        printf("    double support %.6f s      slip: %s\n", s->double_support, s->slipped ? "yes" : "no");
    }
    printf("  wall %.4f s (%.0fx real time)", r->wall_time,
           r->wall_time > 0 ? r->sim_time / r->wall_time : 0.0);
    for (int i = 0; i < r->nstats; ++i)
        printf("%s%s %g", i ? ", " : "; ", r->stats[i].name, r->stats[i].value);
    printf("\n");
}

static int cmd_run(int argc, char **argv)
{
    static const struct option opts[] = {
        {"engine", required_argument, 0, 'e'}, {"set", required_argument, 0, 's'},
        {"time", required_argument, 0, 't'},   {"steps", required_argument, 0, 'n'},
        {"dt", required_argument, 0, 'd'},     {"out", required_argument, 0, 'o'},
        {"json", no_argument, 0, 'j'},         {"help", no_argument, 0, 'h'},
        {"stepper", required_argument, 0, 'S'}, {"iterations", required_argument, 0, 'I'},
        {0, 0, 0, 0}};
    const char *engine = "reference", *out = NULL, *stepper = NULL;
    const char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0, json = 0;
    double time = 0.0, dt = 0.0;
    long steps = -1, iterations = 0;
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        char *end = NULL;
        switch (c) {
        case 'e': engine = optarg; break;
        case 's': sets[nsets++] = optarg; break;
        case 't':
            time = strtod(optarg, &end);
            if (*optarg == '\0' || *end || !(time > 0) || !isfinite(time)) {
                fprintf(stderr, "walkbench run: --time %s: expected a time > 0 s\n", optarg);
                free(sets);
                return EXIT_INPUT;
            }
            break;
        case 'n':
            steps = strtol(optarg, &end, 10);
            if (*optarg == '\0' || *end || steps < 0 || steps > 1000000000L) {
                fprintf(stderr, "walkbench run: --steps %s: expected a whole number >= 0\n", optarg);
                free(sets);
                return EXIT_INPUT;
            }
            break;
        case 'd':
            dt = strtod(optarg, &end);
            if (*optarg == '\0' || *end || !(dt > 0) || !isfinite(dt)) {
                fprintf(stderr, "walkbench run: --dt %s: expected a time step > 0 s\n", optarg);
                free(sets);
                return EXIT_INPUT;
            }
            break;
        case 'o': out = optarg; break;
        case 'S': stepper = optarg; break;
        case 'I':
            iterations = strtol(optarg, &end, 10);
            if (*optarg == '\0' || *end || iterations < 1 || iterations > 100000) {
                fprintf(stderr, "walkbench run: --iterations %s: expected a whole number from 1 to 100000\n", optarg);
                free(sets);
                return EXIT_INPUT;
            }
            break;
        case 'j': json = 1; break;
        case 'h': usage_run(stdout); free(sets); return 0;
        default: usage_run(stderr); free(sets); return EXIT_INPUT;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "walkbench run: expected exactly one SCENARIO file (see 'walkbench run --help')\n");
        free(sets);
        return EXIT_INPUT;
    }
    if (time > 0 && steps >= 0) {
        fprintf(stderr, "walkbench run: give --time or --steps, not both\n");
        free(sets);
        return EXIT_INPUT;
    }
    const wb_engine_ops *e = wb_engine_find(engine);
    if (!e) {
        fprintf(stderr, "walkbench run: --engine %s: unknown engine; 'walkbench engines' lists them\n", engine);
        free(sets);
        return EXIT_INPUT;
    }
    if (dt > 0 && e->default_dt == 0) {
        fprintf(stderr, "walkbench run: --dt: engine %s is adaptive and takes no fixed step\n", engine);
        free(sets);
        return EXIT_INPUT;
    }
    int variant = 0;
    if (stepper) {
        variant = -1;
        for (int i = 0; e->variants && e->variants[i]; ++i)
            if (!strcmp(e->variants[i], stepper)) variant = i;
        if (variant < 0) {
            fprintf(stderr, "walkbench run: --stepper %s: engine %s has %s\n", stepper, engine,
                    e->variants ? "the steppers listed by 'walkbench engines'" : "no stepper choice");
            free(sets);
            return EXIT_INPUT;
        }
    }
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(argv[optind], sets, nsets, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        free(sets);
        return EXIT_INPUT;
    }
    free(sets);

    sink k = {0};
    char path[4096];
    if (out) {
        if (wb_mkdirs(out, &err) != WB_OK) {
            fprintf(stderr, "walkbench run: %s\n", err.msg);
            return EXIT_FAIL;
        }
        snprintf(path, sizeof path, "%s/trajectory.csv", out);
        if (wb_atomic_open(&k.traj, path, &err) != WB_OK) {
            fprintf(stderr, "walkbench run: %s\n", err.msg);
            return EXIT_FAIL;
        }
        k.open = 1;
        wb_sample_csv_header(k.traj.f);
    }
    wb_run_opts ro = wb_run_opts_default();
    ro.time = time;
    if (steps >= 0) {
        ro.steps = (int)steps;
        ro.time = 1e9; /* until the steps are done or it falls */
    }
    ro.on_sample = on_sample;
    ro.user = &k;
    if (isatty(STDERR_FILENO)) ro.on_progress = progress;
    wb_engine_opts eo = {.dt = dt, .variant = variant, .iterations = (int)iterations};
    wb_result r;
    const int rrc = wb_run(&d, e, &eo, &ro, &r, &err);
    if (rrc != WB_OK) {
        fprintf(stderr, "walkbench run: %s\n", err.msg);
        if (k.open) wb_atomic_abort(&k.traj);
        if (out) rmdir(out); /* only if we made it and it is empty */
        return rrc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
    }
    int rc = 0;
    cJSON *j = wb_result_json(&d, &r, 10);
    if (!j) {
        fprintf(stderr, "walkbench run: out of memory\n");
        rc = EXIT_FAIL;
    }
    if (out && rc == 0) {
        wb_atomic steps_f;
        int ok = wb_atomic_commit(&k.traj, &err) == WB_OK;
        k.open = 0;
        snprintf(path, sizeof path, "%s/steps.csv", out);
        if (ok && (ok = wb_atomic_open(&steps_f, path, &err) == WB_OK)) {
            wb_steps_csv(steps_f.f, &r);
            ok = wb_atomic_commit(&steps_f, &err) == WB_OK;
        }
        snprintf(path, sizeof path, "%s/summary.json", out);
        if (ok) ok = wb_write_json(path, j, &err) == WB_OK;
        if (!ok) {
            fprintf(stderr, "walkbench run: %s\n", err.msg);
            rc = EXIT_FAIL;
        }
    }
    if (k.open) wb_atomic_abort(&k.traj);
    if (rc == 0) {
        if (json) {
            char *text = cJSON_Print(j);
            if (text) puts(text);
            free(text);
        } else {
            print_summary(&d, &r);
        }
    }
    cJSON_Delete(j);
    wb_result_free(&r);
    return rc;
}

static void usage_bench(FILE *f)
{
    fprintf(f,
            "usage: walkbench bench [SCENARIO...] [--engines LIST] [--dt LIST] [--time T]\n"
            "                       [--jobs J] [--out DIR]\n"
            "\n"
            "Runs each scenario (default: scenarios/table1.ini and scenarios/table2.ini) on\n"
            "every engine and mode, each fixed-step engine at its documented dt and at\n"
            "0.25, 0.5, 2, 5, 10 and 20 times it, and compares every run with the reference\n"
            "core on the same scenario.\n"
            "\n"
            "  --engines LIST  comma-separated engines (default: all; the reference is\n"
            "                  always run, as the yardstick)\n"
            "  --dt LIST       comma-separated time steps [s] for every fixed-step engine,\n"
            "                  instead of the ladder\n"
            "  --time T        simulated seconds per run (default 20)\n"
            "  --jobs J        runs in parallel (default: the number of cores)\n"
            "  --out DIR       output directory (default bench-out)\n"
            "\n"
            "Writes DIR/results.csv and DIR/results.json (one row per run: verdict, gait\n"
            "period, step length, period, speed, peak forces, double support, slip, each\n"
            "one's relative error from the reference, the native contacts' RMS distance\n"
            "from the law, wall time and real-time factor), plots as PNG and SVG, and\n"
            "DIR/report.md and a self-contained DIR/report.html ending in a recommendation.\n"
            "Exit status 0 when the harness ran, whatever the walkers did; 2 for bad\n"
            "arguments or a bad scenario; 1 when an output cannot be written.\n");
}

/* Splits a comma-separated list in place; returns the count (max n). */
static int split_list(char *s, char **out, int n)
{
    int k = 0;
    for (char *tok = strtok(s, ","); tok && k < n; tok = strtok(NULL, ",")) out[k++] = tok;
    return k;
}

static int cmd_bench(int argc, char **argv)
{
    static const struct option opts[] = {
        {"engines", required_argument, 0, 'e'}, {"dt", required_argument, 0, 'd'},
        {"time", required_argument, 0, 't'},    {"jobs", required_argument, 0, 'j'},
        {"out", required_argument, 0, 'o'},     {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0}};
    char *engines_arg = NULL, *dt_arg = NULL;
    const char *out = "bench-out";
    double time = 20.0;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        char *end = NULL;
        switch (c) {
        case 'e': engines_arg = optarg; break;
        case 'd': dt_arg = optarg; break;
        case 't':
            time = strtod(optarg, &end);
            if (*optarg == '\0' || *end || !(time > 0) || !isfinite(time)) {
                fprintf(stderr, "walkbench bench: --time %s: expected a time > 0 s\n", optarg);
                return EXIT_INPUT;
            }
            break;
        case 'j':
            jobs = strtol(optarg, &end, 10);
            if (*optarg == '\0' || *end || jobs < 1 || jobs > 256) {
                fprintf(stderr, "walkbench bench: --jobs %s: expected a whole number from 1 to 256\n", optarg);
                return EXIT_INPUT;
            }
            break;
        case 'o': out = optarg; break;
        case 'h': usage_bench(stdout); return 0;
        default: usage_bench(stderr); return EXIT_INPUT;
        }
    }
    if (jobs < 1) jobs = 1;
    static const char *const default_scenarios[] = {"scenarios/table1.ini", "scenarios/table2.ini"};
    const char *const *scen = default_scenarios;
    int nscen = 2;
    if (optind < argc) {
        scen = (const char *const *)(argv + optind);
        nscen = argc - optind;
    }
    const wb_engine_ops *engines[64];
    int ne = 0;
    engines[ne++] = wb_engine_find("reference");
    if (engines_arg) {
        char *names[64];
        const int n = split_list(engines_arg, names, 64);
        for (int i = 0; i < n; ++i) {
            const wb_engine_ops *e = wb_engine_find(names[i]);
            if (!e) {
                fprintf(stderr, "walkbench bench: --engines: unknown engine '%s'; 'walkbench engines' lists them\n", names[i]);
                return EXIT_INPUT;
            }
            if (e != engines[0] && ne < 64) engines[ne++] = e;
        }
    } else {
        for (int i = 0; wb_engine_at(i) && ne < 64; ++i)
            if (wb_engine_at(i) != engines[0]) engines[ne++] = wb_engine_at(i);
    }
    double dts[64];
    int ndts = 0;
    if (dt_arg) {
        char *items[64];
        const int n = split_list(dt_arg, items, 64);
        for (int i = 0; i < n; ++i) {
            char *end = NULL;
            dts[ndts] = strtod(items[i], &end);
            if (*end || !(dts[ndts] > 0) || !isfinite(dts[ndts])) {
                fprintf(stderr, "walkbench bench: --dt: '%s' is not a time step > 0 s\n", items[i]);
                return EXIT_INPUT;
            }
            ndts++;
        }
    }
    wb_bench_plan plan = {scen, nscen, engines, ne, ndts ? dts : NULL, ndts, time, (int)jobs, out,
                          isatty(STDERR_FILENO)};
    wb_error err = {{0}};
    const int rc = wb_bench_run(&plan, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench bench: %s\n", err.msg);
        return rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
    }
    fprintf(stderr, "walkbench bench: wrote %s/report.html, report.md, results.csv, results.json\n", out);
    return 0;
}

static void usage_sweep(FILE *f)
{
    fprintf(f,
            "usage: walkbench sweep SCENARIO --vary SECTION.KEY=FROM:TO:STEP [--vary ...]\n"
            "                       [--engine E] [--steps N] [--discard M] [--continue]\n"
            "                       [--jobs J] [--out DIR] [--json]\n"
            "\n"
            "Walks the scenario at every point of the grid (up to %d varied keys, FROM to\n"
            "TO inclusive) for N heel strikes (default 60) on engine E (default reference),\n"
            "and records the steps after the first M strikes (default 40): step length and\n"
            "inter-leg angle at each heel strike, with each point's gait period, step\n"
            "length, period, speed, peak forces, and whether it fell.\n"
            "\n"
            "  --continue   start each point from the previous point's settled state (the\n"
            "               state 50 ms after its N-th heel strike) instead of the\n"
            "               scenario's, as a bifurcation study walks along the slope; the\n"
            "               first varied key is the direction, every combination of the\n"
            "               others an independent chain.  A point that falls hands the\n"
            "               next one the scenario's initial state.\n"
            "  --jobs J     points (or chains) in parallel (default: the number of cores);\n"
            "               the results do not depend on it\n"
            "  --out DIR    write DIR/sweep.csv (one row per point and recorded step, the\n"
            "               varied keys first), DIR/sweep.json and the diagram\n"
            "               DIR/sweep.png and .svg (step length at heel strike against the\n"
            "               first varied key: the paper's Figs. 13-15)\n"
            "  --json       print sweep.json on stdout instead of a table\n"
            "\n"
            "Under MPI (mpirun -n N walkbench sweep ...) the chains (or points) are split\n"
            "across the ranks, each running its share in its own process, and rank 0\n"
            "gathers one result set identical to a serial run's and writes it.\n",
            WB_SWEEP_MAX_VARY);
}

static int sweep_and_report(wb_sweep_plan *plan, const char *out, int json);

static int cmd_sweep(int argc, char **argv)
{
    static const struct option opts[] = {
        {"vary", required_argument, 0, 'v'},  {"engine", required_argument, 0, 'e'},
        {"steps", required_argument, 0, 'n'}, {"discard", required_argument, 0, 'm'},
        {"continue", no_argument, 0, 'c'},    {"jobs", required_argument, 0, 'j'},
        {"out", required_argument, 0, 'o'},   {"json", no_argument, 0, 'J'},
        {"help", no_argument, 0, 'h'},        {0, 0, 0, 0}};
    wb_sweep_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.steps = 60;
    plan.discard = 40;
    plan.jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
    const char *engine = "reference", *out = NULL;
    int json = 0, c;
    wb_error err = {{0}};
    optind = 1;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        char *end = NULL;
        long v;
        switch (c) {
        case 'v':
            if (plan.nvary == WB_SWEEP_MAX_VARY) {
                fprintf(stderr, "walkbench sweep: at most %d --vary\n", WB_SWEEP_MAX_VARY);
                return EXIT_INPUT;
            }
            if (wb_vary_parse(optarg, &plan.vary[plan.nvary], &err) != WB_OK) {
                fprintf(stderr, "walkbench sweep: %s\n", err.msg);
                return EXIT_INPUT;
            }
            plan.nvary++;
            break;
        case 'e': engine = optarg; break;
        case 'n':
        case 'm':
        case 'j':
            v = strtol(optarg, &end, 10);
            if (*optarg == '\0' || *end || v < (c == 'm' ? 0 : 1) || v > 100000) {
                fprintf(stderr, "walkbench sweep: --%s %s: expected a whole number\n",
                        c == 'n' ? "steps" : c == 'm' ? "discard" : "jobs", optarg);
                return EXIT_INPUT;
            }
            if (c == 'n') plan.steps = (int)v;
            else if (c == 'm') plan.discard = (int)v;
            else plan.jobs = (int)v;
            break;
        case 'c': plan.cont = 1; break;
        case 'o': out = optarg; break;
        case 'J': json = 1; break;
        case 'h': usage_sweep(stdout); return 0;
        default: usage_sweep(stderr); return EXIT_INPUT;
        }
    }
    if (optind != argc - 1 || plan.nvary == 0) {
        fprintf(stderr, "walkbench sweep: expected one SCENARIO and at least one --vary (see 'walkbench sweep --help')\n");
        return EXIT_INPUT;
    }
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
    plan.engine = wb_engine_find(engine);
    if (!plan.engine) {
        fprintf(stderr, "walkbench sweep: --engine %s: unknown engine; 'walkbench engines' lists them\n", engine);
        return EXIT_INPUT;
    }
    wb_desc d;
    if (wb_scenario_load(argv[optind], NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return EXIT_INPUT;
    }
    plan.base = &d;
    plan.progress = isatty(STDERR_FILENO);
    plan.mpi_size = 1;
    if (wb_sweep_under_mpi()) {
        MPI_Init(NULL, NULL);
        MPI_Comm_rank(MPI_COMM_WORLD, &plan.mpi_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &plan.mpi_size);
        plan.progress = 0;
    }
    const int rc = sweep_and_report(&plan, out, json);
    if (wb_sweep_under_mpi()) MPI_Finalize();
    return rc;
}

static int sweep_and_report(wb_sweep_plan *plan_in, const char *out, int json)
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
        return rc == WB_OK ? 0 : EXIT_FAIL;
    }
    if (rc == WB_OK && out) rc = wb_sweep_write(&plan, points, out, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench sweep: %s\n", err.msg);
        free(points);
        return rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
    }
    if (json) {
        cJSON *j = wb_sweep_json(&plan, points);
        char *text = j ? cJSON_Print(j) : NULL;
        if (text) puts(text);
        free(text);
        cJSON_Delete(j);
    } else {
        for (int k = 0; k < plan.nvary; ++k) printf("%-16s ", plan.vary[k].key);
        printf("%-8s %-6s %-12s %-12s %s\n", "verdict", "gait", "length [m]", "period [s]", "recorded step lengths [m]");
        for (int i = 0; i < n; ++i) {
            const wb_sweep_point *pt = &points[i];
            for (int k = 0; k < plan.nvary; ++k) printf("%-16.6g ", pt->value[k]);
            printf("%-8s P%-5d %-12.6f %-12.6f", pt->fell ? "fell" : pt->diverged ? "diverged" : "walks", pt->period,
                   pt->nrec ? pt->step_length : NAN, pt->nrec ? pt->step_period : NAN);
            for (int r = 0; r < pt->nrec && r < 8; ++r) printf(" %.5f", pt->rec_length[r]);
            printf("%s\n", pt->nrec > 8 ? " ..." : "");
        }
    }
    free(points);
    return 0;
}

static void usage_fixedpoint(FILE *f)
{
    fprintf(f,
            "usage: walkbench fixedpoint SCENARIO [--period N] [--engine E]\n"
            "                            [--vary SECTION.KEY=FROM:TO:STEP] [--json]\n"
            "\n"
            "Finds the period-N gait (default 1) as a fixed point of the step-to-step map\n"
            "by Newton's method, from the scenario walked 40 steps: the map takes the\n"
            "state %g s after a heel strike, without x0, to the same point of the next\n"
            "step, the legs relabelled after each step for the symmetric walker.  The\n"
            "Jacobian is by central differences; the Floquet multipliers are its\n"
            "eigenvalues (LAPACK); one of them is 0 on this section (the flow's own\n"
            "direction).  The gait is stable when every multiplier is inside the unit\n"
            "circle.\n"
            "\n"
            "The orbit found is reported with its least period (a period-1 gait solved\n"
            "with --period 3 is reported as period 1).  Exit status 1 when no fixed\n"
            "point is found, 2 for bad input.\n"
            "\n"
            "  --vary S.K=FROM:TO:STEP  continue the fixed point along the key, each\n"
            "               value from the last one's fixed point, and report every period\n"
            "               doubling (a multiplier through -1), fold (through +1) and\n"
            "               Neimark-Sacker bifurcation (a complex pair through the unit\n"
            "               circle), its parameter value located by bisection\n"
            "  --json       print a JSON object: period, step_length_m, step_period_s,\n"
            "               multipliers ([re, im] each), stable, residual, iterations (an\n"
            "               array of them, and the events, with --vary)\n",
            WB_FP_DELAY);
}

static cJSON *fp_json(const wb_fixedpoint *fp, int n)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "period", fp->period);
    cJSON_AddNumberToObject(o, "requested_period", n);
    cJSON_AddBoolToObject(o, "converged", fp->converged);
    if (!fp->converged) cJSON_AddStringToObject(o, "why", fp->why);
    cJSON_AddNumberToObject(o, "iterations", fp->iterations);
    cJSON_AddNumberToObject(o, "residual", fp->residual);
    if (fp->converged) {
        cJSON_AddNumberToObject(o, "step_length_m", fp->step_length);
        cJSON_AddNumberToObject(o, "step_period_s", fp->step_period);
        cJSON *m = cJSON_AddArrayToObject(o, "multipliers");
        for (int i = 0; i < WB_FP_DIM; ++i) {
            const double v[2] = {fp->mult_re[i], fp->mult_im[i]};
            cJSON_AddItemToArray(m, cJSON_CreateDoubleArray(v, 2));
        }
        cJSON_AddNumberToObject(o, "largest_multiplier_modulus", fp->max_mult);
        cJSON_AddBoolToObject(o, "stable", fp->stable);
        cJSON *st = cJSON_AddArrayToObject(o, "section_state");
        for (int i = 0; i < WB_FP_DIM; ++i) cJSON_AddItemToArray(st, cJSON_CreateNumber(fp->s[i]));
    } else {
        cJSON_AddNullToObject(o, "step_length_m");
        cJSON_AddNullToObject(o, "step_period_s");
        cJSON_AddNullToObject(o, "multipliers");
        cJSON_AddBoolToObject(o, "stable", 0);
    }
    return o;
}

/* The continuation's points and events, printed as they come (text) or
 * collected (JSON). */
typedef struct fp_cont_out {
    const char *key;
    int n, json;
    cJSON *pts, *evs;
} fp_cont_out;

static void fp_cont_point(void *user, double v, const wb_fixedpoint *fp)
{
    fp_cont_out *o = user;
    cJSON *pj = fp_json(fp, o->n);
    cJSON_AddNumberToObject(pj, o->key, v);
    cJSON_AddItemToArray(o->pts, pj);
    if (o->json) return;
    char per[32] = "";
    if (fp->converged && fp->period != o->n) snprintf(per, sizeof per, "  (period %d)", fp->period);
    printf("%s = %-10.6g %s  L %.6f m  T %.6f s  |mult| %.5f  %s%s\n", o->key, v,
           fp->converged ? "converged" : "no fixed point", fp->converged ? fp->step_length : NAN,
           fp->converged ? fp->step_period : NAN, fp->converged ? fp->max_mult : NAN,
           fp->converged ? (fp->stable ? "stable" : "unstable") : fp->why, per);
}

static void fp_cont_event(void *user, const wb_bifurcation *b)
{
    fp_cont_out *o = user;
    cJSON *ev = cJSON_CreateObject();
    cJSON_AddStringToObject(ev, "kind", wb_bif_name(b->kind));
    cJSON_AddNumberToObject(ev, o->key, b->value);
    cJSON_AddNumberToObject(ev, "bracket", b->hi - b->lo);
    cJSON_AddNumberToObject(ev, "bisections", b->bisections);
    for (int k = 0; k < 2; ++k) {
        const double m[2] = {b->re[k], b->im[k]};
        cJSON_AddItemToObject(ev, k ? "multiplier_after" : "multiplier_before", cJSON_CreateDoubleArray(m, 2));
    }
    static const char *const jump[] = {NULL, "multiplier", "orbit"};
    if (b->jump == WB_JUMP_NONE) cJSON_AddNullToObject(ev, "jump");
    else cJSON_AddStringToObject(ev, "jump", jump[b->jump]);
    cJSON_AddItemToArray(o->evs, ev);
    if (o->json) return;
    static const char *const what[] = {"period doubling", "fold", "Neimark-Sacker bifurcation"};
    static const char *const how[] = {"", ": it jumps across the circle (the map is not smooth there)",
                                      ": not a bifurcation, Newton reached another orbit there"};
    printf("  %s at %s = %.6g (bracket %.2g), multiplier %.5f%+.5fi -> %.5f%+.5fi%s\n", what[b->kind], o->key,
           b->value, b->hi - b->lo, b->re[0], b->im[0], b->re[1], b->im[1], how[b->jump]);
}

static int cmd_fixedpoint(int argc, char **argv)
{
    static const struct option opts[] = {
        {"period", required_argument, 0, 'p'}, {"engine", required_argument, 0, 'e'},
        {"vary", required_argument, 0, 'v'},   {"json", no_argument, 0, 'J'},
        {"help", no_argument, 0, 'h'},         {0, 0, 0, 0}};
    int n = 1, json = 0, have_vary = 0, c;
    const char *engine = "reference";
    wb_vary vary;
    wb_error err = {{0}};
    optind = 1;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        char *end = NULL;
        switch (c) {
        case 'p': {
            errno = 0;
            const long v = strtol(optarg, &end, 10); /* checked as a long: a cast first wraps 2^32 + 1 to 1 */
            if (*optarg == '\0' || *end || errno == ERANGE || v < 1 || v > 16) {
                fprintf(stderr, "walkbench fixedpoint: --period %s: expected 1 to 16\n", optarg);
                return EXIT_INPUT;
            }
            n = (int)v;
            break;
        }
        case 'e': engine = optarg; break;
        case 'v':
            if (wb_vary_parse(optarg, &vary, &err) != WB_OK) {
                fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
                return EXIT_INPUT;
            }
            have_vary = 1;
            break;
        case 'J': json = 1; break;
        case 'h': usage_fixedpoint(stdout); return 0;
        default: usage_fixedpoint(stderr); return EXIT_INPUT;
        }
    }
    if (optind != argc - 1) {
        fprintf(stderr, "walkbench fixedpoint: expected one SCENARIO (see 'walkbench fixedpoint --help')\n");
        return EXIT_INPUT;
    }
    const wb_engine_ops *e = wb_engine_find(engine);
    if (!e) {
        fprintf(stderr, "walkbench fixedpoint: --engine %s: unknown engine\n", engine);
        return EXIT_INPUT;
    }
    wb_desc d;
    if (wb_scenario_load(argv[optind], NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return EXIT_INPUT;
    }
    if (!have_vary) {
        wb_fixedpoint fp;
        const int rc = wb_fp_solve(&d, e, n, NULL, &fp, &err);
        if (rc != WB_OK) { /* bad input (2), or the engine failed (1) */
            fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
            return rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
        }
        if (json) {
            cJSON *j = fp_json(&fp, n);
            char *text = cJSON_Print(j);
            puts(text);
            free(text);
            cJSON_Delete(j);
        } else if (!fp.converged) {
            printf("no period-%d fixed point: %s\n", n, fp.why);
        } else {
            printf("period-%d fixed point after %d Newton iterations, residual %.2e\n", fp.period, fp.iterations,
                   fp.residual);
            if (fp.period != n)
                printf("  (solved as a period-%d orbit: its least period is %d)\n", n, fp.period);
            printf("  step length %.9f m, step period %.9f s\n", fp.step_length, fp.step_period);
            printf("  Floquet multipliers:");
            for (int i = 0; i < WB_FP_DIM; ++i) printf(" %.5f%+.5fi", fp.mult_re[i], fp.mult_im[i]);
            printf("\n  %s (largest |multiplier| %.5f)\n", fp.stable ? "stable" : "unstable", fp.max_mult);
        }
        return fp.converged ? 0 : EXIT_FAIL; /* no fixed point found: the solver failed */
    }
    /* continuation along the key (studies/continuation.h) */
    cJSON *out = cJSON_CreateObject();
    cJSON_AddStringToObject(out, "key", vary.key);
    fp_cont_out co = {vary.key, n, json, cJSON_AddArrayToObject(out, "points"), cJSON_AddArrayToObject(out, "events")};
    const wb_cont_plan cp = {.base = &d, .engine = e, .period = n, .vary = vary,
                             .on_point = fp_cont_point, .on_event = fp_cont_event, .user = &co};
    wb_cont_result cr;
    const int rc = wb_continue(&cp, &cr, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench fixedpoint: --vary %s\n", err.msg);
        cJSON_Delete(out);
        return rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
    }
    if (json) {
        char *text = cJSON_Print(out);
        puts(text);
        free(text);
    }
    cJSON_Delete(out);
    return 0;
}

static int cmd_paper(int argc, char **argv)
{
    static const struct option opts[] = {{"out", required_argument, 0, 'o'}, {"jobs", required_argument, 0, 'j'},
                                         {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    const char *out = "paper-out";
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    if (jobs < 1) jobs = 1;
    int c;
    optind = 1;
    while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
        if (c == 'o') out = optarg;
        else if (c == 'j') {
            char *end = NULL;
            jobs = strtol(optarg, &end, 10);
            if (*optarg == '\0' || *end || jobs < 1 || jobs > 256) {
                fprintf(stderr, "walkbench paper: --jobs %s: expected a whole number from 1 to 256\n", optarg);
                return EXIT_INPUT;
            }
        } else if (c == 'h') {
            printf("usage: walkbench paper [--out DIR] [--jobs J]\n\n"
                   "Runs every study of Qi, Wang & Li (2010) on the reference core from the scenarios in\n"
                   "scenarios/ — stiffness and damping (Figs. 8-11), friction pairs (Fig. 12), slope\n"
                   "diagrams for four k, three c and three friction pairs (Figs. 13-15), Table IV — with\n"
                   "fixed points, Floquet multipliers and continuation sweeps; checks the headline claims\n"
                   "on every forced engine; compares the stiff-contact limit with Garcia et al.'s\n"
                   "rigid simplest walker (scenarios/garcia.ini); and writes DIR/paper.md,\n"
                   "DIR/paper.html and DIR/paper.json (default paper-out) with the plots and, for each claim of\n"
                   "MODEL.md §9, the numbers and whether it holds.  Nothing in the model is\n"
                   "adjusted to agree.  --jobs J runs the independent studies (slope diagrams,\n"
                   "doubling slopes, the forced engines' runs) in J worker processes (default: the\n"
                   "number of cores); the report is the same for any J.\n");
            return 0;
        } else {
            fprintf(stderr, "usage: walkbench paper [--out DIR] [--jobs J]\n");
            return EXIT_INPUT;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "walkbench paper: takes no SCENARIO (it runs the paper's own)\n");
        return EXIT_INPUT;
    }
    wb_paper_plan plan = {"scenarios", out, (int)jobs, isatty(STDERR_FILENO)};
    wb_error err = {{0}};
    const int rc = wb_paper_run(&plan, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench paper: %s\n", err.msg);
        return rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
    }
    fprintf(stderr, "walkbench paper: wrote %s/paper.md, paper.html and paper.json\n", out);
    return 0;
}

static int cmd_engines(void)
{
    printf("%-18s %-10s %s\n", "engine", "default dt", "description");
    for (int i = 0; wb_engine_at(i); ++i) {
        const wb_engine_ops *e = wb_engine_at(i);
        char dt[32];
        if (e->default_dt > 0)
            snprintf(dt, sizeof dt, "%g s", e->default_dt);
        else
            snprintf(dt, sizeof dt, "adaptive");
        printf("%-18s %-10s %s", e->name, dt, e->summary);
        for (int k = 0; e->variants && e->variants[k]; ++k)
            printf("%s%s", k ? "|" : "; --stepper ", e->variants[k]);
        printf("\n");
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage_main(stderr);
        return EXIT_INPUT;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "run")) return cmd_run(argc - 1, argv + 1);
    if (!strcmp(cmd, "engines")) return cmd_engines();
    if (!strcmp(cmd, "bench")) return cmd_bench(argc - 1, argv + 1);
    if (!strcmp(cmd, "sweep")) return cmd_sweep(argc - 1, argv + 1);
    if (!strcmp(cmd, "fixedpoint")) return cmd_fixedpoint(argc - 1, argv + 1);
    if (!strcmp(cmd, "paper")) return cmd_paper(argc - 1, argv + 1);
    if (!strcmp(cmd, "keys")) {
        wb_scenario_print_keys(stdout);
        return 0;
    }
    if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        usage_main(stdout);
        return 0;
    }
    fprintf(stderr, "walkbench: unknown command '%s'\n\n", cmd);
    usage_main(stderr);
    return EXIT_INPUT;
}
