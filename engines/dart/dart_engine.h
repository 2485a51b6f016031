/* walkbench — the walker in DART 6.12 (engines/dart).
 *
 * A C interface to a C++ adapter: nothing outside this folder sees a DART
 * type, and no C++ exception crosses it (every one becomes an engine error,
 * WB_ERR_SOLVER).
 */
#ifndef WALKBENCH_DART_ENGINE_H
#define WALKBENCH_DART_ENGINE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time steps [s] (docs/engines.md's dt ladders). */
#define WB_DART_FORCED_DT 1e-4
#define WB_DART_RIGID_DT 1e-3

/** dart-rigid's lift-off threshold [m]: DART's rigid contact holds a stance
 *  foot at a penetration near 0 that jitters about it, so the engine's
 *  ground lies this far below the role machine's (Y = 0): a stance foot
 *  rests at delta ~ this, and lifts off when it has risen this far above
 *  its rest (docs/engines.md measures the smallest that works). */
#define WB_DART_LIFTOFF 1e-5

extern const wb_engine_ops wb_engine_dart_forced;
extern const wb_engine_ops wb_engine_dart_rigid;

/** For tests: the mass matrix of the paper's coordinates (x0, y0, theta1,
 *  theta2) at the engine's current state, from DART's own (the skeleton's
 *  getMassMatrix in its coordinates, transformed by the map from the
 *  paper's rates to them). */
void wb_dart_mass_matrix(const void *content, double M[4][4]);

/** For tests: puts the walker in the state (q, qd) of the paper's
 *  coordinates.  Returns WB_OK, or WB_ERR_SOLVER with the reason. */
int wb_dart_set_state(void *content, const double q[4], const double qd[4], wb_error *err);

/** For tests: writes DART's process-wide error reduction parameter, as other
 *  code in the process could (dart-rigid's next step then fails). */
void wb_dart_set_global_erp(double erp);

#ifdef __cplusplus
}
#endif
#endif
