#!/usr/bin/env bash
# One task of a sweep split over a Slurm job array (no Dask needed): task I runs the cases
# with index mod N = I into DIR/shard-I. Submit from the repository's top folder (the task
# finds shard_task.sh from there), then the merge once every task has succeeded:
#   jid=$(sbatch --parsable --array=0-15 python/examples/slurm/sweep_array.sbatch sweeps/fault-1000.toml /scratch/sweep)
#   sbatch --dependency=afterok:$jid --kill-on-invalid-dep=yes --wrap "python/examples/slurm/shard_task.sh merge sweeps/fault-1000.toml /scratch/sweep 16"
# N is the array's size unless given as a third argument; give it when re-running some tasks
# alone (a cancelled or failed task I keeps its rows: --resume), then submit the merge again:
#   sbatch --array=5 python/examples/slurm/sweep_array.sbatch sweeps/fault-1000.toml /scratch/sweep 16
# A detection campaign runs the same way with FTC_TASK=evaluate (sbatch --export=ALL,FTC_TASK=evaluate
# for the array and the merge): `ftc evaluate --shard`, then `ftc evaluate --merge` with the report.
# ftc sweep uses every CPU Slurm gives the task (rayon); DIR must be on a shared filesystem;
# FTC_BIN names the ftc binary (default: ftc on PATH). Options given to sbatch on the command
# line (--cpus-per-task=1, --partition=...) override the #SBATCH lines below.
#SBATCH --job-name=ftc-sweep
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --requeue
set -euo pipefail
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "${SLURM_SUBMIT_DIR:-.}/python/examples/slurm/shard_task.sh" run "$1" "$2" "$SLURM_ARRAY_TASK_ID" "${3:-$SLURM_ARRAY_TASK_COUNT}"
