// SPDX-License-Identifier: MIT
#include "gics/core/support/error.h"

#include <filesystem>

namespace gics::detail {

void throw_internal(const char* condition, const char* file, int line, const std::string& message) {
  throw InternalError("internal error: " + message + " (check '" + condition + "' failed at " +
                      std::filesystem::path(file).filename().string() + ":" + std::to_string(line) +
                      ")");
}

}  // namespace gics::detail
