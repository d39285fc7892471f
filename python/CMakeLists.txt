# The Python package pbpr: the compiled module pbpr._pbpr (pybind11, over
# libpbpr) and a small pure-Python part (pbpr/__init__.py: the public names,
# the turntable generator). Both land in build/python/pbpr/, so that
# `PYTHONPATH=build/python python3 -c "import pbpr"` works from the build
# tree; `cmake --install` puts them in PBPR_PYTHON_INSTALL_DIR (docs/python.md).
set(PBPR_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL "")

# NO_EXTRAS: no LTO (a thin layer over libpbpr gains nothing from it, and
# its serial link warns) and no strip (packaging strips).
pybind11_add_module(pbpr_python MODULE NO_EXTRAS
  src/module.cpp
  src/arguments.cpp
  src/gil.cpp
  src/arrays.cpp
  src/cloud.cpp
  src/style.cpp
  src/renderer.cpp
  src/camera_path.cpp
  src/front_door.cpp)
target_link_libraries(pbpr_python PRIVATE pbpr::pbpr pbpr_app opencv_imgproc)
pbpr_warnings(pbpr_python)
pbpr_one_unit(pbpr_python)
# Installed, the module finds libpbpr in the library folder by a path
# relative to its own folder (the programs do the same with theirs).
file(RELATIVE_PATH _pbpr_module_to_lib
     "/prefix/${PBPR_PYTHON_INSTALL_DIR}/pbpr" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(pbpr_python PROPERTIES
  OUTPUT_NAME _pbpr
  LIBRARY_OUTPUT_DIRECTORY "${PBPR_PYTHON_BUILD_DIR}/pbpr"
  INSTALL_RPATH "$ORIGIN/${_pbpr_module_to_lib}")

# The pure-Python part, copied next to the module whenever it changes.
set(PBPR_PYTHON_SOURCES pbpr/__init__.py)
set(_pbpr_python_copies)
foreach(file ${PBPR_PYTHON_SOURCES})
  add_custom_command(OUTPUT "${PBPR_PYTHON_BUILD_DIR}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/${file}"
            "${PBPR_PYTHON_BUILD_DIR}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${file}"
    COMMENT "Copying python/${file} into build/python")
  list(APPEND _pbpr_python_copies "${PBPR_PYTHON_BUILD_DIR}/${file}")
endforeach()
add_custom_target(pbpr_python_files ALL DEPENDS ${_pbpr_python_copies})
add_dependencies(pbpr_python pbpr_python_files)

install(TARGETS pbpr_python LIBRARY DESTINATION "${PBPR_PYTHON_INSTALL_DIR}/pbpr")
install(FILES ${PBPR_PYTHON_SOURCES} DESTINATION "${PBPR_PYTHON_INSTALL_DIR}/pbpr")

# The Debian package (cmake/PbprPackaging.cmake): dpkg-shlibdeps cannot see
# that the module needs this python3 (its ABI tag) and numpy.
math(EXPR _pbpr_python_next_minor "${Python3_VERSION_MINOR} + 1")
set_property(GLOBAL APPEND PROPERTY PBPR_DEB_DEPENDS
  "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~)"
  "python3 (<< ${Python3_VERSION_MAJOR}.${_pbpr_python_next_minor})" "python3-numpy")
