/* walkbench — the engine interface.
 *
 * Every engine mode (the reference core, each ODE, Bullet, ... mode) is one
 * `static const wb_engine_ops` table, written with designated initializers,
 * plus opaque content, in its own folder under engines/.  The table says
 * what the mode is (its kind of contact, its library and version, its
 * flags) and which parameters it takes (name, unit, default, range, help):
 * the harness, the studies and the CLI read all of it as data and never
 * guess from a name.  The run loop, the role machine and the gait analysis
 * live in core/ and drive every engine the same way; nothing outside an
 * engine's folder sees that engine's headers.
 */
#ifndef WALKBENCH_ENGINE_H
#define WALKBENCH_ENGINE_H

#include <stdio.h>

#include "walkbench/desc.h"
#include "walkbench/roles.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How a mode makes its contact forces. */
typedef enum wb_engine_mode {
    WB_MODE_REFERENCE = 0, /**< the paper's equations, integrated to tolerance */
    WB_MODE_FORCED,        /**< the law applied as explicit forces through the
                                engine's force hooks */
    WB_MODE_IMPLICIT,      /**< the law put into the engine's contact rows,
                                solved with the dynamics */
    WB_MODE_NATIVE,        /**< the engine's own contact, its parameters
                                re-derived from the law at every step */
    WB_MODE_NATIVE_FIXED,  /**< the engine's own contact, its parameters set
                                once (as a stock-simulator user sets them) */
    WB_MODE_DEFAULT,       /**< the engine's contact exactly as a new user gets
                                it, only the role machine added */
    WB_NMODES
} wb_engine_mode;

/** Name of a mode ("reference", "forced", "implicit", "native",
 *  "native-fixed", "default"). */
const char *wb_engine_mode_name(wb_engine_mode m);

/** Flags of a mode. */
enum {
    WB_ENGINE_ADAPTIVE = 1u << 0,       /**< adaptive steps: no `dt` parameter */
    WB_ENGINE_THREAD_BOUND = 1u << 1,   /**< content must be used on the thread
                                             that created it */
    WB_ENGINE_PROCESS_GLOBAL = 1u << 2, /**< the library keeps process-wide
                                             state (callbacks, globals): one
                                             instance per process at a time */
    WB_ENGINE_NATIVE_FORCE = 1u << 3,   /**< forces() reads the engine's own
                                             contact (joint feedback): its
                                             fidelity to the law is measured */
    WB_ENGINE_SOFT_FRICTION = 1u << 4   /**< the engine's friction is its own
                                             regularized (soft) cone, coupled
                                             to its normal force: a sliding
                                             or sticking foot follows that
                                             model, not the law's, so the
                                             gait need not converge to the
                                             reference's as dt shrinks */
};

/** Types of an engine parameter. */
typedef enum wb_param_type {
    WB_PARAM_REAL = 0, /**< a real number in [lo, hi] */
    WB_PARAM_INT,      /**< a whole number in [lo, hi] */
    WB_PARAM_CHOICE    /**< one of `choices`; the value is its index */
} wb_param_type;

/** Flags of a parameter. */
enum {
    WB_PARAM_FIT = 1u << 0, /**< a contact setting `walkbench calibrate` fits
                                 (a native-fixed mode's), searched within
                                 [fit_lo, fit_hi] */
    WB_PARAM_LOG = 1u << 1  /**< searched in the log domain (fit_lo > 0):
                                 a stiffness or a damping, whose plausible
                                 values span decades */
};

/** One parameter of an engine mode. */
typedef struct wb_param_def {
    const char *name;   /**< key, as in ENGINE.KEY (e.g. "dt", "stepper") */
    const char *unit;   /**< SI unit ("s", "N/m", "-") */
    wb_param_type type;
    double def;         /**< default (a choice: its index); NaN: derived from
                             the description when the engine is created (the
                             help says how) */
    double lo, hi;      /**< inclusive range (REAL and INT) */
    const char *const *choices; /**< CHOICE: NULL-terminated names */
    const char *help;   /**< one line */
    unsigned flags;     /**< WB_PARAM_* (0: an ordinary setting) */
    double fit_lo, fit_hi; /**< WB_PARAM_FIT: the physical search bounds
                                [unit], inside [lo, hi]; a calibration may
                                narrow them (`calibrate --bounds`) */
} wb_param_def;

/** Most parameters a mode may have. */
#define WB_MAX_PARAMS 16

/** A mode's parameter values, index for index with its table; every value
 *  checked against the table (wb_params_resolve). */
typedef struct wb_params {
    double v[WB_MAX_PARAMS];
    int given[WB_MAX_PARAMS]; /**< 1 where a setting gave the value */
} wb_params;

/** The force an engine applied at one foot, and the geometry it saw. */
typedef struct wb_foot_force {
    double N;         /**< normal force on the foot, along +Y [N] */
    double f;         /**< friction force on the foot, along +X [N] */
    double delta;     /**< penetration the engine saw [m] (< 0: clearance) */
    double delta_dot; /**< its rate [m/s] (> 0: going deeper) */
    double vt;        /**< slip velocity the engine saw, along +X [m/s] */
    int contacts;     /**< contact points carrying the force (0: none) */
    double cop[2];    /**< centre of pressure, (x, y) in the world [m]; the
                           foot's lowest point when contacts == 0 */
} wb_foot_force;

/** Events an engine located itself during one advance (root-finding). */
typedef struct wb_located {
    int n;                   /**< number of guards that crossed at the end time */
    int guard[WB_NGUARDS];   /**< which (WB_G_*) */
    int dir[WB_NGUARDS];     /**< +1 upwards, -1 downwards */
} wb_located;

/** A named statistic of an engine (e.g. CVODE's step count). */
typedef struct wb_stat {
    const char *name;
    double value;
} wb_stat;

/** One of an engine's own contact constants, as the engine set it in its
 *  library: the number a user of that library writes to get the same
 *  contact (e.g. MuJoCo's solref of a foot geom, which includes the
 *  contact row's normalisation).  For snippets of a setup outside
 *  walkbench (`walkbench calibrate`). */
typedef struct wb_native_const {
    const char *name;  /**< the library's own name, e.g. "foot1.solref[0]" (static) */
    const char *unit;  /**< SI unit, "-" when none (static) */
    double value;
} wb_native_const;

typedef struct wb_engine_ops {
    const char *name;      /**< as given to --engine, e.g. "ode-native" */
    const char *summary;   /**< one line for `walkbench engines` */
    wb_engine_mode mode;
    const char *library;   /**< "CVODE", "ODE", "Bullet", ... */
    const char *version;   /**< the library's version, as built against */
    unsigned flags;        /**< WB_ENGINE_* */
    int locates_events;    /**< 1: advance() stops at every guard crossing and
                                reports it; 0: the run loop detects crossings
                                between steps and interpolates */
    const wb_param_def *params; /**< the parameter table ... */
    int nparams;                /**< ... and its length (<= WB_MAX_PARAMS) */

    /** Builds the walker from d (which outlives the engine) in its initial
     *  state, with parameters p (resolved and checked against the table).
     *  Nonzero return: *err says why (WB_ERR_INPUT for a description the
     *  engine cannot build, naming the key). */
    int (*create)(const wb_desc *d, const wb_params *p, void **content, wb_error *err);
    /** Advances by one step, not past t_stop [s], with the legs' roles as
     *  given (owned by the run loop; they change only between advances).
     *  An engine that locates events fills *ev when it stopped at
     *  crossings.  Nonzero return: the engine failed (the run's verdict
     *  becomes "diverged"), *err says why. */
    int (*advance)(void *content, const wb_roles *roles, double t_stop, wb_located *ev,
                   wb_error *err);
    /** Current time [s] and state as the paper's q and qd. */
    void (*state)(const void *content, double *t, double q[4], double qd[4]);
    /** The contact force at each foot now, for the roles given, defined at
     *  every time including t = 0.  Reference, forced and implicit modes:
     *  the law at the current state (forced: the force the next step
     *  applies; implicit: the force the last step's rows carried, read
     *  back through joint feedback — the law linearized over the step,
     *  which the engine's docs relate to the law at the step's end — with
     *  the geometry of the step's end).  Native modes: what the engine's contact
     *  applied over the last step, read back through its joint feedback;
     *  before the first step, the engine's own contact model at the
     *  initial state.  Unloaded feet carry no force. */
    void (*forces)(const void *content, const wb_roles *roles, wb_foot_force out[2]);
    /** Writes up to max statistics; returns how many (nullable). */
    int (*stats)(const void *content, wb_stat *out, int max);
    /** The largest out-of-plane excursion of the walker's bodies now: |z|
     *  [m] and the out-of-plane tilt of their Z axes [rad], whichever is
     *  larger; exactly 0 for a faithful planar build.  NULL for an engine
     *  with no 3-D state (the reference), planar by construction.  For the
     *  conformance suite (tests/test_conformance.c). */
    double (*planarity)(const void *content);
    void (*destroy)(void *content);
    /** The engine's own contact constants as created (nullable: none to
     *  report): writes up to max of them, in the library's names and
     *  units, and returns how many.  Their names and meaning are the
     *  engine's (its header documents them); they depend only on the
     *  description and parameters the content was created with. */
    int (*native_constants)(const void *content, wb_native_const *out, int max);
} wb_engine_ops;

/** Index of parameter `name` in e's table, or -1. */
int wb_param_index(const wb_engine_ops *e, const char *name);

/** e's default fixed time step [s] (its `dt` parameter's default), or 0 for
 *  an adaptive engine. */
double wb_engine_default_dt(const wb_engine_ops *e);

/** Parses text as a value of parameter def (a CHOICE by name) and checks its
 *  range.  Returns WB_OK, or WB_ERR_INPUT with the reason in err (no
 *  location: the caller adds it). */
int wb_param_parse(const wb_param_def *def, const char *text, double *value, wb_error *err);

/** Formats value of def as text ("quick", "1e-4", "20"). */
void wb_param_format(const wb_param_def *def, double value, char *buf, size_t len);

/** def's range as text: "LO..HI", or a CHOICE's "a|b|c". */
void wb_param_range_text(const wb_param_def *def, char *buf, size_t len);

/** e's parameters for a run of d: the table's defaults, then every setting
 *  of d addressed to e (d->settings with engine == e->name) in order.
 *  Returns WB_OK, or WB_ERR_INPUT with "<where>: <engine>.<key> = <value>:
 *  <why>" in err. */
int wb_params_resolve(const wb_engine_ops *e, const wb_desc *d, wb_params *out, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
