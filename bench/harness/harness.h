/* walkbench — the cross-engine benchmark harness (`walkbench bench`).
 *
 * Runs every scenario on every engine and mode, each fixed-step engine at
 * its documented dt and on a ladder of dt around it, in parallel worker
 * processes; compares every figure with the reference core's on the same
 * scenario; measures the native contacts' fidelity to the paper's law; and
 * writes results.csv, results.json, report.md and a self-contained
 * report.html with plots (bench_plots.c, PLplot).
 */
#ifndef WALKBENCH_HARNESS_H
#define WALKBENCH_HARNESS_H

#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The ladder of dt factors around each engine's documented dt. */
#define WB_BENCH_NLADDER 7
extern const double wb_bench_ladder[WB_BENCH_NLADDER];

/** Relative tolerance of the period-n test for the engines' runs (the
 *  reference keeps its scenario's period_tol, 1e-4).  A fixed step aliases
 *  the heel strike: on Table I, whose reference gait is period-1 with a
 *  cycle spread of 4e-6, the engines' runs at 1e-4 and 5e-4 s spread by up
 *  to 7.9e-4 (docs/engines.md), so 1e-4 called most of them aperiodic;
 *  the hardest-chattering forced runs (ode-forced at 1e-4: 1.1e-3, every
 *  forced mode at 5e-4: 5e-3 to 7e-3) stay aperiodic at 1e-3. */
#define WB_BENCH_PERIOD_TOL 1e-3

/** Seconds of trajectory kept at the end of a run for the plots and the
 *  animation [s]: only the documented-dt runs keep one (what the report
 *  draws), each value at the precision the report prints it (anim.h):
 *  t to 1e-6 s, angles and rates to 1e-5 rad (rad/s), x0, y0 to 1e-5 m,
 *  forces to 1e-3 N -- in the worker, so that the journal (where a
 *  number so rounded is a few digits, not 17) and an uninterrupted bench
 *  hold the same trajectory. */
#define WB_BENCH_TRAJ_SPAN 3.0
enum { WB_TRAJ_T, WB_TRAJ_TH1, WB_TRAJ_TH2, WB_TRAJ_W1, WB_TRAJ_W2, WB_TRAJ_N1, WB_TRAJ_F1,
       WB_TRAJ_N2, WB_TRAJ_F2, WB_TRAJ_X0, WB_TRAJ_Y0, WB_TRAJ_COLS };
enum { WB_BENCH_MAX_STRIKES = 16 };

/** Verdicts of one run: the first four are results of the walker on the
 *  engine (WB_ERROR: the engine could not be set up for it); WB_NO_RESULT
 *  is a run the tool lost (its worker was killed, failed or timed out),
 *  listed by the report and computed again by --resume. */
typedef enum wb_verdict { WB_WALKS = 0, WB_FELL, WB_DIVERGED, WB_ERROR, WB_NO_RESULT } wb_verdict;

/** One run: a scenario on an engine at a dt.  Errors are relative to the
 *  reference core's figure on the same scenario ((x - ref) / ref), NaN
 *  where undefined. */
typedef struct wb_bench_row {
    char scenario[256];
    char engine[32];
    double dt;              /**< [s]; 0 for the adaptive reference */
    int default_dt;         /**< this is the engine's documented dt */
    wb_verdict verdict;
    char why[256];          /**< fall reason, divergence or error message */
    double fall_time;       /**< [s] */
    int strikes, period;
    double period_tol;      /**< the tolerance the run was classified at */
    double cycle_spread;    /**< its cycle spread (wb_gait_summary) */
    int spread_period;      /**< ... measured at this period */
    double step_length, step_period, speed;  /**< [m], [s], [m/s] */
    double peak_normal, peak_friction;       /**< [N] */
    double double_support;                   /**< [s] */
    double friction_tv;     /**< mean total variation of the friction per
                                 step over the last cycle [N] */
    double tv_ratio;        /**< friction_tv over the reference's */
    int slipped;
    double sim_time, wall_time, cpu_time;    /**< [s] */
    double fidelity;        /**< native modes: RMS relative difference of the
                                 reported normal force from the law at the
                                 engine's own penetration and rate, over the
                                 contact phases; NaN otherwise */
    int fidelity_samples;
    double energy_residual; /**< the energy books over the last cycle
                                 (docs/model.md §7): the step residual of
                                 the largest magnitude, sign kept, relative
                                 to the slope's work m g L sin(gamma) [-] */
    double work_normal, work_friction; /**< the mean normal and friction
                                 work per step over it, relative likewise [-] */
    double err_length, err_period, err_speed, err_normal, err_friction;
    int calibrated;         /**< 1: a run with a calibration's settings
                                 (wb_bench_plan.calibrations), not a row of
                                 the engine tables */
    char settings[192];     /**< calibrated: the settings, "kp = ..., kd = ..." */
    /* for the plots: the last strikes and the trajectory's last seconds */
    int nstrikes;
    double strike_t[WB_BENCH_MAX_STRIKES];
    int strike_leg[WB_BENCH_MAX_STRIKES];
    int ntraj;
    double *traj;           /**< ntraj rows of WB_TRAJ_COLS (owned) */
} wb_bench_row;

/** What to run. */
typedef struct wb_bench_plan {
    const char *const *scenarios; /**< paths */
    int nscenarios;
    const wb_desc *descs;   /**< the scenarios loaded, with any overrides and
                                 engine settings (nullable: loaded from the
                                 paths as they are) */
    const wb_engine_ops *const *engines; /**< must include the reference */
    int nengines;
    const double *dts;      /**< explicit dt list (NULL: the ladder) */
    int ndts;
    double time;            /**< simulated seconds per run */
    int jobs;               /**< parallel worker processes */
    const char *out;        /**< output directory */
    int progress;           /**< draw a progress bar on stderr */
    double period_tol;      /**< the engines' period tolerance (<= 0:
                                 WB_BENCH_PERIOD_TOL) */
    int resume;             /**< skip the runs out/progress journals as done */
    const char *const *calibrations; /**< calibrate.json files (`walkbench
                                 calibrate`): each engine's fitted fixed
                                 settings, run on every scenario at the dt
                                 the file gives, for the report's section
                                 "Settings that reproduce the law"; a file
                                 for an engine not in the plan is left out */
    int ncalibrations;
    double unit_timeout;    /**< wall-clock seconds a run may take before it
                                 is stopped as having no result (0: no
                                 limit; pool.h) */
    /* the population bench (docs/population.md): population > 0 walkers
     * drawn around the scenarios (their bases), instead of the scenarios */
    int population;         /**< walkers (0: the scenarios themselves) */
    unsigned long seed;     /**< the draw's seed (>= 1; studies/population.h) */
    int ladder;             /**< population: each engine on the dt ladder too
                                 (or --dt), not only at its documented dt */
    int rank, ranks;        /**< population under MPI (ranks > 1): this
                                 process's rank and their number (jpool.h);
                                 otherwise 0 and 1 */
} wb_bench_plan;

/** Runs the plan and writes its outputs, journaling each run in
 *  out/progress as it is done (support/journal.h).  Returns WB_OK when
 *  the harness ran (whatever the walkers did), or an error (bad scenario,
 *  or --resume against another plan: WB_ERR_INPUT; unwritable output:
 *  WB_ERR_IO; a stop request: WB_ERR_STOPPED, saying what is kept; runs
 *  the tool lost: WB_ERR_LOST, the outputs written with those runs listed
 *  as having no result) with the message in err.
 *  With plan->population > 0 it runs the population bench instead
 *  (docs/population.md): each walker a journaled unit of the pool, split
 *  across the ranks under MPI, rank 0 journaling and writing the outputs
 *  (the other ranks return WB_OK, or rank 0's error, with nothing
 *  written). */
int wb_bench_run(const wb_bench_plan *plan, wb_error *err);

/* ---- the observed order of convergence (bench_report.c) ----------------- */

/** Fewest ladder points an order is fitted on: two points give a slope
 *  whatever the error does between them; a third is the least that tests
 *  that the error follows a power of dt at all. */
#define WB_ORDER_MIN_POINTS 3
/** Least local slope d log|err| / d log dt between two neighbouring ladder
 *  points for both to belong to the converged part: halfway between an
 *  error that has stopped falling (a floor, slope 0) and a first-order one
 *  (slope 1), i.e. the error falls by at least sqrt(2) per halving of dt. */
#define WB_ORDER_MIN_SLOPE 0.5

/** An observed order of convergence: err ~ C dt^order. */
typedef struct wb_order_fit {
    double order;   /**< least-squares slope of log|err| on log dt; NaN
                         when fewer than WB_ORDER_MIN_POINTS qualify */
    int points;     /**< ladder points of the converged part (fitted on
                         when order is finite) */
    double dt_lo, dt_hi; /**< [s] the converged part's smallest and largest
                         dt; NaN when points is 0 */
} wb_order_fit;

/** Fits the observed order of an error over a dt ladder of n points (any
 *  order of dt; dt [s], err relative, floor its noise floor, e.g. the run's
 *  cycle spread, NaN or 0 for none; usable: the run walks the reference's
 *  gait).  A point qualifies when usable, dt > 0 and
 *  floor < |err| < inf; the converged part is the longest run of
 *  consecutive ladder points (by dt, every point of the ladder counted, so
 *  a fall or another gait between two points breaks it) that all qualify
 *  and whose |err| rises from each to the next by a local slope of at
 *  least WB_ORDER_MIN_SLOPE; of two equally long, the one at smaller dt
 *  (nearer the asymptotic range).  The order is the least-squares slope
 *  of log|err| against log dt over it when it has WB_ORDER_MIN_POINTS or
 *  more points, else NaN. */
wb_order_fit wb_bench_order(int n, const double *dt, const double *err, const double *floor,
                            const int *usable);

/* ---- the report (bench_report.c, bench_plots.c) ------------------------- */

/** Writes results.csv, results.json, the plots, report.md and report.html
 *  (with the walker animated: support/anim.h) into dir, each atomically;
 *  plan->descs must hold the scenarios as run. */
int wb_bench_write(const wb_bench_plan *plan, wb_bench_row *rows, int nrows, wb_error *err);

/** Draws the plots of scenario index s into dir as NAME.png and NAME.svg;
 *  fills names[] (up to 8) with the plot base names written. */
int wb_bench_plots(const wb_bench_plan *plan, const wb_bench_row *rows, int nrows, int s,
                   char names[][64], int *nnames, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
