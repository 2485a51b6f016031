/* walkbench — gait analysis (docs/model.md §7).
 *
 * Fed by the run loop with every heel strike and every sample of the
 * contact forces; computes per-step records and the steady-gait summary.
 * Step k runs from heel strike k-1 to heel strike k: its length is
 * x_k - x_{k-1}, and its peaks, double-support time and slip are those
 * seen in [t_{k-1}, t_k), so they include the impact of strike k-1.
 */
#ifndef WALKBENCH_GAIT_H
#define WALKBENCH_GAIT_H

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** One complete step, ended by a heel strike. */
typedef struct wb_step {
    int leg;                  /**< the leg that struck at the end (0 or 1) */
    double t;                 /**< time of that heel strike [s] */
    double x_contact;         /**< its contact point x0 + (l - r) sin theta [m] */
    double hip_x;             /**< hip x0 at the strike [m] */
    double hip_x_start;       /**< hip x0 at the strike that began the step [m] */
    double theta_stance;      /**< striking leg's angle at the strike [rad] */
    double theta_trail;       /**< the other leg's angle at the strike [rad] */
    double length;            /**< x_k - x_{k-1} [m] */
    double period;            /**< t_k - t_{k-1} [s] */
    double peak_normal[2];    /**< peak N of each foot during the step [N] */
    double peak_friction[2];  /**< peak |f| of each foot during the step [N] */
    double double_support;    /**< time with both legs in stance [s] */
    double friction_tv;       /**< total variation of the friction over the
                                   step, sum over samples of |f - f_prev|,
                                   both feet [N]: chatter inflates it */
    int slipped;              /**< a foot slipped: |vt| > vd while N > 0 */
    /* The energy books of the step (docs/model.md §7): E = T + V, the
     * kinetic energy and the potential in the ramp's gravity (no elastic
     * energy of the feet: what the feet store is in the contact's work). */
    double energy_change;     /**< E at this strike less E at the last [J] */
    double work_normal;       /**< the normal forces' work, sum over the feet
                                   of the integral of N v_n [J] (v_n = -delta_dot,
                                   the contact point's velocity along +Y) */
    double work_friction;     /**< the friction forces' work, integral of f v_t [J] */
    double work_slope;        /**< gravity's work, -(change of V) [J] */
    double slope_work;        /**< the normalisation: m g L sin(gamma) with m the
                                   walker's whole mass and L this step's length
                                   [J]; NaN unless L > 0 and gamma > 0 */
    double energy_residual;   /**< (energy_change - work_normal - work_friction)
                                   / slope_work [-]: energy the engine made (> 0)
                                   or lost (< 0) that no force accounts for */
    double normal_rel;        /**< work_normal / slope_work [-] */
    double friction_rel;      /**< work_friction / slope_work [-] */
} wb_step;

/** The accumulating analysis.  Zero-initialise, then wb_gait_init(). */
typedef struct wb_gait {
    wb_step *steps;       /**< complete steps, oldest first (owned) */
    int nsteps, cap;
    int strikes;          /**< heel strikes seen (one more than nsteps once
                               the first has happened) */
    wb_step open;         /**< the step in progress */
    double vd;            /**< slip threshold [m/s] */
    double last_f[2];     /**< each foot's friction at the last sample [N] */
    double slope_force;   /**< m g sin(gamma), the walker's weight along the
                               slope [N]: slope_work = slope_force L */
    int sampled;          /**< a sample has been seen */
} wb_gait;

/** Longest gait cycle the classifier tries. */
#define WB_GAIT_MAX_PERIOD 8

/** Steady-gait summary over the last full gait cycle. */
typedef struct wb_gait_summary {
    int period;           /**< 1 to 8; 0 = aperiodic (or too few steps) */
    double cycle_spread;  /**< the largest relative difference between steps
                               one period apart over the test's window
                               (wb_gait_spread) at `period`; aperiodic: the
                               smallest over the periods 1-8 that have
                               enough steps (NaN if none has) */
    int spread_period;    /**< the period cycle_spread was measured at */
    int cycle_steps;      /**< steps averaged: period, or 2 when aperiodic */
    double step_length;   /**< mean over the cycle [m] (NaN: no step) */
    double step_period;   /**< mean over the cycle [s] */
    double speed;         /**< sum of lengths / sum of periods [m/s] */
    double hip_speed;     /**< hip x0 advance over the cycle / its time [m/s] */
    double peak_normal;   /**< largest N of either foot in the cycle [N] */
    double peak_friction; /**< largest |f| in the cycle [N] */
    double double_support;/**< mean double-support time per step [s] */
    double friction_tv;   /**< mean total variation of friction per step [N] */
    int slipped;          /**< any slip in the cycle */
    /* The energy books over the cycle's steps, twice as many when they are
     * odd (a period-1 cycle: its last two steps), so that each leg's
     * strike ends one: an engine may keep them differently for each leg
     * (ODE's steps lose 1.22 % and 0.64 % of the slope's work in turn, at
     * 5e-4 s on Table I's period-1 gait). */
    double energy_residual; /**< the step energy_residual of the largest
                                 magnitude, its sign kept [-] */
    double work_normal;   /**< mean normal_rel per step [-] */
    double work_friction; /**< mean friction_rel per step [-] */
} wb_gait_summary;

int wb_gait_init(wb_gait *g, const wb_desc *d);
void wb_gait_free(wb_gait *g);

/** Accounts the interval [t0, t1] [s] during which the roles were
 *  `stance` (1 per stance leg) — for double support. */
void wb_gait_interval(wb_gait *g, double t0, double t1, const int stance[2]);

/** Accounts a sample of the applied forces: normal N [N], friction f [N],
 *  slip velocity vt [m/s] of each foot. */
void wb_gait_sample(wb_gait *g, const double N[2], const double f[2], const double vt[2]);

/** Accounts a piece of the energy books to the step in progress: the
 *  change of E = T + V [J], the normal and friction forces' work [J] and
 *  gravity's work [J] over it (the run loop's, between two advances or
 *  the parts of one between its crossings). */
void wb_gait_energy(wb_gait *g, double energy_change, double work_normal, double work_friction,
                    double work_slope);

/** A heel strike of leg `leg` at time t [s]; x_contact, hip_x [m], angles
 *  [rad].  Returns the completed step, or NULL for the first strike (or
 *  when out of memory, with *oom set). */
const wb_step *wb_gait_strike(wb_gait *g, int leg, double t, double x_contact,
                              double hip_x, double theta_stance, double theta_trail,
                              int *oom);

/** The spread of the last 2 p m steps (m = 3) at period p: the largest of
 *  |L_j - L_{j-p}| / max(|L_j|, |L_{j-p}|) and the same for the step period
 *  T, over those steps.  NaN when there are fewer than 2 p m + p steps.
 *  Pure. */
double wb_gait_spread(const wb_step *steps, int n, int p);

/** The smallest p in 1..WB_GAIT_MAX_PERIOD whose spread is <= tol: the last
 *  2 p m steps repeat with period p.  0 if none (aperiodic, or too few
 *  steps).  Every period is tried, not only powers of two: a fixed time
 *  grid that aliases the heel strike can make steps repeat every 3.  Pure. */
int wb_gait_classify(const wb_step *steps, int n, double tol);

/** The summary of the analysis so far, with tolerance tol for the period. */
wb_gait_summary wb_gait_summarize(const wb_gait *g, double tol);

#ifdef __cplusplus
}
#endif
#endif
