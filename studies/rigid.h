/* walkbench — the rigid, plastic-impact simplest walker of Garcia,
 * Chatterjee, Ruina & Coleman (1998), "The simplest walking model:
 * stability, complexity, and scaling", J. Biomech. Eng. 120: their
 * equations for m/M -> 0 in scaled units (g = l = 1), integrated by RK4 with
 * the heel strike phi = 2 theta located by bisection and their impact map.
 *
 * A second method, independent of core/: the limit the compliant walker of
 * scenarios/garcia.ini must approach as its contact is made stiff
 * (docs/studies.md, tests/test_garcia.c). */
#ifndef WALKBENCH_RIGID_H
#define WALKBENCH_RIGID_H

#ifdef __cplusplus
extern "C" {
#endif

/** The period-one gait at slope gamma [rad], by iterating the step map 40
 *  times from Garcia et al.'s printed fixed point at gamma = 0.009 (so for
 *  slopes where that gait is stable, gamma below ~0.015; its multipliers
 *  are ~0.56 in modulus at 0.009, so 40 steps settle it to ~1e-10), with
 *  RK4 step h [scaled time].  *theta: the stance angle at heel strike
 *  [rad]; *tau: the step time [units of sqrt(l/g)]. */
void wb_rigid_fixed_point(double gamma, double h, double *theta, double *tau);

#ifdef __cplusplus
}
#endif
#endif
