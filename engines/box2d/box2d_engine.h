/* walkbench — the walker in Box2D 2.4.1 (engines/box2d), the 2-D engine.
 *
 * A C interface to a C++ adapter: nothing outside this folder sees a Box2D
 * type, and no C++ exception crosses it (every hook runs its Box2D calls
 * under engines/cxx_guard.hpp's wb::guarded).
 *
 * Box2D is two-dimensional: the walker needs no planar constraint, and its
 * planarity is exact by construction (its planarity hook says so).  Box2D
 * 2.4 computes in single precision (float): every position, angle and
 * velocity it keeps is rounded to 24 bits, about 1e-7 m at the walker's
 * size, and the modes carry WB_ENGINE_SINGLE_PRECISION so that the
 * conformance suite compares them at that precision.
 *
 *   box2d-forced  no Box2D contact at all (the feet have no fixtures):
 *       before each b2World::Step the core's geometry and law at each
 *       loaded foot give (f, N), applied at the foot's contact point with
 *       b2Body::ApplyForce (Box2D clears the forces after the step).
 *   box2d-rigid   Box2D's own contact as the reinforcement-learning
 *       walkers get it (Gymnasium's BipedalWalker: b2World::Step at 50 Hz
 *       with 180 velocity and 60 position iterations, restitution 0):
 *       a circle fixture per foot, a static box for the ground, friction
 *       [contact] mud on both (Box2D mixes them as sqrt(mu1 mu2): mud);
 *       the stance/swing rule by a contact listener's PreSolve, which
 *       disables the contact of every foot the roles do not load; the
 *       force read back from PostSolve's impulses over the step.
 *
 * Box2D's contact has a skin: a polygon's surface lies b2_polygonRadius
 * (1 cm) outside its shape, its contact begins there, and its solver leaves
 * a body resting anywhere up to b2_linearSlop (5 mm) inside that skin.  So
 * box2d-rigid's box lies where its skin is `liftoff` below the role
 * machine's ground (Y = 0): Box2D's contact begins only after the role
 * machine's heel strike (a ready swing foot is loaded, engine.h, and a
 * skin above Y = 0 would catch it before its strike), a stance foot rests
 * between `liftoff` and `liftoff` + 5 mm deep, and it lifts off when it
 * has risen clear of the skin by `liftoff` (WB_BOX2D_LIFTOFF).
 *
 * Box2D has no error channel: its checks are assertions, compiled into
 * Debian's build (they abort the process), and a failing simulation shows
 * as a body state that is no longer finite.  So the adapter never hands
 * Box2D what its assertions reject (every state it is given is checked
 * finite first: a non-finite body in its broad-phase trips an assertion),
 * and every hook checks the bodies' state with Box2D's own b2Vec2::IsValid
 * and b2IsValid, before and after each step: a non-finite state is the
 * hook's failure, "NAME: Box2D: ...".  The fault hook makes Box2D's state
 * non-finite through its own setter (b2Body::SetLinearVelocity) in every
 * later call of the hook named, which that check must then report.
 */
#ifndef WALKBENCH_BOX2D_ENGINE_H
#define WALKBENCH_BOX2D_ENGINE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time steps [s]: the forced law's (the other families' forced
 *  step), and the reinforcement-learning walkers' 50 Hz (Gymnasium's
 *  BipedalWalker, FPS = 50). */
#define WB_BOX2D_FORCED_DT 1e-4
#define WB_BOX2D_RIGID_DT 0.02

/** Solver iterations per step (b2World::Step's velocityIterations and
 *  positionIterations): Box2D's manual's 8 and 3 for box2d-forced (only
 *  the hip joint is solved), BipedalWalker's 6 x 30 and 2 x 30 for
 *  box2d-rigid. */
#define WB_BOX2D_FORCED_VEL_ITERS 8
#define WB_BOX2D_FORCED_POS_ITERS 3
#define WB_BOX2D_RIGID_VEL_ITERS 180
#define WB_BOX2D_RIGID_POS_ITERS 60

/** box2d-rigid's lift-off threshold [m]: the skin of Box2D's ground lies
 *  this far below Y = 0. */
#define WB_BOX2D_LIFTOFF 1e-4

extern const wb_engine_ops wb_engine_box2d_forced;
extern const wb_engine_ops wb_engine_box2d_implicit;
extern const wb_engine_ops wb_engine_box2d_rigid;

#ifdef __cplusplus
}
#endif
#endif
