/* walkbench — a pool of worker processes for independent runs.
 *
 * Each job runs in its own forked process and leaves its result in a file
 * of a temporary directory; the parent collects the files as the workers
 * exit.  Independent processes make the results the same whatever the
 * number of workers, and an engine that crashes costs one job only.  A
 * worker may also send messages to the parent while it runs (a chain of
 * points, each as it is done), which the parent receives in order.
 * The pool stops on a stop request (stop.h): it starts no more jobs, ends
 * the running workers and returns WB_ERR_STOPPED, having collected every
 * job that had finished.  A job may have a time limit: a worker that runs
 * past it is killed and collected as timed out.
 * Below bench/ and studies/ (support/): it knows nothing of either.
 */
#ifndef WALKBENCH_POOL_H
#define WALKBENCH_POOL_H

#include <stddef.h>

#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Runs job k in the worker: must write its result to path; returns 0 on
 *  success. */
typedef int (*wb_pool_work)(void *user, int k, const char *path);
/** How a job's worker ended. */
typedef struct wb_pool_end {
    int ok;        /**< work returned 0 and the worker exited normally:
                        the job's path holds its result */
    int signal;    /**< the signal that ended the worker, 0 if it exited */
    int status;    /**< its exit status if it exited, -1 otherwise */
    int timed_out; /**< the pool killed it for running past the limit */
    double limit;  /**< that limit [s] (wb_pool_spec.timeout) */
} wb_pool_end;

/** In the parent, once job k's worker has ended, however it ended (a
 *  worker that did not end well has left no result: wb_pool_why says
 *  why). */
typedef void (*wb_pool_collect)(void *user, int k, const char *path, const wb_pool_end *end);
/** In the parent: a message of n bytes that job k's worker sent with
 *  wb_pool_send, in the order sent, all before job k's collect. */
typedef void (*wb_pool_message)(void *user, int k, const void *msg, size_t n);

/** What to run. */
typedef struct wb_pool_spec {
    int n;                     /**< jobs 0..n-1 */
    int workers;               /**< processes at a time (less than 1: one) */
    const char *tmpdir_parent; /**< receives the temporary directory, removed
                                    at the end with whatever it holds */
    int progress;              /**< a progress bar on stderr */
    const char *what;          /**< the bar's unit, e.g. "runs" */
    wb_pool_work work;
    wb_pool_collect collect;
    wb_pool_message message;   /**< nullable: messages are dropped */
    void *user;
    double timeout;            /**< wall-clock seconds a job may run from
                                    its start or its last message to the
                                    next (0: no limit); a worker past it is
                                    killed, its process group with it */
} wb_pool_spec;

/** Runs the jobs.  Waits for its own workers only (by pid), never for the
 *  caller's other children.  A job that forks a process which outlives it
 *  without exec'ing holds the pool until that process ends.  Under
 *  wb_stop_install each worker is the leader of its own process group
 *  (a terminal's Ctrl-C reaches the parent alone), and a stop ends each
 *  running worker's group with SIGTERM; a worker ended by SIGINT, SIGTERM
 *  or SIGHUP from elsewhere is an interruption too, not a result.  Returns
 *  WB_OK; WB_ERR_STOPPED (message in err); WB_ERR_IO when no worker could
 *  be started or a worker was reaped elsewhere (SIGCHLD ignored);
 *  WB_ERR_NOMEM. */
int wb_pool_run(const wb_pool_spec *spec, wb_error *err);

/** Why a worker that did not end well (end->ok 0) left no result, as a
 *  phrase into buf: "its worker was killed by signal 9 (Killed)", "its
 *  worker exited with status 3 and no result", "it ran for more than
 *  600 s without a result and was stopped (--unit-timeout)". */
void wb_pool_why(const wb_pool_end *end, char *buf, size_t n);

/** In a worker: sends n bytes to the parent's message callback (blocking
 *  while the parent is busy).  Returns 0, or -1 outside a worker or when
 *  the parent is gone. */
int wb_pool_send(const void *msg, size_t n);

#ifdef __cplusplus
}
#endif
#endif
