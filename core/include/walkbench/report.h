/* walkbench — results as JSON (cJSON) and CSV, written atomically. */
#ifndef WALKBENCH_REPORT_H
#define WALKBENCH_REPORT_H

#include <stdio.h>

#include "walkbench/run.h"

#ifdef __cplusplus
extern "C" {
#endif

struct cJSON;

/** The result as a JSON object (caller frees with cJSON_Delete), with the
 *  keys the README lists under "Use" (run --json); NULL when out of memory.  last_steps: how many
 *  of the final steps to list in "last_steps". */
struct cJSON *wb_result_json(const wb_desc *d, const wb_result *r, int last_steps);

/** The description as a JSON object (caller frees with cJSON_Delete):
 *  "scenario", every key of wb_desc_fields at its `json` path (legs[0] and
 *  legs[1], "M_kg", "gamma_rad", "g_mps2", "contact", "foot", "initial",
 *  "run") and "engine_settings"; NULL when out of memory.  It is the
 *  result's "description". */
struct cJSON *wb_desc_json(const wb_desc *d);

/** Engine mode e as a JSON object (caller frees with cJSON_Delete): its
 *  name, mode, library, version, summary, flags and parameter table (each
 *  parameter's name, unit, default, range, help and, for a calibrated one,
 *  its search bounds) -- an entry of `walkbench engines --json`. */
struct cJSON *wb_engine_json(const wb_engine_ops *e);

/** Writes the step records as CSV (header line first). */
int wb_steps_csv(FILE *f, const wb_result *r);

/** The header and one row of trajectory.csv. */
void wb_sample_csv_header(FILE *f);
void wb_sample_csv_row(FILE *f, const wb_sample *s);

/** An output file written atomically: opened as a temporary beside path,
 *  renamed over path by wb_atomic_commit, removed by wb_atomic_abort. */
typedef struct wb_atomic {
    FILE *f;
    char tmp[4096];
    char path[4096];
} wb_atomic;

int wb_atomic_open(wb_atomic *a, const char *path, wb_error *err);
int wb_atomic_commit(wb_atomic *a, wb_error *err);
void wb_atomic_abort(wb_atomic *a);

/** Writes text to path atomically (wb_atomic). */
int wb_write_text(const char *path, const char *text, wb_error *err);

/** The whole of the file at path, NUL-terminated (caller frees); *len
 *  (nullable) its length.  NULL if it cannot be read. */
char *wb_read_file(const char *path, size_t *len);

/** Writes j, printed by cJSON and ended by a newline, to path atomically. */
int wb_write_json(const char *path, const struct cJSON *j, wb_error *err);

/** Creates directory path (and its parents) if missing. */
int wb_mkdirs(const char *path, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
