# SPDX-License-Identifier: MIT
# gics-viewer: the Qt6 shell (DESIGN.md §5). Everything but main() is a library, so the QTest
# suites drive the same windows the program shows.
set(CMAKE_AUTOMOC ON)
add_library(gics_viewer_lib STATIC
  export_dialog.cpp
  histogram_widget.cpp
  lazy_solver.cpp
  main_window.cpp
  main_window_autosave.cpp
  main_window_data.cpp
  main_window_docks.cpp
  main_window_export.cpp
  main_window_files.cpp
  main_window_menus.cpp
  main_window_tools.cpp
  matches_table.cpp
  parameters_dock.cpp
  params_io.cpp
  plot_widget.cpp
  session.cpp
  session_crest_lines.cpp
  session_descriptors.cpp
  session_file.cpp
  session_heatmaps.cpp
  session_paths.cpp
  session_scene.cpp
  session_soft_map.cpp
  session_source.cpp
  shape_row.cpp
  sketch.cpp
  viewer_state.cpp
  viewport.cpp
)
target_include_directories(gics_viewer_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gics_viewer_lib PUBLIC gics::core gics::render gics::app Qt6::Widgets Qt6::OpenGLWidgets
                                             Qt6::Concurrent)
gics_target_options(gics_viewer_lib)

add_executable(gics-viewer main.cpp)
target_link_libraries(gics-viewer PRIVATE gics_viewer_lib)
target_compile_definitions(gics-viewer PRIVATE GICS_VIEWER_RESOURCES="${GICS_RESOURCES}"
                                               GICS_VERSION="${PROJECT_VERSION}")
gics_target_options(gics-viewer)
install(TARGETS gics-viewer RUNTIME DESTINATION bin)
