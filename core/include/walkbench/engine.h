/* walkbench — the engine interface.
 *
 * Every engine mode (the reference core, each ODE, Bullet, ... mode) is one
 * `static const wb_engine_ops` table, written with designated initializers,
 * plus opaque content, in its own folder under engines/.  The table says
 * what the mode is (its kind of contact, its library and version, its
 * flags) and which parameters it takes (name, unit, default, range, help):
 * the harness, the studies and the CLI read all of it as data and never
 * guess from a name.  An engine is a table bound to the content its create
 * made (wb_engine, by wb_engine_create), driven only through the wrappers
 * below, which give every optional hook its default.  The run loop, the
 * role machine and the gait analysis live in core/ and drive every engine
 * the same way; nothing outside an engine's folder sees that engine's
 * headers.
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
    WB_ENGINE_SOFT_FRICTION = 1u << 4,  /**< the engine's friction is its own
                                             regularized (soft) cone, coupled
                                             to its normal force: a sliding
                                             or sticking foot follows that
                                             model, not the law's, so the
                                             gait need not converge to the
                                             reference's as dt shrinks */
    WB_ENGINE_LOCATES_EVENTS = 1u << 5, /**< advance() stops at every guard
                                             crossing and reports it (root-
                                             finding); without it the run
                                             loop detects crossings between
                                             steps and interpolates */
    WB_ENGINE_SINGLE_PRECISION = 1u << 6 /**< the library keeps its state in
                                             single precision (Box2D's
                                             float): state() is rounded to
                                             24 bits, ~1e-7 of the walker's
                                             size, and whatever is derived
                                             from it (the feet's geometry,
                                             the law) carries that rounding */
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

/** What a snippet is: the engine's contact settings written for a user's
 *  own setup outside walkbench (`walkbench calibrate`'s snippets), in the
 *  library's own terms, and read back from that text alone. */
typedef struct wb_snippet {
    char title[128];    /**< one line */
    char lang[16];      /**< the text's language, for a report's code block
                             ("c", "cpp", "xml", "ini") */
    char text[2048];    /**< what the user pastes */
    char note[512];     /**< what the user must know besides */
} wb_snippet;

/** The engine calls a fault hook can make the library fail in. */
typedef enum wb_engine_call {
    WB_CALL_ADVANCE = 0,
    WB_CALL_STATE,
    WB_CALL_FORCES
} wb_engine_call;

/** Model-file formats (`walkbench export`), each read by libraries' own
 *  loaders. */
typedef enum wb_model_format {
    WB_FORMAT_MJCF = 0, /**< MuJoCo's MJCF (mj_loadXML) */
    WB_FORMAT_URDF,     /**< URDF (urdfdom; DART's DartLoader; MuJoCo compiles it) */
    WB_FORMAT_SDF,      /**< SDFormat (libsdformat; DART's SdfParser; Gazebo) */
    WB_NFORMATS
} wb_model_format;

/** Name of a format ("mjcf", "urdf", "sdf"). */
const char *wb_model_format_name(wb_model_format f);

/** The format called name (case as written above), or -1. */
int wb_model_format_find(const char *name);

/** How a model file is written, besides its format. */
typedef struct wb_model_opts {
    wb_model_format format;
    int tilted_inertia; /**< 1: each leg's inertia written in principal axes
                             turned 90 degrees about the leg's X axis, with
                             moments (1.5 J, J, 1.5 J) -- the same J about
                             the plane's normal, so the same walker -- for
                             checking that a loader applies an inertial
                             frame's rotation; 0: principal axes along the
                             body's, moments (J, J, J), as every in-code
                             build */
} wb_model_opts;

typedef struct wb_engine_ops wb_engine_ops;

/** A mode's table: what it is, the parameters it takes, and its hooks.
 *  Every hook but the five required ones is optional (NULL): the core's
 *  wrappers (wb_engine_* below) give each a default, so no caller tests a
 *  pointer.  A hook that fails returns a WB_ERR_* code with the reason in
 *  *err -- the library's own message where the library failed -- and
 *  never exits the process or lets a C++ exception out. */
struct wb_engine_ops {
    const char *name;      /**< as given to --engine, e.g. "ode-native" */
    const char *summary;   /**< one line for `walkbench engines` */
    wb_engine_mode mode;
    const char *library;   /**< "CVODE", "ODE", "Bullet", ... */
    const char *version;   /**< the library's version, as built against */
    unsigned flags;        /**< WB_ENGINE_* */
    int from_file;         /**< 0, or 1 + the wb_model_format the mode is
                                built from: its create writes its own
                                model_file() in that format to a file and
                                builds the walker with the library's own
                                loader from that file (`walkbench export`
                                writes the same file) */
    const wb_engine_ops *code_twin; /**< from_file modes: the in-code mode
                                building the same walker, whose runs a run
                                from the file must equal (the conformance
                                suite) ... */
    double twin_tol;       /**< ... to this relative difference of step
                                length and period: 0 bit for bit (the same
                                code path), else the loader changed the
                                model (e.g. dummy links), the mode's
                                summary or header says how */
    int variant;           /**< which of its family's builds the mode uses, in
                                the family's own numbering (e.g. Bullet's rigid
                                bodies or multibody); 0 for a family of one
                                build.  Data for create, like mode and flags */
    const wb_param_def *params; /**< the parameter table ... */
    int nparams;                /**< ... and its length (<= WB_MAX_PARAMS) */

    /* ---- required ---- */

    /** Builds the walker of d in its initial state, for the mode `self`
     *  describes (its mode, variant and flags: one create serves every mode
     *  of a family), with parameters p (resolved and checked against
     *  self's table).  The content copies what it needs of d: d need not
     *  outlive it.  Nonzero return: *err says why (WB_ERR_INPUT for a
     *  description the engine cannot build, naming the key). */
    int (*create)(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content,
                  wb_error *err);
    /** Advances by one step, not past t_stop [s], with the legs' roles as
     *  given (owned by the run loop; they change only between advances).
     *  An engine with WB_ENGINE_LOCATES_EVENTS fills *ev when it stopped at
     *  crossings.  Nonzero return: the engine failed (the run's verdict
     *  becomes "diverged"), *err says why. */
    int (*advance)(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err);
    /** Current time [s] and state as the paper's q and qd.  Nonzero
     *  return: the library failed reading it (a divergence). */
    int (*state)(const void *content, double *t, double q[4], double qd[4], wb_error *err);
    /** The contact force at each foot now, for the roles given, on out[]
     *  zeroed by the caller.  Forced (and reference) modes: the law at the
     *  current state, the force the next step applies.  Implicit modes:
     *  the force the last step's rows carried, read back through joint
     *  feedback -- the law linearized over the step, which the engine's
     *  docs relate to the law at the step's end -- with the geometry of the
     *  step's end.  Native modes: what the engine's contact applied over
     *  the last step, read back through its joint feedback.  A foot the
     *  roles do not load carries no force whatever the hook reports (the
     *  wrapper clears its N, f and contacts).  Nonzero return: the library
     *  failed (a divergence). */
    int (*forces)(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err);
    void (*destroy)(void *content);

    /* ---- optional ---- */

    /** forces() before the first advance, for a mode whose forces() reads
     *  back a step: the force its contact model makes at the initial state
     *  (an implicit mode's: the law).  Default: forces(). */
    int (*forces_at_start)(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err);
    /** Writes up to max statistics; returns how many.  Default: none. */
    int (*stats)(const void *content, wb_stat *out, int max);
    /** The largest out-of-plane excursion of the walker's bodies now: |z|
     *  [m] and the out-of-plane tilt of their Z axes [rad], whichever is
     *  larger; exactly 0 for a faithful planar build.  Default 0: an
     *  engine with no 3-D state (the reference) is planar by construction.
     *  For the conformance suite. */
    double (*planarity)(const void *content);
    /** The engine's own contact constants as created: writes up to max of
     *  them, in the library's names and units, and returns how many
     *  (default: none).  Their names and meaning are the engine's (its
     *  header documents them); they depend only on the description and
     *  parameters the content was created with. */
    int (*native_constants)(const void *content, wb_native_const *out, int max);
    /** The mass matrix of the paper's coordinates (x0, y0, theta1, theta2)
     *  at the current state [kg, kg m, kg m^2], from the library's own
     *  (its mass matrix in its coordinates, transformed by the map from the
     *  paper's rates to them).  Default: WB_ERR_UNSUPPORTED (an engine in
     *  maximal coordinates has none to give).  For the conformance suite. */
    int (*mass_matrix)(const void *content, double M[4][4], wb_error *err);
    /** Puts the walker in the state (q, qd) of the paper's coordinates
     *  [m, rad, m/s, rad/s] at the current time, as if it had been created
     *  there.  Default: WB_ERR_UNSUPPORTED. */
    int (*set_state)(void *content, const double q[4], const double qd[4], wb_error *err);
    /** The content's contact settings as snippets for a user's own setup,
     *  in the library's terms (ODE's dSurfaceParameters, an SDF <surface>,
     *  Bullet's calls, MJCF): writes up to max, returns how many.  Default:
     *  none. */
    int (*snippets)(const void *content, wb_snippet *out, int max);
    /** Reads a snippet of this mode (snippets(), or a user's copy of one)
     *  back from its text alone -- which of the engine's snippets it is
     *  too -- into the parameters it carries: p->v[i] and p->given[i] = 1
     *  for each (p is otherwise left as it is).  WB_ERR_INPUT with what
     *  could not be read.  Default: WB_ERR_UNSUPPORTED. */
    int (*snippet_read)(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err);
    /** The walker as this content built it, as a model file in format
     *  o->format that the library's own loader reads: the description's
     *  bodies, masses and inertias, the planar mechanism, the ground, the
     *  initial state and the mode's contact in the format's own terms,
     *  with comments naming the keys behind each block and saying what the
     *  format cannot (docs/export.md).  *text is malloc'd (the caller
     *  frees it).  WB_ERR_UNSUPPORTED, with why, when the mode cannot be
     *  said in that format.  Default: WB_ERR_UNSUPPORTED. */
    int (*model_file)(const void *content, const wb_model_opts *o, char **text, wb_error *err);
    /** For the conformance suite: makes the library itself fail -- its
     *  own error (ODE's error handler, MuJoCo's mju_error, a C++ library's
     *  exception) -- in every call of `call` from now on, which must then
     *  return it as a failure with the library's message.  Default:
     *  WB_ERR_UNSUPPORTED. */
    int (*fault)(void *content, wb_engine_call call, wb_error *err);
    /** Forward sensitivities (an integrator that has them: the reference's
     *  CVODES): from the current state on, also integrates S = dy/dp, the
     *  derivatives of the state y = (q, qd) with respect to k parameters
     *  of the state now (1 <= k <= 8), starting from S = S0 now.  S0 and
     *  every S below are 8 x k, column-major (S[8 j + i] = dy_i/dp_j, y_i
     *  in the unit of q_i or qd_i per unit of p_j).  A run then carries S
     *  through every event: the law's force is continuous where the roles
     *  change (docs/model.md §6), so S has no jump there.  Any further
     *  set_state drops them.  Default: WB_ERR_UNSUPPORTED. */
    int (*sens_start)(void *content, int k, const double *S0, wb_error *err);
    /** S at the current time (after an advance: at its end, a located
     *  event's time included), and the vector field y' = F(y) there [SI/s],
     *  with the forces of the roles of the last advance (for the
     *  correction by an event's time: S + F dt/dp).  Default:
     *  WB_ERR_UNSUPPORTED; WB_ERR_INPUT before sens_start. */
    int (*sens)(void *content, double *S, double ydot[8], wb_error *err);
};

/** An engine: a mode's table bound to the content it made. */
typedef struct wb_engine {
    const wb_engine_ops *ops;
    void *content;
    wb_params params; /**< the parameters it was created with */
    long advances;    /**< advance() calls that succeeded */
} wb_engine;

/** Creates an engine of table ops for d with parameters p (nullable: d's
 *  settings for ops resolved, wb_params_resolve).  Returns WB_OK with *e
 *  ready, or the error (a bad parameter: WB_ERR_INPUT naming it), *e then
 *  empty (destroying it is a no-op). */
int wb_engine_create(const wb_engine_ops *ops, const wb_desc *d, const wb_params *p, wb_engine *e,
                     wb_error *err);

/** Destroys e's content (NULL content: nothing) and empties e. */
void wb_engine_destroy(wb_engine *e);

/** The hooks, each with its default (engine.h's table says which). */
int wb_engine_advance(wb_engine *e, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err);
int wb_engine_state(const wb_engine *e, double *t, double q[4], double qd[4], wb_error *err);
/** forces_at_start() before the first advance, forces() after; the feet
 *  the roles do not load carry no force. */
int wb_engine_forces(const wb_engine *e, const wb_roles *roles, wb_foot_force out[2], wb_error *err);
int wb_engine_stats(const wb_engine *e, wb_stat *out, int max);
/** Copies the first min(n, max) of a stats hook's n statistics all[] to
 *  out and returns how many: a stats hook's answer. */
int wb_stats_copy(const wb_stat *all, int n, wb_stat *out, int max);
double wb_engine_planarity(const wb_engine *e);
int wb_engine_native_constants(const wb_engine *e, wb_native_const *out, int max);
int wb_engine_mass_matrix(const wb_engine *e, double M[4][4], wb_error *err);
int wb_engine_set_state(wb_engine *e, const double q[4], const double qd[4], wb_error *err);
int wb_engine_snippets(const wb_engine *e, wb_snippet *out, int max);
int wb_snippet_read(const wb_engine_ops *ops, const wb_snippet *sn, wb_params *p, wb_error *err);
int wb_engine_fault(wb_engine *e, wb_engine_call call, wb_error *err);
int wb_engine_model_file(const wb_engine *e, const wb_model_opts *o, char **text, wb_error *err);
int wb_engine_sens_start(wb_engine *e, int k, const double *S0, wb_error *err);
int wb_engine_sens(wb_engine *e, double *S, double ydot[8], wb_error *err);

/** Whether mode ops has forward sensitivities (sens_start and sens). */
int wb_engine_has_sens(const wb_engine_ops *ops);

/** Sets engine e's fixed step in d to dt [s] (its parameter "dt"), from
 *  where (named in a message: "--dt").  WB_OK, or WB_ERR_INPUT when e is
 *  adaptive and takes no fixed step (dt's range is checked with the other
 *  parameters, by wb_params_resolve). */
int wb_engine_set_dt(wb_desc *d, const wb_engine_ops *e, double dt, const char *where, wb_error *err);

/** Index of parameter `name` in e's table, or -1. */
int wb_param_index(const wb_engine_ops *e, const char *name);

/** p's value of e's parameter `name` := v, given (p->given set): a
 *  snippet_read hook's way to say what its text carries.  Returns the
 *  parameter's index, or -1 (nothing set) when e has none of that name. */
int wb_param_put(const wb_engine_ops *e, wb_params *p, const char *name, double v);

/** The snippet after the *n of out[0..max), emptied, its language lang
 *  (e.g. "xml"), *n counted on; NULL when out is full.  For snippets
 *  hooks. */
wb_snippet *wb_snippet_next(wb_snippet out[], int *n, int max, const char *lang);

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
