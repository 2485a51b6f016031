/* walkbench — calibration of a fixed native contact (`walkbench calibrate`).
 *
 * A native-fixed mode (engine.h: the engine's own contact, its parameters
 * set once, as a stock-simulator user sets them) is fitted to the
 * reference on a set of scenarios: the parameters its table marks
 * WB_PARAM_FIT (kp and kd for ODE, Bullet and MuJoCo), within their
 * physical bounds (fit_lo, fit_hi, narrowed by the caller's bounds), in
 * the log domain where the table says WB_PARAM_LOG, by a derivative-free
 * local method of NLopt.  Nothing here names an engine: any mode with
 * WB_MODE_NATIVE_FIXED and fitted parameters in the registry is
 * calibrated the same way.
 *
 * The objective.  For each scenario s and each figure m of the bench's
 * comparison -- step length L, step period T, peak normal force N, peak
 * |friction| F, each the mean over the run's steady steps (the last
 * WB_CALIB_STEPS complete steps: a fixed contact's gait is rarely exactly
 * periodic, and one cycle's figures jump by percents from one setting to
 * the next within the last digit) -- the relative error
 * e_sm = (x_sm - ref_sm) / ref_sm against the reference's run of the same
 * scenario; the scenario's score is the weighted mean square
 * S_s = sum_m w_m e_sm^2 / sum_m w_m, or the fall weight w_fall when the
 * engine's walker falls or the engine fails (a large finite penalty: 10
 * by default, a thousand times a gait 10 % off in every figure); the
 * objective is the mean score J = (1/n) sum_s S_s.  Each evaluation runs
 * every scenario, as a whole run, in parallel on the worker pool
 * (support/pool.h).
 *
 * Then validation: the static-penetration settings (the mode's defaults:
 * "before") and the fitted ones ("after") on the fitted scenarios and on
 * held-out ones -- by default the first scenario's walker at slopes 0.01
 * and 0.04 and at k = 0.5e6 and 1.5e6, each from a settled state of the
 * reference (continued there from the first scenario's gait) -- and the
 * fitted values as snippets for the user's own setup, each read back.
 *
 * The parsers here read values ("kp=1e3:1e6", "bobyqa"), not command
 * lines: their messages begin with the value, and a caller that took it
 * from an option puts the option's name before them.
 */
#ifndef WALKBENCH_CALIBRATE_H
#define WALKBENCH_CALIBRATE_H

#include <stddef.h>

#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    WB_CALIB_STEPS = 20,       /**< steady steps averaged (the last half of a run with fewer than twice) */
    WB_CALIB_MAX_PARAMS = 8,   /**< fitted parameters of one mode */
    WB_CALIB_MAX_SCEN = 16,    /**< fitted scenarios, and held-out ones */
    WB_CALIB_MAX_SNIPPETS = 8
};

/* ---- the objective's weights (calibrate.c) ------------------------------------ */

typedef struct wb_calib_weights {
    double length, period, normal, friction; /**< of each figure's squared relative error; >= 0, not all 0 */
    double fall; /**< a scenario's score when the walker falls or the engine fails; > 0 */
} wb_calib_weights;

/** 1, 1, 1, 1 and a fall 10. */
wb_calib_weights wb_calib_weights_default(void);

/* ---- the search space (calibrate_space.c) ------------------------------------------ */

/** A mode's fitted parameters and where they are searched. */
typedef struct wb_calib_space {
    const wb_engine_ops *engine;
    int n;                           /**< fitted parameters */
    int index[WB_CALIB_MAX_PARAMS];  /**< each one's row in engine->params */
    double lo[WB_CALIB_MAX_PARAMS], hi[WB_CALIB_MAX_PARAMS]; /**< bounds [unit] */
    int log[WB_CALIB_MAX_PARAMS];    /**< searched in log10 */
} wb_calib_space;

/** Whether e can be calibrated: a native-fixed mode with at least one
 *  WB_PARAM_FIT parameter.  WB_OK, or WB_ERR_INPUT naming e's mode and the
 *  modes of the registry that can. */
int wb_calib_check_engine(const wb_engine_ops *e, wb_error *err);

/** e's fitted parameters with their table's bounds, then
 *  wb_calib_space_bound of each bounds[i] (nullable when nbounds is 0), in
 *  order.  WB_ERR_INPUT for an engine that cannot be calibrated
 *  (wb_calib_check_engine), a table whose own fit bounds fail a bound's
 *  checks (the message beginning "the parameter table"), or a bad
 *  bounds[i]. */
int wb_calib_space_init(wb_calib_space *s, const wb_engine_ops *e, const char *const *bounds, int nbounds,
                        wb_error *err);

/** Narrows the search of s's parameter KEY to [LO, HI] [its unit] by bound
 *  "KEY=LO:HI"; a real parameter of the mode that s does not fit yet (dt
 *  aside) joins the fit, in the log domain when LO > 0.  WB_ERR_INPUT (s
 *  is then not to be searched) for a text not of that form, a KEY that is
 *  no such parameter, a fit that would exceed WB_CALIB_MAX_PARAMS,
 *  LO >= HI, a bound outside the parameter's range [lo, hi], or LO <= 0
 *  for a log-domain parameter: the message begins with bound. */
int wb_calib_space_bound(wb_calib_space *s, const char *bound, wb_error *err);

/** The search's coordinate of s's parameter k at value [its unit]: log10
 *  of it for a log-domain parameter, the value itself otherwise.  Pure. */
double wb_calib_space_coord(const wb_calib_space *s, int k, double value);

/** The value [unit] of s's parameter k at coordinate coord: the inverse of
 *  wb_calib_space_coord (10^coord, or coord).  Pure. */
double wb_calib_space_value(const wb_calib_space *s, int k, double coord);

/* ---- the optimizer (calibrate_search.c) --------------------------------------------- */

typedef enum wb_calib_method {
    WB_CALIB_NELDERMEAD = 0, /**< NLopt LN_NELDERMEAD (default: robust to the jumps of a fall or a bounce) */
    WB_CALIB_BOBYQA,         /**< NLopt LN_BOBYQA (quadratic models; for smooth objectives) */
    WB_CALIB_COBYLA,         /**< NLopt LN_COBYLA (linear models) */
    WB_CALIB_SBPLX,          /**< NLopt LN_SBPLX (Nelder-Mead on subspaces) */
    WB_CALIB_CRS2,           /**< NLopt GN_CRS2_LM (controlled random search: global within the
                                  bounds, its random numbers seeded with WB_CALIB_SEED) */
    WB_CALIB_NMETHODS
} wb_calib_method;

/** The seed of NLopt's random numbers for the global method (a calibration
 *  repeats exactly). */
#define WB_CALIB_SEED 1

/** "neldermead", "bobyqa", "cobyla", "sbplx", "crs2" ("?" for no method). */
const char *wb_calib_method_name(wb_calib_method m);

/** The method named name (wb_calib_method_name) into *m.  WB_OK, or
 *  WB_ERR_INPUT, *m unchanged, the message beginning with name and listing
 *  the names. */
int wb_calib_method_parse(const char *name, wb_calib_method *m, wb_error *err);

/** The stopping rule and the start (in the search's coordinates: log10 of
 *  a log-domain parameter, the parameter itself otherwise). */
typedef struct wb_calib_opts {
    wb_calib_method method;
    int max_evals;  /**< most evaluations (NLopt maxeval); default 120 */
    double xtol;    /**< stop when a step moves every coordinate by less than
                         this (NLopt xtol_abs): decades for a log-domain
                         parameter, a fraction of the range otherwise;
                         default 1e-3 (0.23 % of the parameter) */
    double ftol;    /**< ... or changes the objective by less than this
                         (NLopt ftol_abs); default 1e-8 (a figure's relative
                         error of 1e-4, squared) */
    double step;    /**< initial step: decades, or a fraction of the range;
                         default 0.3 (a factor of 2) */
    int restarts;   /**< most restarts from the best point with a fresh
                         initial step, made while the last run improved the
                         objective by more than ftol and 1 %; default 2 */
} wb_calib_opts;

wb_calib_opts wb_calib_opts_default(void);

/** The stopping rule of o on s in words (for the report). */
void wb_calib_stopping_rule(const wb_calib_space *s, const wb_calib_opts *o, char *buf, size_t len);

/** The objective at parameters p [their units, s's order], evaluation
 *  number eval (1-based).  NaN: stop the search (an error, recorded by
 *  the caller). */
typedef double (*wb_calib_fn)(void *user, const double p[], int eval);

/** A search's outcome and history. */
typedef struct wb_calib_min {
    double best[WB_CALIB_MAX_PARAMS]; /**< the best point evaluated [units] */
    double fbest;
    int best_eval;   /**< its evaluation number (1-based) */
    int evals;       /**< evaluations made (each point once: a restart's start is not run again) */
    int runs;        /**< NLopt runs: 1 + the restarts made */
    int result;      /**< NLopt's nlopt_result */
    char stop[48];   /**< its name (NLopt's, e.g. "XTOL_REACHED") */
    double *f;       /**< evals objective values (owned) */
    double *p;       /**< evals x n points [units] (owned) */
} wb_calib_min;

/** Minimizes f over s from start [units] (moved inside the bounds) with
 *  o.  The best point is the best evaluated, the start included.  Returns
 *  WB_OK (whatever NLopt's stop: m->stop says it), WB_ERR_SOLVER when f
 *  returned NaN or NLopt refused the problem, WB_ERR_NOMEM. */
int wb_calib_minimize(const wb_calib_space *s, const wb_calib_opts *o, const double start[], wb_calib_fn f,
                      void *user, wb_calib_min *m, wb_error *err);

void wb_calib_min_free(wb_calib_min *m);

/* ---- one calibration ------------------------------------------------------------------ */

typedef enum wb_calib_verdict { WB_CAL_WALKS = 0, WB_CAL_FELL, WB_CAL_DIVERGED, WB_CAL_ERROR } wb_calib_verdict;

/** What one run gives: the figures of the bench's comparison. */
typedef struct wb_calib_figures {
    wb_calib_verdict verdict;
    char why[96];        /**< fall reason, divergence, error */
    double fall_time;    /**< [s], NaN */
    int strikes, period; /**< heel strikes; the gait's period (0: aperiodic) */
    int steps;           /**< the steady steps averaged */
    double L, T, N, F;   /**< means over them: step length [m], period [s], each step's peak N [N] and
                              peak |f| [N] (the larger foot's) */
} wb_calib_figures;

/** A run's relative errors against the reference's and its score. */
typedef struct wb_calib_errors {
    double L, T, N, F;   /**< (x - ref) / ref; NaN when either did not walk */
    double score;        /**< S_s (see the top of this file) */
} wb_calib_errors;

/** The figures and errors of one run against a reference run, weighted
 *  by w (the objective's S_s).  Pure. */
wb_calib_errors wb_calib_score(const wb_calib_figures *ref, const wb_calib_figures *x, const wb_calib_weights *w);

/** One scenario of the validation: the reference, the static-penetration
 *  settings and the fitted ones. */
typedef struct wb_calib_case {
    char name[256];
    int heldout;        /**< 0: fitted, 1: held out */
    wb_calib_figures ref, before, after;
    wb_calib_errors e_before, e_after;
} wb_calib_case;

/** Whose snippet a wb_calib_snippet is. */
enum {
    WB_CALIB_SNIPPET_SECTION = 0, /**< walkbench's: a scenario file's [engine.NAME] section */
    WB_CALIB_SNIPPET_JSON,        /**< walkbench's: calibrate.json's "settings", for --settings */
    WB_CALIB_SNIPPET_ENGINE       /**< the engine's own, in its library's terms (engine.h's snippets) */
};

/** The fitted values written for a user's own setup, and read back. */
typedef struct wb_calib_snippet {
    int kind;           /**< WB_CALIB_SNIPPET_* */
    char title[128];
    char lang[16];      /**< for the report's code block ("c", "cpp", "xml", "ini") */
    char text[2048];
    char note[512];     /**< what the user must know besides */
    int loaded;         /**< the numbers were read back */
    double value[WB_CALIB_MAX_PARAMS]; /**< ... as the engine's parameters, the space's order */
    double max_rel;     /**< the largest relative difference from the fitted values */
    double score;       /**< the run with them on the first fitted scenario (S_s) */
    int same;           /**< the fitted values to round-off (max_rel <= 1e-12), and when exactly
                             them the very same score (a round-off difference in a parameter
                             moves a fixed contact's aperiodic gait, and the score, by up to a
                             few percent: the report shows it) */
} wb_calib_snippet;

typedef struct wb_calib_plan {
    const wb_engine_ops *engine;
    const wb_desc *fit;                 /**< the fitted scenarios, loaded (with their engine settings, dt) */
    const char *const *fit_names;
    int nfit;                           /**< 1 .. WB_CALIB_MAX_SCEN */
    const char *const *heldout;         /**< variants "section.key=value" of fit[0] (nullable) */
    int nheldout;                       /**< 0: the defaults (wb_calib_default_heldout) */
    int no_heldout;                     /**< 1: no held-out validation */
    const wb_engine_ops *reference;     /**< what to reproduce (nullable: the reference core) */
    double time;                        /**< simulated time per run [s]; <= 0: each scenario's */
    wb_calib_weights weights;
    const char *const *bounds;          /**< "KEY=LO:HI" (nullable) */
    int nbounds;
    wb_calib_opts opts;
    int jobs;                           /**< worker processes */
    const char *workdir;                /**< the pool's temporary files go below (exists) */
    double unit_timeout;                /**< wall-clock seconds a run may take before it is stopped,
                                             which stops the calibration (0: no limit; pool.h) */
    int progress;                       /**< 1: a progress line per evaluation on stderr; 2: one
                                             line redrawn (a terminal) */
} wb_calib_plan;

/** The default held-out variants: model.gamma=0.01, model.gamma=0.04,
 *  contact.k=0.5e6, contact.k=1.5e6. */
extern const char *const wb_calib_default_heldout[4];

/** Checks held-out variant "section.key=value" of base (fit[0]) before any
 *  work: a real scenario key (the variant is reached by continuation from
 *  base's settled gait), its value a decimal number that makes base a
 *  valid description.  WB_OK, or WB_ERR_INPUT with a message beginning
 *  "--heldout VARIANT".  wb_calib_run checks every plan->heldout so; a
 *  variant that passes and cannot be reached (the reference falls on the
 *  way) is a note of the result ("Not held out: ..."). */
int wb_calib_heldout_check(const wb_desc *base, const char *variant, wb_error *err);

typedef struct wb_calib_result {
    wb_calib_space space;
    double dt;                          /**< the engine's time step in fit[0] [s] (0: adaptive) */
    double start[WB_CALIB_MAX_PARAMS];  /**< where the search began [units] */
    int start_given[WB_CALIB_MAX_PARAMS]; /**< ... from a setting (else the static penetration's) */
    double before[WB_CALIB_MAX_PARAMS]; /**< the static-penetration values for fit[0] [units] */
    double fitted[WB_CALIB_MAX_PARAMS]; /**< the result, rounded to 7 digits [units] */
    wb_calib_min min;
    int ncases;
    wb_calib_case cases[2 * WB_CALIB_MAX_SCEN];
    double J_before, J_after;           /**< the objective on the fitted scenarios */
    double J_held_before, J_held_after; /**< the same mean on the held-out ones (NaN: none) */
    int nnotes;
    char notes[WB_CALIB_MAX_SCEN][256]; /**< held-out variants that could not be built, and why */
    int nsnippets;
    wb_calib_snippet snippets[WB_CALIB_MAX_SNIPPETS];
    double nudged_score;                /**< S on fit[0] with the fitted values times 1 + 1e-12: how
                                             far round-off moves the score (the objective's resolution) */
    double wall;                        /**< [s] */
    int evals_runs;                     /**< engine runs made by the search */
} wb_calib_result;

/** Calibrates p->engine on p->fit: the reference runs, the search, then
 *  the validation and the snippets.  Returns WB_OK, or WB_ERR_INPUT (an
 *  engine that cannot be calibrated, bad bounds or weights, a scenario the
 *  reference does not walk), WB_ERR_IO / WB_ERR_SOLVER (the pool, NLopt),
 *  with the message in err.  *r is to be freed (wb_calib_result_free)
 *  after WB_OK. */
int wb_calib_run(const wb_calib_plan *p, wb_calib_result *r, wb_error *err);

void wb_calib_result_free(wb_calib_result *r);

/** Writes calibrate.json, calibrate.md, calibrate.html and the
 *  convergence plot (calibrate_history.png, .svg) into dir, atomically. */
int wb_calib_write(const wb_calib_plan *p, const wb_calib_result *r, const char *dir, wb_error *err);

/** The "settings" object of calibrate.json: {ENGINE: {dt, KEY: value...}}
 *  (cJSON, caller frees), what wb_settings_load (walkbench/scenario.h)
 *  adds to a scenario. */
struct cJSON *wb_calib_settings_json(const wb_calib_space *s, double dt, const double values[]);

/* ---- snippets (calibrate_snippets.c) -------------------------------------------------- */

/** The snippets of values [units] for s's engine at time step dt [s] on
 *  d's walker: the walkbench scenario section and calibrate.json's
 *  "settings", every mode; then the engine's own in its library's terms
 *  (its snippets hook, engine.h: e.g. ODE's dSurfaceParameters and
 *  Gazebo's SDF, Bullet's calls, MuJoCo's MJCF), written by the engine
 *  created with these values, each that carries every fitted parameter.
 *  Fills up to max; returns how many. */
int wb_calib_snippets(const wb_calib_space *s, const wb_desc *d, double dt, const double values[],
                      wb_calib_snippet out[], int max);

/** Reads sn's numbers back from its text (nothing else: the text as a
 *  user pastes it) as the engine's parameters into sn->value, sn->loaded;
 *  d is the walker the snippet is for (a scenario section is loaded onto
 *  it through the scenario loader; the engine's own snippets are read by
 *  its snippet_read hook).  Returns WB_OK or WB_ERR_INPUT (what could not
 *  be read). */
int wb_calib_snippet_load(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
