/* walkbench — periodic gaits as fixed points of the step-to-step map, their
 * Floquet multipliers, and their continuation (`walkbench fixedpoint`).
 *
 * The section: the state a delay tau after a heel strike (tau = 50 ms, past
 * the impact and the trailing leg's lift-off, so that docs/model.md §6's rule 1
 * gives the state its true roles), with the translation x0 removed.  The
 * map P takes such a state to the same point of the next step, the legs
 * relabelled (swapped) after each step: the symmetric walker's period-one
 * gait is a fixed point of P, a period-n gait one of P^n.  Newton's method
 * solves P^n(s) = s with the Jacobian by central differences; the Floquet
 * multipliers are the eigenvalues of dP^n/ds (LAPACKE_dgeev).  The section
 * is a delay after an event, not a hypersurface, so one multiplier is 0
 * (the direction along the flow collapses); the others are the gait's
 * Floquet multipliers, the same on any section.
 */
#ifndef WALKBENCH_FIXEDPOINT_H
#define WALKBENCH_FIXEDPOINT_H

#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Dimension of the section: (y0, theta1, theta2, vx0, vy0, omega1, omega2). */
enum { WB_FP_DIM = 7 };

/** Delay after the heel strike that defines the section [s]. */
#define WB_FP_DELAY 0.05

typedef struct wb_fixedpoint {
    int converged;              /**< a fixed point and its multipliers were found */
    int period;                 /**< the orbit's least period: the least m dividing the n
                                     asked with P^m(s) = s (so --period 3 on a period-one
                                     gait gives 1); the fields below are P^m's */
    int iterations;
    double residual;            /**< |P^m(s) - s|, max norm, SI */
    double s[WB_FP_DIM];        /**< the fixed point on the section */
    double step_length;         /**< mean over the orbit's steps [m] */
    double step_period;         /**< mean over the orbit's steps [s] */
    double mult_re[WB_FP_DIM], mult_im[WB_FP_DIM]; /**< multipliers, by |.| descending */
    double max_mult;            /**< the largest modulus, the zero one aside */
    int stable;                 /**< every multiplier inside the unit circle */
    char why[160];              /**< why Newton stopped, when not converged */
} wb_fixedpoint;

/** The section state of a description's initial state (x0 dropped). */
void wb_fp_section_of(const wb_initial *init, double s[WB_FP_DIM]);

/** The initial state of section state s: x0 = 0, the rest from s (the
 *  inverse of wb_fp_section_of). */
wb_initial wb_fp_initial_of(const double s[WB_FP_DIM]);

/** Applies the period-n map to s: out = P^n(s); *length and *period
 *  (nullable) receive the mean step length [m] and period [s].  Returns 0,
 *  or -1 if the walker fell, diverged or did not reach n heel strikes. */
int wb_fp_map(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
              double out[WB_FP_DIM], double *length, double *period);

/** Newton's method for P^n(s) = s from *guess (the section state; NULL:
 *  the description's initial state walked for 40 steps first), then the
 *  orbit's least period and its multipliers.  Returns WB_OK with
 *  fp->converged = 0 and fp->why when no fixed point was found (the walker
 *  fell, Newton did not converge: a result of the solve); an error code
 *  (WB_ERR_INPUT for a bad n or a description the engine cannot build,
 *  the engine's code otherwise) when it could not be attempted. */
int wb_fp_solve(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fixedpoint *fp,
                wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
