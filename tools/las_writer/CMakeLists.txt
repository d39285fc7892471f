# pbpr_las_writer: a LAS writer (LAS 1.0 to 1.4, point formats 0 to 10) for
# making files of known content: the test suite's LAS inputs, the
# micro-benchmark's and the LAS fuzz seeds link it. The library reads LAS and
# does not write it, so none of the installed programs link this.
add_library(pbpr_las_writer STATIC las_writer.cpp)
target_include_directories(pbpr_las_writer PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pbpr_las_writer PUBLIC glm::glm)
pbpr_warnings(pbpr_las_writer)

# pbpr_write_las POINTS FILE.las [FORMAT]: a large LAS file, to time its
# loading (docs/input.md).
add_executable(pbpr_write_las write_las_main.cpp)
target_link_libraries(pbpr_write_las PRIVATE pbpr_las_writer)
pbpr_warnings(pbpr_write_las)
