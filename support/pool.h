/* walkbench — a pool of worker processes for independent runs.
 *
 * Each job runs in its own forked process and leaves its result in a file
 * of a temporary directory; the parent collects the files as the workers
 * exit.  Independent processes make the results the same whatever the
 * number of workers, and an engine that crashes costs one job only.
 * Below bench/ and studies/ (support/): it knows nothing of either.
 */
#ifndef WALKBENCH_POOL_H
#define WALKBENCH_POOL_H

#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Runs job k in the worker: must write its result to path; returns 0 on
 *  success. */
typedef int (*wb_pool_work)(void *user, int k, const char *path);
/** In the parent, once job k's worker has ended: ok is 1 if work returned
 *  0 and the worker exited normally, and then path holds its result;
 *  signal is the signal that ended a crashed worker, 0 otherwise.  */
typedef void (*wb_pool_collect)(void *user, int k, const char *path, int ok, int signal);

/** Runs jobs 0..n-1 on up to `workers` processes (less than 1: one), with
 *  a progress bar on stderr if progress is set.  tmpdir_parent receives the
 *  temporary directory, removed at the end.  Waits for its own workers
 *  only (by pid), never for the caller's other children.  A job that forks
 *  a process which outlives it without exec'ing holds the pool until that
 *  process ends.  Returns WB_OK; WB_ERR_IO when no worker could be started
 *  or a worker was reaped elsewhere (SIGCHLD ignored); WB_ERR_NOMEM. */
int wb_pool_run(int n, int workers, const char *tmpdir_parent, int progress, const char *what,
                wb_pool_work work, wb_pool_collect collect, void *user, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
