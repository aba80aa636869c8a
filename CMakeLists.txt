# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
# The version is written once, as the Python package's __version__ (pyproject.toml reads it too).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/app/python/gics/__init__.py" _gics_version REGEX "^__version__ = ")
string(REGEX REPLACE "^__version__ = \"([0-9.]+)\".*$" "\\1" _gics_version "${_gics_version}")
if(NOT _gics_version MATCHES "^[0-9]+(\\.[0-9]+)*$")
  message(FATAL_ERROR "app/python/gics/__init__.py: no __version__ = \"X.Y.Z\" line")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS app/python/gics/__init__.py)
project(gics VERSION ${_gics_version} DESCRIPTION "Geodesic Iso-Curve Signature studio" LANGUAGES CXX)

option(GICS_BUILD_VIEWER "Build gics-viewer (Qt6)" ON)
option(GICS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GICS_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GICS_WERROR "Treat compiler warnings as errors" OFF)
option(GICS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(GICS_BUILD_PYTHON AUTO CACHE STRING
    "Build the gics Python package: ON, OFF, or AUTO (when pybind11, Python's headers and numpy are found)")
set_property(CACHE GICS_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(GICS_BUILD_FUZZ "Build the libFuzzer harnesses of the mesh readers (clang; instruments every target)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GicsCompilerOptions)
include(GicsDependencies)
if(GICS_BUILD_FUZZ)
  # Coverage for libFuzzer and ASan + UBSan on every target, gics_core included (tests/fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where tests and benchmarks find meshes: shipped resources, and the shared research corpus
# (absent in a user's fresh clone; tests needing it skip).
set(GICS_RESOURCES "${CMAKE_CURRENT_SOURCE_DIR}/resources" CACHE PATH "Bundled resources")
get_filename_component(_gics_default_data "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(GICS_DATA "${_gics_default_data}" CACHE PATH "Shared mesh corpus (optional)")

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(app)

if(GICS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GICS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GICS_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
