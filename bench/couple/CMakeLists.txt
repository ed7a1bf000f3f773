# Coupled liquid-roof benchmarks (issue 6); measure, never assert.
# Hook: add_subdirectory(couple) in bench/CMakeLists.txt (and add bench_couple to
# the bench target's dependencies); run from the repository root:
#   bash bench/couple/run.sh BUILD_DIR/bin/bench_couple   -> docs/coupling-results.md
add_executable(bench_couple bench_couple.c)
target_link_libraries(bench_couple PRIVATE ukverify ukmesher ukiyane)
