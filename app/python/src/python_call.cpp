// SPDX-License-Identifier: MIT
#include "python_call.h"

#include <mutex>
#include <optional>

#include <signal.h>

namespace gics::python {
namespace {

// SIGINT while a long call runs: set by the handler, read by every callback. Nested long calls
// (a progress callable that calls gics) share one installation.
std::atomic<bool> g_interrupted{false};
int g_depth = 0;  // guarded by the GIL
struct sigaction g_previous {};

extern "C" void on_sigint(int) {
  g_interrupted.store(true, std::memory_order_relaxed);
}

bool on_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

}  // namespace

struct LongCall::State {
  py::object progress;  // touched only with the GIL
  std::mutex mutex;     // Progress may come from any worker (never two at once, but be safe)
  std::optional<py::error_already_set> error;
  bool stopped = false;  // the callable returned False
};

LongCall::LongCall(py::object progress) : state_(std::make_shared<State>()) {
  state_->progress = std::move(progress);
  if (!state_->progress.is_none() && !PyCallable_Check(state_->progress.ptr()))
    throw py::type_error("progress must be None or a callable taking the fraction done");
  if (g_depth > 0 || on_main_thread()) {
    if (g_depth == 0) {
      // Only where Python's own handler is in place: SIG_IGN and SIG_DFL stay as they are.
      struct sigaction current {};
      ::sigaction(SIGINT, nullptr, &current);
      if (current.sa_handler != SIG_IGN && current.sa_handler != SIG_DFL) {
        struct sigaction ours {};
        ours.sa_handler = on_sigint;
        sigemptyset(&ours.sa_mask);
        g_interrupted.store(false);
        ::sigaction(SIGINT, &ours, &g_previous);
        watching_sigint_ = true;
        ++g_depth;
      }
    } else {
      watching_sigint_ = true;
      ++g_depth;
    }
  }
}

LongCall::~LongCall() {
  if (watching_sigint_ && --g_depth == 0) ::sigaction(SIGINT, &g_previous, nullptr);
}

Progress LongCall::callback() {
  std::shared_ptr<State> state = state_;
  const bool has_callable = !state->progress.is_none();
  return [state, has_callable](double fraction) {
    if (g_interrupted.load(std::memory_order_relaxed)) return false;
    if (!has_callable) return true;
    const std::lock_guard<std::mutex> lock(state->mutex);
    if (state->error || state->stopped) return false;
    py::gil_scoped_acquire gil;
    try {
      const py::object answer = state->progress(fraction);
      if (answer.is(py::bool_(false))) state->stopped = true;
    } catch (py::error_already_set& e) {
      state->error.emplace(std::move(e));
    }
    return !state->error && !state->stopped && !g_interrupted.load();
  };
}

void LongCall::raise_cancelled() {
  if (state_->error) {
    py::error_already_set e = std::move(*state_->error);
    state_->error.reset();
    throw e;
  }
  if (g_interrupted.exchange(false)) {
    // Python's handler decides what Ctrl-C means: KeyboardInterrupt unless it was replaced.
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  const py::object cancelled = py::module_::import("gics._gics").attr("Cancelled");
  PyErr_SetString(cancelled.ptr(), "cancelled by the progress callable");
  throw py::error_already_set();
}

void LongCall::finish() {
  if (state_->error) raise_cancelled();
  if (g_interrupted.exchange(false)) PyErr_SetInterrupt();  // raised at Python's next check
}

}  // namespace gics::python
