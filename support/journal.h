/* walkbench — work that survives interruption: a plan and a journal.
 *
 * A long command (sweep, bench, paper) records in its output folder
 *   DIR/progress/plan.json      the full plan: what it computes, so that a
 *                               resumed run is the same run ("walkbench",
 *                               the program's version, and the caller's
 *                               keys: the command, its scenario
 *                               descriptions, engines with their parameters
 *                               and library versions, grid, ...);
 *   DIR/progress/journal.jsonl  one JSON object per line per finished unit
 *                               of work (a point, a run, a study), each
 *                               line appended with one write and fsync'd
 *                               as soon as the unit is done;
 * and with --resume reads back the units already done, so that only the
 * others are computed.  Resuming against a different plan is refused,
 * naming what differs: results of two plans are never mixed.  A last
 * line cut short (the process killed mid-write, the machine down) is
 * detected -- it lacks its newline or does not parse -- cut off and its
 * unit done again.  Numbers are written so that they read back exactly
 * (%.17g; NaN as null, infinities as "inf" and "-inf"): a resumed run's
 * results are the uninterrupted run's, bit for bit.
 * Only one process writes a journal (the parent of the workers; rank 0
 * under MPI); it holds an exclusive lock on it.
 */
#ifndef WALKBENCH_JOURNAL_H
#define WALKBENCH_JOURNAL_H

#include <stddef.h>

#include "walkbench/desc.h"
#include "walkbench/engine.h"

#ifdef __cplusplus
extern "C" {
#endif

struct cJSON;

typedef struct wb_journal {
    int fd;                 /**< the journal, open for appending (-1: closed) */
    char dir[4096];         /**< DIR/progress */
    struct cJSON *done;     /**< the units journaled before (an array; empty
                                 when starting afresh) */
    int appended;           /**< units this process has appended */
    int torn;               /**< a torn last line was found and cut off */
} wb_journal;

/** Opens the journal of output folder out for the plan (a JSON object,
 *  taken over: freed here), creating out/progress.  Afresh (resume 0, or
 *  no plan recorded yet): records the plan and starts an empty journal.
 *  With resume: the recorded plan must equal this one (else WB_ERR_INPUT,
 *  naming the first differences), and j->done receives the journaled
 *  units.  Says on stderr what it resumes.  WB_ERR_IO when the folder
 *  cannot be written or another process holds the journal. */
int wb_journal_open(wb_journal *j, const char *out, struct cJSON *plan, int resume, wb_error *err);

/** Appends one unit (printed on one line) and syncs it to disk. */
int wb_journal_append(wb_journal *j, const struct cJSON *unit, wb_error *err);

/** Units journaled in all: before and by this process. */
int wb_journal_kept(const wb_journal *j);

/** Closes the journal (the files stay: a --resume of a finished run
 *  computes nothing and writes the same outputs). */
void wb_journal_close(wb_journal *j);

/** A scenario for a plan: its JSON description (walkbench/report.h) and
 *  its file (wb_scenario_dump, whose numbers read back exactly). */
struct cJSON *wb_journal_scenario(const wb_desc *d);

/** An engine for a plan: its name, mode, library and version, and its
 *  parameters as d resolves them (a derived one as "derived"). */
struct cJSON *wb_journal_engine(const wb_engine_ops *e, const wb_desc *d);

/* ---- numbers that read back exactly ----------------------------------------- */

/** o[key] = v, exactly. */
void wb_json_put(struct cJSON *o, const char *key, double v);
/** o[key] = [v[0], ..., v[n-1]], exactly. */
void wb_json_put_array(struct cJSON *o, const char *key, const double *v, int n);
/** o[key] = [v[0], ..., v[n-1]] (whole numbers). */
void wb_json_put_ints(struct cJSON *o, const char *key, const int *v, int n);
/** o[key] as written by wb_json_put; NaN when missing. */
double wb_json_get(const struct cJSON *o, const char *key);
/** Up to max numbers of the array o[key] into v; returns how many. */
int wb_json_get_array(const struct cJSON *o, const char *key, double *v, int max);
int wb_json_get_ints(const struct cJSON *o, const char *key, int *v, int max);
/** o[key] as a whole number, def when missing. */
int wb_json_get_int(const struct cJSON *o, const char *key, int def);
/** o[key] as a string into buf ("" when missing). */
void wb_json_get_text(const struct cJSON *o, const char *key, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
