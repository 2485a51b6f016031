/* walkbench bench — the speed of a slope diagram on the reference core.
 *
 * One bifurcation diagram: 100 slopes (gamma = 0.005 to 0.104) x 60 heel
 * strikes each, every point started from Table I's settled gait (its state
 * 50 ms after its 60th heel strike), run once on one worker process and
 * once on two; then the same slopes by continuation, one chain.  Prints the wall times and the parallel efficiency
 * T1 / (2 T2), and checks that both runs gave the same points.  The bars:
 * the diagram in at most 60 s on this 2-core machine, and an
 * efficiency of at least 90 % at 2 jobs.  Timings live here, never in tests.
 *
 * usage: bench_sweep [SCENARIO]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "walkbench/reference.h"
#include "sweep.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "scenarios/table1.ini";
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    /* Table I's settled state: 60 strikes, then 50 ms */
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 1e9;
    ro.steps = 0;
    ro.stop_strike = 60;
    ro.stop_delay = 0.05;
    wb_result r;
    if (wb_run(&d, &wb_engine_reference, &ro, &r, &err) != WB_OK || r.fell) {
        fprintf(stderr, "bench_sweep: the scenario does not settle\n");
        return 1;
    }
    d.init = (wb_initial){r.final_q[2], r.final_q[3], 0.0, r.final_q[1],
                          r.final_qd[2], r.final_qd[3], r.final_qd[0], r.final_qd[1]};
    wb_result_free(&r);
    char work[] = "/tmp/walkbench-bench-sweep.XXXXXX";
    if (!mkdtemp(work)) return 1;
    wb_sweep_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.base = &d;
    plan.engine = &wb_engine_reference;
    wb_vary_parse("model.gamma=0.005:0.104:0.001", &plan.vary[0], &err);
    plan.nvary = 1;
    plan.steps = 60;
    plan.discard = 40;
    plan.workdir = work;
    plan.mpi_size = 1;
    const int n = wb_sweep_size(&plan);
    wb_sweep_point *p1 = calloc((size_t)n, sizeof *p1), *p2 = calloc((size_t)n, sizeof *p2);
    double t[2];
    for (int k = 0; k < 2; ++k) {
        plan.jobs = k + 1;
        const double t0 = now();
        if (wb_sweep_run(&plan, k ? p2 : p1, &err) != WB_OK) {
            fprintf(stderr, "bench_sweep: %s\n", err.msg);
            return 1;
        }
        t[k] = now() - t0;
    }
    /* the same diagram by continuation: one chain along the slope, so one
     * worker, each point from the last one's settled gait */
    wb_sweep_point *pc = calloc((size_t)n, sizeof *pc);
    plan.cont = 1;
    plan.jobs = 2;
    const double tc0 = now();
    if (wb_sweep_run(&plan, pc, &err) != WB_OK) return 1;
    const double tc = now() - tc0;
    int walked_c = 0;
    for (int i = 0; i < n; ++i) walked_c += !pc[i].fell && !pc[i].diverged;
    free(pc);
    rmdir(work);
    int walked = 0;
    for (int i = 0; i < n; ++i) walked += !p1[i].fell && !p1[i].diverged;
    const int same = memcmp(p1, p2, (size_t)n * sizeof *p1) == 0;
    printf("slope diagram: %d slopes x %d heel strikes on the reference core (%d walked all of them)\n", n,
           plan.steps, walked);
    printf("  1 job : %.2f s\n", t[0]);
    printf("  2 jobs: %.2f s\n", t[1]);
    printf("  parallel efficiency at 2 jobs: %.1f %%\n", 100.0 * t[0] / (2.0 * t[1]));
    printf("  results identical: %s\n", same ? "yes" : "NO");
    printf("the same slopes by continuation (one chain): %.2f s, %d walked\n", tc, walked_c);
    free(p1);
    free(p2);
    return same ? 0 : 1;
}
