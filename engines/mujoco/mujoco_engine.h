/* walkbench — the walker in MuJoCo 2.2 (Debian 12's libmujoco-dev 2.2.2),
 * engines/mujoco.
 *
 * Nothing outside this folder includes MuJoCo's headers.
 */
#ifndef WALKBENCH_MUJOCO_ENGINE_H
#define WALKBENCH_MUJOCO_ENGINE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time steps [s] (docs/engines.md, "MuJoCo"): the forced and
 *  native modes at the largest dt of the ladder within 1 % of the reference
 *  on Table I; mujoco-default at MuJoCo's own default timestep. */
#define WB_MUJOCO_FORCED_DT 1e-4
#define WB_MUJOCO_NATIVE_DT 1e-4
#define WB_MUJOCO_DEFAULT_DT 2e-3

/* The modes' native_constants (engine.h's wb_native_const), MuJoCo's
 * numbers as this adapter set them, in MJCF's names (none for
 * mujoco-forced, whose feet collide with nothing):
 *   opt.timestep [s]; opt.cone (0 pyramidal, 1 elliptic: mjtCone);
 *   opt.noslip_iterations; opt.impratio;
 * and for each foot geom N = 1, 2:
 *   footN.priority, footN.condim, footN.friction[0] (the sliding
 *   friction; the foot's priority makes its friction the contact's);
 *   footN.normalisation [1/kg] (native modes): A, MuJoCo's normalisation
 *   of the foot's contact row, so that a direct solref (-kp A, -kd A)
 *   gives a spring kp [N/m] and a damper kd [N s/m] (docs/engines.md,
 *   "What MuJoCo's soft contact computes");
 *   footN.solref[0], footN.solref[1] (not mujoco-native, which re-derives
 *   them at each collision): direct form (<= 0) -stiffness [1/s^2] and
 *   -damping [1/s], i.e. (-kp A, -kd A) for mujoco-native-fixed; standard
 *   form (> 0) timeconst [s] and dampratio [-];
 *   footN.solimp[0..4]: dmin, dmax, width [m], midpoint, power. */
extern const wb_engine_ops wb_engine_mujoco_forced;
extern const wb_engine_ops wb_engine_mujoco_native;
extern const wb_engine_ops wb_engine_mujoco_native_fixed;
extern const wb_engine_ops wb_engine_mujoco_default;

/** For tests: MuJoCo's joint-space mass matrix now (mj_fullM), in qpos
 *  order, i.e. the paper's (x0, y0, theta1, theta2). */
void wb_mujoco_mass_matrix(const void *content, double M[4][4]);

/** For tests: the largest |z| [m] of the bodies' and feet's positions and
 *  the largest out-of-plane tilt of their frames (|R_xz|, |R_yz|) now. */
double wb_mujoco_planarity(const void *content);

/** For tests: what the last step put into the generalized forces, as
 *  MuJoCo holds them after mj_step (they describe the step's start for
 *  Euler): qfrc_passive (the forced law, mjcb_passive) and
 *  qfrc_constraint (the native contact), in qpos order; and the state
 *  (q, qd) at that step's start. */
void wb_mujoco_last_step(const void *content, double passive[4], double constraint[4], double q0[4],
                         double qd0[4]);

/** For tests: the contact row normalisation of leg i's foot, i.e. what
 *  the direct-form solref is multiplied by so that MuJoCo's contact force
 *  is the spring and damper wanted [1/kg]. */
double wb_mujoco_normalisation(const void *content, int leg);

/** For tests: loads MJCF text from memory (mj_loadXML through a VFS),
 *  makes its data and takes `steps` steps, every MuJoCo error caught.
 *  Returns WB_OK, or WB_ERR_INPUT with MuJoCo's compiler message (a model
 *  it cannot build), or WB_ERR_SOLVER with its runtime error (mju_error),
 *  in err. */
int wb_mujoco_try_xml(const char *xml, int steps, wb_error *err);

/** For tests: raises MuJoCo's error (mju_error_s) with msg, as MuJoCo
 *  itself would on a failure inside mj_step.  MuJoCo's default handler
 *  exits the process; this file's jumps back: returns WB_ERR_SOLVER with
 *  "MuJoCo error: msg" in err. */
int wb_mujoco_raise(const char *msg, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
