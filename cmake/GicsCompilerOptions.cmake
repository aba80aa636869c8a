# SPDX-License-Identifier: MIT
# Warning and sanitizer flags, applied per target with gics_target_options().

function(gics_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(GICS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(GICS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
