/* walkbench bench — the reference core's speed on a scenario.
 *
 * Times the reference core on Table I (or the scenario given) for 10
 * simulated seconds, repeated in one process after a warm-up run, and
 * prints the real-time factor (median and best of the repetitions) with
 * CVODE's statistics.  The bar (issue 2): at least 1000x real time on one
 * core at the default tolerances.  Timings live here, never in tests.
 *
 * usage: bench_reference [SCENARIO] [--time T] [--reps N] [--set S.K=V]...
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "reference/reference.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    const char *path = "scenarios/table1.ini";
    double T = 10.0;
    int reps = 21;
    const char *sets[64];
    int nsets = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--time") && i + 1 < argc) T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--set") && i + 1 < argc && nsets < 64) sets[nsets++] = argv[++i];
        else if (argv[i][0] != '-') path = argv[i];
        else {
            fprintf(stderr, "usage: bench_reference [SCENARIO] [--time T] [--reps N] [--set S.K=V]...\n");
            return 2;
        }
    }
    if (!(T > 0) || reps < 1) {
        fprintf(stderr, "bench_reference: --time must be > 0 and --reps >= 1\n");
        return 2;
    }
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, sets, nsets, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    double *wall = malloc((size_t)(reps + 1) * sizeof *wall);
    wb_result r;
    for (int k = 0; k <= reps; ++k) { /* k = 0 warms caches up, untimed */
        if (wb_run(&d, &wb_engine_reference, NULL, &ro, &r, &err) != WB_OK) {
            fprintf(stderr, "bench_reference: %s\n", err.msg);
            free(wall);
            return 1;
        }
        wall[k] = r.wall_time;
        if (k < reps) wb_result_free(&r);
    }
    qsort(wall + 1, (size_t)reps, sizeof *wall, cmp_double);
    const double median = wall[1 + reps / 2], best = wall[1];
    printf("scenario        %s\n", path);
    printf("simulated       %.3f s (%s%s), rtol %g, atol %g\n", r.sim_time,
           r.fell ? "fell: " : "walking", r.fell ? r.fall_reason : "", d.run.rtol, d.run.atol);
    printf("repetitions     %d (after one warm-up)\n", reps);
    printf("wall median     %.6f s  -> real-time factor %.0fx\n", median, r.sim_time / median);
    printf("wall best       %.6f s  -> real-time factor %.0fx\n", best, r.sim_time / best);
    printf("gait            period-%d, step length %.9f m, step period %.9f s\n",
           r.summary.period, r.summary.step_length, r.summary.step_period);
    printf("CVODE statistics:\n");
    for (int i = 0; i < r.nstats; ++i) printf("  %-16s %.0f\n", r.stats[i].name, r.stats[i].value);
    printf("  %-16s %.2f\n", "steps per sim s", r.nstats ? r.stats[0].value / r.sim_time : NAN);
    wb_result_free(&r);
    free(wall);
    return 0;
}
