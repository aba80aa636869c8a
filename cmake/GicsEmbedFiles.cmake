# SPDX-License-Identifier: MIT
# gics_embed_files(OUTPUT file.cpp NAME symbol FILES a b ...): generates, at build time, a C++ source
# that defines `const gics::EmbeddedFile symbol[]` and `symbol_count` with the text of each file,
# keyed by its file name. Editing an embedded file regenerates the source (the build depends on it).
set(_gics_embed_script "${CMAKE_CURRENT_LIST_DIR}/embed_files.cmake")

function(gics_embed_files)
  cmake_parse_arguments(ARG "" "OUTPUT;NAME" "FILES" ${ARGN})
  add_custom_command(
    OUTPUT ${ARG_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARG_OUTPUT} -DNAME=${ARG_NAME} "-DFILES=${ARG_FILES}"
            -P ${_gics_embed_script}
    DEPENDS ${ARG_FILES} ${_gics_embed_script} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/write_if_changed.cmake
    COMMENT "Embedding ${ARG_NAME}"
    VERBATIM)
endfunction()

# gics_embed_binary(OUTPUT file.cpp NAME symbol FILE path): the same for one binary file (the
# overlay font): `const unsigned char symbol[]` and `symbol_size`.
set(_gics_embed_binary_script "${CMAKE_CURRENT_LIST_DIR}/embed_binary.cmake")

function(gics_embed_binary)
  cmake_parse_arguments(ARG "" "OUTPUT;NAME;FILE" "" ${ARGN})
  add_custom_command(
    OUTPUT ${ARG_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${ARG_OUTPUT} -DNAME=${ARG_NAME} -DINPUT=${ARG_FILE}
            -P ${_gics_embed_binary_script}
    DEPENDS ${ARG_FILE} ${_gics_embed_binary_script} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/write_if_changed.cmake
    COMMENT "Embedding ${ARG_NAME}"
    VERBATIM)
endfunction()
