/* walkbench — the population bench's parts (population.c: the walkers and
 * their runs on the journaled pool; population_report.c: the statistics,
 * the pick, the outputs). */
#ifndef WALKBENCH_POPULATION_INTERNAL_H
#define WALKBENCH_POPULATION_INTERNAL_H

#include "harness.h"
#include "population.h"

/** One walker of the population. */
typedef struct wb_pop_member {
    char name[24];                /**< "walker 7" (1-based), its rows' scenario */
    double u[WB_POP_NDIMS];       /**< its point of the unit hypercube */
    double values[WB_POP_NDIMS];  /**< the design space's keys as set */
    int base;                     /**< index of the base scenario */
    wb_desc desc;                 /**< the walker, from its base's state */
    wb_fixedpoint fp;             /**< its gait on the reference */
    wb_pop_gait_info gait;
    int ran;                      /**< a stable gait: the engines ran from it */
    int lost;                     /**< its unit has no result (pool.h) */
} wb_pop_member;

/** One run of every walker: an engine at a dt. */
typedef struct wb_pop_run {
    const wb_engine_ops *engine;
    double dt;                    /**< [s]; 0: an adaptive engine */
    int default_dt;               /**< the engine's documented dt */
} wb_pop_run;

/** The runs of each walker (runs nullable: only counts them). */
int wb_pop_runs(const wb_bench_plan *plan, wb_pop_run *runs);

/** The plan's walkers, drawn (w: plan->population of them). */
int wb_pop_draw(const wb_bench_plan *plan, const wb_desc *bases, wb_pop_member *w, wb_error *err);

/** A population as run. */
typedef struct wb_pop_result {
    const wb_bench_plan *plan;
    const wb_desc *bases;
    const wb_pop_member *walkers;
    int n;
    const wb_pop_run *runs;
    int nruns;
    const wb_bench_row *rows;     /**< walker k's run r: rows[k * nruns + r] */
} wb_pop_result;

/** Writes results.csv, walkers.csv, results.json, the plots, report.md and
 *  report.html into plan->out. */
int wb_pop_write(const wb_pop_result *res, wb_error *err);

#endif
