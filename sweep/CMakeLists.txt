# Parameter sweeps: spec (sweep files), run (jobs, shards, resumable results), merge.
add_library(sx_sweep STATIC spec.c run.c merge.c)
target_include_directories(sx_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_sweep PUBLIC sx_analytic sx_compare sx_mechanism PkgConfig::GSL
                      PkgConfig::CJSON)
target_compile_definitions(sx_sweep PRIVATE SX_HAVE_COMPARE) # until sweep/ drops the #ifdef
