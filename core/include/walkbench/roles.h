/* walkbench — the stance/swing role machine (docs/model.md §6) and the fall
 * conditions (§7), as guard functions whose crossings are events.
 *
 * One implementation for every engine.  An engine with root-finding (the
 * reference core) locates the guards' zeros itself and reports each with its
 * direction; for fixed-step engines the run loop detects sign changes between
 * steps and interpolates.  Either way the crossings go to wb_roles_cross(),
 * which alone decides what they mean.
 */
#ifndef WALKBENCH_ROLES_H
#define WALKBENCH_ROLES_H

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum wb_role { WB_SWING = 0, WB_STANCE = 1 } wb_role;

/** The guard functions; each event is a sign change of one of them. */
enum {
    WB_G_DELTA1 = 0, /**< leg 1 penetration delta_1 [m] */
    WB_G_DELTA2 = 1, /**< leg 2 penetration delta_2 [m] */
    WB_G_AHEAD = 2,  /**< theta_1 - theta_2 [rad]: which leg is ahead */
    WB_G_HIP = 3,    /**< y0 - l/2 [m] (l the shorter leg): the hip fall */
    WB_G_QUIET = 4,  /**< t - t_last_strike - [run] quiet: no heel strike for that long */
    WB_NGUARDS = 5
};

/** docs/model.md §7's time without a heel strike after which the walker has
 *  fallen [s]: the default of [run] quiet. */
#define WB_QUIET_LIMIT 3.0

typedef struct wb_roles {
    wb_role role[2];      /**< each leg's role */
    int armed[2];         /**< a swing leg has passed the other (rule 3) */
    int ready[2];         /**< an armed swing leg whose foot has been out of
                               the ground since it was armed: its next entry
                               is a heel strike (rule 4) */
    double t_last_strike; /**< time of the last heel strike, 0 before any [s] */
    unsigned revision;    /**< bumped by every change above; an engine whose
                               forces depend on the roles restarts on it */
} wb_roles;

/** What a crossing meant. */
typedef enum wb_event_kind {
    WB_EV_NONE = 0,    /**< ignored (e.g. an unarmed foot entering the ground) */
    WB_EV_LIFTOFF,     /**< stance -> swing */
    WB_EV_ARM,         /**< a swing leg passed the other (rule 3) */
    WB_EV_READY,       /**< an armed swing foot left the ground: the next
                            entry is a heel strike */
    WB_EV_HEEL_STRIKE, /**< armed swing -> stance */
    WB_EV_FALL_HIP,    /**< the hip dropped below l/2 */
    WB_EV_FALL_QUIET   /**< [run] quiet without a heel strike */
} wb_event_kind;

/** Whether the contact law acts on leg i's foot whenever it is in the
 *  ground: a stance leg, or a ready swing leg.  A ready leg's foot is out of
 *  the ground until its heel strike, so this applies force to stance legs
 *  only, exactly as docs/model.md §6 says; but the force law of a leg then never
 *  changes at an event where it would jump, and an integrator need not
 *  restart at lift-off or heel strike (docs/model.md, "Roles"). */
static inline int wb_roles_loaded(const wb_roles *r, int i)
{
    return r->role[i] == WB_STANCE || r->ready[i];
}

/** Roles at t = 0 (docs/model.md §6 rule 1 and 3). */
void wb_roles_init(wb_roles *r, const wb_desc *d, const double q[4]);

/** Evaluates the guards at time t [s] and coordinates q.  Pure. */
void wb_guards(const wb_desc *d, const wb_roles *r, double t, const double q[4],
               double g[WB_NGUARDS]);

/** Applies one crossing of guard `guard` in direction dir (+1 upwards, -1
 *  downwards) at time t with coordinates q; *leg (nullable) receives the
 *  leg concerned.  Returns what it meant. */
wb_event_kind wb_roles_cross(const wb_desc *d, wb_roles *r, int guard, int dir,
                             double t, const double q[4], int *leg);

/** Name of an event kind ("heel_strike", ...). */
const char *wb_event_name(wb_event_kind k);

#ifdef __cplusplus
}
#endif
#endif
