# SPDX-License-Identifier: MIT
include(GoogleTest)

# Test support: fixture paths baked in by CMake (STYLE.md §8).
add_library(gics_test_support STATIC support/test_paths.cpp)
target_include_directories(gics_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(gics_test_support PUBLIC gics::core GTest::gtest)
target_compile_definitions(gics_test_support PRIVATE
  GICS_RESOURCES="${GICS_RESOURCES}" GICS_DATA="${GICS_DATA}" GICS_CLI="$<TARGET_FILE:gics>")
gics_target_options(gics_test_support)

# Under GICS_SANITIZE, tests preload Mesa's software rasterizer: Mesa dlclose()s it when a GL
# context goes, and LeakSanitizer then reports what the driver still held as leaks of an
# "<unknown module>" it can neither symbolize nor suppress (google/sanitizers#89). Kept mapped,
# the driver's allocations stay reachable and nothing is reported. The ASan runtime must come
# first. Commands under xvfb-run get it through `env` so that Xvfb itself runs without it.
set(GICS_TEST_PRELOAD "")
set(GICS_TEST_PRELOAD_COMMAND "")  # a list, for COMMAND
set(GICS_TEST_PRELOAD_SH "")       # a string, for sh -c
if(GICS_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE gics_asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_file(GICS_MESA_SWRAST swrast_dri.so
            PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/dri /usr/lib/dri NO_DEFAULT_PATH)
  if(GICS_MESA_SWRAST)
    set(GICS_TEST_PRELOAD "LD_PRELOAD=${gics_asan_runtime}:${GICS_MESA_SWRAST}")
    set(GICS_TEST_PRELOAD_COMMAND env ${GICS_TEST_PRELOAD})
    set(GICS_TEST_PRELOAD_SH "env ${GICS_TEST_PRELOAD}")
  endif()
endif()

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
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" ENVIRONMENT "${GICS_TEST_PRELOAD}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

# core/, one folder per part of the library (core/README.md)
# core/support/
gics_add_test(array_io_test SOURCES core/support/array_io_test.cpp)
gics_add_test(atomic_file_test SOURCES core/support/atomic_file_test.cpp)
# core/mesh/
gics_add_test(decimation_test SOURCES core/mesh/decimation_test.cpp)
gics_add_test(manifest_test SOURCES core/mesh/manifest_test.cpp)
gics_add_test(mesh_build_test SOURCES core/mesh/mesh_build_test.cpp)
gics_add_test(mesh_io_test SOURCES core/mesh/mesh_io_test.cpp)
gics_add_test(reader_counts_test SOURCES core/mesh/reader_counts_test.cpp)
gics_add_test(read_bounds_test SOURCES core/mesh/read_bounds_test.cpp)
gics_add_test(subdivision_test SOURCES core/mesh/subdivision_test.cpp)
gics_add_test(mesh_test SOURCES core/mesh/mesh_test.cpp)
gics_add_test(procedural_test SOURCES core/mesh/procedural_test.cpp)
gics_add_test(topology_test SOURCES core/mesh/topology_test.cpp)
# The regression corpus of hostile files (issue #20), one test a file: adding or removing a file
# (which touches its folder) rebuilds the test and so rediscovers its cases.
gics_add_test(hostile_files_test SOURCES core/mesh/hostile_files_test.cpp)
target_compile_definitions(hostile_files_test PRIVATE
  GICS_HOSTILE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/hostile")
file(GLOB_RECURSE _gics_hostile_files CONFIGURE_DEPENDS LIST_DIRECTORIES true
     ${CMAKE_CURRENT_SOURCE_DIR}/data/hostile/*)
set_source_files_properties(core/mesh/hostile_files_test.cpp PROPERTIES
  OBJECT_DEPENDS "${_gics_hostile_files}")
# core/geodesic/
gics_add_test(cholesky_test SOURCES core/geodesic/cholesky_test.cpp)
gics_add_test(dijkstra_solver_test SOURCES core/geodesic/dijkstra_solver_test.cpp)
gics_add_test(exact_field_test SOURCES core/geodesic/exact_field_test.cpp)
target_link_libraries(exact_field_test PRIVATE CGAL::CGAL)
gics_add_test(exact_level_sets_test SOURCES core/geodesic/exact_level_sets_test.cpp)
gics_add_test(exact_solver_slow_test SOURCES core/geodesic/exact_solver_slow_test.cpp LABELS slow)
target_link_libraries(exact_solver_slow_test PRIVATE CGAL::CGAL)
gics_add_test(exact_solver_test SOURCES core/geodesic/exact_solver_test.cpp)
target_link_libraries(exact_solver_test PRIVATE CGAL::CGAL)
gics_add_test(fmm_solver_test SOURCES core/geodesic/fmm_solver_test.cpp)
gics_add_test(geodesic_path_test SOURCES core/geodesic/geodesic_path_test.cpp)
target_link_libraries(geodesic_path_test PRIVATE CGAL::CGAL)
gics_add_test(geodesic_path_corpus_test SOURCES core/geodesic/geodesic_path_corpus_test.cpp)
target_link_libraries(geodesic_path_corpus_test PRIVATE CGAL::CGAL)
gics_add_test(heat_solver_test SOURCES core/geodesic/heat_solver_test.cpp)
gics_add_test(intrinsic_delaunay_test SOURCES core/geodesic/intrinsic_delaunay_test.cpp)
gics_add_test(laplacian_test SOURCES core/geodesic/laplacian_test.cpp)
gics_add_test(source_test SOURCES core/geodesic/source_test.cpp)
# core/signature/
gics_add_test(curve_signature_test SOURCES core/signature/curve_signature_test.cpp)
gics_add_test(descriptor_io_test SOURCES core/signature/descriptor_io_test.cpp)
gics_add_test(descriptors_test SOURCES core/signature/descriptors_test.cpp)
gics_add_test(exact_isocontours_test SOURCES core/signature/exact_isocontours_test.cpp)
gics_add_test(sampled_map_test SOURCES core/signature/sampled_map_test.cpp)
gics_add_test(isocontour_test SOURCES core/signature/isocontour_test.cpp)
gics_add_test(signature_geodesic_test SOURCES core/signature/signature_geodesic_test.cpp)
gics_add_test(signature_cone_test SOURCES core/signature/signature_cone_test.cpp)
gics_add_test(signature_test SOURCES core/signature/signature_test.cpp)
# core/baselines/
gics_add_test(feature_cache_test SOURCES core/baselines/feature_cache_test.cpp)
gics_add_test(point_descriptor_test SOURCES core/baselines/point_descriptor_test.cpp)
gics_add_test(spectrum_test SOURCES core/baselines/spectrum_test.cpp)
# core/evaluation/
gics_add_test(evaluation_test SOURCES core/evaluation/evaluation_test.cpp)
gics_add_test(ground_truth_test SOURCES core/evaluation/ground_truth_test.cpp)
gics_add_test(stability_test SOURCES core/evaluation/stability_test.cpp)
# core/applications/
gics_add_test(crest_lines_test SOURCES core/applications/crest_lines_test.cpp)
gics_add_test(curvature_test SOURCES core/applications/curvature_test.cpp)
gics_add_test(soft_map_test SOURCES core/applications/soft_map_test.cpp)

# render/ (EGL surfaceless, no X server)
add_library(gics_render_test_support STATIC render/golden.cpp render/render_fixture.cpp)
target_include_directories(gics_render_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render
                                                    ${PROJECT_SOURCE_DIR}/render/src)
target_link_libraries(gics_render_test_support PUBLIC gics_test_support gics::render)
target_compile_definitions(gics_render_test_support PRIVATE GICS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")
gics_target_options(gics_render_test_support)
gics_add_test(camera_test SOURCES render/camera_test.cpp)
target_link_libraries(camera_test PRIVATE gics::render)
gics_add_test(figure_test SOURCES render/figure_test.cpp)
target_link_libraries(figure_test PRIVATE gics_render_test_support)
gics_add_test(golden_test SOURCES render/golden_test.cpp)
target_link_libraries(golden_test PRIVATE gics_render_test_support)
gics_add_test(renderer_test SOURCES render/renderer_test.cpp)
target_link_libraries(renderer_test PRIVATE gics_render_test_support PkgConfig::EPOXY)
# EGL against a hidden GLFW window, which needs a display: under xvfb-run (skipped without it).
add_executable(render_context_test render/context_test.cpp)
target_link_libraries(render_context_test PRIVATE gics_render_test_support GTest::gtest_main)
gics_target_options(render_context_test)
add_test(NAME render_context_glfw_vs_egl
         COMMAND sh -c "command -v xvfb-run >/dev/null || exit 77; exec xvfb-run -a ${GICS_TEST_PRELOAD_SH} \"$0\"" $<TARGET_FILE:render_context_test>)
set_tests_properties(render_context_glfw_vs_egl PROPERTIES LABELS fast SKIP_RETURN_CODE 77)

# app/ (run the gics binary)
gics_add_test(cli_cache_test SOURCES app/cli_cache_test.cpp)
add_dependencies(cli_cache_test gics)
gics_add_test(cli_curves_test SOURCES app/cli_curves_test.cpp)
add_dependencies(cli_curves_test gics)
gics_add_test(cli_decimate_test SOURCES app/cli_decimate_test.cpp)
add_dependencies(cli_decimate_test gics)
gics_add_test(cli_eval_test SOURCES app/cli_eval_test.cpp)
add_dependencies(cli_eval_test gics)
target_compile_definitions(cli_eval_test PRIVATE GICS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gics_add_test(cli_geodesic_test SOURCES app/cli_geodesic_test.cpp)
add_dependencies(cli_geodesic_test gics)
gics_add_test(cli_info_test SOURCES app/cli_info_test.cpp)
add_dependencies(cli_info_test gics)
gics_add_test(cli_info_manifest_test SOURCES app/cli_info_manifest_test.cpp)
add_dependencies(cli_info_manifest_test gics)
gics_add_test(cli_limits_test SOURCES app/cli_limits_test.cpp)
add_dependencies(cli_limits_test gics)
gics_add_test(cli_outputs_test SOURCES app/cli_outputs_test.cpp)
add_dependencies(cli_outputs_test gics)
gics_add_test(cli_path_test SOURCES app/cli_path_test.cpp)
add_dependencies(cli_path_test gics)
gics_add_test(cli_render_test SOURCES app/cli_render_test.cpp)
target_link_libraries(cli_render_test PRIVATE gics::render)
add_dependencies(cli_render_test gics)
gics_add_test(cli_signature_test SOURCES app/cli_signature_test.cpp)
add_dependencies(cli_signature_test gics)
gics_add_test(source_view_test SOURCES app/source_view_test.cpp)
target_link_libraries(source_view_test PRIVATE gics::app)
gics_add_test(mesh_export_test SOURCES app/mesh_export_test.cpp)
target_link_libraries(mesh_export_test PRIVATE gics::app)
gics_add_test(cli_softmap_test SOURCES app/cli_softmap_test.cpp)
add_dependencies(cli_softmap_test gics)

# Hostile files through the CLI (issue #20): mutated meshes of every format through
# `gics info --json`; only acceptances and one-line refusals pass (tests/tools/mutate_meshes.py).
# 300 files in the default run, the issue's 3,000 labelled slow; failing files are kept.
add_test(NAME mutate_meshes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/mutate_meshes.py --gics $<TARGET_FILE:gics>
                 --count 300 --quiet --keep-dir ${CMAKE_CURRENT_BINARY_DIR}/mutate_meshes)
set_tests_properties(mutate_meshes PROPERTIES LABELS fast TIMEOUT 1200)
add_test(NAME mutate_meshes_full
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/mutate_meshes.py --gics $<TARGET_FILE:gics>
                 --count 3000 --keep-dir ${CMAKE_CURRENT_BINARY_DIR}/mutate_meshes_full)
set_tests_properties(mutate_meshes_full PROPERTIES LABELS slow TIMEOUT 10800)

# Structure: core/'s folders include only the folders below them (core/README.md), and the check
# reports each kind of violation on a tree it writes.
add_test(NAME core_layers COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                                  -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreLayers.cmake)
add_test(NAME core_layers_self_test
         COMMAND ${CMAKE_COMMAND} -DSELF_TEST=${CMAKE_CURRENT_BINARY_DIR}/core_layers_fixture
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreLayers.cmake)
set_tests_properties(core_layers core_layers_self_test PROPERTIES LABELS fast)
# Structure: the front ends (app/cli, app/viewer, app/python) share code only through
# app/common/, and CLI11, Qt and pybind11 stay in their front end (app/README.md).
add_test(NAME app_layers COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckAppLayers.cmake)
add_test(NAME app_layers_self_test
         COMMAND ${CMAKE_COMMAND} -DSELF_TEST=${CMAKE_CURRENT_BINARY_DIR}/app_layers_fixture
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckAppLayers.cmake)
set_tests_properties(app_layers app_layers_self_test PROPERTIES LABELS fast)

# Documentation: docs/reference/cli.md is generated from the help texts (scripts/gen-docs) and
# fails here when a help text changed without it.
if(Python3_EXECUTABLE AND NOT GICS_SANITIZE)
  add_test(NAME docs_cli_reference
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/gen-docs --check --gics $<TARGET_FILE:gics>)
  set_tests_properties(docs_cli_reference PROPERTIES LABELS fast)
endif()

# Style: the tree keeps .clang-format's layout (STYLE.md §7).
add_test(NAME clang_format COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-format)
set_tests_properties(clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77)

# app/viewer (QTest): GL-free widgets on the offscreen platform, the window under xvfb-run.
if(GICS_BUILD_VIEWER)
  function(gics_add_viewer_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;COMMAND;ENVIRONMENT" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    set_target_properties(${name} PROPERTIES AUTOMOC ON)
    target_link_libraries(${name} PRIVATE gics_viewer_lib Qt6::Test)
    target_compile_definitions(${name} PRIVATE GICS_RESOURCES="${GICS_RESOURCES}")
    gics_target_options(${name})
    add_test(NAME ${name} COMMAND ${ARG_COMMAND} ${GICS_TEST_PRELOAD_COMMAND} $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES LABELS fast TIMEOUT 300 ENVIRONMENT
                         "XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/viewer_config;${ARG_ENVIRONMENT}")
  endfunction()
  gics_add_viewer_test(viewer_widgets_test SOURCES app/viewer_widgets_test.cpp
                       ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  find_program(XVFB_RUN xvfb-run)
  # --help and --version print and exit without a display (no platform plugin is loaded).
  foreach(_flag help version)
    add_test(NAME viewer_${_flag}_without_display
             COMMAND env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM
                     $<TARGET_FILE:gics-viewer> spot.obj --${_flag})
    set_tests_properties(viewer_${_flag}_without_display PROPERTIES LABELS fast TIMEOUT 60)
  endforeach()
  set_tests_properties(viewer_help_without_display PROPERTIES PASS_REGULAR_EXPRESSION "--screenshot")
  set_tests_properties(viewer_version_without_display PROPERTIES PASS_REGULAR_EXPRESSION "gics-viewer [0-9]")
  if(XVFB_RUN)
    gics_add_viewer_test(viewer_test SOURCES app/viewer_test.cpp
                         COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ENVIRONMENT QT_QPA_PLATFORM=xcb)
    # Where it leaves the screenshots of its measurements, for a look.
    target_compile_definitions(viewer_test PRIVATE GICS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}")
    # No work lost (autosave through a SIGKILL of the real binary, undoable close, the quit
    # question, export folders) and the small things of issue #31 item 6.
    gics_add_viewer_test(viewer_safety_test SOURCES app/viewer_safety_test.cpp
                         COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ENVIRONMENT QT_QPA_PLATFORM=xcb)
    target_compile_definitions(viewer_safety_test PRIVATE GICS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}"
                                                          GICS_VIEWER_EXE="$<TARGET_FILE:gics-viewer>")
    add_dependencies(viewer_safety_test gics-viewer)
    # Five shapes of 3k to 44k vertices from ../shared/data: every shape whole in its cell after
    # every step, and in exports of any aspect (issue #31, items 1 and 2).
    gics_add_viewer_test(viewer_layout_test SOURCES app/viewer_layout_test.cpp
                         COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24" ENVIRONMENT QT_QPA_PLATFORM=xcb)
    target_compile_definitions(viewer_layout_test PRIVATE GICS_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}"
                                                          GICS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Ten minutes of random real events (label slow; in a GICS_SANITIZE build with the viewer
    # it is the issue's sanitizer monkey test): GICS_MONKEY_SECONDS, GICS_MONKEY_SEED.
    # (QtTest's watchdog ends a test function after 5 minutes unless QTEST_FUNCTION_TIMEOUT.)
    gics_add_viewer_test(viewer_monkey_test SOURCES app/viewer_monkey_test.cpp
                         COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24"
                         ENVIRONMENT QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=1400000)
    target_compile_definitions(viewer_monkey_test PRIVATE GICS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_tests_properties(viewer_monkey_test PROPERTIES LABELS slow TIMEOUT 1500)
    # A real session timed (minutes): label slow, out of the default run.
    gics_add_viewer_test(viewer_session_test SOURCES app/viewer_session_test.cpp
                         COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" ENVIRONMENT QT_QPA_PLATFORM=xcb QTEST_FUNCTION_TIMEOUT=2300000)
    target_compile_definitions(viewer_session_test PRIVATE GICS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_tests_properties(viewer_session_test PROPERTIES LABELS slow TIMEOUT 2400)
    # The scripted use of the README: pick, screenshot, quit (exit 1 on any error).
    add_test(NAME viewer_screenshot
             COMMAND ${XVFB_RUN} -a ${GICS_TEST_PRELOAD_COMMAND} $<TARGET_FILE:gics-viewer> --pick spot:v:1000 --plot-overlay
                     --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_screenshot.png --size 320x200 --quit)
    # Crest lines and curve matching, scripted: the layer, crest line 0 of spot as the query.
    add_test(NAME viewer_crest_screenshot
             COMMAND ${XVFB_RUN} -a ${GICS_TEST_PRELOAD_COMMAND} $<TARGET_FILE:gics-viewer> --crest-lines --match-curve spot:0
                     --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_crest.png --size 320x200 --quit)
    set_tests_properties(viewer_crest_screenshot PROPERTIES LABELS fast TIMEOUT 300 ENVIRONMENT
                         "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/viewer_cache;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/viewer_config")
    # Soft map mode, scripted: spot onto itself, vertex 1000's distribution on the copy.
    add_test(NAME viewer_softmap_screenshot
             COMMAND ${XVFB_RUN} -a ${GICS_TEST_PRELOAD_COMMAND} $<TARGET_FILE:gics-viewer> ${GICS_RESOURCES}/meshes/spot.obj
                     ${GICS_RESOURCES}/meshes/spot.obj --soft-map 0:1:1000
                     --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_softmap.png --size 320x200 --quit)
    set_tests_properties(viewer_softmap_screenshot PROPERTIES LABELS fast TIMEOUT 300 ENVIRONMENT
                         "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/viewer_cache;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/viewer_config")
    # A bad --pick is reported and the exit status says so.
    add_test(NAME viewer_bad_pick
             COMMAND ${XVFB_RUN} -a ${GICS_TEST_PRELOAD_COMMAND} $<TARGET_FILE:gics-viewer> --pick spot:v:999999 --quit)
    set_tests_properties(viewer_bad_pick PROPERTIES LABELS fast TIMEOUT 300 WILL_FAIL TRUE
                         ENVIRONMENT "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/viewer_cache;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/viewer_config")
    set_tests_properties(viewer_screenshot PROPERTIES LABELS fast TIMEOUT 300 ENVIRONMENT
                         "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/viewer_cache;XDG_CONFIG_HOME=${CMAKE_CURRENT_BINARY_DIR}/viewer_config")
  else()
    message(STATUS "xvfb-run not found: viewer_test (GL, under xvfb-run) is not registered")
  endif()
endif()

# The Python package (app/python/): pytest, one ctest test a file of tests/python/, the fast
# tests by default and those marked slow under the label slow; and the examples, run as a user
# runs them. Exit code 5 (pytest collected nothing for the marker) counts as skipped.
if(GICS_PYTHON)
  set(GICS_PYTHON_TEST_ENV
      "PYTHONPATH=${GICS_PYTHON_DIR}" "GICS_CLI=$<TARGET_FILE:gics>" "GICS_RESOURCES=${GICS_RESOURCES}"
      "GICS_DATA=${GICS_DATA}" "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/python_cache" "MPLBACKEND=Agg"
      "PYTHONDONTWRITEBYTECODE=1" ${GICS_TEST_PRELOAD})
  file(GLOB GICS_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  if(GICS_SANITIZE)
    # gics.dataset is pure Python over the module the other files test; its Dask worker
    # processes would each carry the preloaded sanitizer runtime for nothing of ours.
    list(FILTER GICS_PYTHON_TESTS EXCLUDE REGEX "test_dataset[_a-z]*[.]py$")
  endif()
  foreach(_test ${GICS_PYTHON_TESTS})
    get_filename_component(_name ${_test} NAME_WE)
    foreach(_kind fast slow)
      set(_marker "not slow")
      set(_suffix "")
      if(_kind STREQUAL "slow")
        set(_marker "slow")
        set(_suffix "_slow")
      endif()
      add_test(NAME python_${_name}${_suffix}
               COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -m ${_marker} ${_test})
      set_tests_properties(python_${_name}${_suffix} PROPERTIES LABELS ${_kind} SKIP_RETURN_CODE 5
                           TIMEOUT 600 ENVIRONMENT "${GICS_PYTHON_TEST_ENV}")
    endforeach()
  endforeach()
  # The installed entry point of gics.dataset runs with the build's interpreter.
  add_test(NAME python_gics_dataset_entry_point
           COMMAND ${CMAKE_BINARY_DIR}/app/python/gics-dataset descriptors --help)
  set_tests_properties(python_gics_dataset_entry_point PROPERTIES LABELS fast
                       PASS_REGULAR_EXPRESSION "--scheduler" ENVIRONMENT "${GICS_PYTHON_TEST_ENV}")
  # Documentation (docs/): the site built with its docstring, reference and link checks, and
  # the code blocks of the guide and the README's tour run as a reader runs them. Not under the sanitizers: they test the
  # documentation, which the plain build has already checked.
  if(NOT GICS_SANITIZE)
    add_test(NAME docs_site COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/build_site.py
                                    --out ${CMAKE_BINARY_DIR}/docs)
    set_tests_properties(docs_site PROPERTIES LABELS fast TIMEOUT 300 SKIP_RETURN_CODE 77
                         ENVIRONMENT "${GICS_PYTHON_TEST_ENV}")
    file(GLOB GICS_GUIDE_PAGES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/guide/*.md)
    add_test(NAME docs_guide COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_guide.py
                                     --build ${CMAKE_BINARY_DIR} --data ${GICS_DATA}
                                     ${PROJECT_SOURCE_DIR}/README.md ${GICS_GUIDE_PAGES})
    set_tests_properties(docs_guide PROPERTIES LABELS fast TIMEOUT 900 ENVIRONMENT
                         "GICS_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/docs_guide_cache")
  endif()
  foreach(_example two_shapes geodesic_field)
    add_test(NAME python_example_${_example}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/${_example}.py
                     --out ${CMAKE_CURRENT_BINARY_DIR}/python_examples)
    set_tests_properties(python_example_${_example} PROPERTIES LABELS fast TIMEOUT 300
                         ENVIRONMENT "${GICS_PYTHON_TEST_ENV}")
  endforeach()
  add_subdirectory(packaging)
endif()
