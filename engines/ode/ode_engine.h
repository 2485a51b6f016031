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

extern const wb_engine_ops wb_engine_ode_forced;
extern const wb_engine_ops wb_engine_ode_native;
extern const wb_engine_ops wb_engine_ode_native_fixed;

/** Largest out-of-plane excursion of the two bodies now: |z| [m] and the
 *  tilt of their Z axes [rad].  For tests. */
double wb_ode_planarity(const void *content);

#ifdef __cplusplus
}
#endif
#endif
