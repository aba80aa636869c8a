# SPDX-License-Identifier: MIT
# libFuzzer harnesses, one per mesh reader (GICS_BUILD_FUZZ, clang only). The top-level
# CMakeLists.txt compiles every target, gics_core included, with coverage and ASan + UBSan;
# these link libFuzzer. scripts/fuzz builds them, makes the seed corpora and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GICS_BUILD_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++")
endif()

add_library(gics_fuzz_reader STATIC fuzz_reader.cpp)
target_link_libraries(gics_fuzz_reader PUBLIC gics::core)
gics_target_options(gics_fuzz_reader)

foreach(reader IN ITEMS off_ascii off_binary obj ply stl)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE gics_fuzz_reader)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  gics_target_options(fuzz_${reader})
endforeach()
add_custom_target(gics_fuzzers DEPENDS fuzz_off_ascii fuzz_off_binary fuzz_obj fuzz_ply fuzz_stl)
