/* walkbench — the walker in MuJoCo 2.2 (Debian 12's libmujoco-dev 2.2.2),
 * engines/mujoco.
 *
 * Nothing outside this folder includes MuJoCo's headers.  The modes'
 * tables, their documented defaults and the names of their native
 * constants; mujoco_probe.h has what the MuJoCo tests read of MuJoCo
 * itself.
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
/* Besides: every mode's planarity, mass_matrix (mj_fullM in qpos order,
 * the paper's coordinates, without the hip's 1e-9 kg placeholder of a
 * walker with no hip mass), set_state (qpos, qvel := q, qd) and fault
 * (MuJoCo's own check of its data stack, mju_error "Stack overflow", in
 * every later call of the one faulted) hooks; the contact modes'
 * forces_at_start (MuJoCo's contact at the state, by mj_forward);
 * mujoco-native-fixed's snippets and snippet_read (its feet's MJCF, the
 * solref in direct and in standard form). */
extern const wb_engine_ops wb_engine_mujoco_forced;
extern const wb_engine_ops wb_engine_mujoco_native;
extern const wb_engine_ops wb_engine_mujoco_native_fixed;
extern const wb_engine_ops wb_engine_mujoco_default;
/* The same modes built from their own MJCF by mj_loadXML (from_file). */
extern const wb_engine_ops wb_engine_mujoco_mjcf_forced;
extern const wb_engine_ops wb_engine_mujoco_mjcf_native_fixed;
extern const wb_engine_ops wb_engine_mujoco_mjcf_default;
/* Built from the walker's URDF by mj_loadXML (from_file). */
extern const wb_engine_ops wb_engine_mujoco_urdf_forced;
extern const wb_engine_ops wb_engine_mujoco_urdf_native_fixed;
extern const wb_engine_ops wb_engine_mujoco_urdf_default;

#ifdef __cplusplus
}
#endif
#endif
