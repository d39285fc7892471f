# Fuzz targets (docs/testing.md, "Fuzzing"). Each target is one
# LLVMFuzzerTestOneInput; it is built twice:
#   - always (with the tests): pbpr_fuzz_replay_TARGET, our main replaying
#     the generated seeds and tests/fuzz-regressions/TARGET/ (ctest fuzz_TARGET);
#   - with PBPR_FUZZ=ON (clang, build-fuzz/, `make fuzz`): pbpr_fuzz_TARGET,
#     libFuzzer's main, the whole tree instrumented (cmake/PbprSanitizers.cmake).
# The targets include no PCL header and call the library's own entry points
# (loadInputs, styleFromJson, applyOverrides).
find_package(nlohmann_json 3 REQUIRED)

set(PBPR_FUZZ_SEEDS_DIR "${CMAKE_CURRENT_BINARY_DIR}/seeds")
set(PBPR_FUZZ_REGRESSIONS_DIR "${PROJECT_SOURCE_DIR}/tests/fuzz-regressions")

add_library(pbpr_fuzz_formats STATIC seed_formats.cpp)
target_include_directories(pbpr_fuzz_formats PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pbpr_fuzz_formats PUBLIC glm::glm pbpr_las_writer)
pbpr_warnings(pbpr_fuzz_formats)

add_library(pbpr_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(pbpr_fuzz_support PUBLIC pbpr::pbpr pbpr_fuzz_formats)
pbpr_warnings(pbpr_fuzz_support)

# The seeds and dictionaries, written into the build tree by the build.
add_executable(pbpr_fuzz_seeds make_seeds.cpp laz_seeds.cpp copc_seeds.cpp e57_seeds.cpp
                                splat_seeds.cpp)
target_link_libraries(pbpr_fuzz_seeds PRIVATE pbpr_fuzz_formats pbpr_laz_bytes pbpr_e57_writer
                                              pbpr_splat_scene pbpr::pbpr nlohmann_json::nlohmann_json)
pbpr_warnings(pbpr_fuzz_seeds)
add_custom_command(
  OUTPUT "${PBPR_FUZZ_SEEDS_DIR}/.stamp"
  COMMAND pbpr_fuzz_seeds "${PBPR_FUZZ_SEEDS_DIR}"
  COMMAND ${CMAKE_COMMAND} -E touch "${PBPR_FUZZ_SEEDS_DIR}/.stamp"
  DEPENDS pbpr_fuzz_seeds
  COMMENT "Writing the fuzz targets' seed corpora into ${PBPR_FUZZ_SEEDS_DIR}"
  VERBATIM)
add_custom_target(pbpr_fuzz_corpora ALL DEPENDS "${PBPR_FUZZ_SEEDS_DIR}/.stamp")

set(PBPR_FUZZ_TARGET_NAMES)
# pbpr_fuzz_target(NAME SOURCE [FILE_NAME input.ext] [INTERNALS]): the replay binary and
# its ctest case, and with PBPR_FUZZ the libFuzzer binary (INTERNALS: it includes
# libpbpr/src headers).
function(pbpr_fuzz_target name source)
  cmake_parse_arguments(ARG "INTERNALS" "FILE_NAME" "" ${ARGN})
  set(binaries)
  if(PBPR_BUILD_TESTS)
    add_executable(pbpr_fuzz_replay_${name} ${source} replay_main.cpp)
    list(APPEND binaries pbpr_fuzz_replay_${name})
    add_test(NAME fuzz_${name}
      COMMAND pbpr_fuzz_replay_${name} "${PBPR_FUZZ_SEEDS_DIR}/${name}"
              "${PBPR_FUZZ_REGRESSIONS_DIR}/${name}")
    set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz;io" TIMEOUT 120
      ENVIRONMENT "PBPR_FUZZ_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}/scratch/${name}")
  endif()
  if(PBPR_FUZZ)
    add_executable(pbpr_fuzz_${name} ${source})
    target_link_options(pbpr_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND binaries pbpr_fuzz_${name})
  endif()
  foreach(b IN LISTS binaries)
    target_link_libraries(${b} PRIVATE pbpr_fuzz_support)
    if(ARG_FILE_NAME)
      target_compile_definitions(${b} PRIVATE PBPR_FUZZ_FILE_NAME="${ARG_FILE_NAME}")
    endif()
    if(ARG_INTERNALS)  # a target that calls the library's own headers
      target_include_directories(${b} PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
    endif()
    add_dependencies(${b} pbpr_fuzz_corpora)
    pbpr_warnings(${b})
  endforeach()
  set(PBPR_FUZZ_TARGET_NAMES ${PBPR_FUZZ_TARGET_NAMES} ${name} PARENT_SCOPE)
endfunction()

# The point-file readers: one source, the extension picks the reader.
foreach(format ply pcd xyz las laz ptx obj)
  pbpr_fuzz_target(${format} load_target.cpp FILE_NAME input.${format})
endforeach()
# The COPC reader (its hierarchy and nodes), on its own internals.
pbpr_fuzz_target(copc copc_target.cpp INTERNALS)
# The E57 file layer (pages, XML, compressed vectors), then the loader.
pbpr_fuzz_target(e57 e57_target.cpp INTERNALS)
# The Gaussian splat readers: 3DGS PLYs and .splat records.
pbpr_fuzz_target(splat splat_target.cpp)
pbpr_fuzz_target(conf conf_target.cpp)
pbpr_fuzz_target(style style_target.cpp)
pbpr_fuzz_target(set set_target.cpp)

# `make fuzz` runs these (scripts/run-fuzzers.sh reads the list).
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/targets.txt" "${PBPR_FUZZ_TARGET_NAMES}\n")
if(PBPR_FUZZ)
  add_custom_target(pbpr_fuzzers)
  foreach(name IN LISTS PBPR_FUZZ_TARGET_NAMES)
    add_dependencies(pbpr_fuzzers pbpr_fuzz_${name})
  endforeach()
endif()
pbpr_sanitizer_test_environment()
