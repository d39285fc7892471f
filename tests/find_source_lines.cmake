# pbpr_find_lines(OUT ROOT dir MATCH regex [IGNORE regex] [STRIP_COMMENTS] FILES f...):
# sets OUT to "\n  path: line" for every line of FILES whose code matches
# MATCH, paths relative to ROOT. IGNORE is removed from a line before it is
# tested (names that only look like a match); STRIP_COMMENTS drops what
# follows "//" first (what a comment says is no code). For the source checks
# that tests/CMakeLists.txt runs with cmake -P.
function(pbpr_find_lines out)
  cmake_parse_arguments(A "STRIP_COMMENTS" "ROOT;MATCH;IGNORE" "FILES" ${ARGN})
  set(found "")
  foreach(f ${A_FILES})
    file(STRINGS "${f}" lines REGEX "${A_MATCH}")
    foreach(line ${lines})
      set(code "${line}")
      if(A_STRIP_COMMENTS)
        string(REGEX REPLACE "//.*" "" code "${code}")
      endif()
      if(A_IGNORE)
        string(REGEX REPLACE "${A_IGNORE}" "" code "${code}")
      endif()
      if(code MATCHES "${A_MATCH}")
        file(RELATIVE_PATH rel "${A_ROOT}" "${f}")
        string(STRIP "${line}" line)
        string(APPEND found "\n  ${rel}: ${line}")
      endif()
    endforeach()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()
