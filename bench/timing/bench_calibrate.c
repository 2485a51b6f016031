/* walkbench bench — the time of one calibration (`walkbench calibrate`).
 *
 * One engine's native-fixed settings calibrated on the two default
 * scenarios (Table I and Table II), with the default objective, optimizer
 * and held-out validation, on two worker processes, as `walkbench
 * calibrate --engine E --jobs 2` runs it; a progress line per evaluation
 * on stderr.  Prints the wall time against the bar (one calibration within 5
 * minutes on 2 cores), the CPU time of the workers, and the machine's load
 * average before and after (the cores are shared: a loaded machine
 * stretches the wall time, not the CPU time).  Exit status 0 within the
 * bar, 1 over it or on failure.  Timings live here, never in tests.
 *
 * usage: bench_calibrate [ENGINE [OUTDIR]]   (default ode-native-fixed, a
 *        temporary directory; run from the source tree: scenarios/)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "calibrate.h"
#include "engines.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

#define BAR_S 300.0 /* the bar: one calibration within 5 minutes on 2 cores */

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void loadavg(char *buf, size_t len)
{
    char *text = NULL;
    buf[0] = '\0';
    if (wb_read_input("/proc/loadavg", 4096, "the load average", &text, NULL, NULL) == WB_OK)
        snprintf(buf, len, "%.*s", (int)strcspn(text, "\n"), text);
    free(text);
}

static double children_cpu(void)
{
    struct rusage u;
    getrusage(RUSAGE_CHILDREN, &u);
    return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec + (double)u.ru_stime.tv_sec +
           1e-6 * (double)u.ru_stime.tv_usec;
}

int main(int argc, char **argv)
{
    const char *name = argc > 1 ? argv[1] : "ode-native-fixed";
    const wb_engine_ops *e = wb_engine_find(name);
    if (!e) {
        fprintf(stderr, "bench_calibrate: unknown engine %s\n", name);
        return 2;
    }
    const char *names[] = {"scenarios/table1.ini", "scenarios/table2.ini"};
    wb_desc d[2];
    wb_error err = {{0}};
    for (int i = 0; i < 2; ++i)
        if (wb_scenario_load(names[i], NULL, 0, &d[i], &err) != WB_OK) {
            fprintf(stderr, "bench_calibrate: %s (run from the source tree)\n", err.msg);
            return 2;
        }
    char tmp[] = "/tmp/walkbench-bench-calibrate.XXXXXX";
    const char *out = argc > 2 ? argv[2] : mkdtemp(tmp);
    if (!out || wb_mkdirs(out, &err) != WB_OK) {
        fprintf(stderr, "bench_calibrate: no output directory\n");
        return 1;
    }
    wb_calib_plan plan = {.engine = e, .fit = d, .fit_names = names, .nfit = 2,
                          .weights = wb_calib_weights_default(), .opts = wb_calib_opts_default(), .jobs = 2,
                          .workdir = out, .progress = isatty(STDERR_FILENO) ? 2 : 1};
    char before[128], after[128];
    loadavg(before, sizeof before);
    const double t0 = now(), c0 = children_cpu();
    wb_calib_result r;
    int rc = wb_calib_run(&plan, &r, &err);
    if (rc == WB_OK) rc = wb_calib_write(&plan, &r, out, &err);
    const double wall = now() - t0, cpu = children_cpu() - c0;
    loadavg(after, sizeof after);
    if (rc != WB_OK) {
        fprintf(stderr, "bench_calibrate: %s\n", err.msg);
        return 1;
    }
    printf("bench_calibrate: %s on Table I + Table II, 2 workers: %d evaluations (%d engine runs, %s), then the "
           "validation\n", e->name, r.min.evals, r.evals_runs, r.min.stop);
    for (int k = 0; k < r.space.n; ++k)
        printf("  %s = %.7g %s\n", e->params[r.space.index[k]].name, r.fitted[k], e->params[r.space.index[k]].unit);
    printf("  objective %.4g -> %.4g on the fitted, %.4g -> %.4g held out\n", r.J_before, r.J_after,
           r.J_held_before, r.J_held_after);
    printf("  wall %.1f s (bar %.0f s): %s; the workers' CPU %.1f s (%.2f cores busy)\n", wall, BAR_S,
           wall <= BAR_S ? "PASS" : "FAIL", cpu, cpu / wall);
    printf("  load average (1, 5, 15 min) before: %s; after: %s\n", before, after);
    printf("  outputs: %s/calibrate.md\n", out);
    wb_calib_result_free(&r);
    return wall <= BAR_S ? 0 : 1;
}
