# SPDX-License-Identifier: MIT
# gics_app: what the CLI and the viewer share — core results turned into render quantities.
add_library(gics_app STATIC common/src/plot_export.cpp common/src/source_view.cpp)
add_library(gics::app ALIAS gics_app)
target_include_directories(gics_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(gics_app PUBLIC gics::core gics::render)
gics_target_options(gics_app)

# gics_scene: the scene `gics render` and `gics figure` draw and the outputs `gics eval` writes, with
# the option parsing, limits and progress bar they rest on; the Python package's gics.render() draws
# the same scene and gics.dataset's eval writes the same outputs.
add_library(gics_scene STATIC
  cli/cli_common.cpp
  cli/eval_outputs.cpp
  cli/output_paths.cpp
  cli/progress_bar.cpp
  cli/render_scene.cpp
  cli/target_map.cpp
  cli/work_limits.cpp
)
target_include_directories(gics_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(gics_scene PUBLIC gics::core gics::app CLI11::CLI11 nlohmann_json::nlohmann_json)
gics_target_options(gics_scene)

add_executable(gics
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
  cli/render_command.cpp
  cli/signature_command.cpp
  cli/softmap_command.cpp
  cli/stability_command.cpp
)
target_link_libraries(gics PRIVATE gics_scene nlohmann_json::nlohmann_json)
gics_target_options(gics)
target_compile_definitions(gics PRIVATE GICS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-eval")

if(GICS_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
if(GICS_PYTHON)
  add_subdirectory(python)
endif()
