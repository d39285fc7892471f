# pbpr_app: what the three programs (pbpr-batch, pbpr-viewer, pbpr-bench)
# all do, written once: exit codes and the error mapping, the --backend
# option, timing, GlInfo as JSON and the turntable camera. It calls no GL.
add_library(pbpr_app STATIC main.cpp options.cpp gl_info_json.cpp turntable_camera.cpp)
# Programs include these as "common/main.h", ...: the folder names the library.
target_include_directories(pbpr_app PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(pbpr_app PUBLIC pbpr::pbpr CLI11::CLI11 nlohmann_json::nlohmann_json)
pbpr_warnings(pbpr_app)
