/* walkbench — what ODE itself says of one foot, for the ODE tests
 * (tests/test_ode.c): its collision with the ground, the velocity of the
 * body's material point there, and the leg's own hip from its body alone.
 */
#ifndef WALKBENCH_ODE_PROBE_H
#define WALKBENCH_ODE_PROBE_H

#ifdef __cplusplus
extern "C" {
#endif

/** One foot as ODE sees it (the hip from the leg's body alone, free of
 *  the hinge's constraint error). */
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
