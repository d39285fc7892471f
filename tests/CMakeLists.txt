# The test suite. Labels: `gl` (needs a GL context: ctest -L gl / -LE gl),
# `cli` (runs the programs), `viewer` (needs Xvfb), `install`, `package`
# (builds the Debian package: ctest -LE package leaves it out), `scheduler`
# (starts a Slurm of its own: ctest -L scheduler).
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs quality)

# The painting's defect measures, and a program that prints them
# for images on disk.
add_library(pbpr_paint_measures STATIC support/paint_measures.cpp)
target_include_directories(pbpr_paint_measures PUBLIC support)
target_link_libraries(pbpr_paint_measures PUBLIC opencv_core opencv_imgproc)
pbpr_warnings(pbpr_paint_measures)
add_executable(pbpr_paint_measures_tool tools/paint_measures_main.cpp)
set_target_properties(pbpr_paint_measures_tool PROPERTIES OUTPUT_NAME pbpr_paint_measures)
target_link_libraries(pbpr_paint_measures_tool PRIVATE pbpr_paint_measures opencv_imgcodecs)
pbpr_warnings(pbpr_paint_measures_tool)

add_library(pbpr_test_support STATIC
  support/bad_input.cpp
  support/image_compare.cpp
  support/run_process.cpp
  support/sparse_cloud.cpp
  support/stray_cloud.cpp)
target_include_directories(pbpr_test_support PUBLIC support)
target_link_libraries(pbpr_test_support PUBLIC pbpr::pbpr pbpr_las_writer pbpr_paint_measures GTest::gtest opencv_imgcodecs
                                               opencv_imgproc opencv_quality)
target_compile_definitions(pbpr_test_support PUBLIC
  PBPR_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines"
  PBPR_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  PBPR_TEST_DATA_DIR="${PBPR_DATA_DIR}")
pbpr_warnings(pbpr_test_support)

# GL tests reach into the library's private GL layer (libpbpr/src), whose
# loader symbols live in libpbpr: they take the loader's headers, not its code.
add_library(pbpr_gl_test_support STATIC support/gl_test_main.cpp)
target_include_directories(pbpr_gl_test_support PUBLIC
  "${PROJECT_SOURCE_DIR}/libpbpr/src"
  "$<TARGET_PROPERTY:pbpr_glad,INTERFACE_INCLUDE_DIRECTORIES>")
target_link_libraries(pbpr_gl_test_support PUBLIC pbpr_test_support)
add_dependencies(pbpr_gl_test_support pbpr_glad)
pbpr_warnings(pbpr_gl_test_support)

# A test binary: GL takes the GL tests' main (a context, its renderer printed),
# DISPLAY the display tests' main (an Xvfb of the binary's own), neither
# GoogleTest's.
function(pbpr_test name)
  cmake_parse_arguments(ARG "GL;DISPLAY" "" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(ARG_GL)
    target_link_libraries(${name} PRIVATE pbpr_gl_test_support)
  elseif(ARG_DISPLAY)
    target_link_libraries(${name} PRIVATE pbpr_display_test_support)
  else()
    target_link_libraries(${name} PRIVATE pbpr_test_support GTest::gtest_main)
  endif()
  pbpr_warnings(${name})
  pbpr_test_code_options(${name})
endfunction()

pbpr_test(pbpr_unit_tests SOURCES test_unit.cpp test_builtin_scene.cpp test_builtin_dense.cpp
  test_brushes.cpp test_post.cpp test_post_alpha.cpp test_style.cpp test_coherence.cpp
  test_attributes.cpp test_camera_path.cpp)
target_compile_definitions(pbpr_unit_tests PRIVATE PBPR_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  PBPR_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

# The painting's defects: the measures' own tests, then each
# defect measured on rendered frames.
pbpr_test(pbpr_painting_defects_tests GL SOURCES test_paint_measures.cpp test_defects_palette.cpp
  test_defects_framing.cpp test_defects_speckle.cpp test_defects_edges.cpp test_defects_cover.cpp)
target_compile_definitions(pbpr_painting_defects_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_painting_defects_tests pbpr-batch)
add_test(NAME painting_defects COMMAND pbpr_painting_defects_tests)
set_tests_properties(painting_defects PROPERTIES LABELS gl TIMEOUT 900)

pbpr_test(pbpr_io_tests SOURCES test_io.cpp)
add_test(NAME io COMMAND pbpr_io_tests)
set_tests_properties(io PROPERTIES LABELS io TIMEOUT 600)
add_test(NAME unit COMMAND pbpr_unit_tests)

pbpr_test(pbpr_fast_reader_tests SOURCES test_fast_ply.cpp test_fast_pcd.cpp test_formats.cpp
  test_splat_reader.cpp fast_readers_common.cpp)
target_link_libraries(pbpr_fast_reader_tests PRIVATE pbpr_splat_scene)
add_test(NAME fast_readers COMMAND pbpr_fast_reader_tests --gtest_filter=-Formats.*)
# The format table: every file of PBPR_DATA_DIR through every reader of its row.
add_test(NAME formats COMMAND pbpr_fast_reader_tests --gtest_filter=Formats.*)
set_tests_properties(formats PROPERTIES LABELS io TIMEOUT 600)
set_tests_properties(fast_readers PROPERTIES LABELS io TIMEOUT 600)

# LAS, PTX and E57: laspy's files under PBPR_DATA_DIR/las, the E57 files of
# PBPR_DATA_DIR/e57, and files written here (tools/las_writer, tools/e57_writer);
# Gaussian splat scenes through the programs (tools/splat_scene).
pbpr_test(pbpr_scan_format_tests SOURCES test_las.cpp test_las_cli.cpp test_ptx.cpp
  test_e57_points.cpp test_splat_cli.cpp)
target_link_libraries(pbpr_scan_format_tests PRIVATE nlohmann_json::nlohmann_json pbpr_e57_writer
  pbpr_splat_scene)
target_compile_definitions(pbpr_scan_format_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_scan_format_tests pbpr-batch)
add_test(NAME las COMMAND pbpr_scan_format_tests --gtest_filter=Las*:PointCloudLidar*)
add_test(NAME ptx COMMAND pbpr_scan_format_tests --gtest_filter=Ptx*)
# Gaussian splat scenes through info and convert (the readers' tests are in fast_readers).
add_test(NAME splat_cli COMMAND pbpr_scan_format_tests --gtest_filter=SplatCli*)
add_test(NAME e57_points COMMAND pbpr_scan_format_tests --gtest_filter=E57Points*)
add_test(NAME e57_render COMMAND pbpr_scan_format_tests --gtest_filter=E57Render*)
set_tests_properties(e57_render PROPERTIES LABELS "gl;cli" TIMEOUT 120)
# Writing LAS and LAZ: the shared LAS files and built-in clouds written and
# read back, the header, the round trip through LAZ, convert's options.
pbpr_test(pbpr_las_writing_tests SOURCES test_las_writing.cpp test_laz_writing.cpp
  las_writing_common.cpp)
target_include_directories(pbpr_las_writing_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
target_compile_definitions(pbpr_las_writing_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_las_writing_tests pbpr-batch)
add_test(NAME las_writing COMMAND pbpr_las_writing_tests)
set_tests_properties(las ptx e57_points splat_cli las_writing PROPERTIES LABELS "io;cli" TIMEOUT 600)

# LAZ: the shared .laz files against their .las twins, files compressed
# here (tools/laz_bytes), damaged files through the library and the CLI.
# E57's file layer (pages, CRC-32C, the XML, compressed vectors) shares the
# binary: the shared .e57 files, damaged copies made here, files written by
# tools/e57_writer (every field kind read back; the writer's own checks).
pbpr_test(pbpr_laz_tests SOURCES test_laz_reader.cpp test_laz_damaged.cpp test_e57_file.cpp
  test_e57_written.cpp test_e57_writer.cpp)
target_include_directories(pbpr_laz_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
target_link_libraries(pbpr_laz_tests PRIVATE pbpr_laz_bytes pbpr_e57_writer pugixml::pugixml)
target_compile_definitions(pbpr_laz_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_laz_tests pbpr-batch)
add_test(NAME laz COMMAND pbpr_laz_tests --gtest_filter=-E57*)
set_tests_properties(laz PROPERTIES LABELS "io;cli" TIMEOUT 600)
add_test(NAME e57_file COMMAND pbpr_laz_tests --gtest_filter=E57*)
set_tests_properties(e57_file PROPERTIES LABELS io TIMEOUT 120)

# COPC: the octree build, writing and reading back, damaged files. The
# reader's internals (hierarchy, node source) are tested directly.
pbpr_test(pbpr_copc_tests SOURCES test_copc.cpp)
target_include_directories(pbpr_copc_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
target_compile_definitions(pbpr_copc_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_copc_tests pbpr-batch)
add_test(NAME copc COMMAND pbpr_copc_tests)
set_tests_properties(copc PROPERTIES LABELS "io;cli" TIMEOUT 600)


# The LAZ chunk codec: the arithmetic coder, the integer compressor, the
# point10 items against simple.laz and simple.las.
pbpr_test(pbpr_laz_codec_tests SOURCES test_laz_codec.cpp)
target_include_directories(pbpr_laz_codec_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
add_test(NAME laz_codec COMMAND pbpr_laz_codec_tests)
set_tests_properties(laz_codec PROPERTIES LABELS io TIMEOUT 120)
# The point14 family (layered chunks, formats 6-10) against 1_4_w_evlr.laz
# and its .las twin, layer skipping, round trips, damaged chunks.
pbpr_test(pbpr_laz14_codec_tests SOURCES test_laz14_codec.cpp)
target_include_directories(pbpr_laz14_codec_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
target_compile_definitions(pbpr_laz14_codec_tests PRIVATE
  PBPR_LAZ14_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/laz14")
add_test(NAME laz14_codec COMMAND pbpr_laz14_codec_tests)
set_tests_properties(laz14_codec PROPERTIES LABELS io TIMEOUT 120)


pbpr_test(pbpr_context_tests GL SOURCES test_contexts.cpp)
foreach(backend osmesa egl)
  add_test(NAME context_${backend} COMMAND pbpr_context_tests)
  set_tests_properties(context_${backend} PROPERTIES LABELS gl
    ENVIRONMENT "PBPR_BACKEND=${backend};PBPR_EXPECT_BACKEND=${backend}")
endforeach()

# The front door (pbpr/render.h) on its own context, and moving a Renderer.
pbpr_test(pbpr_front_door_tests GL SOURCES test_front_door.cpp)
add_test(NAME front_door COMMAND pbpr_front_door_tests)
set_tests_properties(front_door PROPERTIES LABELS gl TIMEOUT 600)

pbpr_test(pbpr_gl_tests GL SOURCES test_gl_core.cpp test_point_preview_pass.cpp)
foreach(backend osmesa egl)
  add_test(NAME gl_${backend} COMMAND pbpr_gl_tests)
  set_tests_properties(gl_${backend} PROPERTIES LABELS gl ENVIRONMENT "PBPR_BACKEND=${backend}")
endforeach()

pbpr_test(pbpr_eibpr_tests GL SOURCES test_eibpr.cpp test_neighbourhood.cpp test_cameras.cpp
          test_holes.cpp test_file_normals.cpp test_splat_scenes.cpp)
target_link_libraries(pbpr_eibpr_tests PRIVATE pbpr_splat_scene)
add_test(NAME eibpr COMMAND pbpr_eibpr_tests)
set_tests_properties(eibpr PROPERTIES LABELS gl TIMEOUT 900)

# Cameras that move into the scene: inside a scanned room, along a
# corridor, a dolly toward a surface.
pbpr_test(pbpr_flythrough_tests GL SOURCES test_flythrough.cpp test_close_up.cpp)
add_test(NAME flythrough COMMAND pbpr_flythrough_tests)
set_tests_properties(flythrough PROPERTIES LABELS gl TIMEOUT 300)

# Streamed clouds over an octree in memory (pbpr/stream.h).
pbpr_test(pbpr_stream_tests GL SOURCES test_stream.cpp)
add_test(NAME stream COMMAND pbpr_stream_tests)
set_tests_properties(stream PROPERTIES LABELS gl TIMEOUT 300)
pbpr_test(pbpr_stream_cli_tests SOURCES test_stream_cli.cpp)
target_compile_definitions(pbpr_stream_cli_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_stream_cli_tests pbpr-batch)
add_test(NAME stream_cli COMMAND pbpr_stream_cli_tests)
set_tests_properties(stream_cli PROPERTIES LABELS "gl;cli" TIMEOUT 300)

pbpr_test(pbpr_antialias_tests GL SOURCES test_antialias.cpp)
add_test(NAME antialias COMMAND pbpr_antialias_tests)
set_tests_properties(antialias PROPERTIES LABELS gl TIMEOUT 600)

pbpr_test(pbpr_painterly_tests GL SOURCES test_painterly.cpp test_color_by_attribute.cpp)
add_test(NAME painterly COMMAND pbpr_painterly_tests)
set_tests_properties(painterly PROPERTIES LABELS gl TIMEOUT 900)

pbpr_test(pbpr_compare_tests SOURCES test_compare.cpp)
target_compile_definitions(pbpr_compare_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_compare_tests pbpr-batch)
add_test(NAME compare COMMAND pbpr_compare_tests)
set_tests_properties(compare PROPERTIES LABELS cli)

pbpr_test(pbpr_turntable_tests SOURCES test_turntable.cpp test_turntable_full_disk.cpp
          test_path_cli.cpp)
target_link_libraries(pbpr_turntable_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pbpr_turntable_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_turntable_tests pbpr-batch)
add_test(NAME turntable COMMAND pbpr_turntable_tests)
set_tests_properties(turntable PROPERTIES LABELS "gl;cli" TIMEOUT 600)

pbpr_test(pbpr_cli_tests SOURCES test_cli.cpp test_color_cli.cpp test_cli_messages.cpp
          test_geo_cameras_cli.cpp test_cli_output.cpp test_splat_up_axis_cli.cpp
          test_modules.cpp)
target_link_libraries(pbpr_cli_tests PRIVATE nlohmann_json::nlohmann_json pbpr_splat_scene)
target_compile_definitions(pbpr_cli_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>"
  PBPR_LIBRARY_FILE="$<TARGET_FILE:pbpr>" PBPR_LIBRARY_SONAME="$<TARGET_SONAME_FILE_NAME:pbpr>"
  PBPR_MODULES_PRELINKED=$<BOOL:${PBPR_MODULES_PRELINKED}>)
add_dependencies(pbpr_cli_tests pbpr-batch)
add_test(NAME cli COMMAND pbpr_cli_tests)

pbpr_test(pbpr_degenerate_cloud_tests SOURCES test_degenerate_clouds.cpp)
target_compile_definitions(pbpr_degenerate_cloud_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_degenerate_cloud_tests pbpr-batch)
add_test(NAME degenerate_clouds COMMAND pbpr_degenerate_cloud_tests)
set_tests_properties(degenerate_clouds PROPERTIES LABELS "gl;cli" TIMEOUT 300)

pbpr_test(pbpr_bad_input_tests SOURCES test_bad_input.cpp)
target_compile_definitions(pbpr_bad_input_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_bad_input_tests pbpr-batch)
add_test(NAME bad_input COMMAND pbpr_bad_input_tests)
set_tests_properties(bad_input PROPERTIES LABELS "cli;io;gl" TIMEOUT 600)

pbpr_test(pbpr_bad_input_format_tests SOURCES test_bad_input_formats.cpp)
target_link_libraries(pbpr_bad_input_format_tests PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pbpr_bad_input_format_tests PRIVATE
  PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
add_dependencies(pbpr_bad_input_format_tests pbpr-batch)
add_test(NAME bad_input_formats COMMAND pbpr_bad_input_format_tests)
set_tests_properties(bad_input_formats PROPERTIES LABELS "cli;io" TIMEOUT 300)
set_tests_properties(cli PROPERTIES LABELS "gl;cli")

# Malformed inputs that must fail cleanly, as generated files through pbpr-batch.
pbpr_test(pbpr_fuzz_findings_tests SOURCES test_fuzz_findings.cpp)
target_compile_definitions(pbpr_fuzz_findings_tests PRIVATE PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>")
target_include_directories(pbpr_fuzz_findings_tests PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
add_dependencies(pbpr_fuzz_findings_tests pbpr-batch)
add_test(NAME fuzz_findings COMMAND pbpr_fuzz_findings_tests)
set_tests_properties(fuzz_findings PROPERTIES LABELS "cli;io;fuzz" TIMEOUT 600)

add_test(NAME consumer_project
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -DDATA_DIR=${PBPR_DATA_DIR}
          "-DSANITIZER_FLAGS=${PBPR_SANITIZER_FLAGS}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS "gl;install" TIMEOUT 600)

if(TARGET pbpr-viewer)
  find_program(XVFB Xvfb)
  if(XVFB)
    # One Xvfb of the test binary's own (support/display.h: -displayfd, no
    # xvfb-run), so each ctest below has its server and may run beside others.
    add_library(pbpr_display_test_support STATIC support/display.cpp support/display_test_main.cpp)
    target_link_libraries(pbpr_display_test_support PUBLIC pbpr_test_support)
    target_compile_definitions(pbpr_display_test_support PRIVATE PBPR_XVFB="${XVFB}")
    pbpr_warnings(pbpr_display_test_support)
    # The viewer's path editing (no ImGui, no GL) is compiled in and tested directly.
    pbpr_test(pbpr_viewer_tests DISPLAY SOURCES test_viewer.cpp test_viewer_path.cpp
      test_viewer_window.cpp test_viewer_motion.cpp ${PROJECT_SOURCE_DIR}/viewer/path_player.cpp
      ${PROJECT_SOURCE_DIR}/viewer/motion.cpp)
    target_include_directories(pbpr_viewer_tests PRIVATE ${PROJECT_SOURCE_DIR}/viewer)
    target_link_libraries(pbpr_viewer_tests PRIVATE opencv_videoio nlohmann_json::nlohmann_json)
    target_compile_definitions(pbpr_viewer_tests PRIVATE PBPR_VIEWER_EXE="$<TARGET_FILE:pbpr-viewer>"
      PBPR_BATCH_EXE="$<TARGET_FILE:pbpr-batch>" PBPR_XVFB="${XVFB}")
    add_dependencies(pbpr_viewer_tests pbpr-viewer pbpr-batch)
    add_test(NAME viewer_window COMMAND pbpr_viewer_tests --gtest_filter=ViewerWindow.*)
    set_tests_properties(viewer_window PROPERTIES LABELS "gl;viewer" TIMEOUT 120)
    add_test(NAME viewer COMMAND pbpr_viewer_tests --gtest_filter=-ViewerWindow.*)
    set_tests_properties(viewer PROPERTIES LABELS "gl;viewer" TIMEOUT 600)
  else()
    message(STATUS "Xvfb not found: the viewer's window tests are left out")
  endif()
  # Without a display the viewer says why (naming xvfb-run) and exits 1.
  add_test(NAME viewer_no_display
    COMMAND ${CMAKE_COMMAND} -DVIEWER=$<TARGET_FILE:pbpr-viewer>
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_viewer_no_display.cmake)
  set_tests_properties(viewer_no_display PROPERTIES LABELS viewer TIMEOUT 60)
endif()

add_test(NAME no_direct_gl_calls
  COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:pbpr> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_direct_gl.cmake)
add_test(NAME gl_calls_in_gl_layer
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_gl_calls_in_gl_layer.cmake)
add_test(NAME public_headers_platform_free
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.cmake)

# Rules of the code read from the sources (no build, about a second each;
# docs/testing.md): no function over 80 lines, no history in the comments.
find_package(Python3 3.8 QUIET COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME function_length
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-function-length.py ${PROJECT_SOURCE_DIR})
  add_test(NAME history_comments
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-history-comments.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(function_length history_comments PROPERTIES LABELS source TIMEOUT 60
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

pbpr_test(pbpr_scale_tests GL SOURCES test_scale.cpp test_frame_graph.cpp test_tiles.cpp)
add_test(NAME scale COMMAND pbpr_scale_tests)
set_tests_properties(scale PROPERTIES LABELS gl TIMEOUT 600)

# The Python bindings (tests/python, pytest) against the module in
# build/python. No cache and no bytecode: the tests write under the build
# tree only (pytest's --basetemp). python_fuzz: the arguments' fuzzing
# (test_fuzz.py, hypothesis, a fixed number of derandomized examples).
if(PBPR_PYTHON)
  set(_pbpr_pytest ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  set(_pbpr_python_dir ${CMAKE_CURRENT_SOURCE_DIR}/python)
  add_test(NAME python
    COMMAND ${_pbpr_pytest} --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-tmp
            --ignore=${_pbpr_python_dir}/test_fuzz.py ${_pbpr_python_dir}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python_fuzz
    COMMAND ${_pbpr_pytest} --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-fuzz-tmp
            ${_pbpr_python_dir}/test_fuzz.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python python_fuzz PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PBPR_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;PBPR_BATCH=$<TARGET_FILE:pbpr-batch>;PBPR_DATA_DIR=${PBPR_DATA_DIR}")
  set_tests_properties(python PROPERTIES LABELS "gl;python")
  set_tests_properties(python_fuzz PROPERTIES LABELS "gl;python;fuzz")
  add_test(NAME python_install
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python-install -DPYTHON=${Python3_EXECUTABLE}
            -DPY_DIR=${PBPR_PYTHON_INSTALL_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/python/install_check.cmake)
  set_tests_properties(python_install PROPERTIES LABELS "gl;python;install" TIMEOUT 300)
endif()


# The man pages and the bash completion against --help (common/help_export.h):
# not stale, every option in both, groff without warnings, completions as
# bash asks for them.
find_program(GROFF groff)
foreach(program pbpr-batch pbpr-viewer pbpr-bench)
  if(TARGET ${program})
    add_test(NAME man_${program}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:${program}>
              -DMAN=${PROJECT_BINARY_DIR}/man/${program}.1 -DGROFF=${GROFF}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_man_page.cmake)
    set_tests_properties(man_${program} PROPERTIES LABELS cli TIMEOUT 60)
  endif()
endforeach()
find_program(BASH bash)
if(BASH)
  set(viewer_completion "")
  if(TARGET pbpr-viewer)
    set(viewer_completion "${PROJECT_BINARY_DIR}/completion/pbpr-viewer")
  endif()
  add_test(NAME completion_bash
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_bash_completion.sh $<TARGET_FILE:pbpr-batch>
            ${PROJECT_BINARY_DIR}/completion/pbpr-batch ${CMAKE_CURRENT_BINARY_DIR}/completion_bash
            ${viewer_completion})
  set_tests_properties(completion_bash PROPERTIES LABELS cli TIMEOUT 60)
endif()

# pbpr-batch's shards under a real scheduler: a single-node Slurm started and
# stopped by the test runs examples/slurm/path.sbatch as a job array, with a
# task cancelled and resubmitted, against a single run (about 40 s on two
# busy cores). Skipped (exit 77) only without Slurm's and Munge's programs.
if(BASH)
  add_test(NAME slurm
    COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/check_slurm.sh $<TARGET_FILE:pbpr-batch>
            ${PROJECT_SOURCE_DIR}/examples/slurm/path.sbatch ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(slurm PROPERTIES LABELS "scheduler;cli;gl" TIMEOUT 170 SKIP_RETURN_CODE 77)
endif()
# The Kubernetes Indexed Job beside it: its completions, claim and mounts,
# and the same command and backend as the Slurm script (under a second).
if(Python3_Interpreter_FOUND)
  add_test(NAME kubernetes_example
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_kubernetes_example.py
            ${PROJECT_SOURCE_DIR}/examples/kubernetes/path-job.yaml
            ${PROJECT_SOURCE_DIR}/examples/slurm/path.sbatch)
  set_tests_properties(kubernetes_example PROPERTIES LABELS scheduler TIMEOUT 60 SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# The Debian package (cmake/PbprPackaging.cmake), built by CPack from the
# install() rules, its files, Depends and RUNPATHs, and a render by the
# pbpr-batch it holds. Skipped without dpkg-deb.
find_program(DPKG_DEB dpkg-deb)
find_program(READELF readelf)
# The environment of its python3 import (in the ASan tree, the runtime
# preloaded: pbpr_sanitizer_python_environment), '|'-separated.
pbpr_sanitizer_python_environment(package_python_env)
string(REPLACE ";" "|" package_python_env "${package_python_env}")
add_test(NAME package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -DCPACK=${CMAKE_CPACK_COMMAND}
          -DDPKG_DEB=${DPKG_DEB} -DREADELF=${READELF} -DVIEWER=$<TARGET_EXISTS:pbpr-viewer>
          -DPYTHON=$<$<BOOL:${PBPR_PYTHON}>:${Python3_EXECUTABLE}> -DPY_DIR=${PBPR_PYTHON_INSTALL_DIR}
          "-DPYTHON_ENV=${package_python_env}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package PROPERTIES LABELS "package;install;gl" TIMEOUT 1800
  SKIP_REGULAR_EXPRESSION "SKIP: ")

# ctest -j starts the costliest cases first (COST) when it has no timings of
# its own yet, as on a clean clone (CI's three trees): otherwise it starts
# them in the order above and the longest, started last, run alone at the
# end. The figures are the seconds each took in one Release suite under
# ctest -j2 on the 2-core machine; only their order matters, and a tree's
# own timings (Testing/Temporary/CTestCostData.txt) replace them after its
# first run.
set(_pbpr_test_costs cli 71 painting_defects 70 turntable 57 eibpr 56 viewer 53
    python_fuzz 40 slurm 37 python 31 painterly 28 package 24 scale 19 degenerate_clouds 14
    io 11 front_door 10 consumer_project 9 unit 8 flythrough 7 bad_input_formats 7)
while(_pbpr_test_costs)
  list(POP_FRONT _pbpr_test_costs _name _cost)
  if(TEST ${_name})
    set_tests_properties(${_name} PROPERTIES COST ${_cost})
  endif()
endwhile()

pbpr_sanitizer_test_environment()
