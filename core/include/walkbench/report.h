/* walkbench — results as JSON (cJSON) and CSV, written atomically. */
#ifndef WALKBENCH_REPORT_H
#define WALKBENCH_REPORT_H

#include <stdint.h>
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

/** The columns of steps.csv, one row per step: their names (with units),
 *  and step j of r's gait as numbers (the whole ones -- step, leg, slipped
 *  -- exactly so), the CSV's and the Python package's arrays alike. */
enum { WB_STEP_COLS = 20 };
extern const char *const wb_step_columns[WB_STEP_COLS];
void wb_step_row(const wb_result *r, int j, double row[WB_STEP_COLS]);

/** Writes the step records as CSV (header line first). */
int wb_steps_csv(FILE *f, const wb_result *r);

/** The columns of trajectory.csv: their names, and sample s as numbers,
 *  the roles 1 for stance and 0 for swing, the event its wb_event_kind
 *  (wb_event_name), the leg 1 or 2 (0: none). */
enum { WB_SAMPLE_COLS = 21 };
extern const char *const wb_sample_columns[WB_SAMPLE_COLS];
void wb_sample_row(const wb_sample *s, double row[WB_SAMPLE_COLS]);

/** A run's samples as a table in memory: wb_sample_row's rows, one after
 *  the other (row i at v + i * WB_SAMPLE_COLS), grown as they come.  Start
 *  from {0}; pass wb_sample_table_add as the run's on_sample with the
 *  table as its user; oom is set (and the later samples dropped) if memory
 *  ran out; free v with free().  The Python package's trajectory. */
typedef struct wb_sample_table {
    double *v;
    size_t n, cap; /**< rows held, rows room */
    int oom;
} wb_sample_table;
void wb_sample_table_add(void *table, const wb_sample *s);

/** The header and one row of trajectory.csv (the roles and the event by
 *  name). */
void wb_sample_csv_header(FILE *f);
void wb_sample_csv_row(FILE *f, const wb_sample *s);

/** An output file written atomically and checked to the end -- the one
 *  way walkbench writes a file.  wb_atomic_open creates a temporary beside
 *  path (PATH.tmp.XXXXXX) and a stream f on it whose writes keep the
 *  errno of the first that fails (stdio alone keeps only a flag);
 *  wb_atomic_commit flushes, syncs (fsync) and closes it and renames it
 *  over path only if every byte was written, else removes it and fails
 *  naming path and the system's reason ("PATH: cannot write: No space
 *  left on device"); wb_atomic_abort removes it.  f may be closed by
 *  whoever is handed it (PLplot closes the file it is given: plsfile):
 *  the sync and the checks are in its close, and commit after that
 *  works the same.  A wb_atomic stays where it was opened until
 *  committed or aborted (f writes through it).  Every temporary open in
 *  the process (up to 64 at once) is removed by wb_atomic_remove_all. */
typedef struct wb_atomic {
    FILE *f;           /**< the stream to write; NULL once closed */
    int fd;            /**< the temporary's descriptor, -1 once closed */
    int error;         /**< errno of the first failure, 0 while none */
    long long bytes;   /**< bytes written to the temporary so far */
    long pid;          /**< the process that opened it */
    char tmp[4096];
    char path[4096];
} wb_atomic;

int wb_atomic_open(wb_atomic *a, const char *path, wb_error *err);
int wb_atomic_commit(wb_atomic *a, wb_error *err);
void wb_atomic_abort(wb_atomic *a);

/** Removes the temporary of every wb_atomic this process has open
 *  (async-signal-safe: for a handler that ends the process on a
 *  signal, so that a stop leaves no PATH.tmp.* behind).  The ones a
 *  forked child inherited from its parent are left to the parent. */
void wb_atomic_remove_all(void);

/** Writes all n bytes of buf to descriptor fd, again after a short write
 *  or EINTR.  Returns 0, or the errno of the write that failed. */
int wb_write_fd(int fd, const void *buf, size_t n);

/** Writes n bytes of data, or text, to path atomically (wb_atomic). */
int wb_write_data(const char *path, const void *data, size_t n, wb_error *err);
int wb_write_text(const char *path, const char *text, wb_error *err);

/** The most a file given to walkbench may hold [bytes]: a scenario, a
 *  settings or calibration file, a plan (16 MiB: the largest shipped is a
 *  few kB). */
#define WB_INPUT_MAX ((size_t)16 << 20)

/** The most a file walkbench wrote itself may hold when it reads it back
 *  [bytes]: a journal (a bench's keeps about 0.5 MB per run at a
 *  documented dt, docs/resume.md: some 40 runs of the default bench are
 *  ~20 MB, past WB_INPUT_MAX), a worker's result, a figure (4 GiB, or
 *  what size_t holds). */
#define WB_OUTPUT_MAX ((size_t)(SIZE_MAX / 2 > (4ull << 30) ? (4ull << 30) : SIZE_MAX / 2))

/** The one rule for every file walkbench reads: the whole of the file at
 *  path, which must be a regular file (a directory, a FIFO or a device is
 *  refused, opened without waiting for a writer) of at most max bytes
 *  (max <= SIZE_MAX / 2),
 *  into *text, NUL-terminated (caller frees), and its length into *len
 *  (nullable).  WB_OK; else WB_ERR_INPUT (WB_ERR_NOMEM) with a message
 *  naming path and the reason -- the system's ("cannot open: No such file
 *  or directory", "cannot read: Is a directory"), or the limit and what it
 *  limits, `what` ("larger than 16 MiB: not a scenario") -- *text NULL and
 *  errno the system's error (ENOENT: there is no such file). */
int wb_read_input(const char *path, size_t max, const char *what, char **text, size_t *len, wb_error *err);

/** wb_read_input of a file walkbench wrote (at most WB_OUTPUT_MAX), for a
 *  caller that needs no reason: its text, or NULL. */
char *wb_read_file(const char *path, size_t *len);

/** Writes j, printed by cJSON and ended by a newline, to path atomically. */
int wb_write_json(const char *path, const struct cJSON *j, wb_error *err);

/** Creates directory path (and its parents) if missing. */
int wb_mkdirs(const char *path, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
