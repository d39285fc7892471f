# pbpr_splat_scene: a generated 3D Gaussian splat capture of known content
# (a ground, a sphere and a ring as Gaussians, with transparent ones and
# floaters), written as a 3DGS PLY or a .splat: the tests' splat inputs and
# the splat fuzz seeds link it. Not part of the installed library.
add_library(pbpr_splat_scene STATIC splat_scene.cpp)
target_include_directories(pbpr_splat_scene PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pbpr_splat_scene PUBLIC glm::glm)
pbpr_warnings(pbpr_splat_scene)

# pbpr_make_splats FILE.ply|FILE.splat [GAUSSIANS [SEED]]: the scene as a file.
add_executable(pbpr_make_splats make_splats_main.cpp)
target_link_libraries(pbpr_make_splats PRIVATE pbpr_splat_scene)
pbpr_warnings(pbpr_make_splats)
