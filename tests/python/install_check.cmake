# ctest python_install: the module as `cmake --install` lays it out (the
# library's and the module's install rules only, into WORK_DIR) imports and
# renders with no PYTHONPATH into the build tree: its RPATH finds the
# installed libpbpr.
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DPYTHON=... -DPY_DIR=lib/python3/dist-packages -P install_check.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
foreach(part libpbpr python)
  execute_process(COMMAND "${CMAKE_COMMAND}" -DCMAKE_INSTALL_PREFIX=${WORK_DIR}
                          -P "${BUILD_DIR}/${part}/cmake_install.cmake"
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installing ${part} into ${WORK_DIR} failed (${rc})")
  endif()
endforeach()
set(script [=[
import pbpr, sys
assert pbpr.__file__.startswith(sys.argv[1]), pbpr.__file__
r = pbpr.Renderer()
r.set_point_cloud(pbpr.load("builtin:sphere"))
image = r.render(r.default_camera(1.0), 32, 32)
assert image.shape == (32, 32, 3), image.shape
print("installed pbpr", pbpr.__version__, "from", pbpr.__file__, "renders", image.shape)
]=])
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH PYTHONPATH=${WORK_DIR}/${PY_DIR}
          PYTHONDONTWRITEBYTECODE=1 "${PYTHON}" -c "${script}" "${WORK_DIR}"
  WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed module in ${WORK_DIR}/${PY_DIR} failed (${rc})")
endif()
