# SPDX-License-Identifier: MIT
include(GoogleTest)

# Test support: fixture paths baked in by CMake (STYLE.md §8).
add_library(gics_test_support STATIC support/test_paths.cpp)
target_include_directories(gics_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(gics_test_support PUBLIC gics::core GTest::gtest)
target_compile_definitions(gics_test_support PRIVATE
  GICS_RESOURCES="${GICS_RESOURCES}" GICS_DATA="${GICS_DATA}" GICS_CLI="$<TARGET_FILE:gics>")
gics_target_options(gics_test_support)

# gics_add_test(NAME SOURCES... [LABELS l...]): one GoogleTest program, its tests discovered
# into ctest. Label slow tests "slow"; `ctest -LE slow` is the default run.
function(gics_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gics_test_support GTest::gtest_main)
  gics_target_options(${name})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels fast)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

# core/
gics_add_test(array_io_test SOURCES core/array_io_test.cpp)
gics_add_test(cholesky_test SOURCES core/cholesky_test.cpp)
gics_add_test(descriptor_io_test SOURCES core/descriptor_io_test.cpp)
gics_add_test(descriptors_test SOURCES core/descriptors_test.cpp)
gics_add_test(dijkstra_solver_test SOURCES core/dijkstra_solver_test.cpp)
gics_add_test(evaluation_test SOURCES core/evaluation_test.cpp)
gics_add_test(fmm_solver_test SOURCES core/fmm_solver_test.cpp)
gics_add_test(ground_truth_test SOURCES core/ground_truth_test.cpp)
gics_add_test(heat_solver_test SOURCES core/heat_solver_test.cpp)
gics_add_test(intrinsic_delaunay_test SOURCES core/intrinsic_delaunay_test.cpp)
gics_add_test(isocontour_test SOURCES core/isocontour_test.cpp)
gics_add_test(laplacian_test SOURCES core/laplacian_test.cpp)
gics_add_test(manifest_test SOURCES core/manifest_test.cpp)
gics_add_test(mesh_build_test SOURCES core/mesh_build_test.cpp)
gics_add_test(mesh_io_test SOURCES core/mesh_io_test.cpp)
gics_add_test(point_descriptor_test SOURCES core/point_descriptor_test.cpp)
gics_add_test(procedural_test SOURCES core/procedural_test.cpp)
gics_add_test(signature_geodesic_test SOURCES core/signature_geodesic_test.cpp)
gics_add_test(signature_test SOURCES core/signature_test.cpp)
gics_add_test(source_test SOURCES core/source_test.cpp)
gics_add_test(spectrum_test SOURCES core/spectrum_test.cpp)
gics_add_test(topology_test SOURCES core/topology_test.cpp)

# app/ (run the gics binary)
gics_add_test(cli_geodesic_test SOURCES app/cli_geodesic_test.cpp)
add_dependencies(cli_geodesic_test gics)
gics_add_test(cli_info_test SOURCES app/cli_info_test.cpp)
add_dependencies(cli_info_test gics)
gics_add_test(cli_info_manifest_test SOURCES app/cli_info_manifest_test.cpp)
add_dependencies(cli_info_manifest_test gics)
gics_add_test(cli_signature_test SOURCES app/cli_signature_test.cpp)
add_dependencies(cli_signature_test gics)

# Style: the tree keeps .clang-format's layout (STYLE.md §7).
add_test(NAME clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format)
set_tests_properties(clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77)
