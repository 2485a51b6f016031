/* walkbench — what MuJoCo itself holds after a step, for the MuJoCo tests
 * (tests/test_mujoco.c): the generalized forces it applied and the state
 * the step started from.
 */
#ifndef WALKBENCH_MUJOCO_PROBE_H
#define WALKBENCH_MUJOCO_PROBE_H

#ifdef __cplusplus
extern "C" {
#endif

/** What the last step of a MuJoCo engine's content put into the
 *  generalized forces, as MuJoCo holds them after mj_step (they describe
 *  the step's start for Euler): qfrc_passive (the forced law,
 *  mjcb_passive) and qfrc_constraint (the native contact) [N, N m], in
 *  qpos order, i.e. the paper's (x0, y0, theta1, theta2); and the state
 *  (q, qd) at that step's start [m, rad, m/s, rad/s]. */
void wb_mujoco_last_step(const void *content, double passive[4], double constraint[4], double q0[4],
                         double qd0[4]);

#ifdef __cplusplus
}
#endif
#endif
