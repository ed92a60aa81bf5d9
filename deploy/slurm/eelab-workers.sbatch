#!/bin/bash
# eelab workers as a Slurm job array: each task runs `eelab worker` on the shared PostgreSQL
# store until the queue has been empty for a while. This is what `eelab sweep FILE --db URL
# --slurm N` submits (with --wrap); submit it yourself for runs queued some other way (a front
# end, `eelab serve --workers 0`, or `eelab sweep … --db URL` without --slurm):
#
#   EELAB_DB=postgresql://lab@dbhost:5432/eelab sbatch --array=0-7 deploy/slurm/eelab-workers.sbatch
#
# The database URL comes from the environment (sbatch passes it on), never from this file. A task
# killed or preempted mid-run is fine: the next worker re-queues its run once (docs/database.md).
# $EELAB (default: eelab on PATH) needs its PostgreSQL module, eelab-postgres.so, in the binary's
# directory on every node (a symbolic link to the binary is followed).
#SBATCH --job-name=eelab-workers
#SBATCH --cpus-per-task=1
#SBATCH --output=eelab-worker-%A_%a.out
set -euo pipefail
: "${EELAB_DB:?set EELAB_DB=postgresql://… (the shared store)}"
exec "${EELAB:-eelab}" worker --db "$EELAB_DB" --jobs "${SLURM_CPUS_PER_TASK:-1}" --exit-when-idle "${EELAB_IDLE_S:-30}"
