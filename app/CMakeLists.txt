# SPDX-License-Identifier: MIT
add_executable(gics
  cli/cli_common.cpp
  cli/decimate_command.cpp
  cli/descriptors_command.cpp
  cli/distance_map_command.cpp
  cli/eval_command.cpp
  cli/geodesic_command.cpp
  cli/info_command.cpp
  cli/isocontours_command.cpp
  cli/main.cpp
  cli/progress_bar.cpp
  cli/signature_command.cpp
  cli/stability_command.cpp
)
target_link_libraries(gics PRIVATE gics::core CLI11::CLI11 nlohmann_json::nlohmann_json)
gics_target_options(gics)
target_compile_definitions(gics PRIVATE GICS_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot-eval")

if(GICS_BUILD_VIEWER)
  message(FATAL_ERROR "GICS_BUILD_VIEWER: gics-viewer is not part of this version yet")
endif()
