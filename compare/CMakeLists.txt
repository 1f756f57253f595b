# compare/: diff of two result directories, golden data, the dt-ladder study, report
# and plots. The study runs the models through their public APIs: analytic (always
# needed for the study) and odesim (when built).
set(SX_COMPARE_SOURCES diff.c golden.c)
set(SX_COMPARE_LIBS sx_mechanism PkgConfig::GSL PkgConfig::CJSON ${MATH_LIBRARY})
if(TARGET sx_analytic)
  list(APPEND SX_COMPARE_SOURCES models.c study.c worker.c run.c report.c plots.c audit.c probe.c)
  list(APPEND SX_COMPARE_LIBS sx_analytic)
endif()
add_library(sx_compare STATIC ${SX_COMPARE_SOURCES})
target_include_directories(sx_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_compare PUBLIC ${SX_COMPARE_LIBS})
if(TARGET sx_analytic)
  target_compile_definitions(sx_compare PUBLIC SX_COMPARE_HAVE_STUDY)
endif()
if(TARGET sx_odesim)
  target_link_libraries(sx_compare PUBLIC sx_odesim)
  target_compile_definitions(sx_compare PRIVATE SX_COMPARE_HAVE_ODESIM)
endif()
