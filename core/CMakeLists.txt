# SPDX-License-Identifier: MIT
add_library(gics_core STATIC
  # support/: errors, progress, atomic files, .npy arrays, hashing, text lines, parallel batches
  src/support/array_io.cpp src/support/atomic_file.cpp src/support/error.cpp
  src/support/parallel_batches.cpp src/support/regular_file.cpp src/support/text_lines.cpp
  # mesh/: the mesh, building and checking it, readers, writer, topology, procedural, decimation
  src/mesh/decimation.cpp src/mesh/mesh.cpp src/mesh/mesh_build.cpp src/mesh/mesh_io.cpp
  src/mesh/subdivision.cpp
  src/mesh/byte_cursor.cpp src/mesh/obj_reader.cpp src/mesh/off_binary_reader.cpp
  src/mesh/off_reader.cpp src/mesh/ply_reader.cpp src/mesh/procedural.cpp src/mesh/soup_checks.cpp
  src/mesh/soup_importer.cpp src/mesh/stl_reader.cpp src/mesh/topology.cpp
  # geodesic/: sources, the solver interface and its four solvers with their linear algebra
  src/geodesic/cholesky.cpp src/geodesic/descent_path.cpp src/geodesic/dijkstra_solver.cpp
  src/geodesic/exact_field.cpp
  src/geodesic/exact_level_sets.cpp src/geodesic/exact_solver.cpp src/geodesic/exact_windows.cpp
  src/geodesic/fmm_solver.cpp
  src/geodesic/geodesic.cpp src/geodesic/geodesic_path.cpp src/geodesic/heat_solver.cpp
  src/geodesic/intrinsic_delaunay.cpp
  src/geodesic/laplacian.cpp src/geodesic/solver_factory.cpp src/geodesic/source.cpp
  # signature/: isocontours, the signature and its distance, all-vertex descriptors and their files
  src/signature/curve_signature.cpp src/signature/descriptor_io.cpp src/signature/descriptors.cpp
  src/signature/exact_isocontours.cpp src/signature/isocontour.cpp src/signature/signature.cpp
  src/signature/sampled_map.cpp
  # baselines/: the point-descriptor interface, GICS beside WKS, HKS, HOG and Tevs
  src/baselines/feature_cache.cpp src/baselines/geodesic_descriptors.cpp
  src/baselines/point_descriptor.cpp src/baselines/spectral_descriptors.cpp
  src/baselines/spectrum.cpp
  # evaluation/: ground truth, CMC / ROC / Princeton, decimation stability
  src/evaluation/evaluation.cpp src/evaluation/ground_truth.cpp src/evaluation/stability.cpp
  # applications/: the paper's section 6: curvature and crest lines, soft maps
  src/applications/crest_lines.cpp src/applications/curvature.cpp src/applications/soft_map.cpp
)
add_library(gics::core ALIAS gics_core)
target_include_directories(gics_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gics_core PUBLIC Eigen3::Eigen OpenMeshCore OpenMeshTools TBB::tbb
                                PRIVATE SuiteSparse::CHOLMOD Spectra::Spectra nlohmann_json::nlohmann_json)
# OpenMesh's headers need _USE_MATH_DEFINES on some platforms; harmless elsewhere.
target_compile_definitions(gics_core PUBLIC _USE_MATH_DEFINES)
gics_target_options(gics_core)
# The heat method's batched solves are bit-identical to single ones only if no multiply-add is
# fused differently in vectorized and scalar code.
set_source_files_properties(src/geodesic/cholesky.cpp src/geodesic/heat_solver.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
