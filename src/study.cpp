#include "cornering/study.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace cornering {

namespace {

double parse_number(const std::string& text, const std::string& whole, const char* what) {
  double x = 0.0;
  const auto parsed = std::from_chars(text.data(), text.data() + text.size(), x);
  if (text.empty() || parsed.ec != std::errc() || parsed.ptr != text.data() + text.size() || !(x - x == 0.0)) {
    throw std::invalid_argument("--vary " + whole + ": " + what + " \"" + text + "\" is not a finite number");
  }
  return x;
}

}  // namespace

VaryRange parse_vary(const std::string& text) {
  const std::string expected = ": expected KEY=START:STOP:N, e.g. rear_axle.roll_stiffness=20000:40000:5";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--vary " + text + expected);
  VaryRange r;
  r.key = text.substr(0, eq);
  const std::string spec = text.substr(eq + 1);
  const std::size_t c1 = spec.find(':');
  const std::size_t c2 = c1 == std::string::npos ? std::string::npos : spec.find(':', c1 + 1);
  if (c1 == std::string::npos || c2 == std::string::npos || spec.find(':', c2 + 1) != std::string::npos) {
    throw std::invalid_argument("--vary " + text + expected);
  }
  r.start = parse_number(spec.substr(0, c1), text, "START");
  r.stop = parse_number(spec.substr(c1 + 1, c2 - c1 - 1), text, "STOP");
  const std::string n = spec.substr(c2 + 1);
  int count = 0;
  const auto res = std::from_chars(n.data(), n.data() + n.size(), count);
  if (n.empty() || res.ec != std::errc() || res.ptr != n.data() + n.size() || count < 1 || count > 100000) {
    throw std::invalid_argument("--vary " + text + ": N \"" + n + "\" must be an integer in [1, 100000]");
  }
  if (count == 1 && r.start != r.stop) {
    throw std::invalid_argument("--vary " + text + ": N = 1 needs START = STOP");
  }
  r.count = count;
  const std::vector<std::string> keys = vehicle_keys();
  if (std::find(keys.begin(), keys.end(), r.key) == keys.end()) {
    throw std::invalid_argument("--vary " + text + ": unknown vehicle key " + r.key);
  }
  return r;
}

std::vector<Variant> study_variants(const std::vector<VaryRange>& ranges) {
  std::vector<Variant> variants(1);
  for (const VaryRange& r : ranges) {
    std::vector<Variant> next;
    next.reserve(variants.size() * static_cast<std::size_t>(r.count));
    for (const Variant& v : variants) {
      for (int i = 0; i < r.count; ++i) {
        const double x = r.count == 1 ? r.start : r.start + (r.stop - r.start) * i / (r.count - 1);
        Variant w = v;
        char buffer[32];
        const auto res = std::to_chars(buffer, buffer + sizeof buffer, x);
        w.overrides.emplace_back(r.key, std::string(buffer, res.ptr));
        w.values.push_back(x);
        next.push_back(std::move(w));
      }
    }
    variants = std::move(next);
  }
  return variants;
}

int default_jobs() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

void parallel_for(std::size_t n, int jobs, const std::function<void(std::size_t, int)>& work,
                  const std::function<void(std::size_t)>& done) {
  if (jobs <= 0) jobs = default_jobs();
  jobs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(n, 1)));
  if (jobs == 1) {
    for (std::size_t i = 0; i < n; ++i) {
      work(i, 0);
      if (done) done(i);
    }
    return;
  }
  // `jobs` workers compute; the calling thread reports completions in order.
  std::vector<char> finished(n, 0);
  std::mutex mutex;
  std::condition_variable changed;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;

  auto worker = [&](int id) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load()) return;
      try {
        work(i, id);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        finished[i] = 1;
      }
      changed.notify_one();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(jobs));
  for (int id = 0; id < jobs; ++id) threads.emplace_back(worker, id);

  std::size_t reported = 0;
  std::unique_lock<std::mutex> lock(mutex);
  while (reported < n) {
    changed.wait(lock, [&] { return finished[reported] || failed.load(); });
    if (failed.load()) break;
    lock.unlock();
    try {
      if (done) done(reported);
    } catch (...) {
      lock.lock();
      if (!error) error = std::current_exception();
      failed.store(true);
      break;
    }
    lock.lock();
    ++reported;
  }
  lock.unlock();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace cornering
