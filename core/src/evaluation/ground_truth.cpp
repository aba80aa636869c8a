// SPDX-License-Identifier: MIT
#include "gics/core/evaluation/ground_truth.h"

#include "support/regular_file.h"
#include "support/text_lines.h"

#include "gics/core/support/error.h"

#include <string>

namespace gics {
namespace {

std::string at(const std::filesystem::path& path, long long line) {
  std::string s = path.string();
  s += ':';
  s += std::to_string(line);
  s += ": ";
  return s;
}

}  // namespace

Correspondence identity_correspondence(int reference_vertices, int target_vertices) {
  if (reference_vertices != target_vertices) {
    std::string message = "identity ground truth needs equal vertex counts, got ";
    message += std::to_string(reference_vertices);
    message += " and ";
    message += std::to_string(target_vertices);
    throw InvalidArgument(message);
  }
  Correspondence c;
  for (int v = 0; v < reference_vertices; ++v) {
    c.reference.push_back(v);
    c.target.push_back(v);
  }
  return c;
}

std::vector<int> read_vts(const std::filesystem::path& path, int n_vertices) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {  // anything else but a regular file: read_file()
    std::string message = path.string();
    message += ": ground-truth file not found";
    throw IoError(message);
  }
  const std::string text = detail::read_file(path.string());
  detail::TextLines lines(text);
  std::vector<int> out;
  while (lines.next()) {
    const auto& tokens = lines.tokens();
    long long index = 0;
    if (tokens.size() != 1 || !detail::parse_integer(tokens[0], index)) {
      std::string message = at(path, lines.line());
      message += "expected one vertex index, found '";
      message += tokens[0];
      message += tokens.size() > 1 ? " ...'" : "'";
      throw FormatError(message);
    }
    if (index < 1 || index > n_vertices) {
      std::string message = at(path, lines.line());
      message += "vertex index ";
      message += std::to_string(index);
      message += " outside 1..";
      message += std::to_string(n_vertices);
      message += " (indices are 1-based)";
      throw FormatError(message);
    }
    out.push_back(static_cast<int>(index - 1));
  }
  if (out.empty()) {
    std::string message = path.string();
    message += ": no vertex indices";
    throw FormatError(message);
  }
  return out;
}

Correspondence vts_correspondence(std::span<const int> reference_vts,
                                  std::span<const int> target_vts,
                                  std::span<const int> target_sym_vts) {
  if (reference_vts.size() != target_vts.size() ||
      (!target_sym_vts.empty() && target_sym_vts.size() != target_vts.size())) {
    std::string message = "ground truth: .vts files of different lengths (";
    message += std::to_string(reference_vts.size());
    message += " reference, ";
    message += std::to_string(target_vts.size());
    message += " target";
    if (!target_sym_vts.empty()) {
      message += ", ";
      message += std::to_string(target_sym_vts.size());
      message += " symmetric";
    }
    message += " lines)";
    throw FormatError(message);
  }
  Correspondence c;
  c.reference.assign(reference_vts.begin(), reference_vts.end());
  c.target.assign(target_vts.begin(), target_vts.end());
  c.symmetric.assign(target_sym_vts.begin(), target_sym_vts.end());
  return c;
}

Correspondence read_vts_correspondence(const std::filesystem::path& reference,
                                       int reference_vertices, const std::filesystem::path& target,
                                       int target_vertices,
                                       const std::filesystem::path& target_sym) {
  const std::vector<int> a = read_vts(reference, reference_vertices);
  const std::vector<int> b = read_vts(target, target_vertices);
  std::vector<int> s;
  if (!target_sym.empty()) s = read_vts(target_sym, target_vertices);
  return vts_correspondence(a, b, s);
}

void set_symmetry(Correspondence& correspondence, std::span<const int> target_self_map) {
  std::vector<int> symmetric;
  symmetric.reserve(correspondence.size());
  for (const int y : correspondence.target) {
    const auto n = static_cast<int>(target_self_map.size());
    const int s = y >= 0 && y < n ? target_self_map[static_cast<size_t>(y)] : -1;
    if (s < 0 || s >= n) {
      std::string message = "symmetry map: no valid image for target vertex ";
      message += std::to_string(y);
      throw InvalidArgument(message);
    }
    symmetric.push_back(s);
  }
  correspondence.symmetric = std::move(symmetric);
}

Correspondence subsample(const Correspondence& correspondence, int count) {
  const size_t n = correspondence.size();
  if (count <= 0 || static_cast<size_t>(count) >= n) return correspondence;
  Correspondence out;
  for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
    const size_t k = i * n / static_cast<size_t>(count);
    out.reference.push_back(correspondence.reference[k]);
    out.target.push_back(correspondence.target[k]);
    if (correspondence.has_symmetry()) out.symmetric.push_back(correspondence.symmetric[k]);
  }
  return out;
}

}  // namespace gics
