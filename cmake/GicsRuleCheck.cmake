# SPDX-License-Identifier: MIT
# What the include-rule checks (CheckCoreLayers.cmake, CheckAppLayers.cmake) share: reading a
# folder's rule, reading a file's includes, and their self-test's verdict.

# gics_count_report_errors(EXPECTED FOUND OUT): prints each violation of EXPECTED that FOUND
# lacks ("not reported") and each of FOUND that EXPECTED lacks ("reported wrongly"); OUT is
# their number. Call with the lists' names.
function(gics_count_report_errors expected_list found_list out)
  set(failures 0)
  foreach(v IN LISTS ${expected_list})
    if(NOT v IN_LIST ${found_list})
      message("not reported: ${v}")
      math(EXPR failures "${failures} + 1")
    endif()
  endforeach()
  foreach(v IN LISTS ${found_list})
    if(NOT v IN_LIST ${expected_list})
      message("reported wrongly: ${v}")
      math(EXPR failures "${failures} + 1")
    endif()
  endforeach()
  set(${out} ${failures} PARENT_SCOPE)
endfunction()

# gics_read_rule(README OUT_NAMES OUT_FOUND): the names in backticks on README's line that
# starts "May include:" (OUT_NAMES), and whether there is such a line (OUT_FOUND).
function(gics_read_rule readme out_names out_found)
  file(STRINGS "${readme}" rule REGEX "^May include:")
  string(REGEX MATCHALL "`[A-Za-z0-9_]+`" names "${rule}")
  string(REPLACE "`" "" names "${names}")
  set(${out_names} "${names}" PARENT_SCOPE)
  if(rule)
    set(${out_found} TRUE PARENT_SCOPE)
  else()
    set(${out_found} FALSE PARENT_SCOPE)
  endif()
endfunction()

# gics_includes_of(FILE OUT): what FILE's #include lines name, in order, each marked by its
# first character as the compiler reads it: "x.h (quoted) or <x.h (angle brackets).
function(gics_includes_of file out)
  file(READ "${file}" text)
  string(REGEX MATCHALL "#[ \t]*include[ \t]*[<\"][^>\"]+[>\"]" lines "${text}")
  set(names "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^#[ \t]*include[ \t]*([<\"][^>\"]+)[>\"]$" "\\1" name "${line}")
    list(APPEND names "${name}")
  endforeach()
  set(${out} "${names}" PARENT_SCOPE)
endfunction()
