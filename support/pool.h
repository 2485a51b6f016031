/* walkbench — a pool of worker processes for independent runs.
 *
 * Each job runs in its own forked process and leaves its result in a file
 * of a temporary directory; the parent collects the files as the workers
 * exit.  Independent processes make the results the same whatever the
 * number of workers, and an engine that crashes costs one job only.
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
/** In the parent, once job k's worker has ended: path holds its result if
 *  status is 0; otherwise status describes the failure (a signal number
 *  when crashed > 0, or -1).  */
typedef void (*wb_pool_collect)(void *user, int k, const char *path, int ok, int signal);

/** Runs jobs 0..n-1 on up to `workers` processes, with a progress bar on
 *  stderr if progress is set.  tmpdir_parent receives the temporary
 *  directory, removed at the end.  Returns WB_OK, or WB_ERR_IO. */
int wb_pool_run(int n, int workers, const char *tmpdir_parent, int progress, const char *what,
                wb_pool_work work, wb_pool_collect collect, void *user, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
