#!/usr/bin/env bash
# Reproduces the performance tables of docs/performance.md: bench/run.sh [BUILD_DIR]
# Needs a Release build (the default of this project) with benchmarks.
set -euo pipefail
build=${1:-build}
cli=$build/apps/cornering
bench=$build/bench/cornering_bench
[ -x "$cli" ] && [ -x "$bench" ] || { echo "bench/run.sh: build first: cmake -S . -B $build && cmake --build $build -j2" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
spread() { sort -g | awk '{a[NR]=$1} END {printf "%s-%s\n", a[1], a[NR]}'; }  # min-max
ms_of() {  # wall milliseconds of one run of "$@" (bash's clock: no process forked to read it)
  local t0=$EPOCHREALTIME
  "$@" > /dev/null 2>&1
  local t1=$EPOCHREALTIME
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", (b - a) * 1000 }'
}

echo "## Machine"
echo "- $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
echo "- $(${CXX:-g++} --version | head -1); $(uname -sr)"
echo

echo "## Per-point work (Google Benchmark, median of 5 repetitions, CPU time)"
"$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null | grep '_median' > "$tmp/bench.txt"
printf '| benchmark | CPU time | counters |\n|---|---|---|\n'
awk '{name=$1; sub(/_median$/, "", name); counters=""; for (i = 7; i <= NF; ++i) counters = counters " " $i;
      printf "| %s | %s %s |%s |\n", name, $4, $5, counters}' "$tmp/bench.txt"
kinsol=$(awk '/BM_CorrectorKinsol_median/ {print $4}' "$tmp/bench.txt")
floor=$(awk '/BM_CorrectorFixedSizeNewton_median/ {print $4}' "$tmp/bench.txt")
echo
rate=$(awk '/BM_Curve\/0_median/ {for (i = 1; i <= NF; ++i) if ($i ~ /^points_per_s=/) {sub(/points_per_s=/, "", $i); print $i}}' "$tmp/bench.txt")
case $rate in *k/s) per_s=$(echo "${rate%k/s} * 1000" | bc) ;; *M/s) per_s=$(echo "${rate%M/s} * 1000000" | bc) ;; *) per_s=${rate%/s} ;; esac
echo "- corrector solve / fixed-size Newton floor (same run): $(echo "scale=2; $kinsol / $floor" | bc)x"
echo "- one constant-speed curve through its fold: $(echo "scale=2; 1000000 / $per_s" | bc) us per converged point"
echo

echo "## Whole commands (wall time, median of 15 runs)"
for i in $(seq 15); do ms_of "$cli" paper -o "$tmp/paper"; done | median > "$tmp/paper_ms"
peak=$(/usr/bin/time -v "$cli" paper -o "$tmp/paper" 2>&1 >/dev/null | awk -F: '/Maximum resident/ {gsub(/ /,"",$2); print $2}')
echo "- \`cornering paper -o DIR\` (figures 2-9, 20 curves): $(cat "$tmp/paper_ms") ms, peak memory $((peak / 1024)) MB"
for i in $(seq 15); do ms_of "$cli" sweep --speed 10,20,30 -o "$tmp/s.csv"; done | median > "$tmp/sweep_ms"
echo "- \`cornering sweep --speed 10,20,30\`: $(cat "$tmp/sweep_ms") ms"
echo

echo "## The whole process per point: 30 curves, u = 10, 11, ..., 39 m/s, --jobs 1 (wall time, median of 15 runs)"
speeds=$(seq -s, 10 39)
# The three commands interleaved, so a drift of the machine's speed hits all alike.
for i in $(seq 15); do
  ms_of "$cli" coeffs -o "$tmp/c.txt" >> "$tmp/start_all"
  ms_of "$cli" metrics --speed "$speeds" --jobs 1 -o "$tmp/m30.csv" >> "$tmp/compute_all"
  ms_of "$cli" sweep --speed "$speeds" --jobs 1 -o "$tmp/s30.csv" >> "$tmp/csv_all"
done
for f in start compute csv; do median < "$tmp/${f}_all" > "$tmp/${f}_ms"; spread < "$tmp/${f}_all" > "$tmp/${f}_range"; done
points30=$(($(wc -l < "$tmp/s30.csv") - 1))
# In-process: BM_Sweep30 on its own, 15 repetitions, each one's us per point.
"$bench" --benchmark_filter='^BM_Sweep30$' --benchmark_repetitions=15 2>/dev/null |
  awk '/^BM_Sweep30 / {for (i = 1; i <= NF; ++i) if ($i ~ /^points_per_s=/) {v = $i; sub(/points_per_s=/, "", v);
       m = 1; if (v ~ /k\/s$/) m = 1e3; if (v ~ /M\/s$/) m = 1e6; sub(/[kM]?\/s$/, "", v); printf "%.3f\n", 1e6 / (v * m)}}' \
  > "$tmp/inproc_all"
inproc=$(median < "$tmp/inproc_all")
per_point() { echo "scale=3; ($1 - $(cat "$tmp/start_ms")) * 1000 / $points30" | bc; }
compute_pp=$(per_point "$(cat "$tmp/compute_ms")")
csv_pp=$(per_point "$(cat "$tmp/csv_ms")")
echo "- start-up (\`cornering coeffs\`): $(cat "$tmp/start_ms") ms (range $(cat "$tmp/start_range")); $points30 points"
echo "- in-process (BM_Sweep30, same curves, one tracer): $inproc us per point (range $(spread < "$tmp/inproc_all"))"
echo "- whole process, compute only (\`metrics\`, one row per curve): $(cat "$tmp/compute_ms") ms (range" \
     "$(cat "$tmp/compute_range")), $compute_pp us per point after start-up, $(echo "scale=2; $compute_pp / $inproc" | bc)x in-process"
echo "- whole process with the CSV (\`sweep -o FILE\`, $(($(wc -c < "$tmp/s30.csv") / 1024)) kB): $(cat "$tmp/csv_ms") ms (range" \
     "$(cat "$tmp/csv_range")), $csv_pp us per point after start-up, $(echo "scale=2; $csv_pp / $inproc" | bc)x in-process"
echo

echo "## The same 30 curves from Python (bench/python_sweep.py: interleaved with BM_Sweep30 in one run)"
if [ -d "$build/python/cornering" ] && [ -x /usr/bin/python3 ]; then
  PYTHONPATH="$build/python" /usr/bin/python3 "$(dirname "$0")/python_sweep.py" "$bench" | tail -n +2
else
  echo "- no Python module in $build (pybind11-dev, python3-dev, python3-numpy)"
fi
echo

echo "## Parameter study: 200 variants x 3 curves (wall time, median of 3 runs)"
study=(sweep --speed 10,20,30 --vary body.mass=1000:1500:200)
for j in 1 2; do
  for i in 1 2 3; do ms_of "$cli" "${study[@]}" --jobs $j -o "$tmp/study$j.csv"; done | median > "$tmp/study$j"
done
cmp -s "$tmp/study1.csv" "$tmp/study2.csv" && same=identical || same=DIFFERENT
echo "- --jobs 1: $(cat "$tmp/study1") ms; --jobs 2: $(cat "$tmp/study2") ms;" \
     "speed-up $(echo "scale=2; $(cat "$tmp/study1") / $(cat "$tmp/study2")" | bc)x; outputs $same"
# What the machine allows: two independent --jobs 1 runs at once. On a machine
# whose two cores are truly independent they take as long as one alone.
pair_ms() {
  local t0=$EPOCHREALTIME
  "$cli" "${study[@]}" --jobs 1 -o "$tmp/pa.csv" > /dev/null 2>&1 &
  "$cli" "${study[@]}" --jobs 1 -o "$tmp/pb.csv" > /dev/null 2>&1
  wait
  local t1=$EPOCHREALTIME
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", (b - a) * 1000 }'
}
for i in 1 2 3; do pair_ms; done | median > "$tmp/pair"
echo "- two independent --jobs 1 runs at once: $(cat "$tmp/pair") ms, so this machine's ceiling for 2 threads is" \
     "$(echo "scale=2; 2 * $(cat "$tmp/study1") / $(cat "$tmp/pair")" | bc)x"
