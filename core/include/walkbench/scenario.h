/* walkbench — scenario files.
 *
 * A scenario is an INI file (parsed by inih) with the sections
 *
 *   [model]   m l c r J gamma   (required)   g M   (optional)
 *   [leg2]    m l c r J         (optional: overrides leg 2 only)
 *   [contact] k c vs vd mus mud (required)   enabled (optional)
 *   [initial] theta1 theta2 x0 y0 omega1 omega2 vx0 vy0 (required)
 *   [run]     time steps rtol atol output_dt period_tol (optional)
 *
 * in SI units (see desc.h for each field).  Every failure — an unknown
 * section or key, a key given twice, a missing required key, text where a
 * number belongs, NaN or infinity, a non-physical value — is reported as
 * "FILE:LINE: message" naming the key, with WB_ERR_INPUT.  A value that came
 * from an override is reported as "--set section.key=value: message".
 */
#ifndef WALKBENCH_SCENARIO_H
#define WALKBENCH_SCENARIO_H

#include <stddef.h>

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Loads the scenario file at path, applies the n overrides (each
 *  "section.key=value", nullable when n == 0) and validates the result into
 *  *out.  *out is written only on success. */
int wb_scenario_load(const char *path, const char *const *overrides, int n,
                     wb_desc *out, wb_error *err);

/** The same from text in memory (len bytes, need not be NUL-terminated);
 *  name is used in messages.  This is the fuzzing entry point. */
int wb_scenario_parse(const char *name, const char *text, size_t len,
                      const char *const *overrides, int n, wb_desc *out,
                      wb_error *err);

/** Applies one "section.key=value" override to an already valid description
 *  and validates the result (used by sweeps).  *d is unchanged on failure. */
int wb_scenario_override(wb_desc *d, const char *assignment, wb_error *err);

/** Prints every section and key with its unit and meaning, for --help. */
void wb_scenario_print_keys(FILE *f);

#ifdef __cplusplus
}
#endif
#endif
