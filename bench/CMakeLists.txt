# Benchmarks: not part of the tests. Run with scripts/bench.
add_executable(sx-bench bench.c)
target_link_libraries(sx-bench PRIVATE sx_analytic sx_mechanism)
target_compile_definitions(sx-bench PRIVATE SX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                           SX_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
if(TARGET sx_odesim)
  target_link_libraries(sx-bench PRIVATE sx_odesim)
  target_compile_definitions(sx-bench PRIVATE SX_HAVE_ODESIM)
endif()
if(TARGET sx_sweep)
  target_link_libraries(sx-bench PRIVATE sx_sweep)
  target_compile_definitions(sx-bench PRIVATE SX_HAVE_SWEEP)
endif()
