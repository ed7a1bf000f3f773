# The core library: one folder per role of a time step (docs/conventions.md
# has the layout and which folder may include which).  Sources are picked up
# by pattern so that a new module is one .c/.h pair in its folder.
set(UK_CORE_FOLDERS base input case io bem liquid roof couple run)
set(UK_CORE_SOURCES)
set(UK_CORE_INCLUDES)
foreach(folder ${UK_CORE_FOLDERS})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/${folder}/*.c)
  list(APPEND UK_CORE_SOURCES ${sources})
  list(APPEND UK_CORE_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/core/${folder})
endforeach()
add_library(ukiyane STATIC ${UK_CORE_SOURCES})
target_include_directories(ukiyane PUBLIC ${UK_CORE_INCLUDES})

# The version of --version (core/base/uk_cli.c): the project version above and
# `git describe` of the source tree, re-read at every build (the header is
# rewritten only when it changes); without git or tags it is the version alone.
set(UK_VERSION_DIR ${CMAKE_BINARY_DIR}/generated)
set(UK_VERSION_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${UK_VERSION_DIR}/uk_version.h
    -P ${PROJECT_SOURCE_DIR}/scripts/version.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${UK_VERSION_ARGS})
add_custom_target(uk_version COMMAND ${CMAKE_COMMAND} ${UK_VERSION_ARGS} BYPRODUCTS ${UK_VERSION_DIR}/uk_version.h
                  VERBATIM)
add_dependencies(ukiyane uk_version)
target_include_directories(ukiyane PRIVATE ${UK_VERSION_DIR})
target_link_libraries(ukiyane
  PUBLIC uk_build_flags m
  PRIVATE PkgConfig::CYAML PkgConfig::YAML PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::ARPACK
          ${CHOLMOD_LIBRARY} OpenMP::OpenMP_C ${HDF5_C_LIBRARIES})
target_include_directories(ukiyane PRIVATE ${HDF5_C_INCLUDE_DIRS} ${CHOLMOD_INCLUDE_DIR})
# The EDEM pore-spring loop is vectorised (core/roof/uk_edem_forces.c, at -O3
# whatever the build type: 1.08e7 -> 1.38e7 particle-steps/s on the seed roof,
# bench_edem on a loaded machine, the same state hash): square
# roots without errno and selects in place of branches (no trapping), and no
# contraction into fused multiply-adds, so that its vector and scalar clones
# give the same result bit for bit.  The kick-drift loops (uk_edem_step.c)
# take the same options: bench_edem's CPU time 4.8 -> 4.3 s (user time of
# `bench_edem x.md 1`, both roofs, the same state hashes).
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(core/roof/uk_edem_forces.c core/roof/uk_edem_step.c PROPERTIES
    COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
target_compile_definitions(ukiyane PRIVATE ${HDF5_C_DEFINITIONS})

# BEM verification on exact harmonic solutions: a driver of its own, outside
# the core library (it meshes scenes at several sizes through the mesher, and
# builds the coupled limp-roof cases of uk_verify_roof with it).
file(GLOB UK_VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verify/*.c)
add_library(ukverify STATIC ${UK_VERIFY_SOURCES})
target_include_directories(ukverify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/verify)
target_link_libraries(ukverify PUBLIC ukiyane ukmesher PRIVATE OpenMP::OpenMP_C)

# `ukiyane-solve verify` runs ukiyane-solve-verify from the same folder: the
# solver itself does not link the mesher (gmsh's libraries took a quarter of a
# second to load at every run).
add_executable(ukiyane-solve ukiyane-solve.c solve_run.c)
target_link_libraries(ukiyane-solve PRIVATE ukiyane)
add_executable(ukiyane-solve-verify ukiyane-solve-verify.c)
target_link_libraries(ukiyane-solve-verify PRIVATE ukverify ukmesher ukiyane)
add_dependencies(ukiyane-solve ukiyane-solve-verify)
