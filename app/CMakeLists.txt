# SPDX-License-Identifier: MIT
# gics_app (app/common/): what the front ends share, so that the CLI, the viewer and the Python
# package draw the same scene and write the same files from core results: the scene of
# `gics render` and `gics figure` (and gics.render()), the outputs of `gics eval` (and
# gics.dataset's eval), target maps, work limits, output-path checks, the typed options, the
# source view and the plot export. No CLI11, no Qt, no pybind11 (the app_layers test).
add_library(gics_app STATIC
  common/src/eval_outputs.cpp
  common/src/mesh_export.cpp
  common/src/output_paths.cpp
  common/src/plot_export.cpp
  common/src/render_scene.cpp
  common/src/signature_flags.cpp
  common/src/source_view.cpp
  common/src/target_map.cpp
  common/src/work_limits.cpp
)
add_library(gics::app ALIAS gics_app)
target_include_directories(gics_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(gics_app PUBLIC gics::core gics::render nlohmann_json::nlohmann_json)
gics_target_options(gics_app)

# gics: command-line parsing (CLI11) and one *_command.cpp per command, over gics_app.
add_executable(gics
  cli/cli_common.cpp
  cli/crest_lines_command.cpp
  cli/curve_files.cpp
  cli/decimate_command.cpp
  cli/descriptors_command.cpp
  cli/distance_map_command.cpp
  cli/eval_command.cpp
  cli/figure_command.cpp
  cli/geodesic_command.cpp
  cli/info_command.cpp
  cli/isocontours_command.cpp
  cli/main.cpp
  cli/match_curves_command.cpp
  cli/path_command.cpp
  cli/progress_bar.cpp
  cli/render_command.cpp
  cli/signature_command.cpp
  cli/softmap_command.cpp
  cli/stability_command.cpp
)
target_link_libraries(gics PRIVATE gics::app CLI11::CLI11 nlohmann_json::nlohmann_json)
gics_target_options(gics)
target_compile_definitions(gics PRIVATE GICS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-eval"
                                        GICS_VERSION="${PROJECT_VERSION}")
install(TARGETS gics RUNTIME DESTINATION bin)

if(GICS_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
if(GICS_PYTHON)
  add_subdirectory(python)
endif()
