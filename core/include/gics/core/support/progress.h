// SPDX-License-Identifier: MIT
// Progress reporting and cancellation for long work (DESIGN.md §3).
#pragma once

#include "gics/core/support/error.h"

#include <functional>

namespace gics {

/// Called with the fraction done in [0, 1]; return false to cancel. May be called from worker
/// threads, but never concurrently with itself.
using Progress = std::function<bool(double fraction)>;

/// Thrown by batch work whose Progress callback asked to stop; no partial result is returned.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace gics
