# compare/: diff of two result directories, golden data, the dt-ladder study, report
# and plots. The study runs the models through their public APIs.
add_library(sx_compare STATIC diff.c foreign.c resample.c golden.c models.c study.c worker.c run.c
            report.c plots.c external.c audit.c probe.c model_simbody.c model_mujoco.c)
target_include_directories(sx_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_compare PUBLIC sx_mechanism sx_analytic sx_odesim sx_simbody sx_mujoco PkgConfig::GSL
                      PkgConfig::CJSON ${MATH_LIBRARY})
