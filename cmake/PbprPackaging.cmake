# The Debian package: `make package` in the build folder (or `make package`
# at the top) runs CPack's DEB generator into build/pbpr_VERSION_ARCH.deb.
#
# The package holds whatever the install() rules install, every component
# (there are none: a subdirectory's install() rules, e.g. the Python
# module's, are packaged with nothing to add here): the programs, the shared
# library, the headers, the CMake package config, the man pages and the bash
# completion. Programs find the library through their RUNPATH,
# $ORIGIN/../lib (CMAKE_INSTALL_RPATH at the top), which holds in the package
# (/usr/bin -> /usr/lib) as in any other prefix; the library has none.
#
# Dependencies: dpkg-shlibdeps reads the ELF files' needs (libc6, OpenCV,
# PCL, GLFW, Mesa's EGL and OSMesa...). What it cannot see, such as the
# Python module's python3 and python3-numpy, a subdirectory adds with
#   set_property(GLOBAL APPEND PROPERTY PBPR_DEB_DEPENDS "python3-numpy")
# tests/check_package.cmake builds the package and checks its file list,
# RUNPATHs and that its pbpr-batch renders (ctest -L package).
set(PBPR_PACKAGE_MAINTAINER "libpbpr maintainers <pbpr@localhost>" CACHE STRING
    "The Maintainer field of the Debian package")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pbpr)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION
    "libpbpr turns raw 3D range scans (points with no normals and no connectivity) into\n"
    "painterly images: an enhanced image-based point renderer with per-cluster PCA\n"
    "normals (E-IBPR), then oriented 3D brush strokes. It runs headless on a software\n"
    "rasterizer (Mesa llvmpipe through EGL or OSMesa) as well as in a window.\n"
    "This package has the library and its headers and CMake package, pbpr-batch\n"
    "(headless frames, turntables, image comparison), pbpr-viewer (live tuning),\n"
    "pbpr-bench, their man pages and bash completion.")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "${PBPR_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${PBPR_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The programs need libpbpr.so.0 from this same package: dpkg-shlibdeps
# reads it in the build (nothing of the build's path goes into the package).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "${PROJECT_BINARY_DIR}/libpbpr")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
# Building against it (find_package(pbpr)) also needs what the public
# headers include: GLM and OpenCV's core (pbprConfig.cmake finds them).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libglm-dev, libopencv-core-dev")
get_property(_pbpr_deb_depends GLOBAL PROPERTY PBPR_DEB_DEPENDS)
if(_pbpr_deb_depends)
  list(REMOVE_DUPLICATES _pbpr_deb_depends)
  string(REPLACE ";" ", " CPACK_DEBIAN_PACKAGE_DEPENDS "${_pbpr_deb_depends}")
endif()
# `make package_source` (not the .deb) leaves out builds and the repository.
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/build.*/" "/\\\\.git/" "/out/")

# Debian's copyright file, and the licence for any other prefix.
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME copyright)

include(CPack)
