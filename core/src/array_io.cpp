// SPDX-License-Identifier: MIT
#include "gics/core/array_io.h"

#include "gics/core/atomic_file.h"
#include "gics/core/error.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace gics {
namespace {

constexpr std::size_t kNpyAlign = 64;           // numpy's ARRAY_ALIGN
constexpr std::size_t kGrowthAxisMaxDigits = 21;  // numpy's GROWTH_AXIS_MAX_DIGITS

/// The little-endian bytes of a double.
void put_double(std::string& bytes, double value) {
  auto bits = std::bit_cast<std::uint64_t>(value);
  for (int i = 0; i < 8; ++i) {
    bytes.push_back(static_cast<char>(bits & 0xffu));
    bits >>= 8;
  }
}

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

void write_npy(std::ostream& out, const Eigen::VectorXd& values) {
  const std::string count = std::to_string(values.size());
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + count + ",), }";
  header.append(kGrowthAxisMaxDigits - std::min(kGrowthAxisMaxDigits, count.size()), ' ');
  // magic (6) + version (2) + header length (2) + header + newline, a multiple of 64.
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((kNpyAlign - unpadded % kNpyAlign) % kNpyAlign, ' ');
  header.push_back('\n');
  const auto length = static_cast<std::uint16_t>(header.size());
  std::string bytes = "\x93NUMPY";
  bytes.push_back('\x01');
  bytes.push_back('\x00');
  bytes.push_back(static_cast<char>(length & 0xffu));
  bytes.push_back(static_cast<char>(length >> 8));
  bytes += header;
  bytes.reserve(bytes.size() + 8 * static_cast<std::size_t>(values.size()));
  for (const double v : values) put_double(bytes, v);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw IoError("write error while writing .npy data");
}

std::string format_value(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  GICS_CHECK(ec == std::errc(), "to_chars failed on a finite double");
  return std::string(buf, end);
}

void write_csv(std::ostream& out, const Eigen::VectorXd& values) {
  std::string text;
  text.reserve(static_cast<std::size_t>(values.size()) * 20);
  for (const double v : values) {
    text += format_value(v);
    text.push_back('\n');
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) throw IoError("write error while writing .csv data");
}

void write_vector(const std::filesystem::path& path, const Eigen::VectorXd& values) {
  const std::string ext = lower_extension(path);
  if (ext != ".npy" && ext != ".csv")
    throw InvalidArgument(path.string() + ": unknown output format " +
                          (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                          " (expected .npy or .csv)");
  write_file_atomically(path, [&](std::ostream& out) {
    if (ext == ".npy")
      write_npy(out, values);
    else
      write_csv(out, values);
  });
}

}  // namespace gics
