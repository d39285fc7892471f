# pbpr_e57_writer: an ASTM E57 writer (pages and their CRC-32C, the XML
# section, compressed-vector sections with every field kind) and the
# damaged files the tests refuse, for making files of known content: the
# test suite's E57 inputs, the benchmark's and the E57 fuzz seeds link it.
# The library reads E57 and does not write it, so none of the installed
# programs link this.
add_library(pbpr_e57_writer STATIC e57_paged.cpp e57_sections.cpp e57_xml.cpp e57_writer.cpp
  e57_samples.cpp e57_expected.cpp e57_damage.cpp)
target_include_directories(pbpr_e57_writer PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pbpr_e57_writer PUBLIC glm::glm)
pbpr_warnings(pbpr_e57_writer)

# pbpr_make_e57 POINTS FILE.e57: a large double-cartesian file, to time
# its loading (pbpr-bench, `pbpr-batch info`).
add_executable(pbpr_make_e57 make_e57.cpp)
target_link_libraries(pbpr_make_e57 PRIVATE pbpr_e57_writer)
pbpr_warnings(pbpr_make_e57)
