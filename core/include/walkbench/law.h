/* walkbench — the paper's contact law (docs/model.md §4–§5), with its errata.
 *
 * Pure functions: no state, no side effects, the same answer for the same
 * arguments.  Every engine calls these, unchanged, to force its contact.
 */
#ifndef WALKBENCH_LAW_H
#define WALKBENCH_LAW_H

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** ADAMS' cubic step: h0 below x0, h1 above x1, and in between
 *  h0 + (h1 - h0) D^2 (3 - 2 D) with D = (x - x0) / (x1 - x0).
 *  Requires x1 > x0.  *dh (nullable) receives dSTEP/dx.  Pure. */
double wb_law_step(double x, double x0, double h0, double x1, double h1, double *dh);

/** Normal force [N] at penetration delta [m] (> 0: in the ground) and
 *  penetration rate delta_dot [m/s] (> 0: going deeper):
 *    N = max(0, k delta^3/2 + c delta^3/2 delta_dot) for delta > 0, else 0.
 *  The damping sign is docs/model.md §4's dissipative one (the paper prints -);
 *  the clamp means the ground never pulls.  dN_ddelta and dN_drate
 *  (nullable) receive the partial derivatives (0 where N is clamped).  Pure. */
double wb_law_normal(const wb_contact *c, double delta, double delta_dot,
                     double *dN_ddelta, double *dN_drate);

/** Friction coefficient mu(v) [-] at slip velocity v [m/s], by the curve
 *  c->friction; the force is f = mu(v) N, and *dmu (nullable) receives
 *  dmu/dv [s/m].  Pure.
 *  - adams (the paper's, docs/model.md §5): odd, C^1, zero at 0, -mus at v = vs,
 *    -mud for v >= vd (it opposes the slip).
 *  - hollars (Simbody 3.7's HuntCrossleyForce, docs/model.md §5's second curve):
 *    with u = |v| / vs, mu = -sign(v) min(u, 1) (mud + 2 (mus - mud) /
 *    (1 + u^2)); odd, continuous, zero at 0, -mus at v = vs, tending to -mud
 *    as |v| grows, vd unused; Simbody's transition velocity is vs and its
 *    viscous coefficient 0.  At |v| = vs exactly *dmu is the slope above. */
double wb_law_friction_coef(const wb_contact *c, double v, double *dmu);

/** The law and its Jacobian at one contact state, in one evaluation. */
typedef struct wb_law_eval {
    double N;         /**< normal force, wb_law_normal [N] */
    double mu;        /**< friction coefficient mu(vt), wb_law_friction_coef [-] */
    double f;         /**< friction force mu N [N] */
    double dN_ddelta; /**< dN/d(delta) [N/m] */
    double dN_drate;  /**< dN/d(delta_dot) [N s/m] */
    double dmu_dvt;   /**< dmu/d(vt) [s/m] */
    double df_ddelta; /**< df/d(delta) = mu dN/d(delta) [N/m] */
    double df_drate;  /**< df/d(delta_dot) = mu dN/d(delta_dot) [N s/m] */
    double df_dvt;    /**< df/d(vt) = N dmu/d(vt) [N s/m] */
} wb_law_eval;

/** N, f and their partials with respect to the penetration delta [m], its
 *  rate delta_dot [m/s] and the slip velocity vt [m/s], at one state: what
 *  an implicit mode needs to put the law into its constraint rows, and what
 *  the reference core's Jacobian chains through the contact kinematics.
 *  Every partial is 0 where N is clamped (out of the ground, or pulling).
 *  Pure. */
void wb_law_eval_at(const wb_contact *c, double delta, double delta_dot, double vt, wb_law_eval *out);

/** Potential energy stored by the elastic part of the normal force,
 *  (2/5) k delta^5/2 for delta > 0 [J].  Pure. */
double wb_law_elastic_energy(const wb_contact *c, double delta);

#ifdef __cplusplus
}
#endif
#endif
