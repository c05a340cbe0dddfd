#!/usr/bin/env bash
# The command lines of a sweep split over a Slurm job array without Dask, in one place so the
# job scripts and the test (python/tests/test_dask.py, which runs them locally) agree:
#   shard_task.sh run FILE DIR I N   one array task: cases with index mod N = I into DIR/shard-I
#                                    (--resume: a requeued or restarted task keeps its rows)
#   shard_task.sh merge FILE DIR N   the merge job: DIR/shard-0 .. DIR/shard-(N-1) into DIR/merged
# With FTC_TASK=evaluate, FILE is a detection campaign and the steps are `ftc evaluate --shard`
# and `ftc evaluate --merge` (the merge writes the report).
# FTC_BIN names the ftc binary (default: ftc on PATH).
set -euo pipefail
ftc=${FTC_BIN:-ftc}
what=${1:?usage: shard_task.sh run FILE DIR I N | merge FILE DIR N}
file=$2 dir=$3
case $what in
    run)
        i=$4 n=$5
        if [ "${FTC_TASK:-sweep}" = evaluate ]; then
            exec "$ftc" evaluate "$file" --out "$dir/shard-$i" --shard "$i/$n" --resume
        fi
        exec "$ftc" sweep "$file" --out "$dir/shard-$i" --shard "$i/$n" --resume
        ;;
    merge)
        n=$4
        shards=()
        for ((i = 0; i < n; i++)); do shards+=("$dir/shard-$i"); done
        if [ "${FTC_TASK:-sweep}" = evaluate ]; then
            exec "$ftc" evaluate "$file" --out "$dir/merged" --merge "${shards[@]}"
        fi
        exec "$ftc" sweep-merge "$file" --out "$dir/merged" "${shards[@]}"
        ;;
    *)
        echo "shard_task.sh: unknown step '$what' (run or merge)" >&2
        exit 2
        ;;
esac
