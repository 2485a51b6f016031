/* walkbench — the journaled pool in a build without MPI (jpool.h,
 * jpool_backend.h).
 *
 * Compiled in place of jpool_mpi.c, never beside it: the two define the
 * same functions.  The worker pool is the backend of every run; whatever
 * asks for MPI -- an MPI launcher that started walkbench, a run split
 * across ranks -- is told that this build has none.
 */
#include "jpool_backend.h"

#define NO_MPI "this walkbench is built without MPI: run it without mpirun or srun, or build it with MPI"

int wb_jpool_mpi_begin(int *rank, int *ranks, wb_error *err)
{
    *rank = 0;
    *ranks = 1;
    return wb_jpool_under_mpi() ? wb_fail(err, WB_ERR_INPUT, "%s", NO_MPI) : WB_OK;
}

void wb_jpool_mpi_end(void) {}

int wb_jpool_mpi_run(wb_jpool *jp, int rc, wb_error *err)
{
    return rc != WB_OK ? rc : wb_fail(err, WB_ERR_INPUT, "%d ranks asked for: %s", jp->spec->ranks, NO_MPI);
}
