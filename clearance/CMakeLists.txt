# Pole interference and hinge clearance (libccd): solids, queries, theta sweep.
add_library(sx_clearance STATIC query.c model.c sweep.c output.c)
target_include_directories(sx_clearance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sx_clearance PUBLIC sx_mechanism PkgConfig::CCD PkgConfig::CJSON ${MATH_LIBRARY})
# Timing of the full sweep: sx-bench --only clearance (bench/).
