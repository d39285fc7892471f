# Fails when libpbpr calls a gl* function of libGL/libOSMesa directly:
# every GL entry point must come through the glad loader (glad_gl* pointers
# filled from the current context's getProcAddress). Run with -DLIB=path.
find_program(NM nm REQUIRED)
execute_process(COMMAND ${NM} -D --undefined-only "${LIB}" OUTPUT_VARIABLE undefined RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on ${LIB}")
endif()
string(REGEX MATCHALL "[ \t]gl[A-Z][A-Za-z0-9_]*" direct "${undefined}")
if(direct)
  message(FATAL_ERROR "libpbpr calls GL directly instead of through the loader:${direct}")
endif()
execute_process(COMMAND ${NM} -D --defined-only "${LIB}" OUTPUT_VARIABLE defined)
if(NOT defined MATCHES "glad_glDrawArrays")
  message(FATAL_ERROR "the glad loader is not inside ${LIB}")
endif()
message(STATUS "no direct gl* calls in ${LIB}")
