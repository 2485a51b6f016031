/* walkbench — the walker description.
 *
 * One immutable description of a run: the walker (docs/model.md §1), its contact
 * law (§4–§5), the initial state and the run settings.  It is built once
 * (wb_desc_default(), then a scenario file and --set overrides), validated
 * once by wb_desc_validate(), and never changed while engines run it; every
 * engine keeps its own mutable state.
 *
 * Units are SI throughout: m, kg, s, rad, N.  Frame: X down the ramp along
 * its surface, Y normal to it, away from the ramp; the ground is Y = 0.
 */
#ifndef WALKBENCH_DESC_H
#define WALKBENCH_DESC_H

#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One straight leg with a round foot (docs/model.md §1). */
typedef struct wb_leg {
    double m; /**< mass [kg]; > 0.  Table I: 1 */
    double l; /**< length, hip to the foot's lowest point when the leg is
                   normal to the ground [m]; > 0.  Table I: 0.4 */
    double c; /**< hip to centre of mass along the leg [m]; 0 <= c <= l.
                   Table I: 0.1 */
    double r; /**< foot radius [m]; 0 (a point foot), or
                   WB_FOOT_RADIUS_MIN_REL l <= r < l.  Table I: 0.08 */
    double J; /**< moment of inertia about the leg's own centre of mass,
                   about the axis normal to the plane [kg m^2]; >= 0, and
                   m c^2 + J > 0.  Table I: 0.0096 */
} wb_leg;

/** The friction curve mu(v) of the law ([contact] friction). */
typedef enum wb_friction_curve {
    WB_FRICTION_ADAMS = 0, /**< the paper's: ADAMS' cubic steps through
                                (vs, mus) to (vd, mud) (docs/model.md §5) */
    WB_FRICTION_HOLLARS    /**< Simbody's and OpenSim's, after Hollars, with
                                the transition velocity vs and no viscous
                                term (docs/model.md §5's second curve): for
                                comparing an engine whose native friction is
                                Hollars' with the same law in the reference */
} wb_friction_curve;

/** The contact law's parameters (docs/model.md §4–§5). */
typedef struct wb_contact {
    double k;   /**< Hertz stiffness [kg m^-1/2 s^-2]; 0 < k <=
                     WB_STIFFNESS_MAX.  Table I: 1e6 */
    double c;   /**< Hertz damping [kg m^-3/2 s^-1]; >= 0.  Table I: 1e7 */
    double vs;  /**< slip speed of the static friction peak [m/s];
                     >= WB_SLIP_BAND_MIN.
                     Table I: 1e-4 */
    double vd;  /**< slip speed above which friction is kinetic [m/s];
                     >= vs + WB_SLIP_BAND_MIN.
                     Table I: 1e-3 */
    double mus; /**< static peak friction coefficient [-]; >= mud.  0.5 */
    double mud; /**< kinetic friction coefficient [-]; >= 0.  0.4 */
    wb_friction_curve friction; /**< the curve mu(v); default adams, the
                                     paper's (hollars ignores vd) */
    int enabled; /**< 0 switches every contact force off (a free-flight
                      check of the equations); 1 by default */
} wb_contact;

/** The paper's initial state, in its order (docs/model.md §1). */
typedef struct wb_initial {
    double theta1, theta2; /**< leg angles from -Y towards +X [rad] */
    double x0, y0;         /**< hip position [m] */
    double omega1, omega2; /**< leg angular rates [rad/s]; at most
                                WB_INITIAL_RATE_MAX sqrt(g / l) in magnitude
                                (l the shorter leg) */
    double vx0, vy0;       /**< hip velocity [m/s]; at most
                                WB_INITIAL_RATE_MAX sqrt(g l) in magnitude
                                (l the longer leg) */
} wb_initial;

/** Run settings. */
typedef struct wb_run_settings {
    double time;      /**< simulated time limit [s]; > 0.  Default 20 */
    int steps;        /**< stop after this many heel strikes; 0 = no limit */
    double output_dt; /**< spacing of trajectory samples [s]; 0 = every
                           engine step.  Default 1e-3 */
    double period_tol; /**< relative tolerance of the period-n test on step
                            length and period [-].  Default 1e-4 */
    double quiet;      /**< the walker has fallen after this long without a
                            heel strike [s]; >= WB_QUIET_MIN.  Default
                            docs/model.md §7's 3 s; a
                            walker in scaled units (g = l = 1, steps of ~4)
                            needs more */
} wb_run_settings;

/* The bounds that keep every accepted description a problem the engines
 * can resolve in double precision in bounded work (docs/model.md §1,
 * "Bounds": each with its measured reason).  wb_desc_validate refuses a
 * value outside them as it refuses a non-physical one. */

/** Narrowest velocity band of the friction law [m/s]: vs >= it, and
 *  vd - vs >= it.  The velocity error an integrator admits at rtol 1e-6 on
 *  speeds of order 1 m/s; at vs = 1e-8 CVODE fails, below 1e-12 it takes
 *  steps of 1e-14 s. */
#define WB_SLIP_BAND_MIN 1e-6

/** Smallest round foot, relative to its leg's length [-]: r = 0 (a point
 *  foot) or r >= this times l. */
#define WB_FOOT_RADIUS_MIN_REL 1e-6

/** Stiffest contact [kg m^-1/2 s^-2]: (4/3) E* sqrt(R) for diamond on
 *  diamond (E* = 5.3e11 Pa) under a 1 m foot is 7e11. */
#define WB_STIFFNESS_MAX 1e12

/** Fastest initial state, in the pendulum's units [-]: |omega_i| <= this
 *  times sqrt(g / l), |vx0|, |vy0| <= this times sqrt(g l). */
#define WB_INITIAL_RATE_MAX 100

/** Shortest [run] quiet [s]. */
#define WB_QUIET_MIN 1e-3

/** Foot shapes: the paper's round foot, and two for later robot work. */
typedef enum wb_foot_shape {
    WB_FOOT_SPHERE = 0, /**< the paper's: radius [model] r */
    WB_FOOT_CAPSULE,    /**< a bar along the walking direction */
    WB_FOOT_BOX         /**< a flat foot */
} wb_foot_shape;

/** The foot shape of both legs ([foot]; see geometry.h for placement). */
typedef struct wb_foot_def {
    wb_foot_shape shape; /**< default: sphere */
    double radius;       /**< capsule radius [m]; > 0 */
    double length;       /**< capsule cylinder length, or box length along
                              the walking direction [m]; >= 0 (box: > 0) */
    double height;       /**< box height along the leg [m]; 0 < height < l */
    double width;        /**< box width out of the plane [m]; > 0 */
} wb_foot_def;

/** One engine setting, ENGINE.KEY = VALUE, from a scenario's
 *  [engine.ENGINE] section, an older file's [run] rtol/atol/max_step (the
 *  reference's), or a command-line option.  The value is kept as written
 *  and checked against the engine's parameter table (engine.h) when the
 *  engine is resolved; `where` names its origin for messages. */
typedef struct wb_setting {
    char engine[48]; /**< engine name, e.g. "ode-forced" */
    char key[48];    /**< parameter name, e.g. "stepper" */
    char value[64];  /**< as written, e.g. "quick" */
    char where[192]; /**< "file:line" or "--param" */
} wb_setting;

/** Most engine settings a description holds. */
#define WB_MAX_SETTINGS 32

/** The whole, immutable description of a run. */
typedef struct wb_desc {
    wb_leg leg[2];   /**< leg 1 and leg 2 ([model], overridden by [leg2]) */
    double M;        /**< hip point mass [kg]; >= 0, 0 for the paper's walker */
    double gamma;    /**< ramp slope [rad]; |gamma| < pi/2.  Table I: 0.02 */
    double g;        /**< gravitational acceleration [m/s^2]; > 0.  9.8 */
    wb_contact contact;
    wb_foot_def foot;
    wb_initial init;
    wb_run_settings run;
    int nsettings;   /**< engine settings, applied in order (a later one of
                          the same ENGINE.KEY wins) */
    wb_setting settings[WB_MAX_SETTINGS];
    char name[256];  /**< scenario path it came from, for messages ("" if none) */
} wb_desc;

/** The defaults every scenario starts from: Table I's walker, contact and
 *  initial state, and the run settings of docs/convergence.md. */
wb_desc wb_desc_default(void);

/** Checks that every value is finite and physical.  On failure returns
 *  WB_ERR_INPUT with "<name>: <section>.<key> = <value>: <why>" in err and
 *  writes the key's section and name to *section / *key (nullable) so that a
 *  loader can attach a line number. */
int wb_desc_validate(const wb_desc *d, wb_error *err, const char **section,
                     const char **key);

/** Appends the setting engine.key = value (where: its origin, for messages).
 *  Returns WB_OK, or WB_ERR_INPUT when a name or value is too long or the
 *  description holds WB_MAX_SETTINGS already. */
int wb_desc_add_setting(wb_desc *d, const char *engine, const char *key, const char *value,
                        const char *where, wb_error *err);

/** The same with a number, written so that it reads back exactly. */
int wb_desc_set_param(wb_desc *d, const char *engine, const char *key, double value, const char *where,
                      wb_error *err);

/** Total mass of the walker, m1 + m2 + M [kg]. */
double wb_desc_total_mass(const wb_desc *d);

#ifdef __cplusplus
}
#endif
#endif
