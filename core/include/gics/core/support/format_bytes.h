// SPDX-License-Identifier: MIT
// Byte counts as the one-line messages of readers and memory checks give them.
#pragma once

#include <string>

namespace gics {

/// "31.2 GiB", "512 MiB", "12 KiB", "100 bytes".
std::string format_bytes(double bytes);

}  // namespace gics
