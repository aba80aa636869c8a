// SPDX-License-Identifier: MIT
// Line-by-line tokenizing of text mesh formats, with the line number kept for messages.
#pragma once

#include "progress_poll.h"

#include <charconv>
#include <string>
#include <string_view>
#include <vector>

namespace gics::detail {

/// Iterates the lines of a text held in memory, splitting each into whitespace tokens and
/// dropping '#' comments.
class TextLines {
 public:
  /// `progress` (null or empty: none) is polled every ProgressPoll::kPeriod lines with the
  /// fraction of the text read; it must outlive this object.
  explicit TextLines(std::string_view text, const Progress* progress = nullptr)
      : text_(text), poll_(progress) {}

  /// Advances to the next line that has tokens; false at the end of the text. Throws Cancelled
  /// when the progress returns false.
  bool next();
  /// 1-based number of the current line.
  long long line() const { return line_; }
  const std::vector<std::string_view>& tokens() const { return tokens_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  long long line_ = 0;
  std::vector<std::string_view> tokens_;
  ProgressPoll poll_;
};

/// Parses the whole token as a number; false if it is not one.
bool parse_double(std::string_view token, double& value);
bool parse_integer(std::string_view token, long long& value);

/// The "path:line: " prefix of a message about one line of a file.
std::string at(const std::string& path, long long line);

}  // namespace gics::detail
