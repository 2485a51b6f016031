/* walkbench — the walker in Simbody 3.7 (engines/simbody).
 *
 * A C interface to a C++ adapter: nothing outside this folder sees a
 * Simbody type, and no C++ exception crosses it (every one becomes an
 * engine error, WB_ERR_SOLVER).
 */
#ifndef WALKBENCH_SIMBODY_ENGINE_H
#define WALKBENCH_SIMBODY_ENGINE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default integrator accuracy of each mode: Simbody's CPodes relative
 *  tolerance (its absolute tolerance is a tenth of it), chosen by the
 *  convergence check of docs/engines.md. */
#define WB_SIMBODY_FORCED_TOLERANCE 1e-7
#define WB_SIMBODY_NATIVE_TOLERANCE 1e-7

/** The ratio of the foot's Simbody stiffness parameter (E^(2/3)) to the
 *  ground's in simbody-native: the foot is this much stiffer, so that the
 *  contact point Simbody places between the surfaces in proportion to
 *  their compliance lies within delta / (1 + ratio) of the foot's lowest
 *  point, the paper's point D. */
#define WB_SIMBODY_FOOT_STIFFNESS_RATIO 1e9

extern const wb_engine_ops wb_engine_simbody_forced;
extern const wb_engine_ops wb_engine_simbody_native;

/** The same two modes with the events located by Simbody (the guards as
 *  event triggers, CPodes's root-finding; locates_events = 1) instead of
 *  interpolated by the run loop: not registered, kept for the measurement
 *  in docs/engines.md and its test (simbody_events_located_vs_interpolated)
 *  and for studies that need a run to stop exactly at a heel strike. */
extern const wb_engine_ops wb_engine_simbody_forced_located;
extern const wb_engine_ops wb_engine_simbody_native_located;

/** For tests: the mass matrix of the paper's coordinates (x0, y0, theta1,
 *  theta2) at the engine's current state, from Simbody's own (calcM in its
 *  mobilities, transformed by the map from the paper's rates to them). */
void wb_simbody_mass_matrix(const void *content, double M[4][4]);

/** For tests: puts the engine in the state (q, qd) of the paper's
 *  coordinates at its current time and restarts the integrator there.
 *  Returns WB_OK, or WB_ERR_SOLVER with the reason in *err. */
int wb_simbody_set_state(void *content, const double q[4], const double qd[4], wb_error *err);

/** For tests: a fault for the next advance.  WB_SIMBODY_FAULT_NAN puts a
 *  NaN into the state Simbody integrates; WB_SIMBODY_FAULT_THROW makes the
 *  forced law throw a C++ exception from inside Simbody's realization
 *  (forced mode only). */
enum { WB_SIMBODY_FAULT_NAN = 1, WB_SIMBODY_FAULT_THROW = 2 };
void wb_simbody_inject_fault(void *content, int kind);

#ifdef __cplusplus
}
#endif
#endif
