// SPDX-License-Identifier: MIT
// Limits on work, end to end: options whose size drives memory or time are refused before the
// work starts, with one line naming the bound or the memory needed, exit 1 and no output; the
// top-level --max-faces and --max-memory reach every command, before or after it.
#include "gics/core/mesh/procedural.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace gics {
namespace {

/// "ulimit -v KB; " so that a regression fails fast instead of exhausting memory; nothing under
/// AddressSanitizer, which reserves terabytes of address space for its shadow memory.
std::string address_space_cap(long long kilobytes) {
#if defined(__SANITIZE_ADDRESS__)
  (void)kilobytes;
  return "";
#else
  return "ulimit -v " + std::to_string(kilobytes) + "; ";
#endif
}

namespace fs = std::filesystem;
using test::run_command;

std::string gics(const std::string& args) {
  return test::cli_path().string() + " " + args;
}

/// A run refused the way this file expects: exit 1, one line naming `expected`.
void expect_refused(const test::CommandResult& r, const std::string& expected) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
}

fs::path torus() {
  const fs::path path = test::temp_dir() / "torus.off";
  if (!fs::exists(path)) test::write_temp_mesh("torus.off", procedural::torus(2.0, 0.8, 24, 10));
  return path;
}

TEST(CliLimits, SignatureSamplesAreBoundedBeforeTheMeshIsRead) {
  // 33 s and 7.4 GB, then bad_alloc, before the bound; the missing mesh shows it comes first.
  const auto missing = test::temp_dir() / "missing.off";
  expect_refused(run_command(gics("signature " + missing.string() + " -s v:0 -n 100000000")),
                 "limit of 100000");
  const auto out = test::temp_dir() / "d.npy";
  expect_refused(
      run_command(gics("descriptors " + torus().string() + " -n 100000000 -o " + out.string())),
      "limit of 100000");
  EXPECT_FALSE(fs::exists(out));
  const auto help = run_command(gics("signature --help"));
  EXPECT_NE(help.out.find("1 to 100000"), std::string::npos) << help.out;
}

TEST(CliLimits, DescriptorMemoryIsEstimatedBeforeTheWork) {
  const auto out = test::temp_dir() / "d.npy";
  // 240 vertices x 100000 samples x 8 bytes: 183 MiB, above a budget of 1 MiB.
  const auto r = run_command(gics("descriptors " + torus().string() + " -n 100000 -o " +
                                  out.string() + " --max-memory 1M"));
  expect_refused(r, "would need about 183 MiB of memory, more than the 1.0 MiB allowed");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(test::temp_dir() / "d.json"));
  // The same before the command, and a budget that fits runs.
  EXPECT_EQ(run_command(gics("--max-memory 1M descriptors " + torus().string() + " -n 100000 -o " +
                             out.string()))
                .exit_code,
            1);
  const auto fits = run_command(
      gics("descriptors " + torus().string() + " -n 10 -o " + out.string() + " --max-memory 1M"));
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  EXPECT_EQ(run_command(gics("info " + torus().string() + " --max-memory lots")).exit_code, 2);
}

TEST(CliLimits, ExactIsocontoursEstimateTheirWindowsFirst) {
  // solve_field keeps every window: 0.5 x 240^1.5 x 48 bytes = 87 KiB on the torus, above a
  // budget of 50K; the piecewise-linear contours (--linear) keep none and run.
  const auto out = test::temp_dir() / "contours.obj";
  const std::string args = "isocontours " + torus().string() + " -s v:0 -r 1.0 -m exact -o " +
                           out.string() + " --max-memory 50K";
  expect_refused(run_command(gics(args)),
                 "exact isocontours on 240 vertices (every window of the solve is kept; --linear "
                 "needs none) would need about 87 KiB");
  EXPECT_FALSE(fs::exists(out));
  const auto linear = run_command(gics(args + " --linear"));
  EXPECT_EQ(linear.exit_code, 0) << linear.err;
  EXPECT_TRUE(fs::exists(out));
}

TEST(CliLimits, ARepeatedVertexListIsNotExpandedRepeatedly) {
  // 15,000 copies of the range of all 100,000 vertices: expanded one by one they were 1.5 G
  // ids (6 GB) before the duplicates went; merged, they are 100,000.
  const fs::path big = test::write_temp_mesh("big.off", procedural::torus(2.0, 0.8, 400, 250));
  std::string list = "0-99999";
  for (int i = 1; i < 15000; ++i) list += ",0-99999";
  const auto file = test::write_temp_file("list.txt", list);
  const auto out = test::temp_dir() / "d.npy";
  const auto r =
      run_command(address_space_cap(2000000) +
                  gics("descriptors " + big.string() + " --vertices \"$(cat " + file.string() +
                       ")\" -n 1000 --max-memory 100M -o " + out.string()));
  expect_refused(r, "descriptors of 100000 vertices x 1000 samples would need about 764 MiB");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, EvalNegativesAreBoundedAndLeaveNoFolder) {
  const auto out = test::temp_dir() / "eval";
  const std::string shapes = " --reference " + torus().string() + " --shapes " + torus().string();
  expect_refused(
      run_command(gics("eval" + shapes + " -d gics:x4 --negatives 100000000 -o " + out.string())),
      "--negatives must be 1 to 100000");
  EXPECT_FALSE(fs::exists(out)) << "an empty output folder was left";
  // Within the bound, the ROC's memory is estimated: 240 queries x 100000 negatives.
  expect_refused(run_command(gics("eval" + shapes + " -d gics:x4 --negatives 100000 -o " +
                                  out.string() + " --no-cache --max-memory 100M")),
                 "ROC curves of 24000000 negatives");
  EXPECT_FALSE(fs::exists(out));
  // A failure after the checks (a mesh that cannot be read) leaves no folder either.
  const auto missing = test::temp_dir() / "missing.off";
  EXPECT_EQ(run_command(gics("eval --reference " + torus().string() + " --shapes " +
                             missing.string() + " -d gics:x4 -o " + out.string()))
                .exit_code,
            1);
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, PolylineFilesMustBeSmallRegularFiles) {
  // /dev/zero read 4.2 GB before; the address-space cap keeps a regression from doing so.
  const std::string capped = address_space_cap(4000000);
  expect_refused(run_command(capped + gics("signature " + torus().string() + " -s poly:/dev/zero")),
                 "/dev/zero: not a regular file");
  const auto big = test::temp_dir() / "big.poly";
  std::ofstream(big) << "v:0\nv:1\n";
  fs::resize_file(big, (std::uintmax_t{64} << 20) + 1);  // sparse
  expect_refused(
      run_command(capped + gics("geodesic " + torus().string() + " -s poly:" + big.string())),
      "above the limit of 64 MiB");
}

TEST(CliLimits, CrestLineSmoothingIsBounded) {
  const auto out = test::temp_dir() / "crest";
  expect_refused(run_command(gics("crest-lines " + torus().string() + " --smoothing 1000000 -o " +
                                  out.string())),
                 "0 to 1000 rounds");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, ImageSizesAreBounded) {
  const auto png = test::temp_dir() / "r.png";
  expect_refused(
      run_command(gics("render " + torus().string() + " --size 100000x100 -o " + png.string())),
      "at most 16384 pixels a side");
  expect_refused(
      run_command(gics("render " + torus().string() + " --size 16000x16000 --supersample 8 -o " +
                       png.string() + " --max-memory 1G")),
      "an image of 16000x16000 with supersampling 8 would need about");
  expect_refused(run_command(gics("figure " + torus().string() +
                                  " -s v:0 --width-mm 2000 --dpi 2400 -o " + png.string())),
                 "188976 pixels, more than 16384");
  EXPECT_FALSE(fs::exists(png));
}

TEST(CliLimits, SoftMapMemoryIsEstimated) {
  const auto out = test::temp_dir() / "m.npy";
  expect_refused(run_command(gics("softmap " + torus().string() + " " + torus().string() + " -o " +
                                  out.string() + " --max-memory 1M")),
                 "a soft map of 240 x 240 vertices would need about 3.5 MiB");
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, NegativeThreadCountsAreAUsageError) {
  const auto out = test::temp_dir() / "d.npy";
  for (const std::string& command :
       {"descriptors " + torus().string() + " -o " + out.string(),
        "softmap " + torus().string() + " " + torus().string() + " -o " + out.string()}) {
    const auto r = run_command(gics(command + " -j -1"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
              "--threads: -j -1: expected 0 (one per core) or more");
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliLimits, MeshFilesMustBeRegularFiles) {
  // A link to /dev/zero reached 1.8 GB in 8 s; a FIFO blocked until killed. `timeout` turns
  // a regression into exit 124 instead of a hung test, the address-space cap into a failure.
  const fs::path zero = test::temp_dir() / "z.off";
  fs::create_symlink("/dev/zero", zero);
  const fs::path fifo = test::temp_dir() / "p.off";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::pair<fs::path, std::string> cases[] = {
      {zero, "not a regular file (a character device)"}, {fifo, "not a regular file (a FIFO)"}};
  for (const auto& [path, kind] : cases) {
    for (const std::string& command :
         {"info " + path.string(), "geodesic " + path.string() + " -s v:0",
          "distance-map " + torus().string() + " -s v:0 --no-cache -t " + path.string() +
              " --out-dir " + test::temp_dir().string()}) {
      const auto start = std::chrono::steady_clock::now();
      const auto r = run_command(address_space_cap(4000000) + "timeout 10 " + gics(command));
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      expect_refused(r, path.string() + ": " + kind);
      EXPECT_LT(seconds, 5.0) << command;
    }
  }
}

TEST(CliLimits, AMeshFileLargerThanTheMemoryBudgetIsRefusedUnread) {
  // Read whole into memory, a mesh file may not exceed --max-memory: the torus's 15 KiB do.
  const auto size = fs::file_size(torus());
  ASSERT_GT(size, 10u << 10);
  expect_refused(run_command(gics("info " + torus().string() + " --max-memory 10K")),
                 torus().string() + ", read whole into memory, would need about");
  const auto fits = run_command(gics("info " + torus().string() + " --max-memory 1M"));
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
}

TEST(CliLimits, MaxFacesReachesTheReadersBeforeOrAfterTheCommand) {
  for (const std::string& args :
       {"--max-faces 100 info " + torus().string(), "info " + torus().string() + " --max-faces 100",
        "signature " + torus().string() + " -s v:0 --max-faces 100"}) {
    const auto r = run_command(gics(args));
    EXPECT_EQ(r.exit_code, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("100"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(raise it with --max-faces)"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_command(gics("info " + torus().string() + " --max-faces 480")).exit_code, 0);
  EXPECT_EQ(run_command(gics("info " + torus().string() + " --max-faces 0")).exit_code, 2);
  const auto help = run_command(gics("--help"));
  EXPECT_NE(help.out.find("--max-faces"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("100000000"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--max-memory"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace gics
