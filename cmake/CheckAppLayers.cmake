# SPDX-License-Identifier: MIT
# The rule of app/: front ends share code only through app/common/ (ctest: app_layers,
# app_layers_self_test).
#
#   cmake -DROOT=<repository> -P CheckAppLayers.cmake       fails listing every include that
#                                                            breaks the rule
#   cmake -DSELF_TEST=<scratch dir> -P CheckAppLayers.cmake  fails unless the check, run on a
#                                                            small tree it writes, reports
#                                                            exactly that tree's violations
#
# app/ holds four parts: common/ (the library gics::app) and the front ends cli/, viewer/ and
# python/. Each part's README.md has a "May include:" line naming, in backticks, what its C++
# files may include besides the standard library, Eigen, GLM and nlohmann-json:
#   `core`      "gics/core/…"    headers of core/include/
#   `render`    "gics/render/…"  headers of render/include/
#   `common`    "gics/app/…"     headers of app/common/include/
#   `CLI11`     <CLI/…>
#   `Qt`        <Q…>, <Qt…/…>
#   `pybind11`  <pybind11/…>, <Python.h>
# That line is the rule, so the documentation and the check cannot drift apart. A quoted
# include is resolved as the compiler does: beside the including file first; one that
# resolves into (or is only found in) another part is refused, and so is one found nowhere
# — that is how one front end reached another's headers through an include path
# (bind_render.cpp's "render_scene.h" of app/cli/). Raw GL (<epoxy/…>, <GL/…>, <EGL/…>,
# <GLFW/…>) is refused everywhere in app/ (DESIGN.md §1: gl* calls live only in render/).
# In CMake, a part's CMakeLists.txt (and common's target in app/CMakeLists.txt) may link
# CLI11, Qt or pybind11 only where its rule names them.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/GicsRuleCheck.cmake)

set(GICS_APP_PARTS common cli viewer python)
set(GICS_APP_VOCABULARY core render common CLI11 Qt pybind11)

# gics_check_app_layers(ROOT OUT_VIOLATIONS): the list of violations in ROOT's app/.
function(gics_check_app_layers root out)
  set(violations "")
  set(app "${root}/app")
  foreach(part IN LISTS GICS_APP_PARTS)
    set(readme "${app}/${part}/README.md")
    if(NOT EXISTS "${readme}")
      list(APPEND violations "app/${part}/README.md: missing (it states the part's rule)")
      set(allowed_${part} "")
      continue()
    endif()
    gics_read_rule("${readme}" allowed has_rule)
    if(NOT has_rule)
      list(APPEND violations "app/${part}/README.md: no 'May include:' line")
    endif()
    foreach(name IN LISTS allowed)
      if(name IN_LIST GICS_APP_PARTS AND NOT name STREQUAL "common")
        list(APPEND violations
             "app/${part}/README.md: may include `${name}`: front ends never include each other")
      elseif(NOT name IN_LIST GICS_APP_VOCABULARY)
        list(APPEND violations "app/${part}/README.md: may include `${name}`, which is unknown")
      endif()
    endforeach()
    set(allowed_${part} "${allowed}")
  endforeach()

  file(GLOB_RECURSE files LIST_DIRECTORIES false "${app}/*.h" "${app}/*.cpp")
  foreach(file IN LISTS files)
    file(RELATIVE_PATH rel "${root}" "${file}")
    if(NOT rel MATCHES "^app/([^/]+)/")
      list(APPEND violations "${rel}: in no part of app/")
      continue()
    endif()
    set(self "${CMAKE_MATCH_1}")
    if(NOT self IN_LIST GICS_APP_PARTS)
      list(APPEND violations "${rel}: in no part of app/ (${self}/)")
      continue()
    endif()
    get_filename_component(here "${file}" DIRECTORY)
    gics_includes_of("${file}" includes)
    foreach(line IN LISTS includes)
      string(SUBSTRING "${line}" 1 -1 name)
      set(needs "")
      set(header "")
      if(name MATCHES "^gics/core/")
        set(needs core)
        set(header "${root}/core/include/${name}")
      elseif(name MATCHES "^gics/render/")
        set(needs render)
        set(header "${root}/render/include/${name}")
      elseif(name MATCHES "^gics/app/")
        set(needs common)
        set(header "${app}/common/include/${name}")
      elseif(name MATCHES "^gics/")
        list(APPEND violations "${rel}: includes ${name}, which is no header of core, render or common")
        continue()
      elseif(name MATCHES "^CLI/")
        set(needs CLI11)
      elseif(name MATCHES "^pybind11/" OR name STREQUAL "Python.h")
        set(needs pybind11)
      elseif(name MATCHES "^(Q[A-Za-z0-9]*|Qt[A-Za-z0-9]*/.*)$")
        set(needs Qt)
      elseif(name MATCHES "^(epoxy|GL|EGL|GLFW)/")
        list(APPEND violations "${rel}: includes ${name}: raw GL lives only in render/")
        continue()
      elseif(line MATCHES "^\"")
        # Beside the including file (or a path relative to it), as the compiler looks first.
        get_filename_component(beside "${here}/${name}" ABSOLUTE)
        if(EXISTS "${beside}" AND NOT IS_DIRECTORY "${beside}")
          file(RELATIVE_PATH target "${app}" "${beside}")
          if(target MATCHES "^([^/]+)/" AND NOT CMAKE_MATCH_1 STREQUAL self)
            list(APPEND violations "${rel}: includes \"${name}\" of app/${CMAKE_MATCH_1}/: front ends share code only through app/common/")
          endif()
          continue()
        endif()
        set(owner "")
        foreach(other IN LISTS GICS_APP_PARTS)
          file(GLOB_RECURSE found LIST_DIRECTORIES false "${app}/${other}/*/${name}"
               "${app}/${other}/${name}")
          if(found AND NOT other STREQUAL self)
            set(owner "${other}")
            break()
          endif()
        endforeach()
        if(owner)
          list(APPEND violations "${rel}: includes \"${name}\" of app/${owner}/: front ends share code only through app/common/")
        else()
          list(APPEND violations "${rel}: includes \"${name}\", which is no header beside it")
        endif()
        continue()
      else()
        continue()  # the standard library, Eigen, GLM, nlohmann-json, stb, imgui
      endif()
      if(header AND NOT EXISTS "${header}")
        list(APPEND violations "${rel}: includes ${name}, which does not exist")
      elseif(NOT needs STREQUAL self AND NOT needs IN_LIST allowed_${self})
        string(REPLACE ";" ", " may "${allowed_${self}}")
        list(APPEND violations "${rel}: ${self}/ includes ${name}, a ${needs} header (may include: ${may})")
      endif()
    endforeach()
  endforeach()

  # CMake: what a part links. common's target lives in app/CMakeLists.txt.
  foreach(part IN LISTS GICS_APP_PARTS)
    set(cmake_text "")
    if(EXISTS "${app}/${part}/CMakeLists.txt")
      file(READ "${app}/${part}/CMakeLists.txt" cmake_text)
    endif()
    if(part STREQUAL "common" AND EXISTS "${app}/CMakeLists.txt")
      file(READ "${app}/CMakeLists.txt" top)
      string(REGEX MATCHALL "target_link_libraries\\(gics_app[^)]*\\)" cmake_text "${top}")
    endif()
    foreach(library IN ITEMS CLI11 Qt pybind11)
      set(pattern "${library}::")
      if(library STREQUAL "Qt")
        set(pattern "Qt6::")
      elseif(library STREQUAL "pybind11")
        set(pattern "pybind11")
      endif()
      string(FIND "${cmake_text}" "${pattern}" at)
      if(NOT at EQUAL -1 AND NOT library IN_LIST allowed_${part})
        list(APPEND violations "app/${part}: its CMake links ${library}, which its rule does not name")
      endif()
    endforeach()
  endforeach()
  set(${out} "${violations}" PARENT_SCOPE)
endfunction()

# The self-test's tree: each kind of violation once, and allowed includes that must not be
# reported.
function(gics_write_app_fixture root)
  file(REMOVE_RECURSE "${root}")
  file(WRITE "${root}/core/include/gics/core/mesh/mesh.h" "\n")
  file(WRITE "${root}/render/include/gics/render/scene.h" "\n")
  file(WRITE "${root}/app/common/README.md" "Common.\n\nMay include: `core`, `render`.\n")
  file(WRITE "${root}/app/cli/README.md" "CLI.\n\nMay include: `core`, `render`, `common`, `CLI11`.\n")
  file(WRITE "${root}/app/viewer/README.md" "Viewer.\n\nMay include: `core`, `common`, `Qt`, `cli`.\n")
  file(WRITE "${root}/app/python/README.md" "Python.\n\nMay include: `core`, `common`, `pybind11`.\n")
  file(WRITE "${root}/app/common/include/gics/app/scene.h"
       "#include \"gics/core/mesh/mesh.h\"\n#include \"gics/render/scene.h\"\n#include <vector>\n")
  file(WRITE "${root}/app/common/src/scene.cpp"
       "#include \"gics/app/scene.h\"\n#include <CLI/CLI.hpp>\n#include \"gics/app/missing.h\"\n")
  file(WRITE "${root}/app/cli/options.h" "#include <CLI/CLI.hpp>\n#include \"gics/app/scene.h\"\n")
  file(WRITE "${root}/app/cli/main.cpp"
       "#include \"options.h\"\n#include <QString>\n#include <epoxy/gl.h>\n")
  file(WRITE "${root}/app/viewer/window.cpp"
       "#include <QWidget>\n#include \"../cli/options.h\"\n#include \"gics/render/scene.h\"\n")
  file(WRITE "${root}/app/python/src/bindings.h" "#include <pybind11/pybind11.h>\n")
  file(WRITE "${root}/app/python/src/bind.cpp"
       "#include \"bindings.h\"\n#include \"options.h\"\n#include \"nowhere.h\"\n#include \"gics/core/mesh/mesh.h\"\n")
  file(WRITE "${root}/app/stray.cpp" "\n")
  file(WRITE "${root}/app/CMakeLists.txt"
       "target_link_libraries(gics_app PUBLIC gics::core CLI11::CLI11)\ntarget_link_libraries(gics PRIVATE CLI11::CLI11)\n")
  file(WRITE "${root}/app/python/CMakeLists.txt" "target_link_libraries(_gics PRIVATE Qt6::Core)\n")
endfunction()

if(DEFINED SELF_TEST)
  gics_write_app_fixture("${SELF_TEST}")
  gics_check_app_layers("${SELF_TEST}" found)
  set(expected
      "app/viewer/README.md: may include `cli`: front ends never include each other"
      "app/common/src/scene.cpp: common/ includes CLI/CLI.hpp, a CLI11 header (may include: core, render)"
      "app/common/src/scene.cpp: includes gics/app/missing.h, which does not exist"
      "app/cli/main.cpp: cli/ includes QString, a Qt header (may include: core, render, common, CLI11)"
      "app/cli/main.cpp: includes epoxy/gl.h: raw GL lives only in render/"
      "app/viewer/window.cpp: includes \"../cli/options.h\" of app/cli/: front ends share code only through app/common/"
      "app/viewer/window.cpp: viewer/ includes gics/render/scene.h, a render header (may include: core, common, Qt, cli)"
      "app/python/src/bind.cpp: includes \"options.h\" of app/cli/: front ends share code only through app/common/"
      "app/python/src/bind.cpp: includes \"nowhere.h\", which is no header beside it"
      "app/stray.cpp: in no part of app/"
      "app/common: its CMake links CLI11, which its rule does not name"
      "app/python: its CMake links Qt, which its rule does not name")
  gics_count_report_errors(expected found failures)
  # The same tree without its violations passes.
  file(WRITE "${SELF_TEST}/app/viewer/README.md" "Viewer.\n\nMay include: `core`, `render`, `common`, `Qt`.\n")
  file(WRITE "${SELF_TEST}/app/common/src/scene.cpp" "#include \"gics/app/scene.h\"\n")
  file(WRITE "${SELF_TEST}/app/cli/main.cpp" "#include \"options.h\"\n")
  file(WRITE "${SELF_TEST}/app/viewer/window.cpp" "#include <QWidget>\n#include \"gics/render/scene.h\"\n")
  file(WRITE "${SELF_TEST}/app/python/src/bind.cpp" "#include \"bindings.h\"\n#include \"gics/core/mesh/mesh.h\"\n")
  file(REMOVE "${SELF_TEST}/app/stray.cpp")
  file(WRITE "${SELF_TEST}/app/CMakeLists.txt" "target_link_libraries(gics_app PUBLIC gics::core)\ntarget_link_libraries(gics PRIVATE CLI11::CLI11)\n")
  file(WRITE "${SELF_TEST}/app/python/CMakeLists.txt" "target_link_libraries(_gics PRIVATE gics::app)\n")
  gics_check_app_layers("${SELF_TEST}" clean)
  foreach(v IN LISTS clean)
    message("reported on a clean tree: ${v}")
    math(EXPR failures "${failures} + 1")
  endforeach()
  if(failures GREATER 0)
    message(FATAL_ERROR "app layer check self-test: ${failures} wrong")
  endif()
  list(LENGTH expected n)
  message("app layer check self-test: all ${n} violations reported, none on the clean tree")
elseif(DEFINED ROOT)
  gics_check_app_layers("${ROOT}" found)
  if(found)
    list(LENGTH found n)
    foreach(v IN LISTS found)
      message("${v}")
    endforeach()
    message(FATAL_ERROR "${n} violation(s) of app/'s rule (app/*/README.md)")
  endif()
  message("app/: the front ends share code only through app/common/")
else()
  message(FATAL_ERROR "usage: cmake -DROOT=<repository> -P CheckAppLayers.cmake, or -DSELF_TEST=<dir>")
endif()
