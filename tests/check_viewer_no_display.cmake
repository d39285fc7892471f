# pbpr-viewer without a display (DISPLAY and WAYLAND_DISPLAY unset): exit
# code 1 and a message that says what to do (run it under xvfb-run).
# -DVIEWER=path of pbpr-viewer.
if(NOT VIEWER)
  message(FATAL_ERROR "VIEWER (the pbpr-viewer to run) is not set")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY ${VIEWER} --frames 1
  RESULT_VARIABLE result
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  TIMEOUT 50)
message(STATUS "pbpr-viewer without a display: exit ${result}\nstderr: ${err}")
if(NOT result STREQUAL "1")
  message(FATAL_ERROR "pbpr-viewer without a display exited '${result}', not 1\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "needs a display" OR NOT err MATCHES "xvfb-run")
  message(FATAL_ERROR "pbpr-viewer without a display did not say it needs one and to use xvfb-run\nstderr: ${err}")
endif()
