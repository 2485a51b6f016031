/* walkbench — the walker as a model file for other software (`walkbench
 * export`, `walkbench bench --export`): the mode's engine created for the
 * description with its settings, and its model_file hook (engine.h).
 */
#ifndef WALKBENCH_EXPORT_H
#define WALKBENCH_EXPORT_H

#include "walkbench/engine.h"

/** The model file of d's walker in mode e (its parameters: d's settings for
 *  e, engine.h's wb_params_resolve) in format o->format: *text malloc'd.
 *  WB_ERR_UNSUPPORTED, saying why, when e cannot write that format or is
 *  built from a file (its twin writes it); WB_ERR_INPUT for a description or setting e cannot
 *  build. */
int wb_export_text(const wb_desc *d, const wb_engine_ops *e, const wb_model_opts *o, char **text, wb_error *err);

/** The file name extension of format f ("xml" for MJCF, "urdf", "sdf"). */
const char *wb_export_extension(wb_model_format f);

/** Writes into buf the modes of the registry that write format f in code
 *  (not from_file), comma-separated. */
void wb_export_modes(wb_model_format f, char *buf, size_t len);

#endif
