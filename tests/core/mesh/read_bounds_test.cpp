// SPDX-License-Identifier: MIT
// What a read may cost, bounded before it starts: only regular files are read (a symbolic link
// to /dev/zero grew to 16 GB, a FIFO blocked for ever), a file larger than the face limit can
// need is refused by its size unread, and ReadLimits::progress is polled while the bytes come
// in and while they are parsed, in every format, so that a read can be cancelled.
// Reads that could hang or exhaust memory if a regression let them run go through a forked
// child that is killed after a few seconds, so that they fail instead.
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/mesh/procedural.h"
#include "gics/core/support/error.h"
#include "gics/core/support/progress.h"
#include "test_paths.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace gics {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kTimeoutSeconds = 5;

/// How a read in a child process ended.
struct ChildRead {
  bool finished = false;  // false: still running after kTimeoutSeconds, killed
  double seconds = 0.0;
  std::string outcome;  // "accepted", or the exception's type and message: "IoError: ..."
};

/// Runs `read` in a forked child, killed unless it ends within kTimeoutSeconds.
ChildRead read_in_child(const std::function<void()>& read) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) return {};
  const auto start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    std::string outcome = "accepted";
    try {
      read();
    } catch (const IoError& e) {
      outcome = std::string("IoError: ") + e.what();
    } catch (const Cancelled& e) {
      outcome = std::string("Cancelled: ") + e.what();
    } catch (const std::exception& e) {
      outcome = std::string("other: ") + e.what();
    }
    const ssize_t written = ::write(pipe_fds[1], outcome.data(), outcome.size());
    ::_exit(written == static_cast<ssize_t>(outcome.size()) ? 0 : 1);
  }
  ::close(pipe_fds[1]);
  ChildRead result;
  std::string text;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::seconds(kTimeoutSeconds) - (Clock::now() - start);
    const int ms =
        static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(left).count());
    pollfd p{pipe_fds[0], POLLIN, 0};
    if (ms <= 0 || ::poll(&p, 1, ms) <= 0) break;
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n <= 0) {
      result.finished = true;
      break;
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  if (!result.finished) ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ::close(pipe_fds[0]);
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  result.outcome = text;
  return result;
}

/// Expects `path` to be refused at once, unread, with IoError naming it and every fragment.
void expect_refused_at_once(const fs::path& path, const ReadLimits& limits,
                            std::initializer_list<std::string> fragments) {
  const ChildRead r = read_in_child([&] { read_polygon_soup(path, limits); });
  ASSERT_TRUE(r.finished) << path << " was still being read after " << kTimeoutSeconds << " s";
  EXPECT_LT(r.seconds, 2.0) << r.outcome;
  EXPECT_EQ(r.outcome.rfind("IoError: " + path.string() + ": ", 0), 0u) << r.outcome;
  for (const std::string& fragment : fragments)
    EXPECT_NE(r.outcome.find(fragment), std::string::npos) << r.outcome;
  EXPECT_EQ(r.outcome.find('\n'), std::string::npos) << "more than one line: " << r.outcome;
}

TEST(ReadBounds, ASymbolicLinkToADeviceIsRefusedUnread) {
  const fs::path link = test::temp_dir() / "zero.off";
  fs::create_symlink("/dev/zero", link);
  expect_refused_at_once(link, {}, {"not a regular file (a character device)"});
  // Even with a byte bound far above what the device would give in the time allowed.
  ReadLimits unbounded;
  unbounded.max_bytes = ~std::uint64_t{0};
  expect_refused_at_once(link, unbounded, {"not a regular file"});
}

TEST(ReadBounds, AFifoIsRefusedWithoutBlocking) {
  for (const char* name : {"pipe.off", "pipe.obj", "pipe.ply", "pipe.stl"}) {
    const fs::path fifo = test::temp_dir() / name;
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    expect_refused_at_once(fifo, {}, {"not a regular file (a FIFO)"});
  }
}

TEST(ReadBounds, ADirectoryIsRefusedByName) {
  const fs::path dir = test::temp_dir() / "folder.off";
  fs::create_directories(dir);
  expect_refused_at_once(dir, {}, {"is a directory"});
}

TEST(ReadBounds, TheDefaultByteBoundFollowsTheFaceLimit) {
  ReadLimits limits;
  EXPECT_EQ(limits.max_bytes, 0u);
  EXPECT_EQ(limits.byte_limit(),
            static_cast<std::uint64_t>(ReadLimits::kDefaultMaxFaces) * ReadLimits::kBytesPerFace);
  limits.max_faces = 10;
  EXPECT_EQ(limits.byte_limit(), 10 * ReadLimits::kBytesPerFace);
  limits.max_faces = ~0ULL >> 1;  // the product saturates instead of wrapping
  EXPECT_EQ(limits.byte_limit(), ~std::uint64_t{0});
  limits.max_bytes = 1000;
  EXPECT_EQ(limits.byte_limit(), 1000u);
}

const std::string tetra_off =
    "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(ReadBounds, AFileAboveTheByteBoundIsRefusedWithItsSizeAndTheBound) {
  const fs::path path = test::write_temp_file("tetra.off", tetra_off);
  const auto size = std::to_string(tetra_off.size());
  ReadLimits limits;
  limits.max_bytes = tetra_off.size();
  EXPECT_EQ(read_polygon_soup(path, limits).polygons.size(), 4u);  // at the bound: read
  limits.max_bytes = tetra_off.size() - 1;
  expect_refused_at_once(path, limits,
                         {"the file is " + size + " bytes (" + size + " bytes)",
                          "more than the " + std::to_string(tetra_off.size() - 1) + " bytes (" +
                              std::to_string(tetra_off.size() - 1) + " bytes) allowed"});
  // Derived from the face limit: 2 faces may take 1024 bytes, which 1025 exceed.
  const fs::path padded = test::write_temp_file(
      "padded.off", tetra_off + "#" + std::string(1024 - tetra_off.size(), 'x'));
  ReadLimits faces;
  faces.max_faces = 2;
  faces.limit_option = "--max-faces";
  expect_refused_at_once(padded, faces,
                         {"the file is 1.0 KiB (1025 bytes)",
                          "more than the 1.0 KiB a mesh of at most 2 faces can take",
                          "(512 bytes a face) (raise it with --max-faces)"});
}

TEST(ReadBounds, AHugeSparseFileIsRefusedBeforeAByteOfItIsRead) {
  // 60 GiB of holes: read whole (as it was), it would exhaust memory long before the timeout.
  const fs::path path = test::write_temp_file("huge.off", tetra_off);
  fs::resize_file(path, std::uintmax_t{60} << 30);
  expect_refused_at_once(path, {},
                         {"the file is 60 GiB (64424509440 bytes)",
                          "more than the 48 GiB a mesh of at most 100000000 faces can take "
                          "(512 bytes a face)"});
}

// ---- Progress and cancellation, in every format.

template <class T>
void append(std::string& bytes, T value, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  bytes.append(raw, sizeof(T));
}

/// A torus of 320,000 vertices and 640,000 triangles: 12 MB as binary PLY (its smallest
/// file), more than one chunk in every format.
const Mesh& big_torus() {
  static const Mesh mesh = procedural::torus(2.0, 0.8, 800, 400);
  return mesh;
}

std::string obj_text(const Mesh& m) {
  std::string s;
  for (int i = 0; i < m.n_vertices(); ++i)
    s += "v " + std::to_string(m.V()(i, 0)) + " " + std::to_string(m.V()(i, 1)) + " " +
         std::to_string(m.V()(i, 2)) + "\n";
  for (int f = 0; f < m.n_faces(); ++f)
    s += "f " + std::to_string(m.F()(f, 0) + 1) + " " + std::to_string(m.F()(f, 1) + 1) + " " +
         std::to_string(m.F()(f, 2) + 1) + "\n";
  return s;
}

std::string ply_text(const Mesh& m, bool binary) {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\nelement vertex " + std::to_string(m.n_vertices()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.n_faces()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < m.n_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) {
      if (binary)
        append(s, static_cast<float>(m.V()(i, c)));
      else
        s += std::to_string(m.V()(i, c)) + (c < 2 ? " " : "\n");
    }
  }
  for (int f = 0; f < m.n_faces(); ++f) {
    if (binary) {
      append(s, static_cast<std::uint8_t>(3));
      for (int c = 0; c < 3; ++c) append(s, static_cast<std::int32_t>(m.F()(f, c)));
    } else {
      s += "3 " + std::to_string(m.F()(f, 0)) + " " + std::to_string(m.F()(f, 1)) + " " +
           std::to_string(m.F()(f, 2)) + "\n";
    }
  }
  return s;
}

std::string binary_off_text(const Mesh& m) {
  std::string s = "OFF BINARY\n";  // Geomview's big-endian layout
  append(s, static_cast<std::int32_t>(m.n_vertices()), true);
  append(s, static_cast<std::int32_t>(m.n_faces()), true);
  append(s, std::int32_t{0}, true);
  for (int i = 0; i < m.n_vertices(); ++i)
    for (int c = 0; c < 3; ++c) append(s, static_cast<float>(m.V()(i, c)), true);
  for (int f = 0; f < m.n_faces(); ++f) {
    append(s, std::int32_t{3}, true);
    for (int c = 0; c < 3; ++c) append(s, static_cast<std::int32_t>(m.F()(f, c)), true);
    append(s, std::int32_t{0}, true);
  }
  return s;
}

/// The first 200,000 triangles (30 MB; all of them would be 100 MB).
std::string ascii_stl_text(const Mesh& m) {
  std::string s = "solid torus\n";
  for (int f = 0; f < std::min(m.n_faces(), 200'000); ++f) {
    s += "facet normal 0 0 1\nouter loop\n";
    for (int c = 0; c < 3; ++c) {
      const int v = m.F()(f, c);
      s += "vertex " + std::to_string(m.V()(v, 0)) + " " + std::to_string(m.V()(v, 1)) + " " +
           std::to_string(m.V()(v, 2)) + "\n";
    }
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid torus\n";
}

/// The big torus in every format, written once for the suite.
const std::vector<fs::path>& big_files() {
  static const std::vector<fs::path> files = [] {
    const Mesh& m = big_torus();
    const fs::path dir = test::temp_dir();  // the first test's folder, kept until exit
    auto write = [&](const std::string& name, const std::string& bytes) {
      std::ofstream(dir / name, std::ios::binary) << bytes;
      return dir / name;
    };
    return std::vector<fs::path>{
        test::write_temp_mesh("big.off", m),         write("big.obj", obj_text(m)),
        write("big_binary.ply", ply_text(m, true)),  write("big_ascii.ply", ply_text(m, false)),
        write("big_binary.off", binary_off_text(m)), write("big.stl", ascii_stl_text(m))};
  }();
  return files;
}

TEST(ReadBounds, TheTestFilesSpanSeveralChunks) {
  for (const fs::path& path : big_files())
    EXPECT_GT(fs::file_size(path), ReadLimits::kChunkBytes) << path;
}

TEST(ReadBounds, CancellingWhileTheBytesComeInStopsTheRead) {
  for (const fs::path& path : big_files()) {
    std::vector<double> calls;
    ReadLimits limits;
    limits.progress = [&calls](double f) {
      calls.push_back(f);
      return calls.size() < 2;  // cancel at the second chunk
    };
    EXPECT_THROW(read_polygon_soup(path, limits), Cancelled) << path;
    ASSERT_EQ(calls.size(), 2u) << path;
    const auto size = fs::file_size(path);
    for (std::uintmax_t k = 0; k < 2; ++k) {  // after each chunk: the fraction of bytes read
      const auto read = std::min<std::uintmax_t>(ReadLimits::kChunkBytes * (k + 1), size);
      EXPECT_DOUBLE_EQ(calls[k], ReadLimits::kReadFraction * static_cast<double>(read) /
                                     static_cast<double>(size))
          << path;
    }
  }
}

TEST(ReadBounds, CancellingWhileParsingStopsTheParser) {
  for (const fs::path& path : big_files()) {
    std::vector<double> calls;
    ReadLimits limits;
    const double stop = ReadLimits::kReadFraction + 0.25;  // a third into the parse
    limits.progress = [&](double f) {
      calls.push_back(f);
      return f < stop;
    };
    EXPECT_THROW(read_polygon_soup(path, limits), Cancelled) << path;
    ASSERT_FALSE(calls.empty()) << path;
    EXPECT_GE(calls.back(), stop) << path;
    EXPECT_LT(calls.back(), stop + 0.1) << path << ": polled too rarely";
  }
}

TEST(ReadBounds, ProgressRisesToOneAndChangesNothing) {
  for (const fs::path& path : big_files()) {
    if (path.extension() == ".stl") continue;  // OpenMesh reads it again, unpolled: slow
    std::vector<double> calls;
    ReadLimits limits;
    limits.progress = [&calls](double f) {
      calls.push_back(f);
      return true;
    };
    const PolygonSoup polled = read_polygon_soup(path, limits);
    const PolygonSoup plain = read_polygon_soup(path);
    EXPECT_EQ(polled.points, plain.points) << path;
    EXPECT_EQ(polled.polygons, plain.polygons) << path;
    EXPECT_EQ(plain.polygons.size(), static_cast<size_t>(big_torus().n_faces())) << path;
    ASSERT_GE(calls.size(), 10u) << path << ": reading and parsing polled too rarely";
    for (size_t k = 1; k < calls.size(); ++k)
      ASSERT_LE(calls[k - 1], calls[k]) << path << ": call " << k;
    EXPECT_GE(calls.front(), 0.0) << path;
    EXPECT_EQ(calls.back(), 1.0) << path;
    int parsing = 0;
    for (const double f : calls) parsing += f > ReadLimits::kReadFraction && f < 1.0;
    EXPECT_GE(parsing, 5) << path << ": the parser polled too rarely";
  }
}

}  // namespace
}  // namespace gics
