# libpbpr: the library. Public headers live in include/pbpr/ and are
# included as <pbpr/...>; everything under src/ is private, and only src/
# includes the GL loader.
configure_file(include/pbpr/version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/pbpr/version.h" @ONLY)

set(PBPR_SHADERS
  src/shaders/common.glsl
  src/shaders/lighting.glsl
  src/shaders/color.glsl
  src/shaders/downsample.frag
  src/shaders/points.vert
  src/shaders/points.frag
  src/shaders/visibility.vert
  src/shaders/visibility.frag
  src/shaders/moments.vert
  src/shaders/moments.frag
  src/shaders/fullscreen.vert
  src/shaders/resolve.frag
  src/shaders/mesh.vert
  src/shaders/splat.vert
  src/shaders/splat.geom
  src/shaders/pointsplat.vert
  src/shaders/surface.frag
  src/shaders/topology.frag
  src/shaders/stroke_common.glsl
  src/shaders/palette.glsl
  src/shaders/strokes.vert
  src/shaders/strokes.geom
  src/shaders/strokes.frag
  src/shaders/underpaint.frag
  src/shaders/refmesh.vert
  src/shaders/point_compute.glsl
  src/shaders/visibility.comp
  src/shaders/moments.comp
  src/shaders/bindings.h
  src/shaders/hash.h
)
pbpr_embed_files(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/shaders_embedded.cpp"
  NAMESPACE pbpr_shaders
  BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}"
  FILES ${PBPR_SHADERS})

# The data the library ships, from assets/ at the top level, embedded the
# same way (src/assets.h): the built-in styles (docs/styles.md), in the
# order builtinStyleNames() lists them, and the palette exemplars as
# plain-text PPM images (builtinPaletteNames(), pbpr/palette.h; made by
# scripts/make-palette-exemplars.py). A test checks that every file in
# assets/styles/ is listed here.
set(PBPR_ASSETS
  styles/default.json
  styles/impasto.json
  styles/watercolour.json
  styles/pointillist.json
  styles/sketch.json
  styles/film.json
  styles/nocturne.json
  styles/harvest.json
  palettes/nocturne.ppm
  palettes/harvest.ppm
)
pbpr_embed_files(
  OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/assets_embedded.cpp"
  NAMESPACE pbpr::assets
  BASE_DIR "${PROJECT_SOURCE_DIR}/assets"
  RELATIVE_NAMES
  FILES ${PBPR_ASSETS})

add_library(pbpr SHARED
  src/version.cpp
  src/display.cpp
  src/camera.cpp
  src/camera_path.cpp
  src/camera_path_json.cpp
  src/framing.cpp
  src/point_cloud.cpp
  src/renderer.cpp
  src/renderer_stream.cpp
  src/renderer_moves.cpp
  src/front_door.cpp
  src/tiled_render.cpp
  src/prepared_cloud.cpp
  src/attribute_colors.cpp
  src/context/context.cpp
  src/context/context_osmesa.cpp
  src/context/context_egl.cpp
  src/context/context_glfw.cpp
  src/gl/check.cpp
  src/gl/objects.cpp
  src/gl/program.cpp
  src/gl/compute.cpp
  src/gl/state.cpp
  src/lod/point_lod.cpp
  src/passes/pass_one_params.cpp
  src/passes/seen_points.cpp
  src/passes/gpu_point_cloud.cpp
  src/passes/point_preview_pass.cpp
  src/passes/cluster_buffer.cpp
  src/passes/point_accumulation.cpp
  src/passes/surface_passes.cpp
  src/passes/frame_graph.cpp
  src/passes/profiler.cpp
  src/passes/reference_mesh_pass.cpp
  src/passes/downsample_pass.cpp
  src/passes/frame_targets.cpp
  src/passes/frame_window.cpp
  src/passes/frame_setup.cpp
  src/eibpr_settings.cpp
  src/aov.cpp
  src/settings_names.cpp
  src/painterly/painterly_settings.cpp
  src/painterly/strokes.cpp
  src/painterly/pass_two.cpp
  src/painterly/anchors.cpp
  src/painterly/brushes.cpp
  src/painterly/palette.cpp
  src/painterly/canvas_grain.cpp
  src/painterly/post.cpp
  src/painterly/noise.cpp
  src/painterly/style.cpp
  src/painterly/style_fields.cpp
  src/painterly/coherence.cpp
  src/sys/memory.cpp
  src/sys/module.cpp
  src/modules/pcl_calls.cpp
  src/stream/node_cache.cpp
  src/stream/node_selection.cpp
  src/stream/streamed_cloud.cpp
  src/sys/block_file.cpp
  src/io/load.cpp
  src/io/format_table.cpp
  src/io/read_context.cpp
  src/io/body_checks.cpp
  src/io/formats/ply/ply_header.cpp
  src/io/formats/ply/ply_body.cpp
  src/io/formats/ply/ply_vertex_lists.cpp
  src/io/formats/ply/fast_ply.cpp
  src/io/formats/ply/ply_writer.cpp
  src/io/formats/splat/gaussian.cpp
  src/io/formats/splat/splat_reader.cpp
  src/io/formats/pcd/pcd_header.cpp
  src/io/formats/pcd/pcd_body.cpp
  src/io/formats/pcd/fast_pcd.cpp
  src/io/formats/las/las_header.cpp
  src/io/formats/las/fast_las.cpp
  src/io/formats/las/las_writer.cpp
  src/io/formats/las/las_file_writer.cpp
  src/io/formats/laz/copc_format.cpp
  src/io/formats/laz/copc_octree.cpp
  src/io/formats/laz/copc_source.cpp
  src/io/formats/laz/copc_writer.cpp
  src/io/formats/laz/laz_writer.cpp
  src/io/formats/laz/models.cpp
  src/io/formats/laz/arithmetic_encoder.cpp
  src/io/formats/laz/integer_compressor.cpp
  src/io/formats/laz/laz_codec.cpp
  src/io/formats/laz/point10_items.cpp
  src/io/formats/laz/point10_v1.cpp
  src/io/formats/laz/point10_v2.cpp
  src/io/formats/laz/laz_file.cpp
  src/io/formats/laz/laz_chunk_reader.cpp
  src/io/formats/laz/fast_laz.cpp
  src/io/formats/laz/point14_fields.cpp
  src/io/formats/laz/point14_decoder.cpp
  src/io/formats/laz/point14_encoder.cpp
  src/io/formats/laz/extra14_coders.cpp
  src/io/formats/laz/point14_items.cpp
  src/io/formats/e57/e57_crc32c.cpp
  src/io/formats/e57/e57_pages.cpp
  src/io/formats/e57/e57_xml.cpp
  src/io/formats/e57/e57_records.cpp
  src/io/formats/e57/e57_file.cpp
  src/io/formats/e57/e57_reader.cpp
  src/io/formats/obj/obj_check.cpp
  src/io/formats/obj/obj_reader.cpp
  src/io/formats/ptx_reader.cpp
  src/io/formats/text_reader.cpp
  src/io/formats/conf_reader.cpp
  src/builtin/builtin.cpp
  src/builtin/builtin_scene.cpp
  src/builtin/scene_model.cpp
  src/builtin/builtin_dense.cpp
  src/processing/denoise_options.cpp
  src/processing/voxel_limit.cpp
  src/processing/splat_scene.cpp
  src/image/alpha.cpp
  src/image/image_io.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/generated/shaders_embedded.cpp"
  "${CMAKE_CURRENT_BINARY_DIR}/generated/assets_embedded.cpp"
)
# In batches (cmake/PbprBuildTime.cmake): a clean Release build of the
# library takes under half the compiler time (102 s against 227 s). PBPR_UNITY=OFF compiles file by file
# (a change to one file then recompiles only it).
option(PBPR_UNITY "Compile the library's files in batches" ON)
if(PBPR_UNITY)
  file(GLOB _pbpr_gl_files CONFIGURE_DEPENDS src/gl/*.cpp src/context/*.cpp)
  # point14_items.cpp and e57_records.cpp: file-local helpers named as
  # laz_file.cpp's and e57_pages.cpp's are.
  pbpr_unity_batches(pbpr SIZE 16 SEPARATE
    ${_pbpr_gl_files}
    src/io/formats/laz/point14_items.cpp
    src/io/formats/e57/e57_records.cpp
    "${CMAKE_CURRENT_BINARY_DIR}/generated/shaders_embedded.cpp"
    "${CMAKE_CURRENT_BINARY_DIR}/generated/assets_embedded.cpp")
endif()
if(PBPR_SANITIZE STREQUAL "address")
  # LeakSanitizer's check before oneTBB's clean-up (the file says why).
  target_sources(pbpr PRIVATE src/sys/early_leak_check.cpp)
endif()

# PCL stays behind a few translation units (its headers are slow to
# compile): the kd-tree work the library does itself in an object library of
# its own, so that it builds in parallel with the rest and PCL's include
# paths reach nothing else, and the rest in the PCL module below.
add_library(pbpr_pcl OBJECT src/processing/pcl_neighbours.cpp)
target_include_directories(pbpr_pcl PRIVATE include "${CMAKE_CURRENT_BINARY_DIR}/generated" src)
target_include_directories(pbpr_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(pbpr_pcl PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(pbpr_pcl PRIVATE glm::glm)
pbpr_warnings(pbpr_pcl)
target_sources(pbpr PRIVATE $<TARGET_OBJECTS:pbpr_pcl>)
# Installed, the library needs no RUNPATH (what it links is the system's);
# the programs' $ORIGIN/../lib (CMAKE_INSTALL_RPATH) finds it.
set_target_properties(pbpr PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME pbpr
  OUTPUT_NAME pbpr
  INSTALL_RPATH "")
target_include_directories(pbpr
  PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(pbpr
  PUBLIC
    glm::glm
    opencv_core
  PRIVATE
    pbpr_glad
    pcl_common
    pcl_kdtree
    opencv_imgproc
    nlohmann_json::nlohmann_json
    pugixml::pugixml
    OpenGL::EGL
    glfw
    Threads::Threads
    ${CMAKE_DL_LIBS})
pbpr_warnings(pbpr)
# OSMesa's header only: the library is loaded at run time (context_osmesa.cpp).
target_include_directories(pbpr SYSTEM PRIVATE ${OSMesa_INCLUDE_DIRS})
set_property(SOURCE src/context/context_osmesa.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  "PBPR_OSMESA_LIBRARY=\"${PBPR_OSMESA_LIBRARY}\"")

# The modules (src/sys/module.h): the parts with the heaviest dependencies,
# shared objects loaded at their first use from pbpr/ beside libpbpr, in the
# build tree as installed. Each links the library it is loaded into.
function(pbpr_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBRARIES;SYSTEM_INCLUDES;DEFINITIONS" ${ARGN})
  add_library(pbpr_module_${name} MODULE ${M_SOURCES})
  set_target_properties(pbpr_module_${name} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME "pbpr_${name}"
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/pbpr"
    INSTALL_RPATH "")
  target_include_directories(pbpr_module_${name} PRIVATE src)
  target_include_directories(pbpr_module_${name} SYSTEM PRIVATE ${M_SYSTEM_INCLUDES})
  target_compile_definitions(pbpr_module_${name} PRIVATE ${M_DEFINITIONS})
  target_link_libraries(pbpr_module_${name} PRIVATE pbpr ${M_LIBRARIES})
  pbpr_warnings(pbpr_module_${name})
  install(TARGETS pbpr_module_${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pbpr)
endfunction()

# PLY, PCD and OBJ meshes through PCL, denoising, PCL's normals: pcl_io
# brings VTK (~60 libraries), the filters and features their own.
pbpr_module(pcl
  SOURCES src/modules/pcl_module.cpp src/io/formats/pcl/pcl_readers.cpp
          src/processing/pcl_denoise.cpp
  LIBRARIES ${PCL_LIBRARIES}
  SYSTEM_INCLUDES ${PCL_INCLUDE_DIRS}
  DEFINITIONS ${PCL_DEFINITIONS})
# OpenCV's image codecs (GDAL, GDCM and ~130 libraries) and video writer
# (FFmpeg).
pbpr_module(codecs
  SOURCES src/modules/codecs_module.cpp
  LIBRARIES opencv_imgcodecs opencv_videoio)

# Under a sanitizer the modules' libraries, and libOSMesa, are linked into
# the library as well, so that they load when the program starts. Loaded
# late, the ~25 libraries with thread-local storage behind GDAL gave the
# sanitizer runtime's record of dynamic TLS blocks a bogus one, which
# LeakSanitizer's scan at exit then read ("Tracer caught signal 11", each
# run of PathCli.FirstFrameSizesComeFromFrameZeroOfTheWholeRun under ASan).
# The modules are still loaded by dlopen there, and find their libraries
# loaded.
if(PBPR_SANITIZE OR PBPR_FUZZ)
  target_link_libraries(pbpr PRIVATE ${PCL_LIBRARIES} opencv_imgcodecs opencv_videoio
                                     PkgConfig::OSMesa)
  set(PBPR_MODULES_PRELINKED ON CACHE INTERNAL "")
else()
  set(PBPR_MODULES_PRELINKED OFF CACHE INTERNAL "")
endif()

# What builds with the library for a program to run: the library and its
# modules. Everything in the project links pbpr::pbpr, this target, so that
# building any one of them (the fuzz tree builds only its targets) builds
# the modules it loads.
add_library(pbpr_with_modules INTERFACE)
target_link_libraries(pbpr_with_modules INTERFACE pbpr)
add_dependencies(pbpr_with_modules pbpr_module_pcl pbpr_module_codecs)
add_library(pbpr::pbpr ALIAS pbpr_with_modules)

# Installation and the exported CMake package: find_package(pbpr) then link
# pbpr::pbpr.
include(CMakePackageConfigHelpers)
install(TARGETS pbpr EXPORT pbprTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/pbpr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/generated/pbpr/version.h"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pbpr)
install(EXPORT pbprTargets NAMESPACE pbpr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbpr)
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/pbprConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/pbprConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbpr)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/pbprConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/pbprConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/pbprConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pbpr)
