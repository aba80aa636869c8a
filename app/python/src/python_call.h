// SPDX-License-Identifier: MIT
// Long calls from Python: the GIL released while the core works, a `progress=` callable called
// back with the fraction done, and Ctrl-C. While a long call runs on the main thread, SIGINT
// sets a flag that the core's Progress callback reads (the core polls it at least once a batch),
// so the work stops within a batch and KeyboardInterrupt is raised once it has unwound; Python's
// own handler cannot run meanwhile, since no bytecode does.
#pragma once

#include "gics/core/support/progress.h"

#include <pybind11/pybind11.h>

#include <atomic>
#include <memory>
#include <utility>

namespace gics::python {

namespace py = pybind11;

/// One long call. Construct and destroy with the GIL held; callback() may be called from any
/// thread without it.
class LongCall {
 public:
  /// `progress`: None, or a callable taking the fraction done in [0, 1]; returning False
  /// cancels (gics.Cancelled), raising cancels with that exception.
  explicit LongCall(py::object progress);
  ~LongCall();
  LongCall(const LongCall&) = delete;
  LongCall& operator=(const LongCall&) = delete;

  /// The core's Progress: false once Ctrl-C was pressed, the callable asked to stop or raised.
  Progress callback();

  /// With the GIL held, after the work threw Cancelled: raises what stopped it (the callable's
  /// exception, KeyboardInterrupt, or gics.Cancelled).
  [[noreturn]] void raise_cancelled();

  /// With the GIL held, after the work returned: raises the callable's exception if it raised
  /// after the last check, and hands a Ctrl-C that came too late to stop the work to Python.
  void finish();

 private:
  struct State;
  std::shared_ptr<State> state_;
  bool watching_sigint_ = false;
};

/// Runs work(progress) with the GIL released, translating cancellation as LongCall does.
template <class Work>
auto run_long(py::object progress, Work&& work) {
  LongCall call(std::move(progress));
  try {
    if constexpr (std::is_void_v<decltype(work(call.callback()))>) {
      {
        py::gil_scoped_release release;
        work(call.callback());
      }
      call.finish();
    } else {
      auto result = [&] {
        py::gil_scoped_release release;
        return work(call.callback());
      }();
      call.finish();
      return result;
    }
  } catch (const Cancelled&) {
    call.raise_cancelled();
  }
}

}  // namespace gics::python
