// SPDX-License-Identifier: MIT
// Paths of test fixtures, baked in by CMake (never relative to the working directory).
#pragma once

#include <filesystem>
#include <string>

namespace gics {
class Mesh;
}

namespace gics::test {

/// The project's resources/ folder.
std::filesystem::path resources_dir();
/// The shared corpus (../shared/data), or an empty path when it is absent.
std::filesystem::path data_dir();
/// The `gics` executable under test.
std::filesystem::path cli_path();
/// A fresh, empty temporary directory for this test (removed at exit).
std::filesystem::path temp_dir();

/// Writes `contents` to temp_dir()/name and returns the path.
std::filesystem::path write_temp_file(const std::string& name, const std::string& contents);

/// Writes a mesh as OFF (round-trip precision) to temp_dir()/name and returns the path.
std::filesystem::path write_temp_mesh(const std::string& name, const Mesh& mesh);

/// Runs a command line; returns its exit code and captures stdout and stderr.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
CommandResult run_command(const std::string& command_line);

}  // namespace gics::test

/// Skips the current test when the shared corpus is absent (a user's fresh clone).
#define GICS_REQUIRE_DATA()                                                                        \
  do {                                                                                             \
    if (::gics::test::data_dir().empty()) GTEST_SKIP() << "shared data folder absent (GICS_DATA)"; \
  } while (false)
