cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's VTK pulls in MPI::MPI_C, which FindMPI only
# provides with the C language on (see ../shared/design.md).
project(pbpr VERSION 0.1.0 DESCRIPTION "Interactive point-based painterly rendering" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PBPR_BUILD_TESTS "Build the test suite" ON)
option(PBPR_BUILD_VIEWER "Build pbpr-viewer (GLFW + Dear ImGui)" ON)
option(PBPR_WERROR "Treat warnings as errors" OFF)
set(PBPR_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real scans (bunny_scans/, bunny_mesh/, pcl/); tests that need it skip when absent")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
# Installed programs find the installed libpbpr next to them.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(PbprWarnings)
include(PbprSanitizers)
include(PbprBuildTime)
include(PbprEmbedFiles)
include(PbprPython)  # PBPR_PYTHON: on when pybind11 and the Python headers are found
include(PbprHelpExports)

find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
# libOSMesa is loaded when the first OSMesa context is made
# (context_osmesa.cpp), by its soname: the library's real file name cut after
# its major version (libOSMesa.so.8.0.0 -> libOSMesa.so.8).
get_filename_component(_pbpr_osmesa_file "${pkgcfg_lib_OSMesa_OSMesa}" REALPATH)
get_filename_component(_pbpr_osmesa_file "${_pbpr_osmesa_file}" NAME)
string(REGEX MATCH "^lib[^.]+\\.so\\.[0-9]+" PBPR_OSMESA_LIBRARY "${_pbpr_osmesa_file}")
if(NOT PBPR_OSMESA_LIBRARY)
  set(PBPR_OSMESA_LIBRARY "${_pbpr_osmesa_file}")
endif()
message(STATUS "OSMesa, loaded at the first OSMesa context: ${PBPR_OSMESA_LIBRARY}")
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio quality)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(pugixml 1.11 REQUIRED)  # E57's XML section
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search filters surface features)

add_subdirectory(third_party/glad)
add_subdirectory(libpbpr)
add_subdirectory(common)
add_subdirectory(batch)
add_subdirectory(tools/las_writer)
add_subdirectory(tools/laz_bytes)
add_subdirectory(tools/e57_writer)
add_subdirectory(tools/splat_scene)
add_subdirectory(bench)
if(PBPR_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
if(PBPR_PYTHON)
  add_subdirectory(python)
endif()

if(PBPR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The fuzz targets' seeds and replays (ctest fuzz_*), and with PBPR_FUZZ the
# libFuzzer binaries.
if(PBPR_BUILD_TESTS OR PBPR_FUZZ)
  add_subdirectory(fuzz)
endif()

# Last, once every install() rule is known: `make package` (CPack, a .deb).
include(PbprPackaging)
