/* walkbench — the journaled pool: units of work that survive interruption.
 *
 * A long command (bench, sweep, paper) is a number of independent units
 * (a run, a chain of points, a study).  The journaled pool records the
 * command's plan and journals each unit as it is done (journal.h), runs
 * only the units not journaled yet -- on the worker pool (pool.h), or
 * split across MPI ranks -- and with --resume reads the journaled ones
 * back, so that a command stopped and resumed gives the uninterrupted
 * command's results.
 * A unit hands its result over in one of two ways:
 *   - one file: the worker writes unit k's result to a file, which collect
 *     reads in the parent; one journal entry per unit (a bench run, a
 *     paper study);
 *   - messages: the worker sends the unit's parts one by one as each is
 *     done (wb_jpool_send), and each part is journaled as it arrives (a
 *     sweep's chain, a part per point); a unit resumed goes on after its
 *     last journaled part, from the state the caller restored from it.
 * The caller's callbacks compute, read and write the caller's results;
 * the pool keeps the books: the plan and the journal, which parts are
 * done, the units to run, the parts lost with their worker (killed,
 * failed or past the time limit: no result, never journaled, counted in
 * the verdict), a failure to journal reported once at the end, and a stop
 * request
 * ("stopped by SIGINT: 2 of 3 runs are kept in out/progress").
 * Only one process journals: the pool's parent, or rank 0 under MPI.
 * Below bench/ and studies/ (support/): it knows nothing of either.
 */
#ifndef WALKBENCH_JPOOL_H
#define WALKBENCH_JPOOL_H

#include <stddef.h>

#include "journal.h"
#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

struct cJSON;

/** Runs unit k in a worker (a forked process, or an MPI rank), from its
 *  part `from` on (the parts journaled before: 0 for a unit not begun,
 *  always 0 for a unit of one file): writes its result to path (a unit
 *  of one file) or sends each part with wb_jpool_send (a unit of
 *  messages).  Returns 0 on success. */
typedef int (*wb_jpool_work)(void *user, int k, int from, const char *path);

/** In the journaling process, once unit k's worker has ended well: reads
 *  its result file at path into the caller's result k and returns the
 *  unit's journal entry (a JSON object, taken over), or NULL when the
 *  file holds no result (then failed says what the unit is). */
typedef struct cJSON *(*wb_jpool_collect)(void *user, int k, const char *path);

/** In the journaling process: msg, n bytes that unit k's worker sent with
 *  wb_jpool_send, as its part `part` (the next one due): into the
 *  caller's result; returns the part's journal entry (taken over), or
 *  NULL when msg is not that part (it is dropped). */
typedef struct cJSON *(*wb_jpool_message)(void *user, int k, int part, const void *msg, size_t n);

/** In the journaling process: part `part` of unit k has no result, and
 *  why (a phrase: "its worker was killed by signal 9 (Killed)"): its
 *  worker died, failed, or ran past spec->timeout, or (a unit of messages)
 *  ended before reaching it.  That is a failure of the tool, not a result
 *  of the unit's work: the caller marks its result as having none (for its
 *  reports to list), nothing is journaled, and a resumed run computes the
 *  part again. */
typedef void (*wb_jpool_lost)(void *user, int k, int part, const char *why);

/** Names part `part` of unit k for a message ("point model.gamma=0.015",
 *  "table1 on ode-native at dt 0.001"). */
typedef void (*wb_jpool_name)(void *user, int k, int part, char *buf, size_t n);

/** A journaled entry: which unit it is of (returned; -1 when none of this
 *  plan's) and which of its parts (*part; 0 for a unit of one file).  Only
 *  looks: restore reads it. */
typedef int (*wb_jpool_locate)(void *user, const struct cJSON *entry, int *part);

/** Reads the journaled entry of part `part` of unit k back into the
 *  caller's result (and, for a unit of messages, what its next part starts
 *  from into unit_state); returns 0, or -1 when entry is not that part of
 *  this plan.  Called in journal order, each unit's parts in order. */
typedef int (*wb_jpool_restore)(void *user, int k, int part, const struct cJSON *entry);

/** What to run. */
typedef struct wb_jpool_spec {
    int units;                 /**< units 0..units-1 */
    int parts;                 /**< journal entries per unit: 1 for units of
                                    one file, a unit of messages' number of
                                    messages (less than 1: one) */
    wb_jpool_work work;
    wb_jpool_collect collect;  /**< units of one file (NULL: of messages) */
    wb_jpool_message message;  /**< units of messages (NULL: of one file) */
    wb_jpool_lost lost;
    wb_jpool_name name;
    wb_jpool_locate locate;
    wb_jpool_restore restore;
    void *user;
    void *unit_state;          /**< nullable: units * unit_state_size bytes
                                    of the caller's, what each unit starts
                                    from, which restore writes; under MPI
                                    copied from rank 0 to every rank before
                                    any unit runs (a forked worker has it) */
    size_t unit_state_size;    /**< bytes per unit */
    int workers;               /**< processes at a time (less than 1: one) */
    double timeout;            /**< wall-clock seconds a unit may take per
                                    part (0: no limit; pool.h); not applied
                                    under MPI, where a unit runs in its
                                    rank's own process */
    const char *tmpdir_parent; /**< receives the temporary directory of the
                                    results' files (pool.h) */
    int progress;              /**< a progress bar on stderr */
    const char *what;          /**< the units, for the bar: "runs", "chains" */
    const char *parts_what;    /**< the entries, for the messages: "points"
                                    (NULL: what) */
    const char *line_is;       /**< what every journal line must be, for the
                                    error refusing one: "a run of this bench" */
    int rank, ranks;           /**< under MPI (ranks > 1; wb_jpool_mpi_begin):
                                    this process's rank and their number, rank r
                                    running units r, r + ranks, ... one after
                                    another, rank 0 journaling; otherwise 0, 1 */
} wb_jpool_spec;

/** A journaled pool: its journal, and the books of a run. */
typedef struct wb_jpool {
    int journaled;             /**< journal is open: read its dir and
                                    wb_journal_kept while the pool is open */
    wb_journal journal;
    int open_rc;               /**< what wb_jpool_open returned */
    /* the run's books (jpool.c, and its backends) */
    const wb_jpool_spec *spec;
    int *got;                  /**< per unit: its parts in hand */
    int kept;                  /**< parts in hand: restored or collected */
    int lost;                  /**< parts without a result (wb_jpool_lost) */
    char first_lost[300];      /**< the first of them, named, and why */
    int journal_failed;        /**< a part could not be journaled: the first
                                    error, in journal_err */
    wb_error journal_err;
    int stopped_by;            /**< a stop that cut another rank short */
    int unit;                  /**< in a rank: the unit it runs */
    int (*send)(struct wb_jpool *jp, const void *msg, size_t n);
                               /**< how wb_jpool_send sends from here (NULL:
                                    to the worker pool's parent) */
    void *backend;             /**< the backend's own */
} wb_jpool;

/** Opens the pool's journal in output folder out for the plan (taken
 *  over), afresh or resuming (wb_journal_open, whose errors it returns);
 *  out NULL: nothing is journaled or resumed (plan, nullable then, is
 *  freed).  Under MPI only rank 0 passes its out.  A zeroed wb_jpool is
 *  closed: wb_jpool_close may take one that was never opened. */
int wb_jpool_open(wb_jpool *jp, const char *out, struct cJSON *plan, int resume, wb_error *err);

/** Runs the plan: reads the journaled parts back (restore, a line that is
 *  not spec->line_is: WB_ERR_INPUT "DIR/journal.jsonl: line N is not ..."),
 *  runs the units not whole yet, and journals each part as it comes in.
 *  Returns WB_OK when every part is in hand (a stop that came with the
 *  last one included); WB_ERR_LOST when every unit has ended but some
 *  parts have no result (spec->lost; "2 of 60 points have no result, the
 *  first point X: why; ..."), the caller's results holding every other
 *  part; WB_ERR_IO when a part could not be journaled (the first error,
 *  once the units have ended) or is missing; WB_ERR_STOPPED
 *  on a stop request, "stopped by SIGINT: K of N POINTS are kept in DIR"
 *  (or "... were done, none kept (no --out)" without a journal); the
 *  worker pool's errors.  wb_jpool_open's error when it failed: under MPI
 *  every rank calls wb_jpool_run even then, and rank 0's failure ends
 *  every rank.  Under MPI rank 0 alone has the results; every rank
 *  returns rank 0's code.  The results are the same whatever the number
 *  of workers or ranks and however often the run was stopped and resumed,
 *  as long as each unit's work depends only on its unit_state. */
int wb_jpool_run(wb_jpool *jp, const wb_jpool_spec *spec, wb_error *err);

/** In a unit's work: sends its next part, n bytes, to the journaling
 *  process's message callback (blocking while that is busy).  Returns 0,
 *  or -1 outside a unit or when the journaling process is gone. */
int wb_jpool_send(const void *msg, size_t n);

/** Closes the journal (its files stay: journal.h) and frees the books. */
void wb_jpool_close(wb_jpool *jp);

/* ---- MPI: support/jpool_mpi.c -------------------------------------------------
 * The only file that includes <mpi.h>.  A build without MPI compiles
 * support/jpool_nompi.c in its place: the same functions, which say that
 * this build has no MPI whenever a launcher or spec.ranks asks for it. */

/** Whether an MPI launcher (mpirun, srun) started this process: Open MPI's,
 *  MPICH's and Slurm's PMI variables in its environment (jpool.c: it
 *  needs no MPI, and a build without MPI asks it too). */
int wb_jpool_under_mpi(void);

/** Under an MPI launcher: initialises MPI and sets *rank and *ranks;
 *  otherwise rank 0 of 1.  WB_ERR_INPUT under a launcher in a build
 *  without MPI, saying so. */
int wb_jpool_mpi_begin(int *rank, int *ranks, wb_error *err);

/** Finalises MPI if wb_jpool_mpi_begin initialised it. */
void wb_jpool_mpi_end(void);

#ifdef __cplusplus
}
#endif
#endif
