#!/bin/bash
# A cornering study as a Slurm job array of N shards and a merge job that
# runs when all of them succeeded:
#
#   tools/slurm/submit-study.sh N OUT.csv CORNERING_ARGS...
#   tools/slurm/submit-study.sh 64 study.csv sweep --speed 20 --vary body.mass=1000:1500:1000
#
# submits   sbatch --array=0-(N-1) shard-task.sbatch
# and then  sbatch --dependency=afterok:ARRAY_JOB merge-task.sbatch
# Each array task runs `cornering ARGS --shard $SLURM_ARRAY_TASK_ID/N`. The
# arguments travel in a file (NUL-separated, in a folder beside OUT on the
# cluster's shared file system), never through a shell. Extra sbatch options
# (partition, time, account): SBATCH_* environment variables, which sbatch
# reads itself, e.g. SBATCH_PARTITION=short. CORNERING: the executable.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 N OUT.csv CORNERING_ARGS..." >&2
  exit 2
fi
n=$1
out=$2
shift 2
if ! [[ $n =~ ^[0-9]+$ ]] || [ "$n" -lt 1 ]; then
  echo "$0: N must be a whole number >= 1, got '$n'" >&2
  exit 2
fi
here=$(cd -- "$(dirname -- "${BASH_SOURCE[0]}")" && pwd)
dir=$(mktemp -d "$(dirname -- "$out")/.cornering-slurm.XXXXXX")
printf '%s\0' "$@" > "$dir/args"
printf '%s\n' "$n" > "$dir/shards"
printf '%s\n' "$(realpath -m -- "$out")" > "$dir/output"
export CORNERING_STUDY_DIR=$dir
array=$(sbatch --parsable --array="0-$((n - 1))" --export=ALL --output="$dir/shard-%a.log" \
  "$here/shard-task.sbatch")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --export=ALL --output="$dir/merge.log" \
  "$here/merge-task.sbatch")
echo "submitted: shards $array (array 0-$((n - 1))), merge ${merge%%;*}; files in $dir"
