/* walkbench tests — a scripted fake engine (test-only).
 *
 * An engine whose motion is not simulated but read from a script: q(t) is
 * piecewise linear between knots (constant before the first and after the
 * last), qd its slope (at a knot, the slope of the piece that ends there;
 * at t = 0, of the first piece).  It steps at a fixed dt (its one
 * parameter) and never past the run loop's t_stop, so that a test knows
 * the state at every step end exactly and can compute where the run loop's
 * guards cross: the run loop's crossing logic, not physics, is under test.
 *
 * Two modes, both WB_MODE_FORCED (the contract they follow is the forced
 * one: forces() is defined at every time, the roles reach each call):
 *   fake_engine           no WB_ENGINE_LOCATES_EVENTS: the run loop detects the
 *                         crossings between steps and interpolates;
 *   fake_engine_locating  WB_ENGINE_LOCATES_EVENTS: advance() stops at the first
 *                         guard root inside the step (bisected to the
 *                         adjacent double on the script's exact q(t)) and
 *                         reports every guard that changed sign there.
 *                         Its sign rule: a guard's side is the sign of its
 *                         last nonzero value; a change of side is a
 *                         crossing, a touch of zero that turns back is
 *                         none, and a guard that starts at exactly zero
 *                         crosses at once in the direction it leaves.
 *
 * The script is process-wide (fake_use(), read at create()): the modes are
 * flagged WB_ENGINE_PROCESS_GLOBAL.  create() refuses a description whose
 * [initial] x0, y0, theta1, theta2 differ from the script's q(0), since
 * the run loop starts its role machine from the description.
 */
#ifndef WALKBENCH_FAKE_ENGINE_H
#define WALKBENCH_FAKE_ENGINE_H

#include "walkbench/engine.h"

/** One knot: at time t [s], the paper's q (x0, y0, theta1, theta2). */
typedef struct fake_knot {
    double t;
    double q[4];
} fake_knot;

/** The forces the script applies at time t, state q, for the roles given;
 *  delta, delta_dot, vt and cop are filled in before the call from the
 *  geometry (N = f = 0, contacts = 0). */
typedef void (*fake_force_fn)(void *user, double t, const double q[4], const wb_roles *roles,
                              wb_foot_force out[2]);

typedef struct fake_script {
    const fake_knot *knot; /**< times strictly increasing, knot[0].t = 0 */
    int n;
    fake_force_fn forces;  /**< nullable: no force */
    void *user;
} fake_script;

extern const wb_engine_ops fake_engine;
extern const wb_engine_ops fake_engine_locating;

/** The script every fake engine created from now on follows (s must
 *  outlive them). */
void fake_use(const fake_script *s);

/** The script's q and qd (nullable) at time t. */
void fake_q(const fake_script *s, double t, double q[4], double qd[4]);

/** d with its initial state set to s's at t = 0 (velocities from qd). */
wb_desc fake_desc(const wb_desc *d, const fake_script *s);

/* A walking script for Table I's legs (l = 0.4, r = 0.08): a gait of
 * steps of FAKE_WALK_STEP s, each made of four pieces of equal time
 * structure, with the hip moving forwards at 0.5 m/s.  Leg a is the
 * stance leg, b the swing leg, lead/trail angles FAKE_LEAD / FAKE_TRAIL:
 *   lift   [0, 4u]:   angles fixed (a at +TRAIL, b at -LEAD); the hip rises
 *                     from FAKE_Y_LOW to FAKE_Y_HIGH: b lifts off;
 *   swing  [4u, 20u]: a goes to -TRAIL, b to +LEAD, the hip high: b's foot
 *                     scuffs (in and out of the ground), b passes a (arm);
 *   strike [20u, 24u]: angles fixed, the hip drops to FAKE_Y_LOW: b's heel
 *                     strikes;
 *   vault  [24u, 28u]: the hip low, a goes to -LEAD, b to +TRAIL (both feet
 *                     in the ground): the next step, roles swapped.
 * with u = FAKE_WALK_STEP / 28.  Leg 1 is a in the first step.  The heel
 * strike of every step is at an exactly known time (angles fixed, the hip
 * linear): fake_walk_strike_time(). */
#define FAKE_WALK_STEP 0.4375 /* [s]: 28 u with u = 1/64 s */
#define FAKE_WALK_U (FAKE_WALK_STEP / 28.0)
#define FAKE_LEAD 0.2
#define FAKE_TRAIL 0.15
#define FAKE_Y_LOW 0.3925
#define FAKE_Y_HIGH 0.395
#define FAKE_WALK_V 0.5 /* [m/s] */

/** Writes the knots of `steps` steps into k (room for 4 steps + 1 knots);
 *  returns how many. */
int fake_walk(fake_knot *k, int steps);

/** Time of the heel strike that ends step j (0-based) of fake_walk, for
 *  d's legs: where the swing foot's delta is zero with the angles fixed and
 *  the hip linear in time (so also where the run loop's interpolation
 *  puts it when dt divides FAKE_WALK_U). */
double fake_walk_strike_time(const wb_desc *d, int j);

#endif
