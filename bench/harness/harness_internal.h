/* walkbench — what the harness's files share among themselves: a bench
 * row's run, its comparison, its journal form and its CSV (harness.c,
 * bench_report.c), for the population bench (population.c). */
#ifndef WALKBENCH_HARNESS_INTERNAL_H
#define WALKBENCH_HARNESS_INTERNAL_H

#include "harness.h"
#include "walkbench/run.h"

struct cJSON;

/** One run, as the bench makes it: scenario index s of plan (its name in
 *  the row), description d, engine e at dt (0: an adaptive engine's own
 *  tolerance; default_dt: it is e's documented dt, and the row keeps its
 *  trajectory), into *row (its trajectory owned). */
void wb_bench_run_row(const wb_bench_plan *plan, const wb_desc *d, int s, const wb_engine_ops *e, double dt,
                      int default_dt, wb_bench_row *row);

/** A run of engine on d at dt (0: the engine's own; else d's dt setting
 *  for engine replaced) with the options ro: wb_run's (the bench's runs
 *  and the pick's timings, pick.c). */
int wb_bench_run_at(const wb_desc *d, const wb_engine_ops *engine, double dt, const wb_run_opts *ro,
                    wb_result *r, wb_error *err);

/** Each row's errors from the reference's row of its scenario, among n. */
void wb_bench_compare(wb_bench_row *rows, int n);

/** A row as the journal records it, and back (-1: o is not one). */
struct cJSON *wb_bench_row_json(const wb_bench_row *r);
int wb_bench_row_read(const struct cJSON *o, wb_bench_row *r);

/** results.csv of n rows at path, atomically. */
int wb_bench_write_csv(const char *path, const wb_bench_row *rows, int n, wb_error *err);

/** Whether the report's plots and animation draw row r: a documented-dt
 *  row, not of a mode built from its model file (its twin's walker, drawn
 *  already; the harness keeps no trajectory of it). */
int wb_bench_drawn(const wb_bench_row *r);

/** "walks", "fell", "diverged", "error", "no result". */
const char *wb_bench_verdict_name(wb_verdict v);

/** The population bench (population.c): plan->population walkers. */
int wb_population_run(const wb_bench_plan *plan, wb_error *err);

/** Writes plan->export_dir's model files (bench_export.c): for each
 *  scenario s, each engine of the plan that writes a model file in code,
 *  with desc[s]'s settings, and each calibration c whose engine
 *  (cengine[c]) is in the plan, with cdesc[c * nscenarios + s]'s, in every
 *  format the mode writes, as DIR/<scenario>/<engine>[-calibrated].<ext>;
 *  *list (emptied first) names them, for the report.  WB_ERR_IO naming
 *  the file. */
int wb_bench_export_files(const wb_bench_plan *plan, const wb_desc *desc, const wb_desc *cdesc,
                          const wb_engine_ops *const *cengine, wb_bench_exports *list, wb_error *err);
void wb_bench_exports_free(wb_bench_exports *list);



#endif
