cmake_minimum_required(VERSION 3.20)
project(ukiyane VERSION 0.1.0 LANGUAGES C)

# Options, never global flags: every target says what it needs.
option(UK_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(UK_NATIVE "Tune for this machine's CPU (-march=native)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(PkgConfig REQUIRED)
pkg_check_modules(CYAML REQUIRED IMPORTED_TARGET libcyaml)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS C)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmshc.h REQUIRED)

# Common warning and sanitizer settings, attached to our targets only.
add_library(uk_build_flags INTERFACE)
target_compile_features(uk_build_flags INTERFACE c_std_11)
target_compile_options(uk_build_flags INTERFACE -Wall -Wextra -Wshadow -Wno-unused-parameter)
target_compile_definitions(uk_build_flags INTERFACE _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
if(UK_SANITIZE)
  target_compile_options(uk_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(uk_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(UK_NATIVE)
  target_compile_options(uk_build_flags INTERFACE -march=native)
endif()

enable_testing()
add_subdirectory(solver)
add_subdirectory(mesher)
add_subdirectory(post)
add_subdirectory(tests)
add_subdirectory(bench)
