# SPDX-License-Identifier: MIT
# Every third-party dependency is found here, from Debian packages (installed by scripts/setup).
#   libeigen3-dev      Eigen 3.4       numerics: dense and sparse matrices
#   libopenmesh-dev    OpenMesh 9      halfedge meshes, PLY/STL readers
#   libcli11-dev       CLI11 2         command-line parsing of `gics`
#   nlohmann-json3-dev nlohmann_json 3 JSON output (`gics info --json`)
#   libgtest-dev       GoogleTest      tests (GICS_BUILD_TESTS)
#   libbenchmark-dev   Google Benchmark  benchmarks (GICS_BUILD_BENCH)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
if(NOT TARGET OpenMeshCore)
  message(FATAL_ERROR "OpenMesh found but its OpenMeshCore target is missing; install libopenmesh-dev")
endif()
find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(GICS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GICS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
