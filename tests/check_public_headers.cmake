# Fails when a public header outside libpbpr/include/pbpr/platform/ includes
# the platform layer or names a platform type: the public API carries no
# window, GL entry point or GL name (docs/architecture.md). Run with
# -DROOT=the source tree.
include("${CMAKE_CURRENT_LIST_DIR}/find_source_lines.cmake")
file(GLOB_RECURSE headers "${ROOT}/libpbpr/include/pbpr/*.h")
list(FILTER headers EXCLUDE REGEX "/include/pbpr/platform/")
pbpr_find_lines(found ROOT "${ROOT}" FILES ${headers} STRIP_COMMENTS
  MATCH "pbpr/platform/|GLFW|GlProc|getProcAddress|DefaultFramebuffer|GLuint|GLenum")
if(found)
  message(FATAL_ERROR "platform details in the public headers:${found}")
endif()
list(LENGTH headers count)
message(STATUS "no platform details in ${count} public headers (platform/ excluded)")
