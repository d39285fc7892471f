add_executable(pbpr-viewer main.cpp)
target_link_libraries(pbpr-viewer PRIVATE pbpr::pbpr glfw CLI11::CLI11)
pbpr_warnings(pbpr-viewer)
install(TARGETS pbpr-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
