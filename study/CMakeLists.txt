# Studies: the study library (libyaml's document API behind uk_study_yaml.c,
# json-c behind uk_study_json.c) and ukiyane-study.
pkg_check_modules(JSONC REQUIRED IMPORTED_TARGET json-c)
file(GLOB UK_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*.c)
add_library(ukstudy STATIC ${UK_STUDY_SOURCES})
target_include_directories(ukstudy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib)
target_link_libraries(ukstudy PUBLIC ukpost ukiyane PRIVATE PkgConfig::YAML PkgConfig::JSONC uk_build_flags)

add_executable(ukiyane-study ukiyane-study.c)
target_link_libraries(ukiyane-study PRIVATE ukstudy ukiyane uk_build_flags)
