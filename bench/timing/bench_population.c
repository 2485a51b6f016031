/* walkbench bench — the speed of the population bench.
 *
 * 32 walkers around Tables I and II (seed 1), every engine and mode at its
 * documented dt for 10 simulated seconds, on two worker processes: what
 * `walkbench bench --population 32` runs.  Prints the wall time, the
 * walkers with a stable gait, and the CPU time of the gaits' search and of
 * the runs.  The bar: the whole within 300 s on this 2-core machine.
 * Timings live here, never in tests.
 *
 * usage: bench_population [OUT [SCENARIO...]]   (default: bench-population-out,
 *        scenarios/table1.ini scenarios/table2.ini; run from the source tree)
 */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engines.h"
#include "harness.h"
#include "walkbench/report.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *out = argc > 1 ? argv[1] : "bench-population-out";
    static const char *const dflt[] = {"scenarios/table1.ini", "scenarios/table2.ini"};
    const char *const *scen = argc > 2 ? (const char *const *)argv + 2 : dflt;
    const int nscen = argc > 2 ? argc - 2 : 2;
    const wb_engine_ops *engines[64];
    const int ne = wb_bench_default_engines(1, engines, 64);
    const wb_bench_plan plan = {.scenarios = scen, .nscenarios = nscen, .engines = engines, .nengines = ne,
                                .time = 10.0, .jobs = 2, .out = out, .population = 32, .seed = 1, .ranks = 1,
                                .retime = WB_PICK_RETIME};
    wb_error err = {{0}};
    const double t0 = now();
    const int rc = wb_bench_run(&plan, &err);
    const double wall = now() - t0;
    if (rc != WB_OK) {
        fprintf(stderr, "bench_population: %s\n", err.msg);
        return 1;
    }
    char path[4200];
    snprintf(path, sizeof path, "%s/results.json", out);
    char *text = NULL;
    size_t n = 0;
    if (wb_read_input(path, WB_OUTPUT_MAX, "results", &text, &n, &err) != WB_OK) {
        fprintf(stderr, "bench_population: %s\n", err.msg);
        return 1;
    }
    cJSON *j = cJSON_ParseWithLength(text, n);
    free(text);
    int stable = 0;
    const cJSON *w;
    cJSON_ArrayForEach(w, cJSON_GetObjectItem(j, "walkers")) stable += cJSON_IsTrue(cJSON_GetObjectItem(w, "stable_gait"));
    cJSON_Delete(j);
    printf("population of 32 (seed 1), %d modes at their documented dt, 10 s each, 2 workers:\n", ne);
    printf("  %d walkers with a stable gait, the engines run on each\n", stable);
    printf("  wall time %.1f s (bar: 300 s) -- %s\n", wall, wall <= 300 ? "met" : "NOT met");
    return wall <= 300 ? 0 : 1;
}
