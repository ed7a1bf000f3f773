# EDEM throughput benchmark (particle-steps per second); measures, never asserts.
# Hook: add_subdirectory(edem) in bench/CMakeLists.txt; run from the repository root:
#   bench_edem docs/performance-edem.md [threads ...]
add_executable(bench_edem bench_edem.c)
target_link_libraries(bench_edem PRIVATE ukiyane OpenMP::OpenMP_C)
