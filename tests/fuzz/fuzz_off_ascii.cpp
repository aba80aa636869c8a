// SPDX-License-Identifier: MIT
// libFuzzer target: ASCII OFF (and COFF, NOFF, STOFF) through read_polygon_soup + build_mesh.
// Inputs whose first line says BINARY are left to fuzz_off_binary.
#include "fuzz_reader.h"

#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (text.substr(0, text.find('\n')).find("BINARY") != std::string_view::npos)
    return -1;  // not added to the corpus
  return gics::fuzz::read_and_build(".off", data, size);
}
