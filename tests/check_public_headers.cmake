# Fails when a public header outside libpbpr/include/pbpr/platform/ includes
# the platform layer or names a platform type: the public API carries no
# window, GL entry point or GL name (docs/architecture.md). Run with
# -DROOT=the source tree.
file(GLOB_RECURSE headers "${ROOT}/libpbpr/include/pbpr/*.h")
set(found "")
foreach(h ${headers})
  if(h MATCHES "/include/pbpr/platform/")
    continue()
  endif()
  file(STRINGS "${h}" lines REGEX "pbpr/platform/|GLFW|GlProc|getProcAddress|DefaultFramebuffer|GLuint|GLenum")
  foreach(line ${lines})
    string(REGEX REPLACE "//.*" "" code "${line}")  # what comments say is no include
    if(NOT code MATCHES "pbpr/platform/|GLFW|GlProc|getProcAddress|DefaultFramebuffer|GLuint|GLenum")
      continue()
    endif()
    file(RELATIVE_PATH rel "${ROOT}" "${h}")
    string(STRIP "${line}" line)
    string(APPEND found "\n  ${rel}: ${line}")
  endforeach()
endforeach()
if(found)
  message(FATAL_ERROR "platform details in the public headers:${found}")
endif()
list(LENGTH headers count)
message(STATUS "no platform details in ${count} public headers (platform/ excluded)")
