# pbpr-bench: the paper's timing table (E-IBPR pass one) on this machine, and
# pbpr-microbench: Google Benchmark timings of library functions without GL.
# Neither is part of the test suite; bench_smoke only proves pbpr-bench runs.
add_executable(pbpr-bench main.cpp)
target_link_libraries(pbpr-bench PRIVATE pbpr::pbpr CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(pbpr-bench PRIVATE PBPR_BENCH_DATA_DIR="${PBPR_DATA_DIR}")
pbpr_warnings(pbpr-bench)
install(TARGETS pbpr-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

find_package(benchmark REQUIRED)
add_executable(pbpr-microbench microbench.cpp)
target_link_libraries(pbpr-microbench PRIVATE pbpr::pbpr benchmark::benchmark)
pbpr_warnings(pbpr-microbench)

if(PBPR_BUILD_TESTS)
  # The top level calls enable_testing() after add_subdirectory(bench); a
  # directory's tests are only written when testing is on in that directory.
  enable_testing()
  add_test(NAME bench_smoke COMMAND pbpr-bench --frames 3 --warmup 1 --coherence-frames 3 --width 128 --height 128 --no-data --json)
  set_tests_properties(bench_smoke PROPERTIES
    PASS_REGULAR_EXPRESSION "\"rows\""
    LABELS gl
    TIMEOUT 300)
endif()
