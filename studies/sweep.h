/* walkbench — parameter sweeps and bifurcation diagrams (`walkbench sweep`).
 *
 * A grid of scenario variants, each walked for a number of heel strikes on
 * one engine; the steps after a transient are recorded (step length and
 * inter-leg angle at each heel strike), the way the paper's Figs. 13-15 are
 * drawn.  With continuation, each point starts from the previous point's
 * settled state, as a bifurcation study walks along the slope; the grid's
 * first varied key is the continuation direction and every combination of
 * the others is an independent chain, so chains run in parallel.
 */
#ifndef WALKBENCH_SWEEP_H
#define WALKBENCH_SWEEP_H

#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

struct cJSON;

enum { WB_SWEEP_MAX_VARY = 4, WB_SWEEP_MAX_RECORD = 256 };

/** One varied key: section.key from `from` to `to` by `step`. */
typedef struct wb_vary {
    char key[64];     /**< "section.key" */
    double from, to, step;
    int n;            /**< number of values, from..to inclusive */
} wb_vary;

/** Parses "section.key=FROM:TO:STEP" (decimal numbers: wb_number_parse);
 *  WB_ERR_INPUT with a message naming it. */
int wb_vary_parse(const char *text, wb_vary *v, wb_error *err);

/** Checks that the n varied keys vary what engine e runs: no key twice
 *  (an engine's parameter by engine and name, [run] rtol being
 *  engine.reference.rtol), no parameter of an engine other than e, which
 *  would give every point the same result.  WB_OK, or WB_ERR_INPUT with a
 *  message beginning with the key. */
int wb_vary_check(const wb_vary *vary, int n, const wb_engine_ops *e, wb_error *err);

/** One grid point's result. */
typedef struct wb_sweep_point {
    double value[WB_SWEEP_MAX_VARY]; /**< the varied keys' values */
    int fell, diverged;
    int lost;          /**< no result: the tool lost the point (its worker
                            killed, failed or timed out); why says how;
                            never journaled */
    char why[128];
    int strikes, period;
    double step_length, step_period, speed, peak_normal, peak_friction; /**< SI */
    int nrec;                                  /**< recorded steps */
    double rec_length[WB_SWEEP_MAX_RECORD];    /**< step length [m] */
    double rec_angle[WB_SWEEP_MAX_RECORD];     /**< inter-leg angle at the strike [rad] */
    double rec_period[WB_SWEEP_MAX_RECORD];    /**< [s] */
    int rec_leg[WB_SWEEP_MAX_RECORD];          /**< striking leg, 1 or 2 */
    int continued;     /**< started from the previous point's settled state */
} wb_sweep_point;

typedef struct wb_sweep_plan {
    const wb_desc *base;           /**< the scenario */
    const wb_engine_ops *engine;
    wb_vary vary[WB_SWEEP_MAX_VARY];
    int nvary;
    int steps;                     /**< heel strikes per point */
    int discard;                   /**< of which the first are transient */
    int cont;                      /**< continuation */
    int jobs;                      /**< worker processes */
    const char *workdir;           /**< for the workers' files (exists) */
    int progress;
    int mpi_rank, mpi_size;        /**< under MPI (size > 1): the chains are
                                        split across the ranks and each point
                                        sent to rank 0 as it is done, which
                                        alone has the result */
    const char *out;               /**< nullable: the output folder, where
                                        out/progress journals every point as
                                        it is done (journal.h; the parent of
                                        the workers, or rank 0, writes it) */
    int resume;                    /**< with out: skip the journaled points
                                        (a chain goes on from its last
                                        journaled point's settled state) */
    double unit_timeout;           /**< wall-clock seconds a point may take
                                        before it is stopped as having no
                                        result (0: no limit; pool.h); with
                                        continuation its chain's later points
                                        are then not reached */
} wb_sweep_plan;

/** Under an MPI launcher (mpirun, srun): initialises MPI and sets p's rank
 *  and size (and turns its progress bar off), so that wb_sweep_run splits
 *  the grid; otherwise rank 0 of 1.  WB_ERR_INPUT under a launcher when
 *  this build has no MPI, saying so (support/jpool.h). */
int wb_sweep_mpi_begin(wb_sweep_plan *p, wb_error *err);

/** Finalises MPI if wb_sweep_mpi_begin initialised it. */
void wb_sweep_mpi_end(void);

/** A point's varied values as text into buf: "model.gamma=0.015,
 *  contact.k=800000". */
void wb_sweep_values_text(const wb_sweep_plan *p, const double *value, char *buf, size_t n);

/** Number of grid points; INT_MAX when there are more. */
int wb_sweep_size(const wb_sweep_plan *p);

/** Runs the grid into points[wb_sweep_size(p)], in grid order (the first
 *  varied key fastest).  Returns WB_OK, or an error (before any run,
 *  WB_ERR_INPUT naming it: a key varied twice, a parameter of an engine
 *  other than p->engine, a varied value that makes the scenario or the
 *  engine's parameters invalid; --resume against
 *  another plan: WB_ERR_INPUT, naming what differs; a stop request before
 *  the end: WB_ERR_STOPPED, saying what is kept; points the tool lost:
 *  WB_ERR_LOST, every other point in points and those marked lost).  A continuation chain
 *  resumed from its last journaled point's settled state is computed as
 *  it would have been uninterrupted: the result does not depend on
 *  interruptions (tests/test_resume.c). */
int wb_sweep_run(const wb_sweep_plan *p, wb_sweep_point *points, wb_error *err);

/** The plan as the journal records it: the scenario (its description and
 *  its file), the engine with its parameters, the grid. */
struct cJSON *wb_sweep_plan_json(const wb_sweep_plan *p);

/** A point as JSON that reads back exactly, and back (0, or -1 when j is
 *  not one). */
struct cJSON *wb_sweep_point_json(const wb_sweep_point *pt);
int wb_sweep_point_read(const struct cJSON *j, wb_sweep_point *pt);

/** Writes sweep.csv, sweep.json and the diagram (sweep.png, sweep.svg)
 *  into dir, atomically. */
int wb_sweep_write(const wb_sweep_plan *p, const wb_sweep_point *points, const char *dir, wb_error *err);

/** The sweep as a JSON object (caller frees with cJSON_Delete). */
struct cJSON *wb_sweep_json(const wb_sweep_plan *p, const wb_sweep_point *points);

#ifdef __cplusplus
}
#endif
#endif
