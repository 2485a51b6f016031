/* bench_run_calls — the C cost of the short runs the Python binding makes.
 *
 * The baseline of bench_python.py (the bar: 1,000 calls of
 * wb.run(d, time=0.1) on the reference within 1.5x their CLI-free cost in
 * C).  Loads the scenario (by wb_scenario_load, as a C program would) and,
 * after a warm-up of as many calls, times CALLS calls, REPS times, each
 * call as python/_walkbench.c's py_run makes it -- a copy of the
 * description with d.run.time = T, wb_run with wb_run_opts_default() --
 * in two modes:
 *   plain       wb_run alone (no sample callback), then wb_result_free;
 *   as-binding  what the binding does in C: every sample collected into a
 *               growable buffer of trajectory rows (wb_sample_row), the
 *               steps' rows (wb_step_row), wb_result_json and
 *               cJSON_PrintUnformatted of it.
 * The two modes' batches alternate, repetition after repetition.  Prints
 * per mode the per-call median and best over the repetitions (wall clock)
 * and the median process CPU time, in microseconds, one line each:
 *   MODE calls N median_us X best_us Y cpu_median_us Z
 * Timings live here, never in tests.
 *
 * usage: build/bench/timing/bench_run_calls [SCENARIO] [--engine NAME]
 *            [--time T] [--calls N] [--reps R] [--mode plain|as-binding|both]
 *   (SCENARIO default scenarios/table1.ini, from the source tree's top;
 *   engine reference, T 0.1 s, N 1000, R 7, both modes; one mode alone is
 *   for counting its instructions: bench_python.py --instructions)
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engines.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

static double now(clockid_t c)
{
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static volatile size_t sink; /* what the calls made, so that none is left out */

/* One call as py_run makes it; as_binding: with what it does after wb_run
 * in C.  Returns nonzero on failure. */
static int call(const wb_desc *desc, const wb_engine_ops *e, double T, int as_binding)
{
    wb_desc *d = malloc(sizeof *d);
    if (!d) return 1;
    *d = *desc;
    d->run.time = T;
    wb_sample_table b = {0};
    wb_run_opts ro = wb_run_opts_default();
    if (as_binding) {
        ro.on_sample = wb_sample_table_add;
        ro.user = &b;
    }
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, e, &ro, &r, &err) != WB_OK) {
        fprintf(stderr, "bench_run_calls: %s: %s\n", e->name, err.msg);
        free(d);
        free(b.v);
        return 1;
    }
    int rc = 0;
    if (as_binding) {
        double *steps = calloc((size_t)(r.gait.nsteps ? r.gait.nsteps : 1), WB_STEP_COLS * sizeof *steps);
        for (int j = 0; steps && j < r.gait.nsteps; ++j) wb_step_row(&r, j, steps + (size_t)j * WB_STEP_COLS);
        cJSON *j = wb_result_json(d, &r, 10);
        char *text = j ? cJSON_PrintUnformatted(j) : NULL;
        rc = !steps || !text || b.oom;
        if (text) sink += strlen(text) + b.n;
        free(text);
        cJSON_Delete(j);
        free(steps);
    } else {
        sink += (size_t)r.gait.nsteps;
    }
    wb_result_free(&r);
    free(d);
    free(b.v);
    return rc;
}

static void print(const char *mode, int calls, double *wall, double *cpu, int reps)
{
    qsort(wall, (size_t)reps, sizeof *wall, cmp_double);
    qsort(cpu, (size_t)reps, sizeof *cpu, cmp_double);
    printf("%-10s calls %d median_us %.3f best_us %.3f cpu_median_us %.3f\n", mode, calls, wall[reps / 2], wall[0],
           cpu[reps / 2]);
}

/* The modes' batches in turn, rep after rep (a load that comes and goes
 * on a shared machine falls on both alike), after a warm-up batch each. */
static int bench(const wb_desc *d, const wb_engine_ops *e, double T, int calls, int reps, int m0, int m1)
{
    double *wall = calloc(2 * (size_t)reps, sizeof *wall), *cpu = calloc(2 * (size_t)reps, sizeof *cpu);
    int rc = !wall || !cpu;
    for (int m = m0; !rc && m <= m1; ++m)
        for (int i = 0; !rc && i < calls; ++i) rc = call(d, e, T, m);
    for (int k = 0; !rc && k < reps; ++k)
        for (int m = m0; !rc && m <= m1; ++m) {
            const double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
            for (int i = 0; !rc && i < calls; ++i) rc = call(d, e, T, m);
            wall[m * reps + k] = (now(CLOCK_MONOTONIC) - w0) / calls * 1e6;
            cpu[m * reps + k] = (now(CLOCK_PROCESS_CPUTIME_ID) - c0) / calls * 1e6;
        }
    if (!rc && m0 == 0) print("plain", calls, wall, cpu, reps);
    if (!rc && m1 == 1) print("as-binding", calls, wall + reps, cpu + reps, reps);
    free(wall);
    free(cpu);
    return rc;
}

int main(int argc, char **argv)
{
    const char *path = "scenarios/table1.ini", *engine = "reference";
    double T = 0.1;
    int calls = 1000, reps = 7, m0 = 0, m1 = 1;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--time") && i + 1 < argc) T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--calls") && i + 1 < argc) calls = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--engine") && i + 1 < argc) engine = argv[++i];
        else if (!strcmp(argv[i], "--mode") && i + 1 < argc) {
            ++i;
            m0 = strcmp(argv[i], "as-binding") ? 0 : 1;
            m1 = strcmp(argv[i], "plain") ? 1 : 0;
        }
        else if (argv[i][0] != '-') path = argv[i];
        else {
            fprintf(stderr, "usage: bench_run_calls [SCENARIO] [--engine NAME] [--time T] [--calls N] [--reps R]"
                            " [--mode plain|as-binding|both]\n");
            return 2;
        }
    }
    if (!(T > 0) || calls < 1 || reps < 1) {
        fprintf(stderr, "bench_run_calls: --time must be > 0, --calls and --reps >= 1\n");
        return 2;
    }
    const wb_engine_ops *e = wb_engine_find(engine);
    if (!e) {
        fprintf(stderr, "bench_run_calls: unknown engine %s\n", engine);
        return 2;
    }
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    printf("# %s on %s, %g simulated s a call, %d calls x %d repetitions after a warm-up, per call\n", path,
           e->name, T, calls, reps);
    return bench(&d, e, T, calls, reps, m0, m1);
}
