// SPDX-License-Identifier: MIT
// The regression corpus of hostile files (tests/data/hostile/, issue #20): every input that
// ever crashed, hung or exhausted memory in a reader. Each goes through read_polygon_soup() and
// build_mesh() in a forked child, which must refuse it with one gics::Error line (or accept it,
// where tests/data/hostile/expected.tsv says it is valid) in under 1 s of wall time, with a
// heap peak under 256 MiB and nothing written to stderr (OpenMesh's log included).
// Heap use is measured by the replacement operator new/delete below (malloc_usable_size, so
// it works under ASan too); it also refuses any allocation past 1 GiB so that a file declaring
// billions of faces fails the test instead of exhausting the machine.
#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>
#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <new>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

namespace {

// ---- Heap accounting: every operator new and delete of this executable (and of the shared
// libraries it loads, OpenMesh's included) goes through these counters.
std::atomic<long long> heap_current{0};
std::atomic<long long> heap_peak{0};
std::atomic<long long> heap_budget{0};  // 0: unlimited

void* counted_alloc(std::size_t size, std::size_t alignment) {
  const long long budget = heap_budget.load(std::memory_order_relaxed);
  if (budget > 0 &&
      heap_current.load(std::memory_order_relaxed) + static_cast<long long>(size) > budget)
    return nullptr;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size == 0 ? 1 : size);
  } else if (posix_memalign(&p, alignment, size == 0 ? alignment : size) != 0) {
    p = nullptr;
  }
  if (p == nullptr) return nullptr;
  const auto bytes = static_cast<long long>(malloc_usable_size(p));
  const long long now = heap_current.fetch_add(bytes, std::memory_order_relaxed) + bytes;
  long long peak = heap_peak.load(std::memory_order_relaxed);
  while (now > peak && !heap_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
  }
  return p;
}

void counted_free(void* p) noexcept {
  if (p == nullptr) return;
  heap_current.fetch_sub(static_cast<long long>(malloc_usable_size(p)), std::memory_order_relaxed);
  std::free(p);
}

void* counted_new(std::size_t size, std::size_t alignment) {
  void* p = counted_alloc(size, alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t n) {
  return counted_new(n, 0);
}
void* operator new[](std::size_t n) {
  return counted_new(n, 0);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return counted_alloc(n, 0);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return counted_alloc(n, 0);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_new(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_new(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept {
  counted_free(p);
}
void operator delete[](void* p) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_free(p);
}

namespace gics {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxSeconds = 1.0;
constexpr long long kMaxHeapBytes = 256LL << 20;
constexpr long long kHeapBudget = 1LL << 30;  // allocations past it fail (std::bad_alloc)
constexpr int kKillAfterSeconds = 10;         // a child still running then is killed
// The corpus holds at least the issue's own cases; a smaller count means files went missing.
constexpr std::size_t kMinCorpusFiles = 20;

const fs::path& hostile_dir() {
  static const fs::path dir = GICS_HOSTILE_DATA;
  return dir;
}

enum class Expect { refuse, accept, either };

/// tests/data/hostile/expected.tsv: `path<TAB>refuse|accept|either<TAB>what it is`; files it
/// does not list (fuzz artifacts) may be refused or accepted.
std::map<std::string, Expect> read_expectations() {
  std::map<std::string, Expect> expected;
  std::ifstream in(hostile_dir() / "expected.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string path;
    std::string what;
    std::getline(fields, path, '\t');
    std::getline(fields, what, '\t');
    expected[path] = what == "accept"   ? Expect::accept
                     : what == "refuse" ? Expect::refuse
                                        : Expect::either;
  }
  return expected;
}

/// The corpus's mesh files, relative to tests/data/hostile/, sorted.
std::vector<std::string> corpus_files() {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(hostile_dir(), ec), end; !ec && it != end;
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    std::string ext = it->path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".off" || ext == ".obj" || ext == ".ply" || ext == ".stl")
      files.push_back(fs::relative(it->path(), hostile_dir()).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// What the child reports through its pipe.
struct Outcome {
  enum Kind : int { accepted, refused, other_exception } kind = other_exception;
  double seconds = 0.0;
  long long heap_peak_bytes = 0;
  char message[1024] = {};
};

Outcome load_here(const fs::path& path) {
  Outcome outcome;
  heap_peak.store(heap_current.load());
  const long long baseline = heap_current.load();
  heap_budget.store(baseline + kHeapBudget);
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    BuiltMesh built = build_mesh(read_polygon_soup(path), {}, path.string());
    outcome.kind = Outcome::accepted;
    message = std::to_string(built.mesh.n_vertices()) + " vertices, " +
              std::to_string(built.mesh.n_faces()) + " faces";
  } catch (const Error& e) {
    outcome.kind = Outcome::refused;
    message = e.what();
  } catch (const std::exception& e) {
    outcome.kind = Outcome::other_exception;
    message = std::string("not a gics::Error: ") + typeid(e).name() + ": " + e.what();
  } catch (...) {
    outcome.kind = Outcome::other_exception;
    message = "not a std::exception";
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  heap_budget.store(0);
  outcome.heap_peak_bytes = heap_peak.load() - baseline;
  std::strncpy(outcome.message, message.c_str(), sizeof outcome.message - 1);
  return outcome;
}

struct ChildResult {
  bool reported = false;  // the child wrote its Outcome
  bool killed = false;    // still running after kKillAfterSeconds
  int status = 0;         // waitpid status
  Outcome outcome;
  std::string stderr_text;  // what the child wrote to stderr (OpenMesh's log, a sanitizer report)
};

std::string read_all(std::FILE* file) {
  std::string text;
  std::rewind(file);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0 && text.size() < (64u << 10))
    text.append(buffer, n);
  return text;
}

/// Loads `path` in a forked child, so that a crash, a hang or a runaway allocation fails this
/// file's test and nothing else.
ChildResult load_in_child(const fs::path& path) {
  ChildResult result;
  std::FILE* err = std::tmpfile();
  int fds[2];
  if (err == nullptr || ::pipe(fds) != 0) {
    ADD_FAILURE() << "no temporary file or pipe";
    return result;
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(::fileno(err), STDERR_FILENO);
    const Outcome outcome = load_here(path);
    std::fflush(stderr);
    const ssize_t written = ::write(fds[1], &outcome, sizeof outcome);
    ::_exit(written == static_cast<ssize_t>(sizeof outcome) ? 0 : 1);
  }
  ::close(fds[1]);
  pollfd p{fds[0], POLLIN, 0};
  if (::poll(&p, 1, kKillAfterSeconds * 1000) == 0) {
    ::kill(pid, SIGKILL);
    result.killed = true;
  }
  if (!result.killed) {
    std::size_t got = 0;
    auto* bytes = reinterpret_cast<char*>(&result.outcome);
    ssize_t n = 0;
    while (got < sizeof(Outcome) && (n = ::read(fds[0], bytes + got, sizeof(Outcome) - got)) > 0)
      got += static_cast<std::size_t>(n);
    result.reported = got == sizeof(Outcome);
  }
  ::close(fds[0]);
  ::waitpid(pid, &result.status, 0);
  result.stderr_text = read_all(err);
  std::fclose(err);
  return result;
}

/// The first lines of a child's stderr, for a failure message.
std::string head(const std::string& text, int max_lines = 8) {
  std::size_t end = 0;
  for (int i = 0; i < max_lines && end < text.size(); ++i) {
    const std::size_t next = text.find('\n', end);
    end = next == std::string::npos ? text.size() : next + 1;
  }
  end = std::min<std::size_t>(end, 2000);
  if (end >= text.size()) return text;
  return text.substr(0, end) + "... (" + std::to_string(text.size()) + " bytes in all)\n";
}

std::string test_name(const std::string& file) {
  std::string name;
  for (const char c : file) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name;
}

class HostileFileTest : public ::testing::TestWithParam<std::string> {};

TEST_P(HostileFileTest, RefusedOrAcceptedQuicklyAndWithinMemory) {
  const std::string& file = GetParam();
  static const std::map<std::string, Expect> expectations = read_expectations();
  const auto it = expectations.find(file);
  const Expect expect = it == expectations.end() ? Expect::either : it->second;

  const ChildResult r = load_in_child(hostile_dir() / file);
  const std::string err = head(r.stderr_text);
  ASSERT_FALSE(r.killed) << file << ": still running after " << kKillAfterSeconds << " s\n" << err;
  ASSERT_TRUE(r.reported) << file << ": the child died ("
                          << (WIFSIGNALED(r.status)
                                  ? strsignal(WTERMSIG(r.status))
                                  : "exit " + std::to_string(WEXITSTATUS(r.status)))
                          << ")\n"
                          << err;
  const Outcome& o = r.outcome;
  const std::string message = o.message;
  EXPECT_NE(o.kind, Outcome::other_exception) << file << ": " << message;
  if (expect == Expect::refuse && o.kind != Outcome::other_exception) {
    EXPECT_EQ(o.kind, Outcome::refused)
        << file << ": accepted (" << message << "), but it is invalid";
  }
  if (expect == Expect::accept && o.kind != Outcome::other_exception) {
    EXPECT_EQ(o.kind, Outcome::accepted) << file << ": refused, but it is valid: " << message;
  }
  EXPECT_LT(o.seconds, kMaxSeconds) << file << ": " << message;
  EXPECT_LT(o.heap_peak_bytes, kMaxHeapBytes)
      << file << ": heap peak " << (o.heap_peak_bytes >> 20) << " MiB: " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << file << ": a message of several lines:\n"
                                                   << message;
  EXPECT_TRUE(r.stderr_text.empty()) << file << ": wrote to stderr:\n" << err;
}

INSTANTIATE_TEST_SUITE_P(Corpus, HostileFileTest, ::testing::ValuesIn(corpus_files()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return test_name(param.param);
                         });
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(HostileFileTest);

TEST(HostileCorpus, EveryListedFileExistsAndTheCorpusIsComplete) {
  const std::vector<std::string> files = corpus_files();
  EXPECT_GE(files.size(), kMinCorpusFiles) << "files missing from " << hostile_dir();
  for (const auto& [file, expect] : read_expectations())
    EXPECT_TRUE(std::binary_search(files.begin(), files.end(), file))
        << "expected.tsv lists " << file << ", which is not in " << hostile_dir();
}

// The measurement itself: the counters see a large allocation and the budget refuses one past
// it, so a peak under the limit above means something.
void* volatile escaped = nullptr;  // keeps the allocations below from being elided

TEST(HostileCorpus, HeapAccountingSeesAllocations) {
  const long long before = heap_current.load();
  heap_peak.store(before);
  {
    std::vector<char> block(64 << 20);
    escaped = block.data();
    EXPECT_GE(heap_current.load() - before, 64LL << 20);
  }
  EXPECT_GE(heap_peak.load() - before, 64LL << 20);
  EXPECT_LT(heap_current.load() - before, 1LL << 20);
  heap_budget.store(before + (16LL << 20));
  EXPECT_THROW(
      {
        std::vector<char> block(32 << 20);
        escaped = block.data();
      },
      std::bad_alloc);
  heap_budget.store(0);
}

}  // namespace
}  // namespace gics
