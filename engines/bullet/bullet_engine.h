/* walkbench — the walker in Bullet 3.24, double precision (engines/bullet).
 *
 * A C interface to C++: nothing outside this folder sees a Bullet type,
 * and no C++ exception crosses it (every hook runs under wb::guarded,
 * engines/cxx_guard.hpp).  The modes' tables and their documented
 * defaults; bullet_probe.h has what the Bullet tests read of Bullet
 * itself.
 *
 * A library fault (the fault hook, engine.h) is Bullet running out of
 * memory.  Bullet has no error channel of its own: it returns no error
 * codes, throws no exceptions of its own and its btAssert is compiled out
 * of Debian's build.  What does reach a caller is an allocation that
 * fails: every allocation Bullet makes goes through btAlignedAllocInternal
 * to the allocator set with btAlignedAllocSetCustom, and an allocator that
 * cannot allocate throws std::bad_alloc, as operator new does, out of the
 * Bullet call that allocated.  The adapter sets that allocator once per
 * process: malloc and free, what Bullet's default calls, except while a
 * hook of an engine whose fault is armed runs on the same thread (a
 * thread-local switch: other engines and threads are untouched), when it
 * throws.  The hooks' own reads of Bullet (a body's transform and
 * velocity, a manifold's points) are member reads that allocate nothing,
 * and a step of the walker's world reuses the arrays it allocated in the
 * first steps, so an armed hook first makes the Bullet query of the feet's
 * contacts, btCollisionWorld::contactTest of each leg: its collision
 * algorithm (btCompoundCollisionAlgorithm, the leg being a compound shape)
 * allocates its children's array, the allocation fails inside Bullet, and
 * the exception leaves contactTest.  The guard reports it as the hook's
 * failure, "NAME: Bullet: btAlignedAllocInternal: out of memory (...)".
 */
#ifndef WALKBENCH_BULLET_ENGINE_H
#define WALKBENCH_BULLET_ENGINE_H

#include "walkbench/adapter.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time steps [s]: the largest of the dt ladder at which each mode
 *  agrees with the reference core to 1 % on Table I (docs/engines.md). */
#define WB_BULLET_FORCED_DT 1e-4
#define WB_BULLET_NATIVE_DT 5e-4
#define WB_BULLET_IMPLICIT_DT 5e-4

/** The implicit modes' defaults (docs/engines.md): the normal force's theta,
 *  the most solves per step and when the passes stop. */
#define WB_BULLET_IMPLICIT_THETA 0.5
#define WB_BULLET_IMPLICIT_PASSES 4
#define WB_BULLET_IMPLICIT_PASS_TOL 1e-3

/** bullet-native's and bullet-mb-native's delta_floor [m] (adapter.h,
 *  wb_native_spring): a contact that begins within a step (Bullet makes
 *  its manifold point before the foot is in the ground) has a stiffness. */
#define WB_BULLET_DELTA_FLOOR WB_NATIVE_DELTA_FLOOR

/** Constraint solver iterations (Bullet's default is 10).  Measured on
 *  Table I, 20 s, bullet-native at its default dt (docs/engines.md): 20,
 *  100 and 200 iterations give the same gait to every printed digit; 10
 *  moves the step length by 3e-5 relative. */
#define WB_BULLET_SOLVER_ITERATIONS 20

extern const wb_engine_ops wb_engine_bullet_forced;
extern const wb_engine_ops wb_engine_bullet_native;
extern const wb_engine_ops wb_engine_bullet_mb_forced;
extern const wb_engine_ops wb_engine_bullet_mb_native;
extern const wb_engine_ops wb_engine_bullet_implicit;
extern const wb_engine_ops wb_engine_bullet_mb_implicit;
extern const wb_engine_ops wb_engine_bullet_native_fixed;
extern const wb_engine_ops wb_engine_bullet_mb_native_fixed;

#ifdef __cplusplus
}
#endif
#endif
