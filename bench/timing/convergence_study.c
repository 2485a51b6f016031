/* walkbench bench — the convergence study behind the reference core's
 * default tolerances (docs/convergence.md).
 *
 * For a grid of (rtol, atol) it runs a scenario (Table I by default) for
 * 20 s and prints, as a Markdown table: the settled step length, its
 * distance from the tightest run of the grid, how much it moves when both
 * tolerances are tightened tenfold (the test's criterion: < 1e-6 m), the
 * CVODE step count and the wall time.
 *
 * usage: convergence_study [SCENARIO] [--time T]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/reference.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

enum { NR = 7, NA = 6 };
static const double RT[NR] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
static const double AT[NA] = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11};

typedef struct cell {
    double L, wall;
    int period;
    long steps;
} cell;

static cell run_one(const wb_desc *base, double rtol, double atol, double T)
{
    wb_desc d = *base;
    wb_error err = {{0}};
    cell c = {NAN, NAN, 0, 0};
    if (wb_desc_set_param(&d, "reference", "rtol", rtol, "convergence_study", &err) != WB_OK ||
        wb_desc_set_param(&d, "reference", "atol", atol, "convergence_study", &err) != WB_OK)
        return c;
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    wb_result r;
    if (wb_run(&d, &wb_engine_reference, &ro, &r, &err) != WB_OK) return c;
    c.L = r.fell || r.diverged ? NAN : r.summary.step_length;
    c.period = r.summary.period;
    c.wall = r.wall_time;
    c.steps = r.nstats ? (long)r.stats[0].value : 0;
    wb_result_free(&r);
    return c;
}

static double default_of(const char *name)
{
    return wb_engine_reference.params[wb_param_index(&wb_engine_reference, name)].def;
}

int main(int argc, char **argv)
{
    const char *path = "scenarios/table1.ini";
    double T = 20.0;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--time") && i + 1 < argc) T = atof(argv[++i]);
        else path = argv[i];
    }
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    static cell grid[NR][NA];
    for (int i = 0; i < NR; ++i)
        for (int j = 0; j < NA; ++j) grid[i][j] = run_one(&d, RT[i], AT[j], T);
    const double Lref = grid[NR - 1][NA - 1].L;
    printf("Scenario %s, %.0f s; reference: rtol %g, atol %g, L = %.10f m\n\n", path, T,
           RT[NR - 1], AT[NA - 1], Lref);
    printf("| rtol | atol | gait | step length [m] | error [m] | change at tol/10 [m] | CVODE steps | wall [ms] |\n");
    printf("|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < NR; ++i)
        for (int j = 0; j < NA; ++j) {
            const cell *c = &grid[i][j];
            char change[32] = "";
            if (i + 1 < NR && j + 1 < NA)
                snprintf(change, sizeof change, "%.1e", fabs(grid[i + 1][j + 1].L - c->L));
            printf("| %g | %g | P%d | %.10f | %.1e | %s | %ld | %.1f |%s\n", RT[i], AT[j], c->period,
                   c->L, fabs(c->L - Lref), change, c->steps, 1e3 * c->wall,
                   (RT[i] == default_of("rtol") && AT[j] == default_of("atol")) ? " **default**" : "");
        }
    return 0;
}
