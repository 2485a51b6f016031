/* walkbench — the list of engines built into this binary. */
#ifndef WALKBENCH_ENGINES_H
#define WALKBENCH_ENGINES_H

#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The engine called name, or NULL. */
const wb_engine_ops *wb_engine_find(const char *name);

/** The i-th engine (0-based), or NULL past the last. */
const wb_engine_ops *wb_engine_at(int i);

/** Checks every engine setting of d against the registry: WB_OK, or
 *  WB_ERR_INPUT with a message naming the setting and its origin (an
 *  unknown engine, an unknown key, a bad value). */
int wb_settings_check(const wb_desc *d, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
