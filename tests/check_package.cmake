cmake_minimum_required(VERSION 3.22)
# The Debian package (ctest package, label `package`): run with
# -DBUILD_DIR -DWORK_DIR -DCPACK=cpack -DDPKG_DEB=dpkg-deb -DREADELF=readelf
# [-DVIEWER=ON] [-DPYTHON=python3 -DPY_DIR=lib/python3/dist-packages]
# [-DPYTHON_ENV=NAME=VALUE|...] (the environment of the python3 import alone).
#  1. CPack builds it from the build's install() rules into WORK_DIR;
#  2. its file list (dpkg-deb -c) has the programs, the library, the headers,
#     the CMake package config, the man pages, the bash completion and,
#     with PYTHON, the Python package pbpr;
#  3. its Depends (dpkg-shlibdeps) name the libraries the programs need;
#  4. extracted (dpkg-deb -x, not installed), no RUNPATH of a program or the
#     library points into the build or source tree, and the extracted
#     pbpr-batch, with no LD_LIBRARY_PATH, loads the extracted libpbpr and
#     renders builtin:scene; with PYTHON, the extracted module imports from
#     the extracted tree alone (its RUNPATH finds the extracted libpbpr) and
#     renders, and Depends names python3-numpy.
# Prints SKIP (the test's SKIP_REGULAR_EXPRESSION) without dpkg-deb.
if(NOT DPKG_DEB)
  message("SKIP: no dpkg-deb: the Debian package is not checked")
  return()
endif()

function(run out)
  execute_process(COMMAND ${ARGN} OUTPUT_VARIABLE o ERROR_VARIABLE e RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${o}\n${e}")
  endif()
  set(${out} "${o}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
string(TIMESTAMP t0 "%s")
run(out "${CPACK}" -G DEB --config "${BUILD_DIR}/CPackConfig.cmake" -B "${WORK_DIR}")
string(TIMESTAMP t1 "%s")
math(EXPR seconds "${t1} - ${t0}")
file(GLOB debs "${WORK_DIR}/*.deb")
list(LENGTH debs count)
if(NOT count EQUAL 1)
  message(FATAL_ERROR "expected one .deb in ${WORK_DIR}, found ${count}:\n${out}")
endif()
file(SIZE "${debs}" bytes)
message(STATUS "${debs}: ${bytes} bytes, built in ${seconds} s")

# 2. The file list: "-rwxr-xr-x root/root 123 2026-01-01 00:00 ./usr/bin/pbpr-batch".
run(listing "${DPKG_DEB}" -c "${debs}")
set(expected
  ./usr/bin/pbpr-batch
  ./usr/bin/pbpr-bench
  "./usr/lib/libpbpr\\.so\\.[0-9]+\\.[0-9]+\\.[0-9]+"
  "./usr/lib/libpbpr\\.so\\.[0-9]+ -> libpbpr\\.so\\.[0-9]+\\.[0-9]+\\.[0-9]+"
  "./usr/lib/libpbpr\\.so -> libpbpr\\.so\\.[0-9]+"
  ./usr/lib/pbpr/libpbpr_pcl.so
  ./usr/lib/pbpr/libpbpr_codecs.so
  ./usr/include/pbpr/renderer.h
  ./usr/include/pbpr/render.h
  ./usr/include/pbpr/platform/window.h
  ./usr/include/pbpr/version.h
  ./usr/lib/cmake/pbpr/pbprConfig.cmake
  ./usr/lib/cmake/pbpr/pbprConfigVersion.cmake
  ./usr/lib/cmake/pbpr/pbprTargets.cmake
  "./usr/share/man/man1/pbpr-batch\\.1\\.gz"
  "./usr/share/man/man1/pbpr-bench\\.1\\.gz"
  ./usr/share/bash-completion/completions/pbpr-batch
  ./usr/share/doc/pbpr/copyright)
if(VIEWER)
  list(APPEND expected ./usr/bin/pbpr-viewer "./usr/share/man/man1/pbpr-viewer\\.1\\.gz"
       ./usr/share/bash-completion/completions/pbpr-viewer)
endif()
if(PYTHON)
  list(APPEND expected "./usr/${PY_DIR}/pbpr/__init__\\.py"
       "./usr/${PY_DIR}/pbpr/_pbpr\\.[^ /]*so")
endif()
set(missing)
foreach(path IN LISTS expected)
  if(NOT listing MATCHES " ${path}(\n|$)")
    list(APPEND missing "${path}")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "the package lacks ${missing}:\n${listing}")
endif()
if(listing MATCHES "/(tests?|CMakeFiles|_CPack_Packages)/")
  message(FATAL_ERROR "the package holds build files:\n${listing}")
endif()
string(REGEX MATCHALL "\n" lines "${listing}")
list(LENGTH lines entries)
message(STATUS "dpkg-deb -c: ${entries} entries, each expected one present")

# 3. Depends, from dpkg-shlibdeps: at least the C library and OpenCV.
run(depends "${DPKG_DEB}" -f "${debs}" Depends)
string(STRIP "${depends}" depends)
message(STATUS "Depends: ${depends}")
set(needs libc6 libopencv-core)
if(PYTHON)
  list(APPEND needs python3-numpy "python3 \\(<< ")
endif()
foreach(needed IN LISTS needs)
  if(NOT depends MATCHES "${needed}")
    message(FATAL_ERROR "Depends lacks ${needed}: ${depends}")
  endif()
endforeach()

# 4. Extracted: RUNPATHs, then a render with the package's own files.
set(root "${WORK_DIR}/root")
run(out "${DPKG_DEB}" -x "${debs}" "${root}")
file(GLOB elves "${root}/usr/bin/*" "${root}/usr/lib/libpbpr.so.*.*.*" "${root}/usr/lib/pbpr/*.so"
     "${root}/usr/${PY_DIR}/pbpr/_pbpr*.so")
get_filename_component(source_dir "${CMAKE_CURRENT_LIST_DIR}" DIRECTORY)
foreach(elf IN LISTS elves)
  run(dynamic "${READELF}" -d "${elf}")
  set(paths "")
  if(dynamic MATCHES "\\((RUNPATH|RPATH)\\)[^\n]*\\[([^]\n]*)\\]")
    set(paths "${CMAKE_MATCH_2}")
  endif()
  get_filename_component(name "${elf}" NAME)
  message(STATUS "${name}: RUNPATH '${paths}'")
  if(paths MATCHES "${BUILD_DIR}|${source_dir}|/work/|/tmp/")
    message(FATAL_ERROR "${name}'s RUNPATH points into the build: ${paths}")
  endif()
  if(name MATCHES "^pbpr-" AND NOT paths STREQUAL "$ORIGIN/../lib")
    message(FATAL_ERROR "${name}'s RUNPATH is '${paths}', not $ORIGIN/../lib")
  endif()
  if(name MATCHES "^_pbpr" AND NOT paths MATCHES "^\\$ORIGIN(/\\.\\.)+/?$")
    message(FATAL_ERROR "${name}'s RUNPATH is '${paths}', not $ORIGIN/../../..")
  endif()
  if(name MATCHES "^libpbpr" AND NOT paths STREQUAL "")
    message(FATAL_ERROR "${name} has a RUNPATH, '${paths}': it needs none")
  endif()
endforeach()

set(batch "${root}/usr/bin/pbpr-batch")
run(version "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH "${batch}" --version)
message(STATUS "extracted: ${version}")
run(loaded "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH ldd "${batch}")
if(NOT loaded MATCHES "libpbpr\\.so\\.[0-9]+ => ${root}/usr/bin/\\.\\./lib/libpbpr")
  message(FATAL_ERROR "the extracted pbpr-batch does not load the extracted libpbpr:\n${loaded}")
endif()
run(out "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH "${batch}" render builtin:scene
    -o "${WORK_DIR}/scene.png" --width 96 --height 96)
if(NOT EXISTS "${WORK_DIR}/scene.png")
  message(FATAL_ERROR "the extracted pbpr-batch wrote no image")
endif()
message(STATUS "the extracted pbpr-batch rendered ${WORK_DIR}/scene.png")

if(PYTHON)
  set(script "import pbpr, sys\n"
      "assert pbpr.__file__.startswith(sys.argv[1]), pbpr.__file__\n"
      "r = pbpr.Renderer()\n"
      "r.set_point_cloud(pbpr.load('builtin:scene'))\n"
      "image = r.render(r.default_camera(1.0), 48, 48)\n"
      "assert image.shape == (48, 48, 3) and image.std() > 1, image.shape\n"
      "print(pbpr.__file__)\n")
  string(REPLACE ";" "" script "${script}")
  string(REPLACE "|" ";" python_env "${PYTHON_ENV}")
  run(imported "${CMAKE_COMMAND}" -E env --unset=LD_LIBRARY_PATH ${python_env}
      "PYTHONPATH=${root}/usr/${PY_DIR}" PYTHONDONTWRITEBYTECODE=1
      "${PYTHON}" -c "${script}" "${root}/usr/${PY_DIR}/pbpr/")
  string(STRIP "${imported}" imported)
  message(STATUS "the extracted module imported from ${imported} and rendered")
endif()
