// SPDX-License-Identifier: MIT
// libFuzzer target: binary OFF. The input is what follows the "OFF BINARY\n" line (big-endian
// int32 #V #F #E, float32 coordinates, per face int32 n, n indices, int32 #colors, colors), so
// every mutation lands in the binary body; scripts/fuzz prepends the line to the artifacts it
// keeps, which makes them ordinary .off files.
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gics::fuzz::read_and_build(".off", data, size, "OFF BINARY\n");
}
