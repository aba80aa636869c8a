# SPDX-License-Identifier: MIT
# The include order of core/'s folders, checked (ctest: core_layers, core_layers_self_test).
#
#   cmake -DROOT=<repository> -P CheckCoreLayers.cmake       fails listing every include that
#                                                             breaks the order
#   cmake -DSELF_TEST=<scratch dir> -P CheckCoreLayers.cmake  fails unless the check, run on a
#                                                             small tree it writes, reports
#                                                             exactly that tree's violations
#
# Each folder of core/include/gics/core/ has a README.md whose "May include:" line names, in
# backticks, the other folders its headers and sources (core/src/<folder>/) may include; that
# line is the rule, so the documentation and the check cannot drift apart. An include is
# resolved as the compiler does: "gics/core/<folder>/x.h" is a public header, "<folder>/x.h" a
# private one in core/src/, "x.h" a private one beside the including file. Also refused: a
# header that does not exist (an old flat path such as "gics/core/mesh.h"), a file outside the
# folders, render/ or app/ headers, GL and Qt headers (DESIGN.md §1), a tests/core/ folder
# that mirrors no folder of the core, and a tests/core/ test file that no target builds.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/GicsRuleCheck.cmake)

# gics_check_core_layers(ROOT OUT_VIOLATIONS): the list of violations in ROOT's core/.
function(gics_check_core_layers root out)
  set(violations "")
  set(inc "${root}/core/include/gics/core")
  set(src "${root}/core/src")
  file(GLOB readmes LIST_DIRECTORIES false "${inc}/*/README.md")
  set(folders "")
  foreach(readme IN LISTS readmes)
    get_filename_component(dir "${readme}" DIRECTORY)
    get_filename_component(folder "${dir}" NAME)
    list(APPEND folders "${folder}")
    gics_read_rule("${readme}" allowed has_rule)
    if(NOT has_rule)
      list(APPEND violations "core/include/gics/core/${folder}/README.md: no 'May include:' line")
    endif()
    set(allowed_${folder} "${allowed}")
  endforeach()
  if(NOT folders)
    set(${out} "core/include/gics/core: no folder has a README.md with its rule" PARENT_SCOPE)
    return()
  endif()
  foreach(folder IN LISTS folders)
    foreach(other IN LISTS allowed_${folder})
      if(NOT other IN_LIST folders)
        list(APPEND violations "${folder}/README.md: may include `${other}`, which is no folder")
      endif()
    endforeach()
  endforeach()

  file(GLOB_RECURSE files LIST_DIRECTORIES false "${inc}/*.h" "${src}/*.h" "${src}/*.cpp")
  foreach(file IN LISTS files)
    file(RELATIVE_PATH rel "${root}" "${file}")
    if(file MATCHES "^${inc}/([^/]+)/[^/]+$")
      set(self "${CMAKE_MATCH_1}")
    elseif(file MATCHES "^${src}/([^/]+)/[^/]+$")
      set(self "${CMAKE_MATCH_1}")
    else()
      list(APPEND violations "${rel}: in no folder of the core")
      continue()
    endif()
    if(NOT self IN_LIST folders)
      list(APPEND violations "${rel}: ${self}/ has no README.md with its rule")
      continue()
    endif()
    get_filename_component(here "${file}" DIRECTORY)
    gics_includes_of("${file}" includes)
    foreach(line IN LISTS includes)
      string(SUBSTRING "${line}" 1 -1 name)
      set(target "")
      if(name MATCHES "^gics/core/")
        if(NOT EXISTS "${root}/core/include/${name}" OR NOT name MATCHES "^gics/core/([^/]+)/[^/]+\\.h$")
          list(APPEND violations "${rel}: includes ${name}, which does not exist")
          continue()
        endif()
        set(target "${CMAKE_MATCH_1}")
      elseif(name MATCHES "^gics/")
        list(APPEND violations "${rel}: includes ${name}: the core includes only its own headers")
        continue()
      elseif(name MATCHES "^(Q[A-Za-z]*|GL|GLFW|EGL|epoxy|imgui)(/|$)" OR name MATCHES "^Q[A-Z]")
        list(APPEND violations "${rel}: includes ${name}: no GL or Qt in the core")
        continue()
      elseif(line MATCHES "^\"")
        if(name MATCHES "^([^/]+)/[^/]+\\.h$" AND EXISTS "${src}/${name}")
          set(target "${CMAKE_MATCH_1}")
        elseif(NOT name MATCHES "/" AND EXISTS "${here}/${name}")
          set(target "${self}")
        else()
          list(APPEND violations "${rel}: includes \"${name}\", which is no header of the core")
          continue()
        endif()
      else()
        continue()  # a system or third-party header
      endif()
      if(NOT target STREQUAL self AND NOT target IN_LIST allowed_${self})
        string(REPLACE ";" ", " may "${allowed_${self}}")
        if(may STREQUAL "")
          set(may "no other folder")
        endif()
        list(APPEND violations "${rel}: ${self}/ includes ${name} of ${target}/ (may include: ${may})")
      endif()
    endforeach()
  endforeach()

  file(GLOB test_dirs LIST_DIRECTORIES true "${root}/tests/core/*")
  foreach(dir IN LISTS test_dirs)
    get_filename_component(name "${dir}" NAME)
    if(IS_DIRECTORY "${dir}" AND NOT name IN_LIST folders)
      list(APPEND violations "tests/core/${name}: mirrors no folder of the core")
    endif()
  endforeach()
  # A test file that no gics_add_test() builds never runs (tests/core/mesh_test.cpp did not).
  set(registry "")
  if(EXISTS "${root}/tests/CMakeLists.txt")
    file(READ "${root}/tests/CMakeLists.txt" registry)
  endif()
  file(GLOB_RECURSE tests LIST_DIRECTORIES false "${root}/tests/core/*_test.cpp")
  foreach(test IN LISTS tests)
    file(RELATIVE_PATH rel "${root}/tests" "${test}")
    string(FIND "${registry}" "SOURCES ${rel}" at)
    if(at EQUAL -1)
      list(APPEND violations "tests/${rel}: built by no gics_add_test() in tests/CMakeLists.txt")
    endif()
  endforeach()
  set(${out} "${violations}" PARENT_SCOPE)
endfunction()

# The self-test's tree: three folders, each kind of violation once, and allowed includes that
# must not be reported.
function(gics_write_layer_fixture root)
  file(REMOVE_RECURSE "${root}")
  set(inc "${root}/core/include/gics/core")
  set(src "${root}/core/src")
  file(WRITE "${inc}/low/README.md" "Low.\n\nMay include: no other folder.\n")
  file(WRITE "${inc}/mid/README.md" "Mid.\n\nMay include: `low`.\n")
  file(WRITE "${inc}/high/README.md" "High.\n\nMay include: `low`, `mid`.\n")
  file(WRITE "${inc}/low/a.h" "#include <vector>\n")
  file(WRITE "${inc}/mid/b.h" "#include \"gics/core/low/a.h\"\n")
  file(WRITE "${inc}/high/c.h" "#include \"gics/core/mid/b.h\"\n#include \"gics/core/low/a.h\"\n")
  file(WRITE "${src}/low/hidden.h" "\n")
  file(WRITE "${src}/low/a.cpp" "#include \"hidden.h\"\n#include \"gics/core/mid/b.h\"\n")
  file(WRITE "${src}/mid/b.cpp" "#include \"low/hidden.h\"\n#include \"high/secret.h\"\n")
  file(WRITE "${src}/high/secret.h" "#include <QString>\n")
  file(WRITE "${src}/high/c.cpp"
       "#  include \"gics/core/c.h\"\n#include \"gics/render/renderer.h\"\n#include \"nowhere.h\"\n")
  file(WRITE "${src}/stray.cpp" "\n")
  file(MAKE_DIRECTORY "${root}/tests/core/old")
  file(WRITE "${root}/tests/core/low/a_test.cpp" "\n")
  file(WRITE "${root}/tests/core/low/forgotten_test.cpp" "\n")
  file(WRITE "${root}/tests/CMakeLists.txt" "gics_add_test(a_test SOURCES core/low/a_test.cpp)\n")
endfunction()

if(DEFINED SELF_TEST)
  gics_write_layer_fixture("${SELF_TEST}")
  gics_check_core_layers("${SELF_TEST}" found)
  set(expected
      "core/src/low/a.cpp: low/ includes gics/core/mid/b.h of mid/ (may include: no other folder)"
      "core/src/mid/b.cpp: mid/ includes high/secret.h of high/ (may include: low)"
      "core/src/high/secret.h: includes QString: no GL or Qt in the core"
      "core/src/high/c.cpp: includes gics/core/c.h, which does not exist"
      "core/src/high/c.cpp: includes gics/render/renderer.h: the core includes only its own headers"
      "core/src/high/c.cpp: includes \"nowhere.h\", which is no header of the core"
      "core/src/stray.cpp: in no folder of the core"
      "tests/core/old: mirrors no folder of the core"
      "tests/core/low/forgotten_test.cpp: built by no gics_add_test() in tests/CMakeLists.txt")
  gics_count_report_errors(expected found failures)
  # The same tree without its violations passes.
  file(REMOVE "${SELF_TEST}/core/src/low/a.cpp" "${SELF_TEST}/core/src/mid/b.cpp"
       "${SELF_TEST}/core/src/high/secret.h" "${SELF_TEST}/core/src/high/c.cpp"
       "${SELF_TEST}/core/src/stray.cpp")
  file(REMOVE_RECURSE "${SELF_TEST}/tests/core/old")
  file(REMOVE "${SELF_TEST}/tests/core/low/forgotten_test.cpp")
  gics_check_core_layers("${SELF_TEST}" clean)
  foreach(v IN LISTS clean)
    message("reported on a clean tree: ${v}")
    math(EXPR failures "${failures} + 1")
  endforeach()
  if(failures GREATER 0)
    message(FATAL_ERROR "core layer check self-test: ${failures} wrong")
  endif()
  list(LENGTH expected n)
  message("core layer check self-test: all ${n} violations reported, none on the clean tree")
elseif(DEFINED ROOT)
  gics_check_core_layers("${ROOT}" found)
  if(found)
    list(LENGTH found n)
    foreach(v IN LISTS found)
      message("${v}")
    endforeach()
    message(FATAL_ERROR "${n} include(s) break core/'s folder order (core/include/gics/core/*/README.md)")
  endif()
  file(GLOB readmes "${ROOT}/core/include/gics/core/*/README.md")
  list(LENGTH readmes n)
  message("core/: every include keeps the order of its ${n} folders")
else()
  message(FATAL_ERROR "usage: cmake -DROOT=<repository> -P CheckCoreLayers.cmake, or -DSELF_TEST=<dir>")
endif()
