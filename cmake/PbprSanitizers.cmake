# Instrumented trees (docs/testing.md, "Sanitizers" and "Fuzzing"). Each is
# a build folder of its own, configured by the Makefile:
#
#   PBPR_SANITIZE=address  ASan + UBSan (make sanitize, build-asan/)
#   PBPR_SANITIZE=thread   TSan (make tsan, build-tsan/)
#   PBPR_FUZZ=ON           libFuzzer targets with ASan + UBSan, clang only
#                          (make fuzz, build-fuzz/)
#
# The flags go to every target of the tree, the library included, so that
# what the tests and targets exercise is instrumented. Prebuilt libraries
# (PCL, OpenCV, Mesa) are not.
set(PBPR_SANITIZE "" CACHE STRING "Instrument the whole tree: address (ASan + UBSan), thread (TSan) or empty")
set_property(CACHE PBPR_SANITIZE PROPERTY STRINGS "" address thread)
option(PBPR_FUZZ "Build the libFuzzer targets of fuzz/ (clang; make fuzz)" OFF)

if(PBPR_FUZZ AND NOT PBPR_SANITIZE STREQUAL "")
  message(FATAL_ERROR "PBPR_FUZZ brings its own sanitizers (address, undefined): leave PBPR_SANITIZE empty")
endif()

# Eigen (in PCL's headers) assumes glibc's malloc is 16-byte aligned and
# then frees with plain free(), unless __SANITIZE_ADDRESS__ is defined: then
# it keeps its own aligned blocks (the offset stored before the pointer)
# and frees them through that. Code compiled under ASan and PCL's prebuilt,
# uninstrumented library then disagree about the same allocations: a cloud
# PCL allocates (MLS's output cloud) is freed by our code as a handmade
# block, which ASan reports as a heap-buffer-overflow. glibc's malloc is
# 16-byte aligned under ASan too, so the assumption Debian's PCL was built
# with still holds: state it, and both sides agree again.
set(_pbpr_eigen_like_pcl EIGEN_MALLOC_ALREADY_ALIGNED=1)

# PBPR_SANITIZER_FLAGS: what a program linking the instrumented library
# needs too (the consumer_project test's outside build).
set(PBPR_SANITIZER_FLAGS "")
if(PBPR_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(${_pbpr_eigen_like_pcl})
  set(PBPR_SANITIZER_FLAGS "-fsanitize=address,undefined")
elseif(PBPR_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  set(PBPR_SANITIZER_FLAGS "-fsanitize=thread")
elseif(NOT PBPR_SANITIZE STREQUAL "")
  message(FATAL_ERROR "PBPR_SANITIZE='${PBPR_SANITIZE}': expected address, thread or empty")
endif()

if(PBPR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PBPR_FUZZ needs clang (libFuzzer): configure with "
                        "CC=clang-14 CXX=clang++-14 (make fuzz does)")
  endif()
  # The library and the targets get coverage instrumentation; libFuzzer's
  # main is linked into the targets only (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(${_pbpr_eigen_like_pcl})
  # The readers' blocks of 1 KiB instead of 32 MB (sys/block_file.h): inputs
  # cross block boundaries, and no 32 MB buffer is mapped per input.
  add_compile_definitions(PBPR_READ_BLOCK_BYTES=1024)
endif()

# The instrumented trees are built RelWithDebInfo (the Makefile): -O2 keeps
# their suites within CI's budget, and line tables alone (-g1, after the
# configuration's -g) give the reports their files and lines. Measured on
# pcl_processing.cpp under ASan: 15.9 s of compiler time and a 4.4 MB
# object with -g1, 21.4 s and 16 MB with -g; post.cpp 4.1 s against 5.3 s.
if(NOT PBPR_SANITIZE STREQUAL "" OR PBPR_FUZZ)
  add_compile_options(-g1)
endif()

# pbpr_sanitizer_test_environment(): the sanitizers' options for every test
# of the calling directory (and the processes the tests start), so that a
# plain `ctest` in an instrumented tree runs as `make sanitize` does. Errors
# exit 86, which no test expects: a bad-input case that wants exit 1 cannot
# mistake a report for a clean refusal.
#
# The tests labelled python run the instrumented module inside
# Debian's python3, which is not instrumented: the ASan runtime must be the
# process's first library, so it is preloaded (LD_PRELOAD), and libstdc++
# with it: ASan looks up the real __cxa_throw when it starts, and a
# libstdc++ that arrives later with the module would leave its interceptor
# without one (the first C++ exception is then a CHECK failure). Python
# allocates with malloc (PYTHONMALLOC=malloc), so that ASan sees the bounds
# of Python's objects and buffers too. Leaks are not reported there
# (detect_leaks=0): CPython and numpy keep their modules, interned strings
# and caches to the end of the process by design, thousands of reports a
# suppression file would have to name one by one, at the price of hiding
# leaks of ours behind Python's frames; the library's leaks are checked by
# the C++ cases of the same tree. The fuzz harness runs PBPR_FUZZ_SCALE of
# its examples (PBPR_SANITIZE_FUZZ_SCALE; test_fuzz.py). pytest captures
# sys.stdout and sys.stderr only (--capture=sys), not the file descriptors:
# a report written by the runtime as the process dies reaches ctest's log
# instead of a capture buffer that dies with it.
set(PBPR_SANITIZE_FUZZ_SCALE 0.25 CACHE STRING
    "Share of test_fuzz.py's examples the ASan tree's python_fuzz case runs")

function(_pbpr_asan_python_preload out)
  set(paths "")
  foreach(name libasan.so libstdc++.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${name}
                    OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(path "${path}" REALPATH)
    if(NOT IS_ABSOLUTE "${path}" OR NOT EXISTS "${path}")
      message(WARNING "PBPR_SANITIZE=address: ${CMAKE_CXX_COMPILER} -print-file-name=${name} "
                      "names no file: the Python tests cannot preload the ASan runtime (GCC's is needed)")
      set(${out} "" PARENT_SCOPE)
      return()
    endif()
    list(APPEND paths "${path}")
  endforeach()
  string(REPLACE ";" ":" paths "${paths}")
  set(${out} "${paths}" PARENT_SCOPE)
endfunction()

# pbpr_sanitizer_python_environment(out): that environment (a list of
# NAME=VALUE), empty outside the ASan tree. A test that runs python3 among
# other programs (the package's check imports the module it extracts) sets
# it for the python3 command alone: preloaded into cpack, the ASan runtime
# deadlocks it in setlocale.
function(pbpr_sanitizer_python_environment out)
  set(python_env "")
  if(PBPR_SANITIZE STREQUAL "address")
    _pbpr_asan_python_preload(preload)
    if(preload)
      set(python_env "LD_PRELOAD=${preload}" "ASAN_OPTIONS=detect_leaks=0:exitcode=86:print_summary=1"
                     "PYTHONMALLOC=malloc"
                     "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86"
                     "PBPR_FUZZ_SCALE=${PBPR_SANITIZE_FUZZ_SCALE}" "PYTEST_ADDOPTS=--capture=sys")
    endif()
  endif()
  set(${out} "${python_env}" PARENT_SCOPE)
endfunction()

function(pbpr_sanitizer_test_environment)
  set(supp "${PROJECT_SOURCE_DIR}/tests/sanitizers")
  pbpr_sanitizer_python_environment(python_env)
  if(PBPR_SANITIZE STREQUAL "address")
    set(ubsan "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86")
    set(env "ASAN_OPTIONS=detect_leaks=1:exitcode=86:print_summary=1"
            "LSAN_OPTIONS=suppressions=${supp}/lsan.supp:print_suppressions=0" "${ubsan}")
  elseif(PBPR_SANITIZE STREQUAL "thread")
    set(env "TSAN_OPTIONS=halt_on_error=1:exitcode=86:second_deadlock_stack=1:suppressions=${supp}/tsan.supp")
  else()
    return()
  endif()
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS tests)
    get_property(labels TEST ${t} PROPERTY LABELS)
    if(python_env AND "python" IN_LIST labels)
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT ${python_env})
    else()
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT ${env})
    endif()
  endforeach()
endfunction()
