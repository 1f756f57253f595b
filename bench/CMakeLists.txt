# Benchmarks: not part of the tests. Run with scripts/bench.
add_executable(sx-bench bench.c)
target_link_libraries(sx-bench PRIVATE sx_analytic sx_mechanism)
target_compile_definitions(sx-bench PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
