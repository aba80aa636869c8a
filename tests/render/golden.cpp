// SPDX-License-Identifier: MIT
#include "golden.h"

#include "test_paths.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace gics::test {

long long bad_pixels(const render::Image& a, const render::Image& b, int channel) {
  long long bad = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, std::abs(static_cast<int>(a.rgba[i + c]) - b.rgba[i + c]));
    if (worst > channel) ++bad;
  }
  return bad;
}

::testing::AssertionResult matches_golden(const render::Image& actual, const std::string& name,
                                          GoldenTolerance tolerance) {
  const auto golden_path = resources_dir() / "golden" / (name + ".png");
  const char* update = std::getenv("GICS_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    render::write_png(actual, golden_path);
    return ::testing::AssertionSuccess() << "updated " << golden_path;
  }
  if (!std::filesystem::exists(golden_path))
    return ::testing::AssertionFailure()
           << golden_path << " is missing (run with GICS_UPDATE_GOLDEN=1 to create it)";
  const render::Image golden = render::read_png(golden_path);
  const auto out_dir = std::filesystem::path(GICS_TEST_OUTPUT) / "golden_failures";
  if (golden.width != actual.width || golden.height != actual.height)
    return ::testing::AssertionFailure()
           << name << ": size " << actual.width << "x" << actual.height << " but the golden is "
           << golden.width << "x" << golden.height;
  const long long bad = bad_pixels(actual, golden, tolerance.channel);
  const auto budget = static_cast<long long>(tolerance.bad_fraction * actual.width * actual.height);
  if (bad <= budget) return ::testing::AssertionSuccess();
  std::filesystem::create_directories(out_dir);
  render::Image diff = actual;
  for (std::size_t i = 0; i < diff.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, std::abs(static_cast<int>(actual.rgba[i + c]) - golden.rgba[i + c]));
    const auto v = static_cast<std::uint8_t>(std::min(255, worst * 4));
    diff.rgba[i] = v;
    diff.rgba[i + 1] = worst > tolerance.channel ? 0 : v;
    diff.rgba[i + 2] = worst > tolerance.channel ? 0 : v;
    diff.rgba[i + 3] = 255;
  }
  render::write_png(actual, out_dir / (name + ".actual.png"));
  render::write_png(diff, out_dir / (name + ".diff.png"));
  return ::testing::AssertionFailure()
         << name << ": " << bad << " pixels differ by more than " << tolerance.channel
         << " (budget " << budget << "); actual and diff in " << out_dir;
}

}  // namespace gics::test
