#!/bin/sh
# A cornering study split into N shards run by GNU parallel, on this machine
# or on several (ssh), then merged into the bytes of the unsharded run.
#
#   tools/shard-parallel.sh [-j JOBS] [-S HOSTS] [-k] N OUT.csv CORNERING_ARGS...
#
#   tools/shard-parallel.sh -j 2 8 study.csv sweep --speed 20 \
#       --vary body.mass=1000:1500:200 --vary rear_axle.roll_stiffness=20000:40000:50
#
# runs `cornering sweep ... --shard K/8 --jobs 1 -o DIR/shard-K.csv` for
# K = 0..7, JOBS at a time, then `cornering merge DIR/shard-*.csv -o OUT.csv`.
# -S HOSTS is GNU parallel's --sshlogin (e.g. "8/node1,8/node2" or ":" for
# this machine); the hosts need cornering on their PATH (or CORNERING set to
# its path there) and DIR (default: a fresh folder beside OUT, set SHARD_DIR
# to choose) on a shared file system. -k keeps the shard files.
# CORNERING (default: cornering) is the executable.
#
# No argument is ever read by a shell: parallel runs the command quoted (-q),
# and every argument reaches cornering as it was given here.
set -eu
jobs=0
hosts=
keep=0
while getopts "j:S:k" opt; do
  case $opt in
    j) jobs=$OPTARG ;;
    S) hosts=$OPTARG ;;
    k) keep=1 ;;
    *) echo "usage: $0 [-j JOBS] [-S HOSTS] [-k] N OUT.csv CORNERING_ARGS..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
if [ $# -lt 3 ]; then
  echo "usage: $0 [-j JOBS] [-S HOSTS] [-k] N OUT.csv CORNERING_ARGS..." >&2
  exit 2
fi
n=$1
out=$2
shift 2
case $n in
  '' | *[!0-9]* | 0) echo "$0: N must be a whole number >= 1, got '$n'" >&2; exit 2 ;;
esac
command -v parallel > /dev/null || { echo "$0: GNU parallel is not installed (Debian: apt-get install parallel)" >&2; exit 5; }
cornering=${CORNERING:-cornering}
dir=${SHARD_DIR:-$(mktemp -d "$(dirname -- "$out")/.cornering-shards.XXXXXX")}
[ "$jobs" -gt 0 ] 2> /dev/null || jobs=$(nproc)
set -- "$cornering" "$@" --jobs 1 --quiet --shard "{}/$n" -o "$dir/shard-{}.csv"
if [ -n "$hosts" ]; then
  seq 0 $((n - 1)) | parallel --will-cite -q --halt now,fail=1 -j "$jobs" -S "$hosts" "$@"
else
  seq 0 $((n - 1)) | parallel --will-cite -q --halt now,fail=1 -j "$jobs" "$@"
fi
# The shards in order (merge checks every one is there, once, of one study).
set --
k=0
while [ $k -lt "$n" ]; do
  set -- "$@" "$dir/shard-$k.csv"
  k=$((k + 1))
done
"$cornering" merge "$@" -o "$out"
if [ "$keep" -eq 0 ] && [ -z "${SHARD_DIR:-}" ]; then
  rm -f -- "$@"
  rmdir -- "$dir"
fi
