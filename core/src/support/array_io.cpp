// SPDX-License-Identifier: MIT
#include "gics/core/support/array_io.h"

#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "support/checked_count.h"
#include "support/regular_file.h"
#include "support/text_lines.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace gics {
namespace {

constexpr std::size_t kNpyAlign = 64;             // numpy's ARRAY_ALIGN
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
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

/// The .npy 1.0 preamble (magic, version, header length, dict padded to 64 bytes).
std::string npy_preamble(const char* descr, const std::string& shape) {
  std::string header = "{'descr': '";  // appended piecewise: GCC 12 warns falsely on chains of +
  header += descr;
  header += "', 'fortran_order': False, 'shape': (";
  header += shape;
  header += "), }";
  header.append(kGrowthAxisMaxDigits - std::min(kGrowthAxisMaxDigits, shape.size()), ' ');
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
  return bytes;
}

/// The value of `key` in a .npy header dict, up to the next top-level comma or brace.
std::string_view dict_value(std::string_view dict, std::string_view key) {
  std::string quoted = "'";
  quoted += key;
  quoted += '\'';
  const size_t at = dict.find(quoted);
  if (at == std::string_view::npos) return {};
  size_t start = dict.find(':', at + quoted.size());
  if (start == std::string_view::npos) return {};
  ++start;
  while (start < dict.size() && dict[start] == ' ') ++start;
  size_t end = start;
  int depth = 0;
  for (; end < dict.size(); ++end) {
    const char c = dict[end];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
  }
  return dict.substr(start, end - start);
}

}  // namespace

void write_npy(std::ostream& out, const Eigen::VectorXd& values) {
  std::string bytes = npy_preamble("<f8", std::to_string(values.size()) + ",");
  bytes.reserve(bytes.size() + 8 * static_cast<std::size_t>(values.size()));
  for (const double v : values) put_double(bytes, v);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw IoError("write error while writing .npy data");
}

void write_npy_matrix(std::ostream& out, const MatrixXfRowMajor& values) {
  static_assert(std::endian::native == std::endian::little,
                "descriptor files are written little-endian");
  const std::string bytes =
      npy_preamble("<f4", std::to_string(values.rows()) + ", " + std::to_string(values.cols()));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(sizeof(float) * values.size()));
  if (!out) throw IoError("write error while writing .npy data");
}

namespace {

// A parsed .npy file: its header fields and where the data starts.
struct NpyFile {
  std::string bytes;
  std::string descr, fortran_order, shape;
  size_t data = 0;
};

NpyFile read_npy_file(const std::filesystem::path& path) {
  NpyFile f;
  f.bytes = detail::read_file(path.string());  // a device or FIFO is refused, never read
  const std::string& bytes = f.bytes;
  const std::string name = path.string();
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    throw FormatError(name + ": not a .npy file");
  const auto major = static_cast<unsigned char>(bytes[6]);
  size_t header_length = 0, offset = 0;
  if (major == 1) {
    header_length = static_cast<unsigned char>(bytes[8]) |
                    (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    offset = 10;
  } else if (major == 2 && bytes.size() >= 12) {
    for (int k = 0; k < 4; ++k)
      header_length |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    offset = 12;
  } else {
    throw FormatError(name + ": unsupported .npy version " + std::to_string(major));
  }
  if (bytes.size() < offset + header_length) throw FormatError(name + ": truncated .npy header");
  const std::string_view dict(bytes.data() + offset, header_length);
  f.descr = std::string(dict_value(dict, "descr"));
  f.fortran_order = std::string(dict_value(dict, "fortran_order"));
  f.shape = std::string(dict_value(dict, "shape"));
  f.data = offset + header_length;
  return f;
}

/// Checks that the data after the header holds exactly rows × cols items of `item` bytes, the
/// product overflow-checked, before anything is allocated for them.
void check_data_size(const NpyFile& f, const std::string& name, long long rows, long long cols,
                     long long item) {
  const auto have = static_cast<long long>(f.bytes.size() - f.data);
  const long long needed = detail::checked_multiply(detail::checked_multiply(rows, cols), item);
  if (needed == detail::kCountOverflow)
    throw FormatError(name + ": shape " + f.shape + " overflows: more data than any file holds (" +
                      "the file has " + std::to_string(have) + " data bytes)");
  if (have != needed)
    throw FormatError(name + ": truncated: shape " + f.shape + " needs " + std::to_string(needed) +
                      " data bytes, the file has " + std::to_string(have));
}

}  // namespace

MatrixXfRowMajor read_npy_f4_matrix(const std::filesystem::path& path) {
  const NpyFile f = read_npy_file(path);
  const std::string name = path.string();
  if (f.descr != "'<f4'") throw FormatError(name + ": expected float32 data ('<f4')");
  if (f.fortran_order != "False") throw FormatError(name + ": expected C order");
  long long rows = -1, cols = -1;
  if (std::sscanf(f.shape.c_str(), "(%lld, %lld)", &rows, &cols) != 2 || rows < 0 || cols < 0)
    throw FormatError(name + ": expected a 2-D array, shape is " + f.shape);
  check_data_size(f, name, rows, cols, sizeof(float));
  MatrixXfRowMajor values(rows, cols);
  if (values.size() > 0)  // an empty matrix has no data pointer to copy to
    std::memcpy(values.data(), f.bytes.data() + f.data, f.bytes.size() - f.data);
  return values;
}

Eigen::VectorXd read_npy_vector(const std::filesystem::path& path) {
  const NpyFile f = read_npy_file(path);
  const std::string name = path.string();
  const bool f8 = f.descr == "'<f8'";
  if (!f8 && f.descr != "'<f4'") throw FormatError(name + ": expected float64 or float32 data");
  long long n = -1, cols = -1;
  const int read = std::sscanf(f.shape.c_str(), "(%lld, %lld)", &n, &cols);
  if (n < 0 || (read == 2 && cols != 1) || read < 1)
    throw FormatError(name + ": expected a 1-D array (or one column), shape is " + f.shape);
  check_data_size(f, name, n, 1, f8 ? sizeof(double) : sizeof(float));
  Eigen::VectorXd values(n);
  const char* data = f.bytes.data() + f.data;
  for (long long i = 0; i < n; ++i) {
    if (f8) {
      std::memcpy(&values[i], data + i * 8, 8);
    } else {
      float v = 0.0f;
      std::memcpy(&v, data + i * 4, 4);
      values[i] = v;
    }
  }
  return values;
}

Eigen::VectorXd read_vector(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".npy") return read_npy_vector(path);
  if (ext != ".csv" && ext != ".txt")
    throw InvalidArgument(path.string() + ": per-vertex values are read from .npy, .csv or .txt");
  const std::string name = path.string();
  const std::string text = detail::read_file(name);
  std::vector<double> values;
  detail::TextLines lines(text);
  while (lines.next()) {
    const auto& tokens = lines.tokens();
    double v = 0.0;
    if (tokens.size() != 1 || !detail::parse_double(tokens[0], v))
      throw FormatError(detail::at(name, lines.line()) + "expected one number a line, got '" +
                        std::string(tokens[0]) + (tokens.size() > 1 ? " ...'" : "'"));
    values.push_back(v);
  }
  if (values.empty()) throw FormatError(name + ": no values");
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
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

void check_vector_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".npy" && ext != ".csv")
    throw InvalidArgument(path.string() + ": unknown output format " +
                          (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                          " (expected .npy or .csv)");
}

void write_vector(const std::filesystem::path& path, const Eigen::VectorXd& values) {
  check_vector_path(path);
  const std::string ext = lower_extension(path);
  write_file_atomically(path, [&](std::ostream& out) {
    if (ext == ".npy")
      write_npy(out, values);
    else
      write_csv(out, values);
  });
}

}  // namespace gics
