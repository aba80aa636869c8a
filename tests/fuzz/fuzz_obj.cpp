// SPDX-License-Identifier: MIT
// libFuzzer target: OBJ through read_polygon_soup + build_mesh.
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gics::fuzz::read_and_build(".obj", data, size);
}
