# pbpr_laz_bytes: LAZ files made from LAS files' bytes with the library's
# codec, for the LAZ reader's tests and the LAZ fuzz seeds (laz_bytes.h).
# It reaches into the library's private codec header; none of the installed
# programs link it.
add_library(pbpr_laz_bytes STATIC laz_bytes.cpp)
target_include_directories(pbpr_laz_bytes PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
                                          PRIVATE "${PROJECT_SOURCE_DIR}/libpbpr/src")
target_link_libraries(pbpr_laz_bytes PUBLIC pbpr::pbpr)
pbpr_warnings(pbpr_laz_bytes)
