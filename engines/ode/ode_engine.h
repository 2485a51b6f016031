/* walkbench — the walker in the Open Dynamics Engine (engines/ode).
 *
 * Nothing outside this folder includes ODE's headers.  The modes'
 * tables and their documented defaults; ode_probe.h has what the ODE
 * tests read of ODE itself.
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

#ifdef __cplusplus
}
#endif
#endif
