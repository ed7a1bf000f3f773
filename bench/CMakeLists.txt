# Benchmarks: they measure, they never assert times.  `make bench` runs bench/run.sh.
add_executable(uk-bench-bem bem_bench.c)
target_link_libraries(uk-bench-bem PRIVATE ukiyane OpenMP::OpenMP_C)
add_custom_target(bench DEPENDS uk-bench-bem ukiyane-solve)
