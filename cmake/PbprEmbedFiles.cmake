# pbpr_embed_files(OUTPUT file.cpp NAMESPACE ns [BASE_DIR dir] [RELATIVE_NAMES]
#                  FILES a.vert b.frag ...)
#
# Turns text files (shaders, style presets) into one generated C++ source
# that defines
#   std::string_view ns::find(std::string_view name)   (empty when unknown)
#   std::vector<std::string_view> ns::names()          (in the order of FILES)
# with the files' contents as raw string literals. A file's name is its file
# name ("points.vert"), or with RELATIVE_NAMES its path below BASE_DIR
# ("styles/impasto.json"). The generated file is rebuilt whenever one of the
# inputs changes.
set(_PBPR_EMBED_SCRIPT "${CMAKE_CURRENT_LIST_DIR}/PbprEmbedScript.cmake")

function(pbpr_embed_files)
  cmake_parse_arguments(ARG "RELATIVE_NAMES" "OUTPUT;NAMESPACE;BASE_DIR" "FILES" ${ARGN})
  set(abs_files)
  foreach(f IN LISTS ARG_FILES)
    get_filename_component(af "${f}" ABSOLUTE BASE_DIR "${ARG_BASE_DIR}")
    list(APPEND abs_files "${af}")
  endforeach()
  string(REPLACE ";" "|" joined "${abs_files}")
  add_custom_command(
    OUTPUT "${ARG_OUTPUT}"
    COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${ARG_OUTPUT}" "-DNAMESPACE=${ARG_NAMESPACE}"
            "-DFILES=${joined}" "-DBASE_DIR=${ARG_BASE_DIR}"
            "-DRELATIVE_NAMES=${ARG_RELATIVE_NAMES}" -P "${_PBPR_EMBED_SCRIPT}"
    DEPENDS ${abs_files} "${_PBPR_EMBED_SCRIPT}"
    COMMENT "Embedding ${ARG_NAMESPACE} resources"
    VERBATIM)
endfunction()
