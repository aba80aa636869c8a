// SPDX-License-Identifier: MIT
// All-or-nothing writes: regular files replaced in one step, links followed, special files
// written through, groups rolled back, and the temporaries of killed writers cleaned.
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include "test_paths.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace gics {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Everything in the folder but `keep`: leftovers of a write.
int other_files(const fs::path& folder, const std::string& keep = "") {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename() != keep) ++n;
  return n;
}

/// A file as a killed writer leaves its temporary: half written, nobody holding its lock, last
/// written `age` ago.
fs::path leftover(const fs::path& folder, const std::string& name,
                  std::chrono::seconds age = std::chrono::hours(1)) {
  const fs::path path = folder / name;
  std::ofstream(path) << "half";
  fs::last_write_time(path, fs::file_time_type::clock::now() - age);
  return path;
}

TEST(AtomicFile, FailedWriteKeepsTheOldFileAndNoTemporary) {
  const auto path = test::write_temp_file("kept.csv", "old\n");
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "half";
                                       throw IoError("disk full");
                                     }),
               IoError);
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_EQ(other_files(path.parent_path(), "kept.csv"), 0);
}

TEST(AtomicFile, ReplacesAnExistingFile) {
  const auto path = test::write_temp_file("new.csv", "old\n");
  write_file_atomically(path, [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(slurp(path), "new\n");
  EXPECT_EQ(other_files(path.parent_path(), "new.csv"), 0);
}

TEST(AtomicFile, RenameOntoAFolderFails) {
  const auto dir = test::temp_dir();
  fs::create_directories(dir / "taken" / "inside");
  EXPECT_THROW(write_file_atomically(dir / "taken", [](std::ostream& out) { out << "x"; }),
               IoError);
  EXPECT_TRUE(fs::is_directory(dir / "taken" / "inside"));
  EXPECT_EQ(other_files(dir, "taken"), 0);
}

TEST(AtomicFile, ALinkHasItsTargetReplacedAndStays) {
  const auto dir = test::temp_dir();
  fs::create_directories(dir / "real");
  std::ofstream(dir / "real" / "data.csv") << "old\n";
  fs::create_symlink("real/data.csv", dir / "link.csv");
  write_file_atomically(dir / "link.csv", [](std::ostream& out) { out << "new\n"; });
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.csv")));
  EXPECT_EQ(slurp(dir / "real" / "data.csv"), "new\n");
  EXPECT_EQ(other_files(dir / "real", "data.csv"), 0);  // the temporary was beside the target
  // A dangling link gets its target created.
  fs::create_symlink("real/later.csv", dir / "dangling.csv");
  write_file_atomically(dir / "dangling.csv", [](std::ostream& out) { out << "made\n"; });
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "dangling.csv")));
  EXPECT_EQ(slurp(dir / "real" / "later.csv"), "made\n");
}

TEST(AtomicFile, AFifoIsWrittenThroughNotReplaced) {
  const auto fifo = test::temp_dir() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opened read-write, our end never blocks and the writer finds a reader.
  const int reader = ::open(fifo.c_str(), O_RDWR | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  write_file_atomically(fifo, [](std::ostream& out) { out << "through\n"; });
  char buffer[64] = {};
  const ssize_t got = ::read(reader, buffer, sizeof buffer);
  ::close(reader);
  EXPECT_EQ(std::string(buffer, got > 0 ? static_cast<std::size_t>(got) : 0), "through\n");
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
  EXPECT_EQ(other_files(fifo.parent_path(), "pipe"), 0);
}

TEST(AtomicFile, ADeviceIsWrittenThroughAndItsErrorsReported) {
  // Copies of /dev/null and /dev/full in the test folder, so that a regression replaces those.
  const auto null = test::temp_dir() / "null", full = test::temp_dir() / "full";
  if (::mknod(null.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0 ||
      ::mknod(full.c_str(), S_IFCHR | 0666, ::makedev(1, 7)) != 0 || !std::ofstream(full))
    GTEST_SKIP() << "cannot make device nodes here (not root, or a container's policy)";
  write_file_atomically(null, [](std::ostream& out) { out << "gone\n"; });
  EXPECT_EQ(fs::status(null).type(), fs::file_type::character);
  try {
    write_file_atomically(full, [](std::ostream& out) { out << std::string(1 << 16, 'x'); });
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(full.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(fs::status(full).type(), fs::file_type::character);
  EXPECT_EQ(other_files(null.parent_path()), 2);
}

TEST(AtomicFiles, APairAppearsTogether) {
  const auto dir = test::temp_dir();
  write_files_atomically({{dir / "d.npy", [](std::ostream& out) { out << "matrix"; }},
                          {dir / "d.json", [](std::ostream& out) { out << "sidecar"; }}});
  EXPECT_EQ(slurp(dir / "d.npy"), "matrix");
  EXPECT_EQ(slurp(dir / "d.json"), "sidecar");
  EXPECT_EQ(other_files(dir), 2);
}

TEST(AtomicFiles, ASecondFileThatCannotBeWrittenLeavesNeither) {
  const auto dir = test::temp_dir();
  fs::create_directories(dir / "d.json" / "inside");
  EXPECT_THROW(
      write_files_atomically({{dir / "d.npy", [](std::ostream& out) { out << "matrix"; }},
                              {dir / "d.json", [](std::ostream& out) { out << "sidecar"; }}}),
      IoError);
  EXPECT_FALSE(fs::exists(dir / "d.npy"));
  EXPECT_EQ(other_files(dir, "d.json"), 0);
}

TEST(AtomicFiles, AFailedSecondRenameRollsTheFirstBack) {
  const auto dir = test::temp_dir();
  std::ofstream(dir / "d.npy") << "old matrix";
  std::ofstream(dir / "e.npy") << "old e";
  // The second target turns into a folder while the files are written: its rename fails
  // after the first one succeeded.
  EXPECT_THROW(
      write_files_atomically({{dir / "d.npy", [](std::ostream& out) { out << "new matrix"; }},
                              {dir / "e.npy", [](std::ostream& out) { out << "new e"; }},
                              {dir / "d.json",
                               [&](std::ostream& out) {
                                 fs::create_directories(dir / "d.json" / "inside");
                                 out << "sidecar";
                               }}}),
      IoError);
  EXPECT_EQ(slurp(dir / "d.npy"), "old matrix");
  EXPECT_EQ(slurp(dir / "e.npy"), "old e");
  EXPECT_EQ(other_files(dir), 3);  // d.npy, e.npy and the folder: no temporary, no backup
  // Without earlier files, the rolled-back ones are removed.
  fs::remove(dir / "d.npy");
  EXPECT_THROW(
      write_files_atomically({{dir / "d.npy", [](std::ostream& out) { out << "new matrix"; }},
                              {dir / "d.json", [](std::ostream& out) { out << "sidecar"; }}}),
      IoError);
  EXPECT_FALSE(fs::exists(dir / "d.npy"));
}

TEST(StaleTemporaries, ThoseOfKilledWritersAreRemovedOthersKept) {
  const auto dir = test::temp_dir();
  const fs::path stale = leftover(dir, ".d.npy.tmp-0badf00d");
  const fs::path held = leftover(dir, ".d.json.tmp-deadbeef");
  const fs::path entry = leftover(dir, "d.npy");
  const fs::path lookalike = leftover(dir, ".d.npy.tmp-notahex!");
  // A temporary written in the last 10 s is spared: it may be in its first moment, not locked.
  const fs::path fresh = leftover(dir, ".e.npy.tmp-00c0ffee", std::chrono::seconds(0));
  const int fd = ::open(held.c_str(), O_RDONLY);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // a live writer's lock
  EXPECT_EQ(remove_stale_temporaries(dir), 1);
  EXPECT_TRUE(fs::exists(fresh));
  EXPECT_EQ(remove_stale_temporaries(dir, std::chrono::seconds(0)), 1);
  EXPECT_FALSE(fs::exists(fresh));
  ::close(fd);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(held));
  EXPECT_TRUE(fs::exists(entry));
  EXPECT_TRUE(fs::exists(lookalike));
  EXPECT_EQ(remove_stale_temporaries(dir / "missing"), 0);
}

TEST(StaleTemporaries, AWriteInProgressHoldsItsTemporary) {
  const auto dir = test::temp_dir();
  int removed = -1;
  write_file_atomically(dir / "busy.npy", [&](std::ostream& out) {
    removed = remove_stale_temporaries(dir, std::chrono::seconds(0));
    out << "done";
  });
  EXPECT_EQ(removed, 0);
  EXPECT_EQ(slurp(dir / "busy.npy"), "done");
}

}  // namespace
}  // namespace gics
