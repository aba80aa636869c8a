// SPDX-License-Identifier: MIT
// Cursors over a file's data held in memory, for the binary and ASCII readers: each read
// checks the bytes left first and throws FormatError naming the file and the position.
#pragma once

#include "support/progress_poll.h"

#include <string>
#include <string_view>

namespace gics::detail {

/// Reads fixed-size binary numbers in either byte order.
class ByteCursor {
 public:
  ByteCursor(const std::string& path, std::string_view data, bool big_endian)
      : path_(path), data_(data), big_endian_(big_endian) {}

  /// The next number of `size` bytes (1, 2, 4 or 8): an integer (signed or not) or an IEEE
  /// float (4 or 8 bytes), as a double, which holds every such integer exactly.
  double number(int size, bool integer, bool is_signed);
  long long offset() const { return static_cast<long long>(base_ + pos_); }
  long long remaining() const { return static_cast<long long>(data_.size() - pos_); }
  /// Offset of data_[0] in the file, for messages.
  void set_base(size_t base) { base_ = base; }
  /// Polls `progress` every ProgressPoll::kPeriod numbers with the fraction of the file read
  /// (its end taken as the end of the data); it must outlive this cursor.
  void set_progress(const Progress* progress) { poll_ = ProgressPoll(progress); }

 private:
  const std::string& path_;
  std::string_view data_;
  bool big_endian_;
  size_t pos_ = 0;
  size_t base_ = 0;
  ProgressPoll poll_;
};

/// Splits text into whitespace-separated tokens, counting lines.
class TokenCursor {
 public:
  TokenCursor(std::string_view text, long long first_line) : text_(text), line_(first_line) {}

  /// The next token, or an empty view at the end of the text. Throws Cancelled when the
  /// progress returns false.
  std::string_view next();
  /// Skips whitespace, so that line() is the line of the next token.
  void skip_space();
  long long line() const { return line_; }
  long long remaining() const { return static_cast<long long>(text_.size() - pos_); }
  /// Polls `progress` every ProgressPoll::kPeriod tokens with the fraction of the file read,
  /// text_[0] being byte `base` of the file and its end the file's; `progress` must outlive
  /// this cursor.
  void set_progress(const Progress* progress, size_t base) {
    poll_ = ProgressPoll(progress);
    base_ = base;
  }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long long line_;
  size_t base_ = 0;
  ProgressPoll poll_;
};

}  // namespace gics::detail
