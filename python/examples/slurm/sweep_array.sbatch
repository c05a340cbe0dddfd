#!/usr/bin/env bash
# One task of a sweep split over a Slurm job array (no Dask needed); N = the array's size.
# Submit the array, then the merge once every task has succeeded:
#   jid=$(sbatch --parsable --array=0-15 sweep_array.sbatch sweeps/fault-1000.toml /scratch/sweep)
#   sbatch --dependency=afterok:$jid --wrap "python/examples/slurm/shard_task.sh merge sweeps/fault-1000.toml /scratch/sweep 16"
# ftc sweep uses every CPU Slurm gives the task (rayon); DIR must be on a shared filesystem.
#SBATCH --job-name=ftc-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --requeue
set -euo pipefail
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "${SLURM_SUBMIT_DIR:-.}/python/examples/slurm/shard_task.sh" run "$1" "$2" "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT"
