/* walkbench — the walker in DART 6.12 (engines/dart).
 *
 * A C interface to a C++ adapter: nothing outside this folder sees a DART
 * type, and no C++ exception crosses it (every hook runs its DART calls
 * under engines/cxx_guard.hpp's wb::guarded: an exception out of DART
 * becomes the hook's WB_ERR_SOLVER, "NAME: DART: what()").
 *
 * The in-code modes have one create (the mode is the table's) and the optional
 * hooks planarity, mass_matrix (DART's Skeleton::getMassMatrix mapped to
 * the paper's coordinates), set_state (the skeleton's coordinates are the
 * paper's: exact) and fault; dart-rigid has forces_at_start (the feet's
 * geometry with no force: a rigid contact has none before its LCP).
 *
 * The fault hook makes DART itself raise an exception, from inside
 * libdart, in every later call of the hook named: DART 6.12's core reports
 * its checks on dterr and carries on, and raises in one place only,
 * ResourceRetriever::readAll, when no resource is retrieved for the URI it
 * is given.  So the faulted hook (advance, state or forces, and
 * forces_at_start with forces) first asks DART's LocalResourceRetriever to
 * read "walkbench-fault:<hook>" (a scheme it serves no file for, so nothing
 * is looked up on disk), and DART's std::runtime_error ("Failed retrieving
 * a resource from 'walkbench-fault:state'.") is the hook's failure.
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

/** The modes built from their own file (engine.h's from_file):
 *  dart-urdf-forced, dart-urdf-rigid (DartLoader on the walker's URDF: the
 *  same skeleton as the in-code modes', PlanarJoint and RevoluteJoint, the
 *  same numbers) and dart-sdf-forced, dart-sdf-rigid (SdfParser on its
 *  SDF: prismatic X, prismatic Y and a revolute joint per leg, two dummy
 *  links of WB_MODEL_DUMMY_MASS).  The rigid ones take each foot's shape
 *  and placement from the file and set its friction and restitution as
 *  dart-rigid does (neither loader reads them); their ground is
 *  dart-rigid's (`liftoff` below Y = 0).  Their
 *  create writes the mode's model_file() to a temporary file (TMPDIR or
 *  /tmp), loads it with DART's loader and removes it; the world around the
 *  loaded walker (gravity, step, initial state) is the in-code modes',
 *  because neither loader reads them from these files (docs/engines.md).
 *  twin_tol: their runs' step length and period against dart-forced's
 *  (measured in docs/engines.md). */
#define WB_DART_URDF_TWIN_TOL 0.0
/* The SDF's walker is another parameterization with dummy links: not the
 * same bits.  1e-6 (the bar the issue names) is the floor; above it the
 * conformance suite holds the run to three times the twin's own response
 * to a one-ulp change of its initial state, which dart-forced and
 * dart-rigid turn into 1e-4 to 1e-2 (docs/export.md: measured). */
#define WB_DART_SDF_RIGID_TWIN_TOL 1e-6
#define WB_DART_SDF_TWIN_TOL 1e-6

extern const wb_engine_ops wb_engine_dart_forced;
extern const wb_engine_ops wb_engine_dart_rigid;
extern const wb_engine_ops wb_engine_dart_urdf_forced;
extern const wb_engine_ops wb_engine_dart_sdf_forced;
extern const wb_engine_ops wb_engine_dart_urdf_rigid;
extern const wb_engine_ops wb_engine_dart_sdf_rigid;

#ifdef __cplusplus
}
#endif
#endif
