/* walkbench — the walker in Simbody 3.7 (engines/simbody).
 *
 * A C interface to a C++ adapter: nothing outside this folder sees a
 * Simbody type, and no C++ exception crosses it (every hook runs under
 * engines/cxx_guard.hpp's wb::guarded: an exception is the engine's error,
 * WB_ERR_SOLVER, with Simbody's message).  The modes' tables and their
 * documented defaults; the tables' hooks (mass_matrix, set_state, fault,
 * planarity) are all the tests need of the adapter.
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

/** The registered modes.  Both let the run loop find the guards' crossings
 *  between CPodes's steps; a copy of either table with
 *  WB_ENGINE_LOCATES_EVENTS added to its flags (and a name of its own)
 *  makes the guards Simbody event triggers instead, located by CPodes's
 *  root-finding (docs/engines.md measures both). */
extern const wb_engine_ops wb_engine_simbody_forced;
extern const wb_engine_ops wb_engine_simbody_native;

#ifdef __cplusplus
}
#endif
#endif
