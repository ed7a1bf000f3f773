# The core library: every module of the design (scene, plan, mesh, bem, ...).
# Sources are picked up by pattern so that a new module is one .c/.h pair.
file(GLOB UK_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.c)
add_library(ukiyane STATIC ${UK_CORE_SOURCES})
target_include_directories(ukiyane PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core)
target_link_libraries(ukiyane
  PUBLIC uk_build_flags m
  PRIVATE PkgConfig::CYAML PkgConfig::YAML PkgConfig::LAPACKE PkgConfig::OPENBLAS
          OpenMP::OpenMP_C ${HDF5_C_LIBRARIES})
target_include_directories(ukiyane PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(ukiyane PRIVATE ${HDF5_C_DEFINITIONS})

add_executable(ukiyane-solve ukiyane-solve.c solve_run.c)
target_link_libraries(ukiyane-solve PRIVATE ukiyane ukmesher)
