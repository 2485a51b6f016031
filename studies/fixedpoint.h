/* walkbench — periodic gaits as fixed points of the step-to-step map, their
 * Floquet multipliers, and their continuation (`walkbench fixedpoint`).
 *
 * The section: the state a delay tau after a heel strike (tau = 50 ms, past
 * the impact and the trailing leg's lift-off, so that docs/model.md §6's rule 1
 * gives the state its true roles), with the translation x0 removed.  The
 * map P takes such a state to the same point of the next step, the legs
 * relabelled (swapped) after each step: the symmetric walker's period-one
 * gait is a fixed point of P, a period-n gait one of P^n.  Newton's method
 * solves P^n(s) = s with the Jacobian from the engine's forward
 * sensitivities where it has them (the reference: wb_fp_sens_jacobian), by
 * central differences elsewhere; the Floquet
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

/** How the map's Jacobian is obtained (docs/studies.md, "Fixed points in
 *  every engine"). */
typedef enum wb_fp_method {
    WB_FP_AUTO = 0,   /**< sensitivities where the engine has them (the reference), else
                           central differences for the reference, least squares otherwise */
    WB_FP_CENTRAL,    /**< central differences of step 1e-6 in every coordinate: a smooth map only */
    WB_FP_LSQ,        /**< least squares on the slow manifold over 24 random pairs, the step
                           the smallest of 1e-3 .. 2e-2 of each coordinate's scale that the
                           map's roughness allows: a rough (fixed-step) map */
    WB_FP_SENS        /**< the engine's forward sensitivities (wb_engine_has_sens: the
                           reference's CVODES), with the strike time's correction
                           (wb_fp_sens_jacobian): exact to the integration's tolerance */
} wb_fp_method;

/** "auto", "central", "least_squares", "sensitivities". */
const char *wb_fp_method_name(wb_fp_method m);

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
    int nmult;                  /**< multipliers resolved: 7 (central), 5 (least squares: the two
                                     fast ones of the contact, below 0.01, are not) */
    double mult_u[WB_FP_DIM];   /**< each multiplier's standard uncertainty (of its modulus) */
    double mult_u_re[WB_FP_DIM], mult_u_im[WB_FP_DIM]; /**< of its real and |imaginary| parts */
    double max_mult_u;          /**< max_mult's standard uncertainty */
    wb_fp_method method;        /**< the method used (never AUTO) */
    double tol;                 /**< the residual asked of Newton (max norm, SI): 1e-10, or
                                     5 times the map's measured roughness if larger;
                                     sensitivities: 100 times the map's rtol (its noise) */
    double noise;               /**< the map's measured roughness (least squares: the fit's
                                     residual std; central: 0, not measured) [SI] */
    double noise_length;        /**< the same of the step length (least squares; 0 central) [m] */
    double noise_state[WB_FP_DIM]; /**< the same of each section coordinate, SI */
    int maps;                   /**< maps per Jacobian (sensitivities: runs of P^m with them,
                                     at the map's rtol and ten times it for the uncertainty) */
    double step;                /**< the difference step: central, absolute [SI]; least squares,
                                     relative to each coordinate's scale max(|s_i|, 0.1);
                                     sensitivities: 0 */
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

/** dP^n/ds at s from the engine's forward sensitivities (an engine with
 *  them: wb_engine_has_sens), column-major (J[7 c + r] = dP_r/ds_c), the
 *  Jacobian wb_fp_solve uses for such an engine.  Returns 0, or -1 if the
 *  walker fell, diverged, did not strike or the engine has none. */
int wb_fp_sens_jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                        double J[WB_FP_DIM * WB_FP_DIM]);

/** Newton's method for P^n(s) = s from *guess (the section state; NULL:
 *  the description's initial state walked for 40 steps first), then the
 *  orbit's least period and its multipliers.  Returns WB_OK with
 *  fp->converged = 0 and fp->why when no fixed point was found (the walker
 *  fell, Newton did not converge: a result of the solve); an error code
 *  (WB_ERR_INPUT for a bad n or a description the engine cannot build,
 *  the engine's code otherwise) when it could not be attempted. */
int wb_fp_solve(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fixedpoint *fp,
                wb_error *err);

/** OR'ed into wb_fp_solve_with's method: the multipliers without their
 *  uncertainty (mult_u and max_mult_u NaN), for a search that needs only
 *  how many lie outside the unit circle (the paper's doubling slopes):
 *  one final Jacobian instead of two.  A rough map's (least squares) are
 *  the bootstrap's, and kept. */
#define WB_FP_NO_UNCERTAINTY 0x100

/** wb_fp_solve with the Jacobian's method chosen. */
int wb_fp_solve_with(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fp_method method,
                     wb_fixedpoint *fp, wb_error *err);

/** A documented push of the settled gait (at the section: 0.05 s after a
 *  heel strike, leg 1 the stance leg). */
typedef enum wb_push_kind {
    WB_PUSH_HIP_VELOCITY, /**< the hip's forward velocity vx0 += size [m/s], the rest unchanged */
    WB_PUSH_SWING_ANGLE   /**< the swing leg's angle theta2 += size [rad], the rest unchanged */
} wb_push_kind;

/** "hip_velocity", "swing_angle". */
const char *wb_push_name(wb_push_kind kind);

/** The four pushes walked back from: each kind at two sizes. */
enum { WB_NPUSH = 4, WB_PUSH_STEPS = 24 };
extern const struct wb_push_def {
    wb_push_kind kind;
    double size;   /**< m/s or rad */
} wb_push_defs[WB_NPUSH];

/** The walk back from a push, and its dominant multiplier by Prony's method:
 *  the deviations from the gait's of the step length and of the section's
 *  five slow coordinates, x_k (k = 0 the step of the push), all fitted by
 *  one linear prediction x_{k+2} = a x_{k+1} + b x_k (least squares, each
 *  row scaled by its size) over the steps from the 4th on while |x_k|
 *  stays above that channel's noise floor (10 times the map's measured
 *  roughness of it); the prediction's characteristic roots are the
 *  dominant multipliers, their modulus the decay per step and their
 *  argument the rotation per step. */
typedef struct wb_push_response {
    wb_push_kind kind;
    double size;        /**< m/s or rad */
    int fell;           /**< the walker fell after the push */
    int fitted;         /**< enough steps above the noise floor were fitted */
    int steps;          /**< steps of the step length above its floor (0: none fitted) */
    int rows;           /**< rows of the prediction, over every channel */
    double floor;       /**< the noise floor of the step length's deviations [m] */
    double re, im;      /**< the dominant root (im >= 0) */
    double modulus, u_modulus;   /**< |root|: the decay per step, and its standard uncertainty */
    double rotation, u_rotation; /**< arg(root) [rad per step], and its standard uncertainty */
    double dev[WB_PUSH_STEPS];   /**< x_k [m] */
} wb_push_response;

/** The four pushes of wb_push_defs from fp's fixed point (period 1 or 2),
 *  each walked WB_PUSH_STEPS steps.  Returns WB_OK
 *  (falls and fits that could not be made are results), or an engine's
 *  error code when a run could not be made. */
int wb_fp_push(const wb_desc *d, const wb_engine_ops *e, const wb_fixedpoint *fp, wb_push_response out[WB_NPUSH],
               wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
