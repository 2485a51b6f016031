/* walkbench bench — each engine's speed on a scenario.
 *
 * Runs every engine (or those given with --engine) on Table I (or the
 * scenario given) for 10 simulated seconds at its default settings,
 * repeated in one process after a warm-up run, and prints per engine the
 * real-time factor (median and best wall time of the repetitions, and on
 * the median thread CPU time, which a shared virtual machine's stolen time
 * does not inflate), the gait it
 * walked, and its statistics (CVODE's for the reference core).  The bar: the reference core at least 1000x real time on one core at the
 * default tolerances.  Timings live here, never in tests.
 *
 * usage: bench_engines [SCENARIO] [--engine NAME]... [--time T] [--reps N]
 *                      [--set S.K=V]...
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engines.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Runs e reps + 1 times; prints its line.  Returns nonzero on failure. */
static int bench_one(const wb_desc *d, const wb_engine_ops *e, double T, int reps)
{
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    double *wall = malloc((size_t)(reps + 1) * sizeof *wall);
    double *cpu = malloc((size_t)(reps + 1) * sizeof *cpu);
    wb_result r;
    wb_error err = {{0}};
    for (int k = 0; k <= reps; ++k) { /* k = 0 warms caches up, untimed */
        if (wb_run(d, e, &ro, &r, &err) != WB_OK) {
            fprintf(stderr, "bench_engines: %s: %s\n", e->name, err.msg);
            free(wall);
            free(cpu);
            return 1;
        }
        wall[k] = r.wall_time;
        cpu[k] = r.cpu_time;
        if (k < reps) wb_result_free(&r);
    }
    qsort(wall + 1, (size_t)reps, sizeof *wall, cmp_double);
    qsort(cpu + 1, (size_t)reps, sizeof *cpu, cmp_double);
    const double median = wall[1 + reps / 2], best = wall[1], cpu_median = cpu[1 + reps / 2];
    char dt[32];
    snprintf(dt, sizeof dt, wb_engine_default_dt(e) > 0 ? "%g" : "adaptive", wb_engine_default_dt(e));
    printf("%-18s %-9s %9.0fx %9.0fx %9.0fx  %-9s P%d  L %.6f m  T %.6f s  Npeak %.2f N\n", e->name, dt,
           r.sim_time / median, r.sim_time / best, r.sim_time / cpu_median,
           r.fell ? "fell" : r.diverged ? "diverged" : "walks", r.summary.period,
           r.summary.step_length, r.summary.step_period, r.summary.peak_normal);
    for (int i = 0; i < r.nstats; ++i) printf("    %-16s %g\n", r.stats[i].name, r.stats[i].value);
    if (r.nstats && !strcmp(r.stats[0].name, "cvode_steps"))
        printf("    %-16s %.1f\n", "steps per sim s", r.stats[0].value / r.sim_time);
    wb_result_free(&r);
    free(wall);
    free(cpu);
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = "scenarios/table1.ini";
    double T = 10.0;
    int reps = 21;
    const char *sets[64] = {0}, *names[32] = {0};
    int nsets = 0, nnames = 0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--time") && i + 1 < argc) T = atof(argv[++i]);
        else if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--set") && i + 1 < argc && nsets < 64) sets[nsets++] = argv[++i];
        else if (!strcmp(argv[i], "--engine") && i + 1 < argc && nnames < 32) names[nnames++] = argv[++i];
        else if (argv[i][0] != '-') path = argv[i];
        else {
            fprintf(stderr, "usage: bench_engines [SCENARIO] [--engine NAME]... [--time T] [--reps N] [--set S.K=V]...\n");
            return 2;
        }
    }
    if (!(T > 0) || reps < 1) {
        fprintf(stderr, "bench_engines: --time must be > 0 and --reps >= 1\n");
        return 2;
    }
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, sets, nsets, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    printf("%s, %.1f simulated s, %d repetitions after a warm-up, one core\n", path, T, reps);
    printf("%-18s %-9s %10s %10s %10s  %s\n", "engine", "dt [s]", "RTF median", "RTF best", "RTF CPU", "result");
    int rc = 0;
    if (nnames == 0)
        for (int i = 0; wb_engine_at(i); ++i) rc |= bench_one(&d, wb_engine_at(i), T, reps);
    for (int i = 0; i < nnames; ++i) {
        const wb_engine_ops *e = wb_engine_find(names[i]);
        if (!e) {
            fprintf(stderr, "bench_engines: unknown engine %s\n", names[i]);
            return 2;
        }
        rc |= bench_one(&d, e, T, reps);
    }
    return rc;
}
