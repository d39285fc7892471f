# pbpr_app: what the three programs (pbpr-batch, pbpr-viewer, pbpr-bench)
# all do, written once: exit codes and the error mapping, the --backend
# option, timing, GlInfo as JSON, the turntable camera, and the man page and
# bash completion written from the option tables. It calls no GL.
add_library(pbpr_app STATIC main.cpp options.cpp gl_info_json.cpp turntable_camera.cpp
  help_export.cpp man_page.cpp bash_completion.cpp)
# Programs include these as "common/main.h", ...: the folder names the library.
target_include_directories(pbpr_app PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(pbpr_app PUBLIC pbpr::pbpr CLI11::CLI11 nlohmann_json::nlohmann_json)
pbpr_warnings(pbpr_app)
pbpr_one_unit(pbpr_app)
