# Fails when a source file outside libpbpr/src/gl and libpbpr/src/context
# calls an OpenGL function: the GL layer owns OpenGL (docs/architecture.md).
# Run with -DROOT=the source tree. Tests of the GL layer itself
# (tests/test_gl_core.cpp) check it with raw calls and are not scanned.
set(found "")
foreach(dir libpbpr/src libpbpr/include common batch viewer bench)
  file(GLOB_RECURSE files "${ROOT}/${dir}/*.cpp" "${ROOT}/${dir}/*.h")
  foreach(f ${files})
    if(f MATCHES "/libpbpr/src/(gl|context)/")
      continue()
    endif()
    file(STRINGS "${f}" lines REGEX "(^|[^A-Za-z0-9_:.])gl[A-Z][A-Za-z0-9]*[ \t]*\\(")
    foreach(line ${lines})
      # pbpr's own functions with a gl prefix (public API, not OpenGL).
      string(REGEX REPLACE "glErrorChecks[ \t]*\\(" "" rest "${line}")
      if(NOT rest MATCHES "(^|[^A-Za-z0-9_:.])gl[A-Z][A-Za-z0-9]*[ \t]*\\(")
        continue()
      endif()
      file(RELATIVE_PATH rel "${ROOT}" "${f}")
      string(STRIP "${line}" line)
      string(APPEND found "\n  ${rel}: ${line}")
    endforeach()
  endforeach()
endforeach()
if(found)
  message(FATAL_ERROR "gl* calls outside libpbpr/src/gl and libpbpr/src/context:${found}")
endif()
message(STATUS "no gl* calls outside the GL layer")
