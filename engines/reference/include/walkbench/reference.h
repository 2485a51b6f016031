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

/** The forward sensitivities' tolerances (sens_start), relative to the
 *  state's rtol: their relative tolerance is WB_REFERENCE_SENS_TOL rtol,
 *  and so is their absolute one, per unit of the parameter (they start as
 *  unit vectors and stay of order 1 on the walker: the map's Jacobian's
 *  entries are 1e-3 to 12).  At the state's own tolerances the Floquet
 *  multipliers of Table I moved by 3e-9 between rtol 1e-11 and 1e-12; at a
 *  tenth, by 4e-10 (docs/studies.md). */
#define WB_REFERENCE_SENS_TOL 0.1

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
