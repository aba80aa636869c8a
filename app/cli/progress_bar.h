// SPDX-License-Identifier: MIT
// A progress bar on stderr for long CLI work; doubles as the gics::Progress callback.
#pragma once

#include "gics/core/support/progress.h"

#include <chrono>
#include <string>

namespace gics::cli {

/// Makes the first Ctrl-C ask running work to stop (progress callbacks then return false and
/// the work throws gics::Cancelled, leaving no output behind); a second Ctrl-C kills.
void install_interrupt_handler();
/// Whether Ctrl-C was pressed.
bool interrupted();

/// Draws "label [#####     ]  42%  12.3 s" on stderr, redrawn in place when stderr is a
/// terminal, and as a few plain lines otherwise (logs stay readable). Finishes the line when
/// destroyed.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Updates the bar; returns false once Ctrl-C was pressed.
  bool update(double fraction);
  /// A Progress callback bound to this bar.
  Progress callback() {
    return [this](double f) { return update(f); };
  }

 private:
  void draw(double fraction);

  std::string label_;
  bool terminal_ = false;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gics::cli
