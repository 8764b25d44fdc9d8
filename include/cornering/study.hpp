// Parameter studies: many variants of one vehicle, run in parallel, with
// results in variant order whatever the number of threads.
#pragma once

#include "cornering/vehicle_file.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace cornering {

/// One varied key: N values evenly spaced from start to stop (both included).
struct VaryRange {
  std::string key;
  double start = 0.0;
  double stop = 0.0;
  int count = 1;
};

/// Parses "KEY=START:STOP:N". Throws std::invalid_argument with a message
/// that names the text and what was expected.
VaryRange parse_vary(const std::string& text);

/// The variants of a study: the Cartesian product of the ranges, the last
/// range varying fastest. Each variant is its list of overrides and the
/// numeric values of the varied keys (for the CSV columns).
struct Variant {
  std::vector<KeyOverride> overrides;  ///< one --set per varied key
  std::vector<double> values;          ///< the varied keys' values, in range order (SI)
};
/// Every combination of the ranges' values; one variant without overrides for no range.
std::vector<Variant> study_variants(const std::vector<VaryRange>& ranges);

/// Calls work(i, worker) for i in [0, n) on `jobs` threads (0: all cores);
/// `worker` in [0, jobs) lets each thread keep its own solver. Calls
/// done(i) in increasing i on the calling thread, as soon as item i and every
/// item before it are finished, so results can be written in order while the
/// rest still run. Exceptions from work are rethrown after all threads stop.
void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t, int)>& work,
                  const std::function<void(std::size_t)>& done = {});

/// Threads that parallel_for uses for jobs = 0.
int default_jobs();

}  // namespace cornering
