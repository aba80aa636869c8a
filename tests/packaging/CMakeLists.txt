# SPDX-License-Identifier: MIT
# Packaging: `pip install .` into a fresh virtual environment from this build folder (no
# recompiling: GICS_CMAKE_BUILD_DIR), used from outside the tree, then uninstalled; and
# `cmake --install` into the folders the interpreter searches. Not under the sanitizers: the
# extension would need their runtime preloaded, and the plain build has checked the packaging.
if(GICS_SANITIZE)
  return()
endif()
add_test(NAME python_pip_install
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_pip_install.py
                 --source ${PROJECT_SOURCE_DIR} --build ${CMAKE_BINARY_DIR})
# About 15 s on a built tree; longer only when pip's `cmake --build` finds the build out of date.
set_tests_properties(python_pip_install PROPERTIES LABELS fast TIMEOUT 900 SKIP_RETURN_CODE 77)
