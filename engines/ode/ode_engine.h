/* walkbench — the walker in the Open Dynamics Engine (engines/ode).
 *
 * Nothing outside this folder includes ODE's headers.
 */
#ifndef WALKBENCH_ODE_ENGINE_H
#define WALKBENCH_ODE_ENGINE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time steps [s]: the largest of the dt ladder at which each mode
 *  agrees with the reference core to 1 % on Table I (docs/engines.md). */
#define WB_ODE_FORCED_DT 1e-4
#define WB_ODE_NATIVE_DT 5e-4
#define WB_ODE_IMPLICIT_DT 5e-4
/** ode-implicit's defaults of theta and passes (docs/engines.md: why). */
#define WB_ODE_IMPLICIT_THETA 0.5
#define WB_ODE_IMPLICIT_PASSES 4

/** ode-native's delta_floor [m] (adapter.h, wb_native_spring): 0, a contact
 *  at zero depth gets no row (ODE's collision reports no negative depth). */
#define WB_ODE_DELTA_FLOOR 0.0

extern const wb_engine_ops wb_engine_ode_forced;
extern const wb_engine_ops wb_engine_ode_native;
extern const wb_engine_ops wb_engine_ode_native_fixed;
extern const wb_engine_ops wb_engine_ode_implicit;

/** What ODE itself says of one foot, for tests: its collision with the
 *  ground, the velocity of the body's material point there, and the leg's
 *  own hip (from its body alone, free of the hinge's constraint error). */
typedef struct wb_ode_probe {
    int in_contact;        /**< dCollide found a contact */
    double depth;          /**< its depth [m] */
    double point[3];       /**< its position [m] */
    double normal[3];      /**< its normal */
    double point_vel[3];   /**< dBodyGetPointVel at the point [m/s] */
    double hip[3], hip_vel[3]; /**< the leg body's hip point [m, m/s] */
    double theta, omega;   /**< the leg's angle [rad] and rate [rad/s] */
    double com[3], com_vel[3]; /**< the body's centre of mass and its velocity */
    double rate_after;     /**< native and implicit modes: the penetration rate
                                at the last step's contact point after the
                                step, through the step's Jacobian [m/s] */
} wb_ode_probe;

/** Fills *p for leg `leg` of an ODE engine's content, now. */
void wb_ode_probe_foot(void *content, int leg, wb_ode_probe *p);

#ifdef __cplusplus
}
#endif
#endif
