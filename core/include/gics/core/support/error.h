// SPDX-License-Identifier: MIT
// The one exception hierarchy of gics (DESIGN.md §3): every error a user can cause is a
// gics::Error whose what() is a single line naming the input and the problem.
#pragma once

#include <stdexcept>
#include <string>

namespace gics {

/// Base of every exception gics throws on purpose.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A file could not be opened, read or written, or its format is unknown.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A file was read but its contents are truncated or malformed; the message carries file:line.
class FormatError : public Error {
 public:
  using Error::Error;
};

/// A mesh that cannot be used: empty, non-finite, non-manifold, degenerate, non-orientable.
class MeshError : public Error {
 public:
  using Error::Error;
};

/// An argument outside its valid range (vertex id, option value, source syntax).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// Our own invariant failed: a bug in gics, never the user's input.
class InternalError : public Error {
 public:
  using Error::Error;
};

namespace detail {
[[noreturn]] void throw_internal(const char* condition, const char* file, int line,
                                 const std::string& message);
}  // namespace detail

}  // namespace gics

/// An invariant check that stays on in release builds; throws gics::InternalError.
#define GICS_CHECK(condition, message)                                                           \
  do {                                                                                           \
    if (!(condition)) ::gics::detail::throw_internal(#condition, __FILE__, __LINE__, (message)); \
  } while (false)
