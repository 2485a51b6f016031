/* walkbench — the engine interface.
 *
 * Every engine (the reference core, and later ODE and Bullet) is one
 * `static const wb_engine_ops` table of function pointers plus opaque
 * content, in its own folder under engines/.  The run loop, the role machine
 * and the gait analysis live in core/ and drive every engine the same way.
 * Nothing outside an engine's folder sees that engine's headers.
 */
#ifndef WALKBENCH_ENGINE_H
#define WALKBENCH_ENGINE_H

#include <stdio.h>

#include "walkbench/desc.h"
#include "walkbench/roles.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Engine options beyond the description. */
typedef struct wb_engine_opts {
    double dt;   /**< fixed time step [s]; 0 = the engine's default (for an
                      adaptive engine: unused) */
    int variant; /**< index into the engine's variants (e.g. ODE's stepper);
                      0 = the default */
    int iterations; /**< an iterative constraint solver's iterations
                         (Bullet, ODE's QuickStep); 0 = the engine's default */
} wb_engine_opts;

/** The force an engine applied at one foot, and the geometry it saw. */
typedef struct wb_foot_force {
    double N;         /**< normal force on the foot, along +Y [N] */
    double f;         /**< friction force on the foot, along +X [N] */
    double delta;     /**< penetration the engine saw [m] */
    double delta_dot; /**< its rate [m/s] */
    double vt;        /**< slip velocity the engine saw [m/s] */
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

typedef struct wb_engine_ops {
    const char *name;     /**< as given to --engine */
    const char *summary;  /**< one line for `walkbench engines` */
    double default_dt;    /**< [s]; 0 for an adaptive engine */
    int locates_events;   /**< 1: advance() stops at every guard crossing and
                               reports it; 0: the run loop detects crossings
                               between steps and interpolates */
    const char *const *variants; /**< names of wb_engine_opts.variant 0, 1, ...
                                      (NULL-terminated; NULL: none), e.g. ODE's
                                      steppers "world", "quick" */

    /** Builds the walker from d (which outlives the engine) in its initial
     *  state; roles (owned by the run loop, outlives the engine) say which
     *  legs are in stance.  Nonzero return: *err says why. */
    int (*create)(const wb_desc *d, const wb_engine_opts *o, const wb_roles *roles,
                  void **content, wb_error *err);
    /** Advances by one step, not past t_stop [s].  An engine that locates
     *  events fills *ev when it stopped at crossings.  Nonzero return: the
     *  engine failed (the run's verdict becomes "diverged"), *err says why. */
    int (*advance)(void *content, double t_stop, wb_located *ev, wb_error *err);
    /** Current time [s] and state as the paper's q and qd. */
    void (*state)(const void *content, double *t, double q[4], double qd[4]);
    /** The contact forces applied at each foot during the last step. */
    void (*forces)(const void *content, wb_foot_force out[2]);
    /** The roles changed (nullable: the engine reads them each step). */
    void (*roles_changed)(void *content);
    /** Writes up to max statistics; returns how many (nullable). */
    int (*stats)(const void *content, wb_stat *out, int max);
    void (*destroy)(void *content);
} wb_engine_ops;

#ifdef __cplusplus
}
#endif
#endif
