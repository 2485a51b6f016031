#!/bin/bash
# A walkbench sweep on a Slurm cluster: one MPI rank per task, the grid's
# chains (or, without --continue, its points) split across the ranks, each
# point sent to rank 0 as it is done, journaled in OUT/progress and, at the
# end, written as one result set.  A job stopped by its time limit keeps
# what it finished: submit it again (the same OUT) and --resume computes
# only the rest.  Adjust the resources and the grid; the build is the one
# tools/setup.sh makes (Open MPI from Debian).
#SBATCH --job-name=walkbench-sweep
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=walkbench-sweep-%j.log

set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
# Four contact stiffnesses x 400 slopes: 4 continuation chains of 400 points,
# or drop --continue for 1600 independent points spread over all 64 ranks.
srun --mpi=pmix build/walkbench sweep scenarios/table1.ini \
    --vary model.gamma=0.01:0.1095:0.00025 \
    --vary contact.k=0.5e6:2e6:0.5e6 \
    --steps 80 --discard 60 --continue \
    --out sweep-slope-k --resume
