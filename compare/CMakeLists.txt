# compare/: diff of two result directories, the dt-ladder study, report and plots.
set(SX_COMPARE_SOURCES diff.c golden.c)
add_library(sx_compare STATIC ${SX_COMPARE_SOURCES})
target_include_directories(sx_compare PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_compare PUBLIC sx_mechanism PkgConfig::GSL PkgConfig::CJSON ${MATH_LIBRARY})
