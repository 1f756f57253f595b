# Benchmarks: not part of the tests. Run with scripts/bench.
add_executable(sx-bench bench.c)
target_link_libraries(sx-bench PRIVATE sx_analytic sx_odesim sx_simbody sx_mujoco sx_sweep sx_clearance
                                       sx_linkage_ic sx_mechanism)
add_dependencies(sx-bench scissor-xval sx_build_info)
target_include_directories(sx-bench PRIVATE ${PROJECT_BINARY_DIR}/sweep) # sx_build_info.h
target_compile_definitions(sx-bench PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                           SX_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                           SX_CLI_PATH="$<TARGET_FILE:scissor-xval>")

# The general IC solver (linkage/): per-state cost for chains of growing length, the whole
# solve and the whole command beside analytic. Run: build/bench/sx-bench-linkage [REPEATS].
add_executable(sx-bench-linkage bench_linkage.c)
target_link_libraries(sx-bench-linkage PRIVATE sx_linkage_ic sx_analytic sx_mechanism)
target_include_directories(sx-bench-linkage PRIVATE ${PROJECT_SOURCE_DIR}/linkage
                                                    ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(sx-bench-linkage scissor-xval)
target_compile_definitions(sx-bench-linkage PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                                    SX_CLI_PATH="$<TARGET_FILE:scissor-xval>")
