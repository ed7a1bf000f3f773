# One cmocka program per module: tests/test_<module>.c.  Each is run from the
# repository root so that scenes/ and geometries/ paths work as in the docs.
# Environment for every test; under the sanitizers, leaks inside third-party
# libraries are suppressed (tests/lsan.supp) so that ours still fail the run.
set(UK_TEST_ENV "UK_BIN_DIR=${CMAKE_BINARY_DIR}/bin;OMP_NUM_THREADS=2;OPENBLAS_NUM_THREADS=1")
if(UK_SANITIZE)
  list(APPEND UK_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
                          "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0"
                          "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

find_program(UK_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB UK_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${UK_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/uk_test_support.c)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${name} PRIVATE ukstudy ukpost ukverify ukmesher ukiyane PkgConfig::CMOCKA OpenMP::OpenMP_C)
  # tests may write files the way other tools do (the HDF5 C API), never the library code
  target_include_directories(${name} PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(${name} PRIVATE UK_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${UK_TEST_ENV}")
endforeach()

# Command-line and file-format tests in shell and Python (the VTK library's own reader).
file(GLOB UK_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh ${CMAKE_CURRENT_SOURCE_DIR}/vtk_*.py)
foreach(script ${UK_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  if(script MATCHES "\\.py$")
    add_test(NAME ${name} COMMAND ${UK_SYSTEM_PYTHON} ${script} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  else()
    add_test(NAME ${name} COMMAND bash ${script} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${UK_TEST_ENV}")
  # a script that starts the single-node Slurm (tests/support/slurm.sh) runs
  # while no other such script does: one cluster at a time on the machine
  file(STRINGS ${script} uk_uses_slurm REGEX "support/slurm\\.sh")
  if(uk_uses_slurm)
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK slurm TIMEOUT 600)
  endif()
endforeach()
