# SPDX-License-Identifier: MIT
# gics::render: OpenGL 3.3 core through libepoxy (DESIGN.md §1). Shaders and colormap tables are
# embedded at build time into generated sources in the build tree.
include(GicsEmbedFiles)

set(_shaders
  colormap.glsl curve.frag curve.geom curve.vert isoline.glsl lighting.glsl mesh.frag mesh.geom
  mesh.vert pick.frag point.frag point.geom point.vert)
list(TRANSFORM _shaders PREPEND ${PROJECT_SOURCE_DIR}/shaders/)
set(_colormaps coolwarm.csv grey.csv magma.csv turbo.csv viridis.csv)
list(TRANSFORM _colormaps PREPEND ${PROJECT_SOURCE_DIR}/resources/colormaps/)
gics_embed_files(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp NAME kShaderFiles FILES ${_shaders})
gics_embed_files(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_colormaps.cpp NAME kColormapFiles FILES ${_colormaps})
# The overlay font: DejaVu Sans from Debian's fonts-dejavu-core (scripts/setup installs it).
find_file(GICS_OVERLAY_FONT DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu NO_DEFAULT_PATH)
if(NOT GICS_OVERLAY_FONT)
  message(FATAL_ERROR "DejaVuSans.ttf not found: install fonts-dejavu-core (scripts/setup), or "
                      "pass -DGICS_OVERLAY_FONT=/path/to/DejaVuSans.ttf")
endif()
gics_embed_binary(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_font.cpp NAME kOverlayFont FILE ${GICS_OVERLAY_FONT})

add_library(gics_render STATIC
  src/camera.cpp
  src/colormap.cpp
  src/context.cpp
  src/egl_context.cpp
  src/font.cpp
  src/glfw_context.cpp
  src/gl_program.cpp
  src/gpu_shape.cpp
  src/image.cpp
  src/layout.cpp
  src/overlay.cpp
  src/plot_axes.cpp
  src/renderer.cpp
  src/scene.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_colormaps.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_font.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
)
add_library(gics::render ALIAS gics_render)
target_include_directories(gics_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gics_render PUBLIC gics::core glm::glm
                                  PRIVATE PkgConfig::EPOXY PkgConfig::GLFW PkgConfig::IMGUI PkgConfig::STB ${CMAKE_DL_LIBS})
gics_target_options(gics_render)
