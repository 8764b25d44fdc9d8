#!/bin/bash
#SBATCH --job-name=cornering-shard
#SBATCH --cpus-per-task=1
# One shard of a study (tools/slurm/submit-study.sh submits it as an array):
# cornering ARGS --shard $SLURM_ARRAY_TASK_ID/N -o DIR/shard-$SLURM_ARRAY_TASK_ID.csv
set -euo pipefail
dir=${CORNERING_STUDY_DIR:?submit with tools/slurm/submit-study.sh}
task=${SLURM_ARRAY_TASK_ID:?not an array task}
n=$(cat "$dir/shards")
mapfile -d '' args < "$dir/args"
exec "${CORNERING:-cornering}" "${args[@]}" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet \
  --shard "$task/$n" -o "$dir/shard-$task.csv"
