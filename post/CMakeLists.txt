# Post-processing: legacy VTK (written by hand), CSV, PNG plots (PLplot adapter).
file(GLOB UK_POST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.c)
add_library(ukpost STATIC ${UK_POST_SOURCES})
target_include_directories(ukpost PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(ukpost PUBLIC ukiyane PRIVATE PkgConfig::PLPLOT)

add_executable(ukiyane-post ukiyane-post.c)
target_link_libraries(ukiyane-post PRIVATE ukpost ukiyane)
