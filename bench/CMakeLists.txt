# SPDX-License-Identifier: MIT
# gics_add_bench(NAME SOURCES...): a Google Benchmark program with GICS_DATA/GICS_RESOURCES.
function(gics_add_bench name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gics::core benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    GICS_RESOURCES="${GICS_RESOURCES}" GICS_DATA="${GICS_DATA}")
  gics_target_options(${name})
endfunction()

gics_add_bench(mesh_io_bench mesh_io_bench.cpp)
gics_add_bench(fmm_bench fmm_bench.cpp)
target_link_libraries(fmm_bench PRIVATE CGAL::CGAL)
gics_add_bench(heat_bench heat_bench.cpp)
target_link_libraries(heat_bench PRIVATE CGAL::CGAL SuiteSparse::CHOLMOD)
target_compile_definitions(heat_bench PRIVATE CGAL_EIGEN3_ENABLED)
gics_add_bench(signature_bench signature_bench.cpp)

gics_add_bench(exact_bench exact_bench.cpp)
target_link_libraries(exact_bench PRIVATE CGAL::CGAL)
gics_add_bench(path_bench path_bench.cpp)

# The CGAL peers share tests/support/cgal_mesh.h (a gics::Mesh as a CGAL Surface_mesh).
foreach(peer fmm_bench heat_bench exact_bench)
  target_include_directories(${peer} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
endforeach()

gics_add_bench(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE gics::render PkgConfig::EPOXY)

# The exact-geodesics peers whose code is public, raced in one run (exact_peers_bench.cpp):
# built from source trees the user points to, never vendored into ours.
set(GICS_PEER_VTP_DIR "" CACHE PATH
    "Source tree of VTP (github.com/YipengQin/VTP_source_code) for bench/exact_peers_bench")
if(GICS_PEER_VTP_DIR AND EXISTS "${GICS_PEER_VTP_DIR}/geodesic_algorithm_exact.h")
  gics_add_bench(exact_peers_bench exact_peers_bench.cpp)
  # SYSTEM: the peer's own warnings are not ours to fix.
  target_include_directories(exact_peers_bench SYSTEM PRIVATE "${GICS_PEER_VTP_DIR}")
  message(STATUS "bench/exact_peers_bench: VTP from ${GICS_PEER_VTP_DIR}")
elseif(GICS_PEER_VTP_DIR)
  message(WARNING "GICS_PEER_VTP_DIR=${GICS_PEER_VTP_DIR} holds no geodesic_algorithm_exact.h: "
                  "bench/exact_peers_bench skipped")
else()
  message(STATUS "bench/exact_peers_bench skipped: configure with -DGICS_PEER_VTP_DIR=<VTP's "
                 "source tree> to race VTP")
endif()
