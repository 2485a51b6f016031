/* walkbench — the walker's kinematics and Lagrangian (docs/model.md §2–§3).
 *
 * Generalized coordinates q = (x0, y0, theta1, theta2) [m, m, rad, rad] and
 * their rates qd [m/s, m/s, rad/s, rad/s].  Leg indices are 0 and 1 (the
 * paper's legs 1 and 2).  The trigonometry of a configuration is computed
 * once into a wb_pose and shared by every function that needs it: in the
 * reference core's right-hand side it was most of the cost.  All functions
 * here are pure.
 */
#ifndef WALKBENCH_WALKER_H
#define WALKBENCH_WALKER_H

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { WB_X0 = 0, WB_Y0 = 1, WB_TH1 = 2, WB_TH2 = 3, WB_NQ = 4 };

/** The trigonometry of one configuration. */
typedef struct wb_pose {
    const double *q; /**< the coordinates it was made from (not owned) */
    double s[2], c[2]; /**< sin and cos of theta_i */
    double sg, cg;     /**< sin and cos of the slope gamma */
} wb_pose;

/** Contact kinematics of one foot (docs/model.md §3). */
typedef struct wb_foot {
    double delta;     /**< penetration [m]; > 0 in the ground */
    double delta_dot; /**< its rate [m/s]; > 0 going deeper */
    double vt;        /**< slip velocity of the foot's material point at D [m/s] */
    double x, y;      /**< the foot's lowest point D [m] (y = -delta) */
} wb_foot;

/** The pose of q (q must outlive it). */
wb_pose wb_walker_pose(const wb_desc *d, const double q[4]);

/** Moves pose p, whose slope terms are already set (by wb_walker_pose), to
 *  q: recomputes only what depends on q.  For hot loops. */
void wb_walker_pose_move(wb_pose *p, const double q[4]);

/** Foot kinematics of leg i at (q, qd). */
wb_foot wb_walker_foot(const wb_desc *d, const wb_pose *p, int i, const double qd[4]);

/** The symmetric positive-definite mass matrix M(q) [kg, kg m, kg m^2]. */
void wb_walker_mass_matrix(const wb_desc *d, const wb_pose *p, double M[4][4]);

/** An engine's mass matrix Mu in its own rates u = T qd (qd the paper's
 *  rates, T constant) in the paper's coordinates: M = T^T Mu T, in the
 *  units of wb_walker_mass_matrix (kg, kg m, kg m^2).  For the adapters'
 *  checks against wb_walker_mass_matrix.  Pure. */
void wb_mass_to_paper(const double T[4][4], const double Mu[4][4], double M[4][4]);

/** The right-hand side without contact: gravity and the velocity-squared
 *  terms, so that M qdd = b + Q_contact [N, N, N m, N m]. */
void wb_walker_bias(const wb_desc *d, const wb_pose *p, const double qd[4], double b[4]);

/** Adds the generalized force of a contact force (f along X, N along Y,
 *  acting at leg i's foot point D) to Q [N, N, N m, N m]. */
void wb_walker_add_contact(const wb_desc *d, const wb_pose *p, int i, double N,
                           double f, double Q[4]);

/** Kinetic energy [J]. */
double wb_walker_kinetic(const wb_desc *d, const wb_pose *p, const double qd[4]);

/** Gravitational potential energy [J], zero at the origin. */
double wb_walker_potential(const wb_desc *d, const wb_pose *p);

#ifdef __cplusplus
}
#endif
#endif
