/* walkbench — what Bullet itself says of the walker, for the Bullet tests
 * (tests/test_bullet.c): the legs' momentum with the forces of the last
 * step, and what the implicit modes' contact rows saw in it.
 */
#ifndef WALKBENCH_BULLET_PROBE_H
#define WALKBENCH_BULLET_PROBE_H

#ifdef __cplusplus
extern "C" {
#endif

/** The walker's linear momentum now [kg m/s] (x, y), its total mass times
 *  gravity [N] (x, y), and the sum of the contact forces applied during
 *  the last step [N] (x, y), of a Bullet engine's content. */
void wb_bullet_momentum(const void *content, double P[2], double W[2], double F[2]);

/** What a foot's rows saw in the last step (implicit modes). */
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

/** The rows of the last step of a Bullet engine's content (implicit
 *  modes; zeros otherwise). */
void wb_bullet_rows(const void *content, wb_bullet_row out[2]);

#ifdef __cplusplus
}
#endif
#endif
