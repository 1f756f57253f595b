# The shared mechanism description: case files, topology and names, result format.
add_library(sx_mechanism STATIC case.c ini.c topology.c linkage.c linkage_read.c linkage_scissor.c
            linkage_result.c linkage_scissor_result.c
            status.c result.c atomic.c text.c csv_write.c csv_read.c summary.c drive.c
            interrupt.c run.c format.cc json_write.c)
sx_library_headers(sx_mechanism mechanism.h mechanism_status.h mechanism_case.h mechanism_topology.h
                   mechanism_result.h mechanism_text.h mechanism_run.h mechanism_linkage.h mechanism_linkage_scissor.h mechanism_linkage_result.h
                   json_write.h)
target_link_libraries(sx_mechanism PUBLIC PkgConfig::INIH PkgConfig::CJSON PkgConfig::FMT Threads::Threads ${MATH_LIBRARY})
