// A long library call run without the GIL, and stopped by Ctrl-C.
//
// The call runs on a worker thread while the calling thread, with the GIL
// released, waits for it in slices of 50 ms; after each slice it takes the
// GIL for a moment and lets Python run its signal handlers
// (PyErr_CheckSignals). When one raises (KeyboardInterrupt), the library's
// cancel flag is set, the call stops at its next check (it keeps what it
// solved, which is dropped), and the Python exception is raised. Other Python
// threads run meanwhile: two threads' calls run in parallel.
//
// The call must not touch a Python object: convert the inputs before, the
// results after.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <thread>
#include <utility>

namespace cornering::python {

/// Runs call(cancel), where `cancel` is the flag to give the library's
/// options; returns its result or rethrows its exception. Throws
/// pybind11::error_already_set when a signal handler raised.
template <class Call>
auto run_released(Call&& call) -> decltype(call(std::declval<const std::atomic<bool>&>())) {
  using Result = decltype(call(std::declval<const std::atomic<bool>&>()));
  std::atomic<bool> cancel{false};
  std::packaged_task<Result()> task([&call, &cancel] { return call(cancel); });
  std::future<Result> done = task.get_future();
  bool signalled = false;
  {
    pybind11::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      pybind11::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {  // the handler's exception is set: raised below
        signalled = true;
        cancel = true;
        break;
      }
    }
    worker.join();
  }
  if (signalled) throw pybind11::error_already_set();
  return done.get();
}

}  // namespace cornering::python
