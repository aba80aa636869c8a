# SPDX-License-Identifier: MIT
# The `gics` Python package: the _gics extension (pybind11) over gics_core, gics_render and
# gics_app (the front ends' shared layer: the scene of `gics render`, the outputs of `gics
# eval`), and the pure-Python layer in gics/. Assembled in build/python/gics/ so
# that PYTHONPATH=build/python imports it from the build; `cmake --install` puts it into
# PREFIX/${GICS_PYTHON_INSTALL_DIR}.
set(GICS_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the built gics package is")
set(GICS_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE PATH "Where `cmake --install` puts the gics package, relative to the prefix")

pybind11_add_module(_gics MODULE NO_EXTRAS
  src/bind_applications.cpp
  src/bind_baselines.cpp
  src/bind_evaluation.cpp
  src/bind_evaluation_records.cpp
  src/bind_geodesic.cpp
  src/bind_mesh.cpp
  src/bind_render.cpp
  src/bind_sampled_map.cpp
  src/bind_signature.cpp
  src/conversions.cpp
  src/module.cpp
  src/python_call.cpp
)
target_link_libraries(_gics PRIVATE gics::core gics::render gics::app)
gics_target_options(_gics)
set_target_properties(_gics PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GICS_PYTHON_DIR}/gics)

file(GLOB_RECURSE GICS_PYTHON_SOURCES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/gics/*.py)
set(_copied "")
foreach(_name ${GICS_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${GICS_PYTHON_DIR}/${_name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${_name} ${GICS_PYTHON_DIR}/${_name}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_name} VERBATIM)
  list(APPEND _copied ${GICS_PYTHON_DIR}/${_name})
endforeach()
add_custom_target(gics_python ALL DEPENDS ${_copied} _gics)

install(TARGETS _gics LIBRARY DESTINATION ${GICS_PYTHON_INSTALL_DIR}/gics)
foreach(_name ${GICS_PYTHON_SOURCES})
  get_filename_component(_folder ${_name} DIRECTORY)
  install(FILES ${_name} DESTINATION ${GICS_PYTHON_INSTALL_DIR}/${_folder})
endforeach()
# gics-dataset: `python3 -m gics.dataset` for the interpreter the module is built for.
configure_file(gics-dataset.in ${CMAKE_CURRENT_BINARY_DIR}/gics-dataset @ONLY)
install(PROGRAMS ${CMAKE_CURRENT_BINARY_DIR}/gics-dataset DESTINATION bin)
