/* walkbench — the reference core (engines/reference).
 *
 * The paper's equations of motion integrated by SUNDIALS CVODE; the truth
 * every other engine is measured against.
 */
#ifndef WALKBENCH_REFERENCE_H
#define WALKBENCH_REFERENCE_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** CVODE's Newton convergence coefficient (its default is 0.1).  The
 *  paper's friction law makes the stance dynamics stiff; with the default,
 *  the inexact Newton solutions fail CVODE's error test at every tenth step
 *  and it takes twice as many steps (docs/convergence.md). */
#define WB_REFERENCE_NEWTON_COEF 3e-4

extern const wb_engine_ops wb_engine_reference;

/** The first-order system y' = F(y), y = (q, qd) [SI], with the contact
 *  forces of the legs that `roles` has in stance.  0 on success.  Pure. */
int wb_reference_rhs(const wb_desc *d, const wb_roles *roles, const double y[8],
                     double ydot[8]);

/** Its analytic Jacobian dF/dy (row-major: J[row][col]).  0 on success.  Pure. */
int wb_reference_jacobian(const wb_desc *d, const wb_roles *roles, const double y[8],
                          double J[8][8]);

#ifdef __cplusplus
}
#endif
#endif
