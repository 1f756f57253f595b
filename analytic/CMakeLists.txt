# The influence-coefficient solver (paper sections 3.1-3.3, corrected and general).
add_library(sx_analytic STATIC ic.c eom.c forces.c evaluate.c solver.c summary.c)
target_include_directories(sx_analytic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_analytic PUBLIC sx_mechanism PkgConfig::GSL ${MATH_LIBRARY})
