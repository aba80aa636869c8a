# SPDX-License-Identifier: MIT
# What the include-rule checks (CheckCoreLayers.cmake, CheckAppLayers.cmake) share: their
# self-test's verdict.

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
