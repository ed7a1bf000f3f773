# Nonlinear (MEL) free-surface accuracy study; measures, never asserts.
# Hook: add_subdirectory(nonlinear) in bench/CMakeLists.txt; run from the
# repository root: bash bench/nonlinear/accuracy.sh [BUILD_DIR]
add_executable(uk-bench-mel mel_accuracy.c)
target_link_libraries(uk-bench-mel PRIVATE ukmesher ukiyane m)
