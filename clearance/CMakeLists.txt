# Pole interference and hinge clearance (libccd): solids, queries, theta sweep.
add_library(sx_clearance STATIC query.c model.c sweep.c output.c)
sx_library_headers(sx_clearance clearance.h)
target_link_libraries(sx_clearance PUBLIC sx_mechanism PkgConfig::CCD PkgConfig::CJSON ${MATH_LIBRARY})
# Timing of the full sweep: sx-bench --only clearance (bench/).
