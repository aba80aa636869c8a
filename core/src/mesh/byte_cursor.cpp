// SPDX-License-Identifier: MIT
#include "byte_cursor.h"

#include "gics/core/support/error.h"

#include <cstdint>
#include <cstring>

namespace gics::detail {

double ByteCursor::number(int size, bool integer, bool is_signed) {
  if (remaining() < size)
    throw FormatError(path_ + ": truncated: the file ends at byte " +
                      std::to_string(base_ + data_.size()) +
                      " before the data its header declares");
  poll_.step([this] {
    return static_cast<double>(base_ + pos_) / static_cast<double>(base_ + data_.size());
  });
  unsigned char raw[8] = {};
  std::memcpy(raw, data_.data() + pos_, static_cast<size_t>(size));
  pos_ += static_cast<size_t>(size);
  std::uint64_t bits = 0;
  for (int k = 0; k < size; ++k) {
    const int byte = big_endian_ ? k : size - 1 - k;
    bits = (bits << 8) | raw[byte];
  }
  if (!integer) {
    if (size == 4) {
      const auto narrow = static_cast<std::uint32_t>(bits);
      float value = 0.0f;
      std::memcpy(&value, &narrow, sizeof value);
      return value;
    }
    double value = 0.0;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  if (!is_signed) return static_cast<double>(bits);
  const int shift = 64 - 8 * size;  // sign-extend from `size` bytes
  return static_cast<double>(static_cast<std::int64_t>(bits << shift) >> shift);
}

namespace {
bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}
}  // namespace

void TokenCursor::skip_space() {
  while (pos_ < text_.size() && is_space(text_[pos_])) {
    if (text_[pos_] == '\n') ++line_;
    ++pos_;
  }
}

std::string_view TokenCursor::next() {
  poll_.step([this] {
    return static_cast<double>(base_ + pos_) / static_cast<double>(base_ + text_.size());
  });
  skip_space();
  const size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

}  // namespace gics::detail
