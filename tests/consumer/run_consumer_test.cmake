# Installs the build into a prefix, builds the consumer project against it
# with find_package(pbpr), and runs it; then README.md's first C++ example
# (readme_example.cpp, which the README must hold as written) from a
# checkout's place, with the shared data beside it, and checks its image.
# Run with -DBUILD_DIR -DSOURCE_DIR -DWORK_DIR [-DDATA_DIR=the shared data].
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
# In a sanitizer tree (SANITIZER_FLAGS) the consumer links the instrumented
# library, so it needs the sanitizer's runtime first, as the tree's programs do.
set(flags)
if(SANITIZER_FLAGS)
  set(flags "-DCMAKE_CXX_FLAGS=${SANITIZER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZER_FLAGS}")
endif()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/build" "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix"
    -DCMAKE_BUILD_TYPE=Release ${flags})
run(${CMAKE_COMMAND} --build "${WORK_DIR}/build")
run("${WORK_DIR}/build/consumer")

file(READ "${SOURCE_DIR}/readme_example.cpp" example)
string(FIND "${example}" "#include <pbpr/render.h>" start)
string(SUBSTRING "${example}" ${start} -1 example)
file(READ "${SOURCE_DIR}/../../README.md" readme)
string(FIND "${readme}" "${example}" at)
if(start EQUAL -1 OR at EQUAL -1)
  message(FATAL_ERROR "README.md does not hold readme_example.cpp's example as written:\n${example}")
endif()
if(NOT EXISTS "${DATA_DIR}/bunny_scans/bun.conf")
  message(STATUS "README example not run: no bunny_scans/bun.conf in DATA_DIR '${DATA_DIR}'")
  return()
endif()
file(MAKE_DIRECTORY "${WORK_DIR}/shared" "${WORK_DIR}/libpbpr")
file(CREATE_LINK "${DATA_DIR}" "${WORK_DIR}/shared/data" SYMBOLIC)
execute_process(COMMAND "${WORK_DIR}/build/readme_example" WORKING_DIRECTORY "${WORK_DIR}/libpbpr"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "README.md's example failed (${rc}):\n${err}")
endif()
run("${WORK_DIR}/build/consumer" "${WORK_DIR}/libpbpr/bunny.png")
