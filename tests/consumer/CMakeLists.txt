# A project outside libpbpr's tree that uses its installed CMake package:
# `consumer` (the full API, and a check of an image) and README.md's first
# C++ example.
cmake_minimum_required(VERSION 3.22)
project(pbpr_consumer LANGUAGES CXX)
find_package(pbpr 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pbpr::pbpr)
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE pbpr::pbpr)
