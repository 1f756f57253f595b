# The influence-coefficient solver (paper sections 3.1-3.3, corrected and general).
add_library(sx_analytic STATIC ic.c eom.c forces.c evaluate.c solver.c summary.c)
sx_library_headers(sx_analytic analytic.h)
target_link_libraries(sx_analytic PUBLIC sx_mechanism PkgConfig::GSL ${MATH_LIBRARY})
