// SPDX-License-Identifier: MIT
#include "test_paths.h"

#include "gics/core/mesh/mesh_io.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace gics::test {
namespace {

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct TempRoot {
  std::filesystem::path path;
  TempRoot() {
    std::string pattern = (std::filesystem::temp_directory_path() / "gics-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    path = pattern;
  }
  ~TempRoot() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

std::filesystem::path resources_dir() {
  return GICS_RESOURCES;
}

std::filesystem::path data_dir() {
  const std::filesystem::path dir = GICS_DATA;
  return std::filesystem::is_regular_file(dir / "MANIFEST.tsv") ? dir : std::filesystem::path();
}

std::filesystem::path cli_path() {
  return GICS_CLI;
}

std::filesystem::path temp_dir() {
  static TempRoot root;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = root.path;
  if (info != nullptr) dir /= std::string(info->test_suite_name()) + "." + info->name();
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write_temp_file(const std::string& name, const std::string& contents) {
  const auto path = temp_dir() / name;
  std::ofstream(path, std::ios::binary) << contents;
  return path;
}

CommandResult run_command(const std::string& command_line) {
  const auto out_path = temp_dir() / "stdout.txt";
  const auto err_path = temp_dir() / "stderr.txt";
  const std::string full = command_line + " >" + out_path.string() + " 2>" + err_path.string();
  const int status = std::system(full.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = slurp(out_path);
  result.err = slurp(err_path);
  return result;
}

std::filesystem::path write_temp_mesh(const std::string& name, const Mesh& mesh) {
  const auto path = temp_dir() / name;
  write_off(path, mesh);
  return path;
}

}  // namespace gics::test
