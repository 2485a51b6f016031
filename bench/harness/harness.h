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

/** One model file `bench --export` wrote (bench_export.c). */
typedef struct wb_bench_export {
    char scenario[256], engine[64], format[8];
    int calibrated;   /**< with the calibration's settings (else the documented) */
    char path[4400];
} wb_bench_export;

/** The files `bench --export` wrote. */
typedef struct wb_bench_exports {
    wb_bench_export *file;
    int n, cap;
} wb_bench_exports;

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
    int retime;             /**< re-timings of each finalist of the pick
                                 (wb_pick_retime; `--retime`, default
                                 WB_PICK_RETIME); 0: none, the pool's
                                 timing decides */
    /* the population bench (docs/population.md): population > 0 walkers
     * drawn around the scenarios (their bases), instead of the scenarios */
    int population;         /**< walkers (0: the scenarios themselves) */
    unsigned long seed;     /**< the draw's seed (>= 1; studies/population.h) */
    int ladder;             /**< population: each engine on the dt ladder too
                                 (or --dt), not only at its documented dt */
    const char *export_dir; /**< `--export DIR`: each engine's walker as the
                                 model files it writes, with its rows'
                                 settings (NULL: none) */
    const wb_bench_exports *exported; /**< filled by the harness for the
                                 report: what export_dir holds */
    const struct wb_stability *stability; /**< `--stability FILE`'s records, for the
                                 report's section "Gait stability" (NULL: none) */
    int nstability;
    int rank, ranks;        /**< population under MPI (ranks > 1): this
                                 process's rank and their number (jpool.h);
                                 otherwise 0 and 1 */
} wb_bench_plan;

/** The bench's engines when none are named: the reference first, then
 *  every mode of the registry -- for a population (population = 1) not
 *  those built from their model file (from_file), the same walkers as
 *  their in-code twins.  Writes up to max into out; returns how many. */
int wb_bench_default_engines(int population, const wb_engine_ops **out, int max);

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

/* ---- the pick (pick.c): which engine at which dt, by a cost measured to be stable ---- */

/** The accuracy targets the recommendation picks for: a relative error of
 *  1 % and 5 %. */
#define WB_PICK_NTARGETS 2
extern const double wb_pick_targets[WB_PICK_NTARGETS];

/** Finalists per target: the cheapest (engine, dt) that meet it by the
 *  pool's timing, re-timed.  Three: the pool's timing (two runs at a time
 *  on a shared host) ranks the cheapest few only roughly -- in the 20
 *  benches measured (docs/results.md) the finalist cheapest when re-timed
 *  was the pool's first or second, and the 1 % pick the pool's third in
 *  two -- and each finalist costs k more runs of every scenario. */
#define WB_PICK_FINALISTS 3

/** Re-timings of each finalist by default (`--retime`): eleven, so that
 *  the lower quartile the pick compares (wb_pick_quartile: the 3rd
 *  quickest) stays a quick timing while up to 8 of the 11 are slowed, and
 *  the median's 90 % interval is the 3rd to the 9th (wb_pick_order_stat:
 *  93.5 %).  On a host shared with other work a timing is slowed now and
 *  then by up to two times (docs/results.md): over windows of consecutive
 *  timings, a target's pick was another than its usual one in 10 of 130
 *  (window, target) pairs with 5 timings (the quartile then the quickest
 *  alone), 7 of 102 with 7, 2 of 74 with 9 and none of 50 with 11.  Each timing more is a run of every scenario per
 *  finalist, added to the bench's time. */
#define WB_PICK_RETIME 11

/** The confidence of the interval a finalist's median is given with. */
#define WB_PICK_CONFIDENCE 0.90

/** The interval of the median of k timings, distribution-free: sorted,
 *  x(j) .. x(k + 1 - j), the largest j (1 <= j <= (k + 1) / 2) whose
 *  interval holds the true median with probability at least
 *  WB_PICK_CONFIDENCE, 1 - 2 P(Binomial(k, 1/2) < j) -- it misses only when
 *  k + 1 - j or more timings fall on one side of the median; 1 (the least
 *  and the greatest) when none reaches it (k < 5).  k = 5: 1 (93.8 %);
 *  9: 2 (96.1 %); 11: 3 (93.5 %); 15: 4 (96.5 %).  Returns j; 0 for
 *  k < 1. */
int wb_pick_order_stat(int k);

/** The lower quartile of k timings: sorted, the j-th quickest, j =
 *  floor((k + 1) / 4), at least 1 (k = 5: the quickest; 11: the 3rd).
 *  What the pick compares: timing noise on a shared host only ever slows
 *  a run (another program slowing the core it runs on), never speeds it,
 *  so a quick timing is the run's own cost, and the quartile, unlike the
 *  quickest alone, is not one lucky timing.  Returns j; 0 for k < 1. */
int wb_pick_quartile(int k);

/** An (engine, dt) the pick chooses among, with its accuracy and cost. */
typedef struct wb_pick_candidate {
    char engine[32];
    double dt;            /**< [s]; 0: adaptive */
    double accuracy;      /**< the accuracy figure, a relative error (|x -
                               ref| / ref, smaller is better; NaN: not
                               measured everywhere): the default bench's
                               worst of step length and period over its
                               scenarios; a population's 90th percentile */
    double pool_cost;     /**< CPU seconds per simulated second in the
                               bench's pool, over the runs the accuracy is
                               of: what the finalists are chosen by */
    int samples;          /**< re-timings that gave a timing (0: not
                               re-timed: cost_* = pool_cost, rtf_* NaN) */
    double cost;          /**< CPU seconds per simulated second (the runs'
                               thread CPU time: free of the time a shared
                               host takes the core away) over the
                               re-timings: their lower quartile
                               (wb_pick_quartile), what the pick compares */
    double cost_median, cost_lo, cost_hi; /**< the same timings' median and
                               its 90 % interval (wb_pick_order_stat) */
    double rtf_median, rtf_lo, rtf_hi;    /**< the real-time factor
                               (simulated over wall-clock seconds) of the
                               same re-timings: median and interval */
} wb_pick_candidate;

/** Up to max indices of candidates c[0..n) into out, the candidates that
 *  meet target (accuracy <= target) and have a finite pool_cost, cheapest
 *  by pool_cost first (then by engine name and dt: the same whatever the
 *  input order); returns how many. */
int wb_pick_finalists(int n, const wb_pick_candidate *c, double target, int max, int *out);

/** Times each of c[0..n) again, k times, on every one of descs[0..ndescs)
 *  (a timing: the run of each desc for plan->time simulated seconds at
 *  the candidate's dt, by plan->engines' engine of that name, one after
 *  another in one worker; its cost the sum of their CPU seconds over the
 *  sum of their simulated seconds): on the worker pool with one worker,
 *  so that nothing else of the bench runs beside it and a crash costs
 *  one timing, the candidates taken in turn (timing 1 of each, then 2
 *  ...: a drift of the host's load reaches each alike), each under
 *  plan->unit_timeout, the pool's temporary folder in plan->out.  Fills
 *  samples, cost, cost_* and rtf_* (k 0, or no timing: samples 0, cost
 *  and cost_* = pool_cost).  WB_OK; WB_ERR_INPUT for an engine not in the
 *  plan; a stop request: WB_ERR_STOPPED; the pool's errors. */
int wb_pick_retime(const wb_bench_plan *plan, const wb_desc *descs, int ndescs, int k, wb_pick_candidate *c,
                   int n, wb_error *err);

/** Costs within this ratio of each other are tied within timing noise:
 *  on a shared host the ratio of two runs' costs moves with the host's
 *  state, which the timings of one bench, all in about one state, do not
 *  see.  Measured (docs/results.md): the lower quartiles of bullet-native
 *  at 5e-4 s and ode-implicit at 1e-3 s, one as cheap as the other within
 *  that noise, 0.88 to 1.26 times apart over nine benches (1.04 to 1.24
 *  over 25 windows of 11 timings); ode-implicit over bullet-native at
 *  2.5e-3 s, whose costs differ, 1.55 to 2.29 (1.34 to 2.42). */
#define WB_PICK_TIE_RATIO 1.3

/** Whether a and b are tied within timing noise: the greater of their
 *  costs is at most WB_PICK_TIE_RATIO times the lesser. */
int wb_pick_tied(const wb_pick_candidate *a, const wb_pick_candidate *b);

/** The choice among finalists. */
typedef struct wb_pick_choice {
    int chosen;      /**< index of the finalist chosen; -1: none */
    int cheapest;    /**< index of the cheapest; -1: none */
    int ntied;       /**< the other finalists tied with the cheapest */
    int by_accuracy; /**< the tie decided it: chosen is not the cheapest */
} wb_pick_choice;

/** The tie rule, on finalists f[0..n) (those with a finite cost; the
 *  others are left out): the cheapest is the least cost; the finalists
 *  within WB_PICK_TIE_RATIO of it (wb_pick_tied) are tied with it within
 *  timing noise (a tie with the cheapest, not a chain: b tied with a tied
 *  one is not); among the cheapest and those tied with it the most
 *  accurate (least accuracy) is chosen, then the cheaper, then the
 *  engine's name, then the smaller dt -- so that the choice is the same
 *  under any order of f (the cheapest likewise: least cost, then
 *  accuracy, name, dt).  n 0, or no finalist with a cost: chosen and
 *  cheapest -1. */
wb_pick_choice wb_pick_choose(int n, const wb_pick_candidate *f);

/** The choice in words, into buf: "**ENGINE** at dt = H s, WHAT 0.97 %,
 *  0.0081 CPU s per simulated s (the lower quartile of 11 timings; median
 *  0.0085, 0.0080-0.0093 its 90 % interval), 118× real time
 *  (108-125×)", and when the tie decided it: "; tied within timing noise
 *  with ENGINE at dt = H s (0.0077 CPU s per simulated s, within 1.3
 *  times; WHAT 2.53 %), the cheaper; chosen by accuracy".  WHAT names the
 *  accuracy figure ("worst error").  "" when nothing was chosen. */
void wb_pick_sentence(char *buf, size_t len, const wb_pick_candidate *f, int n, const wb_pick_choice *ch,
                      const char *what);

struct cJSON;
/** The pick for one target as JSON: target, every finalist (engine, dt_s,
 *  accuracy, the pool's and the re-timed CPU s per simulated s -- the
 *  latter's lower quartile, median and the median's interval (_lo, _hi)
 *  --, real-time factor's median and interval, timings,
 *  tied_with_cheapest), chosen and cheapest (engine and dt_s; null when
 *  none), tie (another finalist was tied with the cheapest) and
 *  by_accuracy (the tie decided it). */
struct cJSON *wb_pick_json(double target, const wb_pick_candidate *f, int n, const wb_pick_choice *ch);

/** The default bench's pick: for each target its finalists, re-timed, and
 *  the choice among them. */
typedef struct wb_bench_pick {
    int retime;                 /**< re-timings of each finalist (k) */
    int nfinal[WB_PICK_NTARGETS];
    wb_pick_candidate final[WB_PICK_NTARGETS][WB_PICK_FINALISTS]; /**< cheapest by the pool first */
    wb_pick_choice choice[WB_PICK_NTARGETS];
} wb_bench_pick;

/** Every (3-D engine, dt) of rows[0..n) (the reference and calibrated runs
 *  left out) as a candidate: accuracy the worst |error| of step length and
 *  period over its runs (NaN if one does not walk), pool_cost its CPU
 *  seconds over its simulated seconds.  Into *out (malloc'd, caller frees);
 *  returns how many, -1 out of memory. */
int wb_bench_candidates(const wb_bench_row *rows, int n, wb_pick_candidate **out);

/** The pick among candidates cand[0..nc): each target's finalists
 *  (wb_pick_finalists), every finalist re-timed k times on
 *  descs[0..ndescs) (wb_pick_retime; once when it is a finalist of both
 *  targets), and the choice (wb_pick_choose).  k 0: no re-timing, the
 *  pool's cost decides.  wb_pick_retime's errors. */
int wb_pick_make(const wb_bench_plan *plan, const wb_pick_candidate *cand, int nc, const wb_desc *descs, int ndescs,
                 int k, wb_bench_pick *pick, wb_error *err);

/** The default bench's pick from its rows[0..n) (wb_bench_candidates):
 *  each target's finalists (wb_pick_finalists), every finalist re-timed k
 *  times on plan->descs (wb_pick_retime; once when it is a finalist of
 *  both targets), and the choice (wb_pick_choose).  k 0: no re-timing,
 *  the pool's cost decides.  wb_pick_retime's errors. */
int wb_bench_pick_make(const wb_bench_plan *plan, const wb_bench_row *rows, int n, int k, wb_bench_pick *pick,
                       wb_error *err);

/* ---- the report (bench_report.c, bench_plots.c) ------------------------- */

/** Writes results.csv, results.json, the plots, report.md and report.html
 *  (with the walker animated: support/anim.h) into dir, each atomically;
 *  plan->descs must hold the scenarios as run; the recommendation from
 *  pick (NULL: made from the rows, not re-timed). */
int wb_bench_write(const wb_bench_plan *plan, wb_bench_row *rows, int nrows, const wb_bench_pick *pick,
                   wb_error *err);

/** Draws the plots of scenario index s into dir as NAME.png and NAME.svg;
 *  fills names[] (up to 8) with the plot base names written. */
int wb_bench_plots(const wb_bench_plan *plan, const wb_bench_row *rows, int nrows, int s,
                   char names[][64], int *nnames, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
