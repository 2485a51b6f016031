/* walkbench — a white-box probe of the DART engines, for the DART tests
 * (tests/test_dart.c): what other code in the process could do to DART's
 * process-wide contact settings, which dart-rigid guards.
 */
#ifndef WALKBENCH_DART_PROBE_H
#define WALKBENCH_DART_PROBE_H

#ifdef __cplusplus
extern "C" {
#endif

/** Writes DART's process-wide error reduction parameter
 *  (ContactConstraint::setErrorReductionParameter; DART's default 0.01),
 *  as other code in the process could: every live dart-rigid engine's next
 *  advance then fails, WB_ERR_SOLVER naming the engine, until it is put
 *  back.  Not the fault hook's failure: this one is the adapter's own
 *  check of DART's settings, not DART raising. */
void wb_dart_set_global_erp(double erp);

#ifdef __cplusplus
}
#endif
#endif
