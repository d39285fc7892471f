# pbpr-bench: the paper's timing table (E-IBPR pass one) on this machine, and
# pbpr-microbench: Google Benchmark timings of library functions without GL.
# Neither is part of the test suite; bench_smoke only proves pbpr-bench runs,
# bench_scale_smoke that a scale row (a child process) reports its figures,
# bench_load_smoke that the LAS, LAZ and E57 load rows report theirs,
# bench_soak_smoke that a short --soak reports no growth.
add_executable(pbpr-bench main.cpp measure.cpp report.cpp scale.cpp scale_copc.cpp plot.cpp soak.cpp
                          popping.cpp load.cpp)
# The E57 load row writes its file with pbpr_e57_writer (tools/e57_writer).
target_link_libraries(pbpr-bench PRIVATE pbpr_app pbpr::pbpr CLI11::CLI11 nlohmann_json::nlohmann_json
                                         opencv_imgproc pbpr_e57_writer)
# The --scale-file PLY (300 MB at 20 M points) lives in the build tree, where
# later runs find it.
target_compile_definitions(pbpr-bench PRIVATE PBPR_BENCH_DATA_DIR="${PBPR_DATA_DIR}"
                                              PBPR_BENCH_SCRATCH_DIR="${PROJECT_BINARY_DIR}/bench-scratch")
pbpr_warnings(pbpr-bench)
pbpr_one_unit(pbpr-bench)
install(TARGETS pbpr-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
pbpr_help_exports(pbpr-bench)

find_package(benchmark REQUIRED)
# The LAS benchmark writes its file with pbpr_las_writer (tools/las_writer).
# The LAZ rows time the chunk codec, the E57 rows the E57 file layer (on
# files written by tools/e57_writer): private parts of the library.
add_executable(pbpr-microbench microbench.cpp laz_microbench.cpp laz14_microbench.cpp
  e57_microbench.cpp)
target_link_libraries(pbpr-microbench PRIVATE pbpr::pbpr pbpr_las_writer pbpr_e57_writer
  benchmark::benchmark)
target_include_directories(pbpr-microbench PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
pbpr_warnings(pbpr-microbench)

if(PBPR_BUILD_TESTS)
  # The top level calls enable_testing() after add_subdirectory(bench); a
  # directory's tests are only written when testing is on in that directory.
  enable_testing()
  add_test(NAME bench_smoke COMMAND pbpr-bench --frames 3 --warmup 1 --coherence-frames 3 --path-frames 3 --width 128 --height 128 --no-data --json)
  set_tests_properties(bench_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\"anchored_over_pass_one\""
    LABELS gl
    TIMEOUT 300)
  # A few soak frames: the sampling and the leak verdict run (the 10,000-frame
  # soak itself is not a test; docs/benchmarks.md).
  add_test(NAME bench_soak_smoke COMMAND pbpr-bench --soak 6 --width 64 --height 64 --json)
  set_tests_properties(bench_soak_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\"ok\": true"
    LABELS gl
    TIMEOUT 120)
  # One tiny scale row, measured in its child process (about 3 s here).
  add_test(NAME bench_scale_smoke
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:pbpr-bench>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/scale_smoke.cmake)
  set_tests_properties(bench_scale_smoke PROPERTIES LABELS gl TIMEOUT 60)
  # One streamed COPC row: a 200k-point file written, streamed within 256M.
  add_test(NAME bench_copc_smoke
    COMMAND pbpr-bench --scale-copc 200k --memory-limit 256M --frames 2 --warmup 1 --width 128
            --height 128 --json --scratch-dir ${PROJECT_BINARY_DIR}/bench-scratch/copc-smoke)
  set_tests_properties(bench_copc_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\"ok\": true"
    FAIL_REGULAR_EXPRESSION "\"ok\": false"
    LABELS gl
    TIMEOUT 120)
  # The load rows of a 100k-point cloud: LAS, LAZ and E57 written, loaded, drawn.
  add_test(NAME bench_load_smoke
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:pbpr-bench>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/load_smoke.cmake)
  set_tests_properties(bench_load_smoke PROPERTIES LABELS gl TIMEOUT 120)
endif()
