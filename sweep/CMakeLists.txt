# Parameter sweeps: spec (sweep files), run (jobs, shards, resumable results), merge.
add_library(sx_sweep STATIC spec.c run.c merge.c)
sx_library_headers(sx_sweep sweep.h)
target_link_libraries(sx_sweep PUBLIC sx_analytic sx_compare sx_mechanism PkgConfig::GSL PkgConfig::CJSON)
