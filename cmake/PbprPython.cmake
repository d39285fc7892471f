# The Python bindings' prerequisites (python/): Python 3 with its headers and
# pybind11 (Debian: python3-dev, pybind11-dev; numpy at run time from
# python3-numpy). PBPR_PYTHON defaults to ON when they are found; asked for
# explicitly without them, configuring stops and says what to install.
#
# The interpreter: Debian's /usr/bin/python3 when it exists, the one
# python3-numpy and python3-pytest install for and whose dist-packages the
# module installs into; an interpreter earlier on PATH (pyenv, conda) may
# lack numpy. -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(_pbpr_python_default ON)
else()
  set(_pbpr_python_default OFF)
  set(_pbpr_python_missing
      "the Python bindings need Python 3 with its headers and pybind11 (Debian: apt-get install python3-dev pybind11-dev python3-numpy python3-pytest, or scripts/install-deps.sh)")
  if(NOT DEFINED PBPR_PYTHON)
    message(STATUS "pbpr: PBPR_PYTHON off: ${_pbpr_python_missing}")
  endif()
endif()
option(PBPR_PYTHON "Build the Python module pbpr (pybind11) into build/python" ${_pbpr_python_default})
if(PBPR_PYTHON AND NOT (Python3_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "PBPR_PYTHON is ON but ${_pbpr_python_missing}; or configure with -DPBPR_PYTHON=OFF")
endif()
# Where `cmake --install` puts the package pbpr/, relative to the prefix:
# Debian's path for modules of its python3 (the .deb ships it there).
set(PBPR_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Install folder of the Python package pbpr/, relative to CMAKE_INSTALL_PREFIX")
