# SPDX-License-Identifier: MIT
# Every third-party dependency is found here, from Debian packages (installed by scripts/setup).
#   libeigen3-dev      Eigen 3.4         numerics: dense and sparse matrices
#   libopenmesh-dev    OpenMesh 9        halfedge meshes, PLY/STL readers
#   libsuitesparse-dev CHOLMOD           supernodal sparse Cholesky (heat method)
#   libspectra-dev     Spectra 1.0       shift-invert Lanczos: Laplace–Beltrami eigenpairs (WKS, HKS)
#   libtbb-dev         oneTBB            parallel loops over sources
#   libcli11-dev       CLI11 2           command-line parsing of `gics`
#   nlohmann-json3-dev nlohmann_json 3   JSON output
#   libgtest-dev       GoogleTest        tests (GICS_BUILD_TESTS)
#   libbenchmark-dev   Google Benchmark  benchmarks (GICS_BUILD_BENCH)
#   libcgal-dev        CGAL 5.5          the peer the benchmarks race; the exact solver's tests
#                                        check against its Surface_mesh_shortest_path
# The renderer (gics::render, `gics render`):
#   libepoxy-dev       libepoxy          GL and EGL function loading
#   libegl-dev + Mesa  EGL surfaceless   headless rendering with no X server
#   libglfw3-dev       GLFW 3            the fallback context: a hidden window
#   libglm-dev         GLM               camera matrices, projections, picking rays
#   libimgui-dev       Dear ImGui 1.86   overlays (colorbar, labels, plots) drawn into the frame
#   libstb-dev         stb               PNG writing and reading
# The viewer (GICS_BUILD_VIEWER):
#   qt6-base-dev       Qt 6              main window, docks, dialogs, settings, QTest
# The Python package (GICS_BUILD_PYTHON):
#   pybind11-dev       pybind11 2.10     the _gics extension module
#   python3-dev        Python 3 headers  (Development.Module)
#   python3-numpy      numpy             arrays in and out, without copies
#   python3-pytest     pytest            its tests (tests/python/)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
if(NOT TARGET OpenMeshCore)
  message(FATAL_ERROR "OpenMesh found but its OpenMeshCore target is missing; install libopenmesh-dev")
endif()
find_package(TBB REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Debian's SuiteSparse 5 ships no CMake package: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(gics_cholmod INTERFACE)
target_include_directories(gics_cholmod SYSTEM INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(gics_cholmod INTERFACE ${CHOLMOD_LIBRARY})
add_library(SuiteSparse::CHOLMOD ALIAS gics_cholmod)

# Spectra is header-only and Debian ships no CMake package for it: find its headers.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)
add_library(gics_spectra INTERFACE)
target_include_directories(gics_spectra SYSTEM INTERFACE ${SPECTRA_INCLUDE_DIR})
target_link_libraries(gics_spectra INTERFACE Eigen3::Eigen)
add_library(Spectra::Spectra ALIAS gics_spectra)

find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glm REQUIRED)
# The headers of these are not ours to keep warning-free.
foreach(_target PkgConfig::EPOXY PkgConfig::GLFW PkgConfig::IMGUI PkgConfig::STB)
  get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(_dirs)
    set_target_properties(${_target} PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_dirs}")
  endif()
endforeach()
if(GICS_BUILD_VIEWER)
  find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGLWidgets Concurrent Test)
endif()
if(GICS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GICS_BUILD_TESTS OR GICS_BUILD_BENCH)
  find_package(CGAL REQUIRED)
endif()
if(GICS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# The Python package: GICS_PYTHON is the decision (AUTO: when everything is found). Debian's
# pybind11 and numpy are built for Debian's interpreter, so that one is preferred over whatever
# `python3` comes first on PATH (pyenv, a virtualenv); -DPython3_EXECUTABLE=... overrides it.
set(GICS_PYTHON OFF)
if(NOT GICS_BUILD_PYTHON STREQUAL "OFF")
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  if(GICS_BUILD_PYTHON STREQUAL "AUTO")
    find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
    if(Python3_FOUND)
      find_package(pybind11 2.6 CONFIG QUIET)
    endif()
    if(Python3_FOUND AND pybind11_FOUND)
      set(GICS_PYTHON ON)
    else()
      message(STATUS "gics Python package: off (needs python3-dev, python3-numpy and pybind11-dev; "
                     "scripts/setup installs them)")
    endif()
  else()
    find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
    find_package(pybind11 2.6 CONFIG REQUIRED)
    set(GICS_PYTHON ON)
  endif()
endif()
if(GICS_PYTHON)
  message(STATUS "gics Python package: on, for ${Python3_EXECUTABLE} (${Python3_VERSION})")
  # The extension links the static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
