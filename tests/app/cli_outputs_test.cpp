// SPDX-License-Identifier: MIT
// Outputs that cannot hurt, end to end: output paths are checked before the work, special
// files are written through and links followed (never replaced), a descriptor matrix and its
// sidecar appear together or not at all, and a write error on stdout fails the run.
#include "gics/core/mesh/procedural.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace gics {
namespace {

namespace fs = std::filesystem;
using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

fs::path torus() {
  const fs::path path = test::temp_dir() / "torus.off";
  if (!fs::exists(path)) test::write_temp_mesh("torus.off", procedural::torus(2.0, 0.8, 24, 10));
  return path;
}

TEST(CliOutputs, OutputPathsAreCheckedBeforeTheInputIsRead) {
  // The meshes do not exist: an error about the output shows it was checked first (softmap
  // once computed for 12.7 s before it said "no such folder").
  const std::string a = (test::temp_dir() / "a.off").string();
  const std::string b = (test::temp_dir() / "b.off").string();
  const std::string none = (test::temp_dir() / "none").string();
  const fs::path file = test::write_temp_file("file.txt", "x");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"softmap " + a + " " + b + " -o " + none + "/m.npy", "no such folder"},
      {"signature " + a + " -s v:0 -o " + none + "/s.csv", "no such folder"},
      {"geodesic " + a + " -s v:0 -o " + none + "/g.npy", "no such folder"},
      {"descriptors " + a + " -o " + none + "/d.npy", "no such folder"},
      {"isocontours " + a + " -s v:0 -r 1 -o " + none + "/c.obj", "no such folder"},
      {"path " + a + " -s v:0 -t v:1 -o " + none + "/p.json", "no such folder"},
      {"decimate " + a + " -n 10 -o " + none + "/d.off", "no such folder"},
      {"match-curves " + a + " c " + b + " c -o " + none + "/m.csv", "no such folder"},
      {"render " + a + " -o " + none + "/r.png", "no such folder"},
      {"distance-map " + a + " -s v:0 -t " + b + " --out-dir " + none, "no such folder"},
      {"eval --reference " + a + " --shapes " + b + " -d hks -o " + file.string() + "/e",
       "is not a folder"},
      {"stability " + a + " " + b + " -d hks -o " + file.string(), "is not a folder"},
      {"crest-lines " + a + " -o " + file.string() + "/c", "is not a folder"},
      {"geodesic " + a + " -s v:0 -o " + none + "/", "not a file name"},
      {"signature " + a + " -s v:0 -o " + test::temp_dir().string(), "is a folder"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run_command(gics(args));
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("a.off"), std::string::npos) << args << ": the mesh came first";
  }
}

TEST(CliOutputs, AFifoIsWrittenThroughNotReplaced) {
  const fs::path fifo = test::temp_dir() / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);  // never blocks, never EOF
  ASSERT_GE(reader, 0);
  const auto r =
      run_command(gics("signature " + torus().string() + " -s v:0 -n 4 -o " + fifo.string()));
  char buffer[4096] = {};
  const ssize_t got = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_GT(got, 0);
  EXPECT_EQ(
      std::string(buffer, static_cast<std::size_t>(got)).rfind("radius,length,components\n", 0),
      0u);
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

TEST(CliOutputs, DevicesAreWrittenThroughAndTheirErrorsFail) {
  // Copies of /dev/null and /dev/full in the test folder, so a regression replaces only those.
  const auto null = test::temp_dir() / "null.csv", full = test::temp_dir() / "full.csv";
  if (::mknod(null.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0 ||
      ::mknod(full.c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0 || !std::ofstream(full))
    GTEST_SKIP() << "cannot make device nodes here (not root, or a container's policy)";
  const std::string signature = "signature " + torus().string() + " -s v:0 -n 4 -o ";
  const auto to_null = run_command(gics(signature + null.string()));
  EXPECT_EQ(to_null.exit_code, 0) << to_null.err;
  EXPECT_EQ(fs::status(null).type(), fs::file_type::character);
  const auto to_full = run_command(gics(signature + full.string()));
  EXPECT_EQ(to_full.exit_code, 1) << to_full.err;
  EXPECT_NE(to_full.err.find("No space left on device"), std::string::npos) << to_full.err;
  EXPECT_EQ(fs::status(full).type(), fs::file_type::character);
}

TEST(CliOutputs, ALinkHasItsTargetReplacedNotItself) {
  const auto dir = test::temp_dir();
  fs::create_directories(dir / "results");
  std::ofstream(dir / "results" / "s.csv") << "old\n";
  fs::create_symlink("results/s.csv", dir / "latest.csv");
  const auto r = run_command(
      gics("signature " + torus().string() + " -s v:0 -n 4 -o " + (dir / "latest.csv").string()));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "latest.csv")));
  EXPECT_EQ(slurp(dir / "results" / "s.csv").rfind("radius,length,components\n", 0), 0u);
  // A dangling link: its target is created, in the target's folder.
  fs::create_symlink("results/new.csv", dir / "next.csv");
  EXPECT_EQ(run_command(gics("signature " + torus().string() + " -s v:0 -n 4 -o " +
                             (dir / "next.csv").string()))
                .exit_code,
            0);
  EXPECT_TRUE(fs::is_regular_file(dir / "results" / "new.csv"));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "next.csv")));
}

TEST(CliOutputs, ADescriptorMatrixNeverAppearsWithoutItsSidecar) {
  const auto dir = test::temp_dir();
  fs::create_directories(dir / "d.json" / "inside");  // the sidecar cannot be written
  const auto r =
      run_command(gics("descriptors " + torus().string() + " -n 4 -o " + (dir / "d.npy").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("d.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "d.npy"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(CliOutputs, ADecimatedMeshNeverAppearsWithoutItsVertexMap) {
  // The map goes to a copy of /dev/full: its write fails after the mesh's temporary is complete,
  // and the mesh must not be renamed into place (it was, written before the map).
  const auto dir = test::temp_dir() / "decimate";
  fs::create_directories(dir);
  if (::mknod((dir / "low.vmap").c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0 ||
      !std::ofstream(dir / "low.vmap"))
    GTEST_SKIP() << "cannot make device nodes here (not root, or a container's policy)";
  const auto r = run_command(
      gics("decimate " + torus().string() + " -n 100 -o " + (dir / "low.off").string()));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "low.off"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST(CliOutputs, AWriteErrorOnStdoutFails) {
  for (const std::string& args :
       {"info " + torus().string() + " --json", "signature " + torus().string() + " -s v:0 -n 4",
        "geodesic " + torus().string() + " -s v:0"}) {
    const auto r = run_command("sh -c '" + gics(args) + " > /dev/full'");
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("gics: error: cannot write to standard output", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
  EXPECT_EQ(run_command("sh -c '" + gics("info " + torus().string()) + " > /dev/null'").exit_code,
            0);
}

}  // namespace
}  // namespace gics
