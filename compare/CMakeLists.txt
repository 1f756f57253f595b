# compare/: diff of two result directories, golden data, the dt-ladder study, report
# and plots. The study runs the models through their public APIs.
add_library(sx_compare STATIC diff.c foreign.c resample.c golden.c models.c study.c worker.c run.c
            report.c plots.c external.c audit.c probe.c)
target_include_directories(sx_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_compare PUBLIC sx_mechanism sx_analytic sx_odesim PkgConfig::GSL
                      PkgConfig::CJSON ${MATH_LIBRARY})
# The Simbody and MuJoCo adapters: objects linked into the programs that run those
# engines (scissor-xval-engines, the tests). The registry (models.c) refers to them
# weakly, so a program without them (the scissor-xval front end) neither links nor loads
# Simbody and MuJoCo: their libraries cost ~11M cycles of relocation at every start.
add_library(sx_compare_engines OBJECT model_simbody.c model_mujoco.c)
target_link_libraries(sx_compare_engines PUBLIC sx_compare sx_simbody sx_mujoco)
