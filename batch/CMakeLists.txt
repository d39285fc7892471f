add_executable(pbpr-batch main.cpp convert_copc.cpp info.cpp cli_util.cpp compare.cpp manual.cpp render.cpp sequence.cpp turntable.cpp path.cpp path_templates.cpp
  turntable_files.cpp)
target_link_libraries(pbpr-batch PRIVATE pbpr_app pbpr::pbpr CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgproc opencv_quality)
pbpr_warnings(pbpr-batch)
pbpr_one_unit(pbpr-batch)
install(TARGETS pbpr-batch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
pbpr_help_exports(pbpr-batch)
