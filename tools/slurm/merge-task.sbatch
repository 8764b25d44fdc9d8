#!/bin/bash
#SBATCH --job-name=cornering-merge
#SBATCH --cpus-per-task=1
# Joins the shards of a study into its output once every array task succeeded.
set -euo pipefail
dir=${CORNERING_STUDY_DIR:?submit with tools/slurm/submit-study.sh}
n=$(cat "$dir/shards")
files=()
for ((k = 0; k < n; ++k)); do files+=("$dir/shard-$k.csv"); done
"${CORNERING:-cornering}" merge "${files[@]}" -o "$(cat "$dir/output")"
