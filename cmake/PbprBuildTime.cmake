# What keeps a clean build short (docs/testing.md, "CI's time").
#
# pbpr_one_unit(target): the target's sources compile as one translation
# unit (CMake's unity build). CLI11 is header-only: every file that includes
# it compiles and optimizes App's code again (the header alone takes 15 s
# under ASan -O2, a program's file 1 to 3 s more). The programs' files then
# pay for it once, not once each; pybind11's module the same.
function(pbpr_one_unit target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endfunction()

# pbpr_test_code_options(target): a test binary's own code at -O1, in
# every tree. The library and the test support it links keep their level;
# the tests' code only drives them, and compiles 1.5x faster at -O1 than at
# the instrumented trees' -O2 (test_cli.cpp under ASan: 16.5 s against
# 24.7 s), 1.4x faster than at Release's -O3 (7.1 s against 9.7 s).
function(pbpr_test_code_options target)
  target_compile_options(${target} PRIVATE -O1)
endfunction()

# pbpr_unity_batches(target SIZE n [SEPARATE file ...]): the target's
# sources compile in batches of n files each (CMake's unity build): the
# library's files share most of their headers (the standard library, glm,
# OpenCV's core, nlohmann::json), parsed and instantiated once a batch
# instead of once a file. The SEPARATE files compile on their own: the GL
# layer and the contexts (the loader's header must come first in each), and
# files whose file-local names would meet another file's in a batch.
function(pbpr_unity_batches target)
  cmake_parse_arguments(U "" "SIZE" "SEPARATE" ${ARGN})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${U_SIZE})
  set_source_files_properties(${U_SEPARATE} TARGET_DIRECTORY ${target}
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endfunction()
