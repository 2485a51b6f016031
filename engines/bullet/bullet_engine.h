/* walkbench — the walker in Bullet 3.24, double precision (engines/bullet).
 *
 * A C interface to the project's only C++: nothing outside this folder sees
 * a Bullet type, and no C++ exception crosses it.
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

/** For tests: the walker's linear momentum now [kg m/s] (x, y), its total
 *  mass times gravity [N] (x, y), and the sum of the contact forces applied
 *  during the last step [N] (x, y). */
void wb_bullet_momentum(const void *content, double P[2], double W[2], double F[2]);

/** For tests, the implicit modes: what a foot's rows saw in the last step. */
typedef struct wb_bullet_row {
    int on;           /**< the foot had contact rows in the last step */
    double delta;     /**< its penetration at the step's start [m] */
    double rate;      /**< its penetration rate at the step's start [m/s] */
    double vt;        /**< its slip velocity at the step's start [m/s] */
    double rate1;     /**< the normal row's velocity at the solution: the
                           penetration rate of the foot's material point at
                           the step's start pose, with the end-of-step
                           velocities [m/s] */
    double vt1;       /**< the friction row's: that point's slip [m/s] */
} wb_bullet_row;

/** For tests: the rows of the last step (implicit modes; zeros otherwise). */
void wb_bullet_rows(const void *content, wb_bullet_row out[2]);

#ifdef __cplusplus
}
#endif
#endif
