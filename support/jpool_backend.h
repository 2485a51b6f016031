/* walkbench — the journaled pool's books, as its backends keep them
 * (jpool.c; for jpool.c, jpool_mpi.c and jpool_nompi.c only).
 *
 * A backend runs the units not whole yet somewhere and, in the journaling
 * process, hands each part and each unit's end to the functions below,
 * which journal them: the worker pool's (in jpool.c) and MPI's
 * (jpool_mpi.c) keep the same books.
 */
#ifndef WALKBENCH_JPOOL_BACKEND_H
#define WALKBENCH_JPOOL_BACKEND_H

#include "jpool.h"

#ifdef __cplusplus
extern "C" {
#endif

/** msg, n bytes from unit k's worker: its next part, journaled (dropped
 *  when the unit is whole or spec->message says it is not that part). */
void wb_jpool_take(wb_jpool *jp, int k, const void *msg, size_t n);

struct wb_pool_end;

/** Unit k's worker has ended as end says (pool.h; end->ok: path holds its
 *  result).  The parts it did not hand over have no result
 *  (spec->lost). */
void wb_jpool_finish(wb_jpool *jp, int k, const char *path, const struct wb_pool_end *end);

/** What the run returns, in the journaling process, once the backend has
 *  ended with rc (WB_OK, WB_ERR_STOPPED or its error): see wb_jpool_run. */
int wb_jpool_verdict(wb_jpool *jp, int rc, wb_error *err);

/** Runs the units across the MPI ranks (spec->ranks > 1), rc being rank 0's
 *  code so far (WB_OK, or why it cannot start); returns the run's code on
 *  every rank (wb_jpool_verdict's, made on rank 0).  jpool_mpi.c, or
 *  jpool_nompi.c's refusal. */
int wb_jpool_mpi_run(wb_jpool *jp, int rc, wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
