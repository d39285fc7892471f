# Fails when a source file outside libpbpr/src/gl and libpbpr/src/context
# calls an OpenGL function: the GL layer owns OpenGL (docs/architecture.md).
# Run with -DROOT=the source tree. Tests of the GL layer itself
# (tests/test_gl_core.cpp) check it with raw calls and are not scanned.
include("${CMAKE_CURRENT_LIST_DIR}/find_source_lines.cmake")
set(sources "")
foreach(dir libpbpr/src libpbpr/include common batch viewer bench)
  file(GLOB_RECURSE files "${ROOT}/${dir}/*.cpp" "${ROOT}/${dir}/*.h")
  list(FILTER files EXCLUDE REGEX "/libpbpr/src/(gl|context)/")
  list(APPEND sources ${files})
endforeach()
# pbpr's own functions with a gl prefix (public API, not OpenGL) are ignored.
pbpr_find_lines(found ROOT "${ROOT}" FILES ${sources}
  MATCH "(^|[^A-Za-z0-9_:.])gl[A-Z][A-Za-z0-9]*[ \t]*\\("
  IGNORE "glErrorChecks[ \t]*\\(")
if(found)
  message(FATAL_ERROR "gl* calls outside libpbpr/src/gl and libpbpr/src/context:${found}")
endif()
message(STATUS "no gl* calls outside the GL layer")
