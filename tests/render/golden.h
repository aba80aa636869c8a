// SPDX-License-Identifier: MIT
// Golden-image comparison: a per-channel threshold and a budget of pixels allowed to exceed it.
// On failure the actual image and a diff are written to the test output folder; with
// GICS_UPDATE_GOLDEN=1 the actual image replaces the golden one in resources/golden/.
#pragma once

#include "gics/render/image.h"

#include <gtest/gtest.h>

#include <string>

namespace gics::test {

struct GoldenTolerance {
  int channel = 24;             ///< a pixel is bad when a channel differs by more than this
  double bad_fraction = 0.004;  ///< fraction of pixels allowed to be bad
};

/// Compares `actual` with resources/golden/<name>.png.
::testing::AssertionResult matches_golden(const render::Image& actual, const std::string& name,
                                          GoldenTolerance tolerance = {});

/// Number of pixels whose channels differ by more than `channel`.
long long bad_pixels(const render::Image& a, const render::Image& b, int channel);

}  // namespace gics::test
