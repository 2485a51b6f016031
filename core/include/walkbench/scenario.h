/* walkbench — scenario files.
 *
 * A scenario is an INI file (parsed by inih) with the sections [model],
 * [leg2] (optional: leg 2's keys where it differs from [model]), [contact],
 * [foot], [initial] and [run], whose keys, units, defaults and ranges are the
 * rows of wb_desc_fields (fields.h; `walkbench keys` lists them), and any
 * number of [engine.NAME] sections of engine parameters (older files' [run]
 * rtol, atol and max_step are the reference engine's).  Every failure — an
 * unknown section or key, a key given twice (an engine's too), a missing
 * required key, text where a number belongs (a real is read in decimal,
 * wb_number_parse), NaN or infinity, a non-physical value, a line longer
 * than inih's buffer holds (WB_SCENARIO_MAX_LINE characters) — is
 * reported as "FILE:LINE: message" naming the key, with WB_ERR_INPUT.  A
 * value that came from an override is reported as "override section.key=value:
 * message".
 */
#ifndef WALKBENCH_SCENARIO_H
#define WALKBENCH_SCENARIO_H

#include <stddef.h>
#include <stdio.h>

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The longest line a scenario file may have [characters, its newline
 *  aside]: inih reads a line into a buffer of INI_MAX_LINE (200) bytes,
 *  fixed when the system's libinih was built, and would split a longer
 *  one; the loader refuses it instead, naming file and line. */
#define WB_SCENARIO_MAX_LINE 198

/** Loads the scenario file at path (read by wb_read_input's rule: a
 *  regular file of at most WB_INPUT_MAX bytes, else an error naming the
 *  system's reason), applies the n overrides (each "section.key=value",
 *  nullable when n == 0) and validates the result into *out.  *out is
 *  written only on success. */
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

/** Whether the override key "section.key" (as --set, --vary name one) is an
 *  engine's parameter -- KEY of engine.ENGINE.KEY, or [run] rtol, atol and
 *  max_step, the reference's: then 1, ENGINE into engine (n bytes) and
 *  *param pointing at KEY in key; else 0 (a scenario key, or none). */
int wb_scenario_engine_key(const char *key, char *engine, size_t n, const char **param);

/** Prints every section and key with its meaning, unit, range and default,
 *  for --help. */
void wb_scenario_print_keys(FILE *f);

/** Writes d as a scenario file: every key of every section (a [leg2] key
 *  equal to its [model] key as a comment, so that it stays inherited), each
 *  value in the shortest text that reads back as the same number, and the
 *  engine settings in [engine.NAME] sections in their order, each
 *  ENGINE.KEY once with the value that wins, the last (a file gives a key
 *  once).  Loading it gives d again (but for its name, the settings'
 *  `where`, and the settings a later one overrode).  Returns WB_OK or
 *  WB_ERR_IO. */
int wb_scenario_dump(FILE *f, const wb_desc *d);

/** Adds to d every engine setting of the JSON file at path, after d's own:
 *  its top-level "settings" object, {"ENGINE": {"KEY": VALUE, ...}, ...},
 *  each VALUE a number (written so that it reads back exactly) or a string
 *  (a choice by name) -- what `walkbench calibrate` writes in
 *  calibrate.json.  Each setting's origin (`where`) is
 *  "PATH: settings.ENGINE.KEY"; engine, key and value are checked when an
 *  engine resolves them (wb_params_resolve), as a scenario's are.  Returns
 *  WB_OK; WB_ERR_INPUT when the file cannot be read (wb_read_input's rule:
 *  a regular file of at most WB_INPUT_MAX bytes), is not JSON, has no
 *  "settings" object, gives a name twice in an object (an engine, or a key
 *  of an engine: "PATH: settings.ENGINE.KEY given twice"), holds a value
 *  that is neither a number nor a string, or more settings than d can
 *  hold.  *d is unchanged on failure. */
int wb_settings_load(const char *path, wb_desc *d, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
