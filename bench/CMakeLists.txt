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
set(GICS_PEER_GC_DIR "" CACHE PATH
    "Source tree of geometry-central (github.com/nmwsharp/geometry-central, with deps/happly) for bench/exact_peers_bench")
set(_gics_peers "")
if(GICS_PEER_VTP_DIR AND EXISTS "${GICS_PEER_VTP_DIR}/geodesic_algorithm_exact.h")
  list(APPEND _gics_peers vtp)
elseif(GICS_PEER_VTP_DIR)
  message(WARNING "GICS_PEER_VTP_DIR=${GICS_PEER_VTP_DIR} holds no geodesic_algorithm_exact.h: VTP left out")
endif()
if(GICS_PEER_GC_DIR AND EXISTS "${GICS_PEER_GC_DIR}/include/geometrycentral/surface/exact_geodesics.h")
  list(APPEND _gics_peers gc)
  # Its own build, out of `all`: only the bench needs it.
  add_subdirectory("${GICS_PEER_GC_DIR}" "${CMAKE_BINARY_DIR}/peer-geometry-central" EXCLUDE_FROM_ALL)
elseif(GICS_PEER_GC_DIR)
  message(WARNING "GICS_PEER_GC_DIR=${GICS_PEER_GC_DIR} holds no geometry-central: left out")
endif()
if(_gics_peers)
  gics_add_bench(exact_peers_bench exact_peers_bench.cpp)
  if(vtp IN_LIST _gics_peers)
    # SYSTEM: the peer's own warnings are not ours to fix.
    target_include_directories(exact_peers_bench SYSTEM PRIVATE "${GICS_PEER_VTP_DIR}")
    target_compile_definitions(exact_peers_bench PRIVATE GICS_PEER_VTP=1)
  endif()
  if(gc IN_LIST _gics_peers)
    target_link_libraries(exact_peers_bench PRIVATE geometry-central)
    # Its headers' warnings are not ours either.
    get_target_property(_gc_includes geometry-central INTERFACE_INCLUDE_DIRECTORIES)
    target_include_directories(exact_peers_bench SYSTEM PRIVATE ${_gc_includes})
    target_compile_definitions(exact_peers_bench PRIVATE GICS_PEER_GC=1)
  endif()
  message(STATUS "bench/exact_peers_bench: racing ${_gics_peers}")
else()
  message(STATUS "bench/exact_peers_bench skipped: configure with -DGICS_PEER_VTP_DIR=<VTP's tree> "
                 "and/or -DGICS_PEER_GC_DIR=<geometry-central's tree> to race them")
endif()
