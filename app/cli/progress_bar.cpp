// SPDX-License-Identifier: MIT
#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>

namespace gics::cli {
namespace {

volatile std::sig_atomic_t interrupt_flag = 0;

extern "C" void on_interrupt(int) {
  interrupt_flag = 1;
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_interrupt);
}

bool interrupted() {
  return interrupt_flag != 0;
}

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() {
  if (last_percent_ >= 0 && terminal_) std::fputc('\n', stderr);
}

bool ProgressBar::update(double fraction) {
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  // On a terminal redraw at every percent; in a log, every 25%.
  const int step = terminal_ ? 1 : 25;
  if (percent / step != last_percent_ / step || last_percent_ < 0) draw(fraction);
  last_percent_ = percent;
  return !interrupted();
}

void ProgressBar::draw(double fraction) {
  constexpr int width = 30;
  const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, ' ');
  std::fprintf(stderr, "%s%s [%s] %3d%%  %.1f s%s", terminal_ ? "\r" : "", label_.c_str(),
               bar.c_str(), static_cast<int>(fraction * 100.0), seconds, terminal_ ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace gics::cli
