# Benchmarks: they measure, they never assert times.  `make bench` runs bench/run.sh.
add_executable(uk-bench-bem bem_bench.c)
target_link_libraries(uk-bench-bem PRIVATE ukverify ukiyane OpenMP::OpenMP_C)
add_custom_target(bench DEPENDS uk-bench-bem ukiyane-solve)

# Other measurement programs (each folder has its own CMakeLists.txt).
add_subdirectory(edem)
add_subdirectory(sloshing)
add_subdirectory(nonlinear)
add_subdirectory(couple)
add_dependencies(bench bench_edem)
add_custom_target(accuracy DEPENDS uk-accuracy-sloshing uk-bench-mel bench_couple ukiyane-solve)
