// SPDX-License-Identifier: MIT
#include "fuzz_reader.h"

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/mesh/mesh_io.h"
#include "gics/core/support/error.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace gics::fuzz {
namespace {

std::filesystem::path scratch_folder() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

/// The file this process's inputs are written to (readers take paths; OpenMesh's STL reader
/// opens the file itself), removed when the process exits normally.
class ScratchFile {
 public:
  explicit ScratchFile(std::string_view extension)
      : path_(scratch_folder() /
              ("gics-fuzz-" + std::to_string(::getpid()) + std::string(extension))) {}
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  const std::filesystem::path& write(std::string_view prefix, const std::uint8_t* data,
                                     std::size_t size) {
    std::FILE* file = std::fopen(path_.c_str(), "wb");
    if (file == nullptr) {
      std::perror(path_.c_str());
      std::abort();  // not a finding in the reader, but nothing can be fuzzed without it
    }
    const bool ok = std::fwrite(prefix.data(), 1, prefix.size(), file) == prefix.size() &&
                    (size == 0 || std::fwrite(data, 1, size, file) == size);
    if (std::fclose(file) != 0 || !ok) {
      std::perror(path_.c_str());
      std::abort();
    }
    return path_;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

int read_and_build(std::string_view extension, const std::uint8_t* data, std::size_t size,
                   std::string_view prefix) {
  static ScratchFile file(extension);
  const std::filesystem::path& path = file.write(prefix, data, size);
  PolygonSoup soup;
  try {
    soup = read_polygon_soup(path);
  } catch (const Error&) {
    return 0;  // refused: the expected outcome for most inputs
  }
  for (const bool repair : {false, true}) {  // `gics info` and `gics info --repair`
    BuildOptions options;
    options.repair = repair;
    try {
      (void)build_mesh(soup, options, path.string());
    } catch (const Error&) {
    }
  }
  return 0;
}

}  // namespace gics::fuzz
