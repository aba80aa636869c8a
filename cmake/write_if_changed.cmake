# SPDX-License-Identifier: MIT
# gics_write_if_changed(PATH TEXT): writes TEXT to PATH only when it differs, so that generated
# sources do not rebuild their dependents for nothing. Used by the embed_*.cmake scripts.
function(gics_write_if_changed path text)
  if(EXISTS "${path}")
    file(READ "${path}" _old)
    if(_old STREQUAL text)
      return()
    endif()
  endif()
  file(WRITE "${path}" "${text}")
endfunction()
